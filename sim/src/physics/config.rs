//! What fixes the physics of a run, and the one place its values are checked
//! ([`PhysicsConfig::validate`]): the robot, the gait, the ground, the posts and the numerical
//! settings, including which [`Engine`] steps the robot.

use crate::body::{Body, Gait, Robot};
use crate::world::fields::MAX_RANDOM_FRACTION;
use crate::world::{Density, Give, Medium, PostLayout};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The most obstacles a layout may hold.
pub const MOST_OBSTACLES: usize = 1000;
/// Numerical settings. Defaults are the shipped ones; the convergence study in
/// `docs/physics.md` shows what they cost in accuracy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Integrator {
    /// Which solver steps the robot.
    pub engine: Engine,
    /// Time step in s.
    pub dt: f64,
    /// rapier's solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// Projected Gauss-Seidel sweeps inside each of rapier's substeps.
    pub pgs_iterations: usize,
    /// Natural frequency of the joint servos, in Hz.
    pub servo_frequency: f64,
    /// Damping ratio of the joint servos.
    pub servo_damping_ratio: f64,
    /// Natural frequency of the compliant post contact, in Hz.
    pub contact_frequency: f64,
    /// Damping ratio of the post contact; far above 1 so that nothing bounces.
    pub contact_damping_ratio: f64,
    /// Speed in m/s below which the Coulomb-like ground laws turn viscous.
    pub regularization: f64,
}

impl Default for Integrator {
    fn default() -> Self {
        Self {
            engine: Engine::default(),
            dt: 1.0 / 120.0,
            solver_iterations: 4,
            pgs_iterations: 1,
            servo_frequency: 2000.0,
            servo_damping_ratio: 1.0,
            contact_frequency: 30.0,
            contact_damping_ratio: 10.0,
            regularization: 1e-4,
        }
    }
}

/// The solver that steps the robot. Both share the geometry, the ground law and the contact law.
///
/// One spelling everywhere: `ideal` and `rapier` in JSON, links and on the command line
/// ([`Engine::name`]). Configurations and links saved before the names were unified said
/// `ideal_servos`, which still reads as [`Engine::Ideal`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    /// rapier2d: thirteen bodies, twelve stiff servo joints, the ground as velocity motors,
    /// the posts as rapier contacts. The servos track the gait to a small error.
    Rapier,
    /// Ideal servos (`physics::ideal`): the shape follows the gait exactly, so the robot has
    /// three degrees of freedom and each step is a 3 x 3 solve plus the contact rows.
    #[default]
    #[serde(alias = "ideal_servos")]
    Ideal,
    /// Compliant servos (`physics::compliant`): the ideal engine's reduced coordinates with the
    /// joint angles as degrees of freedom too, each pulled toward the gait by the spring,
    /// damper and torque limit of [`Servos`], implicitly; segments that are not neighbours
    /// touch each other.
    Compliant,
}

impl Engine {
    /// Every engine, the default first.
    pub const ALL: [Engine; 3] = [Engine::Ideal, Engine::Compliant, Engine::Rapier];

    /// The engine's name: `ideal`, `compliant` or `rapier`.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Ideal => "ideal",
            Engine::Compliant => "compliant",
            Engine::Rapier => "rapier",
        }
    }

    /// The engine called `name` (the old `ideal_servos` included), or why there is none.
    pub fn from_name(name: &str) -> Result<Self, UnknownEngine> {
        match name {
            "ideal" | "ideal_servos" => Ok(Engine::Ideal),
            "compliant" => Ok(Engine::Compliant),
            "rapier" => Ok(Engine::Rapier),
            other => Err(UnknownEngine(other.to_string())),
        }
    }
}

/// A name that is no engine's, from [`Engine::from_name`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the engine is ideal, compliant or rapier, got {0:?}")]
pub struct UnknownEngine(pub String);

