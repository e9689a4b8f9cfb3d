//! The wheel law the paper measured on one wheeled segment, `F_par(psi)` and `F_perp(psi)`,
//! and the same law read from a table for the engines' steps: per segment and per step the
//! law needs the velocity's angle (an `atan2`) and a logistic (an `exp`), and the table needs
//! one division and a linear interpolation. Its largest difference from the law is
//! [`ERROR_BOUND`] before the sideways scale: 22 parts in a million of the sideways force
//! where it is largest, near `psi = 0` (where the force is smallest); the test below
//! checks it over the whole range, and `docs/physics.md` ("Accuracy against a fine step")
//! what it does to trials.

use glam::DVec2;
use std::sync::OnceLock;

/// Coefficients of the measured wheel law, with `psi` in degrees and forces in newtons.
mod wheel {
    pub const A: f64 = 0.0011;
    pub const B: f64 = 0.47;
    pub const C: f64 = 1.1;
    pub const E: f64 = -0.19;
    pub const P: [f64; 5] = [-7.8e-9, 1.2e-6, -8.7e-5, 0.0030, 0.097];
}

/// `F_par(psi)` of the wheels, in N, `psi` in degrees.
pub fn wheel_parallel(psi: f64) -> f64 {
    wheel::P.iter().fold(0.0, |acc, p| acc * psi + p)
}

/// `F_perp(psi)` of the wheels before any scale, in N, `psi` in degrees.
pub fn wheel_perpendicular(psi: f64) -> f64 {
    wheel::A * psi + wheel::B / (1.0 + libm::exp(-psi / wheel::C)) + wheel::E
}

/// The largest `F_par` of the wheels over `psi` in [0, 90] degrees (about 0.135 N near 33°),
/// the scale the other media are matched to.
pub fn wheel_parallel_max() -> f64 {
    (0..=900)
        .map(|i| wheel_parallel(i as f64 / 10.0))
        .fold(0.0, f64::max)
}

/// Intervals of `u = |v_perp| / (|v_par| + |v_perp|)` over `[0, 1]` (`psi` from 0 to 90°).
const INTERVALS: usize = 4096;

/// The table's largest difference from the law, on either force, N (the sideways force,
/// steepest where the logistic turns near `psi = 0`, gives 0.95e-6).
pub const ERROR_BOUND: f64 = 1.0e-6;

/// `(F_par, F_perp)` before the sideways scale, at `u = k / INTERVALS`.
fn table() -> &'static [DVec2] {
    static TABLE: OnceLock<Vec<DVec2>> = OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=INTERVALS)
            .map(|k| {
                let u = k as f64 / INTERVALS as f64;
                let psi = libm::atan2(u, 1.0 - u).to_degrees();
                DVec2::new(wheel_parallel(psi), wheel_perpendicular(psi))
            })
            .collect()
    })
}

/// The wheel law's `(F_par, F_perp)` before the sideways scale, N, for a velocity `v` in the
/// segment's frame (`x` along the rolling direction), within [`ERROR_BOUND`] of the law at
/// `psi = atan2(|v.y|, |v.x|)`.
pub(crate) fn magnitudes(v: DVec2) -> DVec2 {
    let (along, across) = (v.x.abs(), v.y.abs());
    let sum = along + across;
    let u = if sum > 0.0 { across / sum } else { 0.0 };
    let f = u * INTERVALS as f64;
    let k = (f as usize).min(INTERVALS - 1);
    let table = table();
    let (low, high) = (table[k], table[k + 1]);
    low + (high - low) * (f - k as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_within_its_bound_of_the_law_at_every_angle() {
        let mut worst = DVec2::ZERO;
        // Every tenth of a millidegree near the logistic's turn, and every millidegree on.
        let angles = (0..50_000)
            .map(|i| i as f64 * 1e-4)
            .chain((5_000..=90_000).map(|i| i as f64 * 1e-3));
        for psi in angles {
            let v = DVec2::new(libm::cos(psi.to_radians()), libm::sin(psi.to_radians()));
            let law = DVec2::new(wheel_parallel(psi), wheel_perpendicular(psi));
            for sign in [DVec2::ONE, DVec2::new(-1.0, 1.0), DVec2::new(1.0, -1.0)] {
                worst = worst.max((magnitudes(v * sign * 0.03) - law).abs());
            }
        }
        assert!(worst.max_element() < ERROR_BOUND, "{worst}");
        // And not far under it: the bound says what the table does.
        assert!(worst.y > 0.5 * ERROR_BOUND, "{worst}");
        // At rest, the law at psi = 0.
        let rest = magnitudes(DVec2::ZERO);
        assert_eq!(rest, table()[0]);
        assert!((rest.y - wheel_perpendicular(0.0)).abs() < 1e-15);
    }
}
