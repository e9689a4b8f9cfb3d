//! The ground: the paper's three dissipative media behind one interface (`docs/physics.md`).
//!
//! Each medium gives, for a segment moving with velocity `v` in its own frame (`x` along the
//! rolling direction, `y` along the axle), a force opposing each component of the motion.
//!
//! The simulation never applies these forces explicitly: that makes the stiff, Coulomb-like
//! wheel law depend on the time step. Instead [`GroundModel::resistance`] turns the law into
//! per-axis damping coefficients and force caps, which rapier enforces *implicitly* as joint
//! motors between each segment and the ground (see [`crate::physics`]). The damping is the
//! secant of the law at the segment's current velocity, `D = F(v) / |v|`, so the implicit
//! force equals the law (for the wheels, its table: [`super::wheel_law`]) whenever the velocity
//! at the end of the step equals the one at its start, and it is dissipative and stable at any step.

use super::wheel_law::{self, wheel_parallel, wheel_parallel_max, wheel_perpendicular};
use glam::DVec2;
use serde::{Deserialize, Serialize};

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The viscous medium's default reference speed, m/s: about the wheeled robot's mean speed, so
/// that the viscous and wheeled robots meet comparable forces.
pub const VISCOUS_REFERENCE_SPEED: f64 = 0.06;

/// The ground the robot moves on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Medium {
    /// Passive wheels on a hard floor: the friction law the paper measured on a wheeled segment.
    Wheels {
        /// Scale on `F_perp`. The paper used 1.2 to match its experiment; so does this default.
        perp_scale: f64,
        /// The wheels' creep speed, m/s: below it a wheel's force grows in proportion to its
        /// slip instead of all at once, as a tyre gives under a side load. 0 (the law as
        /// measured, and then not written out) by default; the real robot's free run asks
        /// for 5.5 mm/s (`docs/physics.md`).
        #[serde(default, skip_serializing_if = "is_zero")]
        creep: f64,
    },
    /// Resistive-force drag on a rod in 300-micron glass beads, scaled so that its largest
    /// `F_par` equals the wheels'.
    Granular,
    /// Viscous slender-body drag, force proportional to velocity with the perpendicular
    /// coefficient twice the parallel one.
    Viscous {
        /// Speed in m/s at which the parallel drag equals the wheels' largest `F_par`.
        reference_speed: f64,
    },
}

impl Default for Medium {
    fn default() -> Self {
        Self::Wheels {
            perp_scale: 1.2,
            creep: 0.0,
        }
    }
}

/// The medium's name, for tables and the UI.
impl std::fmt::Display for Medium {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Wheels { .. } => "wheels",
            Self::Granular => "granular",
            Self::Viscous { .. } => "viscous",
        })
    }
}

/// Granular resistive-force theory (Maladen et al., Science 2009) in shape only.
///
/// `F_perp = C_S sin(beta0)` with `tan(beta0) = cot(gamma0) sin(psi)`, and
/// `F_par = C_F cos(psi) + C_ext (1 - sin(psi))`. The coefficients are our reading of the fits
/// for 0.3 mm glass beads; only their ratios matter, since the law is rescaled.
mod granular {
    pub const C_S: f64 = 3.21;
    pub const C_F: f64 = 1.34;
    pub const C_EXT: f64 = 0.59;
    pub const GAMMA0_DEG: f64 = 13.5;
}

fn granular_unscaled(psi_deg: f64) -> (f64, f64) {
    let psi = psi_deg.to_radians();
    let beta0 = libm::atan(libm::sin(psi) / libm::tan(granular::GAMMA0_DEG.to_radians()));
    (
        granular::C_F * libm::cos(psi) + granular::C_EXT * (1.0 - libm::sin(psi)),
        granular::C_S * libm::sin(beta0),
    )
}

/// The sign of `x`, zero at zero (unlike `f64::signum`).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Per-axis implicit resistance for one segment and one step, in the segment's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resistance {
    /// Damping coefficients `(along the rolling direction, along the axle)`, in N s/m.
    pub damping: DVec2,
    /// The largest force the ground can give along each axis, in N.
    pub max_force: DVec2,
}

/// A [`Medium`] with its constant scales worked out once, ready for per-step use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundModel {
    medium: Medium,
    /// `(F_par, F_perp)` caps, the law's largest values over `psi`.
    caps: DVec2,
    /// Scale on the granular law, so its largest `F_par` equals the wheels'.
    granular_scale: f64,
    /// Regularisation speed, m/s (see [`Self::resistance`]).
    regularization: f64,
}

impl GroundModel {
    /// Prepares `medium` with a zero-speed regularisation of `regularization` m/s (or the
    /// wheels' creep speed, if larger).
    pub fn new(medium: Medium, regularization: f64) -> Self {
        let par_max = wheel_parallel_max();
        // The granular F_par is largest at psi = 0.
        let (granular_par0, _) = granular_unscaled(0.0);
        let granular_scale = par_max / granular_par0;
        let caps = match medium {
            Medium::Wheels { perp_scale, .. } => {
                DVec2::new(par_max, perp_scale * wheel_perpendicular(90.0))
            }
            Medium::Granular => {
                let (_, perp90) = granular_unscaled(90.0);
                DVec2::new(par_max, granular_scale * perp90)
            }
            Medium::Viscous { .. } => DVec2::splat(f64::INFINITY),
        };
        // The wheels' creep widens the band where the law is linear in the slip.
        let regularization = match medium {
            Medium::Wheels { creep, .. } => regularization.max(creep),
            _ => regularization,
        };
        Self {
            medium,
            caps,
            granular_scale,
            regularization,
        }
    }

