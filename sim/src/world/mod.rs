//! The world the body moves in: the ground media ([`ground`]), the posts ([`posts`]), their
//! layouts ([`layout`]), the fields of posts ([`fields`]: lattices, rows, random fields), and
//! a grid for finding the posts near a point ([`grid`]), and vector lengths with the machine's
//! square root ([`vector`]).
//! Imports only [`crate::stats`] from this crate.

pub mod fields;
pub mod grid;
pub mod ground;
pub mod layout;
pub mod posts;
pub mod vector;

pub use fields::{Density, Lattice, LatticeKind, RandomField, Rows};
pub use grid::PostGrid;
pub use ground::{GroundModel, Medium, Resistance, VISCOUS_REFERENCE_SPEED};
pub use layout::PostLayout;
pub use posts::{POST_RADIUS, Post};
