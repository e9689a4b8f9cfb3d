//! The robophysical snake's geometry and mass, the paper's simulated robot (`docs/physics.md`).
//!
//! Thirteen rigid segments joined by twelve joints. Each segment is described in its own
//! frame: the origin at the middle of its span (which is also its centre of mass) and `+x`
//! pointing toward the head. The head's span runs from the nose tip to joint 1, an interior
//! segment's from joint to joint, and the tail's from joint 12 to the tail tip.

use serde::{Deserialize, Serialize};

/// A disc collider on a segment: the nose, the tail cap or a joint disc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Offset of the disc centre along the segment's axis from the segment origin, in m.
    pub offset: f64,
    /// Radius in m.
    pub radius: f64,
}

/// One rigid segment, ready to be built into a physics engine.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Length of the span (nose tip to joint, joint to joint, or joint to tail tip), in m.
    pub span: f64,
    /// Centre of the box collider along the axis, in m from the segment origin.
    pub box_offset: f64,
    /// Half the box's length along the axis, in m.
    pub box_half_length: f64,
    /// Half the body width, in m.
    pub half_width: f64,
    /// Disc colliders: the nose, the tail cap and the disc at the segment's front joint.
    pub discs: Vec<Disc>,
    /// Mass in kg: density times the span's slab volume (`span x width x height`).
    pub mass: f64,
    /// Moment of inertia about the centre of mass for rotation in the plane, in kg m^2.
    pub inertia: f64,
    /// Where the wheels' axle crosses the axis, in m from the segment origin (`+` toward the
    /// head): the point the ground's force acts at, and whose velocity the wheel law reads.
    pub wheel: f64,
}

impl Segment {
    /// The radius about the segment's centre that holds all of it, m: its box's far corner, or
    /// its farthest disc.
    pub fn reach(&self) -> f64 {
        let along = (self.box_offset.abs() + self.box_half_length).max(0.0);
        let corner = along.hypot(self.half_width);
        self.discs
            .iter()
            .map(|d| d.offset.abs() + d.radius)
            .fold(corner, f64::max)
    }
}

/// The real robot's mass, kg (the paper's appendix).
pub const REAL_MASS: f64 = 1.13;

/// How far ahead of each segment's middle the real robot's wheels sit, m, calibrated on its
/// free run ([`Robot::real`]).
pub const REAL_WHEEL_OFFSET: f64 = 0.00625;

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A named body: a geometry and the joint amplitude it undulates with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Body {
    /// The paper's simulation: 5.1 cm segments, `zeta_max` 0.605 rad. The default, and the
    /// body of the paper's figures.
    #[default]
    Paper,
    /// The real robot's own body ([`Robot::real`]) at the 40 degrees it was commanded, which
    /// its joints reach in the tracked free run (38.4 to 41.9 degrees, fitted joint by joint,
    /// 30 degrees of phase apart as commanded), with its wheels ahead of each segment's middle.
    Robot,
}

impl Body {
    /// Both, in the order a menu lists them.
    pub const ALL: [Body; 2] = [Body::Paper, Body::Robot];

    /// Its name in links, configurations and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Body::Paper => "paper",
            Body::Robot => "robot",
        }
    }

    /// The body named `name`, if one is.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name() == name)
    }

    /// What it is, in words.
    pub fn describe(self) -> &'static str {
        match self {
            Body::Paper => "the paper's simulation (5.1 cm segments, 0.605 rad)",
            Body::Robot => {
                "the real robot's own (5.8 cm segments, 3.7 cm wide, 1.13 kg, 40°, wheels 6.25 mm \
                 ahead of each segment's middle)"
            }
        }
    }

    /// Its geometry.
    pub fn robot(self) -> Robot {
        match self {
            Body::Paper => Robot::default(),
            Body::Robot => Robot::real(),
        }
    }

    /// Its joint amplitude `zeta_max`, rad.
    pub fn amplitude(self) -> f64 {
        match self {
            Body::Paper => 0.605,
            Body::Robot => 40f64.to_radians(),
        }
    }
}

/// The robot's dimensions and density, with the paper's simulation values as defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Robot {
    /// Number of joints (motors) `N`; there are `N + 1` segments.
    pub joints: usize,
    /// Interior segment length `l`, joint to joint, in m.
    pub segment_length: f64,
    /// Body width in m (the real robot is 3.7 cm wide).
    pub width: f64,
    /// Body height in m. Only the mass depends on it in 2-D.
    pub height: f64,
    /// Head length from the nose tip to joint 1, in m.
    pub head_length: f64,
    /// Radius of the round nose, in m.
    pub nose_radius: f64,
    /// Tail length from joint `N` to the tail tip, in m.
    pub tail_length: f64,
    /// Radius of the round tail cap, in m.
    pub tail_radius: f64,
    /// Radius of the disc at every joint, in m. The discs cover the boxes' corners so that
    /// the body touches posts smoothly.
    pub joint_radius: f64,
    /// Density in kg/m^3.
    pub density: f64,
    /// How far ahead of each segment's middle its wheels sit, in m (`-` behind it). The
    /// ground's force acts there. 0, the middle, in the paper's simulation.
    #[serde(skip_serializing_if = "is_zero")]
    pub wheel_offset: f64,
}

impl Default for Robot {
    fn default() -> Self {
        Self {
            joints: 12,
            segment_length: 0.051,
            width: 0.032,
            height: 0.035,
            head_length: 0.060,
            nose_radius: 0.0192,
            tail_length: 0.075,
            tail_radius: 0.018,
            joint_radius: 0.0185,
            density: 1200.0,
            wheel_offset: 0.0,
        }
    }
}

