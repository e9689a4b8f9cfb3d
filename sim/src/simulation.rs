//! The snake and the posts built in rapier2d, and stepped.
//!
//! - Segments are dynamic bodies whose mass comes from the robot's density
//!   ([`crate::robot`]). Neighbouring segments share a revolute joint and do not collide.
//! - The twelve joints are stiff position servos: rapier motors that track the gait's angle and
//!   its rate (feed-forward).
//! - The ground acts through one more joint per segment, to a fixed ground body, with no locked
//!   axis and a velocity motor on each linear axis. Its frame is moved onto the segment before
//!   every step, so the axes are the rolling direction and the axle. The motors' damping and
//!   force caps come from [`GroundModel::resistance`], so rapier's solver enforces the friction
//!   implicitly, together with the servos and the post contacts.
//! - Posts are fixed discs. Contact is rapier's soft contact, heavily damped (no bounce), and
//!   frictionless unless [`PhysicsConfig::post_friction`] says otherwise.
//!
//! After each step [`Simulation::contacts`] lists the force from every post on every segment.

use crate::arena::{Post, PostLayout};
use crate::gait::Gait;
use crate::ideal::IdealBody;
use crate::medium::{GroundModel, Medium};
use crate::robot::{Robot, Segment};
use glam::{DVec2, Vec2};
use rapier2d::prelude::*;
use serde::{Deserialize, Serialize};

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
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    /// rapier2d: thirteen bodies, twelve stiff servo joints, the ground as velocity motors,
    /// the posts as rapier contacts. The servos track the gait to a small error.
    Rapier,
    /// Ideal servos ([`crate::ideal`]): the shape follows the gait exactly, so the robot has
    /// three degrees of freedom and each step is a 3 x 3 solve plus the contact rows.
    #[default]
    IdealServos,
}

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
            integrator: Integrator::default(),
        }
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

/// The force from one post on one segment during the last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Segment index, 0 at the head.
    pub segment: usize,
    /// Post index, as in the layout's [`PostLayout::posts`].
    pub post: usize,
    /// Force on the segment in N, `(x, z)`.
    pub force: DVec2,
    /// Mean contact point `(x, z)` on the post's surface, weighted by the normal impulse, in m.
    pub point: DVec2,
}

/// How closely the joints followed the commanded gait.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tracking {
    /// Root mean square of (measured - commanded) over joints and steps, in rad.
    pub rms: f64,
    /// Largest |measured - commanded|, in rad.
    pub max: f64,
}

#[derive(Clone, Copy, Debug, Default)]
struct TrackingSums {
    sum_sq: f64,
    count: u64,
    max: f64,
}

/// The robot in rapier2d.
struct RapierRobot {
    world: PhysicsWorld,
    segments: Vec<RigidBodyHandle>,
    servos: Vec<ImpulseJointHandle>,
    wheels: Vec<ImpulseJointHandle>,
    post_colliders: Vec<ColliderHandle>,
}

enum Solver {
    Rapier(Box<RapierRobot>),
    Ideal(Box<IdealBody>),
}

/// The robot and the posts, stepped by the [`Engine`] the configuration names.
pub struct Simulation {
    config: PhysicsConfig,
    solver: Solver,
    ground: GroundModel,
    shapes: Vec<Segment>,
    posts: Vec<Post>,
    time: f64,
    steps: u64,
    contacts: Vec<Contact>,
    tracking: TrackingSums,
}

/// Collider user data marks what a collider belongs to.
const POST_TAG: u128 = 1 << 64;

fn vec2(v: DVec2) -> Vec2 {
    v.as_vec2()
}

