//! The index of kept runs, and how a tab takes in what other tabs of the same browser wrote
//! to it since it last looked.

use serde::{Deserialize, Serialize};

/// One kept run, as the index lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Run {
    /// Its plan's key.
    pub plan: u64,
    /// Its config's key.
    pub config: u64,
    /// Trials of its plan.
    pub total: u64,
    /// Trials kept.
    pub kept: u64,
    /// Its batches are numbered `0..batches`.
    pub batches: u32,
    /// Characters of its batches' keys and values.
    pub size: usize,
    /// When it was last written to (the index's clock).
    pub touched: u64,
}

/// The index of kept runs.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct Index {
    /// Counts writes, to order runs by age.
    pub clock: u64,
    /// The kept runs.
    pub runs: Vec<Run>,
}

impl Index {
    /// Takes in `shelf`, the index as the shelf holds it now (other tabs may have written it):
    /// its runs replace this one's, and runs it no longer lists (another tab dropped them) go,
    /// except the run of plan key `own`, which this tab is writing: this tab's record of it
    /// stays, unless the shelf's has more batches (another tab took the run over and wrote
    /// after it, so the next batch must not overwrite one of theirs). Returns true if the
    /// shelf no longer lists that run although this tab had written to it: another tab
    /// dropped it (to make room, or to start over), batches and all.
    pub fn merge(&mut self, shelf: Index, own: Option<u64>) -> bool {
        let mine = own.and_then(|p| self.runs.iter().find(|r| r.plan == p).cloned());
        self.clock = self.clock.max(shelf.clock);
        self.runs = shelf.runs;
        let Some(mine) = mine else {
            return false;
        };
        match self.runs.iter_mut().find(|r| r.plan == mine.plan) {
            Some(theirs) if theirs.batches > mine.batches => false,
            Some(theirs) => {
                *theirs = mine;
                false
            }
            None if mine.batches > 0 => true,
            None => {
                self.runs.push(mine);
                false
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(plan: u64, batches: u32) -> Run {
        Run {
            plan,
            config: plan * 10,
            total: 100,
            kept: u64::from(batches) * 16,
            batches,
            size: batches as usize * 30_000,
            touched: u64::from(batches),
        }
    }

    #[test]
    fn the_shelf_wins_but_for_the_run_this_tab_writes() {
        let mut mine = Index {
            clock: 5,
            runs: vec![run(1, 3), run(2, 4), run(3, 1)],
        };
        // Another tab wrote more of run 2, dropped run 3 and began run 4.
        let shelf = Index {
            clock: 9,
            runs: vec![run(1, 2), run(2, 6), run(4, 1)],
        };
        let mut merged = mine.clone();
        assert!(!merged.merge(shelf.clone(), Some(1)));
        assert_eq!(merged.clock, 9);
        assert_eq!(merged.runs, vec![run(1, 3), run(2, 6), run(4, 1)]);
        // Without a run of its own, this tab takes the shelf's as it is.
        let mut idle = mine.clone();
        assert!(!idle.merge(shelf.clone(), None));
        assert_eq!(idle.runs, shelf.runs);
        // Its own run, written to and since dropped by another tab, is said to be gone.
        let mut dropped = mine.clone();
        assert!(dropped.merge(shelf.clone(), Some(3)));
        assert_eq!(dropped.runs, shelf.runs);
        // Not yet written (no batches), it stays; one the shelf has more of is theirs.
        mine.runs[2] = run(3, 0);
        assert!(!mine.merge(shelf.clone(), Some(3)));
        assert_eq!(mine.runs, vec![run(1, 2), run(2, 6), run(4, 1), run(3, 0)]);
        let mut behind = Index {
            clock: 1,
            runs: vec![run(2, 5)],
        };
        assert!(!behind.merge(shelf, Some(2)));
        assert_eq!(behind.runs, vec![run(1, 2), run(2, 6), run(4, 1)]);
    }
}
