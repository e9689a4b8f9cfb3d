//! What a run holds once it is done, as its JSON files have it: an ensemble's files (written
//! and read back), a sweep's points and groups, a study of bodies' points, and a field's
//! densities. The subcommands fill
//! them and the figures draw them.

pub mod bodies;
pub mod ensemble;
pub mod field;
pub mod sweep;
