//! Long runs through a field of posts (heterogeneous terrain): where a trial starts, when it
//! ends, and what it records.
//!
//! The robot starts before the field, its head placed at random over one lattice cell (or, for
//! any other field, over the middle half of its width), with the start heading calibrated as
//! for one post.
//! It runs until one of these, its [`FieldOutcome`]:
//! - **crossed**: the head left the far side; the trial then runs [`EXIT_CYCLES`] more
//!   undulations so that the exit heading is read clear of the last posts;
//! - **trapped**: the head moved less than half a free advance over the last `trap_cycles`
//!   undulations;
//! - **escaped sideways**: the head went more than [`SIDE_MARGIN`] past a side of the field;
//! - **timed out**: the time cap came first (or the physics failed).
//!
//! The heading is read once per undulation, at the same phase of the gait, from the head's
//! displacement over that cycle, `p_k - p_{k-1}`: the undulation cancels, as it does in the
//! free run's calibration. It is relative to the free heading, unwrapped, so that it can wind
//! past ±180°. The distance travelled is the sum of those displacements' lengths.

use super::ensemble::MapGrid;
use super::measure::wrap;
use super::trial::{PATH_STRIDE, PlacementBox, Setup};
use crate::physics::{PhysicsConfig, SimError, Simulation, StartPose};
use crate::stats::random::{splitmix, unit};
use crate::world::PostLayout;
use crate::world::fields::RandomField;
use crate::world::vector::{distance, length};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Undulations run after the head leaves the far side, before the exit heading is read.
pub const EXIT_CYCLES: usize = 2;

/// How far past a side of the field (m) the head may go before the trial counts as escaped.
pub const SIDE_MARGIN: f64 = 0.1;

/// The start box of a random field spans this share of the field's width (its middle), so
/// that trials meet many different neighbourhoods of posts, not the same few.
const RANDOM_START_SHARE: f64 = 0.5;

/// How a field trial ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldOutcome {
    /// The head left the far side.
    Crossed,
    /// No net progress over the set number of undulations.
    Trapped,
    /// The head left through a side.
    EscapedSideways,
    /// The time cap came first.
    TimedOut,
    /// The physics failed; the reason.
    BlewUp(String),
}

impl FieldOutcome {
    /// A short name, as in CSV files.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Crossed => "crossed",
            Self::Trapped => "trapped",
            Self::EscapedSideways => "escaped_sideways",
            Self::TimedOut => "timed_out",
            Self::BlewUp(_) => "blew_up",
        }
    }
}

/// One undulation's reading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    /// Time at the cycle's end, s.
    pub t: f64,
    /// Distance travelled by then, m.
    pub s: f64,
    /// Heading over the cycle, relative to the free heading, unwrapped, rad (positive toward
    /// `+x`).
    pub heading: f64,
}

/// One head-post collision: the head touching one post without a break.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Collision {
    /// The post, as in the layout's posts.
    pub post: usize,
    /// Start of the contact, s.
    pub start: f64,
    /// End of the contact, s.
    pub end: f64,
    /// Distance travelled at its start, m.
    pub s: f64,
}

impl Collision {
    /// The contact's duration, s.
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// What one field trial recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldRecord {
    /// Index within the ensemble.
    pub index: u64,
    /// Head start `(x, z)`, m.
    pub start: DVec2,
    /// How it ended.
    pub outcome: FieldOutcome,
    /// The heading and distance, once per undulation.
    pub cycles: Vec<Cycle>,
    /// The head-post collisions, in time order.
    pub collisions: Vec<Collision>,
    /// Distance travelled inside the field (from the head's entry to its exit or the end), m.
    pub field_distance: f64,
    /// The heading of the last undulation, rad, if the robot crossed.
    pub exit_heading: Option<f64>,
    /// Speed through the field (its depth over the head's time from entry to exit) over the
    /// free speed, if the robot crossed.
    pub speed_ratio: Option<f64>,
    /// The head path, every [`PATH_STRIDE`] steps, `(x, z)` in m.
    pub path: Vec<[f32; 2]>,
    /// Simulated duration, s.
    pub duration: f64,
}

