//! Field trials gathered into an ensemble, its statistics, and the dilute-limit prediction
//! from single-post scattering.
//!
//! **The heading's spread.** For each trial the heading `theta(s)` is read at distances
//! `s_j = j ds` (interpolated between undulations). The mean of `theta(s_j)^2` over the trials
//! that got that far grows linearly in `s` where collisions are independent: its slope is the
//! heading variance gained per metre, `2 D_s`, with `D_s` the angular diffusion per unit length
//! (rad^2/m). The slope is a least-squares fit over the distances at least 90 % of the trials
//! reached, from where the field starts, so that the trials that stopped early (trapped, or out
//! by a side, often the most deflected) bias it little; its 95 % interval is the bootstrap
//! over trials.
//!
//! **The dilute limit.** With `n` posts per m^2 far apart, a robot crossing a strip `ds` deep
//! meets `n w ds` posts, where `w` is a post's effective interaction width, and each turns it by
//! an independent `theta` from the single-post distribution. So the variance per metre is
//! `n w <theta^2>`. A single-post ensemble with heads placed uniformly over a width `W` that
//! holds every interaction gives `w <theta^2> = W * sum(theta^2 over interacting trials) / N`.

use super::ensemble::{Ensemble, MapGrid};
use super::field::{FieldOutcome, FieldRecord};
use super::plan::Plan;
use super::trial::{Interaction, Placement, Setup};
use crate::physics::{PhysicsConfig, SimError};
use crate::stats::{Estimate, Stream, bootstrap, least_squares};
use crate::world::PostLayout;
use serde::{Deserialize, Serialize};

/// Distance between the heading's readings for the spread, m.
pub const SPREAD_STEP: f64 = 0.05;

/// Field trials, their map and their records (kept without their paths).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldEnsemble {
    /// The map's grid.
    pub grid: MapGrid,
    /// Per pixel, how many trials' heads crossed it.
    pub counts: Vec<u32>,
    /// The records, by index, without paths.
    pub trials: Vec<FieldRecord>,
}

/// Outcome counts of a field ensemble.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outcomes {
    /// Crossed the field.
    pub crossed: usize,
    /// Trapped.
    pub trapped: usize,
    /// Escaped through a side.
    pub escaped_sideways: usize,
    /// Timed out.
    pub timed_out: usize,
    /// The physics failed.
    pub blew_up: usize,
}

/// The statistics of a field ensemble.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldStatistics {
    /// Trials.
    pub trials: usize,
    /// How they ended.
    pub outcomes: Outcomes,
    /// Heading variance gained per metre travelled, `d<theta^2>/ds`, rad^2/m (`2 D_s`).
    pub spread_rate: Option<Estimate>,
    /// The mean squared heading at each `s_j`: `(s, <theta^2>, trials that got there)`.
    pub spread: Vec<(f64, f64, usize)>,
    /// Head-post collisions per metre travelled inside the field.
    pub collision_rate: Option<Estimate>,
    /// Mean head contact duration, s.
    pub mean_contact: Option<Estimate>,
    /// Mean free path between head collisions, m.
    pub mean_free_path: Option<Estimate>,
    /// Fraction trapped, with its Wilson interval.
    pub trapped: Estimate,
    /// Speed through the field over the free speed, mean over the trials that crossed.
    pub speed_ratio: Option<Estimate>,
    /// Root mean square exit heading of the trials that crossed, rad.
    pub exit_rms: Option<Estimate>,
}

impl FieldEnsemble {
    /// An empty ensemble on `grid`.
    pub fn new(grid: MapGrid) -> Self {
        Self {
            grid,
            counts: vec![0; grid.nx * grid.nz],
            trials: Vec::new(),
        }
    }

    /// Adds one trial: its path on the map, its record (path dropped) kept in index order.
    pub fn add(&mut self, mut record: FieldRecord) {
        if !matches!(record.outcome, FieldOutcome::BlewUp(_)) {
            for i in self.grid.pixels_crossed(&record.path) {
                self.counts[i as usize] += 1;
            }
        }
        record.path = Vec::new();
        let at = self.trials.partition_point(|t| t.index < record.index);
        self.trials.insert(at, record);
    }

