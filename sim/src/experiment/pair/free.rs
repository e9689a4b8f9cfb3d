//! A pair trial's stretches where the two robots are out of each other's reach, read from
//! kept free runs instead of stepped, as a single post's trial reads its own
//! (`free_cache.rs`).
//!
//! Each robot starts at rest, in its gait's shape, at one of a few gait phases: until
//! some part of one comes within reach of the other, it is the free run from that phase
//! moved and turned onto its start. So a trial takes both robots' kept runs, reads the
//! approach up to the last state kept before they come within reach, takes up those states,
//! and steps the meeting. Once they have parted and [`SETTLE_PERIODS`] have passed since
//! they last touched, each is back on its free gait's cycle: at the same gait phase its kept
//! run is there too, moved and turned onto its head segment. If the two so moved stay out of
//! each other's reach to the trial's end, the rest is read as well.
//!
//! Only where the kept runs exist (the ideal engine, a gait period of a whole number of
//! steps) and last long enough; otherwise the trial steps. `docs/many-robots.md` ("What they
//! cost") measures what this saves and what it changes.

use crate::experiment::free_cache::{FreeCache, LOOK_EVERY, MARGIN, Moved, SETTLE_PERIODS, Shared};
use crate::physics::{Crowd, SimError};
use glam::DVec2;
use std::sync::Arc;

/// The kept free runs a pair's trials read, in slots: one per gait phase of robot 0's gait,
/// and one per phase of robot 1's when it has a gait or body of its own, each made the first time a
/// trial asks (not serialised: each process or worker makes its own). A clone starts empty:
/// a cloned set-up may be changed before its trials run; [`Kept::shared`] shares the store
/// with a set-up of the same robots.
pub(super) struct Kept(Arc<Vec<Shared>>);

impl Clone for Kept {
    fn clone(&self) -> Self {
        Self::new(self.0.len())
    }
}

impl Kept {
    /// `slots` empty slots.
    pub(super) fn new(slots: usize) -> Self {
        Self(Arc::new((0..slots).map(|_| Shared::default()).collect()))
    }

    /// The run in `slot`, made by `make` if it is not yet (none past the last slot).
    pub(super) fn get(
        &self,
        slot: usize,
        make: impl FnOnce() -> Option<FreeCache>,
    ) -> Option<Arc<FreeCache>> {
        self.0.get(slot)?.get(make)
    }

    /// The same store, for a set-up of the same robots (at another angle: the free runs do
    /// not depend on it), so that the runs either makes serve both.
    pub(super) fn shared(&self) -> Self {
        Self(Arc::clone(&self.0))
    }
}

impl PartialEq for Kept {
    /// Set-ups compare by what they are, not by what they have kept.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Kept {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Kept")
    }
}

/// Both robots' kept runs, and where a trial reads them.
pub(super) struct FreeRuns {
    runs: [Arc<FreeCache>; 2],
    /// The trial's steps.
    steps: usize,
    /// When the robots last touched (or the meeting began), s.
    last_touch: f64,
    /// The step at which the trial last looked whether its run-out is free.
    looked: Option<u64>,
}

impl FreeRuns {
    /// Both robots' kept runs, for a trial of `steps`.
    pub(super) fn new(runs: [Arc<FreeCache>; 2], steps: usize) -> Self {
        Self {
            runs,
            steps,
            last_touch: 0.0,
            looked: None,
        }
    }

    /// Before the first step: reads the head paths into `heads` from both kept runs, moved
    /// onto the robots' starts, up to the last state kept before the two come within reach
    /// of each other, and takes those states up into `crowd`; or the whole trial, if they
    /// never do. Returns the steps read.
    pub(super) fn approach(
        &mut self,
        crowd: &mut Crowd,
        heads: &mut [Vec<DVec2>; 2],
    ) -> Result<usize, SimError> {
        let places = [0, 1].map(|r| {
            let (centre, axis) = crowd.segment_pose(r, 0);
            Moved::onto(&self.runs[r], 0, centre, axis)
        });
        let len = self.runs[0].len().min(self.runs[1].len());
        let reach = self.first_reach(&places, ([0, 0], 0), 1, (len - 1).min(self.steps));
        let reach = match reach {
            None if len > self.steps => {
                self.read(&places, [0, 0], 0, self.steps, heads);
                return Ok(self.steps);
            }
            None => len - 1,
            Some(j) => j,
        };
        let (Some((last, zero)), Some((_, one))) = (
            self.runs[0].state_before(reach),
            self.runs[1].state_before(reach),
        ) else {
            return Ok(0);
        };
        let states = [places[0].state(zero), places[1].state(one)];
        if !crowd.take_up(&states) {
            return Err(SimError::Invalid(
                "the pair's kept free runs do not fit its robots".into(),
            ));
        }
        self.read(&places, [0, 0], 0, last, heads);
        self.last_touch = crowd.time();
        Ok(last)
    }

