//! The body: the robot's segments, their sizes and masses ([`robot`]), and the gait its joints
//! follow ([`gait`]). Imports nothing else from this crate.

pub mod gait;
pub mod robot;

pub use gait::{Gait, Wave};
pub use robot::{Body, Disc, Robot, Segment};
