//! Several robots on one floor, among the same posts, meeting each other: the [`Crowd`]
//! facade over the ideal engine's crowd (`crowd/step.rs`). Each robot starts in its gait's
//! shape at `t = 0`, at rest, from its own [`StartPose`], with its own gait phase and, if
//! given, its own gait (amplitude, frequency, waves on the body) and its own body (its
//! segments, their sizes and mass); every robot has the configuration's body and gait where
//! none is given. Robots meet each other under the posts' contact law and friction.
//!
//! Only the ideal engine carries contacts between robots, and only among fixed posts: a
//! crowd of another engine, or among posts that yield, is refused with a reason. On a
//! periodic floor, each robot meets the posts across its edges as well
//! ([`crate::world::periodic`]).

use super::config::{Engine, PhysicsConfig, SimError, StartPose};
use super::ideal::IdealBody;
use super::ideal_state::IdealState;
use super::simulation::start_shape;
use super::solver::{Contact, Solver};
use crate::body::{Gait, Robot, Segment};
use crate::world::{GroundModel, periodic};
use glam::DVec2;
use std::borrow::Cow;
use step::IdealCrowd;
pub use step::Meeting;

/// The most robots a crowd may hold.
pub const MOST_ROBOTS: usize = 200;

/// One robot of a crowd: where it starts, its gait's phase, and its own gait and body if it
/// has them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Member {
    /// Its start.
    pub start: StartPose,
    /// Added to the gait's phase at `t = 0`, rad.
    pub phase: f64,
    /// Its own gait, or `None` for the configuration's (its phase is added to too).
    pub gait: Option<Gait>,
    /// Its own body, or `None` for the configuration's.
    pub robot: Option<Robot>,
}

impl From<StartPose> for Member {
    fn from(start: StartPose) -> Self {
        Self {
            start,
            phase: 0.0,
            gait: None,
            robot: None,
        }
    }
}

impl Member {
    /// The configuration `config` runs for this robot: its own gait and body, if it has
    /// them, at its phase.
    pub fn own(&self, config: &PhysicsConfig) -> PhysicsConfig {
        let mut own = config.clone();
        if let Some(gait) = self.gait {
            own.gait = gait;
        }
        if let Some(robot) = self.robot {
            own.robot = robot;
        }
        own.gait.phase += self.phase;
        own
    }
}

/// Robots stepped together, each with its own post contacts, and the forces between them.
pub struct Crowd {
    config: PhysicsConfig,
    /// On a periodic floor with posts, for each post the robots' contacts name (the floor's,
    /// then their images across its edges), the floor's post it is; empty otherwise.
    origin: Vec<usize>,
    pub(super) inner: IdealCrowd,
    time: f64,
    steps: u64,
}

impl Crowd {
    /// The robots of `config`, one for each of `members`.
    pub fn new(config: PhysicsConfig, members: &[Member]) -> Result<Self, SimError> {
        Self::build(config, members, None)
    }

    /// The robots of `config`, one for each of `members`, on a periodic floor `side` m a side
    /// about the origin: a robot whose head segment leaves the square comes back in across
    /// it, and robots meet each other and the posts across its edges. A robot starting with
    /// its head segment outside the square starts in it, moved by whole sides. The posts must
    /// stand in the square, as the layout lays them (a random field that keeps its gap across
    /// the edges is [`crate::world::RandomField::periodic_posts`], as an arena lays them);
    /// [`Self::contacts`] may name their images ([`Self::post_of`]).
    pub fn periodic(
        config: PhysicsConfig,
        members: &[Member],
        side: f64,
    ) -> Result<Self, SimError> {
        let half = side / 2.0;
        if !config
            .posts
            .posts()
            .iter()
            .all(|p| p.centre.x.abs() <= half && p.centre.y.abs() <= half)
        {
            return Err(SimError::Invalid(format!(
                "a periodic floor's posts must stand in its square, {side} m a side about the \
                 origin"
            )));
        }
        Self::build(config, members, Some(side))
    }