/// The joint servos of the compliant engine ([`Engine::Compliant`]). Each joint's torque pulls
/// its angle toward the gait's, `tau = k (zeta* - zeta) + c (zetadot* - zetadot)`, capped at
/// the torque limit. The other engines ignore these.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Servos {
    /// The spring `k`, in N m/rad: the torque per radian of tracking error.
    pub stiffness: f64,
    /// The damper `c`, in N m s/rad: the torque per rad/s of rate error.
    pub damping: f64,
    /// The largest torque a servo gives, in N m; `None`: no limit.
    pub torque_limit: Option<f64>,
    /// Whether segments that are not neighbours touch each other.
    pub self_contact: bool,
}

impl Default for Servos {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Servos {
    /// Stiff servos: at the default gait they track to well under a degree, and the compliant
    /// engine gives the ideal engine's runs (`docs/compliance.md`).
    pub const PAPER: Servos = Servos {
        stiffness: 50.0,
        damping: 0.05,
        torque_limit: None,
        self_contact: true,
    };

    /// Soft springs: half a newton-metre per radian. Unloaded they lag the gait by a few
    /// degrees; a post bends them.
    pub const SOFT: Servos = Servos {
        stiffness: 0.5,
        ..Self::PAPER
    };

    /// Weak motors: stiff, but no more than 0.05 N m, about a quarter of what the free gait
    /// asks of the busiest joint, so the wave is cut short.
    pub const WEAK: Servos = Servos {
        torque_limit: Some(0.05),
        ..Self::PAPER
    };

    /// Whether these are the defaults (then a configuration does not write them).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The most posts a field may hold.
pub const MAX_FIELD_POSTS: usize = 20_000;

/// Everything that fixes the physics of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PhysicsConfig {
    /// The robot's geometry and density.
    pub robot: Robot,
    /// The commanded gait.
    pub gait: Gait,
    /// The ground.
    pub medium: Medium,
    /// The posts.
    pub posts: PostLayout,
    /// Coulomb friction coefficient between the robot and the posts (0: frictionless).
    pub post_friction: f64,
    /// How the posts yield to a push; none when they are fixed, as in the paper (and then
    /// not written). An obstacle may yield in its own way instead (`Obstacle::give`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub give: Option<Give>,
    /// The compliant engine's servos; written only when they are not the defaults.
    #[serde(skip_serializing_if = "Servos::is_default")]
    pub servos: Servos,
    /// Numerical settings.
    pub integrator: Integrator,
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            robot: Robot::default(),
            gait: Gait::default(),
            medium: Medium::default(),
            posts: PostLayout::default(),
            post_friction: 0.0,
            give: None,
            servos: Servos::default(),
            integrator: Integrator::default(),
        }
    }
}

impl PhysicsConfig {
    /// Whether any post yields ([`Self::post_gives`] is some), without laying out the posts:
    /// an obstacle with a give of its own, or every post's give for a post that takes it.
    pub fn any_yields(&self) -> bool {
        let own = self.posts.own_ways();
        if own.is_empty() {
            return self.give.is_some();
        }
        own.into_iter().any(|way| self.give_of(way).is_some())
    }

    /// How each of the layout's `n` posts yields (`None`: it is fixed): its own way if it
    /// has one (fixed, or a give of its own), else as every post does. `None` when no post
    /// yields.
    pub fn post_gives(&self, n: usize) -> Option<Vec<Option<Give>>> {
        let own = self.posts.own_ways();
        let gives: Vec<Option<Give>> = (0..n)
            .map(|k| self.give_of(own.get(k).copied().flatten()))
            .collect();
        gives.iter().any(Option::is_some).then_some(gives)
    }

    /// How a post with its own way `own` ([`crate::world::Obstacle::own_way`]) yields: that
    /// way if it has one (fixed, or a give of its own), else as every post does.
    fn give_of(&self, own: Option<Option<Give>>) -> Option<Give> {
        own.unwrap_or(self.give)
    }

    /// This physics with `body`'s geometry (its wheels' place included), joint amplitude and
    /// one wave on the body.
    pub fn with_body(mut self, body: Body) -> Self {
        self.robot = body.robot();
        self.gait.amplitude = body.amplitude();
        self.gait.waves = 1.0;
        self
    }

    /// The named body this physics has (its geometry, joint amplitude and one wave), if it
    /// has one.
    pub fn body(&self) -> Option<Body> {
        Body::ALL.into_iter().find(|b| {
            self.robot == b.robot()
                && self.gait.amplitude == b.amplitude()
                && self.gait.waves == 1.0
        })
    }
}