    /// The law's force magnitudes `(F_par, F_perp)` for a velocity at angle `psi` degrees
    /// from the rolling direction, for the Coulomb-like media.
    fn magnitudes(&self, psi: f64) -> DVec2 {
        match self.medium {
            Medium::Wheels { perp_scale, .. } => {
                DVec2::new(wheel_parallel(psi), perp_scale * wheel_perpendicular(psi))
            }
            Medium::Granular => {
                let (par, perp) = granular_unscaled(psi);
                DVec2::new(par, perp) * self.granular_scale
            }
            Medium::Viscous { .. } => DVec2::ZERO,
        }
    }

    /// The force the law gives at velocity `v` (segment frame), each component opposing its
    /// own component of `v`. This is the explicit law, for plots and tests.
    pub fn force(&self, v: DVec2) -> DVec2 {
        if let Medium::Viscous { reference_speed } = self.medium {
            let c = self.caps_viscous(reference_speed);
            return -DVec2::new(c * v.x, 2.0 * c * v.y);
        }
        if v == DVec2::ZERO {
            return DVec2::ZERO;
        }
        let psi = libm::atan2(v.y.abs(), v.x.abs()).to_degrees();
        let m = self.magnitudes(psi);
        -DVec2::new(m.x * sign(v.x), m.y * sign(v.y))
    }

    fn caps_viscous(&self, reference_speed: f64) -> f64 {
        wheel_parallel_max() / reference_speed
    }

    /// The implicit resistance for a segment whose current velocity is `v` (segment frame).
    ///
    /// Coulomb-like media use the secant damping `F_axis(psi) / max(|v_axis|, v_reg)`: below
    /// the regularisation speed `v_reg` the law turns viscous, which is what lets a segment at
    /// rest stay at rest. Viscous drag is linear already and needs no secant.
    pub fn resistance(&self, v: DVec2) -> Resistance {
        if let Medium::Viscous { reference_speed } = self.medium {
            let c = self.caps_viscous(reference_speed);
            return Resistance {
                damping: DVec2::new(c, 2.0 * c),
                max_force: self.caps,
            };
        }
        let m = match self.medium {
            // The law from its table: within `wheel_law::ERROR_BOUND` of the law.
            Medium::Wheels { perp_scale, .. } => {
                wheel_law::magnitudes(v) * DVec2::new(1.0, perp_scale)
            }
            _ => self.magnitudes(libm::atan2(v.y.abs(), v.x.abs()).to_degrees()),
        }
        .max(DVec2::ZERO);
        let speed = v.abs().max(DVec2::splat(self.regularization));
        Resistance {
            damping: m / speed,
            max_force: self.caps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wheels_creep_is_written_only_when_set_and_widens_the_linear_band() {
        let json = serde_json::to_string(&Medium::default()).expect("JSON");
        assert_eq!(json, r#"{"kind":"wheels","perp_scale":1.2}"#);
        let creeping = Medium::Wheels {
            perp_scale: 1.2,
            creep: 0.0055,
        };
        let text = serde_json::to_string(&creeping).expect("JSON");
        assert_eq!(serde_json::from_str::<Medium>(&text).ok(), Some(creeping));
        // Sliding sideways at 1 mm/s, under the creep speed: the force is the law's share in
        // proportion, 1/5.5 of it, where without creep it is all of it.
        let v = DVec2::new(0.0, 0.001);
        let law = GroundModel::new(Medium::default(), 1e-4).magnitudes(90.0).y;
        let crept = GroundModel::new(creeping, 1e-4).resistance(v);
        assert!((crept.damping.y * v.y - law / 5.5).abs() < 1e-12);
        let held = GroundModel::new(Medium::default(), 1e-4).resistance(v);
        assert!((held.damping.y * v.y - law).abs() < 1e-12);
    }

    #[test]
    fn wheel_law_values_at_the_ends() {
        // F_perp(0) = b/2 + e, F_par(0) = p5.
        assert!((wheel_perpendicular(0.0) - 0.045).abs() < 1e-12);
        assert!((wheel_parallel(0.0) - 0.097).abs() < 1e-12);
        let max = wheel_parallel_max();
        assert!((max - 0.1351).abs() < 1e-3, "{max}");
    }

    #[test]
    fn secant_damping_reproduces_the_law_at_the_current_velocity() {
        for medium in [
            Medium::default(),
            Medium::Granular,
            Medium::Viscous {
                reference_speed: 0.05,
            },
        ] {
            let ground = GroundModel::new(medium, 1e-4);
            for v in [
                DVec2::new(0.05, 0.004),
                DVec2::new(-0.02, 0.03),
                DVec2::new(0.001, -0.06),
            ] {
                let r = ground.resistance(v);
                let implicit = -r.damping * v;
                let law = ground.force(v);
                // The wheels' steps read the law from its table.
                let within = match medium {
                    Medium::Wheels { .. } => 1.6 * wheel_law::ERROR_BOUND,
                    _ => 1e-12,
                };
                assert!(
                    (implicit - law).length() < within,
                    "{medium}: {implicit} vs {law}"
                );
                assert!(law.abs().cmple(r.max_force + 1e-12).all());
            }
        }
    }

    #[test]
    fn granular_is_matched_to_the_wheels_largest_parallel_force() {
        let ground = GroundModel::new(Medium::Granular, 1e-4);
        let f = ground.force(DVec2::new(0.05, 0.0));
        assert!((-f.x - wheel_parallel_max()).abs() < 1e-12);
    }
}
