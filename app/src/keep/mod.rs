//! The browser keeps what it has done: each finished trial of an ensemble is stored on the
//! host's [`Shelf`] (the page's `localStorage`) as it finishes, in small batches, so a
//! reloaded tab or a reopened set-up can resume instead of starting over.
//!
//! **Keys.** A run is kept under the hash of its whole [`Plan`] (the calibrated set-up,
//! placement, seed, trials and shard): trials are only ever resumed into the very plan that
//! ran them. It also notes the hash of the [`sim::Config`] it came from, so the lab can offer
//! kept trials for a set-up before calibrating it; a run of the same config but another plan
//! (another version of the lab) is dropped when that config runs.
//!
//! **Records.** One text line per trial ([`record`]), lines written in batches of up to
//! [`BATCH`] trials or every [`FLUSH_EVERY`], one shelf key per batch
//! (`snake-scatter/kept/v1/<plan>/<n>`), and an index of the runs
//! (`snake-scatter/kept/v1/index`). Whatever under the prefix does not read is dropped with
//! a message, never a panic.
//!
//! **Bound.** At most [`BOUND`] characters (keys, values and the index; the text is ASCII, so
//! that many bytes) are kept. When a batch would pass it, the runs written least recently go
//! first, and the user is told; a run that alone fills the bound stops being kept, with a
//! message. A shelf that refuses a write (the browser's own quota) is treated the same way.

pub mod record;
mod shelf;

pub use shelf::{MemoryShelf, Shelf};

use serde::{Deserialize, Serialize};
use sim::Plan;
use sim::experiment::ensemble::Summary;
use std::collections::BTreeSet;
use web_time::{Duration, Instant};

/// Every key of the lab's on the shelf starts with this.
pub const PREFIX: &str = "snake-scatter/kept/v1/";
/// The key of the index of kept runs.
const INDEX: &str = "snake-scatter/kept/v1/index";
/// The most characters of kept trials on the shelf: 4 MB, under the 5 MB of `localStorage`
/// every browser gives a page, with room left for the lab's remembered state.
pub const BOUND: usize = 4_000_000;
/// A batch is written once it holds this many trials...
pub const BATCH: usize = 16;
/// ... or once its first trial has waited this long.
pub const FLUSH_EVERY: Duration = Duration::from_millis(1_000);
/// Room allowed for the index beyond its size when last written, characters.
const INDEX_SLACK: usize = 512;

/// A 64-bit FNV-1a hash of `text`.
fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, b| {
        (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The key of `plan`'s kept trials.
pub fn plan_key(plan: &Plan) -> u64 {
    fnv(&serde_json::to_string(plan).unwrap_or_default())
}

/// The key by which `config`'s kept trials are offered.
pub fn config_key(config: &sim::Config) -> u64 {
    fnv(&serde_json::to_string(config).unwrap_or_default())
}

/// The shelf key of batch `n` of the run of plan `plan`.
fn batch_key(plan: u64, n: u32) -> String {
    format!("{PREFIX}{plan:016x}/{n}")
}

/// The trials of a set-up kept from an earlier visit, as the lab offers them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kept {
    /// Trials kept.
    pub kept: u64,
    /// Trials of the set-up.
    pub total: u64,
}

/// One kept run, as the index lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Run {
    /// Its plan's key.
    plan: u64,
    /// Its config's key.
    config: u64,
    /// Trials of its plan.
    total: u64,
    /// Trials kept.
    kept: u64,
    /// Its batches are numbered `0..batches`.
    batches: u32,
    /// Characters of its batches' keys and values.
    size: usize,
    /// When it was last written to (the index's clock).
    touched: u64,
}

/// The index of kept runs.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Index {
    /// Counts writes, to order runs by age.
    clock: u64,
    /// The kept runs.
    runs: Vec<Run>,
}

