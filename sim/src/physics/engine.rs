//! The one place that chooses the engine. [`build`] turns the configuration's [`Engine`] into
//! a [`Solver`]; everything else, the [`super::Simulation`] facade included, sees only the
//! trait (`solver.rs`).

use super::compliant::CompliantBody;
use super::config::{Engine, PhysicsConfig};
use super::ideal::IdealBody;
use super::rapier::RapierRobot;
use super::solver::Solver;
use crate::body::Segment;
use crate::world::{GroundModel, Post};
use glam::DVec2;

/// The engine `config` names, with the robot placed at `placed` (each segment's centre and
/// axis angle from `+x`, head first).
pub(crate) fn build(
    config: &PhysicsConfig,
    shapes: &[Segment],
    placed: &[(DVec2, f64)],
    posts: &[Post],
    ground: GroundModel,
) -> Box<dyn Solver> {
    match config.integrator.engine {
        Engine::Rapier => Box::new(RapierRobot::new(config, shapes, placed, posts)),
        Engine::Ideal => Box::new(IdealBody::new(
            config,
            shapes.to_vec(),
            posts.to_vec(),
            ground,
            placed[0].0,
            placed[0].1,
        )),
        Engine::Compliant => Box::new(CompliantBody::new(
            config,
            shapes.to_vec(),
            posts.to_vec(),
            ground,
            placed[0].0,
            placed[0].1,
        )),
    }
}
