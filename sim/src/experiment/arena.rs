//! A crowd of robots in a square arena, walled or periodic (`docs/many-robots.md`): each
//! robot starts at rest at a random place, heading and gait phase (from the seed) where its
//! body touches no other's and no wall; the crowd runs for a while; and what it does is
//! measured, per gait period: each robot's advance and heading, its collisions with other
//! robots (a pair's contact begun after at least [`APART_PERIODS`] of a gait period without
//! one) and with the walls, the heading's turn per metre and its
//! autocorrelation, the polar order, and jams (a contact with other robots unbroken for more
//! than [`JAM_PERIODS`] gait periods).
//!
//! Some of its robots may be of a second kind ([`ArenaSetup::with_mix`], [`Mix`]): a second
//! gait of any frequency, and a body of their own if given; each run then measures each
//! kind's robots apart as well.
//!
//! An arena may hold posts too ([`ArenaSetup::with_posts`]): a random field of equal posts
//! laid out afresh for each run from its seed once the robots are placed (less the posts
//! within reach of their starts), which the robots scatter off; each run then counts its
//! robots' collisions with posts as well. On a periodic floor the field repeats across the
//! edges, as the robots do.

pub use super::arena_mix::GaitFigures;
use super::arena_mix::{self, Lagged, Mix};
use super::arena_posts;
pub use super::arena_posts::{ArenaPosts, POST_GAP};
use crate::body::{Gait, Robot};
use crate::physics::{Crowd, Member, PhysicsConfig, SimError, StartPose};
use crate::stats::random::{splitmix, unit};
use crate::world::vector::length;
use crate::world::{Post, PostLayout};
use glam::DVec2;
use heading::Readings;
pub use heading::{LAGS, STALLED, TURN_LAG};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How far (m) a robot's segment centres keep from each other's and from the walls at the
/// start: more than a segment's width, so that no parts touch.
const CLEAR: f64 = 0.06;
/// Tries to place each robot before the arena is called too full.
const TRIES: usize = 2_000;
/// A pair's contact begun after less than this many gait periods without one continues the
/// collision before it (bodies sliding along each other touch on and off).
pub const APART_PERIODS: f64 = 0.5;
/// A contact with other robots unbroken for more than this many gait periods is a jam.
pub const JAM_PERIODS: f64 = 3.0;
/// The crossing angles of the pair ensemble behind the dilute limit, degrees.
pub const PAIR_ANGLES_DEG: [f64; 6] = [30.0, 60.0, 90.0, 120.0, 150.0, 180.0];
/// The most robots an arena holds.
pub const MOST_ROBOTS: usize = 60;

/// An arena's edges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Edges {
    /// Walls all round.
    Walled,
    /// None: a robot leaving across one side comes back in across the other, and robots
    /// meet across them (a crowd without walls, as in a wider floor of the same density).
    #[default]
    Periodic,
}

/// A crowd's set-up: the physics (its posts replaced by the walls, or none), how many
/// robots, and the arena's side and edges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArenaSetup {
    /// The physics every robot runs; its posts are the arena's walls.
    pub physics: PhysicsConfig,
    /// Robots.
    pub robots: usize,
    /// The arena's inner side, m.
    pub side: f64,
    /// Its edges.
    pub edges: Edges,
    /// How long it runs, s.
    pub duration: f64,
    /// A free robot's advance per gait period, m.
    pub free_advance: f64,
    /// The posts standing in a walled arena, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub posts: Option<ArenaPosts>,
    /// The robots of a second kind (gait and body), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix: Option<Mix>,
}

