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

impl IdealState {
    /// The same state moved rigidly: each point `p` to `to + turn (p - from)`, with `turn` a
    /// rotation's `(cos, sin)`; directions and velocities turned with it. On the floor, whose
    /// law is the same everywhere and in every direction, it steps on as the state it came
    /// from would, moved (to rounding).
    pub(crate) fn placed(&self, from: DVec2, to: DVec2, turn: DVec2) -> Self {
        let rotate =
            |v: DVec2| DVec2::new(turn.x * v.x - turn.y * v.y, turn.y * v.x + turn.x * v.y);
        Self {
            angle: self.angle + libm::atan2(turn.y, turn.x),
            centres: self
                .centres
                .iter()
                .map(|&c| to + rotate(c - from))
                .collect(),
            axes: self.axes.iter().map(|&a| rotate(a)).collect(),
            velocities: self.velocities.iter().map(|&v| rotate(v)).collect(),
            spins: self.spins.clone(),
            time: self.time,
        }
    }
}
