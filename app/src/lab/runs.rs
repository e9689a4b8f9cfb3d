//! What the lab runs, and how it drives it: the live snake, the ensemble (on the host's pool
//! of workers, or on the UI thread, its finished trials kept by the host if it can keep
//! them), a sweep through gaps (driven from `super::sweep_run`), and the replay of one trial.

use super::elsewhere::Watch;
use super::messages::Messages;
use super::pooled::{carry_on, hand_to_pool};
use super::remembered::State;
use crate::keep::Keeper;
use crate::live::LiveRun;
use crate::live::design::LiveDesign;
use crate::live::ensemble::LiveEnsemble;
use crate::live::field::LiveField;
use crate::live::pairs::LivePairs;
use crate::pool::TrialPool;
use crate::views::inspector::Inspector;
use crate::views::sweep::SweepView;
use sim::{Ensemble, PhysicsConfig, Setup};
use std::cell::{RefCell, RefMut};
use std::rc::Rc;

/// The fastest the live run plays while the head is on a post, simulated seconds per second.
pub const CONTACT_SPEED: f64 = 1.0;

/// A sweep in progress: the gaps to run and how far it has got (`super::sweep_run` drives it).
pub(super) struct SweepRun {
    /// Gaps between post surfaces, m, in the order run.
    pub gaps: Vec<f64>,
    /// The index of the gap being run.
    pub at: usize,
    /// Trials per gap.
    pub trials: u64,
}

/// The last finished single-post ensemble: the reference the remapping view compares a row
/// with.
pub(super) struct Reference {
    /// Its set-up.
    pub setup: Setup,
    /// Its trials.
    pub ensemble: Ensemble,
    /// Which ensemble it was (see [`Runs::serial`]).
    serial: u64,
}

/// Everything that runs, and whether it is paused.
pub(super) struct Runs {
    /// The live snake: it plays on beside ensembles, sweeps and field runs, and is drawn
    /// whenever no other trial is.
    pub live: Option<LiveRun>,
    /// The ensemble being run or last run.
    pub ensemble: Option<LiveEnsemble>,
    /// The field run being run or last run (instead of an ensemble, for fields of posts).
    pub field: Option<LiveField>,
    /// The pair ensemble being run or last run (`super::pair_run`), instead of either.
    pub pairs: Option<LivePairs>,
    /// The design search being run or last run (`super::design_run`), instead of any.
    pub design: Option<LiveDesign>,
    /// Workers for ensembles and field runs, if the host has them.
    pub pool: Option<Box<dyn TrialPool>>,
    /// Keeps finished trials between visits, if the host can; shared with the host's flush
    /// when the page is hidden ([`Runs::flush_on_hide`]).
    pub(super) keeper: Option<Rc<RefCell<Keeper>>>,
    /// Another tab's run of the ensemble's set-up, if another tab runs it
    /// (`super::elsewhere`): the ensemble is then shown, not run, here.
    pub elsewhere: Option<Watch>,
    /// The set-up the offer of kept trials was last looked up for, and its key.
    pub(super) offered: Option<(sim::Config, u64)>,
    /// The set-up (its key) whose run the user cleared: its kept trials are not offered
    /// back until another run starts.
    pub(super) cleared: Option<u64>,
    /// The number of the next pool job.
    pub(super) next_job: u64,
    /// Counts ensembles started, so that a finished one is taken as the reference once and
    /// the map knows a new ensemble from an old one.
    pub serial: u64,
    /// The remapping view's reference.
    pub reference: Option<Reference>,
    /// The set-up of the current physics when no ensemble holds one (for the particle model).
    free_setup: Option<Result<Setup, String>>,
    /// The sweep being run, if one is.
    pub sweep: Option<SweepRun>,
    /// A trial picked in a view or the arena, replayed over the arena and inspected.
    pub replay: Option<Inspector>,
    /// A trial a link asked to replay, once the ensemble has it.
    pub pending_replay: Option<u64>,
    /// Whether playback is paused.
    pub paused: bool,
    /// Take one physics step on the next frame (while paused).
    pub step_once: bool,
}

impl Runs {
    /// Nothing running yet; ensembles go to `pool` if there is one, and their trials are kept
    /// by `keeper` if there is one.
    pub fn new(
        pool: Option<Box<dyn TrialPool>>,
        keeper: Option<Keeper>,
        pending_replay: Option<u64>,
    ) -> Self {
        Self {
            live: None,
            ensemble: None,
            field: None,
            pairs: None,
            design: None,
            pool,
            keeper: keeper.map(|k| Rc::new(RefCell::new(k))),
            elsewhere: None,
            offered: None,
            cleared: None,
            next_job: 1,
            serial: 0,
            reference: None,
            free_setup: None,
            sweep: None,
            replay: None,
            pending_replay,
            paused: false,
            step_once: false,
        }
    }

