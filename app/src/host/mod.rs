//! The lab and its host (the browser page or the desktop window): how it starts, set-ups in
//! links, sharing and exporting files, and window snapshots.

pub mod link;
pub mod share;
pub(crate) mod snapshot;
pub(crate) mod startup;