impl Robot {
    /// The real robot's own body, where the default is the paper's simulation's. Its sources:
    /// the joint pitch, 5.8 cm, is the median distance between neighbouring markers of the
    /// tracked free run (`data/robot/free_run_markers.csv`, pairs 1 to 12: 5.63 to 5.96 cm,
    /// median 5.81); the head (6.0 cm), the tail (7.5 cm), the width (3.7 cm) and the mass
    /// (1.13 kg) are the paper's appendix's. The height (3.5 cm) and the caps stay the
    /// simulation's, and the density is what gives 1.13 kg over the slabs. Straightened, it
    /// is 6.0 + 11 x 5.8 + 7.5 = 77.3 cm long, where the paper says about 80 cm.
    ///
    /// Its wheels sit 6.25 mm ahead of each segment's middle ([`REAL_WHEEL_OFFSET`]): the
    /// offset whose head-to-tail profile of lateral swing best matches the free run's 14
    /// markers, with the wheel law as measured. No other number is fitted.
    pub fn real() -> Self {
        let mut robot = Self {
            segment_length: 0.058,
            width: 0.037,
            nose_radius: 0.0185,
            wheel_offset: REAL_WHEEL_OFFSET,
            ..Self::default()
        };
        let volume = robot.body_length() * robot.width * robot.height;
        robot.density = REAL_MASS / volume;
        robot
    }

    /// Sets the body's width, scaling the discs at the joints with it so that they keep their
    /// size against it.
    pub fn set_width(&mut self, width: f64) {
        self.joint_radius *= width / self.width;
        self.width = width;
    }

    /// Number of segments, `N + 1`.
    pub fn segment_count(&self) -> usize {
        self.joints + 1
    }

    /// Length along the straightened body from the nose tip to the tail tip, in m.
    pub fn body_length(&self) -> f64 {
        // A body of no joints is refused by its check; it must not panic before it.
        let interior = self.joints.saturating_sub(1) as f64;
        self.head_length + interior * self.segment_length + self.tail_length
    }

    /// The span of segment `k` (0 is the head), in m.
    pub fn span(&self, k: usize) -> f64 {
        if k == 0 {
            self.head_length
        } else if k == self.joints {
            self.tail_length
        } else {
            self.segment_length
        }
    }

    /// The segments from head (index 0) to tail, with colliders and mass properties.
    pub fn segments(&self) -> Vec<Segment> {
        (0..self.segment_count()).map(|k| self.segment(k)).collect()
    }

    /// Total mass in kg.
    pub fn mass(&self) -> f64 {
        self.segments().iter().map(|s| s.mass).sum()
    }

    fn segment(&self, k: usize) -> Segment {
        let span = self.span(k);
        let half = span / 2.0;
        // The box runs over the span, except where a round cap replaces its end.
        let (mut front, mut back) = (half, -half);
        let mut discs = Vec::new();
        if k == 0 {
            front = half - self.nose_radius;
            discs.push(Disc {
                offset: front,
                radius: self.nose_radius,
            });
        } else {
            // The disc at the joint in front of this segment.
            discs.push(Disc {
                offset: half,
                radius: self.joint_radius,
            });
        }
        if k == self.joints {
            back = -half + self.tail_radius;
            discs.push(Disc {
                offset: back,
                radius: self.tail_radius,
            });
        }
        let mass = self.density * span * self.width * self.height;
        Segment {
            span,
            box_offset: (front + back) / 2.0,
            box_half_length: (front - back) / 2.0,
            half_width: self.width / 2.0,
            discs,
            mass,
            inertia: mass * (span * span + self.width * self.width) / 12.0,
            wheel: self.wheel_offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_robot_matches_the_spec_table() {
        let robot = Robot::default();
        let segments = robot.segments();
        assert_eq!(segments.len(), 13);
        // 6.0 + 11 * 5.1 + 7.5 cm.
        assert!((robot.body_length() - 0.696).abs() < 1e-12);
        // The nose tip is 6.0 cm in front of joint 1.
        let head = &segments[0];
        let nose = head.discs[0];
        assert!((nose.offset + nose.radius - head.span / 2.0).abs() < 1e-12);
        // The tail tip is 7.5 cm behind joint 12.
        let tail = &segments[12];
        let cap = tail.discs[1];
        assert!((cap.offset - cap.radius + tail.span / 2.0).abs() < 1e-12);
        // 1.2 g/cm^3 over the slabs: about 0.94 kg (the real robot is 1.13 kg).
        assert!((robot.mass() - 0.9354).abs() < 1e-3, "{}", robot.mass());
    }

    #[test]
    fn the_real_body_has_the_robots_sizes_and_mass() {
        let robot = Robot::real();
        // 6.0 + 11 * 5.8 + 7.5 cm, and the appendix's 1.13 kg.
        assert!((robot.body_length() - 0.773).abs() < 1e-12);
        assert!((robot.mass() - REAL_MASS).abs() < 1e-9, "{}", robot.mass());
        assert_eq!(robot.segment_count(), 13);
        assert_eq!(Body::from_name("robot"), Some(Body::Robot));
        assert_eq!(Body::from_name("paper"), Some(Body::Paper));
        assert_eq!(Body::from_name("snake"), None);
        assert_eq!(Body::Paper.robot(), Robot::default());
    }

    #[test]
    fn caps_do_not_leave_box_corners_outside() {
        for robot in [Robot::default(), Robot::real()] {
            for s in robot.segments() {
                let front = s.box_offset + s.box_half_length;
                let back = s.box_offset - s.box_half_length;
                assert!(front <= s.span / 2.0 + 1e-12 && back >= -s.span / 2.0 - 1e-12);
            }
        }
    }
}
