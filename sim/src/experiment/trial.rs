//! One trial (`docs/measurements.md`): place the head in the box in front of the posts, run
//! until the tail has passed the row and three more undulations, and measure the collision.
//!
//! A [`Setup`] holds what a configuration's free run says (the calibrated start heading, the
//! placement box, the free head speed); it is computed once and shared by every trial of the
//! configuration. A trial is then fully determined by `(setup, index, head start)`, and the
//! head start by `(placement, seed, index)`.

use super::free_cache::{FreeCache, LOOK_EVERY, Moved, SETTLE_PERIODS};
pub use super::recording::{Failure, Interaction, Measures};
use super::recording::{Frame, Recording};
pub use super::setup::{Placement, PlacementBox, Setup};
use crate::physics::{Simulation, StartPose};
use crate::world::vector::{distance, length};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// One trial's record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Index within the ensemble.
    pub index: u64,
    /// Head start `(x, z)`, m.
    pub start: DVec2,
    /// Measurements, or why there are none.
    pub outcome: Result<Measures, Failure>,
    /// The head path, every [`PATH_STRIDE`] steps, `(x, z)` in m.
    pub path: Vec<[f32; 2]>,
    /// Simulated duration, s.
    pub duration: f64,
}

/// The head path keeps one sample in this many steps.
pub const PATH_STRIDE: usize = 4;

/// Which integration a trial's records come from: raised whenever the same plan's trials change
/// bits, so that trials kept by an earlier version are not mixed with this one's. 2: the
/// stretches out of reach of the posts are read from the set-up's free run. 3: the approach
/// to the posts is taken up from it too, the wheel law is read from its table, and the shape
/// is worked out once a step.
pub const RECORDS_VERSION: u32 = 3;

/// How far (m) the head may stray from the posts before the trial counts as escaped.
const ARENA_RADIUS: f64 = 5.0;

impl Setup {
    /// Runs the trial whose head starts at `start`, to the end.
    pub fn run(&self, index: u64, start: DVec2) -> TrialRecord {
        self.start(index, start).finish()
    }

    /// Runs it as [`Self::run`] does, but steps every step, reading nothing from the free run
    /// (for benchmarks and accuracy checks).
    pub fn run_stepped(&self, index: u64, start: DVec2) -> TrialRecord {
        self.start_stepped(index, start).finish()
    }

    /// Starts it as [`Self::start`] does, to be stepped every step to its end: for a replay
    /// that shows every moment of the trial.
    pub fn start_stepped(&self, index: u64, start: DVec2) -> TrialRun {
        self.start_with(index, start, None)
    }

    /// Starts the trial whose head starts at `start`; step it with [`TrialRun::advance`].
    pub fn start(&self, index: u64, start: DVec2) -> TrialRun {
        self.start_with(index, start, self.free_run())
    }

    fn start_with(&self, index: u64, start: DVec2, free: Option<Arc<FreeCache>>) -> TrialRun {
        let pose = StartPose {
            head: start,
            heading: self.heading,
        };
        let record = TrialRecord {
            index,
            start,
            outcome: Err(Failure::TimedOut),
            path: Vec::new(),
            duration: 0.0,
        };
        let (sim, failure) = match Simulation::new(self.physics.clone(), pose) {
            Ok(sim) => (Some(sim), None),
            Err(e) => (None, Some(Failure::BlewUp(e.to_string()))),
        };
        let segments = self.physics.robot.segment_count();
        TrialRun {
            free,
            last_touch: 0.0,
            looked: None,
            setup: self.clone(),
            record,
            done: failure.is_some(),
            failure,
            sim,
            log: Log {
                recording: Recording {
                    segment_touch: vec![Vec::new(); segments],
                    ..Recording::default()
                },
                touched: Vec::new(),
            },
        }
    }
}

/// What a trial in progress has recorded, step by step.
#[derive(Default)]
struct Log {
    recording: Recording,
    /// Scratch for one step's touched segments, kept to avoid an allocation per step.
    touched: Vec<bool>,
}

/// A trial in progress, advanced a few steps at a time so that a UI can draw between them.
/// [`Setup::run`] is `start` then [`TrialRun::finish`].
pub struct TrialRun {
    /// The set-up's free run, where the trial may read it.
    free: Option<Arc<FreeCache>>,
    /// When some segment last touched a post, s.
    last_touch: f64,
    /// The step at which the trial last looked whether its run-out is free.
    looked: Option<u64>,
    setup: Setup,
    record: TrialRecord,
    sim: Option<Simulation>,
    log: Log,
    failure: Option<Failure>,
    done: bool,
}

impl TrialRun {
    /// The trial's index within its ensemble.
    pub fn index(&self) -> u64 {
        self.record.index
    }

    /// Where the head started, `(x, z)` in m.
    pub fn start(&self) -> DVec2 {
        self.record.start
    }