/// What one run of a crowd measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArenaRecord {
    /// Robots.
    pub robots: usize,
    /// The fraction of the arena's floor the robots' bodies cover.
    pub area_fraction: f64,
    /// The heads' total advance, period by period, m.
    pub distance: f64,
    /// Collisions between robots, counted per robot (a pair's first touch counts for both).
    pub collisions: usize,
    /// Collisions with the walls, per robot.
    pub wall_hits: usize,
    /// Among posts: collisions with them, counted per robot (a robot's contact with a post
    /// begun after at least [`APART_PERIODS`] of a gait period without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub post_hits: Option<usize>,
    /// Among posts: how many stood in the arena.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub posts: Option<usize>,
    /// Among posts: the share of the floor they stood on that they covered.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub post_fraction: Option<f64>,
    /// Collisions with other robots per robot per metre, 1/m.
    pub collisions_per_metre: f64,
    /// The mean free path between collisions with other robots, m (none without any).
    pub mean_free_path: Option<f64>,
    /// The heading's squared turn per metre, rad^2/m: the mean squared change of a robot's
    /// heading (its course: its advance's direction over its own gait period, read once each
    /// of the crowd's periods; see `arena/heading.rs`) over [`TURN_LAG`] periods, over the
    /// mean distance it travelled between them; leaving out windows with a period at a wall or
    /// one whose advance is under [`STALLED`] of the free advance.
    pub turn_per_metre: f64,
    /// The heading's autocorrelation, `<cos(psi(t + k T) - psi(t))>` for lags k = 1 to
    /// [`LAGS`] periods (as many as the run is long less one), over every robot and start.
    pub autocorrelation: Vec<f64>,
    /// The polar order, `|<unit heading>|` over the robots, averaged over the run's second half.
    pub polar_order: f64,
    /// Robots that were ever jammed.
    pub jammed: usize,
    /// The fraction of robot-time spent in jams.
    pub jammed_time: f64,
    /// With a second kind of robot: each kind's robots' figures, the crowd's kind first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by_gait: Option<[GaitFigures; 2]>,
}

impl ArenaSetup {
    /// The set-up, checked: 1 to [`MOST_ROBOTS`] robots in an arena 0.5 to 20 m a side, for
    /// 1 to 3,600 s.
    pub fn new(
        physics: PhysicsConfig,
        robots: usize,
        (side, edges): (f64, Edges),
        duration: f64,
    ) -> Result<Self, SimError> {
        if !(1..=MOST_ROBOTS).contains(&robots) {
            return Err(SimError::Invalid(format!(
                "an arena holds 1 to {MOST_ROBOTS} robots, not {robots}"
            )));
        }
        if !(0.5..=20.0).contains(&side) {
            return Err(SimError::Invalid(format!(
                "the arena's side must be 0.5 to 20 m, got {side}"
            )));
        }
        if !(1.0..=3_600.0).contains(&duration) {
            return Err(SimError::Invalid(format!(
                "a crowd runs 1 to 3600 s, not {duration}"
            )));
        }
        let mut physics = physics;
        physics.posts = match edges {
            Edges::Walled => arena_posts::walls(side),
            Edges::Periodic => PostLayout::None,
        };
        physics.validate()?;
        let least = Crowd::least_periodic_side([physics.robot]);
        if edges == Edges::Periodic && side <= least {
            return Err(SimError::Invalid(format!(
                "a periodic arena must be more than {least:.2} m a side for robots of this body \
                 (twice as far as two can reach), got {side}"
            )));
        }
        let free_advance = arena_mix::free_advance(&physics)?;
        Ok(Self {
            physics,
            robots,
            side,
            edges,
            duration,
            free_advance,
            posts: None,
            mix: None,
        })
    }

    /// The same arena with `share` (0 to 1) of its robots, the last placed, running `gait`
    /// on `robot`'s body if given ([`Mix::new`]; on a periodic floor, one wide enough for
    /// both bodies).
    pub fn with_mix(
        self,
        (gait, robot): (Gait, Option<Robot>),
        share: f64,
    ) -> Result<Self, SimError> {
        let mix = Mix::new(&self.physics, self.robots, (gait, robot), share)?;
        let least = Crowd::least_periodic_side([
            self.physics.robot,
            mix.robot.unwrap_or(self.physics.robot),
        ]);
        if self.edges == Edges::Periodic
            && mix.robot.is_some()
            && mix.robots > 0
            && self.side <= least
        {
            return Err(SimError::Invalid(format!(
                "a periodic arena must be more than {least:.2} m a side for robots of both \
                 bodies (twice as far as two can reach), got {}",
                self.side
            )));
        }
        Ok(Self {
            mix: Some(mix),
            ..self
        })
    }

