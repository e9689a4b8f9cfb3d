//! Ensembles of trials (`docs/measurements.md`): the probability map, distributions, quantiles
//! with bootstrap confidence intervals, class fractions, correlations and fits.
//!
//! An [`Ensemble`] is incremental and mergeable. Adding a trial touches only what it changes:
//! the map costs O(pixels the head crossed), and the trial's compact [`Summary`] is kept.
//! Two ensembles over the same grid merge exactly (counts add, summaries join, ordered by
//! trial index), so the UI can show results live and workers or shards can combine them.
//! Statistics ([`Ensemble::statistics`], in [`super::statistics`]) are computed on demand from
//! the kept summaries.

use super::measure::Window;

use super::trial::{Failure, Interaction, TrialRecord};
use crate::stats::quantile;
use crate::stats::random::{FNV_START, fnv1a};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The fixed grid of the probability map, over the arena `(x, z)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapGrid {
    /// Corner with the smallest `x` and `z`, m.
    pub min: DVec2,
    /// Pixel side, m.
    pub pixel: f64,
    /// Pixels along `x`.
    pub nx: usize,
    /// Pixels along `z`.
    pub nz: usize,
}

impl Default for MapGrid {
    /// 5 mm pixels from 50 cm either side of the posts, 60 cm before them to 1.4 m after.
    fn default() -> Self {
        Self {
            min: DVec2::new(-0.5, -0.6),
            pixel: 0.005,
            nx: 200,
            nz: 400,
        }
    }
}

impl MapGrid {
    /// The pixel containing `p`, if it is on the grid.
    pub fn pixel_of(&self, p: DVec2) -> Option<usize> {
        let q = (p - self.min) / self.pixel;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (i, j) = (q.x as usize, q.y as usize);
        (i < self.nx && j < self.nz).then_some(j * self.nx + i)
    }

    /// Every pixel a path passes over, each once, sorted.
    pub fn pixels_crossed(&self, path: &[[f32; 2]]) -> Vec<u32> {
        let mut out = Vec::new();
        let points: Vec<DVec2> = path
            .iter()
            .map(|p| DVec2::new(f64::from(p[0]), f64::from(p[1])))
            .collect();
        for w in points.windows(2) {
            // Sample each segment finely enough to visit every pixel it crosses.
            let steps = ((w[1] - w[0]).length() / (0.25 * self.pixel))
                .ceil()
                .max(1.0) as usize;
            for k in 0..=steps {
                if let Some(i) = self.pixel_of(w[0].lerp(w[1], k as f64 / steps as f64)) {
                    out.push(i as u32);
                }
            }
        }
        if let [only] = points.as_slice()
            && let Some(i) = self.pixel_of(*only)
        {
            out.push(i as u32);
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// What the statistics need of one trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Trial index.
    pub index: u64,
    /// Head start `(x, z)`, m.
    pub start: DVec2,
    /// Why the trial has no measurements, if it has none.
    pub failure: Option<Failure>,
    /// Scattering angle, rad.
    pub theta: f64,
    /// Which parts touched.
    pub interaction: Interaction,
    /// Side touched (+1 right, -1 left, 0 none).
    pub side: i8,
    /// Turned toward the side touched.
    pub attractive: bool,
    /// Longest and second-longest head contacts, s.
    pub tau_max: f64,
    /// Second-longest head contact, s.
    pub tau_second: f64,
    /// Number of head contacts.
    pub head_contacts: usize,
    /// Sum of every segment's contact windows, s.
    pub tau_body: f64,
    /// Transit time, s.
    pub t_transit: f64,
    /// Impact location, rad.
    pub phi: Option<f64>,
    /// Wave phase, rad.
    pub eta: Option<f64>,
    /// Flagged unphysical (left out of statistics).
    pub unphysical: bool,
    /// The longest head contact's window, s.
    #[serde(default)]
    pub contact: Option<Window>,
    /// The post of the longest head contact.
    #[serde(default)]
    pub post: Option<usize>,
    /// The head's velocity direction as it left its longest contact, rad.
    #[serde(default)]
    pub alpha: Option<f64>,
    /// The post tangent's direction at that moment, rad.
    #[serde(default)]
    pub gamma: Option<f64>,
}

impl Summary {
    /// Trial `index`, from `start`, that has no measurements because of `failure`.
    pub fn failed(index: u64, start: DVec2, failure: Failure) -> Self {
        Self {
            failure: Some(failure),
            ..Self::blank(index, start)
        }
    }

    /// Trial `index`, from `start`, with nothing measured yet.
    fn blank(index: u64, start: DVec2) -> Self {
        Self {
            index,
            start,
            failure: None,
            theta: 0.0,
            interaction: Interaction::None,
            side: 0,
            attractive: false,
            tau_max: 0.0,
            tau_second: 0.0,
            head_contacts: 0,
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

    /// The summary of `record`.
    pub fn of(record: &TrialRecord) -> Self {
        let mut s = Self::blank(record.index, record.start);
        match &record.outcome {
            Err(f) => s.failure = Some(f.clone()),
            Ok(m) => {
                s.theta = m.theta;
                s.interaction = m.interaction;
                s.side = m.side;
                s.attractive = m.attractive;
                s.tau_max = m.tau_max;
                s.tau_second = m.tau_second;
                s.head_contacts = m.head_windows.len();
                s.tau_body = m.tau_body;
                s.t_transit = m.t_transit;
                s.phi = m.phi;
                s.eta = m.eta;
                s.unphysical = m.unphysical;
                s.contact = m
                    .head_windows
                    .iter()
                    .copied()
                    .max_by(|a, b| a.duration().total_cmp(&b.duration()));
                s.post = m.post;
                s.alpha = m.alpha;
                s.gamma = m.gamma;
            }
        }
        s
    }

    /// Whether the trial counts in statistics: measured and physical.
    pub fn counts(&self) -> bool {
        self.failure.is_none() && !self.unphysical
    }
}

/// A mergeable ensemble: the map's pixel counts and the trials' summaries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ensemble {
    /// The map's grid.
    pub grid: MapGrid,
    /// For each pixel, how many trials' heads passed over it.
    pub counts: Vec<u32>,
    /// Summaries, ordered by trial index.
    pub trials: Vec<Summary>,
}

/// Why two ensembles cannot merge.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MergeError {
    /// The grids differ.
    #[error("the ensembles' map grids differ")]
    Grid,
    /// The same trial index is in both.
    #[error("trial {0} is in both ensembles")]
    Duplicate(u64),
}

impl Ensemble {
    /// An empty ensemble over `grid`.
    pub fn new(grid: MapGrid) -> Self {
        Self {
            grid,
            counts: vec![0; grid.nx * grid.nz],
            trials: Vec::new(),
        }
    }

    /// Number of trials added, failed ones included.
    pub fn len(&self) -> usize {
        self.trials.len()
    }

    /// Whether no trial has been added.
    pub fn is_empty(&self) -> bool {
        self.trials.is_empty()
    }

    /// Adds one trial. Its head path counts on the map unless the trial failed or was flagged
    /// unphysical.
    pub fn add(&mut self, record: &TrialRecord) {
        let pixels = self.grid.pixels_crossed(&record.path);
        self.add_parts(Summary::of(record), &pixels);
    }

    /// Adds a trial from its summary and the map pixels its head crossed
    /// ([`MapGrid::pixels_crossed`] on this ensemble's grid): what a worker sends back instead
    /// of the whole record. Pixels outside the grid are ignored.
    pub fn add_parts(&mut self, summary: Summary, pixels: &[u32]) {
        if summary.counts() {
            for &i in pixels {
                if let Some(c) = self.counts.get_mut(i as usize) {
                    *c += 1;
                }
            }
        }
        let at = self.trials.partition_point(|t| t.index < summary.index);
        self.trials.insert(at, summary);
    }

    /// A 64-bit FNV-1a hash of every trial's summary (in index order, as JSON) and of the
    /// map's counts: two ensembles with the same fingerprint hold the same results, whatever
    /// order their trials arrived in or wherever they ran.
    pub fn fingerprint(&self) -> u64 {
        let mut hash = FNV_START;
        for t in &self.trials {
            hash = fnv1a(
                hash,
                serde_json::to_string(t).unwrap_or_default().as_bytes(),
            );
        }
        for c in &self.counts {
            hash = fnv1a(hash, &c.to_le_bytes());
        }
        hash
    }

    /// Adds every trial of `other`. The result is the same as adding them one by one.
    pub fn merge(&mut self, other: &Ensemble) -> Result<(), MergeError> {
        if self.grid != other.grid {
            return Err(MergeError::Grid);
        }
        for t in &other.trials {
            if self
                .trials
                .binary_search_by_key(&t.index, |s| s.index)
                .is_ok()
            {
                return Err(MergeError::Duplicate(t.index));
            }
        }
        for (c, o) in self.counts.iter_mut().zip(&other.counts) {
            *c += o;
        }
        self.trials.extend(other.trials.iter().cloned());
        self.trials.sort_by_key(|t| t.index);
        Ok(())
    }

    /// Why the trials that do not count in statistics do not, in words, by how many: "4 timed
    /// out, 1 unphysical"; empty if every trial counts.
    pub fn not_counted(&self) -> String {
        let mut tally: Vec<(&str, usize)> = Vec::new();
        for trial in self.trials.iter().filter(|t| !t.counts()) {
            let why = trial
                .failure
                .as_ref()
                .map_or("unphysical", Failure::in_words);
            match tally.iter_mut().find(|(w, _)| *w == why) {
                Some((_, n)) => *n += 1,
                None => tally.push((why, 1)),
            }
        }
        let parts: Vec<String> = tally.iter().map(|(why, n)| format!("{n} {why}")).collect();
        parts.join(", ")
    }

    /// Trials that count in statistics.
    pub fn used(&self) -> impl Iterator<Item = &Summary> {
        self.trials.iter().filter(|t| t.counts())
    }

    /// The probability map: for each pixel, the fraction of counted trials whose head passed
    /// over it.
    pub fn probability(&self) -> Vec<f64> {
        let n = self.used().count().max(1) as f64;
        self.counts.iter().map(|&c| f64::from(c) / n).collect()
    }

    /// The probability at the top of a map's colour scale: the 99.5th percentile of the lit
    /// pixels, so that the few pixels hugging a post do not wash out the rest.
    pub fn colour_scale(&self) -> f64 {
        colour_scale_of(&self.probability())
    }
}

/// [`Ensemble::colour_scale`] of an already computed [`Ensemble::probability`], for callers
/// that need both and should not compute the map twice.
pub fn colour_scale_of(probability: &[f64]) -> f64 {
    let mut lit: Vec<f64> = probability.iter().copied().filter(|&v| v > 0.0).collect();
    lit.sort_by(f64::total_cmp);
    quantile(&lit, 0.995).max(1e-12)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::trial::Measures;

    /// The trials left out of the statistics are told by why, in words.
    #[test]
    fn trials_not_counted_say_why() {
        let mut e = Ensemble::new(MapGrid::default());
        assert_eq!(e.not_counted(), "");
        e.add(&record(0, 0.1, Vec::new()));
        for index in [1, 3] {
            e.add_parts(Summary::failed(index, DVec2::ZERO, Failure::TimedOut), &[]);
        }
        let mut odd = Summary::of(&record(2, 0.2, Vec::new()));
        odd.unphysical = true;
        e.add_parts(odd, &[]);
        assert_eq!(e.not_counted(), "2 timed out, 1 unphysical");
        assert_eq!(e.used().count(), 1);
    }

    fn record(index: u64, theta: f64, path: Vec<[f32; 2]>) -> TrialRecord {
        TrialRecord {
            index,
            start: DVec2::ZERO,
            outcome: Ok(Measures {
                theta,
                interaction: Interaction::Head,
                side: 1,
                attractive: theta < 0.0,
                head_windows: vec![Window {
                    start: 1.0,
                    end: 1.0 + theta.abs(),
                }],
                tau_max: theta.abs(),
                tau_second: 0.0,
                tau_body: theta.abs(),
                t_transit: 8.0,
                phi: Some(-1.0),
                eta: Some(0.5),
                alpha: None,
                gamma: None,
                post: Some(0),
                unphysical: false,
                tracking: Default::default(),
            }),
            path,
            duration: 40.0,
        }
    }

    fn path(x: f32) -> Vec<[f32; 2]> {
        (0..100).map(|i| [x, -0.5 + 0.01 * i as f32]).collect()
    }

    #[test]
    fn a_straight_path_marks_one_column_of_pixels_once() {
        let grid = MapGrid::default();
        let crossed = grid.pixels_crossed(&path(0.0012));
        // From z = -0.5 to 0.49: the 199 pixels of 5 mm it touches, each once.
        assert_eq!(crossed.len(), 199);
        let mut e = Ensemble::new(grid);
        e.add(&record(0, 0.1, path(0.0012)));
        e.add(&record(1, -0.1, path(0.0012)));
        let p = e.probability();
        let Some(on) = grid.pixel_of(DVec2::new(0.0012, 0.0)) else {
            panic!("on the grid");
        };
        assert_eq!(p[on], 1.0);
        assert_eq!(p.iter().filter(|&&v| v > 0.0).count(), 199);
    }

    #[test]
    fn merging_shards_equals_the_whole() {
        // Shards of a 40-trial ensemble, merged in a scrambled order, equal the ensemble built
        // in one piece, down to every statistic.
        let records: Vec<TrialRecord> = (0..40)
            .map(|i| {
                let theta = ((i * 37 % 23) as f64 - 11.0) * 0.02;
                record(i, theta, path(-0.2 + 0.01 * (i % 17) as f32))
            })
            .collect();
        let grid = MapGrid::default();
        let mut whole = Ensemble::new(grid);
        for r in &records {
            whole.add(r);
        }
        let mut shards: Vec<Ensemble> = (0..3).map(|_| Ensemble::new(grid)).collect();
        for r in &records {
            shards[(r.index as usize * 7) % 3].add(r);
        }
        let mut merged = Ensemble::new(grid);
        for s in shards.iter().rev() {
            merged.merge(s).expect("disjoint shards");
        }
        assert_eq!(merged, whole);
        assert_eq!(merged.statistics(0.94, 3), whole.statistics(0.94, 3));
        // A trial cannot be counted twice.
        assert!(merged.merge(&shards[0]).is_err());
    }
}
