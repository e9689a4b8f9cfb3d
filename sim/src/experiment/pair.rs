//! Two robots meeting at a crossing angle `beta` (`docs/many-robots.md`): each trial starts
//! both robots at rest, one travelling along `+z` and the other along `+z` turned by `beta`,
//! their heads spread over one advance of the gait along their paths and over the free
//! path's lateral swing across them, as a single post's trials are, and each at one of
//! [`PHASES`] gait phases, so that they meet at every phase of each other's gait; the paths
//! cross at the origin. A trial runs until both robots would, running free,
//! have gone [`PAST`] beyond the crossing, and measures each robot's scattering angle from its
//! head's advance over the last gait period, who touched whom first with what, and how long.
//!
//! Robot 1 may have a gait of its own ([`PairSetup::with_other_gait`], calibrated as robot
//! 0's is), and a body of its own ([`PairSetup::with_other_robot`]). Then the two may also share one path, `beta = 0`: robot 1 starts behind robot 0's
//! tail and, being faster, overtakes it; the trial runs until robot 1's tail would, running
//! free, be [`PAST`] beyond robot 0's head (robot 1's head a body length and [`PAST`] beyond
//! it).

use super::ensemble::MapGrid;
use super::free_cache::FreeCache;
use crate::body::{Gait, Robot};
use crate::physics::{Crowd, Member, PhysicsConfig, SimError, StartPose};
use crate::stats::random::{splitmix, unit};
use crate::world::PostLayout;
use crate::world::vector::length;
use calibrate::calibrate;
pub use calibrate::{PHASES, PhaseStart};
use contacts::Contacts;
pub use contacts::FirstTouch;
use free::{FreeRuns, Kept};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// How far before the crossing each head starts, at the least, m.
pub const BEFORE: f64 = 0.5;
/// The least crossing angle, rad (10 degrees): below it both robots' starts overlap.
pub const LEAST_BETA: f64 = std::f64::consts::PI / 18.0;
/// How far beyond the crossing a free robot would be when a trial ends, m.
pub const PAST: f64 = 0.6;
/// How far behind robot 0's tail robot 1's head starts when it overtakes, at the least, m.
pub const BEHIND: f64 = 0.15;
/// How much faster than robot 0 robot 1 must be to overtake it.
pub const LEAST_OVERTAKING: f64 = 1.2;
/// The longest a pair trial may run, s.
pub const LONGEST: f64 = 600.0;

/// The free run's figures a pair's trials are placed by.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairSetup {
    /// The physics both robots run (no posts).
    pub physics: PhysicsConfig,
    /// The crossing angle, rad: robot 1 travels along `+z` turned by it toward `+x`.
    pub beta: f64,
    /// The gait phases a robot may start at, each with its calibrated start.
    pub phases: Vec<PhaseStart>,
    /// The free head's advance per gait period, m.
    pub advance: f64,
    /// The free head path's peak-to-peak lateral swing, m.
    pub lateral: f64,
    /// How long each trial runs, s.
    pub duration: f64,
    /// Robot 1's own gait (and body), calibrated, if it has one; else it runs robot 0's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other: Option<Box<OtherRobot>>,
    /// The robots' free runs, kept for the trials to read (`pair/free.rs`).
    #[serde(skip, default = "kept_runs")]
    kept: Kept,
}

/// Robot 1's own gait, its own body if it has one, and its figures as robot 0's are (on the
/// same ground).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OtherRobot {
    /// Its gait.
    pub gait: Gait,
    /// Its body, or `None` for robot 0's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<Robot>,
    /// The gait phases it may start at, each with its calibrated start.
    pub phases: Vec<PhaseStart>,
    /// Its free head's advance per gait period, m.
    pub advance: f64,
    /// Its free head path's peak-to-peak lateral swing, m.
    pub lateral: f64,
}