    /// The keeper of finished trials, if the host keeps them.
    pub(super) fn keeper(&self) -> Option<RefMut<'_, Keeper>> {
        self.keeper.as_ref().map(|k| k.borrow_mut())
    }

    /// The characters of finished trials the browser keeps now, and the most it keeps.
    pub(super) fn store_room(&self) -> Option<(usize, usize)> {
        self.keeper().map(|k| (k.used(), k.bound()))
    }

    /// A flush of the kept trials waiting to be written, for the host to call when the page
    /// is hidden (`false`) or closed (`true`: the run's lease is let go as well, so that a
    /// reload or another tab does not wait for it to lapse); none if nothing is kept.
    pub fn flush_on_hide(&self) -> Option<Box<dyn FnMut(bool)>> {
        let keeper = Rc::downgrade(self.keeper.as_ref()?);
        Some(Box::new(move |closing| {
            // Never while the lab itself holds the keeper (the page's events come between
            // frames, so it does not).
            if let Some(keeper) = keeper.upgrade()
                && let Ok(mut keeper) = keeper.try_borrow_mut()
            {
                if closing {
                    keeper.release();
                } else {
                    keeper.flush();
                }
            }
        }))
    }

    /// Whether an ensemble is running (its set-up is then locked).
    pub fn running(&self) -> bool {
        self.ensemble.as_ref().is_some_and(|e| !e.finished())
            || self.field.as_ref().is_some_and(|f| !f.finished())
            || self.pairs.as_ref().is_some_and(|p| !p.finished())
    }

    /// How many background workers run the ensemble or the field run, if a pool runs it.
    pub fn workers(&self) -> Option<usize> {
        let job = match (&self.field, &self.pairs) {
            (Some(field), _) => field.job(),
            (None, Some(pairs)) => pairs.job(),
            (None, None) => self.ensemble.as_ref().and_then(LiveEnsemble::job),
        };
        match (&self.pool, job) {
            (Some(pool), Some(_)) => Some(pool.size()),
            _ => None,
        }
    }

    /// Starts the live run of `physics` again.
    pub fn restart(&mut self, physics: &PhysicsConfig, said: &mut Messages) {
        self.free_setup = None;
        match LiveRun::new(physics.clone()) {
            Ok(run) => {
                self.live = Some(run);
                said.message = None;
            }
            Err(err) => {
                self.live = None;
                said.message = Some(format!("Could not start the simulation: {err}"));
            }
        }
    }

    /// How many workers have been replaced (they failed or stalled), if a pool runs trials.
    pub fn workers_replaced(&self) -> Option<u64> {
        self.pool.as_ref().map(|p| p.replaced())
    }

    /// What the keeper of trials has to tell the user, once.
    pub fn kept_notice(&mut self) -> Option<String> {
        self.keeper().and_then(|mut k| k.said())
    }

    /// Writes the kept trials waiting to be written (before the page may close).
    pub fn flush_kept(&mut self) {
        if let Some(mut keeper) = self.keeper() {
            keeper.flush();
        }
    }

    /// Drops the ensemble (or the field run, or the pair ensemble) and its results, the replay
    /// and the sweep, and stops the workers; returns whether there was one. An ensemble's
    /// finished trials stay kept.
    pub fn drop_ensemble(&mut self) -> bool {
        if let Some(mut keeper) = self.keeper() {
            keeper.release();
        }
        self.elsewhere = None;
        if let Some(pool) = &mut self.pool {
            pool.cancel();
        }
        self.replay = None;
        self.sweep = None;
        let field = self.field.take().is_some();
        let pairs = self.pairs.take().is_some();
        let design = self.design.take().is_some();
        self.ensemble.take().is_some() || field || pairs || design
    }

    /// Clears the stopped or finished run, and does not offer its kept trials back (they stay
    /// kept, for another visit).
    pub fn clear(&mut self) {
        self.cleared = self
            .ensemble
            .as_ref()
            .map(LiveEnsemble::config_key)
            .or(self.cleared);
        self.drop_ensemble();
    }

    /// Starts the ensemble of `state`'s set-up, on the pool if there is a working one, and
    /// turns the camera to it. Trials kept of it stay kept (and offered), but are not added.
    pub fn start_ensemble(&mut self, ctx: &egui::Context, state: &mut State, said: &mut Messages) {
        self.start(ctx, state, said, false);
    }

    /// Starts the ensemble of `state`'s set-up, with the trials kept of it if `resume`.
    pub(super) fn start(
        &mut self,
        ctx: &egui::Context,
        state: &mut State,
        said: &mut Messages,
        resume: bool,
    ) {
        let config = &state.config;
        if let Err(why) = config
            .validate()
            .map_err(|e| e.to_string())
            .and_then(|()| crate::setup::limits::affordable(config))
        {
            said.message = Some(format!("This set-up cannot run: {why}"));
            return;
        }
        self.cleared = None;
        self.elsewhere = None;
        if config.physics.posts.is_field() {
            self.start_field(state, said);
            ctx.request_repaint();
            return;
        }
        let design = self.design.take().is_some();
        if (self.field.take().is_some() || self.pairs.take().is_some() || design)
            && let Some(pool) = &mut self.pool
        {
            pool.cancel();
        }
        match LiveEnsemble::new(config) {
            Ok(mut run) => {
                self.serial += 1;
                said.notice = None;
                said.message = None;
                state.camera.centre = [0.0, 0.2];
                state.camera.scale = state.camera.scale.min(450.0);
                if self.held_elsewhere(run.plan_key()) {
                    self.ensemble = Some(run);
                    ctx.request_repaint();
                    return;
                }
                if let Some(mut keeper) = self.keeper() {
                    let kept = keeper.begin(run.plan(), run.config_key());
                    if resume {
                        run.resume(kept);
                    }
                }
                if let Some(old) = self.ensemble.as_ref().and_then(LiveEnsemble::job) {
                    log::debug!("job {old} replaced");
                }
                hand_to_pool(&mut self.pool, &mut self.next_job, &mut run, said);
                self.ensemble = Some(run);
                if let Some(why) = self.keeper().and_then(|mut k| k.said()) {
                    said.notice = Some(why);
                }
            }
            Err(err) => said.message = Some(format!("Could not start the ensemble: {err}")),
        }
        ctx.request_repaint();
    }

    /// Starts the field run of `state`'s set-up, in place of any ensemble, on the pool if
    /// there is a working one.
    fn start_field(&mut self, state: &mut State, said: &mut Messages) {
        match LiveField::new(&state.config) {
            Ok(mut run) => {
                self.drop_ensemble();
                self.serial += 1;
                said.message = None;
                said.notice = self.hand_over(
                    |pool, id| run.run_on(pool, id),
                    "Field trials run on the page's own thread, a few milliseconds each frame.",
                );
                self.field = Some(run);
                state.camera.scale = state.camera.scale.min(300.0);
            }
            Err(err) => said.message = Some(format!("Could not start the field run: {err}")),
        }
    }

    /// Replays trial `index` of the ensemble over the arena, with the model's path.
    pub fn start_replay(&mut self, index: u64) {
        let Some(run) = &self.ensemble else {
            return;
        };
        let Some(trial) = run.ensemble().trials.iter().find(|t| t.index == index) else {
            return;
        };
        // Stepped every step, so that the replay shows the whole run-out too.
        self.replay = Some(Inspector::new(
            index,
            run.setup().start_stepped(index, trial.start),
        ));
        self.paused = false;
    }

    /// The set-up the particle model uses: the ensemble's, or one built for the live run of
    /// `config`.
    pub fn model_setup(&mut self, config: &sim::Config) -> Result<Setup, String> {
        if let Some(run) = &self.ensemble {
            return Ok(run.setup().clone());
        }
        self.free_setup
            .get_or_insert_with(|| {
                Setup::new(config.physics.clone(), config.time_cap).map_err(|e| e.to_string())
            })
            .clone()
    }

    /// Keeps a finished single-post ensemble as the reference for remapping.
    pub fn keep_reference(&mut self) {
        let Some(run) = &self.ensemble else {
            return;
        };
        let taken = self
            .reference
            .as_ref()
            .is_some_and(|r| r.serial == self.serial);
        if run.finished()
            && !taken
            && matches!(run.setup().physics.posts, sim::PostLayout::Single { .. })
        {
            self.reference = Some(Reference {
                setup: run.setup().clone(),
                ensemble: run.ensemble().clone(),
                serial: self.serial,
            });
        }
    }

    /// Steps the replay, the ensemble or the live run, as far as one frame allows, and goes
    /// on with the sweep.
    pub fn advance(
        &mut self,
        ctx: &egui::Context,
        state: &mut State,
        view: &mut SweepView,
        said: &mut Messages,
    ) {
        if self.paused {
            self.step_paused();
            self.hold_while_paused();
            return;
        }
        self.take_pending_replay();
        self.advance_replay(ctx, state.speed);
        self.follow_sweep(ctx, state, view, said);
        if self.field.is_some() {
            self.advance_field(ctx, said);
        } else if self.pairs.is_some() {
            self.advance_pairs(ctx, said);
        } else if self.design.is_some() {
            self.advance_design(ctx, said);
        } else if self.ensemble.is_some() {
            self.advance_ensemble(ctx, said);
        }
        // The live robot plays on beside whatever else runs.
        self.advance_live(ctx, state, said);
    }

    /// While paused, an ensemble still running here keeps its lease, so that no other tab
    /// takes it for stopped; if another tab took it over, this tab watches.
    fn hold_while_paused(&mut self) {
        let running_here =
            self.elsewhere.is_none() && self.ensemble.as_ref().is_some_and(|r| !r.finished());
        if running_here && self.keeper().is_some_and(|mut k| k.tick()) {
            self.taken_over();
        }
    }

    /// While paused: takes the one step asked for, of the replay or else the live run.
    fn step_paused(&mut self) {
        if std::mem::take(&mut self.step_once) {
            match (&mut self.replay, &mut self.live) {
                (Some(replay), _) => {
                    replay.advance(1);
                }
                (None, Some(run)) => run.step(),
                (None, None) => {}
            }
        }
    }

    /// Starts the replay a link asked for, once the ensemble has its trial.
    fn take_pending_replay(&mut self) {
        if let Some(index) = self.pending_replay
            && self
                .ensemble
                .as_ref()
                .is_some_and(|r| r.ensemble().trials.iter().any(|t| t.index == index))
        {
            self.pending_replay = None;
            self.start_replay(index);
        }
    }

    /// Steps the replay by this frame's time at `speed`.
    fn advance_replay(&mut self, ctx: &egui::Context, speed: f64) {
        if let Some(replay) = &mut self.replay {
            let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.25);
            let step = replay
                .run
                .sim()
                .map_or(1.0 / 120.0, |s| s.config().integrator.dt);
            let steps = (dt * speed / step).ceil() as usize;
            if !replay.advance(steps.max(1)) {
                ctx.request_repaint();
            }
        }
    }

    /// Takes the workers' finished field trials (giving the field's own trials a job once the
    /// reference is done), or steps trials here, until the field run has finished.
    fn advance_field(&mut self, ctx: &egui::Context, said: &mut Messages) {
        let Some(run) = self.field.as_mut().filter(|r| !r.finished()) else {
            return;
        };
        match (&mut self.pool, run.job()) {
            (Some(pool), Some(_)) => {
                if run.take(pool.drain()) {
                    run.run_on(pool.as_mut(), self.next_job);
                    self.next_job += 1;
                }
                if super::pooled::heed(pool.as_mut(), said) {
                    run.fall_back();
                }
            }
            _ => run.advance(),
        }
        ctx.request_repaint();
    }

    /// Takes the workers' finished trials (or steps trials here) and hands the new ones to
    /// the keeper, until the ensemble has finished.
    fn advance_ensemble(&mut self, ctx: &egui::Context, said: &mut Messages) {
        if self.elsewhere.is_some() {
            self.advance_watch(ctx);
            return;
        }
        let Some(run) = &mut self.ensemble else {
            return;
        };
        if run.finished() {
            // Finished by trials added rather than run (a resume): let go of it too.
            if let Some(keeper) = &self.keeper {
                keeper.borrow_mut().release();
            }
            return;
        }
        carry_on(&mut self.pool, run, said);
        let fresh = run.fresh();
        let mut taken_over = false;
        if let Some(keeper) = &self.keeper {
            let mut keeper = keeper.borrow_mut();
            // A trial that stopped on an internal error is not kept: another visit runs it
            // again.
            let panicked = |s: &sim::experiment::ensemble::Summary| {
                matches!(
                    s.failure,
                    Some(sim::experiment::trial::Failure::Panicked(_))
                )
            };
            for (summary, pixels) in fresh.iter().filter(|(s, _)| !panicked(s)) {
                keeper.keep(summary, pixels);
            }
            if run.finished() {
                keeper.release();
            } else {
                taken_over = keeper.tick();
            }
            if let Some(why) = keeper.said() {
                said.notice = Some(why);
            }
        }
        if taken_over {
            self.taken_over();
        }
        ctx.request_repaint();
    }

    /// Plays the live run by this frame's time, slowed while the head is on a post, and
    /// starts it again once it has finished.
    fn advance_live(&mut self, ctx: &egui::Context, state: &State, said: &mut Messages) {
        let dt = ctx.input(|i| i.stable_dt) as f64;
        if let Some(run) = &mut self.live {
            // The head's contact plays at real time at most, so that it can be seen.
            let speed = match run.head_contact() {
                Some(_) => state.speed.min(CONTACT_SPEED),
                None => state.speed,
            };
            run.advance(dt * speed);
            if let Some(err) = run.error.take() {
                said.message = Some(format!("The physics failed: {err}"));
            } else if run.finished() {
                self.restart(&state.config.physics, said);
            }
        }
        ctx.request_repaint();
    }
}
