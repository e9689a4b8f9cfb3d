//! The serpenoid travelling wave that the twelve joint servos follow (`docs/physics.md`).

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The commanded gait: `zeta_i(t) = zeta_max * sin(2 pi k i / N - 2 pi f t + phase)`, `i = 1`
/// at the head, with `k` waves on the body.
///
/// The bends start at the head and run down to the tail, which drives the robot forward. The
/// phase is 0 except for a run started to match a tracked robot's shape (a mirror image of the
/// shape at phase 0 is the shape at phase pi: the same wave, half a period on).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Gait {
    /// `zeta_max`, the joint amplitude in radians. The paper's simulation value is 0.605 rad.
    pub amplitude: f64,
    /// `f`, the undulation frequency in Hz. Default 0.15 Hz.
    pub frequency: f64,
    /// The wave's phase at `t = 0`, rad. Default 0, and then not written out.
    #[serde(skip_serializing_if = "is_zero")]
    pub phase: f64,
    /// `k`, the number of waves on the body: the phase advances by `2 pi k` from the first
    /// joint's to the last's. Default 1 (the paper's robot), and then not written out, so
    /// that a configuration without it reads and writes as before.
    #[serde(skip_serializing_if = "is_one")]
    pub waves: f64,
}

fn is_zero(phase: &f64) -> bool {
    *phase == 0.0
}

fn is_one(waves: &f64) -> bool {
    *waves == 1.0
}

impl Default for Gait {
    fn default() -> Self {
        Self {
            amplitude: 0.605,
            frequency: 0.15,
            phase: 0.0,
            waves: 1.0,
        }
    }
}

impl Gait {
    /// `omega = 2 pi f`, in rad/s.
    pub fn omega(&self) -> f64 {
        TAU * self.frequency
    }

    /// The undulation period `T = 1/f`, in seconds.
    pub fn period(&self) -> f64 {
        1.0 / self.frequency
    }

    /// How far the segments' directions swing either side of the body's mean direction, rad,
    /// on a body of `joints` joints: the joint angles summed from the head make a discrete
    /// sinusoid of amplitude `zeta_max / (2 sin(pi k / N))`. The paper's body swings 1.17 rad
    /// (67 degrees); past about pi/2 the body curls back on itself.
    pub fn tangent_amplitude(&self, joints: usize) -> f64 {
        let half_step = std::f64::consts::PI * self.waves / joints as f64;
        self.amplitude / (2.0 * half_step.sin().abs())
    }

    /// The phase offset of joint `i` (1-based, of `n` joints) along the body: `2 pi k i / N`.
    /// (At `k = 1` the product with `k` is exact, so the paper's body keeps its bits.)
    fn offset(&self, i: usize, n: usize) -> f64 {
        TAU * self.waves * i as f64 / n as f64
    }

    /// The wave phase of joint `i` (1-based, of `n` joints) at time `t`.
    fn phase(&self, i: usize, n: usize, t: f64) -> f64 {
        let phase = self.offset(i, n) - self.omega() * t;
        // Not `+ 0.0` at the default: that would turn a -0.0 into +0.0 and change bits.
        if self.phase == 0.0 {
            phase
        } else {
            phase + self.phase
        }
    }

    /// The commanded relative angle of joint `i` (1-based, of `n` joints) at time `t`, in rad.
    ///
    /// Positive means the segment behind the joint is turned counter-clockwise relative to the
    /// one in front of it.
    pub fn angle(&self, i: usize, n: usize, t: f64) -> f64 {
        self.amplitude * libm::sin(self.phase(i, n, t))
    }

    /// [`Self::angle`] and [`Self::rate`] together, from one `sincos`.
    pub fn angle_and_rate(&self, i: usize, n: usize, t: f64) -> (f64, f64) {
        let (sin, cos) = libm::sincos(self.phase(i, n, t));
        (self.amplitude * sin, -self.amplitude * self.omega() * cos)
    }

    /// The time derivative of [`Self::angle`], in rad/s: the servos' feed-forward velocity.
    pub fn rate(&self, i: usize, n: usize, t: f64) -> f64 {
        -self.amplitude * self.omega() * libm::cos(self.phase(i, n, t))
    }
}

/// The wave's joints set up to be read many times: each joint's phase offset as `(sin, cos)`,
/// so that every joint's angle and rate at a time cost one `sincos` (of `omega t`) in all,
/// not one per joint. It agrees with [`Gait::angle_and_rate`] to rounding.
#[derive(Clone, Debug, PartialEq)]
pub struct Wave {
    amplitude: f64,
    omega: f64,
    /// Per joint, 1 first: `(sin, cos)` of `2 pi i / N + phase`.
    offsets: Vec<(f64, f64)>,
}

