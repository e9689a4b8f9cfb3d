//! The ensemble's statistics (`docs/measurements.md`), computed on demand from the kept
//! [`Summary`]s: class fractions, quantiles with bootstrap intervals, histograms, correlations
//! and fits, and the paper's placement-noise model.

use super::ensemble::{Ensemble, Summary};
use super::measure;
use super::trial::Interaction;
use crate::stats::{Estimate, Histogram, LineFit, Stream, bootstrap_quantile, fit, pearson};
use serde::{Deserialize, Serialize};

/// Counts per interaction class, with attractive turns among them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassCount {
    /// Trials in the class.
    pub trials: usize,
    /// Of which turned toward the side touched.
    pub attractive: usize,
}

/// The ensemble's statistics (`docs/measurements.md`). Angles in rad, times in s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Statistics {
    /// Trials added.
    pub trials: usize,
    /// Trials counted (measured and physical).
    pub used: usize,
    /// Trials that failed, by reason.
    pub failed: usize,
    /// Trials flagged unphysical.
    pub unphysical: usize,
    /// No segment touched.
    pub none: ClassCount,
    /// The head touched.
    pub head: ClassCount,
    /// Only body segments touched.
    pub body_only: ClassCount,
    /// 70th percentile of |theta|, the paper's spread.
    pub theta_70: Option<Estimate>,
    /// 15th percentile of theta.
    pub theta_15: Option<Estimate>,
    /// 85th percentile of theta.
    pub theta_85: Option<Estimate>,
    /// 70th percentile of tau_max over head trials.
    pub tau_max_70: Option<Estimate>,
    /// 85th percentile of the reflected phi over head trials.
    pub phi_85: Option<Estimate>,
    /// 70th percentile of |theta| over head trials only (the population the paper's
    /// tau_max,70 panel uses); [`Self::theta_70`] is over every counted trial.
    #[serde(default)]
    pub theta_70_head: Option<Estimate>,
    /// The tail of |theta| over every counted trial: its 90th percentile.
    #[serde(default)]
    pub theta_90: Option<Estimate>,
    /// ... and its 95th.
    #[serde(default)]
    pub theta_95: Option<Estimate>,
    /// theta of every counted trial, 2-degree bins over ±60 degrees.
    pub theta_all: Histogram,
    /// theta of head trials that hit a post's left side.
    pub theta_head_left: Histogram,
    /// theta of head trials that hit a post's right side.
    pub theta_head_right: Histogram,
    /// theta of body-only trials.
    pub theta_body_only: Histogram,
    /// tau_max of head trials, 0.1 s bins over 0 to 5 s.
    pub tau_max: Histogram,
    /// Reflected phi of head trials, 5-degree bins over [-90, 90] degrees.
    pub phi: Histogram,
    /// |theta| against omega tau_max, over head trials.
    pub theta_vs_omega_tau: Option<LineFit>,
    /// Pearson correlation of |theta| with t_transit, tau_body and tau_max, over touching
    /// trials.
    pub correlation_transit: Option<f64>,
    /// See [`Self::correlation_transit`].
    pub correlation_tau_body: Option<f64>,
    /// See [`Self::correlation_transit`].
    pub correlation_tau_max: Option<f64>,
    /// `(eta, phi, omega tau)` at the start of every head trial's longest contact, left-side
    /// states reflected onto the right ([`measure::reflect_state`]).
    pub collision_states: Vec<[f64; 3]>,
    /// Fraction of counted trials with at least one head collision.
    pub head_fraction: f64,
    /// Of those, the fraction with two or more.
    pub multiple_head_fraction: f64,
}

/// The paper's experimental placement error: heading errors Gaussian with mean 0.4 degrees and
/// standard deviation 2.4 degrees.
pub const PLACEMENT_NOISE_DEG: (f64, f64) = (0.4, 2.4);

