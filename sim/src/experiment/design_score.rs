//! What a designed layout is scored by: the exit headings of the robots that crossed it
//! ([`super::design`]), read as the objective asks, in degrees (a gate's in percent), lower
//! better.
//!
//! - **Steer**: how far the mean exit heading is from a target angle, plus a hundredth of the
//!   headings' standard deviation as a tie-break.
//! - **Sort**: minus the separation of two gaits' mean exit headings.
//! - **Collimate**: the spread of the exit headings, their theta_70 about their mean (the
//!   angle either side of it within which 70 % of the measured trials leave).
//! - **Gate**: minus the percentage of robots that leave headed inside a window of headings,
//!   in percent rather than degrees.
//!
//! A trial that was not measured (timed out, trapped, left the arena) or was unphysical did not
//! leave with a heading. The mean and spread are over the trials that did; the others add 90
//! degrees times their share (for a gate they are robots outside the window). A layout with
//! fewer than two measured trials of a gait scores [`Objective::worst`], worse than any layout
//! that lets some through (a gate needs no measured trial: it counts them).

use super::design::PENALTY_PER_METRE;
use super::ensemble::Summary;
use super::trial::TrialRecord;
use crate::stats::quantile::{Estimate, bootstrap, quantile};
use crate::stats::random::Stream;
use serde::{Deserialize, Serialize};

/// What a lost trial costs, degrees, times the share of lost trials.
pub const LOST_DEGREES: f64 = 90.0;

/// The weight of the spread (degrees of standard deviation) in the steer objective.
const SPREAD_WEIGHT: f64 = 0.01;

/// The largest circular standard deviation [`Heading`] gives, degrees: `sqrt(-2 ln 1e-12)` rad.
const MOST_SPREAD_DEGREES: f64 = 426.0;

/// What a design is for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Objective {
    /// Send the robots off at `target` (rad, positive toward `+x`).
    Steer {
        /// The exit heading wanted, rad.
        target: f64,
    },
    /// Part two gaits' exit headings as far as possible.
    Sort,
    /// Send the robots off as nearly parallel as possible: the smallest theta_70 of the exit
    /// headings about their mean.
    Collimate,
    /// Send as many robots as possible off with a heading within `width / 2` of `target`
    /// (both rad).
    Gate {
        /// The window's middle, rad.
        target: f64,
        /// The window's width, rad.
        width: f64,
    },
}

impl Objective {
    /// How many gaits it needs.
    pub fn gaits(self) -> usize {
        match self {
            Self::Steer { .. } | Self::Collimate | Self::Gate { .. } => 1,
            Self::Sort => 2,
        }
    }

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Steer { .. } => "steer",
            Self::Sort => "sort",
            Self::Collimate => "collimate",
            Self::Gate { .. } => "gate",
        }
    }

    /// The unit of its scores: degrees, or percent of the robots for gate.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Steer { .. } | Self::Sort | Self::Collimate => "deg",
            Self::Gate { .. } => "%",
        }
    }

    /// The score of a layout with fewer than two measured trials of some gait (for a gate,
    /// with no trials at all): no worse
    /// score is possible with them (a steer misses by at most 180 degrees and its spread is
    /// at most some 426 degrees; a sort scores at most the lost trials' 90; a collimation
    /// at most 180 and the lost trials' 90; a gate at most 0, nobody in the window, so one
    /// percent more).
    pub fn worst(self) -> f64 {
        match self {
            Self::Steer { .. } => 180.0 + LOST_DEGREES + SPREAD_WEIGHT * MOST_SPREAD_DEGREES,
            Self::Sort => LOST_DEGREES,
            Self::Collimate => 180.0 + LOST_DEGREES,
            Self::Gate { .. } => 1.0,
        }
    }

    /// The side its exits are wanted on, for a search's start ([`super::design::Space::start`]): the
    /// target's for steer and gate, `+x` (1) for sort and collimate.
    pub fn side(self) -> f64 {
        match self {
            Self::Steer { target } | Self::Gate { target, .. } => target,
            Self::Sort | Self::Collimate => 1.0,
        }
    }

    /// A candidate layout's score: `measured` (its [`Self::score`]), or the worst without one,
    /// plus the penalty for the `shortfall` (m) of the smallest gap it breaks.
    pub fn penalised(self, measured: Option<f64>, shortfall: f64) -> f64 {
        measured.unwrap_or(self.worst()) + PENALTY_PER_METRE * shortfall
    }

    /// The score of `trials` (one list a gait, trial `i` of each from the same start), in the
    /// objective's unit, lower better; `None` without two measured trials of each gait (for a
    /// gate, without trials).
    pub fn score(self, trials: &[Vec<impl Exit>]) -> Option<f64> {
        self.of(&exits(trials))
    }

    /// [`Self::score`] with its bootstrap 95 % interval, the trials resampled by index (each
    /// index with all its gaits, as they started alike).
    pub fn estimate(self, trials: &[Vec<impl Exit>], seed: u64) -> Option<Estimate> {
        let rows = exits(trials);
        let mut stream = Stream::new(seed ^ 0x6465_7369_676e);
        bootstrap(&rows, &mut stream, |rows| {
            let picked: Vec<Vec<Option<f64>>> = rows.cloned().collect();
            self.of(&picked)
        })
    }

    /// The score of rows of exit headings (one row a trial index, one entry a gait).
    fn of(self, rows: &[Vec<Option<f64>>]) -> Option<f64> {
        if let Self::Gate { target, width } = self {
            return gate(rows, target, width);
        }
        let gaits = rows.first()?.len();
        let headings: Vec<Heading> = (0..gaits)
            .map(|k| Heading::of(rows.iter().map(|row| row[k])))
            .collect::<Option<_>>()?;
        let lost = headings.iter().map(|h| h.lost).sum::<f64>() / gaits as f64;
        let penalty = LOST_DEGREES * lost;
        Some(match (self, headings.as_slice()) {
            (Self::Steer { target }, [h, ..]) => {
                angle_between(h.mean, target).to_degrees().abs()
                    + SPREAD_WEIGHT * h.spread.to_degrees()
                    + penalty
            }
            (Self::Sort, [a, b, ..]) => -angle_between(a.mean, b.mean).to_degrees().abs() + penalty,
            (Self::Collimate, [h, ..]) => {
                let mut off: Vec<f64> = rows
                    .iter()
                    .filter_map(|row| row[0])
                    .map(|t| angle_between(t, h.mean).abs())
                    .collect();
                off.sort_by(f64::total_cmp);
                quantile(&off, 0.70).to_degrees() + penalty
            }
            _ => return None,
        })
    }
}