impl FieldRecord {
    /// Trial `index` from `start` before it has recorded anything, with `outcome`.
    pub fn empty(index: u64, start: DVec2, outcome: FieldOutcome) -> Self {
        Self {
            index,
            start,
            outcome,
            cycles: Vec::new(),
            collisions: Vec::new(),
            field_distance: 0.0,
            exit_heading: None,
            speed_ratio: None,
            path: Vec::new(),
            duration: 0.0,
        }
    }

    /// The distances between the end of one collision and the start of the next, m.
    pub fn free_paths(&self) -> Vec<f64> {
        let s_at = |t: f64| distance_at(&self.cycles, t);
        self.collisions
            .windows(2)
            .map(|w| (w[1].s - s_at(w[0].end)).max(0.0))
            .collect()
    }
}

/// The distance travelled at time `t`, interpolated between the cycles' readings.
fn distance_at(cycles: &[Cycle], t: f64) -> f64 {
    let (mut t0, mut s0) = (0.0, 0.0);
    for c in cycles {
        if c.t >= t {
            let w = if c.t > t0 { (t - t0) / (c.t - t0) } else { 1.0 };
            return s0 + w.clamp(0.0, 1.0) * (c.s - s0);
        }
        (t0, s0) = (c.t, c.s);
    }
    s0
}

/// A field's calibration, extents and start box, shared by all its trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldSetup {
    /// The calibrated free run (heading, advance) of the same physics.
    pub setup: Setup,
    /// Where heads start.
    pub start_box: PlacementBox,
    /// The posts' extent: smallest `x` and `z` of any post's surface, m.
    pub min: DVec2,
    /// Largest `x` and `z` of any post's surface, m.
    pub max: DVec2,
    /// Posts per square metre.
    pub density: f64,
    /// The area the posts cover, as a fraction.
    pub area_fraction: f64,
    /// Undulations without net progress that count as trapped.
    pub trap_cycles: usize,
}

impl FieldSetup {
    /// Calibrates the gait on `physics` (whose posts are the field) and sizes the start box.
    pub fn new(
        physics: PhysicsConfig,
        time_cap: f64,
        trap_cycles: usize,
    ) -> Result<Self, SimError> {
        if trap_cycles < 1 {
            return Err(SimError::Invalid("trap_cycles must be at least 1".into()));
        }
        let posts = physics.posts.posts();
        if posts.is_empty() {
            // An empty field: a 1 m square of nothing, so that a trial still has a far side.
            let mut setup = Setup::new(physics, time_cap)?;
            setup.row_front = 0.0;
            setup.row_back = 1.0;
            let start_box = PlacementBox {
                min: DVec2::new(-0.05 - setup.mean_offset, -0.01 - setup.advance),
                size: DVec2::new(0.1, setup.advance),
            };
            return Ok(Self {
                setup,
                start_box,
                min: DVec2::new(-0.5, 0.0),
                max: DVec2::new(0.5, 1.0),
                density: 0.0,
                area_fraction: 0.0,
                trap_cycles,
            });
        }
        let min = posts
            .iter()
            .map(|p| p.centre - p.radius)
            .fold(DVec2::INFINITY, DVec2::min);
        let max = posts
            .iter()
            .map(|p| p.centre + p.radius)
            .fold(DVec2::NEG_INFINITY, DVec2::max);
        let (density, area_fraction) = density_of(&physics.posts, &posts, min, max);
        let cell = match &physics.posts {
            PostLayout::Lattice(lattice) => lattice.pitch(),
            PostLayout::Rows(rows) => rows.pitch(),
            PostLayout::Row { gap, radius, .. } => gap + 2.0 * radius,
            _ => RANDOM_START_SHARE * (max.x - min.x),
        };
        let setup = Setup::new(physics, time_cap)?;
        let centre = (min.x + max.x) / 2.0;
        let front = setup.placement_box.min.y;
        let start_box = PlacementBox {
            min: DVec2::new(centre - setup.mean_offset - cell / 2.0, front),
            size: DVec2::new(cell, setup.placement_box.size.y),
        };
        Ok(Self {
            setup,
            start_box,
            min,
            max,
            density,
            area_fraction,
            trap_cycles,
        })
    }

