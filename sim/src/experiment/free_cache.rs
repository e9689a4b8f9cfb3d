//! The free run every trial of a set-up shares, kept so that a trial need not step the parts of
//! its run where nothing is within reach of a post.
//!
//! Every trial of a set-up starts from the same shape, heading and gait phase, only somewhere
//! else, and the floor is the same everywhere: until some part of the body comes within reach
//! of a post, a trial is this free run moved to its start. And a body that has left the posts
//! behind runs on the free gait's cycle again, from wherever it is: at the same gait phase the
//! free run is there too, turned and moved. [`super::trial::TrialRun`] reads its head path, its
//! nose and tail and its segments from here instead of stepping them, and where it does come
//! within reach it takes up the engine's state kept last before that and steps on from there:
//! in the ideal engine (whose shape follows the gait exactly), where a gait period is a whole
//! number of steps.
//! `docs/physics.md` ("Accuracy against a fine step") measures what this changes.

use crate::body::Segment;
use crate::physics::{Engine, IdealState, PhysicsConfig, Simulation, StartPose};
use crate::world::{Post, PostLayout};
use glam::DVec2;
use std::sync::{Arc, OnceLock};

/// How long the kept free run is, s (a trial's run rarely goes past 45 s).
const SECONDS: f64 = 60.0;

/// How close to a post (between the post's surface and a circle around a segment that holds
/// the whole segment) counts as within reach, m. The engines look for contacts within 2 mm.
pub(crate) const MARGIN: f64 = 0.01;

/// The engine's whole state is kept every this many steps, for a trial to take up where it
/// comes within reach of a post (it steps at most this many steps more than it must).
pub(crate) const STATE_EVERY: usize = 8;

/// Above this many posts the kept run is not used (the reach test is one pass over the posts).
pub(crate) const MOST_POSTS: usize = 16;

/// How long after the last contact (and, behind posts, after the tail has left the row) the
/// body is taken to be back on the free gait's cycle, in gait periods: 0.67 s at the default
/// frequency, some 25 times the 0.03 s in which the floor damps a segment's velocity. (Reading
/// the run-out from the free run straight away moves no trial's theta by 0.005 degrees;
/// `docs/physics.md`.)
pub(crate) const SETTLE_PERIODS: f64 = 0.1;

/// How many steps apart a trial looks again whether its run-out can be read from the free run.
pub(crate) const LOOK_EVERY: u64 = 60;

/// The kept free run, one sample per step from `t = 0`, from the head at the origin.
#[derive(Debug)]
pub(crate) struct FreeCache {
    /// Steps in one gait period.
    pub(crate) period_steps: usize,
    /// Segments per sample.
    segments: usize,
    pub(crate) times: Vec<f64>,
    pub(crate) head: Vec<DVec2>,
    pub(crate) nose: Vec<DVec2>,
    pub(crate) tail: Vec<DVec2>,
    /// The head segment's centre and axis.
    pub(crate) head_centre: Vec<DVec2>,
    pub(crate) head_axis: Vec<DVec2>,
    /// Every segment's centre, sample by sample.
    centres: Vec<DVec2>,
    /// Per segment, the radius about its centre that holds the whole segment, m.
    pub(crate) reach: Vec<f64>,
    /// Every sample's mean of the segments' centres.
    pub(crate) middles: Vec<DVec2>,
    /// The farthest any segment reaches from the mean of the centres in any sample, m.
    pub(crate) span: f64,
    /// The farthest any segment's centre moves from one sample to the next, m.
    pub(crate) most_move: f64,
    /// The engine's state at every [`STATE_EVERY`]-th sample, from the first.
    states: Vec<(IdealState, u64)>,
}

impl FreeCache {
    /// The free run of `physics` from `heading` (its posts taken away), if trials can use it:
    /// the ideal engine, a gait period of a whole number of steps, and few posts.
    pub(crate) fn build(physics: &PhysicsConfig, heading: f64, time_cap: f64) -> Option<Self> {
        let dt = physics.integrator.dt;
        let steps_per_period = physics.gait.period() / dt;
        let period_steps = steps_per_period.round();
        if physics.integrator.engine != Engine::Ideal
            || (steps_per_period - period_steps).abs() > 1e-6
            || period_steps < 1.0
            || physics.posts.posts().len() > MOST_POSTS
        {
            return None;
        }
        let mut free = physics.clone();
        free.posts = PostLayout::None;
        let start = StartPose {
            head: DVec2::ZERO,
            heading,
        };
        let mut sim = Simulation::new(free, start).ok()?;
        let segments = sim.shapes().len();
        let count = (SECONDS.min(time_cap) / dt).ceil() as usize + 1;
        let mut cache = Self {
            period_steps: period_steps as usize,
            segments,
            times: Vec::with_capacity(count),
            head: Vec::with_capacity(count),
            nose: Vec::with_capacity(count),
            tail: Vec::with_capacity(count),
            head_centre: Vec::with_capacity(count),
            head_axis: Vec::with_capacity(count),
            centres: Vec::with_capacity(count * segments),
            reach: sim.shapes().iter().map(Segment::reach).collect(),
            middles: Vec::with_capacity(count),
            span: 0.0,
            most_move: 0.0,
            states: Vec::with_capacity(count / STATE_EVERY + 1),
        };
        cache.keep(&sim);
        while cache.times.len() < count {
            sim.step().ok()?;
            cache.keep(&sim);
        }
        Some(cache)
    }

