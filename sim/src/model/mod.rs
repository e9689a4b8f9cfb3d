//! Models of the collision built on the experiments: the self-propelled particle model of a
//! head-post collision ([`particle`]), and the remapping of a row's collision states onto a
//! single post's ([`remap`]). `docs/particle-model.md` describes both and tests them against
//! the simulation.

pub mod particle;
pub mod remap;
