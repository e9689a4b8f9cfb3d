//! The world the body moves in: the ground media ([`ground`]) and the posts ([`posts`]).
//! Imports nothing else from this crate.

pub mod ground;
pub mod posts;

pub use ground::{GroundModel, Medium, Resistance, VISCOUS_REFERENCE_SPEED};
pub use posts::{POST_RADIUS, Post, PostLayout};
