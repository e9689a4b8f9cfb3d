//! A field of posts run live: first a small single-post ensemble of the same gait, for the
//! dilute-limit prediction, then the field's trials. Both run on the host's pool of workers
//! when there is one (each as its own job), and else a few milliseconds a frame on the UI
//! thread. Each finished trial is added to the field's map and its heading spread at once.

use crate::pool::{FieldWork, Finished, Job, Trial, TrialPool, Work};
use sim::experiment::field::FieldRun;
use sim::experiment::trial::TrialRun;
use sim::experiment::{FieldEnsemble, FieldOutcome, FieldSetup, SinglePostScattering};
use sim::{Ensemble, Estimate, MapGrid, Placement, Plan, PostLayout, Setup, SimError};
use web_time::{Duration, Instant};

/// How long each frame may spend stepping trials.
const FRAME_BUDGET: Duration = Duration::from_millis(10);
/// Steps between checks of the budget.
const STEPS_PER_CHECK: usize = 40;
/// Single-post trials behind the prediction (on an even grid over twice the free lateral
/// amplitude).
pub const REFERENCE_TRIALS: u64 = 40;
/// Undulations without net progress that count as trapped.
pub const TRAP_CYCLES: usize = 3;

/// What is being stepped now.
enum Stage {
    /// A single-post trial of the reference.
    Reference(Box<TrialRun>),
    /// A field trial.
    Field(Box<FieldRun>),
}

/// The live figures of a field run.
#[derive(Clone, Debug, Default)]
pub struct FieldFigures {
    /// Reference trials finished, of [`REFERENCE_TRIALS`].
    pub reference_done: u64,
    /// Field trials finished.
    pub done: u64,
    /// Crossed, trapped, escaped sideways, timed out or failed.
    pub outcomes: [usize; 4],
    /// `(s, <theta^2>)` of the trials that got that far, m and rad^2.
    pub spread: Vec<[f64; 2]>,
    /// The fitted spread per metre, rad^2/m (no interval: the live figure).
    pub spread_rate: Option<f64>,
    /// The dilute-limit prediction of the spread per metre, rad^2/m, with its interval.
    pub prediction: Option<Estimate>,
    /// Head-post collisions per metre in the field.
    pub collision_rate: Option<f64>,
    /// Finished field trials per second of wall time.
    pub rate: f64,
    /// The map's pixels some head crossed.
    pub lit: usize,
}

/// A field run.
pub struct LiveField {
    setup: FieldSetup,
    seed: u64,
    trials: u64,
    reference: Plan,
    reference_ensemble: Ensemble,
    reference_width: f64,
    scattering: Option<SinglePostScattering>,
    next: u64,
    stage: Option<Stage>,
    ensemble: FieldEnsemble,
    figures: FieldFigures,
    started: Instant,
    /// The pool job running the reference or the field's trials, if a pool runs them.
    job: Option<u64>,
    /// Bumped whenever the map changes, so the view knows to refresh its texture.
    pub revision: u64,
}

impl LiveField {
    /// Prepares the field run `config` describes (this runs two calibrating free runs).
    pub fn new(config: &sim::Config) -> Result<Self, SimError> {
        let setup = FieldSetup::new(config.physics.clone(), config.time_cap, TRAP_CYCLES)?;
        let mut physics = config.physics.clone();
        let radius = physics
            .posts
            .posts()
            .first()
            .map_or(sim::POST_RADIUS, |p| p.radius);
        physics.posts = PostLayout::Single { radius };
        let mut single = Setup::new(physics, config.time_cap)?;
        let width = 2.0 * single.lateral_amplitude;
        let b = &mut single.placement_box;
        b.min.x -= (width - b.size.x) / 2.0;
        b.size.x = width;
        let grid = setup.map_grid();
        Ok(Self {
            reference: Plan::new(single, Placement::Grid, 0, REFERENCE_TRIALS),
            reference_ensemble: Ensemble::new(MapGrid::default()),
            reference_width: width,
            scattering: None,
            seed: config.seed,
            trials: config.trials,
            setup,
            next: 0,
            stage: None,
            ensemble: FieldEnsemble::new(grid),
            figures: FieldFigures::default(),
            started: Instant::now(),
            job: None,
            revision: 0,
        })
    }