    /// The second kind, if robot `r` is of it.
    fn kind_of(&self, r: usize) -> Option<Mix> {
        self.mix.filter(|m| m.runs(r, self.robots))
    }

    /// A free robot's advance per period on robot `r`'s gait, m.
    fn free_advance_of(&self, r: usize) -> f64 {
        self.kind_of(r)
            .map_or(self.free_advance, |m| m.free_advance)
    }

    /// The same arena with `posts` standing in it (if any; see [`ArenaPosts::check`]).
    pub fn with_posts(self, posts: Option<ArenaPosts>) -> Result<Self, SimError> {
        let Some(posts) = posts else {
            return Ok(self);
        };
        let periodic = self.edges == Edges::Periodic;
        posts.check((self.side, periodic), self.physics.posts.posts().len())?;
        Ok(Self {
            posts: Some(posts),
            ..self
        })
    }

    /// The posts of the run from `seed`, inside the walls (none without posts): the random
    /// field, less the posts within reach of a robot's start (the robots are placed first).
    pub fn field(&self, seed: u64) -> Result<Vec<Post>, SimError> {
        Ok(self.field_among(seed, &self.starts(seed)?))
    }

    /// The posts of the run from `seed` among the robots starting as `members`.
    fn field_among(&self, seed: u64, members: &[Member]) -> Vec<Post> {
        let Some(posts) = self.posts else {
            return Vec::new();
        };
        let starts: Vec<DVec2> = members
            .iter()
            .flat_map(|m| Crowd::start_centres(&self.physics, m))
            .collect();
        posts.field(
            (self.side, self.edges == Edges::Periodic),
            splitmix(seed ^ 0x706f_7374_7321),
            (&starts, CLEAR),
        )
    }

    /// The physics of the run from `seed` with its robots starting as `members`: the walls,
    /// if any, and the posts of [`Self::field`] after them.
    fn floor(&self, seed: u64, members: &[Member]) -> PhysicsConfig {
        let mut physics = self.physics.clone();
        arena_posts::stand(&mut physics.posts, &self.field_among(seed, members));
        physics
    }

    /// The fraction of the floor the robots' bodies cover.
    pub fn area_fraction(&self) -> f64 {
        let covered: f64 = (0..self.robots)
            .map(|r| {
                let body = self.kind_of(r).and_then(|m| m.robot);
                let body = body.unwrap_or(self.physics.robot);
                body.body_length() * body.width
            })
            .sum();
        covered / (self.side * self.side)
    }

    /// The robots' starts for `seed`: each at a random place, heading and gait phase where it
    /// clears the walls and every robot placed before it; an error if the arena is too full.
    pub fn starts(&self, seed: u64) -> Result<Vec<Member>, SimError> {
        let mut placed: Vec<Vec<DVec2>> = Vec::new();
        let mut members = Vec::new();
        let mut h = splitmix(seed);
        let half = self.side / 2.0 - CLEAR;
        for r in 0..self.robots {
            let mut found = None;
            let kind = self.kind_of(r);
            for _ in 0..TRIES {
                let mut draw = || {
                    h = splitmix(h);
                    unit(h)
                };
                let member = Member {
                    start: StartPose {
                        head: DVec2::new((2.0 * draw() - 1.0) * half, (2.0 * draw() - 1.0) * half),
                        heading: std::f64::consts::TAU * draw(),
                    },
                    phase: std::f64::consts::TAU * draw(),
                    gait: kind.map(|m| m.gait),
                    robot: kind.and_then(|m| m.robot),
                };
                let centres = Crowd::start_centres(&self.physics, &member);
                let inside = self.edges == Edges::Periodic
                    || centres.iter().all(|c| c.x.abs() < half && c.y.abs() < half);
                let clear = placed
                    .iter()
                    .flatten()
                    .all(|p| centres.iter().all(|c| self.apart(*c, *p) > 2.0 * CLEAR));
                if inside && clear {
                    found = Some((member, centres));
                    break;
                }
            }
            let Some((member, centres)) = found else {
                return Err(SimError::Invalid(format!(
                    "{} robots do not fit at random in an arena {} m a side (placed {r})",
                    self.robots, self.side
                )));
            };
            members.push(member);
            placed.push(centres);
        }
        Ok(members)
    }