/// The theta histogram with the paper's placement noise: each angle jittered by the placement
/// error, the whole set resampled `resamples` times (10,000 in the paper), counts averaged.
pub fn noisy_theta_histogram(
    thetas: &[f64],
    resamples: usize,
    stream: &mut Stream,
    lo: f64,
    hi: f64,
    bins: usize,
) -> Histogram {
    let (mean, sd) = (
        PLACEMENT_NOISE_DEG.0.to_radians(),
        PLACEMENT_NOISE_DEG.1.to_radians(),
    );
    let mut total = Histogram::of(std::iter::empty(), lo, hi, bins);
    for _ in 0..resamples.max(1) {
        let h = Histogram::of(
            thetas.iter().map(|t| t + mean + sd * stream.normal()),
            lo,
            hi,
            bins,
        );
        for (a, b) in total.counts.iter_mut().zip(&h.counts) {
            *a += b;
        }
    }
    for c in &mut total.counts {
        *c /= resamples.max(1) as f64;
    }
    total
}

impl Ensemble {
    /// The ensemble's [`Statistics`], with bootstrap intervals from `seed`.
    pub fn statistics(&self, omega: f64, seed: u64) -> Statistics {
        Statistics::of(self, omega, seed)
    }
}

impl Statistics {
    /// The fractions of counted trials with no contact, a head contact and a body-only
    /// contact; `None` if no trial counted.
    pub fn class_fractions(&self) -> Option<[f64; 3]> {
        let used = self.used as f64;
        (self.used > 0)
            .then(|| [self.none, self.head, self.body_only].map(|c| c.trials as f64 / used))
    }

