//! Robots of a second kind in a crowd ([`Mix`]): a second gait, and a body of their own if
//! they have one; the last robots placed are of it. It may change the amplitude, the
//! frequency, the waves on the body and the body itself (its segments, their sizes), and with
//! them the robot's speed and reach. Every robot's heading is read once each of the crowd's
//! gait periods, as its course over its own last period (`Lagged`): a whole undulation of
//! its own gait, whatever the gait.
//!
//! Each run measures each kind's robots apart as well ([`GaitFigures`]).

use super::free_run;
use crate::body::{Gait, Robot};
use crate::physics::{Crowd, PhysicsConfig, SimError, StartPose};
use crate::world::PostLayout;
use crate::world::vector::length;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// A second kind of robot in a crowd, and how many robots are of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mix {
    /// Its gait (its phase is each robot's own, drawn at its start).
    pub gait: Gait,
    /// Its body, or `None` for the crowd's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<Robot>,
    /// How many robots are of it: the last ones placed.
    pub robots: usize,
    /// A free robot's advance per gait period, m.
    pub free_advance: f64,
}

/// One kind's robots' figures in a run of a crowd of two kinds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitFigures {
    /// Its robots.
    pub robots: usize,
    /// Their heads' total advance, m.
    pub distance: f64,
    /// Their collisions with other robots (of either kind) per robot per metre, 1/m.
    pub collisions_per_metre: f64,
    /// Their heading's squared turn per metre, rad^2/m, measured as the crowd's is.
    pub turn_per_metre: f64,
}

impl Mix {
    /// `share` (0 to 1) of `robots` robots of `physics` running `gait` instead of its own,
    /// on `robot`'s body if given (rounded to the nearest whole robot), checked: the gait and
    /// body must be valid, and the gait at least as fast as the crowd's.
    pub fn new(
        physics: &PhysicsConfig,
        robots: usize,
        (gait, robot): (Gait, Option<Robot>),
        share: f64,
    ) -> Result<Self, SimError> {
        if !(share.is_finite() && (0.0..=1.0).contains(&share)) {
            return Err(SimError::Invalid(format!(
                "the share of robots of the second kind must be 0 to 1, got {share}"
            )));
        }
        // A course is read within each of the crowd's periods, over the robot's own.
        if gait.period() > physics.gait.period() * (1.0 + 1e-9) {
            return Err(SimError::Invalid(format!(
                "the second kind's gait must be at least as fast as the crowd's ({} Hz), got {} \
                 Hz: run the slower gait as the crowd's, so that each robot's heading is read \
                 over its own period within each of the crowd's",
                physics.gait.frequency, gait.frequency
            )));
        }
        let other = PhysicsConfig {
            gait,
            robot: robot.unwrap_or(physics.robot),
            ..physics.clone()
        };
        other
            .validate()
            .map_err(|e| SimError::Invalid(format!("the second kind of robot: {e}")))?;
        Ok(Self {
            gait,
            robot,
            robots: (share * robots as f64).round() as usize,
            free_advance: free_advance(&other)?,
        })
    }

    /// Whether robot `r` of a crowd of `robots` is of this kind.
    pub fn runs(&self, r: usize, robots: usize) -> bool {
        r + self.robots >= robots
    }
}

/// Each kind's figures in a run of the crowd of `mix` (the crowd's kind first), from each
/// robot's advances per period (`steps[k][r]`), its collisions with other robots, and its
/// squared turn and the distance it was turned over.
pub(crate) fn figures(
    mix: &Mix,
    steps: &[Vec<DVec2>],
    collisions: &[usize],
    (turn, over): (&[f64], &[f64]),
) -> [GaitFigures; 2] {
    let n = collisions.len();
    [false, true].map(|second| {
        let ours: Vec<usize> = (0..n).filter(|&r| mix.runs(r, n) == second).collect();
        let distance: f64 = ours
            .iter()
            .map(|&r| steps.iter().map(|s| length(s[r])).sum::<f64>())
            .sum();
        let hits: usize = ours.iter().map(|&r| collisions[r]).sum();
        let sum = |of: &[f64]| ours.iter().map(|&r| of[r]).sum::<f64>();
        GaitFigures {
            robots: ours.len(),
            distance,
            collisions_per_metre: hits as f64 / distance.max(1e-12),
            turn_per_metre: sum(turn) / sum(over).max(1e-12),
        }
    })
}

/// The heads of a crowd's robots over their own last gait period, for those whose period is
/// not the crowd's, so that each robot's course is read over a whole period of its own gait.
pub(crate) struct Lagged {
    /// Per robot of another period: its period in steps, and its heads over the last one
    /// (the oldest first).
    own: Vec<Option<(usize, VecDeque<DVec2>)>>,
}

impl Lagged {
    /// The robots of gait periods `own_steps` (in steps, per robot) in a crowd of
    /// `crowd_steps` a period, their heads at the start `starts`.
    pub(crate) fn new(
        own_steps: impl Iterator<Item = usize>,
        crowd_steps: usize,
        starts: &[DVec2],
    ) -> Self {
        let own = own_steps
            .zip(starts)
            .map(|(steps, &start)| (steps != crowd_steps).then(|| (steps, VecDeque::from([start]))))
            .collect();
        Self { own }
    }

    /// Keeps the heads of the robots of another period after a step of `crowd`.
    pub(crate) fn see(&mut self, crowd: &Crowd) {
        for (r, own) in self.own.iter_mut().enumerate() {
            if let Some((steps, heads)) = own {
                heads.push_back(crowd.unwrapped_head(r));
                if heads.len() > *steps + 1 {
                    heads.pop_front();
                }
            }
        }
    }

    /// Robot `r`'s course with its head at `now`: its advance since the last reading, at
    /// `last`, for a robot of the crowd's period; over its own last period for another, or
    /// `None` before it has run one.
    pub(crate) fn course(&self, r: usize, now: DVec2, last: DVec2) -> Option<DVec2> {
        match &self.own[r] {
            None => Some(now - last),
            Some((steps, heads)) => (heads.len() == steps + 1).then(|| now - heads[0]),
        }
    }
}

/// A free robot's advance per gait period for `physics`, m (its posts left out).
pub(crate) fn free_advance(physics: &PhysicsConfig) -> Result<f64, SimError> {
    let mut free = physics.clone();
    free.posts = PostLayout::None;
    let period = free.gait.period();
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    let run = free_run::simulate(&free, start, 4.0 * period)?;
    let figures = free_run::measure(&run.tracks, free_run::mid_marker(free.robot.joints))
        .map_err(|e| SimError::Invalid(format!("the free run cannot be measured: {e}")))?;
    Ok(figures.advance_per_cycle)
}