/// The run being kept now.
struct Active {
    plan: u64,
    config: u64,
    total: u64,
    /// Trials on the shelf or waiting to be written.
    stored: BTreeSet<u64>,
    /// Lines waiting to be written, and since when.
    pending: Vec<String>,
    since: Option<Instant>,
    /// The bound or the browser stopped this run's keeping.
    full: bool,
}

/// Keeps finished trials on a shelf, within a bound, and reads them back.
pub struct Keeper {
    shelf: Box<dyn Shelf>,
    bound: usize,
    index: Index,
    /// Characters of the index when last written or read.
    index_chars: usize,
    active: Option<Active>,
    /// What to tell the user.
    said: Vec<String>,
}

impl Keeper {
    /// Keeps trials on `shelf`, within [`BOUND`].
    pub fn new(shelf: Box<dyn Shelf>) -> Self {
        Self::with_bound(shelf, BOUND)
    }

    /// Keeps trials on `shelf`, within `bound` characters; reads what it kept before, and
    /// drops what does not read.
    pub fn with_bound(shelf: Box<dyn Shelf>, bound: usize) -> Self {
        let mut keeper = Self {
            shelf,
            bound,
            index: Index::default(),
            index_chars: 0,
            active: None,
            said: Vec::new(),
        };
        keeper.load();
        keeper
    }

    fn load(&mut self) {
        if let Some(text) = self.shelf.get(INDEX) {
            match serde_json::from_str::<Index>(&text) {
                Ok(index) => {
                    self.index = index;
                    self.index_chars = INDEX.len() + text.len();
                }
                Err(e) => {
                    self.said.push(format!(
                        "The trials this browser kept could not be read ({e}), so they were \
                         dropped."
                    ));
                    self.shelf.remove(INDEX);
                }
            }
        }
        // A run listed twice is listed once.
        let mut seen = BTreeSet::new();
        self.index.runs.retain(|r| seen.insert(r.plan));
        // Batches the index does not name (written just before the page closed, or left by
        // a damaged index) are dropped.
        let named: BTreeSet<String> = self
            .index
            .runs
            .iter()
            .flat_map(|r| (0..r.batches).map(|n| batch_key(r.plan, n)))
            .collect();
        for key in self.shelf.keys() {
            if key.starts_with(PREFIX) && key != INDEX && !named.contains(&key) {
                self.shelf.remove(&key);
            }
        }
    }

    /// What the user should be told (trials dropped, the store full), once.
    pub fn said(&mut self) -> Option<String> {
        if self.said.is_empty() {
            return None;
        }
        Some(std::mem::take(&mut self.said).join(" "))
    }

    /// The characters kept on the shelf (an estimate for the index).
    pub fn used(&self) -> usize {
        self.index.runs.iter().map(|r| r.size).sum::<usize>() + self.index_chars + INDEX_SLACK
    }

    /// The trials kept of the set-up of config key `config` (the most recently written run
    /// of it), if any.
    pub fn offer(&self, config: u64) -> Option<Kept> {
        self.index
            .runs
            .iter()
            .filter(|r| r.config == config && r.kept > 0)
            .max_by_key(|r| r.touched)
            .map(|r| Kept {
                kept: r.kept,
                total: r.total,
            })
    }

    /// The trials of plan key `plan` kept or waiting to be, if it is the run being kept.
    pub fn stored(&self, plan: u64) -> Option<&BTreeSet<u64>> {
        self.active
            .as_ref()
            .filter(|a| a.plan == plan)
            .map(|a| &a.stored)
    }

    /// Starts keeping the trials of `plan` (of config key `config`), after what it already
    /// kept of it, which it returns (as [`Keeper::read`]); what was waiting of the last run is
    /// written first.
    pub fn begin(&mut self, plan: &Plan, config: u64) -> Vec<(Summary, Vec<u32>)> {
        self.flush();
        let key = plan_key(plan);
        let stale: Vec<usize> = (0..self.index.runs.len())
            .filter(|&i| self.index.runs[i].config == config && self.index.runs[i].plan != key)
            .collect();
        if stale.iter().any(|&i| self.index.runs[i].kept > 0) {
            self.said.push(
                "Trials of this set-up kept by another version of the lab were dropped: they \
                 may not match this version's."
                    .into(),
            );
        }
        for i in stale.into_iter().rev() {
            self.evict(i);
        }
        let kept = self.read(plan);
        self.active = Some(Active {
            plan: key,
            config,
            total: plan.len(),
            stored: kept.iter().map(|(s, _)| s.index).collect(),
            pending: Vec::new(),
            since: None,
            full: false,
        });
        kept
    }

