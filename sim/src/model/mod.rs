//! Models of the collision built on the experiments: the self-propelled particle model of a
//! head-post collision ([`particle`], SPEC §8), and the remapping of a row's collision states
//! onto a single post's ([`remap`], SPEC §9).

pub mod particle;
pub mod remap;
