//! The ideal engine's correction for wheels that sit off their segments' middles: the ground's
//! damping acts at the wheels, the mass at the centre.

use glam::{DMat2, DVec2};

/// What moving a segment's ground damping `c` (already `dt` times the law's) from its centre,
/// at lever arm `g` from the head's, to its wheels, at `gw`, adds to the momentum balance.
pub(super) struct Moved {
    c: DMat2,
    g: DVec2,
    gw: DVec2,
    /// To the coupling of the head's velocity and spin, and to the spin's own entry.
    pub(super) vw: DVec2,
    pub(super) ww: f64,
}

impl Moved {
    pub(super) fn new(c: DMat2, g: DVec2, gw: DVec2) -> Self {
        Self {
            c,
            g,
            gw,
            vw: c * gw - c * g,
            ww: gw.dot(c * gw) - g.dot(c * g),
        }
    }

    /// To the right-hand side, for the shape's velocity at the centre and at the wheels.
    pub(super) fn momentum(&self, centre: DVec2, wheels: DVec2) -> (DVec2, f64) {
        let (at_wheels, at_centre) = (self.c * wheels, self.c * centre);
        (
            at_wheels - at_centre,
            self.gw.dot(at_wheels) - self.g.dot(at_centre),
        )
    }
}
