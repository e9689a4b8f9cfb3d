//! A pair's robots calibrated: at each of [`PHASES`] gait phases, the start heading that
//! sends a robot straight on from there, and its free head path's mean offset from its start.

use crate::experiment::free_run::{self, GaitFigures};
use crate::physics::{PhysicsConfig, SimError, StartPose};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The gait phases a robot may start at, evenly over one period: each trial draws each
/// robot's, so that the two robots meet at every phase of each other's gait.
pub const PHASES: usize = 16;

/// A robot's start at one gait phase: the heading that sends it along `+z` from there, and
/// its free head path's mean lateral offset from its start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseStart {
    /// Added to the gait's phase at `t = 0`, rad.
    pub phase: f64,
    /// The start heading, rad.
    pub heading: f64,
    /// The free head path's mean lateral offset, m.
    pub offset: f64,
}

/// The calibrated starts at each of [`PHASES`] gait phases of `physics`, its free advance per
/// period and its lateral swing (m). `check` is told the advance from the first phase's free
/// run, and its error stops the calibration there.
pub(super) fn calibrate(
    physics: &PhysicsConfig,
    check: &dyn Fn(f64) -> Result<(), SimError>,
) -> Result<(Vec<PhaseStart>, f64, f64), SimError> {
    let (first, figures) = free_from(physics, 0.0)?;
    let advance = figures.advance_per_cycle;
    if advance <= 1e-6 {
        return Err(SimError::Invalid(
            "the free robot does not advance: there is no crossing to meet at".into(),
        ));
    }
    check(advance)?;
    let mut phases = vec![first];
    for k in 1..PHASES {
        let phase = std::f64::consts::TAU * k as f64 / PHASES as f64;
        phases.push(free_from(physics, phase)?.0);
    }
    Ok((phases, advance, figures.lateral_amplitude))
}

/// The start at gait phase `phase` (rad) of `physics`: its calibrated heading and lateral
/// offset, and the free run's figures from there.
fn free_from(physics: &PhysicsConfig, phase: f64) -> Result<(PhaseStart, GaitFigures), SimError> {
    let mut own = physics.clone();
    own.gait.phase += phase;
    let period = own.gait.period();
    let heading = free_run::calibrate_heading(&own)?;
    let start = StartPose {
        head: DVec2::ZERO,
        heading,
    };
    let run = free_run::simulate(&own, start, 4.0 * period)?;
    let figures = free_run::measure(&run.tracks, free_run::mid_marker(own.robot.joints))
        .map_err(|e| SimError::Invalid(format!("the free run cannot be measured: {e}")))?;
    let settled: Vec<f64> = (run.tracks.times.iter().zip(&run.tracks.markers[0]))
        .filter(|(t, _)| **t >= period && **t <= 3.0 * period)
        .map(|(_, p)| p.x)
        .collect();
    let offset = settled.iter().sum::<f64>() / settled.len().max(1) as f64;
    Ok((
        PhaseStart {
            phase,
            heading,
            offset,
        },
        figures,
    ))
}
