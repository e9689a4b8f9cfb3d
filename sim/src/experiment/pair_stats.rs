//! A pair ensemble's statistics (`docs/many-robots.md`): per crossing angle, how the trials
//! began (what touched first), and per robot theta_70 with its 95 % bootstrap interval, whether
//! it turned away from the other robot or toward it, tau_max,70 of its head against the other
//! robot, and the correlation of |theta| with tau_max. Angles in rad, times in s.

use super::pair::{FirstTouch, PairRecord};
use crate::stats::fit::{correlation_interval, pearson};
use crate::stats::random::{FNV_START, fnv1a};
use crate::stats::{Estimate, Stream, bootstrap, bootstrap_quantile};
use serde::{Deserialize, Serialize};

/// How the trials began: what touched first.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct FirstTouches {
    /// They never touched.
    pub none: usize,
    /// Head segment on head segment.
    pub head_on_head: usize,
    /// Robot 0's head on robot 1's body.
    pub head_zero_on_body: usize,
    /// Robot 1's head on robot 0's body.
    pub head_one_on_body: usize,
    /// Body on body.
    pub body_on_body: usize,
}

/// One robot's statistics over a pair ensemble.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotStatistics {
    /// The 70th percentile of |theta| over every trial in which they parted.
    pub theta_70: Option<Estimate>,
    /// The same over the trials in which the robots touched and parted.
    pub theta_70_met: Option<Estimate>,
    /// The mean of theta signed away from the other robot, over the trials that touched and
    /// parted:
    /// positive, the meeting repels; negative, it attracts.
    pub away: Option<Estimate>,
    /// Trials that touched and parted in which this robot turned away from the other.
    pub repulsive: usize,
    /// Trials that parted in which this robot's head touched the other robot.
    pub head_touched: usize,
    /// The 70th percentile of tau_max, its head's longest contact, over those trials.
    pub tau_max_70: Option<Estimate>,
    /// Pearson's r of |theta| with tau_max over those trials, and its 95 % interval.
    pub tau_theta_r: Option<f64>,
    /// The 95 % interval of that r (Fisher's transform).
    pub tau_theta_interval: Option<(f64, f64)>,
}

/// A pair ensemble's statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairStatistics {
    /// Trials.
    pub trials: usize,
    /// Trials in which the robots touched and parted.
    pub met: usize,
    /// Trials in which they still touched in the last gait period: their thetas are not yet
    /// scattering angles, and every figure of [`Self::robots`] leaves them out.
    pub still_touching: usize,
    /// How the trials began.
    pub first: FirstTouches,
    /// Robot 0's and robot 1's statistics.
    pub robots: [RobotStatistics; 2],
    /// The trials' [`fingerprint`], in hex.
    pub fingerprint: String,
}

impl PairStatistics {
    /// The statistics of `records`, their bootstrap intervals drawn from `seed`.
    pub fn of(records: &[PairRecord], seed: u64) -> Self {
        let mut stream = Stream::new(seed);
        let mut first = FirstTouches::default();
        for r in records {
            *match r.first {
                FirstTouch::None => &mut first.none,
                FirstTouch::HeadOnHead => &mut first.head_on_head,
                FirstTouch::HeadZeroOnBody => &mut first.head_zero_on_body,
                FirstTouch::HeadOneOnBody => &mut first.head_one_on_body,
                FirstTouch::BodyOnBody => &mut first.body_on_body,
            } += 1;
        }
        // Theta is a scattering angle only once the robots have parted.
        let parted: Vec<&PairRecord> = records.iter().filter(|r| !r.still_touching).collect();
        let met: Vec<&PairRecord> = parted.iter().copied().filter(|r| r.contact > 0.0).collect();
        let robots = [0, 1].map(|k| robot(&parted, &met, k, &mut stream));
        Self {
            trials: records.len(),
            met: met.len(),
            still_touching: records.iter().filter(|r| r.still_touching).count(),
            first,
            robots,
            fingerprint: format!("{:016x}", fingerprint(records)),
        }
    }
}

/// A 64-bit FNV-1a hash of every record of `records` (as JSON, in index order): equal
/// fingerprints, equal trials, whatever order they finished in or wherever they ran.
pub fn fingerprint(records: &[PairRecord]) -> u64 {
    let mut ordered: Vec<&PairRecord> = records.iter().collect();
    ordered.sort_by_key(|r| r.index);
    ordered.iter().fold(FNV_START, |hash, r| {
        fnv1a(
            hash,
            serde_json::to_string(r).unwrap_or_default().as_bytes(),
        )
    })
}

/// The pair ensemble's map: per pixel of its set-up's grid
/// ([`super::pair::PairSetup::grid`], whose pixels are always [`super::pair::map_grid`]'s),
/// the fraction of `records` in which either robot's head crossed it.
pub fn map(records: &[PairRecord]) -> Vec<f64> {
    let grid = super::pair::map_grid();
    let mut counts = vec![0.0; grid.nx * grid.nz];
    for r in records {
        for &p in &r.pixels {
            counts[p as usize] += 1.0;
        }
    }
    let n = records.len().max(1) as f64;
    counts.iter_mut().for_each(|c| *c /= n);
    counts
}

/// The mean of theta squared over both robots of the trials of `records` that touched and
/// parted, rad^2: what one meeting adds to a robot's heading's spread (none without any).
pub fn mean_square_theta(records: &[PairRecord]) -> Option<f64> {
    let squares: Vec<f64> = records
        .iter()
        .filter(|r| r.contact > 0.0 && !r.still_touching)
        .flat_map(|r| r.theta.map(|t| t * t))
        .collect();
    (!squares.is_empty()).then(|| squares.iter().sum::<f64>() / squares.len() as f64)
}

/// Robot `k`'s statistics over `records` (those that parted), of which `met` touched.
fn robot(
    records: &[&PairRecord],
    met: &[&PairRecord],
    k: usize,
    stream: &mut Stream,
) -> RobotStatistics {
    let abs = |set: &mut dyn Iterator<Item = &PairRecord>| -> Vec<f64> {
        set.map(|r| r.theta[k].abs()).collect()
    };
    let headed: Vec<&PairRecord> = met.iter().copied().filter(|r| r.tau_max[k] > 0.0).collect();
    let (thetas, taus): (Vec<f64>, Vec<f64>) = headed
        .iter()
        .map(|r| (r.theta[k].abs(), r.tau_max[k]))
        .unzip();
    let r = pearson(&taus, &thetas);
    RobotStatistics {
        theta_70: bootstrap_quantile(&abs(&mut records.iter().copied()), 0.70, stream),
        theta_70_met: bootstrap_quantile(&abs(&mut met.iter().copied()), 0.70, stream),
        away: bootstrap(met, stream, |set| {
            let (sum, n) = set.fold((0.0, 0usize), |(s, n), r| (s + r.away[k], n + 1));
            (n > 0).then(|| sum / n as f64)
        }),
        repulsive: met.iter().filter(|r| r.away[k] > 0.0).count(),
        head_touched: headed.len(),
        tau_max_70: bootstrap_quantile(&taus, 0.70, stream),
        tau_theta_r: r,
        tau_theta_interval: r.and_then(|r| correlation_interval(r, headed.len())),
    }
}