/// One pair trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairRecord {
    /// The trial's index.
    pub index: u64,
    /// Each robot's head start, m.
    pub starts: [DVec2; 2],
    /// Each robot's scattering angle, rad: its head's advance over the last gait period
    /// against its path before, positive in the headings' sense (turning from `+z` toward
    /// `+x`, clockwise in the `(x, z)` plane drawn with `x` to the right and `z` up).
    pub theta: [f64; 2],
    /// What touched first.
    pub first: FirstTouch,
    /// How long any part of one touched any part of the other, s.
    pub contact: f64,
    /// Per robot: the longest unbroken contact of its head segment with the other robot, s
    /// (`tau_max` against the other robot).
    pub tau_max: [f64; 2],
    /// Whether they were still touching in the last gait period (then theta is not a
    /// scattering angle yet).
    pub still_touching: bool,
    /// Each robot's theta signed away from the side of its path the other robot started on,
    /// rad: positive where it turned away from the other (repulsive), negative toward it.
    pub away: [f64; 2],
    /// The pixels of the set-up's [`PairSetup::grid`] either robot's head crossed (not
    /// written out).
    #[serde(skip)]
    pub pixels: Vec<u32>,
}

/// The grid of a pair ensemble's map of head paths about a crossing: 1 cm pixels over 2.4 m
/// about it. Every pair's grid ([`PairSetup::grid`]) has its 240 x 240 pixels.
pub fn map_grid() -> MapGrid {
    MapGrid {
        min: DVec2::splat(-1.2),
        pixel: 0.01,
        nx: 240,
        nz: 240,
    }
}

impl PairSetup {
    /// The set-up of robots of `physics` (its posts left out) meeting at `beta` (rad).
    pub fn new(physics: PhysicsConfig, beta: f64) -> Result<Self, SimError> {
        Self::with_other(physics, beta, None)
    }

    /// The set-up of a robot of `physics` (its posts left out) meeting one of the same body
    /// running `gait` (robot 1) at `beta` (rad); at `beta = 0` robot 1 overtakes robot 0,
    /// and must be [`LEAST_OVERTAKING`] times as fast.
    pub fn with_other_gait(
        physics: PhysicsConfig,
        beta: f64,
        gait: Gait,
    ) -> Result<Self, SimError> {
        Self::with_other(physics, beta, Some((gait, None)))
    }

    /// The set-up of a robot of `physics` meeting one of the body `robot` running `gait`
    /// (robot 1) at `beta` (rad), as [`Self::with_other_gait`].
    pub fn with_other_robot(
        physics: PhysicsConfig,
        beta: f64,
        (gait, robot): (Gait, Robot),
    ) -> Result<Self, SimError> {
        Self::with_other(physics, beta, Some((gait, Some(robot))))
    }

    /// The set-ups at each of `betas` (rad), calibrated once (robot 1 of `other`'s gait and
    /// body if given): what `scatter pair` and the Python package run.
    pub fn at_angles(
        physics: &PhysicsConfig,
        betas: &[f64],
        other: Option<(Gait, Option<Robot>)>,
    ) -> Result<Vec<Self>, SimError> {
        let mut setups: Vec<Self> = Vec::with_capacity(betas.len());
        for &beta in betas {
            let setup = match setups.first() {
                Some(first) => first.turned(beta),
                None => Self::with_other(physics.clone(), beta, other),
            }
            .map_err(|e| {
                SimError::Invalid(format!("at beta {} degrees: {e}", beta.to_degrees()))
            })?;
            setups.push(setup);
        }
        Ok(setups)
    }

    /// The set-up of a robot of `physics` (its posts left out) meeting robot 1 of `other`'s
    /// gait and body, if given (else robot 0's), at `beta` (rad), as
    /// [`Self::with_other_gait`] and [`Self::with_other_robot`].
    pub fn with_other(
        physics: PhysicsConfig,
        beta: f64,
        other: Option<(Gait, Option<Robot>)>,
    ) -> Result<Self, SimError> {
        check_beta(beta, other.is_some())?;
        let mut physics = physics;
        physics.posts = PostLayout::None;
        let (phases, advance, lateral) = calibrate(&physics, &|_| Ok(()))?;
        let zero = Self {
            physics,
            beta,
            phases,
            advance,
            lateral,
            duration: 0.0,
            other: None,
            kept: kept_runs(),
        };
        zero.with_robot_one(beta, other)
    }

