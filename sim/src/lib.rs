//! The physics of undulatory active collisions, after Rieser et al., PRE 2019.
//!
//! This crate has no UI. The command line, the egui app and the tests all call it, natively
//! and compiled to wasm32. Units are SI throughout (metres, seconds, radians, newtons); the UI
//! converts to the paper's cm, s and degrees.
//!
//! Coordinates follow the paper: `x` is lateral (the posts' row runs along it) and `z` is the
//! robot's initial heading. In code a [`glam::DVec2`] holds `(x, z)`, and rapier's 2-D `y` axis
//! is the paper's `z`.
//!
//! The modules are layers; each imports only the ones listed before it
//! (`docs/architecture.md` draws the map):
//! 1. [`stats`]: random numbers, quantiles and bootstrap intervals, fits, histograms;
//! 2. [`body`]: what the snake is ([`body::robot`]) and how it moves its joints
//!    ([`body::gait`]);
//! 3. [`world`]: the ground media ([`world::ground`]) and the posts ([`world::posts`]);
//! 4. [`physics`]: the configuration and its one check, the three engines behind one door, and
//!    the [`Simulation`] that steps them;
//! 5. [`experiment`]: measurements, the free run, one trial, the plan of an ensemble, the
//!    ensemble and its statistics, sweeps;
//! 6. [`model`]: the particle model of a head-post collision and remapping
//!    (`docs/particle-model.md`);
//! 7. [`io`]: the configuration file, exports, and the tracked-marker reader.

pub mod stats;

pub mod body;

pub mod world;

pub mod physics;

pub mod experiment;

pub mod model;

pub mod io;

pub use body::{Body, Gait, Robot};
pub use experiment::{
    Ensemble, MapGrid, Placement, Plan, Setup, Shard, Statistics, Summary, TrialRecord,
};
pub use io::{Config, ConfigError};
pub use physics::{
    Contact, Engine, Integrator, PhysicsConfig, Servos, SimError, Simulation, StartPose,
};
pub use stats::{Estimate, Histogram};
pub use world::{Give, Medium, POST_RADIUS, Post, PostLayout};

/// Re-exported so that callers use the same vector types as this crate.
pub use glam;
