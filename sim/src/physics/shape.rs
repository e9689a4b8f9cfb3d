//! The ideal-servo engine's geometry of a placed body: each segment's centre, axis, velocity
//! and spin ([`Kinematics`]), and the plane's small vector helpers.

use glam::DVec2;

/// `(cos a, sin a)`.
pub(crate) fn dir(a: f64) -> DVec2 {
    let (sin, cos) = libm::sincos(a);
    DVec2::new(cos, sin)
}

/// `v` turned by the angle whose `(cos, sin)` is `turn`.
pub(crate) fn rotate(turn: DVec2, v: DVec2) -> DVec2 {
    DVec2::new(turn.x * v.x - turn.y * v.y, turn.y * v.x + turn.x * v.y)
}

/// The quarter turn counter-clockwise of `v`.
pub(crate) fn perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// The velocity of a segment's wheels, `wheel` m along its `axis` from its centre, for the
/// centre's velocity `v` and the segment's `spin`.
pub(crate) fn wheel_velocity(v: DVec2, axis: DVec2, spin: f64, wheel: f64) -> DVec2 {
    v + perp(axis) * (wheel * spin)
}

/// Centres, axes, velocities and spins of every segment for the head segment at `origin`,
/// `angle` and still, with the joints at the gait's angles and rates at `t`: the velocities
/// are the shape's own, `w_i` and `phidot_i`.
#[derive(Clone, Default)]
pub(crate) struct Kinematics {
    pub(crate) centres: Vec<DVec2>,
    pub(crate) axes: Vec<DVec2>,
    pub(crate) velocities: Vec<DVec2>,
    pub(crate) spins: Vec<f64>,
}

impl Kinematics {
    #[inline]
    pub(crate) fn clear(&mut self) {
        self.centres.clear();
        self.axes.clear();
        self.velocities.clear();
        self.spins.clear();
    }

    /// Adds a segment's centre, axis, velocity and spin.
    #[inline]
    pub(crate) fn push(&mut self, centre: DVec2, axis: DVec2, velocity: DVec2, spin: f64) {
        self.centres.push(centre);
        self.axes.push(axis);
        self.velocities.push(velocity);
        self.spins.push(spin);
    }
}
