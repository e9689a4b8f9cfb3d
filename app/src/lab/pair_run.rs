//! The pair ensemble's driver: it starts a pair ensemble in place of any other run, hands it
//! to the host's pool of workers when there is a working one, and takes in its trials.

use super::messages::Messages;
use super::pooled::{carry_on, fallback_notice};
use super::runs::Runs;
use crate::live::pairs::LivePairs;
use crate::pool::TrialPool;
use sim::experiment::pair::PairSetup;

impl Runs {
    /// Starts `trials` trials of the calibrated pair `setup`, placed by `seed`, in place of
    /// any ensemble or field run, on the pool if there is a working one.
    pub fn start_pairs(
        &mut self,
        ctx: &egui::Context,
        (setup, trials, seed): (PairSetup, u64, u64),
        said: &mut Messages,
    ) {
        let mut run = LivePairs::new(setup, seed, trials);
        if let Err(why) = run.check() {
            said.message = Some(format!("This pair ensemble cannot run: {why}"));
            return;
        }
        let stopped = self.running().then(|| {
            "The run under way was stopped for the pair ensemble (trials it kept stay kept)."
                .to_owned()
        });
        self.drop_ensemble();
        self.serial += 1;
        // A message (a link's warning, say) stays: nothing was wrong with the set-up.
        said.notice = self
            .hand_over(
                |pool, id| run.run_on(pool, id),
                "Pair trials run on the page's own thread, one a frame.",
            )
            .or(stopped);
        self.pairs = Some(run);
        ctx.request_repaint();
    }

    /// Hands a run to the pool by `start` (with the pool and the job's number, then counted)
    /// if there is a working pool; otherwise returns what to tell the user: why the pool
    /// failed, or `here` when there is none.
    pub(super) fn hand_over(
        &mut self,
        start: impl FnOnce(&mut dyn TrialPool, u64),
        here: &str,
    ) -> Option<String> {
        match self.pool.as_mut() {
            Some(pool) => match pool.failure() {
                None => {
                    start(pool.as_mut(), self.next_job);
                    self.next_job += 1;
                    None
                }
                Some(why) => Some(fallback_notice(&why)),
            },
            None => Some(here.to_owned()),
        }
    }

    /// Takes the workers' finished pair trials, or runs one here, until the pair ensemble
    /// has finished.
    pub(super) fn advance_pairs(&mut self, ctx: &egui::Context, said: &mut Messages) {
        let Some(run) = self.pairs.as_mut().filter(|r| !r.finished()) else {
            return;
        };
        carry_on(&mut self.pool, run, said);
        ctx.request_repaint();
    }
}
