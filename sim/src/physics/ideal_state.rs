//! The ideal engine's state between steps, kept and taken up again, so that a trial can take
//! up its set-up's free run where it comes within reach of a post instead of stepping there.

use glam::DVec2;

/// Everything a step of the ideal engine starts from, with its time.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct IdealState {
    /// The head segment's axis angle (from `+x`), accumulated.
    pub(crate) angle: f64,
    /// Per segment: centre, axis direction, velocity, spin.
    pub(crate) centres: Vec<DVec2>,
    pub(crate) axes: Vec<DVec2>,
    pub(crate) velocities: Vec<DVec2>,
    pub(crate) spins: Vec<f64>,
    /// s.
    pub(crate) time: f64,
}
