//! The [`Keeper`]: what it keeps of the run begun, how it writes batches within the bound,
//! and the run's lease (see the module above for the whole story).

use super::index::{Index, Run};
use super::keys::{INDEX, PREFIX, batch_key, plan_key};
use super::lease::{self, Lease};
use super::record;
use super::shelf::Shelf;
use sim::Plan;
use sim::experiment::ensemble::Summary;
use std::collections::BTreeSet;
use web_time::{Duration, Instant};

/// The most characters of kept trials on a shelf that gives no bound of its own: 4 MB, under
/// the 5 MB of `localStorage` every browser gives a page, with room left for the lab's
/// remembered state.
pub const BOUND: usize = 4_000_000;
/// A batch is written once it holds this many trials...
pub const BATCH: usize = 16;
/// ... or once its first trial has waited this long.
pub const FLUSH_EVERY: Duration = Duration::from_millis(1_000);
/// Room allowed for the index beyond its size when last written, characters.
const INDEX_SLACK: usize = 512;

/// The trials of a set-up kept from an earlier visit, as the lab offers them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kept {
    /// Trials kept.
    pub kept: u64,
    /// Trials of the set-up.
    pub total: u64,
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
    /// When this tab last wrote the run's lease (the wall clock, ms); none once released.
    leased_ms: Option<u64>,
    /// The round of the run's lease (how often the run changed hands before this tab took it).
    round: u64,
}

/// The wall clock: the time since 1970.
fn since_1970() -> Duration {
    web_time::SystemTime::now()
        .duration_since(web_time::UNIX_EPOCH)
        .unwrap_or_default()
}

/// The wall clock, ms since 1970.
fn wall_ms() -> u64 {
    since_1970().as_millis() as u64
}

/// Keeps finished trials on a shelf, within a bound, and reads them back.
pub struct Keeper {
    pub(super) shelf: Box<dyn Shelf>,
    bound: usize,
    pub(super) index: Index,
    /// Characters of the index when last written or read.
    index_chars: usize,
    active: Option<Active>,
    /// What to tell the user.
    pub(super) said: Vec<String>,
    /// This tab's id for leases, made when first needed.
    tab: Option<u64>,
    /// The wall clock leases are timed by, ms (a test's own in tests).
    wall: fn() -> u64,
}

impl Keeper {
    /// Keeps trials on `shelf`, within the bound it gives, or else [`BOUND`].
    pub fn new(shelf: Box<dyn Shelf>) -> Self {
        let bound = shelf.bound().unwrap_or(BOUND);
        Self::with_bound(shelf, bound)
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
            tab: None,
            wall: wall_ms,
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
        // A run's next batches, written by a tab whose index another tab's write then
        // replaced (their writes cross between a tab's batch and its index), are its own.
        for run in &mut self.index.runs {
            while self.shelf.get(&batch_key(run.plan, run.batches)).is_some() {
                run.batches += 1;
            }
        }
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
        lease::tidy(self.shelf.as_mut(), (self.wall)());
    }

    /// Takes in the index as the shelf holds it now, which other tabs may have written
    /// since this one last did (an index that does not read is left to the next load).
    /// Returns true if another tab dropped the run being kept: its trials are then no longer
    /// counted as stored, and the user is told.
    pub(super) fn sync(&mut self) -> bool {
        let own = self.active.as_ref().map(|a| a.plan);
        let (shelf, chars) = match self.shelf.get(INDEX) {
            None => (Index::default(), 0),
            Some(text) => match serde_json::from_str::<Index>(&text) {
                Ok(shelf) => (shelf, INDEX.len() + text.len()),
                Err(_) => return false,
            },
        };
        self.index_chars = chars;
        let dropped = self.index.merge(shelf, own);
        if dropped && let Some(active) = &mut self.active {
            active.stored.clear();
            self.said.push(
                "Another tab of this browser dropped the trials kept of this run (to make room, \
                 or to start over): only those finished from now on are kept."
                    .into(),
            );
        }
        dropped
    }

    /// This tab's id, made on first use.
    fn tab(&mut self) -> u64 {
        *self
            .tab
            .get_or_insert_with(|| lease::new_tab(self.shelf.as_mut(), since_1970().as_nanos()))
    }

    /// The lease another tab holds on plan key `plan`, if one holds it now.
    pub fn holder(&mut self, plan: u64) -> Option<Lease> {
        let (tab, now) = (self.tab(), (self.wall)());
        lease::held_by_another(self.shelf.as_ref(), plan, tab, now)
    }