    /// The statistics of `ensemble`, with bootstrap intervals from `seed`; `omega` is the
    /// gait's angular frequency, rad/s (for `omega tau`).
    pub fn of(ensemble: &Ensemble, omega: f64, seed: u64) -> Self {
        let mut stream = Stream::new(seed);
        let used: Vec<&Summary> = ensemble.used().collect();
        let count = |class: Interaction| ClassCount {
            trials: used.iter().filter(|t| t.interaction == class).count(),
            attractive: used
                .iter()
                .filter(|t| t.interaction == class && t.attractive)
                .count(),
        };
        let thetas: Vec<f64> = used.iter().map(|t| t.theta).collect();
        let abs: Vec<f64> = thetas.iter().map(|t| t.abs()).collect();
        let head: Vec<&&Summary> = used
            .iter()
            .filter(|t| t.interaction == Interaction::Head)
            .collect();
        let touching: Vec<&&Summary> = used
            .iter()
            .filter(|t| t.interaction != Interaction::None)
            .collect();
        let deg = std::f64::consts::PI / 180.0;
        let theta_hist = |filter: &dyn Fn(&Summary) -> bool| {
            Histogram::of(
                used.iter().filter(|t| filter(t)).map(|t| t.theta),
                -60.0 * deg,
                60.0 * deg,
                60,
            )
        };
        let tau: Vec<f64> = head.iter().map(|t| t.tau_max).collect();
        let head_abs: Vec<f64> = head.iter().map(|t| t.theta.abs()).collect();
        let phis: Vec<f64> = head
            .iter()
            .filter_map(|t| t.phi)
            .map(measure::reflect_phi)
            .collect();
        let column = |f: &dyn Fn(&Summary) -> f64, set: &[&&Summary]| -> Vec<f64> {
            set.iter().map(|t| f(t)).collect()
        };
        let touching_abs = column(&|t| t.theta.abs(), &touching);
        let with_two = head.iter().filter(|t| t.head_contacts >= 2).count();
        Self {
            trials: ensemble.trials.len(),
            used: used.len(),
            failed: ensemble
                .trials
                .iter()
                .filter(|t| t.failure.is_some())
                .count(),
            unphysical: ensemble.trials.iter().filter(|t| t.unphysical).count(),
            none: count(Interaction::None),
            head: count(Interaction::Head),
            body_only: count(Interaction::BodyOnly),
            theta_70: bootstrap_quantile(&abs, 0.70, &mut stream),
            theta_15: bootstrap_quantile(&thetas, 0.15, &mut stream),
            theta_85: bootstrap_quantile(&thetas, 0.85, &mut stream),
            tau_max_70: bootstrap_quantile(&tau, 0.70, &mut stream),
            phi_85: bootstrap_quantile(&phis, 0.85, &mut stream),
            // Drawn last from the stream, so that the estimates above keep their values.
            theta_70_head: bootstrap_quantile(&head_abs, 0.70, &mut stream),
            theta_90: bootstrap_quantile(&abs, 0.90, &mut stream),
            theta_95: bootstrap_quantile(&abs, 0.95, &mut stream),
            theta_all: theta_hist(&|_| true),
            theta_head_left: theta_hist(&|t| t.interaction == Interaction::Head && t.side < 0),
            theta_head_right: theta_hist(&|t| t.interaction == Interaction::Head && t.side > 0),
            theta_body_only: theta_hist(&|t| t.interaction == Interaction::BodyOnly),
            tau_max: Histogram::of(tau.iter().copied(), 0.0, 5.0, 50),
            phi: Histogram::of(phis.iter().copied(), -90.0 * deg, 90.0 * deg, 36),
            theta_vs_omega_tau: fit(
                &column(&|t| omega * t.tau_max, &head),
                &column(&|t| t.theta.abs(), &head),
            ),
            correlation_transit: pearson(&column(&|t| t.t_transit, &touching), &touching_abs),
            correlation_tau_body: pearson(&column(&|t| t.tau_body, &touching), &touching_abs),
            correlation_tau_max: pearson(&column(&|t| t.tau_max, &touching), &touching_abs),
            collision_states: head
                .iter()
                .filter_map(|t| {
                    let (eta, phi) = measure::reflect_state(t.eta?, t.phi?);
                    Some([eta, phi, omega * t.tau_max])
                })
                .collect(),
            head_fraction: head.len() as f64 / used.len().max(1) as f64,
            multiple_head_fraction: with_two as f64 / head.len().max(1) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(index: u64, theta: f64, interaction: Interaction) -> Summary {
        Summary {
            index,
            start: glam::DVec2::ZERO,
            failure: None,
            theta,
            interaction,
            side: 0,
            attractive: false,
            tau_max: if interaction == Interaction::Head {
                1.0
            } else {
                0.0
            },
            tau_second: 0.0,
            head_contacts: usize::from(interaction == Interaction::Head),
            tau_body: 0.0,
            t_transit: 0.0,
            phi: None,
            eta: None,
            unphysical: false,
            contact: None,
            post: None,
            alpha: None,
            gamma: None,
        }
    }

    #[test]
    fn theta_70_over_head_trials_leaves_the_others_out() {
        let mut ensemble = Ensemble::new(crate::experiment::MapGrid::default());
        // 100 trials with no contact and no turn, 101 head trials turned 0 to 100 mrad.
        for i in 0..100 {
            ensemble.add_parts(summary(i, 0.0, Interaction::None), &[]);
        }
        for k in 0..=100u64 {
            let theta = k as f64 * 1e-3 * if k % 2 == 0 { 1.0 } else { -1.0 };
            ensemble.add_parts(summary(100 + k, theta, Interaction::Head), &[]);
        }
        let stats = ensemble.statistics(1.0, 1);
        let head = stats.theta_70_head.expect("enough head trials");
        assert!((head.value - 0.070).abs() < 1e-12, "{head:?}");
        let all = stats.theta_70.expect("enough trials");
        // Over all 201 trials the 70th percentile falls among the head trials' lower turns.
        assert!(all.value < head.value - 0.02, "{all:?} vs {head:?}");
    }

    #[test]
    fn placement_noise_widens_a_sharp_distribution() {
        let thetas = vec![0.0; 200];
        let mut stream = Stream::new(5);
        let deg = std::f64::consts::PI / 180.0;
        let h = noisy_theta_histogram(&thetas, 100, &mut stream, -10.0 * deg, 10.0 * deg, 20);
        let total: f64 = h.counts.iter().sum();
        assert!((total - 200.0).abs() < 1.0, "{total}");
        // Mean 0.4 degrees, sd 2.4: about 16 % of the mass lies beyond 2.8 degrees.
        let beyond: f64 = h
            .edges
            .windows(2)
            .zip(&h.counts)
            .filter(|(e, _)| e[0] >= 3.0 * deg)
            .map(|(_, c)| c)
            .sum();
        assert!(beyond > 0.05 * 200.0 && beyond < 0.25 * 200.0, "{beyond}");
    }
}
