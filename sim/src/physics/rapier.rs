//! The snake and the posts built in rapier2d, and stepped.
//!
//! - Segments are dynamic bodies whose mass comes from the robot's density
//!   ([`crate::body::robot`]). Neighbouring segments share a revolute joint and do not collide.
//! - The twelve joints are stiff position servos: rapier motors that track the gait's angle and
//!   its rate (feed-forward).
//! - The ground acts through one more joint per segment, to a fixed ground body, with no locked
//!   axis and a velocity motor on each linear axis. Its frame is moved onto the segment before
//!   every step, so the axes are the rolling direction and the axle, at the segment's wheels. The motors' damping and
//!   force caps come from [`GroundModel::resistance`], so rapier's solver enforces the friction
//!   implicitly, together with the servos and the post contacts.
//! - Posts are fixed discs. Contact is rapier's soft contact, heavily damped (no bounce), and
//!   frictionless unless [`PhysicsConfig::post_friction`] says otherwise.
//!

use super::config::{Integrator, PhysicsConfig};
use super::solver::{Contact, Solver};
use crate::body::Segment;
use crate::world::{GroundModel, Post};
use glam::{DVec2, Vec2};
use rapier2d::prelude::*;

/// The robot in rapier2d.
pub(crate) struct RapierRobot {
    world: PhysicsWorld,
    segments: Vec<RigidBodyHandle>,
    servos: Vec<ImpulseJointHandle>,
    wheels: Vec<ImpulseJointHandle>,
    /// Where each segment's wheels are on it, in its frame.
    offsets: Vec<Vec2>,
    post_colliders: Vec<ColliderHandle>,
}

/// Collider user data marks what a collider belongs to.
const POST_TAG: u128 = 1 << 64;

fn vec2(v: DVec2) -> Vec2 {
    v.as_vec2()
}

