//! The plan of an ensemble: which trials it runs and where each one's head starts.
//!
//! A [`Plan`] is the set-up, the placement, the seed, the number of trials and the [`Shard`]
//! of them to run. Every caller that runs trials — the command line on its threads, the
//! desktop lab's thread pool, the page's Web Workers, the tests — asks a plan for the trials'
//! inputs, so a trial is the same wherever it runs.

use super::trial::{Placement, Setup, TrialRecord};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// One shard of an ensemble: the trials whose index modulo `count` is `index`. Make one with
/// [`Shard::new`] or [`Shard::parse`]; JSON is read through the same check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ShardFields")]
pub struct Shard {
    /// Which shard, `0..count`.
    pub index: u64,
    /// How many shards the ensemble is cut into (at least 1).
    pub count: u64,
}

/// Why a shard cannot be had.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// `index` is not below `count`.
    #[error("a shard is i/n with 0 <= i < n, e.g. 0/4, got {index}/{count}")]
    OutOfRange {
        /// The shard's index.
        index: u64,
        /// The number of shards.
        count: u64,
    },
    /// The text is not `i/n` with `0 <= i < n`.
    #[error("expected i/n with 0 <= i < n, e.g. 0/4, got {0:?}")]
    Unreadable(String),
}

/// A shard as it is written, before [`Shard::new`] checks it.
#[derive(Deserialize)]
struct ShardFields {
    index: u64,
    count: u64,
}

impl TryFrom<ShardFields> for Shard {
    type Error = ShardError;

    fn try_from(fields: ShardFields) -> Result<Self, ShardError> {
        Shard::new(fields.index, fields.count)
    }
}

impl Default for Shard {
    /// The whole ensemble.
    fn default() -> Self {
        Self::WHOLE
    }
}

impl Shard {
    /// The whole ensemble, as one shard.
    pub const WHOLE: Self = Self { index: 0, count: 1 };

    /// Shard `index` of `count`, or why there is none.
    pub fn new(index: u64, count: u64) -> Result<Self, ShardError> {
        if index < count {
            Ok(Self { index, count })
        } else {
            Err(ShardError::OutOfRange { index, count })
        }
    }

    /// Reads `i/n`, e.g. `0/4`.
    pub fn parse(text: &str) -> Result<Self, ShardError> {
        let bad = || ShardError::Unreadable(text.to_string());
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (i, n) = (
            i.trim().parse::<u64>().map_err(|_| bad())?,
            n.trim().parse::<u64>().map_err(|_| bad())?,
        );
        Self::new(i, n).map_err(|_| bad())
    }

    /// Whether trial (or sweep point) `index` is in this shard.
    pub fn holds(&self, index: u64) -> bool {
        index % self.count.max(1) == self.index
    }

    /// How many of `0..trials` this shard holds.
    pub fn len(&self, trials: u64) -> u64 {
        let count = self.count.max(1);
        trials / count + u64::from(trials % count > self.index)
    }
}

/// What one trial needs besides the set-up: its index and where its head starts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialInput {
    /// The trial's index in its ensemble.
    pub index: u64,
    /// The head's start `(x, z)`, m.
    pub start: DVec2,
}

/// An ensemble to run: `trials` trials of `setup`, placed by `placement` from `seed`, of which
/// this plan runs those in `shard`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The calibrated set-up every trial shares.
    pub setup: Setup,
    /// How heads are placed.
    pub placement: Placement,
    /// The placement seed.
    pub seed: u64,
    /// The whole ensemble's size (grid placement needs it), shards included.
    pub trials: u64,
    /// Which of the trials this plan runs.
    pub shard: Shard,
}

impl Plan {
    /// The whole ensemble of `trials` trials.
    pub fn new(setup: Setup, placement: Placement, seed: u64, trials: u64) -> Self {
        Self {
            setup,
            placement,
            seed,
            trials,
            shard: Shard::WHOLE,
        }
    }

    /// The same ensemble, cut to `shard`.
    pub fn sharded(self, shard: Shard) -> Self {
        Self { shard, ..self }
    }

    /// Where trial `index`'s head starts.
    pub fn start(&self, index: u64) -> DVec2 {
        self.setup
            .place(self.placement, self.seed, index, self.trials)
    }

    /// Trial `index`'s inputs.
    pub fn input(&self, index: u64) -> TrialInput {
        TrialInput {
            index,
            start: self.start(index),
        }
    }

    /// The indices this plan runs, in order.
    pub fn indices(&self) -> impl Iterator<Item = u64> + '_ {
        (0..self.trials).filter(|&k| self.shard.holds(k))
    }

    /// The inputs of every trial this plan runs, in index order.
    pub fn inputs(&self) -> impl Iterator<Item = TrialInput> + '_ {
        self.indices().map(|k| self.input(k))
    }

    /// How many trials this plan runs.
    pub fn len(&self) -> u64 {
        self.shard.len(self.trials)
    }

    /// Whether this plan runs no trial.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Runs trial `index` to its end.
    pub fn run(&self, index: u64) -> TrialRecord {
        self.setup.run(index, self.start(index))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_ensemble_once() {
        for trials in [0, 1, 7, 24] {
            let mut seen = Vec::new();
            for i in 0..3 {
                let shard = Shard::new(i, 3).expect("a shard");
                let indices: Vec<u64> = (0..trials).filter(|&k| shard.holds(k)).collect();
                assert_eq!(
                    indices.len() as u64,
                    shard.len(trials),
                    "{trials} trials, shard {i}"
                );
                seen.extend(indices);
            }
            seen.sort_unstable();
            assert_eq!(seen, (0..trials).collect::<Vec<_>>());
        }
    }

    #[test]
    fn shards_read_and_refuse() {
        assert_eq!(Shard::parse("1/4"), Ok(Shard { index: 1, count: 4 }));
        assert_eq!(Shard::parse(" 0 / 1 "), Ok(Shard::WHOLE));
        for bad in ["4/4", "1", "a/2", "-1/2", "1/0", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad:?}");
        }
        // JSON goes through the same check.
        let read = |text: &str| serde_json::from_str::<Shard>(text);
        assert_eq!(
            read(r#"{"index": 2, "count": 3}"#).ok(),
            Shard::new(2, 3).ok()
        );
        assert!(read(r#"{"index": 3, "count": 3}"#).is_err());
        assert!(read(r#"{"index": 0, "count": 0}"#).is_err());
        let shard = Shard::new(1, 4).expect("a shard");
        let json = serde_json::to_string(&shard).expect("serialises");
        assert_eq!(read(&json).ok(), Some(shard));
    }
}