    /// The fraction of trials whose head passed over each pixel.
    pub fn probability(&self) -> Vec<f64> {
        let n = self.trials.len().max(1) as f64;
        self.counts.iter().map(|&c| f64::from(c) / n).collect()
    }

    /// The trials that did not blow up.
    fn good(&self) -> impl Iterator<Item = &FieldRecord> {
        self.trials
            .iter()
            .filter(|t| !matches!(t.outcome, FieldOutcome::BlewUp(_)))
    }

    /// The mean squared heading against distance (as [`FieldStatistics::spread`]) and its
    /// fitted slope, rad^2/m, without the bootstrap: the live figure, cheap enough to redo as
    /// each trial ends. The slope is [`FieldStatistics::spread_rate`]'s value.
    pub fn spread(&self, field_start: f64) -> (Vec<(f64, f64, usize)>, Option<f64>) {
        let good: Vec<&FieldRecord> = self.good().collect();
        let fit = SpreadFit::of(&good, field_start);
        let rate = if fit.squares.len() >= 2 {
            fit.slope(&mut fit.squares.iter()).filter(|v| v.is_finite())
        } else {
            None
        };
        (fit.curve, rate)
    }

    /// The statistics, with bootstrap intervals from `seed`; `field_start` is the distance
    /// travelled (m) from which the spread's slope is fitted.
    pub fn statistics(&self, seed: u64, field_start: f64) -> FieldStatistics {
        let mut stream = Stream::new(seed ^ 0x0066_6965_6c64);
        let mut outcomes = Outcomes::default();
        for t in &self.trials {
            match t.outcome {
                FieldOutcome::Crossed => outcomes.crossed += 1,
                FieldOutcome::Trapped => outcomes.trapped += 1,
                FieldOutcome::EscapedSideways => outcomes.escaped_sideways += 1,
                FieldOutcome::TimedOut => outcomes.timed_out += 1,
                FieldOutcome::BlewUp(_) => outcomes.blew_up += 1,
            }
        }
        let good: Vec<&FieldRecord> = self.good().collect();
        let fit = SpreadFit::of(&good, field_start);
        let spread_rate = bootstrap(&fit.squares, &mut stream, |it| fit.slope(it));
        let collision_rate = bootstrap(&good, &mut stream, |it| {
            let (hits, metres) = it.fold((0.0, 0.0), |(h, m), t| {
                (h + t.collisions.len() as f64, m + t.field_distance)
            });
            (metres > 0.0).then_some(hits / metres)
        });
        let contacts: Vec<f64> = good
            .iter()
            .flat_map(|t| t.collisions.iter().map(|c| c.duration()))
            .collect();
        let free_paths: Vec<f64> = good.iter().flat_map(|t| t.free_paths()).collect();
        let speeds: Vec<f64> = good.iter().filter_map(|t| t.speed_ratio).collect();
        let exits: Vec<f64> = good.iter().filter_map(|t| t.exit_heading).collect();
        FieldStatistics {
            trials: self.trials.len(),
            outcomes,
            spread_rate,
            spread: fit.curve,
            collision_rate,
            mean_contact: bootstrap(&contacts, &mut stream, mean),
            mean_free_path: bootstrap(&free_paths, &mut stream, mean),
            trapped: Estimate::wilson(outcomes.trapped, self.trials.len()),
            speed_ratio: bootstrap(&speeds, &mut stream, mean),
            exit_rms: bootstrap(&exits, &mut stream, |it| {
                mean(&mut it.map(|h| h * h).collect::<Vec<_>>().iter()).map(f64::sqrt)
            }),
        }
    }
}

/// The spread's fit: each trial's `theta(s_j)^2`, the mean over trials, and which distances
/// the slope is fitted over (from `field_start` on, where at least 90 % of the trials reached).
struct SpreadFit {
    squares: Vec<Vec<f64>>,
    curve: Vec<(f64, f64, usize)>,
    reach: usize,
    fitted: Vec<usize>,
}

impl SpreadFit {
    fn of(good: &[&FieldRecord], field_start: f64) -> Self {
        let squares: Vec<Vec<f64>> = good.iter().map(|t| squared_headings(t)).collect();
        let reach = squares.iter().map(Vec::len).max().unwrap_or(0);
        let curve = msd(&mut squares.iter(), reach);
        let fitted: Vec<usize> = (0..reach)
            .filter(|&j| {
                let s = (j + 1) as f64 * SPREAD_STEP;
                s >= field_start && 10 * curve[j].2 >= 9 * squares.len()
            })
            .collect();
        Self {
            squares,
            curve,
            reach,
            fitted,
        }
    }