impl RapierRobot {
    /// Builds the world: the segments at `placed`, their servos and wheels, and the posts.
    pub(crate) fn new(
        config: &PhysicsConfig,
        shapes: &[Segment],
        placed: &[(DVec2, f64)],
        posts: &[Post],
    ) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vec2::ZERO;
        set_parameters(&mut world, &config.integrator);
        let ground_body = world.bodies.insert(RigidBodyBuilder::fixed());
        let segments = insert_segments(&mut world, shapes, placed);
        let servos = insert_servos(&mut world, config, shapes, &segments);
        let offsets: Vec<Vec2> = shapes
            .iter()
            .map(|s| Vec2::new(s.wheel as Real, 0.0))
            .collect();
        let wheels = insert_wheels(&mut world, ground_body, &segments, &offsets);
        let post_colliders = insert_posts(&mut world, config, posts);
        Self {
            world,
            segments,
            servos,
            wheels,
            offsets,
            post_colliders,
        }
    }

    /// Sets the servo targets and the ground motors for the step to `t_next`, and steps.
    fn advance(&mut self, config: &PhysicsConfig, ground: &GroundModel, t_next: f64) {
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
        for ((&segment, &wheel), &offset) in
            self.segments.iter().zip(&self.wheels).zip(&self.offsets)
        {
            let Some(body) = self.world.bodies.get(segment) else {
                continue;
            };
            // The frame at the segment's wheels, and their velocity.
            let pose = *body.position() * Pose::from_translation(offset);
            let local = pose.rotation.inverse() * body.velocity_at_point(pose.translation);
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

impl Solver for RapierRobot {
    fn step(
        &mut self,
        config: &PhysicsConfig,
        ground: &GroundModel,
        t_next: f64,
        contacts: &mut Vec<Contact>,
    ) {
        self.advance(config, ground, t_next);
        self.collect_contacts(config.integrator.dt, contacts);
    }

    fn pose(&self, segment: usize) -> (DVec2, DVec2) {
        self.body(segment).map_or((DVec2::ZERO, DVec2::Y), |b| {
            let rot = b.rotation();
            (
                b.translation().as_dvec2(),
                DVec2::new(rot.re as f64, rot.im as f64),
            )
        })
    }

    fn velocity(&self, segment: usize) -> DVec2 {
        self.body(segment)
            .map_or(DVec2::ZERO, |b| b.linvel().as_dvec2())
    }

    fn push(&mut self, velocity: DVec2) {
        for &h in &self.segments {
            if let Some(body) = self.world.bodies.get_mut(h) {
                body.set_linvel(vec2(velocity), true);
                body.set_angvel(0.0, true);
            }
        }
    }

    fn tracks_joints(&self) -> bool {
        true
    }
}

/// The integrator's step, iterations, tolerances and contact softness.
fn set_parameters(world: &mut PhysicsWorld, i: &Integrator) {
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
}

/// Each segment as a dynamic body at its place, with its box and discs as colliders.
fn insert_segments(
    world: &mut PhysicsWorld,
    shapes: &[Segment],
    placed: &[(DVec2, f64)],
) -> Vec<RigidBodyHandle> {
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
                ColliderBuilder::cuboid(shape.box_half_length as Real, shape.half_width as Real)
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
    segments
}

/// The twelve servos: a revolute joint between neighbours, its motor driven toward the gait.
fn insert_servos(
    world: &mut PhysicsWorld,
    config: &PhysicsConfig,
    shapes: &[Segment],
    segments: &[RigidBodyHandle],
) -> Vec<ImpulseJointHandle> {
    let i = &config.integrator;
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
    servos
}

/// A wheel per segment, at `offsets` on it: a free joint to the ground whose linear motors
/// carry the ground law.
fn insert_wheels(
    world: &mut PhysicsWorld,
    ground_body: RigidBodyHandle,
    segments: &[RigidBodyHandle],
    offsets: &[Vec2],
) -> Vec<ImpulseJointHandle> {
    let mut wheels = Vec::with_capacity(segments.len());
    for (&segment, &offset) in segments.iter().zip(offsets) {
        let joint = GenericJointBuilder::new(JointAxesMask::empty())
            .local_anchor2(offset)
            .contacts_enabled(false)
            .motor_model(JointAxis::LinX, MotorModel::ForceBased)
            .motor_model(JointAxis::LinY, MotorModel::ForceBased);
        wheels.push(
            world
                .impulse_joints
                .insert(ground_body, segment, joint, true),
        );
    }
    wheels
}

/// Each post as a fixed body with a ball collider, or a convex polygon where its layout gives
/// it an outline.
fn insert_posts(
    world: &mut PhysicsWorld,
    config: &PhysicsConfig,
    posts: &[Post],
) -> Vec<ColliderHandle> {
    let outlines = config.posts.outlines();
    let mut post_colliders = Vec::with_capacity(posts.len());
    for (k, post) in posts.iter().enumerate() {
        let body = world
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(vec2(post.centre)));
        let shape = outlines
            .get(k)
            .and_then(Option::as_ref)
            .and_then(|outline| {
                let points: Vec<Vec2> = outline.iter().map(|&v| vec2(v - post.centre)).collect();
                // Every vertex kept: parry's `convex_polyline` drops those where the outline
                // turns by under about 1.5 degrees, and would thin a long ellipse.
                SharedShape::convex_polyline_unmodified(points).map(ColliderBuilder::new)
            })
            // A checked outline has three vertices or more, and no edge of zero length.
            .unwrap_or_else(|| ColliderBuilder::ball(post.radius as Real));
        post_colliders.push(
            world.colliders.insert_with_parent(
                shape
                    .friction(config.post_friction as Real)
                    .friction_combine_rule(CoefficientCombineRule::Min)
                    .restitution(0.0)
                    .user_data(POST_TAG | k as u128),
                body,
                &mut world.bodies,
            ),
        );
    }
    post_colliders
}
