//! Physics: the configuration and its one check, the three engines, and the [`Simulation`]
//! facade that steps whichever the configuration names.
//!
//! - [`config`]: [`PhysicsConfig`] (robot, gait, ground, posts, [`Integrator`]) and
//!   [`PhysicsConfig::validate`];
//! - [`simulation`]: [`Simulation`], poses, contacts and joint tracking, whatever the engine;
//! - `solver`: the private trait every engine implements, and the [`Contact`] it reports;
//! - `engine`: the one place that chooses the engine;
//! - `ideal`: ideal servos, the default: the shape is the gait, three degrees of freedom
//!   (`ideal/wheels`: its correction for wheels off the segments' middles);
//! - `ideal_state`: the ideal engine's state between steps, kept and taken up again (a trial
//!   takes up its set-up's free run where it comes within reach of a post);
//! - `sym3`: the ideal engine's 3 x 3 Cholesky solve; `shape`: its placed body's geometry;
//!   `contacts`: its contact search (through a grid of the posts when there are many);
//! - `compliant`: compliant servos: the ideal engine's coordinates with the joint angles free,
//!   each sprung toward the gait ([`Servos`]); `chain`: its placed chain, point rows and
//!   self-contacts; `dense`: its Cholesky solve and contact rows;
//! - `pgs`: the contact solve the ideal and compliant engines share (projected Gauss-Seidel);
//! - `rapier`: rapier2d, thirteen bodies and twelve stiff servo joints;
//! - [`crowd`]: [`Crowd`], several robots of the ideal engine meeting each other
//!   (`crowd/step`: their joint step; `meet`: where two robots' bodies touch).

mod chain;
mod compliant;
pub mod config;
mod contacts;
mod convex;
pub mod crowd;
mod dense;
mod engine;
mod ideal;
mod ideal_state;
mod meet;
mod pgs;
mod rapier;
mod shape;
pub mod simulation;
mod solver;
mod sym3;
mod yielding;

pub use config::{Engine, Integrator, PhysicsConfig, Servos, SimError, StartPose, UnknownEngine};
pub use crowd::{Crowd, Meeting, Member};
pub(crate) use ideal_state::IdealState;
pub use simulation::{Simulation, Tracking};
pub use solver::Contact;
