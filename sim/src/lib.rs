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
//! How the modules fit together:
//! - [`robot`] and [`gait`] say what the snake is and how it moves its joints;
//! - [`medium`] is the ground: wheels, granular drag or viscous drag, behind one interface;
//! - [`arena`] places the posts;
//! - [`simulation`] builds all of it in rapier2d and steps it, exposing poses, joint tracking
//!   and contact forces per segment, per post, per step;
//! - [`free_run`] measures an unobstructed gait (speed, period, amplitude, slip) from any
//!   trajectory, simulated or tracked, and [`markers`] reads the real robot's tracked run;
//! - [`trial`] places the robot in front of the posts, runs one collision and measures it with
//!   [`measure`] (scattering angle, contact windows, collision state);
//! - [`ensemble`] gathers trials into maps and statistics, and [`sweep`] fits them across
//!   gaps, amplitudes and frequencies;
//! - [`particle`] is the self-propelled particle model of a head-post collision (SPEC §8), and
//!   [`remap`] relates a row's collision states to a single post's (SPEC §9);
//! - [`export`] writes trials as CSV, the summary as JSON and the map as an image;
//! - [`config`] is the one configuration the CLI, the app and imported JSON share.

pub mod arena;
pub mod config;
pub mod ensemble;
pub mod export;
pub mod free_run;
pub mod gait;
pub mod ideal;
pub mod markers;
pub mod measure;
pub mod medium;
pub mod palette;
pub mod particle;
pub mod random;
pub mod remap;
pub mod robot;
pub mod simulation;
pub mod sweep;
pub mod trial;

pub use arena::{Post, PostLayout};
pub use config::Config;
pub use gait::Gait;
pub use medium::Medium;
pub use robot::Robot;
pub use simulation::{Integrator, PhysicsConfig, SimError, Simulation};

/// Re-exported so that callers use the same vector types as this crate.
pub use glam;