    /// Hands what is left of the stage under way (the reference's trials, then the field's)
    /// to `pool` as job `id`; the UI thread then steps no physics for it.
    pub fn run_on(&mut self, pool: &mut dyn TrialPool, id: u64) {
        let job = if self.in_reference_stage() {
            Job {
                id,
                work: Work::Ensemble(self.reference.clone()),
                done: self
                    .reference_ensemble
                    .trials
                    .iter()
                    .map(|t| t.index)
                    .collect(),
            }
        } else {
            Job {
                id,
                work: Work::Field(FieldWork {
                    setup: self.setup.clone(),
                    seed: self.seed,
                    trials: self.trials,
                }),
                done: self.ensemble.trials.iter().map(|t| t.index).collect(),
            }
        };
        pool.start(job);
        self.stage = None;
        self.job = Some(id);
    }

    /// The pool job running it, if any.
    pub fn job(&self) -> Option<u64> {
        self.job
    }

    /// Carries on without the pool, on the UI thread, from the trials not yet done.
    pub fn fall_back(&mut self) {
        self.job = None;
    }

    /// Adds what the pool finished (results of any other job are ignored); returns whether
    /// the reference has just finished, so that the field's trials need a job of their own.
    pub fn take(&mut self, finished: Vec<Finished>) -> bool {
        let (was_reference, job) = (self.in_reference_stage(), self.job);
        let mut added = false;
        for f in finished.into_iter().filter(|f| Some(f.job) == job) {
            let fresh = if was_reference {
                self.reference_ensemble
                    .trials
                    .iter()
                    .all(|t| t.index != f.index)
            } else {
                !self.has(f.index)
            };
            match f.trial {
                Trial::Ensemble { summary, pixels } if was_reference && fresh => {
                    self.reference_ensemble.add_parts(summary, &pixels);
                    self.count_reference();
                }
                Trial::Field(record) if !was_reference && fresh => {
                    self.ensemble.add(*record);
                    self.figures.done += 1;
                }
                _ => continue,
            }
            added = true;
        }
        // The figures once per batch, not per trial.
        if added {
            self.refresh();
        }
        was_reference && !self.in_reference_stage()
    }

    /// Whether the reference's trials are still being run.
    fn in_reference_stage(&self) -> bool {
        self.figures.reference_done < REFERENCE_TRIALS
    }

    /// Whether field trial `index` has finished.
    fn has(&self, index: u64) -> bool {
        self.ensemble
            .trials
            .binary_search_by_key(&index, |t| t.index)
            .is_ok()
    }

    /// Counts a finished reference trial; once all are in, works out the prediction.
    fn count_reference(&mut self) {
        self.figures.reference_done += 1;
        if self.figures.reference_done == REFERENCE_TRIALS {
            self.scattering =
                SinglePostScattering::of(&self.reference_ensemble, self.reference_width, self.seed);
            self.started = Instant::now();
        }
    }

    /// Adds a finished field trial.
    fn field_finished(&mut self, record: sim::experiment::FieldRecord) {
        self.ensemble.add(record);
        self.figures.done += 1;
        self.refresh();
    }

    /// The field's set-up.
    pub fn setup(&self) -> &FieldSetup {
        &self.setup
    }

    /// The field's trials so far and their map.
    pub fn ensemble(&self) -> &FieldEnsemble {
        &self.ensemble
    }

    /// The live figures.
    pub fn figures(&self) -> &FieldFigures {
        &self.figures
    }

    /// Field trials asked for.
    pub fn total(&self) -> u64 {
        self.trials
    }

    /// Whether every field trial has finished.
    pub fn finished(&self) -> bool {
        self.figures.done >= self.trials
    }

    /// The trial being stepped, for drawing: its simulation and head path.
    pub fn current(&self) -> Option<(&sim::Simulation, &[[f32; 2]])> {
        match self.stage.as_ref()? {
            Stage::Reference(run) => run.sim().map(|s| (s, run.path())),
            Stage::Field(run) => run.sim().map(|s| (s, run.record().path.as_slice())),
        }
    }

