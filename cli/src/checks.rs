//! The values only the command line has, checked in one place.
//!
//! Every value with a counterpart in [`sim::Config`] (the physics, the time cap, the number of
//! trials, the seed) is checked by [`sim::Config::validate`] instead (see
//! `physics_args`), so that the command line and a configuration file accept the same
//! values. What is left has no place in a configuration: how long a free run lasts, how fine
//! the particle model's map is, how many threads run, how many trials a sweep point may have,
//! which trial of a grid to run.

use anyhow::{Result, ensure};
use std::fmt::Display;
use std::ops::RangeInclusive;

/// Simulated duration of a free run, s: long enough to measure seven cycles.
const DURATION: RangeInclusive<f64> = 14.0..=600.0;
/// Columns or rows of the particle model's map.
const BINS: RangeInclusive<usize> = 4..=4000;
/// Trials per sweep point: two at least, for its statistics.
const SWEEP_TRIALS: RangeInclusive<u64> = 2..=100_000;

/// `value` of `flag` if it is in `range` (NaN never is), or a message naming both.
fn within<T: PartialOrd + Display + Copy>(
    flag: &str,
    value: T,
    range: &RangeInclusive<T>,
    unit: &str,
) -> Result<T> {
    ensure!(
        range.contains(&value),
        "{flag} must be {} to {}{unit}, got {value}",
        range.start(),
        range.end()
    );
    Ok(value)
}

/// `--duration` of a free run, s.
pub fn duration(value: f64) -> Result<f64> {
    within("--duration", value, &DURATION, " s")
}

/// `--eta-bins` or `--phi-bins` (named by `flag`) of the particle model's map.
pub fn bins(flag: &str, value: usize) -> Result<usize> {
    within(flag, value, &BINS, "")
}

/// `--trials` per point of a sweep.
pub fn sweep_trials(value: u64) -> Result<u64> {
    within("--trials", value, &SWEEP_TRIALS, "")
}

/// `--threads`: at least one, if given.
pub fn threads(value: Option<usize>) -> Result<Option<usize>> {
    ensure!(value != Some(0), "--threads must be at least 1");
    Ok(value)
}

/// `--index` of a trial: on a grid, one of its `trials` places.
pub fn grid_index(index: u64, trials: u64, grid: bool) -> Result<u64> {
    ensure!(
        !grid || index < trials,
        "--index {index} is outside a grid of {trials}"
    );
    Ok(index)
}
