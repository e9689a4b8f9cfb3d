//! A crowd's figures over its runs (`docs/many-robots.md`): per crowd, the means of the runs'
//! measures with their standard errors, the mean free path pooled over the runs, and the
//! dilute limit's turn per metre: at the measured collision rate from a pair ensemble, and
//! among posts, with what the posts standing there turn a robot by, from a single post's
//! ensemble.

use super::arena::{self, ArenaRecord, ArenaSetup, GaitFigures};
use super::field_stats::SinglePostScattering;
use crate::body::{Gait, Robot};
use serde::{Deserialize, Serialize};

/// What a crowd's dilute limit is built from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Dilute {
    /// Per crossing angle beta (rad), the pair ensemble's mean theta squared (rad^2) over
    /// the trials that met and parted ([`dilute_turn_per_metre`]); empty for none.
    pub pairs: Vec<(f64, f64)>,
    /// Among posts, what one of them does to a passing robot alone.
    pub post: Option<SinglePostScattering>,
}

impl Dilute {
    /// The turn per metre the dilute limit predicts, rad^2/m, for robots meeting each other
    /// `collisions_per_metre` times a metre among `posts_per_m2` posts (none without posts):
    /// the pairs' share ([`dilute_turn_per_metre`]) and the posts' (`n w <theta^2>`, as a
    /// field's, [`SinglePostScattering::spread_rate`]), each collision independent of the
    /// others. None without pairs, or among posts without a single post's scattering.
    pub fn turn_per_metre(
        &self,
        collisions_per_metre: f64,
        posts_per_m2: Option<f64>,
    ) -> Option<f64> {
        let robots = dilute_turn_per_metre(collisions_per_metre, &self.pairs)?;
        match posts_per_m2 {
            None => Some(robots),
            Some(n) => Some(robots + self.post?.spread_rate(n).value),
        }
    }
}

/// A mean over runs and its standard error (none under two runs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mean {
    /// The mean.
    pub mean: f64,
    /// Its standard error.
    pub error: Option<f64>,
}

impl Mean {
    /// The mean of `values` (none without any).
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

/// One crowd's runs and their figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrowdStatistics {
    /// Robots.
    pub robots: usize,
    /// The fraction of the floor their bodies cover.
    pub area_fraction: f64,
    /// Collisions with other robots per robot per metre, 1/m.
    pub collisions_per_metre: Option<Mean>,
    /// The mean free path, m: every run's advance over every run's collisions (none without
    /// any).
    pub mean_free_path: Option<f64>,
    /// The heading's squared turn per metre ([`ArenaRecord::turn_per_metre`]), rad^2/m.
    pub turn_per_metre: Option<Mean>,
    /// The dilute limit's turn per metre at the measured collision rate (and among posts,
    /// at their mean number per m^2), rad^2/m ([`Dilute::turn_per_metre`]).
    pub dilute_turn_per_metre: Option<f64>,
    /// The heading's autocorrelation at lags of 1, 2, ... gait periods.
    pub autocorrelation: Vec<Mean>,
    /// The polar order.
    pub polar_order: Option<Mean>,
    /// The fraction of robots ever jammed.
    pub jammed: Option<Mean>,
    /// The posts standing in the arena, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub posts: Option<arena::ArenaPosts>,
    /// Collisions with posts per robot per metre, 1/m (among posts only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub post_hits_per_metre: Option<Mean>,
    /// The posts per m^2 standing in the arena, over its whole floor (walled, the margin
    /// along the walls where none stand too), mean over the runs (among posts only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub posts_per_m2: Option<f64>,
    /// The dilute limit's collisions with posts per robot per metre, 1/m: `n w`, a single
    /// post's interaction width at the posts' number per m^2 (among posts, with a single
    /// post's scattering).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dilute_post_hits_per_metre: Option<f64>,
    /// With a second kind of robot: each kind's robots' figures, the crowd's kind first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by_gait: Option<[GaitStatistics; 2]>,
    /// Each run's record.
    pub runs: Vec<ArenaRecord>,
}

/// One kind's robots in a crowd of two kinds (gaits, and bodies if given), over the runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitStatistics {
    /// The gait (its phase aside: each robot draws its own).
    pub gait: Gait,
    /// The body, when the second kind has one of its own (the crowd's, beside it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<Robot>,
    /// Its robots.
    pub robots: usize,
    /// Their collisions with other robots per robot per metre, 1/m.
    pub collisions_per_metre: Option<Mean>,
    /// Their heading's squared turn per metre, rad^2/m.
    pub turn_per_metre: Option<Mean>,
}