    /// The least side of a periodic floor for robots of the bodies `robots`, m: twice as far
    /// as two robots' head segments can be and still touch, so that at most one image of a
    /// robot is within reach of another, and none of itself.
    pub fn least_periodic_side(robots: impl IntoIterator<Item = Robot>) -> f64 {
        2.0 * (2.0 * Self::reach(robots) + super::contacts::MARGIN + step::SLACK)
    }

    /// How far the farthest-reaching of the bodies `robots` reaches from its head segment's
    /// centre, m.
    fn reach(robots: impl IntoIterator<Item = Robot>) -> f64 {
        robots
            .into_iter()
            .map(|r| super::contacts::body_reach(&r.segments()))
            .fold(0.0, f64::max)
    }

    fn build(
        config: PhysicsConfig,
        members: &[Member],
        period: Option<f64>,
    ) -> Result<Self, SimError> {
        config.validate()?;
        if config.integrator.engine != Engine::Ideal {
            return Err(SimError::Invalid(
                "robots meet each other only in the ideal engine".into(),
            ));
        }
        let posts = config.posts.posts();
        if config.post_gives(posts.len()).is_some() {
            return Err(SimError::Invalid(
                "robots meet each other only among fixed posts".into(),
            ));
        }
        if members.is_empty() || members.len() > MOST_ROBOTS {
            return Err(SimError::Invalid(format!(
                "a crowd holds 1 to {MOST_ROBOTS} robots, not {}",
                members.len()
            )));
        }
        if !members
            .iter()
            .all(|m| m.start.head.is_finite() && m.start.heading.is_finite() && m.phase.is_finite())
        {
            return Err(SimError::Invalid(
                "every robot's start pose and phase must be finite".into(),
            ));
        }
        for m in members
            .iter()
            .filter(|m| m.gait.is_some() || m.robot.is_some())
        {
            m.own(&config).validate()?;
        }
        let bodies = || members.iter().map(|m| m.robot.unwrap_or(config.robot));
        if let Some(side) = period {
            // The bodies checked first: the least side builds their segments.
            let least = Self::least_periodic_side(bodies());
            if !(side.is_finite() && side > least) {
                return Err(SimError::Invalid(format!(
                    "a periodic floor must be more than {least:.2} m a side for robots of \
                     these bodies (twice as far as two can reach, so that only one image of \
                     each is in reach), got {side}"
                )));
            }
        }
        // On a periodic floor, each robot searches the posts and their images.
        let (floor, origin) = match period {
            Some(side) if !posts.is_empty() => {
                let reach = Self::reach(bodies()) + super::contacts::MARGIN + step::SLACK;
                let imaged = periodic::with_images(&config.posts, side, reach);
                let floor = PhysicsConfig {
                    posts: imaged.layout,
                    ..config.clone()
                };
                (Cow::Owned(floor), imaged.origin)
            }
            _ => (Cow::Borrowed(&config), Vec::new()),
        };
        let posts = floor.posts.posts();
        let ground = GroundModel::new(config.medium, config.integrator.regularization);
        let bodies = members
            .iter()
            .map(|m| {
                let own = m.own(&floor);
                let shapes = own.robot.segments();
                let placed = start_shape(&own.robot, &own.gait, &shapes, &m.start);
                let (origin, angle) = placed[0];
                IdealBody::new(&own, shapes, posts.clone(), ground, origin, angle)
            })
            .collect();
        Ok(Self {
            config,
            origin,
            inner: IdealCrowd::new(bodies, period),
            time: 0.0,
            steps: 0,
        })
    }

    /// Every segment's centre of robot `member` of `config` at the start, head first (where
    /// [`Self::new`] would put it), to check a crowd's starts before building it.
    pub fn start_centres(config: &PhysicsConfig, member: &Member) -> Vec<DVec2> {
        let own = member.own(config);
        let shapes = own.robot.segments();
        start_shape(&own.robot, &own.gait, &shapes, &member.start)
            .into_iter()
            .map(|(centre, _)| centre)
            .collect()
    }

