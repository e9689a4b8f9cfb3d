//! Models of the collision built on the experiments: the self-propelled particle model of a
//! head-post collision ([`particle`]) on what the head meets ([`surface`]: a post's disc or
//! an obstacle's convex outline), with its map of collision states ([`state_map`]), and the
//! remapping of a row's collision states onto a single post's ([`remap`]). `docs/particle-model.md` describes both and tests them against the
//! simulation.

pub mod particle;
pub mod remap;
pub mod state_map;
pub mod surface;