    /// Keeps a trial of the run begun, unless it is kept already; it is written with the
    /// next batch.
    pub fn keep(&mut self, summary: &Summary, pixels: &[u32]) {
        let Some(active) = &mut self.active else {
            return;
        };
        if active.full || !active.stored.insert(summary.index) {
            return;
        }
        active.pending.push(record::encode(summary, pixels));
        active.since.get_or_insert_with(Instant::now);
    }

    /// Writes the waiting trials if a batch is full or has waited [`FLUSH_EVERY`]; call it
    /// once a frame.
    pub fn tick(&mut self) {
        if self.active.as_ref().is_some_and(|a| {
            a.pending.len() >= BATCH || a.since.is_some_and(|t| t.elapsed() >= FLUSH_EVERY)
        }) {
            self.flush();
        }
    }

    /// Writes the waiting trials now, as one batch, making room under the bound first.
    pub fn flush(&mut self) {
        let Some(active) = &mut self.active else {
            return;
        };
        let lines = std::mem::take(&mut active.pending);
        active.since = None;
        if lines.is_empty() || active.full {
            return;
        }
        let (plan, config, total) = (active.plan, active.config, active.total);
        let at = match self.index.runs.iter().position(|r| r.plan == plan) {
            Some(at) => at,
            None => {
                self.index.runs.push(Run {
                    plan,
                    config,
                    total,
                    kept: 0,
                    batches: 0,
                    size: 0,
                    touched: self.index.clock,
                });
                self.index.runs.len() - 1
            }
        };
        let key = batch_key(plan, self.index.runs[at].batches);
        let value = lines.join("\n");
        let add = key.len() + value.len();
        let mut evicted = Vec::new();
        while self.used() + add > self.bound {
            match self.oldest_other(plan) {
                Some(i) => evicted.push(self.evict(i)),
                None => break,
            }
        }
        let mut refused = None;
        if self.used() + add > self.bound {
            refused = Some(format!(
                "This run fills the {} MB of finished trials this browser keeps: later trials \
                 are not kept.",
                self.bound as f64 / 1e6
            ));
        } else {
            while let Err(why) = self.shelf.set(&key, &value) {
                match self.oldest_other(plan) {
                    Some(i) => evicted.push(self.evict(i)),
                    None => {
                        refused = Some(format!(
                            "The browser would not keep more trials ({why}): later trials of \
                             this run are not kept."
                        ));
                        break;
                    }
                }
            }
        }
        if let Some(why) = refused {
            if let Some(active) = &mut self.active {
                active.full = true;
                for line in &lines {
                    if let Ok((s, _)) = record::decode(line) {
                        active.stored.remove(&s.index);
                    }
                }
            }
            self.said.push(why);
        } else if let Some(run) = self.index.runs.iter_mut().find(|r| r.plan == plan) {
            run.batches += 1;
            run.size += add;
            run.kept += lines.len() as u64;
            run.touched = self.index.clock;
            self.index.clock += 1;
        }
        if !evicted.is_empty() {
            let trials: u64 = evicted.iter().map(|r| r.kept).sum();
            let runs = evicted.len();
            self.said.push(format!(
                "This browser keeps at most {} MB of finished trials: to make room, the oldest \
                 kept {} ({trials} trials) {} dropped.",
                self.bound as f64 / 1e6,
                if runs == 1 {
                    "run".to_string()
                } else {
                    format!("{runs} runs")
                },
                if runs == 1 { "was" } else { "were" },
            ));
        }
        self.index.runs.retain(|r| r.batches > 0 || r.plan != plan);
        self.write_index();
    }