    /// The same robot 0, its calibration kept, meeting robot 1 of `one`'s gait, and body if
    /// given (or robot 0's own gait and body, with `None`), at `beta` (rad): only robot 1 is
    /// calibrated. Overtaking (`beta = 0`) robot 1 must be [`LEAST_OVERTAKING`] times as
    /// fast, which its first free run says before the others are run.
    pub fn with_robot_one(
        &self,
        beta: f64,
        one: Option<(Gait, Option<Robot>)>,
    ) -> Result<Self, SimError> {
        check_beta(beta, one.is_some())?;
        let same = self.other.as_ref().map(|o| (o.gait, o.robot)) == one;
        let other = match one {
            _ if same => self.other.clone(),
            None => None,
            Some((gait, robot)) => {
                let own = PhysicsConfig {
                    gait,
                    robot: robot.unwrap_or(self.physics.robot),
                    ..self.physics.clone()
                };
                let what = if robot.is_some() {
                    "gait and body"
                } else {
                    "gait"
                };
                let robot_one = |e: SimError| SimError::Invalid(format!("robot 1's {what}: {e}"));
                own.validate().map_err(robot_one)?;
                let speed = self.advance / self.physics.gait.period();
                let fast_enough = |advance: f64| {
                    let theirs = advance / gait.period();
                    if beta != 0.0 || theirs >= LEAST_OVERTAKING * speed {
                        return Ok(());
                    }
                    Err(SimError::Invalid(format!(
                        "to overtake, robot 1 must be at least {LEAST_OVERTAKING} times as fast \
                         as robot 0; it runs {theirs:.3} m/s against {speed:.3} m/s"
                    )))
                };
                let (phases, advance, lateral) = calibrate(&own, &fast_enough).map_err(|e| {
                    // The speed says what is wrong itself; anything else is robot 1's gait's.
                    if e.to_string().starts_with("to overtake") {
                        e
                    } else {
                        robot_one(e)
                    }
                })?;
                Some(Box::new(OtherRobot {
                    gait,
                    robot,
                    phases,
                    advance,
                    lateral,
                }))
            }
        };
        let mut setup = Self {
            beta,
            other,
            duration: 0.0,
            kept: if same {
                self.kept.shared()
            } else {
                kept_runs()
            },
            ..self.clone()
        };
        setup.duration = setup.trial_length()?;
        Ok(setup)
    }

    /// How long a trial runs, s: from the farthest start until both robots, running free,
    /// would be [`PAST`] beyond the crossing (robot 1's tail beyond robot 0's head when it
    /// overtakes), and a period more to measure theta over; at most [`LONGEST`].
    fn trial_length(&self) -> Result<f64, SimError> {
        let duration = self.free_length()?;
        if duration > LONGEST {
            return Err(SimError::Invalid(format!(
                "a trial would run {duration:.0} s (at most {LONGEST:.0} s): robot 1 is too slow"
            )));
        }
        Ok(duration)
    }

    /// [`Self::trial_length`] without its bound.
    fn free_length(&self) -> Result<f64, SimError> {
        let period = |r| self.gait(r).period();
        let measure = period(0).max(period(1));
        if self.beta != 0.0 {
            let run = |r| {
                let advance = self.advance(r);
                (BEFORE + advance + PAST) / advance * period(r)
            };
            return Ok(run(0).max(run(1)) + measure);
        }
        let speed = |r| self.advance(r) / period(r);
        if speed(1) < LEAST_OVERTAKING * speed(0) {
            return Err(SimError::Invalid(format!(
                "to overtake, robot 1 must be at least {LEAST_OVERTAKING} times as fast as robot \
                 0; it runs {:.3} m/s against {:.3} m/s",
                speed(1),
                speed(0)
            )));
        }
        let length = |r| self.body(r).body_length();
        let gap = self.advance(0) + length(0) + BEHIND + self.advance(1) + length(1) + PAST;
        Ok(gap / (speed(1) - speed(0)) + measure)
    }

