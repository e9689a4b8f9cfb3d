//! Other bodies than the paper's: fewer or more segments, more or fewer waves on the body, and
//! other sizes. Each calibrates, runs trials that measure, and feeds the statistics and the
//! particle model; the compliant servos and fields of posts take them too.

use sim::experiment::{Ensemble, FieldSetup, MapGrid, Plan};
use sim::model::particle::Drive;
use sim::physics::Engine;
use sim::world::{Lattice, LatticeKind};
use sim::{Body, PhysicsConfig, Placement, PostLayout, Servos, Setup};

/// `(segments, waves)` across the range a body may take and still swim past a post.
const BODIES: [(usize, f64); 5] = [(7, 1.0), (13, 0.5), (13, 2.0), (25, 1.5), (40, 3.0)];

fn physics(segments: usize, waves: f64) -> PhysicsConfig {
    let mut physics = PhysicsConfig::default();
    physics.robot.joints = segments - 1;
    physics.gait.waves = waves;
    physics
}

/// Runs 8 grid trials of `physics` and checks that they measure; gives the set-up.
fn measures(physics: PhysicsConfig, what: &str) -> Setup {
    physics.validate().expect(what);
    let setup = Setup::new(physics, 120.0).expect(what);
    assert!(setup.advance > 0.0, "{what}: advance {}", setup.advance);
    assert!(setup.lateral_amplitude > 0.0, "{what}");
    let plan = Plan::new(setup, Placement::Grid, 1, 8);
    let mut ensemble = Ensemble::new(MapGrid::default());
    for input in plan.inputs() {
        ensemble.add(&plan.setup.run(input.index, input.start));
    }
    let stats = ensemble.statistics(plan.setup.physics.gait.omega(), 1);
    assert_eq!(stats.trials, 8, "{what}");
    assert!(stats.used >= 6, "{what}: {} of 8 measured", stats.used);
    assert!(
        stats.head.trials + stats.body_only.trials > 0,
        "{what}: no trial touched the post"
    );
    for t in ensemble.used() {
        assert!(t.theta.is_finite() && t.tau_max >= 0.0, "{what}: {t:?}");
    }
    plan.setup
}

#[test]
fn other_sizes_and_the_compliant_servos_take_any_body() {
    // Longer, wider segments with a blunt nose and a short tail.
    let mut sized = physics(10, 1.0);
    let r = &mut sized.robot;
    (r.segment_length, r.width, r.head_length, r.nose_radius) = (0.07, 0.045, 0.08, 0.03);
    (r.tail_length, r.tail_radius) = (0.05, 0.02);
    let setup = measures(sized, "other sizes");
    // The particle model's disc is as wide as this body.
    let drive = Drive::new(&setup).expect("other sizes");
    assert_eq!(drive.radius(), 0.045 / 2.0);
    let mut soft = physics(19, 1.5);
    soft.integrator.engine = Engine::Compliant;
    soft.servos = Servos::SOFT;
    measures(soft, "19 segments on soft servos");
}

#[test]
fn a_field_takes_any_body() {
    let mut long = physics(19, 1.5);
    long.posts = PostLayout::Lattice(Lattice {
        symmetry: LatticeKind::Square,
        gap: 0.2,
        radius: 0.0225,
        angle: 0.0,
        rows: 3,
        columns: 5,
    });
    let setup = FieldSetup::new(long, 200.0, 3).expect("a field of 19-segment bodies");
    let record = setup.run(0, setup.place(1, 0));
    assert!(record.field_distance > 0.0, "{record:?}");
    assert!(!record.cycles.is_empty());
}

#[test]
fn every_body_calibrates_and_its_trials_measure() {
    for (segments, waves) in BODIES {
        let what = format!("{segments} segments, k = {waves}");
        let setup = measures(physics(segments, waves), &what);
        assert!(
            setup.free_heading.abs() < 1e-2,
            "{what}: residual {}",
            setup.free_heading
        );
        Drive::new(&setup).expect(&what);
    }
}

#[test]
fn five_segments_with_one_wave_barely_advance() {
    // Four joints sample one wave too coarsely to push: the body calibrates, but advances
    // under 1 cm a cycle (a 13-segment body: about 40 cm), so its trials reach the time cap.
    let setup = Setup::new(physics(5, 1.0), 120.0).expect("5 segments");
    assert!(
        setup.advance > 0.0 && setup.advance < 0.01,
        "{}",
        setup.advance
    );
    let seven = Setup::new(physics(7, 1.0), 120.0).expect("7 segments");
    assert!(seven.advance > 10.0 * setup.advance);
}

#[test]
fn one_wave_is_the_paper_s_gait_to_the_bit() {
    // A configuration without `waves` reads as k = 1, and writes as it was.
    let text = serde_json::to_string(&PhysicsConfig::default()).expect("json");
    assert!(!text.contains("waves"));
    let back: PhysicsConfig = serde_json::from_str(&text).expect("reads");
    assert_eq!(back.gait.waves, 1.0);
    let k2 = physics(13, 2.0);
    assert!(
        serde_json::to_string(&k2)
            .expect("json")
            .contains("\"waves\":2.0")
    );
    // The robot's body keeps working too.
    let robot = PhysicsConfig::default().with_body(Body::Robot);
    Setup::new(robot, 120.0).expect("robot body");
}

#[test]
fn bad_bodies_are_refused_with_their_range() {
    let mut p = physics(13, 5.0);
    let e = p.validate().expect_err("k = 5").to_string();
    assert!(e.starts_with("gait.waves must be 0.25 to 4"), "{e}");
    p.gait.waves = 1.0;
    p.robot.joints = 1;
    let e = p.validate().expect_err("2 segments").to_string();
    assert!(e.contains("3 to 65 segments"), "{e}");
}
