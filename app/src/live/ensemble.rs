//! An ensemble run live: by a pool of workers ([`crate::pool`]) when the host has one, or on
//! the UI thread, a trial stepped for a few milliseconds each frame. Each finished trial is
//! added to the probability map and the statistics at once, and handed on to be kept
//! ([`LiveEnsemble::fresh`]); trials kept from an earlier visit can be added
//! ([`LiveEnsemble::resume`]), and only the others are run.

use crate::pool::{Finished, Job, Trial, TrialPool, Work};
use sim::experiment::ensemble::Summary;
use sim::experiment::trial::{Interaction, TrialRun};
use sim::stats::quantile;
use sim::{Ensemble, MapGrid, Plan, Setup, SimError};
use web_time::{Duration, Instant};

/// How long each frame may spend stepping trials.
const FRAME_BUDGET: Duration = Duration::from_millis(8);
/// Steps between checks of the budget.
const STEPS_PER_CHECK: usize = 40;
/// Trials whose summaries (208 bytes each) are reserved up front: an ensemble of up to this
/// many never moves them, so its memory grows by nothing while it runs (at most 21 MB).
const RESERVED: u64 = 100_000;

/// Quick statistics for the live display; the full set with bootstrap intervals is in the
/// CLI's summary.
#[derive(Clone, Copy, Debug, Default)]
pub struct LiveFigures {
    /// Trials finished.
    pub done: u64,
    /// Trials counted (measured and physical).
    pub used: usize,
    /// 70th percentile of |theta|, degrees.
    pub theta_70_deg: f64,
    /// Fractions of used trials: none, head, body only.
    pub fractions: [f64; 3],
    /// Finished trials per second of wall time.
    pub rate: f64,
    /// Median wall time of one trial in a worker, ms (none on the UI thread).
    pub worker_ms: Option<f64>,
    /// The workers' wall time over every trial they finished, s: busy time, for the
    /// benchmark's efficiency.
    pub worker_busy_s: f64,
}

/// An ensemble being run.
pub struct LiveEnsemble {
    /// The trials to run: the set-up, placement, seed and size the workers get too.
    plan: Plan,
    /// Trials from this index on may not have been started here yet.
    next: u64,
    current: Option<TrialRun>,
    ensemble: Ensemble,
    figures: LiveFigures,
    started: Instant,
    /// Bumped whenever the map changes, so the view knows to refresh its texture.
    pub revision: u64,
    /// The pool job running this ensemble, if a pool runs it.
    job: Option<u64>,
    /// Workers' wall time per trial, ms.
    worker_ms: Vec<f64>,
    /// Trials finished here since [`LiveEnsemble::fresh`] was last called: their summaries
    /// and map pixels, to keep.
    fresh: Vec<(Summary, Vec<u32>)>,
    /// Trials added from an earlier visit (they do not count in the rate).
    resumed: u64,
    /// The keys of the config it was made from and of its plan (see [`crate::keep`]).
    config_key: u64,
    plan_key: u64,
}

impl LiveEnsemble {
    /// Prepares the ensemble `config` describes (this runs the calibrating free run).
    pub fn new(config: &sim::Config) -> Result<Self, SimError> {
        let setup = Setup::new(config.physics.clone(), config.time_cap)?;
        let plan = Plan::new(setup, config.placement, config.seed, config.trials);
        let reserved = config.trials.min(RESERVED) as usize;
        let mut ensemble = Ensemble::new(MapGrid::default());
        ensemble.trials.reserve_exact(reserved);
        Ok(Self {
            plan_key: crate::keep::plan_key(&plan),
            plan,
            next: 0,
            current: None,
            ensemble,
            figures: LiveFigures::default(),
            started: Instant::now(),
            revision: 0,
            job: None,
            worker_ms: Vec::with_capacity(reserved),
            fresh: Vec::new(),
            resumed: 0,
            config_key: crate::keep::config_key(config),
        })
    }

    /// Hands the trials not yet in the ensemble to `pool` as job `id`; the UI thread then
    /// steps no physics for it.
    pub fn run_on(&mut self, pool: &mut dyn TrialPool, id: u64) {
        pool.start(Job {
            id,
            work: Work::Ensemble(self.plan.clone()),
            done: self.ensemble.trials.iter().map(|t| t.index).collect(),
        });
        self.job = Some(id);
        self.started = Instant::now();
    }

    /// The plan it runs.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The key of the config it was made from.
    pub fn config_key(&self) -> u64 {
        self.config_key
    }

    /// The key of its plan.
    pub fn plan_key(&self) -> u64 {
        self.plan_key
    }

