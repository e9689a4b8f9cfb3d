//! The ideal engine's tests with known answers.

use super::Solver as _;
use crate::physics::{Engine, PhysicsConfig, Simulation, StartPose};
use crate::world::{Post, PostLayout};
use glam::DVec2;

fn free(engine: Engine, dt: f64) -> PhysicsConfig {
    let mut config = PhysicsConfig {
        posts: PostLayout::None,
        ..Default::default()
    };
    config.integrator.engine = engine;
    config.integrator.dt = dt;
    config
}

/// The grid finds exactly the contacts that looking at every post finds, in the same
/// order, over a dense random field and many poses.
#[test]
fn the_post_grid_finds_what_every_post_finds() {
    let mut config = free(Engine::Ideal, 1.0 / 120.0);
    config.posts = PostLayout::Random(crate::world::RandomField {
        density: crate::world::Density::AreaFraction(0.3),
        radius_min: 0.01,
        radius_max: 0.03,
        min_gap: 0.0,
        width: 1.0,
        depth: 1.2,
        seed: 4,
    });
    let body = new_body(&config, DVec2::ZERO, 0.0);
    assert!(
        body.search.grid.is_some(),
        "{} posts",
        body.search.posts.len()
    );
    let mut linear = new_body(&config, DVec2::ZERO, 0.0);
    linear.search.grid = None;
    let (mut found, mut all) = (0, 0);
    for i in 0..60 {
        let t = i as f64 * 0.37;
        let origin = DVec2::new(0.45 * libm::sin(t), 0.1 + 0.017 * i as f64);
        let k = body.kinematics(origin, t, &body.joint_motion(t));
        let (mut a, mut b) = (Vec::new(), Vec::new());
        body.search
            .touches(&body.shapes, &k, &mut a, &mut Vec::new());
        linear
            .search
            .touches(&linear.shapes, &k, &mut b, &mut Vec::new());
        assert_eq!(a, b, "pose {i}");
        found += a.len();
        all += 1;
    }
    assert!(
        found > all,
        "the poses touch posts: {found} contacts over {all} poses"
    );
}

fn new_body(config: &PhysicsConfig, origin: DVec2, angle: f64) -> super::IdealBody {
    let ground = crate::world::GroundModel::new(config.medium, config.integrator.regularization);
    let posts = config.posts.posts();
    super::IdealBody::new(
        config,
        config.robot.segments(),
        posts,
        ground,
        origin,
        angle,
    )
}

#[test]
fn the_shape_is_the_gait_at_every_step() {
    let config = free(Engine::Ideal, 1.0 / 120.0);
    let start = StartPose {
        head: DVec2::new(0.1, -0.2),
        heading: 0.3,
    };
    let mut sim = Simulation::new(config.clone(), start).expect("valid");
    for _ in 0..300 {
        sim.step().expect("finite");
        for k in 1..=12 {
            let want = config.gait.angle(k, 12, sim.time());
            assert!((sim.joint_angle(k) - want).abs() < 1e-12, "joint {k}");
            let front = sim.segment_point(k - 1, -sim.shapes()[k - 1].span / 2.0);
            assert!((front - sim.joint_position(k)).length() < 1e-12);
        }
    }
    assert_eq!(sim.tracking(), None, "nothing to track");
    assert!(sim.head().distance(start.head) > 0.05, "the robot moved");
}

/// Runs 10 s with the ground all but gone (viscous drag scaled to a reference speed of
/// 1e9 m/s: about 1e-10 N s/m) at step `dt`. Returns how far the centre of mass drifted,
/// the largest linear and angular momentum (about the centre of mass) on the way, and how
/// far the head swung.
fn drift_without_ground(dt: f64) -> (f64, f64, f64, f64) {
    let mut config = free(Engine::Ideal, dt);
    config.medium = crate::world::Medium::Viscous {
        reference_speed: 1e9,
    };
    let shapes = config.robot.segments();
    let mut body = new_body(&config, DVec2::ZERO, 0.3);
    let mass: f64 = shapes.iter().map(|s| s.mass).sum();
    let centre = |b: &super::IdealBody| -> DVec2 {
        (0..shapes.len())
            .map(|k| b.pose(k).0 * shapes[k].mass)
            .sum::<DVec2>()
            / mass
    };
    let start = centre(&body);
    let (mut linear, mut angular, mut swing) = (0.0f64, 0.0f64, 0.0f64);
    while body.time < 10.0 {
        body.advance(dt);
        let c = centre(&body);
        let p: DVec2 = (0..shapes.len())
            .map(|k| body.velocity(k) * shapes[k].mass)
            .sum();
        let l: f64 = (0..shapes.len())
            .map(|k| {
                let s = &shapes[k];
                (body.pose(k).0 - c).perp_dot(body.velocity(k)) * s.mass + s.inertia * body.spins[k]
            })
            .sum();
        linear = linear.max(p.length());
        angular = angular.max(l.abs());
        swing = swing.max(body.pose(0).0.distance(start));
    }
    (centre(&body).distance(start), linear, angular, swing)
}

