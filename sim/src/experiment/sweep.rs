//! Sweeps (`docs/measurements.md`, "Sweeps"): theta_70 against the gap `d` with the fit
//! `theta_70 = (180/pi) D/d` and its 95 % prediction band, `D` against `2 l sin(zeta_max)`, and
//! the collapse of `theta_70 / zeta_max` against `omega tau_max,70`.
//!
//! This module holds the statistics; running the ensembles is the caller's (the CLI runs them
//! on every core).

use crate::physics::Servos;
use crate::stats::{Estimate, t_975};
use serde::{Deserialize, Serialize};

/// One ensemble of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// `zeta_max`, rad.
    pub amplitude: f64,
    /// `f`, Hz.
    pub frequency: f64,
    /// Gap between post surfaces in a five-post row, m; `None` for a single post.
    pub gap: Option<f64>,
    /// Trials counted.
    pub used: usize,
    /// theta_70, rad, with its bootstrap interval.
    pub theta_70: Option<Estimate>,
    /// tau_max,70 over head trials, s.
    pub tau_max_70: Option<Estimate>,
    /// theta_70 over head trials only, rad, with its bootstrap interval.
    #[serde(default)]
    pub theta_70_head: Option<Estimate>,
    /// phi_85, the 85th percentile of the reflected impact location, rad.
    #[serde(default)]
    pub phi_85: Option<Estimate>,
    /// The compliant engine's servos, for a sweep over them; `None`: the base set-up's engine.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servos: Option<Servos>,
    /// The fractions of the counted trials with no contact, a head contact and body contact
    /// only, in that order (absent from sweeps written before they were kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub classes: Option<[f64; 3]>,
}

/// Which trials a sweep's theta_70 is taken over.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Population {
    /// Every counted trial, as the paper's theta_q (a percentile of |theta|) counts them.
    #[default]
    All,
    /// Only trials with a head-post collision, as the paper's tau_max,70 panel counts them.
    Head,
}

impl SweepPoint {
    /// theta_70 over `population`.
    pub fn theta_70_of(&self, population: Population) -> Option<Estimate> {
        match population {
            Population::All => self.theta_70,
            Population::Head => self.theta_70_head,
        }
    }
}

/// The fit `theta_70 = D / d` (theta in rad), through the origin in `1/d`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InverseGapFit {
    /// `D`, m.
    pub d: f64,
    /// 95 % confidence interval on `D`, m.
    pub d_interval: (f64, f64),
    /// Residual standard deviation, rad.
    pub residual_sd: f64,
    /// Points fitted.
    pub n: usize,
    /// Sum of `1/d^2` over the points, 1/m^2 (for the prediction band).
    pub sum_inverse_square: f64,
}

impl InverseGapFit {
    /// Fits `(gap m, theta_70 rad)` points. Needs two or more.
    pub fn of(points: &[(f64, f64)]) -> Option<Self> {
        let n = points.len();
        if n < 2 {
            return None;
        }
        let sxx: f64 = points.iter().map(|(g, _)| (1.0 / g).powi(2)).sum();
        let sxy: f64 = points.iter().map(|(g, y)| y / g).sum();
        let d = sxy / sxx;
        let ss: f64 = points.iter().map(|(g, y)| (y - d / g).powi(2)).sum();
        let residual_sd = (ss / (n - 1) as f64).sqrt();
        let half = t_975(n - 1) * residual_sd / sxx.sqrt();
        Some(Self {
            d,
            d_interval: (d - half, d + half),
            residual_sd,
            n,
            sum_inverse_square: sxx,
        })
    }

    /// The fitted theta_70 (rad) at `gap` (m), and its 95 % prediction band `(low, high)`.
    pub fn predict(&self, gap: f64) -> (f64, f64, f64) {
        let x = 1.0 / gap;
        let y = self.d * x;
        let half =
            t_975(self.n - 1) * self.residual_sd * (1.0 + x * x / self.sum_inverse_square).sqrt();
        (y, y - half, y + half)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_inverse_law_fits_exactly() {
        let points: Vec<(f64, f64)> = [0.04, 0.057, 0.069, 0.09, 0.12]
            .iter()
            .map(|&g| (g, 0.012 / g))
            .collect();
        let Some(fit) = InverseGapFit::of(&points) else {
            panic!("enough points");
        };
        assert!((fit.d - 0.012).abs() < 1e-12);
        assert!(fit.residual_sd < 1e-12);
        let (y, lo, hi) = fit.predict(0.1);
        assert!((y - 0.12).abs() < 1e-12 && hi - lo < 1e-9);
    }

    #[test]
    fn noisy_points_get_a_band_that_covers_them() {
        let points: Vec<(f64, f64)> = [0.04, 0.05, 0.057, 0.069, 0.09, 0.12, 0.16, 0.2]
            .iter()
            .enumerate()
            .map(|(i, &g)| (g, 0.012 / g * (1.0 + if i % 2 == 0 { 0.05 } else { -0.05 })))
            .collect();
        let Some(fit) = InverseGapFit::of(&points) else {
            panic!("enough points");
        };
        assert!(
            fit.d_interval.0 < 0.012 && 0.012 < fit.d_interval.1,
            "{fit:?}"
        );
        for (g, y) in &points {
            let (_, lo, hi) = fit.predict(*g);
            assert!(lo <= *y && *y <= hi, "{g}: {y} outside [{lo}, {hi}]");
        }
        assert!((t_975(10) - 2.228).abs() < 1e-9);
    }
}