    fn keep(&mut self, sim: &Simulation) {
        if self.times.len().is_multiple_of(STATE_EVERY)
            && let Some(state) = sim.state()
        {
            self.states.push(state);
        }
        self.times.push(sim.time());
        self.head.push(sim.head());
        self.nose.push(sim.nose_tip());
        self.tail.push(sim.tail_tip());
        let (centre, axis) = sim.segment_pose(0);
        self.head_centre.push(centre);
        self.head_axis.push(axis);
        self.centres
            .extend((0..self.segments).map(|k| sim.segment_pose(k).0));
        let i = self.times.len() - 1;
        let now = self.centres_at(i);
        let middle = now.iter().sum::<DVec2>() / self.segments as f64;
        let span = (now.iter().zip(&self.reach))
            .map(|(&c, &r)| c.distance(middle) + r)
            .fold(0.0, f64::max);
        let moved = match i.checked_sub(1) {
            Some(before) => (now.iter().zip(self.centres_at(before)))
                .map(|(&c, &b)| c.distance(b))
                .fold(0.0, f64::max),
            None => 0.0,
        };
        self.middles.push(middle);
        self.span = self.span.max(span);
        self.most_move = self.most_move.max(moved);
    }

    /// Every segment's centre at sample `i`, head first.
    pub(crate) fn centres_at(&self, i: usize) -> &[DVec2] {
        &self.centres[i * self.segments..(i + 1) * self.segments]
    }

    /// Samples kept.
    pub(crate) fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether, at every sample in `samples`, every segment (placed by `place` from where the
    /// kept run has it) is out of reach of every post.
    pub(crate) fn clear_of(
        &self,
        posts: &[Post],
        samples: std::ops::Range<usize>,
        place: impl Fn(DVec2) -> DVec2,
    ) -> bool {
        self.first_reach(posts, samples, place).is_none()
    }

    /// The first sample in `samples` at which some segment (placed by `place`) is within
    /// reach of a post.
    pub(crate) fn first_reach(
        &self,
        posts: &[Post],
        mut samples: std::ops::Range<usize>,
        place: impl Fn(DVec2) -> DVec2,
    ) -> Option<usize> {
        samples.find(|&i| {
            !self
                .centres_at(i)
                .iter()
                .zip(&self.reach)
                .all(|(&c, &r)| out_of_reach(place(c), r, posts))
        })
    }

    /// The last kept state before sample `sample`, and its sample; none before the first
    /// [`STATE_EVERY`] samples.
    pub(crate) fn state_before(&self, sample: usize) -> Option<(usize, &(IdealState, u64))> {
        let k = sample.checked_sub(1)? / STATE_EVERY;
        if k == 0 {
            return None;
        }
        self.states.get(k).map(|state| (k * STATE_EVERY, state))
    }

    /// Whether every segment of `sim` (this run's body, placed anywhere) is out of reach of
    /// every post.
    pub(crate) fn body_clear(&self, sim: &Simulation, posts: &[Post]) -> bool {
        self.reach
            .iter()
            .enumerate()
            .all(|(k, &r)| out_of_reach(sim.segment_pose(k).0, r, posts))
    }
}

/// A rigid move of the free run onto a trial: `p` goes to `to + turn (p - from)`, with `turn`
/// the rotation's `(cos, sin)`.
pub(crate) struct Moved {
    pub(crate) from: DVec2,
    pub(crate) to: DVec2,
    pub(crate) turn: DVec2,
}

impl Moved {
    /// The move that puts the head segment of `free`'s sample `sample` at `centre`, its axis
    /// along `axis`.
    pub(crate) fn onto(free: &FreeCache, sample: usize, centre: DVec2, axis: DVec2) -> Self {
        let a0 = free.head_axis[sample];
        Self {
            from: free.head_centre[sample],
            to: centre,
            turn: DVec2::new(a0.dot(axis), a0.perp_dot(axis)),
        }
    }