    /// The grid of the ensemble's map: [`map_grid`] about a crossing; when robot 1 overtakes,
    /// its 240 x 240 pixels stretched over the whole overtaking, from robot 1's farthest
    /// start to where the farther robot would be at the end running free, across the path as
    /// far.
    pub fn grid(&self) -> MapGrid {
        let crossing = map_grid();
        if self.beta != 0.0 {
            return crossing;
        }
        let length = self.physics.robot.body_length();
        let behind = self.advance(0) + length + BEHIND;
        let from = -behind - self.advance(1) - 0.2;
        let travel = |r| self.advance(r) / self.gait(r).period() * self.duration;
        let to = travel(0).max(travel(1) - behind) + 0.2;
        let pixel = (to - from) / crossing.nz as f64;
        MapGrid {
            min: DVec2::new(-pixel * crossing.nx as f64 / 2.0, from),
            pixel,
            ..crossing
        }
    }

    /// Robot `r`'s gait.
    pub fn gait(&self, r: usize) -> Gait {
        match (&self.other, r) {
            (Some(other), 1) => other.gait,
            _ => self.physics.gait,
        }
    }

    /// Robot `r`'s body.
    pub fn body(&self, r: usize) -> Robot {
        match (&self.other, r) {
            (Some(other), 1) => other.robot.unwrap_or(self.physics.robot),
            _ => self.physics.robot,
        }
    }

    /// Robot `r`'s free head's advance per gait period, m.
    pub fn advance(&self, r: usize) -> f64 {
        match (&self.other, r) {
            (Some(other), 1) => other.advance,
            _ => self.advance,
        }
    }

    /// Robot `r`'s calibrated starts and free lateral swing (m).
    fn calibrated(&self, r: usize) -> (&[PhaseStart], f64) {
        match (&self.other, r) {
            (Some(other), 1) => (&other.phases, other.lateral),
            _ => (&self.phases, self.lateral),
        }
    }

    /// Robot `r` (0 or 1) of trial `index`, by `seed`: its start, gait phase, gait and body.
    pub fn start(&self, seed: u64, index: u64, r: u64) -> Member {
        let v = unit(splitmix(Self::draw(seed, index, r)));
        let start = &self.calibrated(r as usize).0[self.phase_index(seed, index, r)];
        // Along its own path, +z turned by its angle: across by the swing, back by an advance
        // (and when overtaking, robot 0 from the crossing and robot 1 behind robot 0's tail).
        let across = self.lane(seed, index, r) - start.offset;
        let back = v * self.advance(r as usize);
        let along = match (self.beta == 0.0, r) {
            (false, _) => -BEFORE - back,
            (true, 0) => -back,
            (true, _) => -self.advance(0) - self.physics.robot.body_length() - BEHIND - back,
        };
        let turn = self.turn(r as usize);
        Member {
            start: StartPose {
                head: rotate(DVec2::new(across, along), turn),
                heading: start.heading + turn,
            },
            phase: start.phase,
            gait: self.other.as_ref().filter(|_| r == 1).map(|o| o.gait),
            robot: self.other.as_ref().filter(|_| r == 1).and_then(|o| o.robot),
        }
    }

    /// Robot `r`'s path's offset across itself in trial `index` by `seed`, m: where its head
    /// would swing about, running free (its start less the start's phase's offset).
    fn lane(&self, seed: u64, index: u64, r: u64) -> f64 {
        (unit(Self::draw(seed, index, r)) - 0.5) * self.calibrated(r as usize).1
    }