    /// The slope of the mean squared heading of the trials `it` yields, over the fitted
    /// distances (at least three).
    fn slope(&self, it: &mut dyn Iterator<Item = &Vec<f64>>) -> Option<f64> {
        let curve = msd(it, self.reach);
        let (xs, ys): (Vec<f64>, Vec<f64>) = self
            .fitted
            .iter()
            .filter(|&&j| curve[j].2 > 0)
            .map(|&j| (curve[j].0, curve[j].1))
            .unzip();
        (xs.len() >= 3).then(|| least_squares(&xs, &ys).map(|(_, b)| b))?
    }
}

/// The mean of what the iterator yields (`None` if nothing).
fn mean(it: &mut dyn Iterator<Item = &f64>) -> Option<f64> {
    let (sum, n) = it.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// A trial's `theta(s_j)^2` for each `s_j = (j + 1) ds` it reached.
fn squared_headings(t: &FieldRecord) -> Vec<f64> {
    let mut out = Vec::new();
    let (mut s0, mut h0) = (0.0, 0.0);
    for c in &t.cycles {
        while (out.len() + 1) as f64 * SPREAD_STEP <= c.s {
            let s = (out.len() + 1) as f64 * SPREAD_STEP;
            let w = if c.s > s0 { (s - s0) / (c.s - s0) } else { 1.0 };
            let h = h0 + w * (c.heading - h0);
            out.push(h * h);
        }
        (s0, h0) = (c.s, c.heading);
    }
    out
}

/// `(s_j, mean of theta^2 over the trials that reached s_j, how many)`, for `j < reach`.
fn msd(trials: &mut dyn Iterator<Item = &Vec<f64>>, reach: usize) -> Vec<(f64, f64, usize)> {
    let mut sums = vec![(0.0, 0usize); reach];
    for squares in trials {
        for (sum, &v) in sums.iter_mut().zip(squares) {
            sum.0 += v;
            sum.1 += 1;
        }
    }
    sums.iter()
        .enumerate()
        .map(|(j, &(sum, n))| {
            let s = (j + 1) as f64 * SPREAD_STEP;
            (s, if n > 0 { sum / n as f64 } else { f64::NAN }, n)
        })
        .collect()
}

/// What a single post does to a passing robot, for the dilute-limit prediction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SinglePostScattering {
    /// Width over which heads were placed, m.
    pub width: f64,
    /// Fraction of the trials where the robot touched the post, with its Wilson interval.
    pub interacting: Estimate,
    /// `w <theta^2>`: the interaction width times the mean squared turn, m rad^2.
    pub width_times_mean_square: Estimate,
}

impl SinglePostScattering {
    /// The single-post ensemble behind the prediction for a field of `physics`: one post of
    /// `radius` (m), `trials` heads placed at random over twice the free lateral amplitude
    /// (which holds every start that touches the post). Returns the plan and that width, m,
    /// for [`SinglePostScattering::of`].
    pub fn plan(
        physics: &PhysicsConfig,
        time_cap: f64,
        radius: f64,
        seed: u64,
        trials: u64,
    ) -> Result<(Plan, f64), SimError> {
        let mut physics = physics.clone();
        physics.posts = PostLayout::Single { radius };
        let mut setup = Setup::new(physics, time_cap)?;
        let b = &mut setup.placement_box;
        let width = 2.0 * setup.lateral_amplitude;
        b.min.x -= (width - b.size.x) / 2.0;
        b.size.x = width;
        Ok((Plan::new(setup, Placement::Random, seed, trials), width))
    }

