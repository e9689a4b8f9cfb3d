//! An ensemble run live in the UI thread: a trial is stepped for a few milliseconds each
//! frame, and each finished trial is added to the probability map and the statistics at once.
//! (The throughput issue moves this into web workers.)

use sim::ensemble::{Ensemble, MapGrid, quantile};
use sim::trial::{Interaction, Placement, Setup, TrialRun};
use sim::{PhysicsConfig, SimError};
use web_time::{Duration, Instant};

/// How long each frame may spend stepping trials.
const FRAME_BUDGET: Duration = Duration::from_millis(8);
/// Steps between checks of the budget.
const STEPS_PER_CHECK: usize = 40;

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
}

/// An ensemble being run.
pub struct LiveEnsemble {
    setup: Setup,
    placement: Placement,
    seed: u64,
    total: u64,
    next: u64,
    current: Option<TrialRun>,
    ensemble: Ensemble,
    figures: LiveFigures,
    started: Instant,
    /// Bumped whenever the map changes, so the view knows to refresh its texture.
    pub revision: u64,
}

impl LiveEnsemble {
    /// Prepares `total` trials of `physics` (this runs the calibrating free run).
    pub fn new(
        physics: PhysicsConfig,
        placement: Placement,
        seed: u64,
        total: u64,
        time_cap: f64,
    ) -> Result<Self, SimError> {
        let setup = Setup::new(physics, time_cap)?;
        Ok(Self {
            setup,
            placement,
            seed,
            total,
            next: 0,
            current: None,
            ensemble: Ensemble::new(MapGrid::default()),
            figures: LiveFigures::default(),
            started: Instant::now(),
            revision: 0,
        })
    }

    /// The set-up (placement box, calibrated heading).
    pub fn setup(&self) -> &Setup {
        &self.setup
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
        self.total
    }

    /// Whether every trial has finished.
    pub fn finished(&self) -> bool {
        self.figures.done >= self.total
    }

    /// Steps trials for at most the frame budget.
    pub fn advance(&mut self) {
        let began = Instant::now();
        while !self.finished() && began.elapsed() < FRAME_BUDGET {
            let run = match &mut self.current {
                Some(run) => run,
                None => {
                    let start = self
                        .setup
                        .place(self.placement, self.seed, self.next, self.total);
                    self.current = Some(self.setup.start(self.next, start));
                    self.next += 1;
                    continue;
                }
            };
            if run.advance(STEPS_PER_CHECK)
                && let Some(run) = self.current.take()
            {
                self.ensemble.add(&run.finish());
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
            rate: done as f64 / self.started.elapsed().as_secs_f64().max(1e-6),
        };
        self.revision += 1;
    }
}