    /// Whether the trial being stepped is a reference trial at a single post.
    pub fn in_reference(&self) -> bool {
        matches!(self.stage, Some(Stage::Reference(_)))
    }

    /// The distance travelled from which the spread is fitted: where heads enter the field.
    fn entry(&self) -> f64 {
        let b = self.setup.start_box;
        (self.setup.min.y - b.min.y - b.size.y / 2.0).max(0.0)
    }

    /// Steps trials for at most the frame budget.
    pub fn advance(&mut self) {
        let began = Instant::now();
        while !self.finished() && began.elapsed() < FRAME_BUDGET {
            match &mut self.stage {
                None => self.stage = Some(self.next_stage()),
                Some(Stage::Reference(run)) => {
                    if run.advance(STEPS_PER_CHECK)
                        && let Some(Stage::Reference(run)) = self.stage.take()
                    {
                        self.reference_ensemble.add(&run.finish());
                        self.count_reference();
                        self.refresh();
                    }
                }
                Some(Stage::Field(run)) => {
                    if run.advance(STEPS_PER_CHECK)
                        && let Some(Stage::Field(run)) = self.stage.take()
                    {
                        self.field_finished(run.finish());
                    }
                }
            }
        }
    }

    /// The next trial not yet done (workers may have run some): the reference's until it is
    /// done, then the field's.
    fn next_stage(&mut self) -> Stage {
        if self.in_reference_stage() {
            let done = &self.reference_ensemble.trials;
            let k = (0..REFERENCE_TRIALS)
                .find(|k| done.iter().all(|t| t.index != *k))
                .unwrap_or(0);
            let start = self.reference.start(k);
            return Stage::Reference(Box::new(self.reference.setup.start(k, start)));
        }
        while self.has(self.next) {
            self.next += 1;
        }
        let index = self.next;
        self.next += 1;
        let start = self.setup.place(self.seed, index);
        Stage::Field(Box::new(self.setup.start(index, start)))
    }

    fn refresh(&mut self) {
        let mut outcomes = [0usize; 4];
        for t in &self.ensemble.trials {
            let k = match t.outcome {
                FieldOutcome::Crossed => 0,
                FieldOutcome::Trapped => 1,
                FieldOutcome::EscapedSideways => 2,
                FieldOutcome::TimedOut | FieldOutcome::BlewUp(_) => 3,
            };
            outcomes[k] += 1;
        }
        // The live figures skip the bootstrap; `scatter field` gives the intervals.
        let (spread, rate) = if self.ensemble.trials.len() >= 2 {
            self.ensemble.spread(self.entry())
        } else {
            (Vec::new(), None)
        };
        let metres: f64 = self.ensemble.trials.iter().map(|t| t.field_distance).sum();
        let hits: usize = self
            .ensemble
            .trials
            .iter()
            .map(|t| t.collisions.len())
            .sum();
        self.figures = FieldFigures {
            outcomes,
            spread: spread
                .iter()
                // Where at least half the trials still are: past that, a few wanderers.
                .filter(|(_, v, n)| 2 * n >= self.ensemble.trials.len() && v.is_finite())
                .map(|&(s, v, _)| [s, v])
                .collect(),
            spread_rate: rate,
            prediction: self.scattering.map(|s| s.spread_rate(self.setup.density)),
            collision_rate: (metres > 0.0).then(|| hits as f64 / metres),
            lit: self.ensemble.counts.iter().filter(|&&c| c > 0).count(),
            rate: self.figures.done as f64 / self.started.elapsed().as_secs_f64().max(1e-6),
            ..self.figures.clone()
        };
        self.revision += 1;
    }

    /// The prediction at each of the spread's distances: `n w <theta^2> (s - s_entry)` (none
    /// before the reference has finished).
    pub fn prediction_line(&self) -> Vec<[f64; 2]> {
        let Some(p) = self.figures.prediction else {
            return Vec::new();
        };
        let entry = self.entry();
        self.figures
            .spread
            .iter()
            .map(|&[s, _]| [s, p.value * (s - entry).max(0.0)])
            .collect()
    }
}
