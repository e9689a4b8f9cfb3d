//! The live run the arena plays back in real time: by default a clear head-post collision, so
//! that a first visit sees one. It restarts once the robot has passed the posts.
//!
//! The runs of many trials live beside it: an ensemble (`ensemble.rs`), a field of posts
//! (`field.rs`), a pair ensemble (`pairs.rs`), a tracked robot run beside its simulation
//! ([`track`]), robots meeting robots played live ([`robots`]), and a design search, a
//! generation of candidate layouts at a time ([`design`], its CMA-ES in [`design_search`]).

pub mod design;
pub mod design_search;
pub(crate) mod ensemble;
pub(crate) mod field;
pub(crate) mod pairs;
pub mod robots;
pub mod track;

use sim::glam::DVec2;
use sim::physics::{SimError, StartPose};
use sim::{PhysicsConfig, Simulation};

/// Where the head starts, `(x, z)` in m: 41 cm short of the origin, where the posts are, and
/// 1.5 cm to its right. With the paper's gait at one post this start gives a clear head
/// collision: the head stays on the post for about 1.9 s (0.28 of a cycle) and leaves turned
/// by about 26°; starts a few millimetres either way do much the same.
const START: DVec2 = DVec2::new(0.015, -0.41);
/// Once the head is this far (m) from the origin, and has gone for `PASSED_AFTER` cycles, the
/// robot has passed the posts and the run starts again.
const PASSED_DISTANCE: f64 = 0.6;
/// See [`PASSED_DISTANCE`].
const PASSED_AFTER: f64 = 2.0;
/// A post's trail gains a point each time it has moved this far, m.
const POST_TRAIL_STEP: f64 = 0.001;
/// The longest a live run goes before it restarts, in s.
const RUN_LENGTH: f64 = 60.0;
/// The largest simulated time advanced per frame, in s, so a slow frame never stalls the UI.
const MAX_FRAME_ADVANCE: f64 = 0.5;

/// One live simulation and the head trail it has left.
pub struct LiveRun {
    sim: Simulation,
    trail: Vec<DVec2>,
    /// The paths of the posts that moved (posts that yield), each with its index.
    post_trails: Vec<(usize, Vec<DVec2>)>,
    /// Per post, where its path is in `post_trails`, once it has moved.
    trail_of: Vec<Option<usize>>,
    /// When the head's current contact with a post began, s, while it lasts.
    head_contact_since: Option<f64>,
    /// How long the head's last finished contact lasted, s.
    last_contact: Option<f64>,
    /// Set when the physics failed; the run then stops and the message is shown.
    pub error: Option<String>,
}

impl LiveRun {
    /// Builds a run of `config` with the head at `START`, turned so that it travels toward
    /// the posts (along `+z`).
    pub fn new(config: PhysicsConfig) -> Result<Self, SimError> {
        let start = StartPose {
            head: START,
            // The same heading a trial's set-up calibrates, so the particle model applies.
            heading: sim::experiment::free_run::calibrate_heading(&config)?,
        };
        let sim = Simulation::new(config, start)?;
        let trail = vec![sim.head()];
        Ok(Self {
            sim,
            trail,
            post_trails: Vec::new(),
            trail_of: Vec::new(),
            head_contact_since: None,
            last_contact: None,
            error: None,
        })
    }

    /// Where the head started, `(x, z)` in m.
    pub fn start(&self) -> DVec2 {
        START
    }

    /// Two corners of the box the run covers, `(x, z)` in m: from a body length behind its
    /// start to where it restarts past the posts, and half that distance to either side.
    pub fn reach(&self) -> [DVec2; 2] {
        let length = (self.sim.nose_tip() - self.sim.tail_tip()).length();
        let side = PASSED_DISTANCE / 2.0;
        [
            DVec2::new(START.x - side, START.y - length),
            DVec2::new(START.x + side, PASSED_DISTANCE),
        ]
    }

    /// How long the head's last finished contact with a post lasted, s.
    pub fn last_contact(&self) -> Option<f64> {
        self.last_contact
    }

    /// How long the head has been touching a post, s, while it does.
    pub fn head_contact(&self) -> Option<f64> {
        self.head_contact_since.map(|t| self.sim.time() - t)
    }