impl PhysicsConfig {
    /// Checks every value against the range the model supports, so that a bad value gets a
    /// message naming it, never a panic. [`Simulation::new`] calls this.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |what: String| Err(SimError::Invalid(what));
        let within = |name: &str, value: f64, lo: f64, hi: f64, unit: &str| {
            if value.is_finite() && value >= lo && value <= hi {
                Ok(())
            } else {
                Err(SimError::Invalid(format!(
                    "{name} must be {lo} to {hi}{unit}, got {value}"
                )))
            }
        };
        let r = &self.robot;
        let i = &self.integrator;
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
            return bad(format!("robot.joints must be 2 to 64, got {}", r.joints));
        }
        if r.nose_radius * 2.0 > r.head_length || r.tail_radius * 2.0 > r.tail_length {
            return bad("the nose and tail caps must fit inside the head and tail".into());
        }
        within("gait.amplitude", self.gait.amplitude, 0.0, 1.5, " rad")?;
        within("gait.frequency", self.gait.frequency, 0.001, 10.0, " Hz")?;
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
        within("post_friction", self.post_friction, 0.0, 2.0, "")?;
        match self.medium {
            Medium::Wheels { perp_scale } => {
                within("medium.perp_scale", perp_scale, 0.01, 10.0, "")?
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
        for (k, post) in self.posts.posts().iter().enumerate() {
            within(&format!("post {k}'s radius"), post.radius, 0.001, 1.0, " m")?;
            within(&format!("post {k}'s x"), post.centre.x, -100.0, 100.0, " m")?;
            within(&format!("post {k}'s z"), post.centre.y, -100.0, 100.0, " m")?;
        }
        Ok(())
    }
}

/// Centres and axis angles (rapier convention, from `+x`) of the segments in the gait's shape
/// at `t = 0`, for a head at `start`.
fn start_shape(
    robot: &Robot,
    gait: &Gait,
    shapes: &[Segment],
    start: &StartPose,
) -> Vec<(DVec2, f64)> {
    // `+z` is rapier's `+y`; a heading measured from `+z` toward `+x` is clockwise.
    let mut angle = std::f64::consts::FRAC_PI_2 - start.heading;
    let dir = |a: f64| DVec2::new(libm::cos(a), libm::sin(a));
    let head_point_offset = shapes[0].discs[0].offset;
    let mut centre = start.head - dir(angle) * head_point_offset;
    let mut out = vec![(centre, angle)];
    for k in 1..shapes.len() {
        let joint = centre - dir(angle) * (shapes[k - 1].span / 2.0);
        angle += gait.angle(k, robot.joints, 0.0);
        centre = joint - dir(angle) * (shapes[k].span / 2.0);
        out.push((centre, angle));
    }
    out
}

impl Simulation {
    /// Builds the world for `config` with the robot at `start`.
    pub fn new(config: PhysicsConfig, start: StartPose) -> Result<Self, SimError> {
        config.validate()?;
        if !(start.head.is_finite() && start.heading.is_finite()) {
            return Err(SimError::Invalid("the start pose must be finite".into()));
        }
        let shapes = config.robot.segments();
        let placed = start_shape(&config.robot, &config.gait, &shapes, &start);
        let posts = config.posts.posts();
        let i = &config.integrator;
        let ground = GroundModel::new(config.medium, i.regularization);
        let solver = match i.engine {
            Engine::Rapier => Solver::Rapier(Box::new(RapierRobot::new(
                &config, &shapes, &placed, &posts,
            ))),
            Engine::IdealServos => Solver::Ideal(Box::new(IdealBody::new(
                &config,
                shapes.clone(),
                posts.clone(),
                ground,
                placed[0].0,
                placed[0].1,
            ))),
        };
        Ok(Self {
            ground,
            config,
            solver,
            shapes,
            posts,
            time: 0.0,
            steps: 0,
            contacts: Vec::new(),
            tracking: TrackingSums::default(),
        })
    }
}