/// Where the robot starts: the gait's shape at `t = 0`, at rest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartPose {
    /// Position `(x, z)` of the head point (the nose disc's centre), in m.
    pub head: DVec2,
    /// Direction of the head segment's axis, in rad from `+z` toward `+x`.
    pub heading: f64,
}

/// Why a simulation could not be built or stepped.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SimError {
    /// A parameter is outside the range the model supports.
    #[error("{0}")]
    Invalid(String),
    /// The state stopped being finite (the physics blew up).
    #[error("the physics blew up at t = {time:.3} s: {what}")]
    NonFinite {
        /// Simulated time in s.
        time: f64,
        /// What went non-finite.
        what: &'static str,
    },
}

impl PhysicsConfig {
    /// Checks every value against the range the model supports, so that a bad value gets a
    /// message naming it, never a panic. [`super::Simulation::new`] calls this.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_robot()?;
        self.validate_gait_and_integrator()?;
        self.validate_contacts_and_ground()?;
        self.validate_posts()
    }

    /// The robot's sizes, density and joints.
    fn validate_robot(&self) -> Result<(), SimError> {
        let r = &self.robot;
        for (name, value) in [
            ("robot.segment_length", r.segment_length),
            ("robot.width", r.width),
            ("robot.height", r.height),
            ("robot.head_length", r.head_length),
            ("robot.nose_radius", r.nose_radius),
            ("robot.tail_length", r.tail_length),
            ("robot.tail_radius", r.tail_radius),
            ("robot.joint_radius", r.joint_radius),
        ] {
            within(name, value, 0.001, 1.0, " m")?;
        }
        within("robot.density", r.density, 1.0, 1e5, " kg/m^3")?;
        if !(2..=64).contains(&r.joints) {
            return bad(format!(
                "robot.joints must be 2 to 64 (3 to 65 segments), got {}",
                r.joints
            ));
        }
        if r.nose_radius * 2.0 > r.head_length || r.tail_radius * 2.0 > r.tail_length {
            return bad("the nose and tail caps must fit inside the head and tail".into());
        }
        // The wheels stay on every segment's span.
        let half = r.segment_length.min(r.head_length).min(r.tail_length) / 2.0;
        within("robot.wheel_offset", r.wheel_offset, -half, half, " m")?;
        Ok(())
    }

    /// The gait, and the integrator's step, servos, contacts and iterations.
    fn validate_gait_and_integrator(&self) -> Result<(), SimError> {
        within("gait.amplitude", self.gait.amplitude, 0.0, 1.5, " rad")?;
        within("gait.frequency", self.gait.frequency, 0.001, 10.0, " Hz")?;
        within("gait.phase", self.gait.phase, -10.0, 10.0, " rad")?;
        within("gait.waves", self.gait.waves, 0.25, 4.0, "")?;
        let i = &self.integrator;
        within("integrator.dt", i.dt, 1e-5, 0.1, " s")?;
        within(
            "integrator.servo_frequency",
            i.servo_frequency,
            1.0,
            1e5,
            " Hz",
        )?;
        within(
            "integrator.servo_damping_ratio",
            i.servo_damping_ratio,
            0.01,
            100.0,
            "",
        )?;
        within(
            "integrator.contact_frequency",
            i.contact_frequency,
            1.0,
            1e4,
            " Hz",
        )?;
        within(
            "integrator.contact_damping_ratio",
            i.contact_damping_ratio,
            0.01,
            1000.0,
            "",
        )?;
        within(
            "integrator.regularization",
            i.regularization,
            1e-7,
            0.1,
            " m/s",
        )?;
        for (name, n) in [
            ("integrator.solver_iterations", i.solver_iterations),
            ("integrator.pgs_iterations", i.pgs_iterations),
        ] {
            if !(1..=64).contains(&n) {
                return bad(format!("{name} must be 1 to 64, got {n}"));
            }
        }
        Ok(())
    }

    /// The post friction, how posts yield, the compliant servos and the ground medium.
    fn validate_contacts_and_ground(&self) -> Result<(), SimError> {
        within("post_friction", self.post_friction, 0.0, 2.0, "")?;
        if let PostLayout::Obstacles { obstacles } = &self.posts
            && let Some(k) = obstacles.iter().position(|o| o.fixed && o.give.is_some())
        {
            return bad(format!(
                "posts.obstacles[{k}] is fixed and has a give of its own: it may have one or \
                 the other"
            ));
        }
        let own = self.posts.own_ways();
        let gives = self.give.iter().map(|g| ("give".to_string(), g)).chain(
            own.iter().enumerate().filter_map(|(k, g)| {
                Some((format!("posts.obstacles[{k}].give"), g.as_ref()?.as_ref()?))
            }),
        );
        for (name, give) in gives {
            within(&format!("{name}.mass"), give.mass, 1e-3, 1e6, " kg")?;
            within(
                &format!("{name}.floor_friction"),
                give.floor_friction,
                0.0,
                2.0,
                "",
            )?;
            within(
                &format!("{name}.stiffness"),
                give.stiffness,
                0.0,
                1e9,
                " N/m",
            )?;
            within(&format!("{name}.damping"), give.damping, 0.0, 1e6, " N s/m")?;
        }
        if self.any_yields() && self.integrator.engine != Engine::Ideal {
            return bad("posts that yield run in the ideal engine only".into());
        }
        let servos = &self.servos;
        within("servos.stiffness", servos.stiffness, 0.001, 1e6, " N m/rad")?;
        within("servos.damping", servos.damping, 0.0, 100.0, " N m s/rad")?;
        if let Some(limit) = servos.torque_limit {
            within("servos.torque_limit", limit, 0.0, 100.0, " N m")?;
        }
        match self.medium {
            Medium::Wheels { perp_scale, creep } => {
                within("medium.perp_scale", perp_scale, 0.01, 10.0, "")?;
                within("medium.creep", creep, 0.0, 0.1, " m/s")?
            }
            Medium::Viscous { reference_speed } => within(
                "medium.reference_speed",
                reference_speed,
                1e-4,
                10.0,
                " m/s",
            )?,
            Medium::Granular => {}
        }
        Ok(())
    }

    /// The post layout: a row's count and gap, a field's size and density, each post.
    fn validate_posts(&self) -> Result<(), SimError> {
        if let PostLayout::Row { count, gap, .. } = self.posts {
            if !(1..=1000).contains(&count) {
                return bad(format!("posts.count must be 1 to 1000, got {count}"));
            }
            within("posts.gap", gap, 0.0, 10.0, " m")?;
        }
        if let PostLayout::Custom { posts } = &self.posts
            && posts.len() > 1000
        {
            return bad(format!("at most 1000 posts, got {}", posts.len()));
        }
        match &self.posts {
            PostLayout::Rows(rows) => {
                count_in("posts.rows", rows.rows, 1000)?;
                count_in("posts.count", rows.count, 1000)?;
                field_size(rows.rows * rows.count)?;
                within("posts.gap", rows.gap, 0.0, 10.0, " m")?;
                within("posts.radius", rows.radius, 0.001, 1.0, " m")?;
                within("posts.stagger", rows.stagger, -10.0, 10.0, " m")?;
                if rows.rows > 1 {
                    within("posts.spacing", rows.spacing, 2.0 * rows.radius, 10.0, " m")?;
                }
            }
            PostLayout::Lattice(lattice) => {
                count_in("posts.rows", lattice.rows, 1000)?;
                count_in("posts.columns", lattice.columns, 1000)?;
                field_size(lattice.rows * lattice.columns)?;
                within("posts.gap", lattice.gap, 0.0, 10.0, " m")?;
                within("posts.radius", lattice.radius, 0.001, 1.0, " m")?;
                within(
                    "posts.angle",
                    lattice.angle,
                    -std::f64::consts::PI,
                    std::f64::consts::PI,
                    " rad",
                )?;
            }
            PostLayout::Random(field) => {
                within("posts.radius_min", field.radius_min, 0.001, 1.0, " m")?;
                within(
                    "posts.radius_max",
                    field.radius_max,
                    field.radius_min,
                    1.0,
                    " m",
                )?;
                within("posts.min_gap", field.min_gap, 0.0, 1.0, " m")?;
                within("posts.width", field.width, 0.01, 50.0, " m")?;
                within("posts.depth", field.depth, 0.01, 50.0, " m")?;
                match field.density {
                    Density::AreaFraction(phi) => within(
                        "posts.density.area_fraction",
                        phi,
                        0.0,
                        MAX_RANDOM_FRACTION,
                        "",
                    )?,
                    Density::PerSquareMetre(n) => {
                        within("posts.density.per_square_metre", n, 0.0, 1e6, " per m^2")?
                    }
                }
                let phi = field.asked_fraction();
                if phi > MAX_RANDOM_FRACTION {
                    return bad(format!(
                        "a random field can be at most {MAX_RANDOM_FRACTION} of its area, this one asks {phi:.3}"
                    ));
                }
                field_size(field.target_count())?;
            }
            _ => {}
        }
        if let PostLayout::Obstacles { obstacles } = &self.posts {
            if obstacles.len() > MOST_OBSTACLES {
                return bad(format!(
                    "at most {MOST_OBSTACLES} obstacles, got {}",
                    obstacles.len()
                ));
            }
            for (k, obstacle) in obstacles.iter().enumerate() {
                if let Err(why) = obstacle.shape.check() {
                    return bad(format!("obstacle {k}: {why}"));
                }
            }
        }
        for (k, post) in self.posts.posts().iter().enumerate() {
            within(&format!("post {k}'s radius"), post.radius, 0.001, 1.0, " m")?;
            within(&format!("post {k}'s x"), post.centre.x, -100.0, 100.0, " m")?;
            within(&format!("post {k}'s z"), post.centre.y, -100.0, 100.0, " m")?;
        }
        Ok(())
    }
}