    /// The head start of trial `index`, uniformly at random in the start box from `seed`.
    pub fn place(&self, seed: u64, index: u64) -> DVec2 {
        let h = splitmix(seed ^ splitmix(index));
        self.start_box.min + self.start_box.size * DVec2::new(unit(h), unit(splitmix(h)))
    }

    /// A probability map's grid over the field and its start box, 20 cm around them: 5 mm
    /// pixels, coarser for a large field (at most about a million pixels).
    pub fn map_grid(&self) -> MapGrid {
        let min = self.min.min(self.start_box.min) - 0.2;
        let max = self.max + self.setup.advance + 0.2;
        let span = max - min;
        let pixel = 0.005f64.max((span.x * span.y / 1e6).sqrt());
        MapGrid {
            min,
            pixel,
            nx: (span.x / pixel).ceil() as usize,
            nz: (span.y / pixel).ceil() as usize,
        }
    }

    /// The free head speed, m/s.
    pub fn free_speed(&self) -> f64 {
        self.setup.advance / self.setup.physics.gait.period()
    }

    /// Runs trial `index` from `start` to its end.
    pub fn run(&self, index: u64, start: DVec2) -> FieldRecord {
        self.start(index, start).finish()
    }

    /// Starts trial `index` from `start`; step it with [`FieldRun::advance`].
    pub fn start(&self, index: u64, start: DVec2) -> FieldRun {
        let record = FieldRecord::empty(index, start, FieldOutcome::TimedOut);
        let pose = StartPose {
            head: start,
            heading: self.setup.heading,
        };
        let (sim, outcome) = match Simulation::new(self.setup.physics.clone(), pose) {
            Ok(sim) => (Some(sim), None),
            Err(e) => (None, Some(FieldOutcome::BlewUp(e.to_string()))),
        };
        FieldRun {
            field: self.clone(),
            corners: vec![sim.as_ref().map_or(start, Simulation::head)],
            heading: 0.0,
            s: 0.0,
            open: None,
            entered: None,
            exited: None,
            record,
            outcome,
            sim,
        }
    }
}

/// A field trial in progress, advanced a few steps at a time so that a UI can draw between
/// them. [`FieldSetup::run`] is `start` then [`FieldRun::finish`].
pub struct FieldRun {
    field: FieldSetup,
    sim: Option<Simulation>,
    record: FieldRecord,
    /// The head at the end of each undulation so far (the start first).
    corners: Vec<DVec2>,
    heading: f64,
    s: f64,
    /// The head's contact now, if any.
    open: Option<Collision>,
    /// `(t, s)` as the head entered the field.
    entered: Option<(f64, f64)>,
    /// `t` as the head left its far side, and the undulations by then.
    exited: Option<(f64, usize)>,
    /// How it ended, once it has.
    outcome: Option<FieldOutcome>,
}

