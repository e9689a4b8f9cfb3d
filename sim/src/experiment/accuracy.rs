//! How far a trial's measures move when the integration changes: the same trials (the same
//! set-up and head starts) run two ways, compared trial by trial against a reference run at a
//! fine step (`docs/physics.md`, "Accuracy against a fine step").
//!
//! The bound each change to the integration is held to: over the trials, the median
//! `|delta theta|` at most 0.3 degrees and its 95th percentile at most 1 degree; the first head
//! contact `t0`, `tau_max` and `t_transit` within one step of the reference; and each trial's
//! interaction class unchanged in at least 99 % of trials.

use super::recording::{Interaction, Measures};
use super::trial::TrialRecord;
use serde::{Deserialize, Serialize};

/// The measures of one trial that the bound compares.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// Scattering angle, rad.
    pub theta: f64,
    /// Start of the first head contact, s; `None` without one.
    pub t0: Option<f64>,
    /// Longest head contact, s.
    pub tau_max: f64,
    /// Transit time through the row, s.
    pub t_transit: f64,
    /// Which parts touched.
    pub interaction: Interaction,
}

impl Figures {
    /// The figures of a measured trial.
    pub fn of(measures: &Measures) -> Self {
        Self {
            theta: measures.theta,
            t0: measures.head_windows.first().map(|w| w.start),
            tau_max: measures.tau_max,
            t_transit: measures.t_transit,
            interaction: measures.interaction,
        }
    }

    /// The figures of a trial record, if it was measured.
    pub fn of_record(record: &TrialRecord) -> Option<Self> {
        record.outcome.as_ref().ok().map(Self::of)
    }
}

/// The bound: the limits of [`Accuracy::within_bound`].
pub const MEDIAN_THETA_DEG: f64 = 0.3;
/// See [`MEDIAN_THETA_DEG`].
pub const P95_THETA_DEG: f64 = 1.0;
/// See [`MEDIAN_THETA_DEG`].
pub const SAME_CLASS: f64 = 0.99;

/// A candidate's trials against the reference's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Accuracy {
    /// Trials both runs measured.
    pub trials: usize,
    /// Trials only one of them measured (a failure in the other).
    pub unmatched: usize,
    /// `|delta theta|`, degrees: median, 95th percentile and largest.
    pub theta_median_deg: f64,
    /// See [`Self::theta_median_deg`].
    pub theta_p95_deg: f64,
    /// See [`Self::theta_median_deg`].
    pub theta_max_deg: f64,
    /// Of the trials with a head contact in both, the share whose `t0` is within a step.
    pub t0_within_step: f64,
    /// Of the trials with a head contact in both, the share whose `tau_max` is within a step.
    pub tau_max_within_step: f64,
    /// Of all trials, the share whose `t_transit` is within a step.
    pub t_transit_within_step: f64,
    /// Of all trials, the share with the same interaction class.
    pub same_class: f64,
    /// The median `|delta t0|`, `|delta tau_max|` (trials with a head contact in both) and
    /// `|delta t_transit|`, s.
    pub t0_median: f64,
    /// See [`Self::t0_median`].
    pub tau_max_median: f64,
    /// See [`Self::t0_median`].
    pub t_transit_median: f64,
    /// The step the timings are held to, s.
    pub step: f64,
}

