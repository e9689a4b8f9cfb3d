//! The subcommands, one module each: its options (a `clap` [`Args`](clap::Args) struct named
//! `Args`) and its `run`.

pub mod bodies;
pub mod compare;
pub mod crowd;
pub mod design;
pub mod ensemble;
pub mod field;
pub mod free;
pub mod merge;
pub mod model;
pub mod pair;
pub mod remap;
pub mod sweep;
pub mod track;
pub mod trial;