impl Gait {
    /// The wave of `n` joints, for reading at many times ([`Wave::motion_into`]).
    pub fn wave(&self, n: usize) -> Wave {
        Wave {
            amplitude: self.amplitude,
            omega: self.omega(),
            offsets: (1..=n)
                .map(|i| libm::sincos(self.offset(i, n) + self.phase))
                .collect(),
        }
    }
}

impl Wave {
    /// Every joint's angle and rate at `t`, joint 1 first, into `motion` (cleared first):
    /// the phase `offset - omega t` by the angle-difference formulas.
    pub fn motion_into(&self, t: f64, motion: &mut Vec<(f64, f64)>) {
        let (s, c) = libm::sincos(self.omega * t);
        let (a, rate) = (self.amplitude, -self.amplitude * self.omega);
        motion.clear();
        motion.extend(self.offsets.iter().map(|&(so, co)| {
            let (sin, cos) = (so * c - co * s, co * c + so * s);
            (a * sin, rate * cos)
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wave_travels_from_head_to_tail() {
        let gait = Gait::default();
        // A crest at joint i now is at joint i+1 one twelfth of a period later.
        let dt = gait.period() / 12.0;
        for i in 1..12 {
            let now = gait.angle(i, 12, 1.0);
            let later = gait.angle(i + 1, 12, 1.0 + dt);
            assert!((now - later).abs() < 1e-12, "joint {i}: {now} vs {later}");
        }
    }

    #[test]
    fn the_segments_swing_by_the_tangent_amplitude() {
        for (waves, joints) in [(1.0, 12), (0.5, 12), (2.0, 25), (1.5, 6)] {
            let gait = Gait {
                waves,
                ..Gait::default()
            };
            let swing = gait.tangent_amplitude(joints);
            let half = std::f64::consts::PI * waves / joints as f64;
            let mut largest = 0.0f64;
            for step in 0..200 {
                let t = gait.period() * step as f64 / 200.0;
                let constant = swing * (half - gait.omega() * t).cos();
                let mut direction = 0.0;
                for j in 1..=joints {
                    direction += gait.angle(j, joints, t);
                    // The sum's closed form: a constant and a sinusoid of the stated amplitude.
                    let wave = swing * (half * (2 * j + 1) as f64 - gait.omega() * t).cos();
                    assert!(
                        (direction - (constant - wave)).abs() < 1e-9,
                        "k {waves}, joint {j}"
                    );
                    largest = largest.max((direction - constant).abs());
                }
            }
            // Over a period, some segment reaches the full swing.
            assert!(
                (largest - swing).abs() < 1e-3 * swing,
                "k {waves}: {largest} of {swing}"
            );
        }
        // The paper's body: 67 degrees.
        let paper = Gait::default().tangent_amplitude(12).to_degrees();
        assert!((paper - 66.97).abs() < 0.01, "{paper}");
    }

    #[test]
    fn k_waves_put_k_crests_on_the_body() {
        let gait = Gait {
            waves: 2.0,
            ..Gait::default()
        };
        // Two waves on twelve joints: joint i bends as joint i + 6 does.
        for i in 1..=6 {
            let (a, b) = (gait.angle(i, 12, 0.3), gait.angle(i + 6, 12, 0.3));
            assert!((a - b).abs() < 1e-12, "joint {i}: {a} vs {b}");
        }
        // The wave read at many times follows k too.
        let half = Gait {
            waves: 0.5,
            ..Gait::default()
        };
        let wave = half.wave(12);
        let mut motion = Vec::new();
        wave.motion_into(0.3, &mut motion);
        for (i, &(angle, _)) in (1..=12).zip(&motion) {
            assert!((angle - half.angle(i, 12, 0.3)).abs() < 1e-12);
        }
    }

    #[test]
    fn rate_is_the_derivative_of_angle() {
        let gait = Gait::default();
        let h = 1e-6;
        for i in 1..=12 {
            let t = 0.37 * i as f64;
            let numeric = (gait.angle(i, 12, t + h) - gait.angle(i, 12, t - h)) / (2.0 * h);
            assert!((numeric - gait.rate(i, 12, t)).abs() < 1e-6);
        }
    }

    #[test]
    fn the_wave_read_at_many_times_agrees_with_the_gait() {
        let gait = Gait {
            phase: 0.7,
            ..Gait::default()
        };
        let wave = gait.wave(12);
        let mut motion = Vec::new();
        for k in 0..2000 {
            let t = k as f64 / 120.0;
            wave.motion_into(t, &mut motion);
            assert_eq!(motion.len(), 12);
            for (i, &(angle, rate)) in motion.iter().enumerate() {
                let (a, r) = gait.angle_and_rate(i + 1, 12, t);
                assert!(
                    (angle - a).abs() < 1e-12 && (rate - r).abs() < 1e-12,
                    "{t} {i}"
                );
            }
        }
    }
}