fn bad(what: String) -> Result<(), SimError> {
    Err(SimError::Invalid(what))
}

/// `value` (in `unit`) within `lo..=hi`, or the error that names it.
fn within(name: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SimError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        // Rounded, unless rounding would put it inside the range.
        let shown = Some(rounded(value))
            .filter(|r| !r.parse::<f64>().is_ok_and(|r| (lo..=hi).contains(&r)))
            .unwrap_or_else(|| value.to_string());
        Err(SimError::Invalid(format!(
            "{name} must be {lo} to {hi}{unit}, got {shown}"
        )))
    }
}

/// `value` as a message shows it: at most six decimals, and very large or very small values
/// in scientific notation (`1.000e308`, not 309 digits).
pub fn rounded(value: f64) -> String {
    let size = value.abs();
    if value.is_finite() && value != 0.0 && !(1e-3..1e6).contains(&size) {
        return format!("{value:.3e}");
    }
    let fixed = format!("{value:.6}");
    if !value.is_finite() || !fixed.contains('.') {
        return fixed;
    }
    fixed.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// A count `n` within `1..=hi`.
fn count_in(name: &str, n: usize, hi: usize) -> Result<(), SimError> {
    if (1..=hi).contains(&n) {
        Ok(())
    } else {
        Err(SimError::Invalid(format!(
            "{name} must be 1 to {hi}, got {n}"
        )))
    }
}

/// A field of `n` posts, at most [`MAX_FIELD_POSTS`].
fn field_size(n: usize) -> Result<(), SimError> {
    if n <= MAX_FIELD_POSTS {
        Ok(())
    } else {
        Err(SimError::Invalid(format!(
            "a field may hold at most {MAX_FIELD_POSTS} posts, this one {n}"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_engine_has_one_name_and_the_old_one_still_reads() {
        for engine in Engine::ALL {
            let json = serde_json::to_string(&engine).expect("serialises");
            assert_eq!(json, format!("\"{}\"", engine.name()));
            assert_eq!(Engine::from_name(engine.name()), Ok(engine));
            assert_eq!(serde_json::from_str::<Engine>(&json).ok(), Some(engine));
        }
        assert_eq!(
            serde_json::from_str::<Engine>("\"ideal_servos\"").ok(),
            Some(Engine::Ideal)
        );
        assert_eq!(Engine::from_name("ideal_servos"), Ok(Engine::Ideal));
        assert!(Engine::from_name("bullet").is_err());
    }
}