impl FieldRun {
    /// The simulation, for drawing (none if it could not be built).
    pub fn sim(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    /// What it has recorded so far (the outcome is set at the end).
    pub fn record(&self) -> &FieldRecord {
        &self.record
    }

    /// Whether the trial has ended.
    pub fn done(&self) -> bool {
        self.outcome.is_some()
    }

    /// Takes up to `steps` steps; returns whether the trial has ended.
    pub fn advance(&mut self, steps: usize) -> bool {
        for _ in 0..steps {
            if self.outcome.is_some() {
                break;
            }
            self.outcome = self.step();
        }
        self.outcome.is_some()
    }

    /// Runs the trial to its end and returns its record.
    pub fn finish(mut self) -> FieldRecord {
        while !self.advance(1 << 16) {}
        let outcome = self.outcome.take().unwrap_or(FieldOutcome::TimedOut);
        let record = &mut self.record;
        record.collisions.extend(self.open.take());
        let setup = &self.field;
        let s_end = distance_at(&record.cycles, record.duration);
        if let Some((t_in, s_in)) = self.entered {
            let s_out = self
                .exited
                .map_or(s_end, |(t_out, _)| distance_at(&record.cycles, t_out));
            record.field_distance = (s_out - s_in).max(0.0);
            if let (FieldOutcome::Crossed, Some((t_out, _))) = (&outcome, self.exited) {
                let dt = setup.setup.physics.integrator.dt;
                let speed = (setup.max.y - setup.min.y) / (t_out - t_in).max(dt);
                record.speed_ratio = Some(speed / setup.free_speed());
            }
        }
        if outcome == FieldOutcome::Crossed {
            record.exit_heading = record.cycles.last().map(|c| c.heading);
        }
        record.outcome = outcome;
        self.record
    }

    /// One step; the outcome if the trial ends with it.
    fn step(&mut self) -> Option<FieldOutcome> {
        let Some(sim) = &mut self.sim else {
            return Some(FieldOutcome::BlewUp("no simulation".into()));
        };
        let field = &self.field;
        let setup = &field.setup;
        let period = setup.physics.gait.period();
        let dt = setup.physics.integrator.dt;
        let record = &mut self.record;
        if let Err(e) = sim.step() {
            return Some(FieldOutcome::BlewUp(e.to_string()));
        }
        let (t, head) = (sim.time(), sim.head());
        record.duration = t;
        if sim.steps().is_multiple_of(PATH_STRIDE as u64) {
            record.path.push([head.x as f32, head.y as f32]);
        }
        // The head's contact with the largest force, if any.
        let touching = sim
            .contacts()
            .iter()
            .filter(|c| c.segment == 0)
            .max_by(|a, b| length(a.force).total_cmp(&length(b.force)))
            .map(|c| c.post);
        let last = self.corners[self.corners.len() - 1];
        match (self.open, touching) {
            (Some(c), Some(p)) if c.post == p => self.open = Some(Collision { end: t, ..c }),
            (_, now) => {
                record.collisions.extend(self.open.take());
                self.open = now.map(|post| Collision {
                    post,
                    start: t - dt,
                    end: t,
                    s: self.s + distance(head, last),
                });
            }
        }
        if self.entered.is_none() && head.y >= field.min.y {
            self.entered = Some((t, self.s));
        }
        if self.exited.is_none() && head.y > field.max.y {
            self.exited = Some((t, self.corners.len()));
        }
        if t >= (self.corners.len() as f64) * period - 1e-9 {
            let step = head - last;
            let direction = libm::atan2(step.x, step.y) - setup.free_heading;
            self.heading = if record.cycles.is_empty() {
                wrap(direction)
            } else {
                self.heading + wrap(direction - self.heading)
            };
            self.s += length(step);
            record.cycles.push(Cycle {
                t,
                s: self.s,
                heading: self.heading,
            });
            self.corners.push(head);
            let k = self.corners.len() - 1;
            if let Some((_, at)) = self.exited
                && k >= at + EXIT_CYCLES
            {
                return Some(FieldOutcome::Crossed);
            }
            if k >= field.trap_cycles
                && distance(head, self.corners[k - field.trap_cycles]) < 0.5 * setup.advance
            {
                return Some(FieldOutcome::Trapped);
            }
        }
        if self.exited.is_none()
            && (head.x < field.min.x - SIDE_MARGIN || head.x > field.max.x + SIDE_MARGIN)
        {
            return Some(FieldOutcome::EscapedSideways);
        }
        if t >= setup.time_cap {
            return Some(FieldOutcome::TimedOut);
        }
        None
    }
}

/// The field's number density (per m^2) and area fraction: a lattice's from its cell, a
/// random field's from its region, anything else's from the box around its posts.
fn density_of(
    layout: &PostLayout,
    posts: &[crate::world::Post],
    min: DVec2,
    max: DVec2,
) -> (f64, f64) {
    let area: f64 = posts
        .iter()
        .map(|p| std::f64::consts::PI * p.radius * p.radius)
        .sum();
    match layout {
        PostLayout::Lattice(l) => (1.0 / l.cell_area(), l.area_fraction()),
        PostLayout::Random(RandomField { width, depth, .. }) => {
            let region = width * depth;
            (posts.len() as f64 / region, area / region)
        }
        _ => {
            let region = ((max.x - min.x) * (max.y - min.y)).max(f64::MIN_POSITIVE);
            (posts.len() as f64 / region, area / region)
        }
    }
}