impl RapierRobot {
    fn new(
        config: &PhysicsConfig,
        shapes: &[Segment],
        placed: &[(DVec2, f64)],
        posts: &[Post],
    ) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vec2::ZERO;
        let i = &config.integrator;
        let params = &mut world.integration_parameters;
        params.dt = i.dt as Real;
        params.num_solver_iterations = i.solver_iterations;
        params.num_internal_pgs_iterations = i.pgs_iterations;
        // rapier's tolerances (allowed penetration and joint error, prediction distance) scale
        // with this: the robot's parts are centimetres, not metres.
        params.length_unit = 0.05;
        // Recycled contacts keep stale contact points between full updates; the impact
        // location phi is a measured quantity, so every step gets fresh ones.
        params.contact_recycling = false;
        let softness = SpringCoefficients {
            natural_frequency: i.contact_frequency as Real,
            damping_ratio: i.contact_damping_ratio as Real,
        };
        params.contact_softness = softness;
        params.static_contact_softness = softness;

        let ground_body = world.bodies.insert(RigidBodyBuilder::fixed());
        let mut segments = Vec::with_capacity(shapes.len());
        for (k, (shape, (centre, angle))) in shapes.iter().zip(placed).enumerate() {
            let body = RigidBodyBuilder::dynamic()
                .pose(Pose::new(vec2(*centre), *angle as Real))
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    Vec2::ZERO,
                    shape.mass as Real,
                    shape.inertia as Real,
                ));
            let handle = world.bodies.insert(body);
            let part = |builder: ColliderBuilder| {
                builder
                    .density(0.0)
                    .friction(1.0)
                    .restitution(0.0)
                    .user_data(k as u128)
            };
            world.colliders.insert_with_parent(
                part(
                    ColliderBuilder::cuboid(
                        shape.box_half_length as Real,
                        shape.half_width as Real,
                    )
                    .translation(Vec2::new(shape.box_offset as Real, 0.0)),
                ),
                handle,
                &mut world.bodies,
            );
            for disc in &shape.discs {
                world.colliders.insert_with_parent(
                    part(
                        ColliderBuilder::ball(disc.radius as Real)
                            .translation(Vec2::new(disc.offset as Real, 0.0)),
                    ),
                    handle,
                    &mut world.bodies,
                );
            }
            segments.push(handle);
        }

        let omega_n = std::f64::consts::TAU * i.servo_frequency;
        let mut servos = Vec::with_capacity(config.robot.joints);
        for k in 1..shapes.len() {
            // The joint's coordinate is measured from the start shape: frame 1 is turned by
            // the start angle, so the joint starts at rest at zero.
            let zeta0 = config.gait.angle(k, config.robot.joints, 0.0);
            let mut joint: GenericJoint = RevoluteJointBuilder::new()
                .local_anchor2(Vec2::new((shapes[k].span / 2.0) as Real, 0.0))
                .contacts_enabled(false)
                .motor_model(MotorModel::AccelerationBased)
                .motor(
                    0.0,
                    config.gait.rate(k, config.robot.joints, 0.0) as Real,
                    (omega_n * omega_n) as Real,
                    (2.0 * i.servo_damping_ratio * omega_n) as Real,
                )
                .build()
                .into();
            joint.set_local_frame1(Pose::new(
                Vec2::new(-(shapes[k - 1].span / 2.0) as Real, 0.0),
                zeta0 as Real,
            ));
            servos.push(
                world
                    .impulse_joints
                    .insert(segments[k - 1], segments[k], joint, true),
            );
        }

        let mut wheels = Vec::with_capacity(shapes.len());
        for &segment in &segments {
            let joint = GenericJointBuilder::new(JointAxesMask::empty())
                .contacts_enabled(false)
                .motor_model(JointAxis::LinX, MotorModel::ForceBased)
                .motor_model(JointAxis::LinY, MotorModel::ForceBased);
            wheels.push(
                world
                    .impulse_joints
                    .insert(ground_body, segment, joint, true),
            );
        }

        let mut post_colliders = Vec::with_capacity(posts.len());
        for (k, post) in posts.iter().enumerate() {
            let body = world
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(vec2(post.centre)));
            post_colliders.push(
                world.colliders.insert_with_parent(
                    ColliderBuilder::ball(post.radius as Real)
                        .friction(config.post_friction as Real)
                        .friction_combine_rule(CoefficientCombineRule::Min)
                        .restitution(0.0)
                        .user_data(POST_TAG | k as u128),
                    body,
                    &mut world.bodies,
                ),
            );
        }

        Self {
            world,
            segments,
            servos,
            wheels,
            post_colliders,
        }
    }

    /// Sets the servo targets and the ground motors for the step to `t_next`, and steps.
    fn step(&mut self, config: &PhysicsConfig, ground: &GroundModel, t_next: f64) {
        let n = config.robot.joints;
        let gait = config.gait;
        for (k, &handle) in self.servos.iter().enumerate() {
            let Some(joint) = self.world.impulse_joints.get_mut(handle, false) else {
                continue;
            };
            let motor = joint
                .data
                .motor(JointAxis::AngX)
                .copied()
                .unwrap_or_default();
            // Targets are relative to the start shape, as the joint's frame is.
            joint.data.set_motor(
                JointAxis::AngX,
                (gait.angle(k + 1, n, t_next) - gait.angle(k + 1, n, 0.0)) as Real,
                gait.rate(k + 1, n, t_next) as Real,
                motor.stiffness,
                motor.damping,
            );
        }
        for (&segment, &wheel) in self.segments.iter().zip(&self.wheels) {
            let Some(body) = self.world.bodies.get(segment) else {
                continue;
            };
            let pose = *body.position();
            let local = pose.rotation.inverse() * body.linvel();
            let resistance = ground.resistance(local.as_dvec2());
            let Some(joint) = self.world.impulse_joints.get_mut(wheel, false) else {
                continue;
            };
            joint.data.set_local_frame1(pose);
            for (axis, i) in [(JointAxis::LinX, 0), (JointAxis::LinY, 1)] {
                // A zero damping would read as a rigid lock in rapier's soft-constraint form.
                let damping = resistance.damping[i].max(1e-9);
                joint.data.set_motor(axis, 0.0, 0.0, 0.0, damping as Real);
                joint
                    .data
                    .set_motor_max_force(axis, resistance.max_force[i] as Real);
            }
        }
        self.world.step();
    }

    fn collect_contacts(&self, dt: f64, contacts: &mut Vec<Contact>) {
        for (post, &collider) in self.post_colliders.iter().enumerate() {
            for pair in self.world.narrow_phase.contact_pairs_with(collider) {
                let post_is_first = pair.collider1 == collider;
                let other = if post_is_first {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let Some(segment) = self.world.colliders.get(other).map(|c| c.user_data) else {
                    continue;
                };
                if segment & POST_TAG != 0 {
                    continue;
                }
                let mut impulse = DVec2::ZERO;
                let mut point = DVec2::ZERO;
                let mut weight = 0.0;
                for manifold in pair.manifolds() {
                    let normal = manifold.data.normal.as_dvec2();
                    // The direction of rapier's 2-D friction impulse (a quarter turn of the
                    // normal), checked by `post_friction_opposes_the_sliding_head`.
                    let tangent = DVec2::new(-normal.y, normal.x);
                    // The contact point on the post: the post does not move, so the point is
                    // where the narrow phase found it (the segment has moved since).
                    let post_pose = self.world.colliders.get(collider).map(|c| *c.position());
                    for p in &manifold.points {
                        let j = p.data.impulse as f64;
                        let jt = p.data.tangent_impulse[0] as f64;
                        impulse += normal * j + tangent * jt;
                        if let Some(pose) = post_pose {
                            let local = if post_is_first {
                                p.local_p1
                            } else {
                                p.local_p2
                            };
                            point += (pose * local).as_dvec2() * j.abs();
                            weight += j.abs();
                        }
                    }
                }
                // The impulse acts on collider 2 along +normal.
                let on_segment = if post_is_first { impulse } else { -impulse };
                if on_segment == DVec2::ZERO {
                    continue;
                }
                contacts.push(Contact {
                    segment: segment as usize,
                    post,
                    force: on_segment / dt,
                    point: if weight > 0.0 { point / weight } else { point },
                });
            }
        }
    }

    fn body(&self, segment: usize) -> Option<&RigidBody> {
        self.segments
            .get(segment)
            .and_then(|&h| self.world.bodies.get(h))
    }
}