impl CrowdStatistics {
    /// The figures of `runs` of `setup`, the dilute limit from `dilute`.
    pub fn of(setup: &ArenaSetup, runs: &[ArenaRecord], dilute: &Dilute) -> Self {
        let rate = Mean::of(runs.iter().map(|r| r.collisions_per_metre));
        // Over the floor the robots roam (walled, the posts' margin along the walls too).
        let floor = setup.side * setup.side;
        let posts_per_m2 = setup.posts.and_then(|_| {
            Mean::of(runs.iter().filter_map(|r| r.posts).map(|n| n as f64)).map(|n| n.mean / floor)
        });
        let lags = runs
            .iter()
            .map(|r| r.autocorrelation.len())
            .min()
            .unwrap_or(0);
        let (distance, collisions) = runs
            .iter()
            .fold((0.0, 0), |(d, c), r| (d + r.distance, c + r.collisions));
        Self {
            robots: setup.robots,
            area_fraction: setup.area_fraction(),
            collisions_per_metre: rate,
            mean_free_path: (collisions > 0).then(|| distance / collisions as f64),
            turn_per_metre: Mean::of(runs.iter().map(|r| r.turn_per_metre)),
            dilute_turn_per_metre: rate.and_then(|r| dilute.turn_per_metre(r.mean, posts_per_m2)),
            autocorrelation: (0..lags)
                .filter_map(|k| Mean::of(runs.iter().map(|r| r.autocorrelation[k])))
                .collect(),
            polar_order: Mean::of(runs.iter().map(|r| r.polar_order)),
            jammed: Mean::of(runs.iter().map(|r| r.jammed as f64 / r.robots as f64)),
            posts: setup.posts,
            post_hits_per_metre: setup.posts.and_then(|_| {
                Mean::of(
                    runs.iter()
                        .map(|r| r.post_hits.unwrap_or(0) as f64 / r.distance.max(1e-12)),
                )
            }),
            posts_per_m2,
            dilute_post_hits_per_metre: posts_per_m2
                .zip(dilute.post)
                .map(|(n, post)| n * post.width * post.interacting.value),
            by_gait: by_gait(setup, runs),
            runs: runs.to_vec(),
        }
    }
}

/// Each kind's figures over `runs` of `setup`, if it has a second kind of robot.
fn by_gait(setup: &ArenaSetup, runs: &[ArenaRecord]) -> Option<[GaitStatistics; 2]> {
    let mix = setup.mix?;
    let gaits = [setup.physics.gait, mix.gait];
    let bodies = [mix.robot.map(|_| setup.physics.robot), mix.robot];
    Some([0, 1].map(|k| {
        let figures: Vec<GaitFigures> = runs
            .iter()
            .filter_map(|r| r.by_gait.map(|g| g[k]))
            .collect();
        GaitStatistics {
            gait: gaits[k],
            robot: bodies[k],
            robots: figures.first().map_or(0, |f| f.robots),
            collisions_per_metre: Mean::of(figures.iter().map(|f| f.collisions_per_metre)),
            turn_per_metre: Mean::of(figures.iter().map(|f| f.turn_per_metre)),
        }
    }))
}

/// The dilute limit's turn per metre, rad^2/m: a robot that meets others `collisions_per_metre`
/// times a metre, each meeting turning it as a pair's does, independently. `pairs` holds, per
/// crossing angle beta (rad, 0 to pi), the mean squared theta of the pair trials that met and
/// parted; in a crowd of headings spread evenly, crossing angles are even over 0 to pi and
/// meetings come in proportion to the robots' speed toward each other, `2 v sin(beta / 2)`, so
/// each angle is weighted by `sin(beta / 2)`. None without angles.
pub fn dilute_turn_per_metre(collisions_per_metre: f64, pairs: &[(f64, f64)]) -> Option<f64> {
    let (weighted, weights) = pairs
        .iter()
        .fold((0.0, 0.0), |(s, w), &(beta, mean_square)| {
            let weight = libm::sin(beta / 2.0);
            (s + weight * mean_square, w + weight)
        });
    (weights > 0.0).then(|| collisions_per_metre * weighted / weights)
}
