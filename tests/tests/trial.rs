//! Trials end to end: placement, determinism, and collisions whose outcome is known.

use sim::PhysicsConfig;
use sim::experiment::trial::{Interaction, Placement, Setup};
use sim::glam::DVec2;
use std::sync::OnceLock;

/// The default single-post set-up, computed once for every test here.
fn setup() -> &'static Setup {
    static SETUP: OnceLock<Setup> = OnceLock::new();
    SETUP.get_or_init(|| Setup::new(PhysicsConfig::default(), 120.0).expect("default setup"))
}

#[test]
fn the_box_is_one_cycle_deep_and_one_swing_wide() {
    let s = setup();
    assert!((s.placement_box.size.y - s.advance).abs() < 1e-12);
    assert!((s.placement_box.size.x - s.lateral_amplitude).abs() < 1e-12);
    // The calibration residual: a free run from the calibrated pose travels along +z.
    assert!(s.free_heading.abs() < 1e-3, "residual {}", s.free_heading);
    // Nothing touches the post at t = 0, even from the box's front corners.
    for x in [0.0, 1.0] {
        let corner = s.placement_box.min + s.placement_box.size * DVec2::new(x, 1.0);
        let mut sim = sim::Simulation::new(
            s.physics.clone(),
            sim::physics::StartPose {
                head: corner,
                heading: s.heading,
            },
        )
        .expect("valid");
        sim.step().expect("finite");
        assert!(
            sim.contacts().is_empty(),
            "contact at t = 0 from {corner:?}"
        );
    }
}

#[test]
fn placements_are_reproducible_and_inside_the_box() {
    let s = setup();
    let b = s.placement_box;
    for placement in [Placement::Random, Placement::Grid] {
        let starts: Vec<DVec2> = (0..50).map(|i| s.place(placement, 7, i, 50)).collect();
        let again: Vec<DVec2> = (0..50).map(|i| s.place(placement, 7, i, 50)).collect();
        assert_eq!(starts, again);
        for p in &starts {
            assert!(
                p.cmpge(b.min).all() && p.cmple(b.min + b.size).all(),
                "{p:?}"
            );
        }
    }
    // Another seed gives other random starts.
    assert_ne!(
        s.place(Placement::Random, 7, 0, 50),
        s.place(Placement::Random, 8, 0, 50)
    );
}

#[test]
fn a_trial_is_determined_by_its_start() {
    let s = setup();
    let start = s.place(Placement::Grid, 0, 1, 30);
    assert_eq!(s.run(1, start), s.run(1, start));
}

#[test]
fn a_wide_miss_goes_straight_on() {
    let s = setup();
    let record = s.run(0, DVec2::new(0.4, -0.3));
    let Ok(m) = record.outcome else {
        panic!("{:?}", record.outcome);
    };
    assert_eq!(m.interaction, Interaction::None);
    assert!(
        m.theta.abs().to_degrees() < 0.2,
        "theta {}",
        m.theta.to_degrees()
    );
    assert_eq!(m.tau_max, 0.0);
}

#[test]
fn a_head_on_collision_is_a_repulsive_head_interaction() {
    // Grid trial 1 of 30: the head strikes the post's left side and is pushed away, to -x.
    let s = setup();
    let start = s.place(Placement::Grid, 0, 1, 30);
    let Ok(m) = s.run(1, start).outcome else {
        panic!("the trial failed");
    };
    assert_eq!(m.interaction, Interaction::Head);
    assert_eq!(m.side, -1);
    assert!(
        m.theta.to_degrees() < -5.0,
        "theta {}",
        m.theta.to_degrees()
    );
    assert!(!m.attractive);
    assert!(m.tau_max > 0.5 && m.tau_body >= m.tau_max, "{m:?}");
    // The robot passes, and never bounces back (the paper's finding 2).
    assert!(m.t_transit > 0.0);
    let phi = m.phi.expect("a head contact has an impact location");
    assert!(
        phi < -std::f64::consts::FRAC_PI_2,
        "left of the leading point: {phi}"
    );
}

#[test]
fn reading_the_free_run_out_of_reach_of_the_post_gives_what_stepping_gives() {
    // docs/physics.md, "Accuracy against a fine step": a trial reads from its set-up's free
    // run the stretches where nothing is within reach of a post (a trial that never comes
    // within reach, and the run-out after the tail has left). Trial by trial that moves theta
    // by under 0.005 degrees and no contact time or class at all.
    let s = setup();
    let mut read_whole = 0;
    for k in 0..24 {
        let start = s.place(Placement::Random, 7, k, 24);
        let (read, stepped) = (s.run(k, start), s.run_stepped(k, start));
        let (a, b) = (
            read.outcome.as_ref().expect("measured"),
            stepped.outcome.as_ref().expect("measured"),
        );
        assert!(
            (a.theta - b.theta).abs().to_degrees() < 0.005,
            "trial {k}: theta {} against {}",
            a.theta,
            b.theta
        );
        assert_eq!(a.interaction, b.interaction, "trial {k}");
        assert_eq!(a.head_windows, b.head_windows, "trial {k}");
        assert_eq!(a.tau_body, b.tau_body, "trial {k}");
        assert!((read.duration - stepped.duration).abs() < 1e-9, "trial {k}");
        assert_eq!(read.path.len(), stepped.path.len(), "trial {k}");
        read_whole += usize::from(a.interaction == Interaction::None);
    }
    assert!(read_whole > 0, "some trials miss the post altogether");
}