    /// Adds trials kept from an earlier run of the same plan (those it has, and any not of
    /// its plan, are left out); returns how many it added. A pool running it should be given
    /// the job again ([`LiveEnsemble::run_on`]) so as not to run them twice.
    pub fn resume(&mut self, kept: Vec<(Summary, Vec<u32>)>) -> u64 {
        let mut added = 0;
        for (summary, pixels) in kept {
            let index = summary.index;
            let ours = index < self.plan.trials && self.plan.shard.holds(index);
            if !ours || self.has(index) {
                continue;
            }
            if self
                .current
                .as_ref()
                .is_some_and(|run| run.index() == index)
            {
                // The trial being stepped here is done already.
                self.current = None;
            }
            self.ensemble.add_parts(summary, &pixels);
            added += 1;
        }
        if added > 0 {
            self.resumed += added;
            self.refresh();
        }
        added
    }

    /// How many trials were added from an earlier visit rather than run.
    pub fn resumed(&self) -> u64 {
        self.resumed
    }

    /// The trials finished here since the last call, to keep: summaries and map pixels.
    pub fn fresh(&mut self) -> Vec<(Summary, Vec<u32>)> {
        std::mem::take(&mut self.fresh)
    }

    /// The pool job running this ensemble, if any.
    pub fn job(&self) -> Option<u64> {
        self.job
    }

    /// Adds what the pool finished; results of any other job are ignored.
    pub fn take(&mut self, finished: Vec<Finished>) {
        let mut added = false;
        for f in finished {
            let Trial::Ensemble { summary, pixels } = f.trial else {
                continue;
            };
            if Some(f.job) != self.job || self.has(f.index) {
                continue;
            }
            self.ensemble.add_parts(summary.clone(), &pixels);
            self.fresh.push((summary, pixels));
            if f.millis > 0.0 {
                self.worker_ms.push(f.millis);
            }
            added = true;
        }
        if added {
            self.refresh();
        }
    }

    /// Carries on without the pool, on the UI thread, from the trials not yet done.
    pub fn fall_back(&mut self) {
        self.job = None;
    }

    /// Whether trial `index` is in the ensemble already.
    pub fn has(&self, index: u64) -> bool {
        self.ensemble
            .trials
            .binary_search_by_key(&index, |t| t.index)
            .is_ok()
    }

    /// The set-up (placement box, calibrated heading).
    pub fn setup(&self) -> &Setup {
        &self.plan.setup
    }

    /// The ensemble so far.
    pub fn ensemble(&self) -> &Ensemble {
        &self.ensemble
    }

    /// The trial being stepped, if any.
    pub fn current(&self) -> Option<&TrialRun> {
        self.current.as_ref()
    }

    /// The quick statistics so far.
    pub fn figures(&self) -> LiveFigures {
        self.figures
    }

    /// Trials asked for.
    pub fn total(&self) -> u64 {
        self.plan.len()
    }

    /// Whether every trial has finished.
    pub fn finished(&self) -> bool {
        self.figures.done >= self.total()
    }

    /// Steps trials for at most the frame budget.
    pub fn advance(&mut self) {
        let began = Instant::now();
        while !self.finished() && began.elapsed() < FRAME_BUDGET {
            let run = match &mut self.current {
                Some(run) => run,
                None => {
                    // The next trial of the plan not yet run (a pool may have finished some
                    // before falling back).
                    let (next, plan) = (self.next, &self.plan);
                    let Some(index) =
                        (next..plan.trials).find(|&k| plan.shard.holds(k) && !self.has(k))
                    else {
                        break;
                    };
                    let start = self.plan.start(index);
                    self.current = Some(self.plan.setup.start(index, start));
                    self.next = index + 1;
                    continue;
                }
            };
            if run.advance(STEPS_PER_CHECK)
                && let Some(run) = self.current.take()
            {
                let record = run.finish();
                let pixels = self.ensemble.grid.pixels_crossed(&record.path);
                let summary = Summary::of(&record);
                self.ensemble.add_parts(summary.clone(), &pixels);
                self.fresh.push((summary, pixels));
                self.refresh();
            }
        }
    }

    fn refresh(&mut self) {
        let used: Vec<_> = self.ensemble.used().collect();
        let mut abs: Vec<f64> = used.iter().map(|t| t.theta.abs().to_degrees()).collect();
        abs.sort_by(f64::total_cmp);
        let n = used.len().max(1) as f64;
        let share = |class| used.iter().filter(|t| t.interaction == class).count() as f64 / n;
        let done = self.ensemble.len() as u64;
        self.figures = LiveFigures {
            done,
            used: used.len(),
            theta_70_deg: quantile(&abs, 0.7),
            fractions: [
                share(Interaction::None),
                share(Interaction::Head),
                share(Interaction::BodyOnly),
            ],
            rate: done.saturating_sub(self.resumed) as f64
                / self.started.elapsed().as_secs_f64().max(1e-6),
            worker_busy_s: self.worker_ms.iter().sum::<f64>() / 1e3,
            worker_ms: (!self.worker_ms.is_empty()).then(|| {
                let mut ms = self.worker_ms.clone();
                ms.sort_by(f64::total_cmp);
                ms[ms.len() / 2]
            }),
        };
        self.revision += 1;
    }
}
