//! What `scatter crowd` holds once it is done, as `crowd.json` has it: per crowd, the means
//! over its runs and the runs themselves.

use serde::Serialize;
use sim::experiment::arena::ArenaRecord;

/// A mean over runs and its standard error (none under two runs).
#[derive(Clone, Copy, Serialize)]
pub struct Mean {
    /// The mean.
    pub mean: f64,
    /// Its standard error.
    pub error: Option<f64>,
}

impl Mean {
    pub fn of(values: impl Iterator<Item = f64>) -> Option<Self> {
        let values: Vec<f64> = values.collect();
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let error = (values.len() > 1).then(|| {
            let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
            (var / n).sqrt()
        });
        Some(Self { mean, error })
    }
}

/// One crowd's runs and their means.
#[derive(Serialize)]
pub struct Density {
    /// Robots.
    pub robots: usize,
    /// The fraction of the floor their bodies cover.
    pub area_fraction: f64,
    /// Collisions with other robots per robot per metre, 1/m.
    pub collisions_per_metre: Option<Mean>,
    /// The mean free path, m: every run's advance over every run's collisions (none without
    /// any).
    pub mean_free_path: Option<f64>,
    /// The heading's squared turn per metre away from the walls, rad^2/m.
    pub turn_per_metre: Option<Mean>,
    /// The dilute limit's turn per metre at the measured collision rate, rad^2/m.
    pub dilute_turn_per_metre: Option<f64>,
    /// The heading's autocorrelation at lags of 1, 2, ... gait periods.
    pub autocorrelation: Vec<Mean>,
    /// The polar order.
    pub polar_order: Option<Mean>,
    /// The fraction of robots ever jammed.
    pub jammed: Option<Mean>,
    /// Each run's record.
    pub runs: Vec<ArenaRecord>,
}