    /// Advances every robot one step of the configuration's `dt`.
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.config.integrator.dt;
        self.inner.advance(dt);
        self.time += dt;
        self.steps += 1;
        for body in &self.inner.bodies {
            for s in 0..body.shapes.len() {
                if !(body.pose(s).0.is_finite() && body.velocity(s).is_finite()) {
                    return Err(SimError::NonFinite {
                        time: self.time,
                        what: "a robot's position or velocity",
                    });
                }
            }
        }
        Ok(())
    }

    /// The configuration every robot runs, but for a robot's own gait and body.
    pub fn config(&self) -> &PhysicsConfig {
        &self.config
    }

    /// How many robots.
    pub fn robots(&self) -> usize {
        self.inner.bodies.len()
    }

    /// Robot `r`'s segments' shapes, head first.
    pub fn shapes(&self, r: usize) -> &[Segment] {
        &self.inner.bodies[r].shapes
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Centre `(x, z)` in m and axis direction (toward the head) of robot `r`'s `segment`.
    pub fn segment_pose(&self, r: usize, segment: usize) -> (DVec2, DVec2) {
        self.inner.bodies[r].pose(segment)
    }

    /// Velocity `(x, z)` of robot `r`'s `segment`'s centre of mass, m/s.
    pub fn segment_velocity(&self, r: usize, segment: usize) -> DVec2 {
        self.inner.bodies[r].velocity(segment)
    }

    /// Robot `r`'s head point: the centre of its nose disc.
    pub fn head(&self, r: usize) -> DVec2 {
        let (centre, axis) = self.segment_pose(r, 0);
        centre + axis * self.shapes(r)[0].discs[0].offset
    }

    /// Robot `r`'s head point as if it had never been moved back into a periodic floor's
    /// square (its head point itself, off one): the path it travelled.
    pub fn unwrapped_head(&self, r: usize) -> DVec2 {
        self.head(r) - self.inner.wraps[r]
    }

    /// Robot `r`'s linear momentum, kg m/s.
    pub fn momentum(&self, r: usize) -> DVec2 {
        let shapes = self.shapes(r);
        (0..shapes.len())
            .map(|s| self.segment_velocity(r, s) * shapes[s].mass)
            .sum()
    }

    /// The force from every post on robot `r`'s segments over the last step. On a periodic
    /// floor with posts, a contact's post may be an image of one; [`Self::post_of`] says
    /// which.
    pub fn contacts(&self, r: usize) -> &[Contact] {
        self.inner.bodies[r].forces()
    }

    /// The configuration's post that a contact's `post` is, or is an image of across a
    /// periodic floor's edges.
    pub fn post_of(&self, post: usize) -> usize {
        self.origin.get(post).copied().unwrap_or(post)
    }

    /// The forces between robots over the last step.
    pub fn meetings(&self) -> &[Meeting] {
        self.inner.meetings()
    }

    /// Takes up, for every robot at once, a kept state of a robot of the same body and gait
    /// (from [`super::Simulation::state`]: all at one time and step), each placed onto its
    /// robot by its own rigid move ([`IdealState::placed`]), as if the crowd had stepped
    /// there. Returns whether it could: one state for each robot, all at the same step.
    pub(crate) fn take_up(&mut self, states: &[(IdealState, u64)]) -> bool {
        let Some((first, steps)) = states.first() else {
            return false;
        };
        if states.len() != self.robots()
            || states
                .iter()
                .any(|(s, k)| k != steps || s.time != first.time)
        {
            return false;
        }
        for (body, (state, _)) in self.inner.bodies.iter_mut().zip(states) {
            if !body.take_up(state, DVec2::ZERO) {
                return false;
            }
        }
        self.inner.forget_meetings();
        self.time = first.time;
        self.steps = *steps;
        true
    }
}

mod step;
#[cfg(test)]
mod tests;
