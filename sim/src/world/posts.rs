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
