//! Robots of a second gait in a crowd ([`Mix`]): the last robots placed run it. It keeps the
//! crowd's gait period (its frequency), so that every robot's heading is read once a period
//! at the same phase of its own gait, as a single gait's are; it may change the amplitude
//! and the waves on the body, and with them the robot's speed and reach.

use super::free_run;
use crate::body::Gait;
use crate::physics::{PhysicsConfig, SimError, StartPose};
use crate::world::PostLayout;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A second gait in a crowd, and how many of its robots run it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mix {
    /// The gait (its phase is each robot's own, drawn at its start).
    pub gait: Gait,
    /// How many robots run it: the last ones placed.
    pub robots: usize,
    /// A free robot's advance per gait period on it, m.
    pub free_advance: f64,
}

impl Mix {
    /// `share` (0 to 1) of `robots` robots of `physics` running `gait` instead of its own
    /// (rounded to the nearest whole robot), checked: `gait` must be valid and keep the
    /// crowd's period.
    pub fn new(
        physics: &PhysicsConfig,
        robots: usize,
        gait: Gait,
        share: f64,
    ) -> Result<Self, SimError> {
        if !(share.is_finite() && (0.0..=1.0).contains(&share)) {
            return Err(SimError::Invalid(format!(
                "the share of robots on the second gait must be 0 to 1, got {share}"
            )));
        }
        let (own, theirs) = (physics.gait.period(), gait.period());
        if (own - theirs).abs() > 1e-9 * own {
            return Err(SimError::Invalid(format!(
                "the robots of one crowd keep one gait period, so that each robot's heading is \
                 read once a period: the second gait's frequency must be the crowd's ({} Hz), \
                 got {} Hz (mix amplitudes or waves on the body)",
                physics.gait.frequency, gait.frequency
            )));
        }
        let other = PhysicsConfig {
            gait,
            ..physics.clone()
        };
        other
            .validate()
            .map_err(|e| SimError::Invalid(format!("the second gait: {e}")))?;
        Ok(Self {
            gait,
            robots: (share * robots as f64).round() as usize,
            free_advance: free_advance(&other)?,
        })
    }

    /// Whether robot `r` of a crowd of `robots` runs this gait.
    pub fn runs(&self, r: usize, robots: usize) -> bool {
        r + self.robots >= robots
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