    /// Which of [`PHASES`] gait phases robot `r` of trial `index` by `seed` starts at.
    fn phase_index(&self, seed: u64, index: u64, r: u64) -> usize {
        (splitmix(splitmix(Self::draw(seed, index, r))) % PHASES as u64) as usize
    }

    /// The random number robot `r`'s start in trial `index` by `seed` is drawn from.
    fn draw(seed: u64, index: u64, r: u64) -> u64 {
        splitmix(seed ^ splitmix(index.wrapping_mul(2).wrapping_add(r)))
    }

    /// The same set-up at another crossing angle (rad), without calibrating again: the
    /// starts at each phase do not depend on it.
    pub fn turned(&self, beta: f64) -> Result<Self, SimError> {
        check_beta(beta, self.other.is_some())?;
        let mut setup = Self {
            beta,
            kept: self.kept.shared(),
            ..self.clone()
        };
        setup.duration = setup.trial_length()?;
        Ok(setup)
    }

    /// The two robots of trial `index` by `seed`, at their starts, ready to step.
    pub fn crowd(&self, seed: u64, index: u64) -> Result<Crowd, SimError> {
        let members = [self.start(seed, index, 0), self.start(seed, index, 1)];
        Crowd::new(self.physics.clone(), &members)
    }

    /// The kept free runs of trial `index` by `seed`'s two robots (a trial of `steps`), if
    /// both can be kept.
    fn free_runs(&self, seed: u64, index: u64, steps: usize) -> Option<FreeRuns> {
        let run = |r: u64| {
            let k = self.phase_index(seed, index, r);
            let slot = if self.other.is_some() && r == 1 {
                PHASES + k
            } else {
                k
            };
            let physics = self.start(seed, index, r).own(&self.physics);
            let heading = self.calibrated(r as usize).0[k].heading;
            self.kept.get(slot, || {
                FreeCache::build(&physics, heading, self.kept_seconds())
            })
        };
        Some(FreeRuns::new([run(0)?, run(1)?], steps))
    }

    /// How long each kept run is, s: a crossing trial's length and two gait periods more
    /// (the run-out reads from a sample up to two periods in). The same at every angle, so
    /// that a trial reads the same whichever set-up of the same robots runs it.
    fn kept_seconds(&self) -> f64 {
        let period = |r| self.gait(r).period();
        let run = |r| (BEFORE + self.advance(r) + PAST) / self.advance(r) * period(r);
        run(0).max(run(1)) + 3.0 * period(0).max(period(1))
    }

    /// Runs trial `index` by `seed`, reading the stretches where the robots are out of each
    /// other's reach from their kept free runs (`pair/free.rs`).
    pub fn run(&self, seed: u64, index: u64) -> Result<PairRecord, SimError> {
        self.run_reading(seed, index, true)
    }

    /// Runs trial `index` by `seed` as [`Self::run`] does, but steps every step, reading
    /// nothing from the free runs: what the reading is measured against.
    pub fn run_stepped(&self, seed: u64, index: u64) -> Result<PairRecord, SimError> {
        self.run_reading(seed, index, false)
    }

