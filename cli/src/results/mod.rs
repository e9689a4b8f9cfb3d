//! What a run holds once it is done, as its JSON files have it: an ensemble's files (written
//! and read back), a sweep's points and groups, a study of bodies' points, a field's
//! densities, and a crowd's. The subcommands fill
//! them and the figures draw them.

pub mod bodies;
pub mod crowd;
pub mod ensemble;
pub mod field;
pub mod sweep;