    /// From a single-post ensemble whose heads were placed uniformly over `width` (m), which
    /// must hold every start from which the robot touches the post.
    pub fn of(ensemble: &Ensemble, width: f64, seed: u64) -> Option<Self> {
        let used: Vec<(f64, bool)> = ensemble
            .used()
            .map(|t| (t.theta, t.interaction != Interaction::None))
            .collect();
        let touching = used.iter().filter(|u| u.1).count();
        let mut stream = Stream::new(seed ^ 0x6469_6c75_7465);
        let width_times_mean_square = bootstrap(&used, &mut stream, |it| {
            let (sum, n) = it.fold((0.0, 0usize), |(s, n), &(theta, touched)| {
                (s + if touched { theta * theta } else { 0.0 }, n + 1)
            });
            (n > 0).then(|| width * sum / n as f64)
        })?;
        Some(Self {
            width,
            interacting: Estimate::wilson(touching, used.len()),
            width_times_mean_square,
        })
    }

    /// The predicted heading variance per metre, rad^2/m, in a field of `density` posts per
    /// m^2: `n w <theta^2>`, with the single-post interval scaled alike.
    pub fn spread_rate(&self, density: f64) -> Estimate {
        let e = self.width_times_mean_square;
        Estimate {
            value: density * e.value,
            low: density * e.low,
            high: density * e.high,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::field::{Collision, Cycle};
    use glam::DVec2;

    /// A crossed trial whose heading is `sign * sqrt(rate * s)`, read every `SPREAD_STEP`.
    fn record(index: u64, sign: f64, rate: f64, collisions: usize) -> FieldRecord {
        let cycles = (1..=40)
            .map(|k| {
                let s = k as f64 * SPREAD_STEP;
                Cycle {
                    t: k as f64,
                    s,
                    heading: sign * (rate * s).sqrt(),
                }
            })
            .collect();
        FieldRecord {
            index,
            start: DVec2::ZERO,
            outcome: FieldOutcome::Crossed,
            cycles,
            collisions: (0..collisions)
                .map(|c| Collision {
                    post: c,
                    start: 2.0 * c as f64,
                    end: 2.0 * c as f64 + 0.5,
                    s: 0.1 * c as f64,
                })
                .collect(),
            field_distance: 2.0,
            exit_heading: Some(sign * (rate * 2.0).sqrt()),
            speed_ratio: Some(0.5),
            path: Vec::new(),
            duration: 40.0,
        }
    }

    #[test]
    fn a_heading_variance_growing_as_2_s_has_a_spread_rate_of_2() {
        let mut ensemble = FieldEnsemble::new(MapGrid::default());
        for i in 0..20 {
            ensemble.add(record(i, if i % 2 == 0 { 1.0 } else { -1.0 }, 2.0, 3));
        }
        let s = ensemble.statistics(1, 0.0);
        let rate = s.spread_rate.expect("a spread rate");
        assert!((rate.value - 2.0).abs() < 1e-9, "{rate:?}");
        assert!(
            rate.low <= 2.0 + 1e-9 && rate.high >= 2.0 - 1e-9,
            "{rate:?}"
        );
        // 3 collisions in 2 m each; contacts last 0.5 s.
        assert!((s.collision_rate.expect("a rate").value - 1.5).abs() < 1e-12);
        assert!((s.mean_contact.expect("contacts").value - 0.5).abs() < 1e-12);
        assert_eq!(s.outcomes.crossed, 20);
        assert_eq!(s.trapped.value, 0.0);
        assert!((s.exit_rms.expect("exits").value - 2.0).abs() < 1e-9);
    }

    #[test]
    fn the_live_spread_is_the_statistics_without_the_bootstrap() {
        let mut ensemble = FieldEnsemble::new(MapGrid::default());
        for i in 0..12 {
            ensemble.add(record(i, if i % 3 == 0 { 1.0 } else { -0.5 }, 0.7, 2));
        }
        let s = ensemble.statistics(1, 0.2);
        let (curve, rate) = ensemble.spread(0.2);
        assert_eq!(curve, s.spread);
        assert_eq!(rate, s.spread_rate.map(|e| e.value));
        assert!(rate.is_some());
    }

    #[test]
    fn wilson_intervals_hold_the_fraction() {
        let none = Estimate::wilson(0, 50);
        assert_eq!((none.value, none.low), (0.0, 0.0));
        assert!(none.high > 0.05 && none.high < 0.1, "{none:?}");
        let half = Estimate::wilson(50, 100);
        assert!((half.low - 0.404).abs() < 0.002 && (half.high - 0.596).abs() < 0.002);
    }
}