    /// The simulation, for drawing (none if it could not be built).
    pub fn sim(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    /// Whether the trial has ended (finished, failed or timed out).
    pub fn done(&self) -> bool {
        self.done
    }

    /// The head path so far, every [`PATH_STRIDE`] steps.
    pub fn path(&self) -> &[[f32; 2]] {
        &self.record.path
    }

    /// Takes up to `steps` steps; returns whether the trial has ended.
    pub fn advance(&mut self, steps: usize) -> bool {
        for _ in 0..steps {
            if self.done {
                break;
            }
            let result = if self.read_free_run() {
                Err(self.failure.take())
            } else {
                self.step()
            };
            if let Err(failure) = result {
                self.failure = failure;
                self.done = true;
            }
        }
        self.done
    }

    /// One step. `Err(None)` ends the trial normally, `Err(Some(f))` with a failure.
    fn step(&mut self) -> Result<(), Option<Failure>> {
        let Some(sim) = &mut self.sim else {
            return Err(Some(Failure::BlewUp("no simulation".into())));
        };
        let setup = &self.setup;
        let Log {
            recording: log,
            touched,
        } = &mut self.log;
        sim.step()
            .map_err(|e| Some(Failure::BlewUp(e.to_string())))?;
        let t = sim.time();
        self.record.duration = t;
        let head = sim.head();
        if distance(head, DVec2::new(0.0, setup.row_back)) > ARENA_RADIUS {
            return Err(Some(Failure::Escaped));
        }
        log.times.push(t);
        log.head_path.push(head);
        if sim.steps().is_multiple_of(PATH_STRIDE as u64) {
            self.record.path.push([head.x as f32, head.y as f32]);
        }
        let posts = sim.posts();
        touched.clear();
        touched.resize(log.segment_touch.len(), false);
        let mut on_head = None;
        let mut force = 0.0;
        for c in sim.contacts() {
            self.last_touch = t;
            touched[c.segment] = true;
            let post = posts[c.post].centre;
            log.side_weight += length(c.force) * (c.point.x - post.x).signum();
            if c.segment == 0 {
                force += length(c.force);
                on_head = Some((c.point, c.post, post));
            }
        }
        log.head_touch.push(touched[0]);
        log.head_contact.push(on_head);
        log.head_force.push(force);
        for (track, &on) in log.segment_touch.iter_mut().zip(touched.iter()) {
            track.push(on);
        }
        if log.nose_in.is_none() && sim.nose_tip().y >= setup.row_front {
            log.nose_in = Some(t);
        }
        if log.tail_out.is_none() && sim.tail_tip().y >= setup.row_back {
            log.tail_out = Some(t);
        }
        if let Some(out) = log.tail_out
            && t >= out + 3.0 * setup.physics.gait.period()
        {
            return Err(None);
        }
        if t >= setup.time_cap {
            return Err(Some(Failure::TimedOut));
        }
        Ok(())
    }

    /// Runs the trial to its end and measures it.
    pub fn finish(mut self) -> TrialRecord {
        while !self.advance(1 << 16) {}
        self.record.outcome = match self.failure.take() {
            Some(failure) => Err(failure),
            None => self.measure(),
        };
        self.record
    }

    /// Reads from the set-up's free run what is out of reach of the posts: before the first
    /// step, the whole trial if the free run moved to the trial's start never comes within
    /// reach, or else its approach ([`Self::approach`], after which the trial steps on); and
    /// the run-out, once the tail has left the row and the body has settled for
    /// [`SETTLE_PERIODS`], if the free run turned and moved onto the body at the same gait
    /// phase never comes within reach. Returns whether the trial has ended, with
    /// `self.failure` saying how.
    fn read_free_run(&mut self) -> bool {
        // Taken out for the look and put back after it: no reference count moves per step.
        let Some(free) = self.free.take() else {
            return false;
        };
        let read = self.read_from(&free);
        self.free = Some(free);
        read
    }

    fn read_from(&mut self, free: &FreeCache) -> bool {
        let Some(sim) = &self.sim else {
            return false;
        };
        let n = sim.steps() as usize;
        if n == 0 {
            return self.approach(free);
        }
        let Some((first, place)) = self.run_out(free, n) else {
            return false;
        };
        self.log_free(free, n, first, &place, free.len());
        true
    }

    /// Before the first step: reads the whole trial from the free run moved to the trial's
    /// start if it never comes within reach of a post (and returns true), or else reads it up
    /// to the last kept state before it does, and takes that state up to step on from there.
    fn approach(&mut self, free: &FreeCache) -> bool {
        let place = Moved {
            from: free.head[0],
            to: self.record.start,
            turn: DVec2::X,
        };
        let end = self.end_step(free, 0, 0, &place);
        let Some(sim) = &self.sim else {
            return false;
        };
        let reach = free.first_reach(sim.posts(), 0..end.map_or(free.len(), |e| e + 1), |p| {
            place.apply(p)
        });
        let Some(reach) = reach else {
            // Out of reach all the way: the whole trial, if the free run lasts that long.
            if end.is_some() {
                self.log_free(free, 0, 0, &place, free.len());
            }
            return end.is_some();
        };
        let Some((last, state)) = free.state_before(reach) else {
            return false;
        };
        if self.log_free(free, 0, 0, &place, last + 1) {
            return true;
        }
        self.failure = None;
        let shift = place.to - place.from;
        let Some(sim) = &mut self.sim else {
            return false;
        };
        if !sim.take_up(state, shift) {
            self.failure = Some(Failure::BlewUp(
                "the set-up's free run does not fit this trial's body".into(),
            ));
            return true;
        }
        false
    }

    /// Where the run-out can be read from the free run from step `n`: the free run's sample at
    /// the same gait phase, and how it is moved onto the body.
    fn run_out(&mut self, free: &FreeCache, n: usize) -> Option<(usize, Moved)> {
        let sim = self.sim.as_ref()?;
        let log = &self.log.recording;
        let (out, _) = (log.tail_out?, log.nose_in?);
        let period = self.setup.physics.gait.period();
        if sim.time() - out.max(self.last_touch) < SETTLE_PERIODS * period
            || self.looked.is_some_and(|k| (n as u64) < k + LOOK_EVERY)
        {
            return None;
        }
        self.looked = Some(n as u64);
        let posts = sim.posts();
        // Posts that yield must be back at rest: the free run knows nothing of their motion.
        if !sim.posts_at_rest() || !free.body_clear(sim, posts) {
            return None;
        }
        let first = free.period_steps + n % free.period_steps;
        let (centre, axis) = sim.segment_pose(0);
        let place = Moved::onto(free, first, centre, axis);
        let end = self.end_step(free, n, first, &place)?;
        free.clear_of(posts, first + 1..first + (end - n) + 1, |p| place.apply(p))
            .then_some((first, place))
    }

    /// The step at which the trial would end if steps `n + 1..` were the free run's samples
    /// from `first + 1` on, moved by `place`; `None` if the free run is too short.
    fn end_step(&self, free: &FreeCache, n: usize, first: usize, place: &Moved) -> Option<usize> {
        let period = self.setup.physics.gait.period();
        let mut out = self.log.recording.tail_out;
        for j in n + 1..free.len() {
            let i = first + (j - n);
            let t = free.times[j];
            if out.is_none() && place.apply(*free.tail.get(i)?).y >= self.setup.row_back {
                out = Some(t);
            }
            if out.is_some_and(|o| t >= o + 3.0 * period) || t >= self.setup.time_cap {
                return (i < free.len()).then_some(j);
            }
        }
        None
    }

    /// Logs steps `n + 1..until` as [`Self::step`] would, from the free run's samples
    /// `first + 1..` moved by `place`. Returns whether the trial ended on one of them
    /// (`self.failure` then says how); if not, `self.failure` is a time-out, which the caller
    /// keeps only where it read to the free run's end (its callers first make sure the trial
    /// ends within it).
    fn log_free(
        &mut self,
        free: &FreeCache,
        n: usize,
        first: usize,
        place: &Moved,
        until: usize,
    ) -> bool {
        let setup = &self.setup;
        let log = &mut self.log.recording;
        let period = setup.physics.gait.period();
        self.failure = Some(Failure::TimedOut);
        for j in n + 1..until.min(free.len()) {
            let i = first + (j - n);
            let (Some(&head), Some(&nose), Some(&tail)) =
                (free.head.get(i), free.nose.get(i), free.tail.get(i))
            else {
                return true;
            };
            let t = free.times[j];
            self.record.duration = t;
            let head = place.apply(head);
            if distance(head, DVec2::new(0.0, setup.row_back)) > ARENA_RADIUS {
                self.failure = Some(Failure::Escaped);
                return true;
            }
            log.times.push(t);
            log.head_path.push(head);
            if j.is_multiple_of(PATH_STRIDE) {
                self.record.path.push([head.x as f32, head.y as f32]);
            }
            log.head_touch.push(false);
            log.head_contact.push(None);
            log.head_force.push(0.0);
            for track in &mut log.segment_touch {
                track.push(false);
            }
            if log.nose_in.is_none() && place.apply(nose).y >= setup.row_front {
                log.nose_in = Some(t);
            }
            if log.tail_out.is_none() && place.apply(tail).y >= setup.row_back {
                log.tail_out = Some(t);
            }
            if let Some(out) = log.tail_out
                && t >= out + 3.0 * period
            {
                self.failure = None;
                return true;
            }
            if t >= setup.time_cap {
                return true;
            }
        }
        false
    }

    fn measure(&self) -> Result<Measures, Failure> {
        let Some(sim) = &self.sim else {
            return Err(Failure::BlewUp("no simulation".into()));
        };
        let setup = &self.setup;
        let frame = Frame {
            free_heading: setup.free_heading,
            dt: setup.physics.integrator.dt,
            period: setup.physics.gait.period(),
            omega: setup.physics.gait.omega(),
            outlines: &setup.physics.posts.local_outlines(),
            mean_x: self.record.start.x + setup.mean_offset,
            row_back: setup.row_back,
            max_head_speed: setup.max_head_speed,
        };
        self.log.recording.measure(&frame, sim.tracking())
    }
}
