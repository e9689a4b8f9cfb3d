//! Runs handed to the host's pool of workers: handing an ensemble over, heeding what the pool
//! says (and falling back to the page's thread when it fails), and carrying on a run each frame,
//! the same way for an ensemble, a pair ensemble and a design search ([`PooledRun`]).

use super::messages::Messages;
use crate::live::design::LiveDesign;
use crate::live::ensemble::LiveEnsemble;
use crate::live::pairs::LivePairs;
use crate::pool::{Finished, TrialPool};

/// Says that trials moved back onto the page's own thread, and why.
pub(super) fn fallback_notice(why: &str) -> String {
    format!(
        "Trials run on the page's own thread, more slowly: the background workers are \
         unavailable ({why})."
    )
}

/// Hands `run` to `pool` as job `next_job` (then counted), in place of any earlier job, if
/// there is a working pool; a failed pool leaves it to the page's thread, and says so.
pub(super) fn hand_to_pool(
    pool: &mut Option<Box<dyn TrialPool>>,
    next_job: &mut u64,
    run: &mut LiveEnsemble,
    said: &mut Messages,
) {
    let Some(pool) = pool else {
        return;
    };
    match pool.failure() {
        None => {
            pool.cancel();
            run.run_on(pool.as_mut(), *next_job);
            *next_job += 1;
        }
        Some(why) => said.notice = Some(fallback_notice(&why)),
    }
}

/// Passes on what `pool` has to tell the user; if it has failed, cancels what it still holds
/// and says so, and returns true: the caller then runs the rest on the page's thread.
pub(super) fn heed(pool: &mut dyn TrialPool, said: &mut Messages) -> bool {
    if let Some(notice) = pool.notice() {
        said.notice = Some(notice);
    }
    let Some(why) = pool.failure() else {
        return false;
    };
    pool.cancel();
    said.notice = Some(fallback_notice(&why));
    true
}

/// A run whose trials a pool job may hold, or else the page's thread runs.
pub(super) trait PooledRun {
    /// The pool job running it, if any.
    fn job(&self) -> Option<u64>;
    /// Adds what the pool finished.
    fn take(&mut self, finished: Vec<Finished>);
    /// Carries on without the pool, on the page's thread.
    fn fall_back(&mut self);
    /// Runs a trial on the page's thread.
    fn advance(&mut self);
}

/// Carries `run` on by a frame: takes what the pool finished if a pool job runs it (falling
/// back to the page's thread if the pool failed), or else runs a trial here.
pub(super) fn carry_on(
    pool: &mut Option<Box<dyn TrialPool>>,
    run: &mut impl PooledRun,
    said: &mut Messages,
) {
    match (pool, run.job()) {
        (Some(pool), Some(_)) => {
            run.take(pool.drain());
            if heed(pool.as_mut(), said) {
                run.fall_back();
            }
        }
        _ => run.advance(),
    }
}

/// Implements [`PooledRun`] by the run's own methods of the same names.
macro_rules! pooled {
    ($($run:ty),*) => {$(
        impl PooledRun for $run {
            fn job(&self) -> Option<u64> {
                <$run>::job(self)
            }
            fn take(&mut self, finished: Vec<Finished>) {
                <$run>::take(self, finished);
            }
            fn fall_back(&mut self) {
                <$run>::fall_back(self);
            }
            fn advance(&mut self) {
                <$run>::advance(self);
            }
        }
    )*};
}

pooled!(LiveEnsemble, LivePairs, LiveDesign);
