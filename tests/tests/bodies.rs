//! Other bodies than the paper's: fewer or more segments, and more or fewer waves on the body.
//! Each calibrates, runs trials that measure, and feeds the statistics and the particle model.

use sim::experiment::{Ensemble, MapGrid, Plan};
use sim::model::particle::Drive;
use sim::{Body, PhysicsConfig, Placement, Setup};

/// `(segments, waves)` across the range a body may take and still swim past a post.
const BODIES: [(usize, f64); 5] = [(7, 1.0), (13, 0.5), (13, 2.0), (25, 1.5), (40, 3.0)];

fn physics(segments: usize, waves: f64) -> PhysicsConfig {
    let mut physics = PhysicsConfig::default();
    physics.robot.joints = segments - 1;
    physics.gait.waves = waves;
    physics
}

#[test]
fn every_body_calibrates_and_its_trials_measure() {
    for (segments, waves) in BODIES {
        let what = format!("{segments} segments, k = {waves}");
        let physics = physics(segments, waves);
        physics.validate().expect(&what);
        let setup = Setup::new(physics, 120.0).expect(&what);
        assert!(setup.advance > 0.0, "{what}: advance {}", setup.advance);
        assert!(setup.lateral_amplitude > 0.0, "{what}");
        assert!(
            setup.free_heading.abs() < 1e-2,
            "{what}: residual {}",
            setup.free_heading
        );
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
        Drive::new(&plan.setup).expect(&what);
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