/// Whether a design's fresh-trial estimate beats every baseline's: it keeps the smallest gap
/// (within [`super::design::GAP_TOLERANCE`] of it, `shortfall` m short) and its interval lies
/// wholly below each baseline's. A baseline without an estimate let fewer than two robots
/// through, the worst score there is, which any design with one beats.
pub fn beats_every_baseline(
    design: Option<&Estimate>,
    baselines: &[Option<Estimate>],
    shortfall: f64,
) -> bool {
    shortfall <= super::design::GAP_TOLERANCE
        && design.is_some_and(|d| {
            baselines
                .iter()
                .all(|b| b.as_ref().is_none_or(|e| d.high < e.low))
        })
}

/// Minus the percentage of the first gait's `rows` headed within `width / 2` of `target`
/// (a lost trial is outside); `None` without rows.
fn gate(rows: &[Vec<Option<f64>>], target: f64, width: f64) -> Option<f64> {
    let inside = rows
        .iter()
        .filter(|row| {
            row.first()
                .copied()
                .flatten()
                .is_some_and(|t| angle_between(t, target).abs() <= width / 2.0)
        })
        .count();
    // 0 - x, not -x: no one inside is 0, not -0.
    (!rows.is_empty()).then(|| 0.0 - 100.0 * inside as f64 / rows.len() as f64)
}

/// The mean exit headings of `trials`, degrees, one a gait (`None` for a gait without two
/// measured trials).
pub fn mean_headings(trials: &[Vec<impl Exit>]) -> Vec<Option<f64>> {
    let rows = exits(trials);
    let gaits = rows.first().map_or(0, Vec::len);
    (0..gaits)
        .map(|k| Heading::of(rows.iter().map(|row| row[k])).map(|h| h.mean.to_degrees()))
        .collect()
}

/// How many trials of each gait left with no heading (not measured, or unphysical).
pub fn lost(trials: &[Vec<impl Exit>]) -> Vec<usize> {
    trials
        .iter()
        .map(|gait| gait.iter().filter(|r| r.exit().is_none()).count())
        .collect()
}

/// A gait's exit headings, summed up.
struct Heading {
    /// The circular mean, rad.
    mean: f64,
    /// The circular standard deviation, rad.
    spread: f64,
    /// The share of trials not measured.
    lost: f64,
}

