//! What the lab does about another tab's run of its set-up (`super::elsewhere`): holds the
//! ensemble without running it, watches the other tab's trials arrive, takes the run over, or
//! watches when its own run was taken over.

use super::elsewhere::Watch;
use super::messages::Messages;
use super::pooled::hand_to_pool;
use super::runs::Runs;
use web_time::{Duration, Instant};

/// How often a watching tab reads what the running tab has kept.
const READ_EVERY: Duration = Duration::from_millis(500);

impl Runs {
    /// Whether another tab of the browser runs the plan of key `plan_key`; if it does, this
    /// tab lets go of what it ran, holds the ensemble without running it, and asks what to do.
    pub(super) fn held_elsewhere(&mut self, plan_key: u64) -> bool {
        let held = self.keeper().is_some_and(|mut k| {
            let held = k.holder(plan_key).is_some();
            if held {
                k.release();
            }
            held
        });
        if held {
            if let Some(pool) = &mut self.pool {
                pool.cancel();
            }
            self.elsewhere = Some(Watch::new(false));
        }
        held
    }

    /// Shows the other tab's run here as it goes.
    pub(super) fn watch(&mut self) {
        if let Some(watch) = &mut self.elsewhere {
            watch.watching = true;
            watch.looked_at = None;
        }
    }

    /// Runs the rest of the other tab's run here: takes its lease (the other tab then stops
    /// and watches), adds what it kept, and runs the missing trials.
    pub(super) fn take_over(&mut self, ctx: &egui::Context, said: &mut Messages) {
        if self.elsewhere.take().is_none() {
            return;
        }
        let Some(run) = &mut self.ensemble else {
            return;
        };
        said.notice = None;
        if let Some(keeper) = &self.keeper {
            let mut keeper = keeper.borrow_mut();
            let kept = keeper.begin(run.plan(), run.config_key());
            run.resume(kept);
            if let Some(why) = keeper.said() {
                said.notice = Some(why);
            }
        }
        // Held or taken over, it has no job: without a working pool it runs on this thread.
        hand_to_pool(&mut self.pool, &mut self.next_job, run, said);
        ctx.request_repaint();
    }

    /// This tab's run was taken over by another tab: it stops running it and watches.
    pub(super) fn taken_over(&mut self) {
        if let Some(pool) = &mut self.pool {
            pool.cancel();
        }
        if let Some(run) = &mut self.ensemble {
            run.fall_back();
        }
        self.elsewhere = Some(Watch::new(true));
    }

    /// Every half second: looks whether the other tab still runs the plan (it may stop, or
    /// come back from the background), and, watching, adds what it has kept since the last
    /// read; once every trial is in, there is nothing left to watch.
    pub(super) fn advance_watch(&mut self, ctx: &egui::Context) {
        ctx.request_repaint_after(READ_EVERY);
        let (Some(watch), Some(run), Some(keeper)) =
            (&mut self.elsewhere, &mut self.ensemble, &self.keeper)
        else {
            return;
        };
        if watch.looked_at.is_some_and(|t| t.elapsed() < READ_EVERY) {
            return;
        }
        watch.looked_at = Some(Instant::now());
        let mut keeper = keeper.borrow_mut();
        if watch.watching {
            let (kept, next) = keeper.read_from(run.plan(), watch.next_batch);
            watch.next_batch = next;
            run.resume(kept);
        }
        if run.finished() {
            self.elsewhere = None;
        } else {
            watch.held = keeper.holder(run.plan_key()).is_some();
        }
    }
}
