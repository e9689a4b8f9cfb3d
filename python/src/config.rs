//! The configuration from Python: JSON text in the format the app exports and `scatter
//! --config` reads, checked by [`sim::Config::from_json`], so that a bad value raises
//! `ValueError` with the message `scatter` prints.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sim::experiment::other_kind::OtherKind;
use sim::{Config, SimError};

/// A `ValueError` with `error`'s message: a configuration's, or one about a value passed
/// beside it.
pub fn value_error(error: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// A simulation error: `ValueError` for a value out of range, `RuntimeError` when the physics
/// blew up.
pub fn sim_error(error: SimError) -> PyErr {
    match error {
        SimError::Invalid(_) => value_error(error),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// Parses and checks `text`.
pub fn parse(text: &str) -> PyResult<Config> {
    Config::from_json(text).map_err(value_error)
}

/// Parses `text`, sets the run's size and seed where given, and checks the result.
pub fn with_run(text: &str, trials: Option<u64>, seed: Option<u64>) -> PyResult<Config> {
    let mut config = parse(text)?;
    config.trials = trials.unwrap_or(config.trials);
    config.seed = seed.unwrap_or(config.seed);
    config.validate().map_err(value_error)?;
    Ok(config)
}

/// The most worker threads a run may ask for.
const MAX_THREADS: usize = 1024;

/// Worker threads: 1 to [`MAX_THREADS`], if given.
pub fn threads(threads: Option<usize>) -> PyResult<Option<usize>> {
    match threads {
        Some(0) => Err(value_error("threads must be at least 1")),
        Some(n) if n > MAX_THREADS => Err(value_error(format!(
            "threads must be at most {MAX_THREADS}, got {n}"
        ))),
        other => Ok(other),
    }
}

/// The configuration `config` (JSON text) checked and written out in full, every default
/// filled in: what the functions of this package run. Raises ValueError with the reason if
/// it is not a valid configuration.
#[pyfunction]
pub fn normalise(config: &str) -> PyResult<String> {
    Ok(parse(config)?.to_json())
}

/// A second kind of robot: its amplitude (rad), frequency (Hz), waves, body's name and
/// segments, each None for the first kind's.
pub type Other = (
    Option<f64>,
    Option<f64>,
    Option<f64>,
    Option<String>,
    Option<usize>,
);

/// The second kind `other` asks for, its body's name checked.
pub fn other_kind(other: Other) -> PyResult<OtherKind> {
    let (amplitude, frequency, waves, body, segments) = other;
    let body = body
        .map(|name| {
            sim::Body::from_name(&name)
                .ok_or_else(|| value_error(format!("no body {name:?}: paper or robot")))
        })
        .transpose()?;
    Ok(OtherKind {
        amplitude,
        frequency,
        waves,
        body,
        segments,
    })
}