impl Simulation {
    /// The configuration this simulation was built from.
    pub fn config(&self) -> &PhysicsConfig {
        &self.config
    }

    /// Simulated time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The posts, in layout order.
    pub fn posts(&self) -> &[Post] {
        &self.posts
    }

    /// The segments' shapes, head first.
    pub fn shapes(&self) -> &[Segment] {
        &self.shapes
    }

    /// Advances one step of [`Integrator::dt`].
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.config.integrator.dt;
        let t_next = self.time + dt;
        self.contacts.clear();
        match &mut self.solver {
            Solver::Rapier(robot) => {
                robot.step(&self.config, &self.ground, t_next);
                robot.collect_contacts(dt, &mut self.contacts);
            }
            Solver::Ideal(body) => {
                body.step(dt);
                self.contacts.extend_from_slice(body.forces());
            }
        }
        self.time = t_next;
        self.steps += 1;
        self.contacts.sort_by_key(|c| (c.segment, c.post));
        self.record_tracking();
        self.check_finite()
    }

    fn record_tracking(&mut self) {
        if matches!(self.solver, Solver::Ideal(_)) {
            // The shape is the gait's by construction: nothing to track.
            self.tracking.count += self.config.robot.joints as u64;
            return;
        }
        let n = self.config.robot.joints;
        for k in 1..=n {
            let err = (self.joint_angle(k) - self.config.gait.angle(k, n, self.time)).abs();
            self.tracking.sum_sq += err * err;
            self.tracking.count += 1;
            self.tracking.max = self.tracking.max.max(err);
        }
    }

    fn check_finite(&self) -> Result<(), SimError> {
        for k in 0..self.shapes.len() {
            if !(self.segment_pose(k).0.is_finite() && self.segment_velocity(k).is_finite()) {
                return Err(SimError::NonFinite {
                    time: self.time,
                    what: "a segment's position or velocity",
                });
            }
        }
        Ok(())
    }

    /// Centre `(x, z)` in m and axis direction (unit vector toward the head) of `segment`.
    pub fn segment_pose(&self, segment: usize) -> (DVec2, DVec2) {
        match &self.solver {
            Solver::Rapier(robot) => robot.body(segment).map_or((DVec2::ZERO, DVec2::Y), |b| {
                let rot = b.rotation();
                (
                    b.translation().as_dvec2(),
                    DVec2::new(rot.re as f64, rot.im as f64),
                )
            }),
            Solver::Ideal(body) => body.pose(segment),
        }
    }

    /// Velocity `(x, z)` of `segment`'s centre of mass, in m/s.
    pub fn segment_velocity(&self, segment: usize) -> DVec2 {
        match &self.solver {
            Solver::Rapier(robot) => robot
                .body(segment)
                .map_or(DVec2::ZERO, |b| b.linvel().as_dvec2()),
            Solver::Ideal(body) => body.velocity(segment),
        }
    }
    /// A point on `segment` at `offset` m along its axis from its centre, in world `(x, z)`.
    pub fn segment_point(&self, segment: usize, offset: f64) -> DVec2 {
        let (centre, axis) = self.segment_pose(segment);
        centre + axis * offset
    }

    /// The head point: the centre of the nose disc.
    pub fn head(&self) -> DVec2 {
        self.segment_point(0, self.shapes[0].discs[0].offset)
    }

    /// The nose tip.
    pub fn nose_tip(&self) -> DVec2 {
        self.segment_point(0, self.shapes[0].span / 2.0)
    }

    /// The tail tip.
    pub fn tail_tip(&self) -> DVec2 {
        let last = self.shapes.len() - 1;
        self.segment_point(last, -self.shapes[last].span / 2.0)
    }

    /// The position of joint `k` (1-based; joint `k` joins segments `k - 1` and `k`).
    pub fn joint_position(&self, k: usize) -> DVec2 {
        self.segment_point(k, self.shapes[k].span / 2.0)
    }

    /// The measured relative angle of joint `k` (1-based), in rad, wrapped to [-pi, pi].
    pub fn joint_angle(&self, k: usize) -> f64 {
        let (_, front) = self.segment_pose(k - 1);
        let (_, back) = self.segment_pose(k);
        libm::atan2(front.perp_dot(back), front.dot(back))
    }

    /// Sets every segment's velocity to `velocity` (m/s) and stops its rotation: starts the
    /// robot sliding, to see the ground law at work.
    pub fn push(&mut self, velocity: DVec2) {
        match &mut self.solver {
            Solver::Rapier(robot) => {
                for &h in &robot.segments {
                    if let Some(body) = robot.world.bodies.get_mut(h) {
                        body.set_linvel(vec2(velocity), true);
                        body.set_angvel(0.0, true);
                    }
                }
            }
            Solver::Ideal(body) => body.push(velocity),
        }
    }

    /// The forces from posts on segments during the last step.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// Joint-tracking error accumulated over every step so far.
    pub fn tracking(&self) -> Tracking {
        let t = self.tracking;
        Tracking {
            rms: if t.count == 0 {
                0.0
            } else {
                (t.sum_sq / t.count as f64).sqrt()
            },
            max: t.max,
        }
    }

    /// The ground force the law gives on `segment` at its current velocity, `(x, z)` in N.
    pub fn ground_force(&self, segment: usize) -> DVec2 {
        let (_, axis) = self.segment_pose(segment);
        let v = self.segment_velocity(segment);
        let local = DVec2::new(axis.dot(v), axis.perp_dot(v));
        let f = self.ground.force(local);
        axis * f.x + axis.perp() * f.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medium::GroundModel;

    fn start() -> StartPose {
        StartPose {
            head: DVec2::new(0.0, -0.5),
            heading: 0.0,
        }
    }

    #[test]
    fn start_shape_has_the_commanded_joint_angles() {
        let config = PhysicsConfig {
            posts: PostLayout::None,
            ..Default::default()
        };
        let sim = Simulation::new(config.clone(), start()).expect("valid config");
        for k in 1..=12 {
            let want = config.gait.angle(k, 12, 0.0);
            assert!((sim.joint_angle(k) - want).abs() < 1e-5, "joint {k}");
        }
        assert!((sim.head() - start().head).length() < 1e-6);
        // Joints coincide on both of their segments.
        for k in 1..=12 {
            let front = sim.segment_point(k - 1, -sim.shapes()[k - 1].span / 2.0);
            assert!((front - sim.joint_position(k)).length() < 1e-6);
        }
    }

    /// A straight robot (zero amplitude) launched at `v0` along `local` (in the robot's frame:
    /// `x` along the body, `y` along the axles). Returns its mean deceleration over the first
    /// 0.1 s, from momentum, and the law's `sum F / M`.
    fn slide(engine: Engine, local: DVec2, v0: f64) -> (f64, f64) {
        let mut config = PhysicsConfig {
            posts: PostLayout::None,
            ..Default::default()
        };
        config.integrator.engine = engine;
        config.gait.amplitude = 0.0;
        let start = StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        };
        let mut sim = Simulation::new(config.clone(), start).expect("valid config");
        // Heading 0: the body points along +z, and its +y axis (the axle) is -x.
        let direction = DVec2::new(-local.y, local.x);
        sim.push(direction * v0);
        let momentum = |sim: &Simulation| -> f64 {
            let shapes = sim.shapes();
            (0..shapes.len())
                .map(|k| shapes[k].mass * sim.segment_velocity(k).dot(direction))
                .sum()
        };
        let p0 = momentum(&sim);
        while sim.time() < 0.1 - 1e-9 {
            sim.step().expect("finite");
        }
        let measured = (p0 - momentum(&sim)) / sim.time() / config.robot.mass();
        let ground = GroundModel::new(config.medium, config.integrator.regularization);
        let per_segment = -ground.force(local * v0).dot(local);
        (
            measured,
            per_segment * sim.shapes().len() as f64 / config.robot.mass(),
        )
    }

    #[test]
    fn a_robot_rolling_along_its_axis_decelerates_as_the_wheel_law_says() {
        for engine in [Engine::IdealServos, Engine::Rapier] {
            let (measured, law) = slide(engine, DVec2::X, 1.0);
            assert!(
                (measured / law - 1.0).abs() < 0.03,
                "{engine:?}: {measured} vs {law}"
            );
        }
    }

    #[test]
    fn a_robot_pushed_sideways_decelerates_as_the_wheel_law_says() {
        for engine in [Engine::IdealServos, Engine::Rapier] {
            let (measured, law) = slide(engine, DVec2::Y, 3.0);
            assert!(
                (measured / law - 1.0).abs() < 0.03,
                "{engine:?}: {measured} vs {law}"
            );
        }
    }

    /// Pushes a straight robot head first into the post and returns the head's contacts.
    fn head_on_contacts(engine: Engine, post_friction: f64, offset: f64) -> Vec<(Contact, DVec2)> {
        let mut config = PhysicsConfig {
            post_friction,
            ..Default::default()
        };
        config.integrator.engine = engine;
        config.gait.amplitude = 0.0;
        let start = StartPose {
            head: DVec2::new(offset, -0.06),
            heading: 0.0,
        };
        let mut sim = Simulation::new(config, start).expect("valid config");
        let mut out = Vec::new();
        for _ in 0..60 {
            sim.push(DVec2::new(0.0, 0.1));
            sim.step().expect("finite");
            for c in sim.contacts() {
                if c.segment == 0 {
                    out.push((*c, sim.head()));
                }
            }
        }
        out
    }

    #[test]
    fn frictionless_post_pushes_along_the_normal() {
        for engine in [Engine::IdealServos, Engine::Rapier] {
            let contacts = head_on_contacts(engine, 0.0, 0.02);
            // The first contact, while only the nose touches: later the head's side can touch
            // too, and two normal forces at different points add up to a force at neither.
            let Some((c, _)) = contacts.first() else {
                panic!("{engine:?}: the head never reached the post");
            };
            let normal = c.point.normalize();
            let f = c.force.normalize();
            assert!(
                f.dot(normal) > 0.9999,
                "{engine:?}: force {:?} vs normal {normal:?}",
                c.force
            );
        }
    }

    #[test]
    fn post_friction_opposes_the_sliding_head() {
        for engine in [Engine::IdealServos, Engine::Rapier] {
            let contacts = head_on_contacts(engine, 0.5, 0.02);
            assert!(
                !contacts.is_empty(),
                "{engine:?}: the head reaches the post"
            );
            let (c, _) = contacts[contacts.len() / 2];
            let normal = c.point.normalize();
            let pressing = c.force.dot(normal);
            let tangential = c.force - normal * pressing;
            assert!(
                tangential.length() > 0.05 * c.force.length(),
                "{engine:?}: {:?}",
                c.force
            );
            assert!(
                tangential.length() <= 0.5 * pressing * 1.001,
                "{engine:?}: Coulomb: {:?}",
                c.force
            );
            // The head slides counter-clockwise round the post's right side; friction opposes
            // it.
            let along = DVec2::new(-normal.y, normal.x);
            assert!(
                tangential.dot(along) < 0.0,
                "{engine:?}: friction {tangential:?} along {along:?}"
            );
        }
    }

    #[test]
    fn bad_values_are_rejected_with_a_message() {
        let mut config = PhysicsConfig::default();
        config.integrator.dt = f64::NAN;
        let Err(err) = Simulation::new(config, start()) else {
            panic!("a NaN time step was accepted");
        };
        assert!(err.to_string().contains("integrator.dt"), "{err}");
    }
}
