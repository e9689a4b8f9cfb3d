//! A post the robot collides with: a rigid, immovable vertical cylinder, as in the paper's
//! arena (`docs/physics.md`, "Posts and contact").

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The paper's post radius, 2.25 cm.
pub const POST_RADIUS: f64 = 0.0225;

/// A rigid, immovable vertical cylinder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Post {
    /// Centre `(x, z)` in m.
    pub centre: DVec2,
    /// Radius in m.
    pub radius: f64,
}

/// How posts answer a push: each a disc of `mass` that slides on the floor against Coulomb
/// friction `floor_friction` and is held to where it stood by a spring of `stiffness` and a
/// damper of `damping` (either may be zero: a post that only slides, or one on a frictionless
/// floor held only by its tether). Posts do not turn. Without a `Give`, posts are fixed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Give {
    /// Each post's mass, kg.
    pub mass: f64,
    /// Coulomb coefficient between a post and the floor (0: frictionless).
    #[serde(default)]
    pub floor_friction: f64,
    /// The tether's spring, N/m (0: no spring).
    #[serde(default)]
    pub stiffness: f64,
    /// The tether's damper, N s/m (0: no damper).
    #[serde(default)]
    pub damping: f64,
}

impl Give {
    /// A post of `mass` kg that slides against floor friction `floor_friction`, untethered.
    pub fn sliding(mass: f64, floor_friction: f64) -> Self {
        Self {
            mass,
            floor_friction,
            stiffness: 0.0,
            damping: 0.0,
        }
    }

    /// A post of `mass` kg on a frictionless floor, tethered by `stiffness` N/m with the
    /// damping ratio `zeta` (its damper `2 zeta sqrt(stiffness mass)`).
    pub fn tethered(mass: f64, stiffness: f64, zeta: f64) -> Self {
        Self {
            mass,
            floor_friction: 0.0,
            stiffness,
            damping: 0.0,
        }
        .with_damping_ratio(zeta)
    }

    /// This give with its tether's damper set to the damping ratio `zeta`: `2 zeta sqrt(k m)`.
    pub fn with_damping_ratio(self, zeta: f64) -> Self {
        Self {
            damping: 2.0 * zeta * (self.stiffness * self.mass).sqrt(),
            ..self
        }
    }

    /// The tether's damping ratio, `c / (2 sqrt(k m))`; 0 without a spring.
    pub fn damping_ratio(&self) -> f64 {
        let critical = 2.0 * (self.stiffness * self.mass).sqrt();
        if critical > 0.0 {
            self.damping / critical
        } else {
            0.0
        }
    }
}
