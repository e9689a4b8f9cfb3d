//! Histograms over fixed, equal bins.

use serde::{Deserialize, Serialize};

/// A histogram over fixed bins.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    /// Bin edges, `counts.len() + 1` of them.
    pub edges: Vec<f64>,
    /// Counts per bin (values outside the edges are not counted).
    pub counts: Vec<f64>,
}

impl Histogram {
    /// Counts `values` into `bins` equal bins over `[lo, hi)`.
    pub fn of(values: impl IntoIterator<Item = f64>, lo: f64, hi: f64, bins: usize) -> Self {
        let width = (hi - lo) / bins as f64;
        let mut counts = vec![0.0; bins];
        for v in values {
            let b = ((v - lo) / width).floor();
            if b >= 0.0 && (b as usize) < bins {
                counts[b as usize] += 1.0;
            }
        }
        Self {
            edges: (0..=bins).map(|i| lo + width * i as f64).collect(),
            counts,
        }
    }
}