impl Accuracy {
    /// Compares `candidate` with `reference`, trial by trial (the same trials in the same order;
    /// `None` where a trial was not measured), holding timings to `step` s.
    pub fn compare(
        candidate: &[Option<Figures>],
        reference: &[Option<Figures>],
        step: f64,
    ) -> Self {
        let pairs: Vec<(Figures, Figures)> = candidate
            .iter()
            .zip(reference)
            .filter_map(|(c, r)| Some(((*c)?, (*r)?)))
            .collect();
        let unmatched = candidate
            .iter()
            .zip(reference)
            .filter(|(c, r)| c.is_some() != r.is_some())
            .count()
            + candidate.len().abs_diff(reference.len());
        let mut dtheta: Vec<f64> = pairs
            .iter()
            .map(|(c, r)| (c.theta - r.theta).abs().to_degrees())
            .collect();
        dtheta.sort_by(f64::total_cmp);
        let quantile = |q: f64| crate::stats::quantile(&dtheta, q);
        // A hair over a step, for the rounding of times that are whole numbers of steps.
        let within = |a: f64, b: f64| (a - b).abs() <= step * (1.0 + 1e-6);
        let share = |hits: usize, of: usize| {
            if of == 0 {
                1.0
            } else {
                hits as f64 / of as f64
            }
        };
        let both_head: Vec<(f64, f64, f64, f64)> = pairs
            .iter()
            .filter_map(|(c, r)| Some((c.t0?, r.t0?, c.tau_max, r.tau_max)))
            .collect();
        let t0_hits = both_head.iter().filter(|h| within(h.0, h.1)).count();
        let tau_hits = both_head.iter().filter(|h| within(h.2, h.3)).count();
        let transit_hits = pairs
            .iter()
            .filter(|(c, r)| within(c.t_transit, r.t_transit))
            .count();
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            crate::stats::quantile(&v, 0.5)
        };
        let t0_median = median(both_head.iter().map(|h| (h.0 - h.1).abs()).collect());
        let tau_max_median = median(both_head.iter().map(|h| (h.2 - h.3).abs()).collect());
        let t_transit_median = median(
            pairs
                .iter()
                .map(|(c, r)| (c.t_transit - r.t_transit).abs())
                .collect(),
        );
        let same = pairs
            .iter()
            .filter(|(c, r)| c.interaction == r.interaction)
            .count();
        Self {
            trials: pairs.len(),
            unmatched,
            theta_median_deg: quantile(0.5),
            theta_p95_deg: quantile(0.95),
            theta_max_deg: dtheta.last().copied().unwrap_or(f64::NAN),
            t0_within_step: share(t0_hits, both_head.len()),
            tau_max_within_step: share(tau_hits, both_head.len()),
            t_transit_within_step: share(transit_hits, pairs.len()),
            same_class: share(same, pairs.len()),
            t0_median,
            tau_max_median,
            t_transit_median,
            step,
        }
    }

    /// Whether theta and the classes are within the bound (the timings are reported beside
    /// it, as shares within a step).
    pub fn within_bound(&self) -> bool {
        self.unmatched == 0
            && self.theta_median_deg <= MEDIAN_THETA_DEG
            && self.theta_p95_deg <= P95_THETA_DEG
            && self.same_class >= SAME_CLASS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(theta_deg: f64, t0: Option<f64>, interaction: Interaction) -> Option<Figures> {
        Some(Figures {
            theta: theta_deg.to_radians(),
            t0,
            tau_max: 1.0,
            t_transit: 9.0,
            interaction,
        })
    }

    #[test]
    fn the_same_trials_compare_as_exact() {
        let trials = vec![
            figures(5.0, Some(3.0), Interaction::Head),
            figures(-2.0, None, Interaction::BodyOnly),
            None,
        ];
        let a = Accuracy::compare(&trials, &trials, 1.0 / 120.0);
        assert_eq!((a.trials, a.unmatched), (2, 0));
        assert_eq!(a.theta_max_deg, 0.0);
        assert_eq!((a.t0_within_step, a.same_class), (1.0, 1.0));
        assert!(a.within_bound());
    }

    #[test]
    fn a_turn_off_by_a_degree_or_a_changed_class_breaks_the_bound() {
        let reference: Vec<_> = (0..20)
            .map(|k| figures(k as f64, Some(3.0), Interaction::Head))
            .collect();
        // Two trials in twenty off by 2 degrees: the 95th percentile passes 1 degree.
        let mut moved = reference.clone();
        moved[7] = figures(9.0, Some(3.0), Interaction::Head);
        moved[8] = figures(6.0, Some(3.0), Interaction::Head);
        let a = Accuracy::compare(&moved, &reference, 1.0 / 120.0);
        assert!((a.theta_max_deg - 2.0).abs() < 1e-9, "{a:?}");
        assert!(a.theta_p95_deg > 1.0 && !a.within_bound(), "{a:?}");
        // A class changed in one trial of twenty: 95 % the same, under 99 %.
        let mut changed = reference.clone();
        changed[3] = figures(3.0, Some(3.0), Interaction::BodyOnly);
        let a = Accuracy::compare(&changed, &reference, 1.0 / 120.0);
        assert_eq!(a.same_class, 0.95);
        assert!(!a.within_bound());
        // A first contact two steps late.
        let mut late = reference.clone();
        late[0] = figures(0.0, Some(3.0 + 2.0 / 120.0), Interaction::Head);
        let a = Accuracy::compare(&late, &reference, 1.0 / 120.0);
        assert_eq!(a.t0_within_step, 0.95);
        // A trial one run failed to measure does not count as matched.
        let mut failed = reference.clone();
        failed[0] = None;
        assert_eq!(
            Accuracy::compare(&failed, &reference, 1.0 / 120.0).unmatched,
            1
        );
    }
}