    pub(crate) fn apply(&self, p: DVec2) -> DVec2 {
        let v = p - self.from;
        self.to
            + DVec2::new(
                self.turn.x * v.x - self.turn.y * v.y,
                self.turn.y * v.x + self.turn.x * v.y,
            )
    }

    /// A kept engine state moved as its points are.
    pub(crate) fn state(&self, state: &(IdealState, u64)) -> (IdealState, u64) {
        (state.0.placed(self.from, self.to, self.turn), state.1)
    }
}

/// Whether a circle of radius `r` about `centre` is out of reach of every post.
fn out_of_reach(centre: DVec2, r: f64, posts: &[Post]) -> bool {
    posts
        .iter()
        .all(|p| centre.distance(p.centre) > p.radius + r + MARGIN)
}

/// A set-up's kept free run, made the first time a trial asks (not serialised: each process
/// or worker makes its own). A clone starts empty: a cloned set-up may be changed before its
/// trials run, and must not read the free run of what it was.
#[derive(Default)]
pub(crate) struct Shared(OnceLock<Option<Arc<FreeCache>>>);

impl Clone for Shared {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl Shared {
    /// The kept run, made by `make` if it is not yet.
    pub(crate) fn get(&self, make: impl FnOnce() -> Option<FreeCache>) -> Option<Arc<FreeCache>> {
        self.0.get_or_init(|| make().map(Arc::new)).clone()
    }

    /// A copy holding the run this one has made, for a set-up whose free run is the same (the
    /// kept run has no posts, so another layout's is this one).
    pub(crate) fn same_run(&self) -> Self {
        match self.0.get() {
            Some(kept) => Self(OnceLock::from(kept.clone())),
            None => Self::default(),
        }
    }
}

impl PartialEq for Shared {
    /// Set-ups compare by what they are, not by what they have kept.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Shared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self.0.get() {
            Some(Some(_)) => "Shared(kept)",
            Some(None) => "Shared(none)",
            None => "Shared(not yet)",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clone_keeps_nothing_and_makes_its_own() {
        let shared = Shared::default();
        let physics = PhysicsConfig::default();
        let kept = shared.get(|| FreeCache::build(&physics, 0.0, 120.0));
        let kept = kept.expect("the default set-up keeps a free run");
        assert_eq!(kept.period_steps, 800);
        assert_eq!(kept.len(), 7201);
        // The same one again, without making it.
        assert!(shared.get(|| panic!("made twice")).is_some());
        // A clone makes its own.
        let mut made = false;
        let _ = shared.clone().get(|| {
            made = true;
            None
        });
        assert!(made);
        // The state kept last before a sample, none within the first few steps.
        assert!(kept.state_before(STATE_EVERY).is_none());
        let (at, state) = kept.state_before(10 * STATE_EVERY + 1).expect("kept");
        assert_eq!(at, 10 * STATE_EVERY);
        assert_eq!(state.1, at as u64);
        assert_eq!(state.0.time, kept.times[at]);
        // Engines whose shape does not follow the gait exactly keep none.
        let mut compliant = PhysicsConfig::default();
        compliant.integrator.engine = Engine::Compliant;
        assert!(FreeCache::build(&compliant, 0.0, 120.0).is_none());
    }

    #[test]
    fn a_taken_up_state_steps_on_as_the_run_it_came_from() {
        let physics = PhysicsConfig::default();
        let start = StartPose {
            head: DVec2::new(0.1, -0.2),
            heading: 0.3,
        };
        let new = || Simulation::new(physics.clone(), start).expect("the default robot");
        let mut run = new();
        for _ in 0..80 {
            run.step().expect("steps");
        }
        let state = run.state().expect("the ideal engine keeps its state");
        let (mut same, mut moved) = (new(), new());
        let shift = DVec2::new(0.5, -0.25);
        assert!(same.take_up(&state, DVec2::ZERO) && moved.take_up(&state, shift));
        assert_eq!((same.steps(), same.time()), (run.steps(), run.time()));
        for sim in [&mut run, &mut same, &mut moved] {
            for _ in 0..200 {
                sim.step().expect("steps");
            }
        }
        for k in 0..run.shapes().len() {
            // Taken up where it was, bit for bit; moved, the same run moved (to rounding).
            assert_eq!(same.segment_pose(k), run.segment_pose(k), "segment {k}");
            let (at, axis) = moved.segment_pose(k);
            assert!(
                (at - shift - run.segment_pose(k).0).length() < 1e-12,
                "segment {k}"
            );
            assert!(
                (axis - run.segment_pose(k).1).length() < 1e-12,
                "segment {k}"
            );
        }
    }
}