/// With no external force the undulating body keeps its momentum (zero) to the solver's
/// precision, and its centre of mass where it was up to the placement's error, which
/// shrinks with the step. A wrong Jacobian or a missing momentum term drifts for good:
/// solving about the pose the step starts from moved the centre by 1.2 m in 10 s.
#[test]
fn without_ground_momentum_stays_zero_and_the_centre_of_mass_stays_put() {
    let (drift, linear, angular, swing) = drift_without_ground(1.0 / 120.0);
    let (fine_drift, ..) = drift_without_ground(1.0 / 480.0);
    assert!(swing > 0.02, "the head swings {swing} m");
    // A segment's momentum scale: 0.07 kg x 3 cm/s = 2e-3 kg m/s (x 5 cm for angular).
    assert!(linear < 1e-7, "linear momentum {linear}");
    assert!(angular < 1e-8, "angular momentum {angular}");
    assert!(drift < 2e-3, "the centre of mass drifted {drift} m");
    assert!(
        fine_drift < drift / 3.0,
        "{fine_drift} at 1/480 s, {drift} at 1/120 s"
    );
}

#[test]
fn a_post_overlapping_a_side_touches_it_along_the_side_normal() {
    let config = free(Engine::Ideal, 1.0 / 120.0);
    let shapes = config.robot.segments();
    let body = new_body(&config, DVec2::ZERO, 0.0);
    let k = body.kinematics(DVec2::ZERO, 0.0, &body.joint_motion(0.0));
    // Head segment along +x at the origin: a post of radius 1 cm whose surface is 1 mm
    // into the head's +y side, beside the box's middle.
    let radius = 0.01;
    let x = shapes[0].box_offset;
    let post = Post {
        centre: DVec2::new(x, shapes[0].half_width + radius - 0.001),
        radius,
    };
    let search = super::ContactSearch::new(&shapes, vec![post], Vec::new(), false);
    let mut touches = Vec::new();
    search.touches(&shapes, &k, &mut touches, &mut Vec::new());
    let head = touches
        .iter()
        .find(|t| t.segment == 0)
        .expect("the head touches");
    assert!((head.separation + 0.001).abs() < 1e-12, "{head:?}");
    assert!((head.normal - DVec2::new(0.0, -1.0)).length() < 1e-12);
    assert!((head.point - DVec2::new(x, shapes[0].half_width - 0.001)).length() < 1e-12);
}

/// A robot coasting (the ground all but gone) at step `dt` for 3 s into a 0.3 kg post free
/// to slide on a frictionless floor. Checks at every step that the post's momentum is the
/// impulse the contacts report; returns how far the robot's and the post's momentum together
/// strayed from what the robot had, what it had, and what the post took.
fn coast_into_a_free_post(dt: f64) -> (f64, DVec2, DVec2) {
    let mut config = free(Engine::Ideal, dt);
    config.medium = crate::world::Medium::Viscous {
        reference_speed: 1e9,
    };
    config.post_friction = 0.3;
    config.give = Some(crate::world::Give::sliding(0.3, 0.0));
    config.posts = PostLayout::Custom {
        posts: vec![Post {
            centre: DVec2::new(0.17, -0.04),
            radius: 0.0225,
        }],
    };
    let shapes = config.robot.segments();
    let mut body = new_body(&config, DVec2::ZERO, 0.0);
    body.push(DVec2::new(0.1, 0.0));
    let robot = |b: &super::IdealBody| -> DVec2 {
        (0..shapes.len())
            .map(|k| b.velocity(k) * shapes[k].mass)
            .sum()
    };
    let start = robot(&body);
    let (mut given, mut worst) = (DVec2::ZERO, 0.0f64);
    let mut contacts = Vec::new();
    while body.time < 3.0 {
        contacts.clear();
        body.step(&config, &body.ground.clone(), body.time, &mut contacts);
        given -= contacts.iter().map(|c| c.force).sum::<DVec2>() * dt;
        let (_, velocities) = body.moving_posts().expect("the post yields");
        let post = velocities[0] * 0.3;
        worst = worst.max((robot(&body) + post - start).length());
        assert!((post - given).length() < 1e-12, "{post} against {given}");
    }
    (worst, start, given)
}

/// The robot and a post free to slide share the momentum the robot had: what they lose
/// together is the step's error (it shrinks as the step does), and the post's own momentum is
/// the impulse the contacts report, to the last bits.
#[test]
fn a_free_post_and_the_robot_share_the_momentum_the_robot_had() {
    let (worst, start, given) = coast_into_a_free_post(1.0 / 120.0);
    let (fine, ..) = coast_into_a_free_post(1.0 / 480.0);
    assert!(given.x > 0.1 * start.x, "the post took {given} of {start}");
    // 2.4e-4 of the momentum at 1/120 s, 4.9e-5 at 1/480 s, when this was written.
    assert!(
        worst < 5e-4 * start.length(),
        "momentum off by {worst} of {start}"
    );
    assert!(fine < worst / 3.0, "{fine} at 1/480 s, {worst} at 1/120 s");
}