    /// After a step: if the robots have parted, settled and would stay out of each other's
    /// reach running free to the trial's end, reads the rest of their head paths into
    /// `heads` from their kept runs, moved onto them at the same gait phase, and returns true.
    pub(super) fn run_out(&mut self, crowd: &Crowd, heads: &mut [Vec<DVec2>; 2]) -> bool {
        if !crowd.meetings().is_empty() {
            self.last_touch = crowd.time();
            return false;
        }
        let n = crowd.steps();
        let period = self.runs[0].period_steps.max(self.runs[1].period_steps) as f64;
        let settled = crowd.time() - self.last_touch
            >= SETTLE_PERIODS * period * crowd.config().integrator.dt;
        if !settled || self.looked.is_some_and(|k| n < k + LOOK_EVERY) {
            return false;
        }
        self.looked = Some(n);
        let n = n as usize;
        if !self.bodies_apart(crowd) {
            return false;
        }
        let first = [0, 1].map(|r| self.runs[r].period_steps + n % self.runs[r].period_steps);
        let places = [0, 1].map(|r| {
            let (centre, axis) = crowd.segment_pose(r, 0);
            Moved::onto(&self.runs[r], first[r], centre, axis)
        });
        let fits = (0..2).all(|r| first[r] + (self.steps - n) < self.runs[r].len());
        if !fits
            || self
                .first_reach(&places, (first, n), n + 1, self.steps)
                .is_some()
        {
            return false;
        }
        self.read(&places, first, n, self.steps, heads);
        true
    }

    /// Pushes onto `heads` steps `n + 1..=until`, from each kept run's samples `first[r] + 1..`
    /// moved by `places[r]`.
    fn read(
        &self,
        places: &[Moved; 2],
        first: [usize; 2],
        n: usize,
        until: usize,
        heads: &mut [Vec<DVec2>; 2],
    ) {
        for (r, path) in heads.iter_mut().enumerate() {
            let run = &self.runs[r];
            path.extend((n + 1..=until).map(|j| places[r].apply(run.head[first[r] + j - n])));
        }
    }

    /// The first step in `from..=to` at which the robots' kept runs, moved by `places`, come
    /// within reach of each other, each at its sample `first[r]` plus the steps past `n`.
    /// Between looks it skips as many steps as the gap could not close in: no segment's
    /// centre moves more than its run's [`FreeCache::most_move`] a step.
    fn first_reach(
        &self,
        places: &[Moved; 2],
        (first, n): ([usize; 2], usize),
        from: usize,
        to: usize,
    ) -> Option<usize> {
        let closing = self.runs[0].most_move + self.runs[1].most_move;
        let mut j = from;
        while j <= to {
            let gap = self.gap(places, first.map(|f| f + j - n));
            if gap <= 0.0 {
                return Some(j);
            }
            j += ((gap / closing) as usize).max(1);
        }
        None
    }

    /// How far the robots' kept runs at samples `at`, moved by `places`, are from coming
    /// within reach of each other, m (at most; `<= 0` where they are within reach): the least
    /// over their segments of the distance less both reaches and [`MARGIN`], or where they
    /// are far apart, a lower bound on it from circles about their middles.
    fn gap(&self, places: &[Moved; 2], at: [usize; 2]) -> f64 {
        let [a, b] = &self.runs;
        let middles = [0, 1].map(|r| places[r].apply(self.runs[r].middles[at[r]]));
        let far = middles[0].distance(middles[1]) - a.span - b.span - MARGIN;
        if far > 0.0 {
            return far;
        }
        let placed = |r: usize| {
            let run = &self.runs[r];
            run.centres_at(at[r])
                .iter()
                .map(move |&c| places[r].apply(c))
        };
        self.least_gap(placed(0), placed(1))
    }

    /// Whether `crowd`'s two robots, where they are, are out of each other's reach.
    fn bodies_apart(&self, crowd: &Crowd) -> bool {
        let centres =
            |r: usize| (0..crowd.shapes(r).len()).map(move |k| crowd.segment_pose(r, k).0);
        self.least_gap(centres(0), centres(1)) > 0.0
    }

    /// The least, over a segment of each robot (their centres `a` and `b`, head first), of
    /// the distance less both segments' reaches and [`MARGIN`], m.
    fn least_gap(
        &self,
        a: impl Iterator<Item = DVec2>,
        b: impl Iterator<Item = DVec2> + Clone,
    ) -> f64 {
        let [ra, rb] = [&self.runs[0].reach, &self.runs[1].reach];
        a.zip(ra)
            .flat_map(|(c, r)| {
                b.clone()
                    .zip(rb)
                    .map(move |(d, s)| c.distance(d) - r - s - MARGIN)
            })
            .fold(f64::INFINITY, f64::min)
    }
}