    /// Whether another tab runs a plan of config key `config` now (as far as the index read
    /// last says which plans it has).
    pub fn running_elsewhere(&mut self, config: u64) -> bool {
        let (tab, now) = (self.tab(), (self.wall)());
        self.index.runs.iter().any(|r| {
            r.config == config
                && lease::held_by_another(self.shelf.as_ref(), r.plan, tab, now).is_some()
        })
    }

    /// Writes this tab's lease on the run being kept.
    fn claim(&mut self) {
        let (tab, now) = (self.tab(), (self.wall)());
        let Some(active) = &mut self.active else {
            return;
        };
        active.leased_ms = Some(now);
        let (plan, round) = (active.plan, active.round);
        let lease = Lease {
            tab,
            at_ms: now,
            round,
        };
        if let Err(why) = lease::write(self.shelf.as_mut(), plan, lease) {
            log::warn!("could not mark this tab as running its set-up: {why}");
        }
    }

    /// Writes what waits of the run being kept and lets go of its lease, so that other tabs
    /// see that it no longer runs here (the run ended or was stopped); its trials stay kept.
    pub fn release(&mut self) {
        self.flush();
        let tab = self.tab();
        if let Some(active) = &mut self.active
            && active.leased_ms.take().is_some()
        {
            lease::release(self.shelf.as_mut(), active.plan, tab);
        }
    }

    /// What the user should be told (trials dropped, the store full), once.
    pub fn said(&mut self) -> Option<String> {
        if self.said.is_empty() {
            return None;
        }
        Some(std::mem::take(&mut self.said).join(" "))
    }

    /// The most characters it keeps on the shelf.
    pub fn bound(&self) -> usize {
        self.bound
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
    /// kept of it, which it returns (as [`Keeper::read`]), and takes its lease: this tab runs
    /// it now (ask [`Keeper::holder`] first whether another does). What was waiting of the
    /// last run is written first, and its lease let go.
    pub fn begin(&mut self, plan: &Plan, config: u64) -> Vec<(Summary, Vec<u32>)> {
        self.release();
        self.sync();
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
        // One round on from whoever held it last: a take-over outranks the tab it takes from.
        let round = lease::read(self.shelf.as_ref(), key).map_or(0, |l| l.round + 1);
        self.active = Some(Active {
            plan: key,
            config,
            total: plan.len(),
            stored: kept.iter().map(|(s, _)| s.index).collect(),
            pending: Vec::new(),
            since: None,
            full: false,
            leased_ms: None,
            round,
        });
        self.claim();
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

    /// Writes the waiting trials if a batch is full or has waited [`FLUSH_EVERY`], and
    /// renews the run's lease every [`lease::RENEW_EVERY_MS`] (or takes it again, if the page
    /// let it go on closing and came back); call it once a frame while the run runs. Returns
    /// true if another tab has taken the run over: what waited is written, and this keeper
    /// keeps no more of it.
    pub fn tick(&mut self) -> bool {
        if self.active.as_ref().is_some_and(|a| {
            a.pending.len() >= BATCH || a.since.is_some_and(|t| t.elapsed() >= FLUSH_EVERY)
        }) {
            self.flush();
        }
        let now = (self.wall)();
        let Some(active) = &self.active else {
            return false;
        };
        let (plan, round) = (active.plan, active.round);
        let due = active
            .leased_ms
            .is_none_or(|at| now.saturating_sub(at) >= lease::RENEW_EVERY_MS);
        // Looked at every frame (one read), so that a run taken over stops at once.
        let own = Lease {
            tab: self.tab(),
            at_ms: now,
            round,
        };
        let other = self.holder(plan);
        if other.is_some_and(|l| l.outranks(own)) {
            self.flush();
            self.active = None;
            self.said.push(
                "Another tab of this browser took this run over: this tab no longer runs it."
                    .into(),
            );
            return true;
        }
        // A lease of another tab that does not outrank this one's was written by the tab this
        // one took the run from, before it heard: this tab writes its own back at once.
        if due || other.is_some() {
            self.claim();
        }
        false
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
        if self.sync()
            && let Some(active) = &mut self.active
        {
            // The batch about to be written is stored again.
            for line in &lines {
                if let Ok((s, _)) = record::decode(line) {
                    active.stored.insert(s.index);
                }
            }
        }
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

    pub(super) fn write_index(&mut self) {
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

    /// Drops every kept run of config key `config`; the run being kept, if of it, starts
    /// again from nothing kept.
    pub fn discard(&mut self, config: u64) {
        self.sync();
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

impl Drop for Keeper {
    /// Writes what waits and lets go of the run's lease: a lab closed (the desktop app, a
    /// test's lab) no longer runs it.
    fn drop(&mut self) {
        self.release();
    }
}

#[cfg(test)]
mod tab_tests;
#[cfg(test)]
pub(super) mod tests;