    /// The index of the run written least recently, other than that of plan key `plan`.
    fn oldest_other(&self, plan: u64) -> Option<usize> {
        (0..self.index.runs.len())
            .filter(|&i| self.index.runs[i].plan != plan)
            .min_by_key(|&i| self.index.runs[i].touched)
    }

    /// Drops run `i` and its batches, and writes the index.
    fn evict(&mut self, i: usize) -> Run {
        let run = self.index.runs.remove(i);
        for n in 0..run.batches {
            self.shelf.remove(&batch_key(run.plan, n));
        }
        self.write_index();
        run
    }

    fn write_index(&mut self) {
        if self.index.runs.is_empty() {
            self.shelf.remove(INDEX);
            self.index_chars = 0;
            return;
        }
        let text = serde_json::to_string(&self.index).unwrap_or_default();
        match self.shelf.set(INDEX, &text) {
            Ok(()) => self.index_chars = INDEX.len() + text.len(),
            Err(why) => self.said.push(format!(
                "The browser would not keep the list of kept trials ({why})."
            )),
        }
    }

    /// The trials kept of `plan`, in the order they were kept. Records that do not read,
    /// that are not of the plan, or that repeat a trial are dropped from the shelf, and the
    /// user is told.
    pub fn read(&mut self, plan: &Plan) -> Vec<(Summary, Vec<u32>)> {
        let key = plan_key(plan);
        let Some(at) = self.index.runs.iter().position(|r| r.plan == key) else {
            return Vec::new();
        };
        let batches = self.index.runs[at].batches;
        let (mut out, mut seen, mut dropped, mut size) = (Vec::new(), BTreeSet::new(), 0, 0);
        let mut missing = 0;
        for n in 0..batches {
            let name = batch_key(key, n);
            let text = self.shelf.get(&name);
            let mut good = Vec::new();
            let mut bad = text.is_none();
            missing += usize::from(text.is_none());
            for line in text.as_deref().unwrap_or("").split('\n') {
                match record::decode(line) {
                    Ok((s, p))
                        if s.index < plan.trials
                            && plan.shard.holds(s.index)
                            && seen.insert(s.index) =>
                    {
                        good.push(line);
                        out.push((s, p));
                    }
                    _ if line.is_empty() => {}
                    _ => {
                        dropped += 1;
                        bad = true;
                    }
                }
            }
            let value = good.join("\n");
            if bad {
                // Smaller than it was, so the shelf takes it; if it does not, the user hears.
                if let Err(why) = self.shelf.set(&name, &value) {
                    self.said.push(format!(
                        "could not rewrite a kept run without its bad lines: {why}"
                    ));
                }
            }
            size += name.len() + value.len();
        }
        let run = &mut self.index.runs[at];
        let kept = out.len() as u64;
        if (run.kept, run.size) != (kept, size) {
            (run.kept, run.size) = (kept, size);
            self.write_index();
        }
        if dropped > 0 {
            self.said.push(format!(
                "{dropped} kept record{} of this set-up could not be read and {} dropped; \
                 {} will run again.",
                if dropped == 1 { "" } else { "s" },
                if dropped == 1 { "was" } else { "were" },
                if dropped == 1 {
                    "its trial"
                } else {
                    "their trials"
                },
            ));
        }
        if missing > 0 {
            self.said.push(
                "Part of the trials kept of this set-up was missing; those trials will run \
                 again."
                    .into(),
            );
        }
        out
    }

    /// Drops every kept run of config key `config`; the run being kept, if of it, starts
    /// again from nothing kept.
    pub fn discard(&mut self, config: u64) {
        while let Some(i) = self.index.runs.iter().position(|r| r.config == config) {
            self.evict(i);
        }
        if let Some(active) = self.active.as_mut().filter(|a| a.config == config) {
            active.stored.clear();
            active.pending.clear();
            active.since = None;
            active.full = false;
        }
    }
}

#[cfg(test)]
mod tests;