impl Heading {
    fn of(thetas: impl Iterator<Item = Option<f64>>) -> Option<Self> {
        let (mut s, mut c, mut n, mut all) = (0.0, 0.0, 0usize, 0usize);
        for theta in thetas {
            all += 1;
            if let Some(t) = theta {
                s += t.sin();
                c += t.cos();
                n += 1;
            }
        }
        if n < 2 {
            return None;
        }
        let length = (s * s + c * c).sqrt() / n as f64;
        Some(Self {
            mean: s.atan2(c),
            spread: (-2.0 * length.clamp(1e-12, 1.0).ln()).sqrt(),
            lost: (all - n) as f64 / all as f64,
        })
    }
}

/// Each trial index's exit heading per gait, rad (`None` where the trial does not count).
fn exits(trials: &[Vec<impl Exit>]) -> Vec<Vec<Option<f64>>> {
    let n = trials.iter().map(Vec::len).min().unwrap_or(0);
    (0..n)
        .map(|i| trials.iter().map(|gait| gait[i].exit()).collect())
        .collect()
}

/// What a trial left with: a whole record, or the summary a worker sends back of one.
pub trait Exit {
    /// The trial's exit heading, rad, if it counts: measured and physical.
    fn exit(&self) -> Option<f64>;
}

impl Exit for TrialRecord {
    fn exit(&self) -> Option<f64> {
        match &self.outcome {
            Ok(m) if !m.unphysical => Some(m.theta),
            _ => None,
        }
    }
}

impl Exit for Summary {
    fn exit(&self) -> Option<f64> {
        (self.failure.is_none() && !self.unphysical).then_some(self.theta)
    }
}

