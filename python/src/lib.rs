//! The native half of the Python package `snake_scatter` (`snake_scatter._native`): the
//! simulation's trials, ensembles, fields, particle model, tracked runs, pairs and crowds of robots, called from
//! Python with a configuration in the format the app and the command line share.
//!
//! Each function takes the configuration as JSON text and returns JSON text for what is
//! structured (the same documents `scatter` writes) and little-endian `bytes` for arrays, which
//! the Python half turns into dicts and NumPy arrays (`python/snake_scatter/`). So this crate
//! needs neither NumPy's headers nor pandas, and its results are `scatter`'s bits.
//!
//! Long runs release the interpreter's lock, report progress to a callback and stop at Ctrl-C
//! (`runner.rs`).

mod arrays;
mod config;
mod crowd;
mod ensemble;
mod field;
mod model;
mod pair;
mod runner;
mod simulation;
mod track;

use pyo3::prelude::*;

/// The module `snake_scatter._native`.
#[pymodule(name = "_native")]
mod native {
    #[pymodule_export]
    use super::config::normalise;
    #[pymodule_export]
    use super::crowd::crowd;
    #[pymodule_export]
    use super::ensemble::{ensemble, interval_fit, inverse_gap_fit, trial};
    #[pymodule_export]
    use super::field::field;
    #[pymodule_export]
    use super::model::model;
    #[pymodule_export]
    use super::pair::pair;
    #[pymodule_export]
    use super::simulation::Simulation;
    #[pymodule_export]
    use super::track::track;
}
