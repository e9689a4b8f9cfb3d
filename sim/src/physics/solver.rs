//! What an engine is to the rest of the physics: the [`Solver`] trait the
//! [`super::Simulation`] facade steps, and the [`Contact`] forces every engine reports.

use super::config::PhysicsConfig;
use super::ideal_state::IdealState;
use crate::world::GroundModel;
use glam::DVec2;

/// The force from one post on one segment during the last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Segment index, 0 at the head.
    pub segment: usize,
    /// Post index, as in the layout's [`crate::world::PostLayout::posts`].
    pub post: usize,
    /// Force on the segment in N, `(x, z)`.
    pub force: DVec2,
    /// Mean contact point `(x, z)` on the post's surface, weighted by the normal impulse, in m.
    pub point: DVec2,
}

/// What the facade needs of an engine. `Send`, so that a [`super::Simulation`] can move to
/// another thread (the Python package steps one with its lock released).
pub(crate) trait Solver: Send {
    /// Advances one step of `config.integrator.dt`, ending at `t_next`, and appends the
    /// step's post contacts to `contacts`.
    fn step(
        &mut self,
        config: &PhysicsConfig,
        ground: &GroundModel,
        t_next: f64,
        contacts: &mut Vec<Contact>,
    );

    /// Centre `(x, z)` in m and axis direction (unit vector toward the head) of `segment`.
    fn pose(&self, segment: usize) -> (DVec2, DVec2);

    /// Velocity `(x, z)` of `segment`'s centre of mass, in m/s.
    fn velocity(&self, segment: usize) -> DVec2;

    /// Sets every segment's velocity to `velocity` (m/s) and stops its rotation.
    fn push(&mut self, velocity: DVec2);

    /// Whether the joints can depart from the gait, so that their tracking is worth measuring.
    fn tracks_joints(&self) -> bool;

    /// The state a step starts from, for an engine that can take it up again
    /// ([`Self::take_up`]); none for the others.
    fn state(&self) -> Option<IdealState> {
        None
    }

    /// Takes up `state` moved by `shift` (m), as if it had stepped there; returns whether it
    /// could.
    fn take_up(&mut self, _state: &IdealState, _shift: DVec2) -> bool {
        false
    }

    /// Each servo's torque over the last step, joint 1 first, in N m; empty for an engine
    /// that does not know them.
    fn servo_torques(&self) -> &[f64] {
        &[]
    }

    /// Where each post is now and its velocity (m, m/s), when posts yield; none when they
    /// are fixed.
    fn moving_posts(&self) -> Option<(&[crate::world::Post], &[DVec2])> {
        None
    }

    /// Whether every post is at rest (always, for fixed posts).
    fn posts_at_rest(&self) -> bool {
        true
    }
}