/// `a - b`, wrapped into `(-pi, pi]`.
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::trial::{Failure, Interaction, Measures};
    use glam::DVec2;

    fn record(theta: Option<f64>) -> TrialRecord {
        TrialRecord {
            index: 0,
            start: DVec2::ZERO,
            outcome: theta.map_or(Err(Failure::TimedOut), |theta| {
                Ok(Measures {
                    theta,
                    interaction: Interaction::None,
                    side: 0,
                    attractive: false,
                    head_windows: Vec::new(),
                    tau_max: 0.0,
                    tau_second: 0.0,
                    tau_body: 0.0,
                    t_transit: 8.0,
                    phi: None,
                    eta: None,
                    alpha: None,
                    gamma: None,
                    post: None,
                    unphysical: false,
                    tracking: None,
                })
            }),
            path: Vec::new(),
            duration: 0.0,
        }
    }

    fn trials(thetas: &[Option<f64>]) -> Vec<TrialRecord> {
        thetas
            .iter()
            .map(|&t| record(t.map(f64::to_radians)))
            .collect()
    }

    #[test]
    fn steering_scores_the_miss_of_the_mean_and_charges_for_lost_trials() {
        let steer = Objective::Steer {
            target: 30f64.to_radians(),
        };
        let on = trials(&[Some(30.0), Some(30.0), Some(30.0), Some(30.0)]);
        assert!(steer.score(&[on]).expect("a score").abs() < 1e-9);
        let off = trials(&[Some(10.0), Some(10.0), Some(10.0), Some(10.0)]);
        assert!((steer.score(&[off]).expect("a score") - 20.0).abs() < 1e-6);
        let spread = trials(&[Some(20.0), Some(40.0), Some(20.0), Some(40.0)]);
        let score = steer.score(&[spread]).expect("a score");
        assert!(score > 0.05 && score < 0.2, "{score}");
        let lost = trials(&[Some(30.0), Some(30.0), Some(30.0), None]);
        assert!((steer.score(&[lost]).expect("a score") - 22.5).abs() < 1e-6);
        assert_eq!(steer.score(&[trials(&[Some(30.0), None])]), None);
    }

    #[test]
    fn losing_every_trial_is_worse_than_losing_all_but_two() {
        for objective in [
            Objective::Steer {
                target: 90f64.to_radians(),
            },
            Objective::Steer {
                target: -90f64.to_radians(),
            },
            Objective::Sort,
            Objective::Collimate,
            Objective::Gate {
                target: 0.0,
                width: 10f64.to_radians(),
            },
        ] {
            let mut two = vec![None; 98];
            two.extend([Some(-90.0), Some(90.0)]);
            let gaits = vec![trials(&two); objective.gaits()];
            let score = objective.score(&gaits).expect("a score");
            assert!(score < objective.worst(), "{objective:?}: {score}");
            let none = vec![trials(&[None; 100]); objective.gaits()];
            if let Objective::Gate { .. } = objective {
                // A gate counts the robots in its window: with none measured, none are.
                assert_eq!(objective.score(&none), Some(0.0));
                assert!(0.0 < objective.worst());
            } else {
                assert_eq!(objective.score(&none), None);
            }
        }
        let spread = (-2.0 * 1e-12f64.ln()).sqrt().to_degrees();
        assert!(spread <= MOST_SPREAD_DEGREES && spread > MOST_SPREAD_DEGREES - 1.0);
    }

    #[test]
    fn sorting_scores_minus_the_separation_across_the_wrap() {
        let a = trials(&[Some(170.0), Some(170.0)]);
        let b = trials(&[Some(-170.0), Some(-170.0)]);
        let score = Objective::Sort.score(&[a, b]).expect("a score");
        assert!((score + 20.0).abs() < 1e-9, "{score}");
        let a = trials(&[Some(-20.0), Some(-20.0), Some(-20.0)]);
        let b = trials(&[Some(25.0), Some(25.0), Some(25.0)]);
        assert!((Objective::Sort.score(&[a.clone(), b]).expect("a score") + 45.0).abs() < 1e-9);
        assert_eq!(
            Objective::Sort.score(&[a]),
            None,
            "one gait cannot be sorted"
        );
    }

    #[test]
    fn gating_scores_minus_the_share_inside_the_window_and_counts_lost_trials_outside() {
        let gate = Objective::Gate {
            target: 20f64.to_radians(),
            width: 10f64.to_radians(),
        };
        assert_eq!(gate.unit(), "%");
        // 16, 20 and 24 are inside; 26 and -20 are outside; None is lost.
        let some = trials(&[
            Some(16.0),
            Some(24.0),
            Some(20.0),
            Some(26.0),
            Some(-20.0),
            None,
        ]);
        let score = gate.score(&[some]).expect("a score");
        assert!((score + 50.0).abs() < 1e-6, "{score}");
        let across = Objective::Gate {
            target: 180f64.to_radians(),
            width: 20f64.to_radians(),
        };
        let wrapped = trials(&[Some(175.0), Some(-175.0), Some(0.0), Some(0.0)]);
        assert!((across.score(&[wrapped]).expect("a score") + 50.0).abs() < 1e-6);
        let none_inside = trials(&[Some(-40.0), Some(60.0)]);
        let score = gate.score(&[none_inside]).expect("a score");
        assert!(
            score == 0.0 && score.is_sign_positive() && score < gate.worst(),
            "{score}"
        );
        // One robot through, in the window, beats none in it.
        let one = trials(&[Some(20.0), None, None]);
        assert!(gate.score(&[one]).expect("a score") < 0.0);
        assert_eq!(gate.score(&[Vec::<TrialRecord>::new()]), None);
    }

    #[test]
    fn collimating_scores_the_theta_70_about_the_mean_heading() {
        let collimate = Objective::Collimate;
        // All leaving at 40 degrees, whatever the angle: nothing to narrow.
        let parallel = trials(&[Some(40.0); 5]);
        assert!(collimate.score(&[parallel]).expect("a score").abs() < 1e-9);
        // Ten headings 1 to 10 degrees either side of 20: 70 % lie within 7 of it.
        let thetas: Vec<Option<f64>> = (1..=10)
            .flat_map(|k| [Some(20.0 + k as f64), Some(20.0 - k as f64)])
            .collect();
        let score = collimate.score(&[trials(&thetas)]).expect("a score");
        let sorted: Vec<f64> = (1..=10).flat_map(|k| [k as f64; 2]).collect();
        let expected = quantile(&sorted, 0.70);
        assert!(
            (score - expected).abs() < 1e-6,
            "{score} against {expected}"
        );
        assert!(score > 6.0 && score < 8.0, "{score}");
        let lost = trials(&[Some(40.0), Some(40.0), Some(40.0), None]);
        assert!((collimate.score(&[lost]).expect("a score") - 22.5).abs() < 1e-6);
    }

    #[test]
    fn the_interval_holds_the_score_and_narrows_with_trials() {
        let steer = Objective::Steer { target: 0.0 };
        let thetas = |n: usize| -> Vec<Option<f64>> {
            (0..n)
                .map(|i| Some(((i * 37) % 41) as f64 - 20.0 + 5.0))
                .collect()
        };
        let small = [trials(&thetas(40))];
        let large = [trials(&thetas(400))];
        let a = steer.estimate(&small, 1).expect("an interval");
        let b = steer.estimate(&large, 1).expect("an interval");
        for e in [a, b] {
            assert!(e.low <= e.value && e.value <= e.high, "{e:?}");
        }
        assert!(b.high - b.low < a.high - a.low, "{a:?} {b:?}");
    }
}