    /// The simulation, for drawing.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The head points so far.
    pub fn trail(&self) -> &[DVec2] {
        &self.trail
    }

    /// The paths of the posts that have moved, each from where it stood, with its index.
    pub fn post_trails(&self) -> &[(usize, Vec<DVec2>)] {
        &self.post_trails
    }

    /// Adds to the trail of each post that has moved a millimetre since its last point.
    fn record_posts(&mut self) {
        if self.sim.post_velocities().is_none() {
            return;
        }
        self.trail_of.resize(self.sim.posts().len(), None);
        for (p, (now, stood)) in self
            .sim
            .posts()
            .iter()
            .zip(self.sim.post_anchors())
            .enumerate()
        {
            let (now, stood) = (now.centre, stood.centre);
            match self.trail_of[p] {
                Some(i) => {
                    let trail = &mut self.post_trails[i].1;
                    if trail
                        .last()
                        .is_some_and(|last| last.distance(now) > POST_TRAIL_STEP)
                    {
                        trail.push(now);
                    }
                }
                None if stood.distance(now) > POST_TRAIL_STEP => {
                    self.trail_of[p] = Some(self.post_trails.len());
                    self.post_trails.push((p, vec![stood, now]));
                }
                None => {}
            }
        }
    }

    /// Whether the run has reached its length, or the robot has passed the posts.
    pub fn finished(&self) -> bool {
        let passed = self.sim.time() > PASSED_AFTER * self.sim.config().gait.period()
            && self.sim.head().length() > PASSED_DISTANCE;
        passed || self.sim.time() >= RUN_LENGTH || self.error.is_some()
    }

    /// Notes the step just taken: the trails, and the head's contact.
    fn record(&mut self) {
        self.trail.push(self.sim.head());
        self.record_posts();
        let touching = self.sim.contacts().iter().any(|c| c.segment == 0);
        let now = self.sim.time();
        self.head_contact_since = match (touching, self.head_contact_since) {
            // The contact covers the step that ended now, as a trial's windows do.
            (true, None) => Some(now - self.sim.config().integrator.dt),
            (true, since) => since,
            (false, since) => {
                if let Some(since) = since {
                    self.last_contact = Some(now - self.sim.config().integrator.dt - since);
                }
                None
            }
        };
    }

    /// Advances the physics by one step of the integrator.
    pub fn step(&mut self) {
        if self.finished() {
            return;
        }
        match self.sim.step() {
            Ok(()) => self.record(),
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
            self.record();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first visit's live run: the head meets the post, stays on it for a good fraction of
    /// a cycle, and the run starts again once the robot has passed.
    #[test]
    fn the_default_live_run_is_a_clear_head_collision() {
        let config = PhysicsConfig::default();
        let period = config.gait.period();
        let mut run = LiveRun::new(config).expect("the default set-up runs");
        let (mut longest, mut contacts, mut was) = (0.0f64, 0, false);
        while !run.finished() {
            run.step();
            let now = run.head_contact();
            if let Some(tau) = now {
                longest = longest.max(tau);
                contacts += usize::from(!was);
            }
            was = now.is_some();
        }
        assert_eq!(
            run.last_contact(),
            Some(longest),
            "the finished contact's length"
        );
        eprintln!(
            "head contacts {contacts}, the longest {longest:.2} s; passed at t = {:.1} s",
            run.sim().time()
        );
        assert!(longest > 0.25 * period, "the head stays {longest} s");
        // The head's drift over its last full cycle, against +z: the robot leaves turned to
        // its left (toward -x) by about 26 degrees, as Learn's first step says.
        let steps = (period / run.sim().config().integrator.dt).round() as usize;
        let trail = run.trail();
        let drift = trail[trail.len() - 1] - trail[trail.len() - 1 - steps];
        let turn = (-drift.x).atan2(drift.y).to_degrees();
        eprintln!("the robot leaves turned {turn:.1} degrees to its left");
        assert!((18.0..34.0).contains(&turn), "turned {turn} degrees");
        assert!(
            run.sim().time() < RUN_LENGTH,
            "the run restarts once past the post"
        );
        assert!(run.error.is_none());
    }
}
