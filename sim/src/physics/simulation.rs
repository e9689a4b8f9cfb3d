//! The one facade over both engines: build a [`Simulation`] from a [`PhysicsConfig`] and a
//! [`StartPose`], step it, and read poses, joint tracking and contact forces per segment, per
//! post, per step. Which engine steps it is chosen once, in `engine.rs`.
//!
//! After each step [`Simulation::contacts`] lists the force from every post on every segment.

use super::config::{PhysicsConfig, SimError, StartPose};
use super::engine;
use super::ideal_state::IdealState;
use super::solver::{Contact, Solver};
use crate::body::{Gait, Robot, Segment};
use crate::world::{GroundModel, Post};
use glam::DVec2;
use serde::{Deserialize, Serialize};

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

/// The robot and the posts, stepped by the [`super::Engine`] the configuration names.
pub struct Simulation {
    config: PhysicsConfig,
    solver: Box<dyn Solver>,
    ground: GroundModel,
    shapes: Vec<Segment>,
    posts: Vec<Post>,
    time: f64,
    steps: u64,
    contacts: Vec<Contact>,
    tracking: TrackingSums,
}

/// Centres and axis angles (rapier convention, from `+x`) of the segments in the gait's shape
/// at `t = 0`, for a head at `start`.
pub(super) fn start_shape(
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
        let solver = engine::build(&config, &shapes, &placed, &posts, ground);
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

    /// The posts, in layout order, where they are now (posts that yield move).
    pub fn posts(&self) -> &[Post] {
        self.solver
            .moving_posts()
            .map_or(&self.posts, |(posts, _)| posts)
    }

    /// The posts where they stood at the start, in layout order.
    pub fn post_anchors(&self) -> &[Post] {
        &self.posts
    }

    /// Each post's velocity `(x, z)` in m/s, when posts yield; none when they are fixed.
    pub fn post_velocities(&self) -> Option<&[DVec2]> {
        self.solver.moving_posts().map(|(_, v)| v)
    }

    /// Whether every post is at rest: still, and a tethered one where it stood (always, for
    /// fixed posts).
    pub fn posts_at_rest(&self) -> bool {
        self.solver.posts_at_rest()
    }

    /// The segments' shapes, head first.
    pub fn shapes(&self) -> &[Segment] {
        &self.shapes
    }

    /// Advances one step of [`super::Integrator::dt`].
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.config.integrator.dt;
        let t_next = self.time + dt;
        self.contacts.clear();
        self.solver
            .step(&self.config, &self.ground, t_next, &mut self.contacts);
        self.time = t_next;
        self.steps += 1;
        self.contacts.sort_by_key(|c| (c.segment, c.post));
        self.record_tracking();
        self.check_finite()
    }

    /// The state the next step starts from, with the steps taken, for an engine that can
    /// take it up again ([`Self::take_up`]): the ideal one.
    pub(crate) fn state(&self) -> Option<(IdealState, u64)> {
        Some((self.solver.state()?, self.steps))
    }

    /// Takes up `state` (from [`Self::state`], of a simulation of the same robot) moved by
    /// `shift` (m), as if this simulation had stepped there. Returns whether it could.
    pub(crate) fn take_up(&mut self, state: &(IdealState, u64), shift: DVec2) -> bool {
        let (state, steps) = state;
        if !self.solver.take_up(state, shift) {
            return false;
        }
        self.time = state.time;
        self.steps = *steps;
        self.contacts.clear();
        true
    }

    fn record_tracking(&mut self) {
        if !self.solver.tracks_joints() {
            // The shape is the gait's by construction: nothing to track.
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
        self.solver.pose(segment)
    }

    /// Velocity `(x, z)` of `segment`'s centre of mass, in m/s.
    pub fn segment_velocity(&self, segment: usize) -> DVec2 {
        self.solver.velocity(segment)
    }

    /// The ground's force on `segment` at its centre's current velocity, `(x, z)` in N: the
    /// medium's law ([`GroundModel::force`] in the segment's frame, `x` along its axis and `y`
    /// along its axle). The engines apply the law implicitly, so this is the force of a step
    /// over which the velocity holds steady; it is for drawing and checks.
    pub fn ground_force(&self, segment: usize) -> DVec2 {
        let (_, axis) = self.segment_pose(segment);
        let v = self.segment_velocity(segment);
        let f = self
            .ground
            .force(DVec2::new(v.dot(axis), v.dot(axis.perp())));
        axis * f.x + axis.perp() * f.y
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
        self.solver.push(velocity);
    }

    /// Each joint's departure from the gait now, measured minus commanded angle in rad,
    /// wrapped to [-pi, pi], joint 1 first; `None` for an engine whose joints follow the gait
    /// exactly by construction (the ideal servos).
    pub fn joint_errors(&self) -> Option<Vec<f64>> {
        if !self.solver.tracks_joints() {
            return None;
        }
        let n = self.config.robot.joints;
        Some(
            (1..=n)
                .map(|k| {
                    let d = self.joint_angle(k) - self.config.gait.angle(k, n, self.time);
                    libm::atan2(libm::sin(d), libm::cos(d))
                })
                .collect(),
        )
    }

    /// Each servo's torque over the last step, joint 1 first, in N m (positive turns the
    /// segment behind the joint counter-clockwise); empty for the ideal and rapier engines.
    pub fn servo_torques(&self) -> &[f64] {
        self.solver.servo_torques()
    }

    /// The forces from posts on segments during the last step.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// Joint-tracking error accumulated over every step so far; `None` for an engine whose
    /// joints follow the gait exactly by construction (the ideal servos).
    pub fn tracking(&self) -> Option<Tracking> {
        if !self.solver.tracks_joints() {
            return None;
        }
        let t = self.tracking;
        Some(Tracking {
            rms: if t.count == 0 {
                0.0
            } else {
                (t.sum_sq / t.count as f64).sqrt()
            },
            max: t.max,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Engine;
    use crate::world::PostLayout;

    fn start() -> StartPose {
        StartPose {
            head: DVec2::new(0.0, -0.5),
            heading: 0.0,
        }
    }

    #[test]
    fn the_ground_force_opposes_each_moving_segment() {
        let config = PhysicsConfig::default();
        let start = StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        };
        let mut sim = Simulation::new(config, start).expect("valid");
        while sim.time() < 3.0 {
            sim.step().expect("finite");
        }
        let mut moving = 0;
        for k in 0..sim.shapes().len() {
            let (v, f) = (sim.segment_velocity(k), sim.ground_force(k));
            if v.length() > 1e-3 {
                moving += 1;
                assert!(
                    f.dot(v) < 0.0,
                    "segment {k}: force {f} against velocity {v}"
                );
                assert!(
                    f.length() < 1.0,
                    "segment {k}: {f} N is more than the law allows"
                );
            }
        }
        assert!(moving > 10, "{moving} segments moving");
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
        for engine in [Engine::Ideal, Engine::Rapier] {
            let (measured, law) = slide(engine, DVec2::X, 1.0);
            assert!(
                (measured / law - 1.0).abs() < 0.03,
                "{engine:?}: {measured} vs {law}"
            );
        }
    }

    #[test]
    fn a_robot_pushed_sideways_decelerates_as_the_wheel_law_says() {
        for engine in [Engine::Ideal, Engine::Rapier] {
            let (measured, law) = slide(engine, DVec2::Y, 3.0);
            assert!(
                (measured / law - 1.0).abs() < 0.03,
                "{engine:?}: {measured} vs {law}"
            );
        }
    }

    /// A straight robot with its wheels `offset` m ahead of each segment's middle, launched
    /// sideways at 3 m/s: the turn of its head segment's axis over 24 steps (0.2 s), rad
    /// counter-clockwise, and the turn the ground's torque predicts for a rigid body, from
    /// `alpha = tau / I` about the centre of mass.
    fn sideways_turn(engine: Engine, offset: f64) -> (f64, f64) {
        let mut config = PhysicsConfig {
            posts: PostLayout::None,
            ..Default::default()
        };
        config.integrator.engine = engine;
        config.gait.amplitude = 0.0;
        config.robot.wheel_offset = offset;
        let start = StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        };
        let mut sim = Simulation::new(config.clone(), start).expect("valid config");
        let (_, axis0) = sim.segment_pose(0);
        // The axle's direction, +y in the robot's frame.
        let side = DVec2::new(-axis0.y, axis0.x);
        let v0 = 3.0;
        sim.push(side * v0);
        let shapes = sim.shapes().to_vec();
        let mass: f64 = shapes.iter().map(|s| s.mass).sum();
        let along = |k: usize| sim.segment_pose(k).0.dot(axis0);
        let com = (0..shapes.len())
            .map(|k| shapes[k].mass * along(k))
            .sum::<f64>()
            / mass;
        let inertia: f64 = (0..shapes.len())
            .map(|k| shapes[k].inertia + shapes[k].mass * (along(k) - com).powi(2))
            .sum();
        // Every wheel slides sideways at the law's capped force, against the motion, at
        // `along + offset` on the axis: its torque about the centre of mass (counter-clockwise
        // positive) is `(along + offset - com) x (-F side)`, with `axis x side = 1`.
        let ground = GroundModel::new(config.medium, config.integrator.regularization);
        let force = ground.force(DVec2::Y * v0).length();
        let torque: f64 = (0..shapes.len())
            .map(|k| -(along(k) + offset - com) * force)
            .sum();
        // Twenty-four steps of dt: each step's spin is the one it ends with, so the turn is
        // `alpha dt^2 (1 + 2 + ... + n)`.
        let n = 24;
        for _ in 0..n {
            sim.step().expect("finite");
        }
        let (_, axis) = sim.segment_pose(0);
        let dt = config.integrator.dt;
        let steps = (n * (n + 1) / 2) as f64;
        (axis0.perp_dot(axis), torque / inertia * dt * dt * steps)
    }

    #[test]
    fn wheels_ahead_of_the_middle_turn_a_body_pushed_sideways_as_their_torque_says() {
        for engine in [Engine::Ideal, Engine::Compliant, Engine::Rapier] {
            // Only the offset's share: with the wheels at the middles the head and tail's
            // unequal spans already give a small torque.
            let (at_middle, predicted_middle) = sideways_turn(engine, 0.0);
            for offset in [0.01, -0.01] {
                let (turn, predicted) = sideways_turn(engine, offset);
                let (share, predicted_share) = (turn - at_middle, predicted - predicted_middle);
                assert!(
                    predicted_share.abs() > 1e-3 && (share / predicted_share - 1.0).abs() < 0.05,
                    "{engine:?} at {offset} m: turned {share} rad, the torque says {predicted_share}"
                );
            }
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
        for engine in [Engine::Ideal, Engine::Rapier] {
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
        for engine in [Engine::Ideal, Engine::Rapier] {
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