    /// How far apart two points are on the arena's floor (across its edges, if periodic), m.
    fn apart(&self, a: DVec2, b: DVec2) -> f64 {
        arena_posts::apart(a, b, (self.edges == Edges::Periodic).then_some(self.side))
    }

    /// The crowd from the starts of `seed`, on the arena's floor.
    pub fn crowd(&self, seed: u64) -> Result<Crowd, SimError> {
        let members = self.starts(seed)?;
        match self.edges {
            Edges::Walled => Crowd::new(self.floor(seed, &members), &members),
            Edges::Periodic => Crowd::periodic(self.floor(seed, &members), &members, self.side),
        }
    }

    /// Runs the crowd from the starts of `seed` and measures it.
    pub fn run(&self, seed: u64) -> Result<ArenaRecord, SimError> {
        let mut crowd = self.crowd(seed)?;
        let dt = self.physics.integrator.dt;
        let period_steps = ((self.physics.gait.period() / dt).round() as usize).max(1);
        let periods = ((self.duration / dt) as usize / period_steps).max(2);
        let n = self.robots;
        let mut watch = Watch::new(n, dt, period_steps);
        let mut heads = vec![(0..n).map(|r| crowd.unwrapped_head(r)).collect::<Vec<_>>()];
        // Each robot's course over its own gait period, read once each of the crowd's.
        let own_steps = (0..n).map(|r| {
            let period = self
                .kind_of(r)
                .map_or(self.physics.gait, |m| m.gait)
                .period();
            ((period / dt).round() as usize).max(1)
        });
        let mut lagged = Lagged::new(own_steps, period_steps, &heads[0]);
        let mut courses = Vec::new();
        // The layout's walls come first, the posts after them.
        let walls = self.physics.posts.posts().len();
        let mut walled = vec![vec![false; n]];
        for _ in 0..periods {
            let mut wall = vec![false; n];
            for _ in 0..period_steps {
                crowd.step()?;
                watch.see(&crowd, walls);
                lagged.see(&crowd);
                for (r, w) in wall.iter_mut().enumerate() {
                    *w |= crowd.contacts(r).iter().any(|c| c.post < walls);
                }
            }
            let now: Vec<DVec2> = (0..n).map(|r| crowd.unwrapped_head(r)).collect();
            let last = heads.last().unwrap_or(&now);
            courses.push((0..n).map(|r| lagged.course(r, now[r], last[r])).collect());
            heads.push(now);
            walled.push(wall);
        }
        let hits = watch.post_hits;
        let mut record = watch.record(self, (&heads, &courses), &walled);
        if self.posts.is_some() {
            let posts = &crowd.config().posts.posts()[walls..];
            record.post_hits = Some(hits);
            record.posts = Some(posts.len());
            let periodic = self.edges == Edges::Periodic;
            record.post_fraction = Some(ArenaPosts::covered((self.side, periodic), posts));
        }
        Ok(record)
    }
}

/// What the steps of a run said of the contacts between robots.
struct Watch {
    dt: f64,
    period: f64,
    /// The time now, s.
    time: f64,
    /// Per pair of robots that have touched, when they last did (s).
    last_touch: BTreeMap<(usize, usize), f64>,
    /// Per robot and post that have touched, when they last did (s).
    post_touch: BTreeMap<(usize, usize), f64>,
    /// Collisions with posts.
    post_hits: usize,
    /// Per robot: for how long it has touched another robot unbroken.
    unbroken: Vec<f64>,
    /// Collisions, counted per robot (two for each pair's).
    collisions: usize,
    /// Per robot, its collisions.
    own_collisions: Vec<usize>,
    jammed: Vec<bool>,
    jammed_time: f64,
}

impl Watch {
    fn new(n: usize, dt: f64, period_steps: usize) -> Self {
        Self {
            dt,
            period: dt * period_steps as f64,
            time: 0.0,
            last_touch: BTreeMap::new(),
            post_touch: BTreeMap::new(),
            post_hits: 0,
            unbroken: vec![0.0; n],
            collisions: 0,
            own_collisions: vec![0; n],
            jammed: vec![false; n],
            jammed_time: 0.0,
        }
    }