    fn run_reading(&self, seed: u64, index: u64, read: bool) -> Result<PairRecord, SimError> {
        let members = [self.start(seed, index, 0), self.start(seed, index, 1)];
        let starts = members.map(|m| m.start);
        let mut crowd = self.crowd(seed, index)?;
        let dt = self.physics.integrator.dt;
        let period_steps = [0, 1].map(|r| (self.gait(r).period() / dt).round().max(1.0) as usize);
        let steps = (self.duration / dt).ceil() as usize;
        let last_period = period_steps[0].max(period_steps[1]);
        let mut heads: [Vec<DVec2>; 2] = [Vec::with_capacity(steps), Vec::with_capacity(steps)];
        let mut watch = Contacts::default();
        let mut free = read.then(|| self.free_runs(seed, index, steps)).flatten();
        let mut step = match &mut free {
            Some(free) => free.approach(&mut crowd, &mut heads)?,
            None => 0,
        };
        while step < steps {
            crowd.step()?;
            for (r, path) in heads.iter_mut().enumerate() {
                path.push(crowd.head(r));
            }
            watch.see(&crowd, dt, step + last_period >= steps);
            step += 1;
            if free.as_mut().is_some_and(|f| f.run_out(&crowd, &mut heads)) {
                break;
            }
        }
        let theta = [0, 1].map(|r| self.theta(r, &heads[r], period_steps[r]));
        let away = [0, 1].map(|r| {
            let path = rotate(DVec2::Y, self.turn(r));
            let other = starts[1 - r].head - starts[r].head;
            let side = if self.beta == 0.0 {
                // One path: the side of the other's lane, not of its start, which its gait
                // phase moves as much.
                let own = self.lane(seed, index, r as u64);
                (self.lane(seed, index, 1 - r as u64) - own).signum()
            } else {
                (path.y * other.x - path.x * other.y).signum()
            };
            -theta[r] * side
        });
        Ok(PairRecord {
            index,
            starts: starts.map(|s| s.head),
            theta,
            first: watch.first.unwrap_or(FirstTouch::None),
            contact: watch.contact,
            tau_max: watch.tau_max,
            still_touching: watch.late,
            away,
            pixels: crossed(self.grid(), &heads),
        })
    }
}

impl PairSetup {
    /// Robot `r`'s scattering angle from its head's path `path` (a sample a step): its
    /// advance over the last `period_steps` against its path before.
    fn theta(&self, r: usize, path: &[DVec2], period_steps: usize) -> f64 {
        let last = path[path.len() - 1] - path[path.len().saturating_sub(period_steps + 1)];
        signed_angle(rotate(DVec2::Y, self.turn(r)), last)
    }

    /// How far robot `r`'s path is turned from `+z`, rad.
    fn turn(&self, r: usize) -> f64 {
        if r == 0 { 0.0 } else { self.beta }
    }
}

/// Refuses a crossing angle out of range (`beta = 0`, one robot overtaking the other, needs
/// two gaits: `overtaking`).
fn check_beta(beta: f64, overtaking: bool) -> Result<(), SimError> {
    if overtaking && beta == 0.0 {
        return Ok(());
    }
    if !beta.is_finite() || !(LEAST_BETA..=std::f64::consts::PI).contains(&beta.abs()) {
        return Err(SimError::Invalid(
            "the crossing angle beta must be 10 to 180 degrees either way, or 0 for one robot \
             overtaking another, of a faster gait or body of its own (robots of one gait and \
             body side by side start over each other and never overtake)"
                .into(),
        ));
    }
    Ok(())
}

/// The pixels of `grid` that either of the head paths `heads` crossed, each once.
fn crossed(grid: MapGrid, heads: &[Vec<DVec2>; 2]) -> Vec<u32> {
    let mut pixels: Vec<u32> = heads
        .iter()
        .flat_map(|path| {
            let points: Vec<[f32; 2]> = path.iter().map(|p| [p.x as f32, p.y as f32]).collect();
            grid.pixels_crossed(&points)
        })
        .collect();
    pixels.sort_unstable();
    pixels.dedup();
    pixels
}

/// An empty store of kept free runs: one slot per gait phase of each robot.
fn kept_runs() -> Kept {
    Kept::new(2 * PHASES)
}

/// `v` turned by `angle` toward `+x` from `+z` (the headings' sense).
fn rotate(v: DVec2, angle: f64) -> DVec2 {
    let (s, c) = (libm::sin(angle), libm::cos(angle));
    DVec2::new(v.x * c + v.y * s, -v.x * s + v.y * c)
}

/// The angle from `from` to `to`, rad, positive in the headings' sense.
fn signed_angle(from: DVec2, to: DVec2) -> f64 {
    if length(to) < 1e-12 {
        return 0.0;
    }
    let cross = from.y * to.x - from.x * to.y;
    libm::atan2(cross, from.dot(to))
}

mod calibrate;
mod contacts;
mod free;
#[cfg(test)]
mod tests;
