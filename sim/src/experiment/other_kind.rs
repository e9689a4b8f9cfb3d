//! A second kind of robot as asked for ([`OtherKind`]): what differs from the first's gait
//! and body, for a crowd of two kinds (`arena_mix`) and a pair whose robot 1 is of its own
//! kind (`pair`).

use crate::body::{Body, Gait, Robot};
use crate::physics::PhysicsConfig;

/// A second kind of robot as asked for: what differs from the first's (each `None` for the
/// first's), as `scatter crowd` and `scatter pair`'s `--other-amplitude`, `--other-frequency`,
/// `--other-waves`, `--other-body` and `--other-segments` give it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OtherKind {
    /// Its gait's amplitude `zeta_max`, rad (with `body`, that body's by default).
    pub amplitude: Option<f64>,
    /// Its gait's frequency, Hz (a crowd refuses another than its own).
    pub frequency: Option<f64>,
    /// Its gait's waves on the body.
    pub waves: Option<f64>,
    /// A named body of its own.
    pub body: Option<Body>,
    /// Its segments, head and tail included (0 is refused as 1 is, by the check of its body).
    pub segments: Option<usize>,
}

impl OtherKind {
    /// Its gait, and its body if one is asked for, from the first kind's `physics`; `None` if
    /// nothing is asked for (a kind asked for may still equal the first).
    pub fn of(&self, physics: &PhysicsConfig) -> Option<(Gait, Option<Robot>)> {
        let bodied = self.body.is_some() || self.segments.is_some();
        let gaited = self.amplitude.is_some() || self.frequency.is_some() || self.waves.is_some();
        if !(gaited || bodied) {
            return None;
        }
        let (mut gait, mut robot) = (physics.gait, physics.robot);
        if let Some(body) = self.body {
            robot = body.robot();
            gait.amplitude = body.amplitude();
        }
        if let Some(segments) = self.segments {
            robot.joints = segments.saturating_sub(1);
        }
        gait.amplitude = self.amplitude.unwrap_or(gait.amplitude);
        gait.frequency = self.frequency.unwrap_or(gait.frequency);
        gait.waves = self.waves.unwrap_or(gait.waves);
        Some((gait, bodied.then_some(robot)))
    }
}
