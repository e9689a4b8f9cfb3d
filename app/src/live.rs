//! A live, unobstructed-or-not run of the snake that the arena view plays back in real time.

use sim::glam::DVec2;
use sim::physics::{SimError, StartPose};
use sim::{PhysicsConfig, Simulation};

/// How far behind the post the head starts, in m.
const START_DISTANCE: f64 = 0.45;
/// The longest a live run goes before it restarts, in s.
const RUN_LENGTH: f64 = 60.0;
/// The largest simulated time advanced per frame, in s, so a slow frame never stalls the UI.
const MAX_FRAME_ADVANCE: f64 = 0.5;

/// One live simulation and the head trail it has left.
pub struct LiveRun {
    sim: Simulation,
    trail: Vec<DVec2>,
    /// Set when the physics failed; the run then stops and the message is shown.
    pub error: Option<String>,
}

impl LiveRun {
    /// Builds a run of `config` with the head `START_DISTANCE` in front of the origin, turned
    /// so that it travels toward the posts (along `+z`).
    pub fn new(config: PhysicsConfig) -> Result<Self, SimError> {
        let start = StartPose {
            head: DVec2::new(-0.02, -START_DISTANCE),
            // The same heading a trial's set-up calibrates, so the particle model applies.
            heading: sim::experiment::free_run::calibrate_heading(&config)?,
        };
        let sim = Simulation::new(config, start)?;
        let trail = vec![sim.head()];
        Ok(Self {
            sim,
            trail,
            error: None,
        })
    }

    /// Where the head started, `(x, z)` in m.
    pub fn start(&self) -> DVec2 {
        DVec2::new(-0.02, -START_DISTANCE)
    }

    /// The simulation, for drawing.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The head points so far.
    pub fn trail(&self) -> &[DVec2] {
        &self.trail
    }

    /// Whether the run has reached its length.
    pub fn finished(&self) -> bool {
        self.sim.time() >= RUN_LENGTH || self.error.is_some()
    }

    /// Advances the physics by one step of the integrator.
    pub fn step(&mut self) {
        if self.finished() {
            return;
        }
        match self.sim.step() {
            Ok(()) => self.trail.push(self.sim.head()),
            Err(err) => self.error = Some(err.to_string()),
        }
    }

    /// Advances the physics by up to `seconds` of simulated time.
    pub fn advance(&mut self, seconds: f64) {
        if self.finished() {
            return;
        }
        let target = self.sim.time() + seconds.min(MAX_FRAME_ADVANCE);
        while self.sim.time() < target {
            if let Err(err) = self.sim.step() {
                self.error = Some(err.to_string());
                return;
            }
            self.trail.push(self.sim.head());
        }
    }
}