    /// Takes in the step just taken: a pair that touches after [`APART_PERIODS`] or more
    /// apart (or for the first time) has collided, and so has a robot and a post (the
    /// layout's posts from `walls` on; those before it are the walls).
    fn see(&mut self, crowd: &Crowd, walls: usize) {
        self.time += self.dt;
        let (time, dt) = (self.time, self.dt);
        let apart = APART_PERIODS * self.period;
        // Several contacts of one pair in one step are one touch.
        let begins =
            |last: Option<f64>| last.is_none_or(|t| t < time && time - t >= apart + 0.5 * dt);
        let mut now = vec![false; self.unbroken.len()];
        for m in crowd.meetings() {
            now[m.a] = true;
            now[m.b] = true;
            if begins(self.last_touch.insert((m.a, m.b), time)) {
                self.collisions += 2;
                self.own_collisions[m.a] += 1;
                self.own_collisions[m.b] += 1;
            }
        }
        for r in 0..now.len() {
            for c in crowd.contacts(r).iter().filter(|c| c.post >= walls) {
                // A post across a periodic floor's edge is the post itself.
                if begins(self.post_touch.insert((r, crowd.post_of(c.post)), time)) {
                    self.post_hits += 1;
                }
            }
        }
        for (r, touching) in now.into_iter().enumerate() {
            self.unbroken[r] = if touching {
                self.unbroken[r] + self.dt
            } else {
                0.0
            };
            if self.unbroken[r] > JAM_PERIODS * self.period {
                self.jammed[r] = true;
                self.jammed_time += self.dt;
            }
        }
    }

    /// The record, from the heads at the end of each period (`heads[k][r]`, the start first)
    /// and whether each robot touched a wall in each period (`walled[k][r]`, for the period
    /// ending at `heads[k]`).
    fn record(
        self,
        setup: &ArenaSetup,
        (heads, courses): (&[Vec<DVec2>], &[Vec<Option<DVec2>>]),
        walled: &[Vec<bool>],
    ) -> ArenaRecord {
        let n = setup.robots;
        // Per period and robot: the advance.
        let steps: Vec<Vec<DVec2>> = heads
            .windows(2)
            .map(|w| (0..n).map(|r| w[1][r] - w[0][r]).collect())
            .collect();
        let distance: f64 = steps.iter().flatten().map(|v| length(*v)).sum();
        let readings = Readings {
            steps: &steps,
            courses,
        };
        // `walled[j + 1]` is period j's.
        let turns = readings.turns(|j, r| walled[j + 1][r], |r| setup.free_advance_of(r));
        let ((turn, turned_over), (own_turn, own_over)) = (turns.all, turns.own);
        let autocorrelation = readings.autocorrelation();
        let polar_order = readings.polar_order();
        let wall_hits = hits(walled);
        let by_gait = setup.mix.map(|mix| {
            arena_mix::figures(&mix, &steps, &self.own_collisions, (&own_turn, &own_over))
        });
        let time = (steps.len() as f64 * self.period).max(self.dt) * n as f64;
        ArenaRecord {
            robots: n,
            area_fraction: setup.area_fraction(),
            distance,
            collisions: self.collisions,
            wall_hits,
            post_hits: None,
            posts: None,
            post_fraction: None,
            collisions_per_metre: self.collisions as f64 / distance.max(1e-12),
            mean_free_path: (self.collisions > 0).then(|| distance / self.collisions as f64),
            turn_per_metre: turn / turned_over.max(1e-12),
            autocorrelation,
            polar_order,
            jammed: self.jammed.iter().filter(|j| **j).count(),
            jammed_time: self.jammed_time / time,
            by_gait,
        }
    }
}

/// How many times a robot began touching, over `touched` (per period and robot, whether it
/// touched): each period in which it touched after one in which it did not.
fn hits(touched: &[Vec<bool>]) -> usize {
    touched
        .windows(2)
        .map(|w| {
            w[1].iter()
                .zip(&w[0])
                .filter(|(now, before)| **now && !**before)
                .count()
        })
        .sum()
}

mod heading;
#[cfg(test)]
mod tests;
