//! Every figure and table file the subcommands write beside their JSON: one module a
//! subcommand (or a family of them), all drawn with the one SVG plot builder, [`plot`].

pub mod bodies;
pub mod compare;
pub mod compliance;
pub mod crowd;
pub mod design;
pub mod ensemble;
pub mod field;
pub mod model;
pub mod pair;
pub mod particle;
pub mod plot;
pub mod remap;
pub mod servo;
pub mod sweep;
pub mod track;
