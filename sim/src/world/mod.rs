//! The world the body moves in: the ground media ([`ground`]), the posts ([`posts`]),
//! obstacles of other shapes ([`obstacles`]), their layouts ([`layout`]), their images on a
//! periodic floor ([`periodic`]), the fields of posts ([`fields`]: lattices, rows, random fields), and
//! a grid for finding the posts near a point ([`grid`]), the geometry of obstacles' convex
//! outlines ([`polygon`]), vector lengths with the machine's
//! square root ([`vector`]), and the measured wheel law with its table for the
//! engines' steps ([`wheel_law`]).
//! Imports only [`crate::stats`] from this crate.

pub mod fields;
pub mod grid;
pub mod ground;
pub mod layout;
pub mod obstacles;
pub mod periodic;
pub mod polygon;
pub mod posts;
pub mod vector;
pub mod wheel_law;

pub use fields::{Density, Lattice, LatticeKind, RandomField, Rows};
pub use grid::PostGrid;
pub use ground::{GroundModel, Medium, Resistance, VISCOUS_REFERENCE_SPEED};
pub use layout::PostLayout;
pub use obstacles::{Obstacle, Shape};
pub use posts::{Give, POST_RADIUS, Post};
