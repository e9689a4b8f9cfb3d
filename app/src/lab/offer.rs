//! The offer of kept trials: when the browser kept finished trials of the set-up from an
//! earlier visit (a reloaded tab, a reopened link), a notice at the top of the arena says how
//! many, with **Resume** (add them and run only the missing trials) and **Start over** (drop
//! them and run every trial again). The lab's side of it is here too: which kept trials it
//! can offer, and what Resume and Start over do.

use super::command::Command;
use super::messages::Messages;
use super::remembered::State;
use super::runs::Runs;
use crate::keep::Kept;

impl Runs {
    /// The trials kept from an earlier visit of `config`'s set-up that the lab can add: none
    /// if the ensemble shown is of that set-up and has them all, or if another tab runs it
    /// (its trials are not this tab's to resume or drop; running it here asks first).
    pub fn offer(&mut self, config: &sim::Config) -> Option<Kept> {
        let key = match &self.offered {
            Some((offered, key)) if offered == config => *key,
            _ => {
                let key = crate::keep::config_key(config);
                self.offered = Some((config.clone(), key));
                key
            }
        };
        if self.cleared == Some(key) || self.elsewhere.is_some() {
            return None;
        }
        let mut keeper = self.keeper()?;
        let kept = keeper.offer(key)?;
        if keeper.running_elsewhere(key) {
            return None;
        }
        if let Some(run) = self.ensemble.as_ref().filter(|r| r.config_key() == key) {
            if run.finished() {
                return None;
            }
            let lacks = keeper
                .stored(run.plan_key())
                .is_none_or(|stored| stored.iter().any(|&k| !run.has(k)));
            if !lacks {
                return None;
            }
        }
        Some(kept)
    }

    /// Adds the kept trials of `state`'s set-up to its ensemble, starting it if it is not
    /// running, and runs only the trials missing.
    pub fn resume(&mut self, ctx: &egui::Context, state: &mut State, said: &mut Messages) {
        let key = crate::keep::config_key(&state.config);
        let running = self
            .ensemble
            .as_ref()
            .is_some_and(|r| r.config_key() == key && !r.finished());
        if !running {
            self.start(ctx, state, said, true);
            return;
        }
        let (Some(run), Some(keeper)) = (&mut self.ensemble, &self.keeper) else {
            return;
        };
        let mut keeper = keeper.borrow_mut();
        let added = run.resume(keeper.read(run.plan()));
        if let Some(why) = keeper.said() {
            said.notice = Some(why);
        }
        // The pool is given the job again without the trials just added.
        if added > 0
            && run.job().is_some()
            && let Some(pool) = &mut self.pool
        {
            pool.cancel();
            run.run_on(pool.as_mut(), self.next_job);
            self.next_job += 1;
        }
        ctx.request_repaint();
    }

    /// Drops the kept trials of `state`'s set-up and runs its ensemble from the start; if
    /// another tab runs it now, its trials stay, and starting asks what to do.
    pub fn start_over(&mut self, ctx: &egui::Context, state: &mut State, said: &mut Messages) {
        let key = crate::keep::config_key(&state.config);
        if let Some(mut keeper) = self.keeper()
            && !keeper.running_elsewhere(key)
        {
            keeper.discard(key);
        }
        self.drop_ensemble();
        self.start(ctx, state, said, false);
    }
}

/// The offer as drawn this frame: what it offered and where its buttons are.
pub(super) struct Offered {
    /// The trials offered.
    pub kept: Kept,
    /// The Resume button.
    pub resume: egui::Rect,
    /// The Start over button.
    pub start_over: egui::Rect,
}

/// Shows the offer of `kept` over the arena; `running` says an ensemble of the set-up is
/// running without them, and `room` how much the browser keeps (used, most; characters).
pub(super) fn show(
    ctx: &egui::Context,
    kept: Kept,
    running: bool,
    room: Option<(usize, usize)>,
    commands: &mut Vec<Command>,
) -> Offered {
    let Kept { kept: n, total } = kept;
    let missing = total.saturating_sub(n);
    crate::widgets::noted::notice_area(ctx, "kept-trials-offer")
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .show(ui, |ui| {
                    ui.label(
                        egui::RichText::new(format!(
                            "{n} of {total} trials of this set-up were kept in this browser."
                        ))
                        .strong(),
                    );
                    if running {
                        ui.label(
                            "The ensemble running now can take them instead of running them again.",
                        );
                    }
                    if let Some((used, most)) = room {
                        ui.weak(format!(
                            "Finished trials kept in this browser: {} of at most {}.",
                            megabytes(used),
                            megabytes(most)
                        ));
                    }
                    ui.horizontal(|ui| {
                        let resume = ui.button("Resume").on_hover_text(format!(
                            "Add the {n} kept trials and run only the {missing} missing."
                        ));
                        if resume.clicked() {
                            commands.push(Command::Resume);
                        }
                        let start_over = ui.button("Start over").on_hover_text(format!(
                            "Drop the kept trials and run all {total} again."
                        ));
                        if start_over.clicked() {
                            commands.push(Command::StartOver);
                        }
                        Offered {
                            kept,
                            resume: resume.rect,
                            start_over: start_over.rect,
                        }
                    })
                    .inner
                })
                .inner
        })
        .inner
}

/// `chars` characters of kept trials in megabytes, as the user reads them.
fn megabytes(chars: usize) -> String {
    let mb = chars as f64 / 1e6;
    if mb < 10.0 {
        format!("{mb:.1} MB")
    } else {
        format!("{mb:.0} MB")
    }
}
