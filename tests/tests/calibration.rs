//! The simulated robot against the real one (`docs/physics.md`, "Calibration against the real
//! robot").
//!
//! The real robot's figures were measured from `data/robot/free_run_markers.csv` with the
//! same code (`cargo run --release -p sim --example calibration`) and are written here as
//! facts. The simulation's figures are regression-tested at the default parameters, with the
//! tolerances stated beside each.

use sim::PhysicsConfig;
use sim::experiment::free_run::{self, GaitFigures};
use sim::glam::DVec2;
use sim::physics::StartPose;

/// The real robot's free run, measured from the marker file.
const ROBOT_SPEED: f64 = 0.0569; // m/s
const ROBOT_PERIOD: f64 = 6.76; // s
const ROBOT_ADVANCE: f64 = 0.3849; // m per cycle
const ROBOT_AMPLITUDE: f64 = 0.2079; // m, head path peak to peak

fn simulated() -> GaitFigures {
    simulated_with(&PhysicsConfig::default())
}

fn simulated_with(config: &PhysicsConfig) -> GaitFigures {
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    let run = free_run::simulate(config, start, 37.0).expect("free run");
    free_run::measure(&run.tracks, 7).expect("measurable")
}

/// The real robot's free run, measured from its marker file.
fn robot() -> GaitFigures {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/robot/free_run_markers.csv"
    );
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{path}: {e}. The real robot's data is in data/robot/."));
    let tracks = sim::io::markers::parse(&text).expect("the marker file parses");
    assert_eq!(tracks.markers.len(), 14);
    free_run::measure(&tracks, 7).expect("measurable")
}

fn within(value: f64, target: f64, relative: f64) -> bool {
    (value / target - 1.0).abs() <= relative
}

#[test]
fn the_default_gait_matches_its_calibrated_figures() {
    let f = simulated();
    // The period is the commanded one, 1/f, to 0.5 %.
    assert!(within(f.period, 1.0 / 0.15, 0.005), "period {}", f.period);
    // Advance per cycle 39.61 cm at the default step (converged: 39.61), to 1 %.
    assert!(
        within(f.advance_per_cycle, 0.3961, 0.01),
        "advance {}",
        f.advance_per_cycle
    );
    // Head path amplitude 19.22 cm peak to peak (converged: 19.21), to 2 %.
    assert!(
        within(f.lateral_amplitude, 0.1922, 0.02),
        "amplitude {}",
        f.lateral_amplitude
    );
    // Low slip (the paper's finding 1): every marker stays within 5 cm of the head's path, and
    // on average the tail is 2.1 cm from it, to 15 %.
    assert!(f.slip_tail_max < 0.05, "tail slip max {}", f.slip_tail_max);
    assert!(
        within(f.slip_tail, 0.0213, 0.15),
        "tail slip {}",
        f.slip_tail
    );
    assert!(f.slip_mid < f.slip_tail, "slip grows toward the tail");
}

#[test]
fn the_simulation_is_within_the_documented_gaps_of_the_robot() {
    let f = simulated();
    // docs/physics.md explains each gap. Speed and advance agree to 6 %; the head swings
    // 8 % less wide than the robot's (the paper's simulation amplitude is 0.605 rad, the
    // robot was commanded 40 degrees).
    assert!(within(f.speed, ROBOT_SPEED, 0.06), "speed {}", f.speed);
    assert!(
        within(f.advance_per_cycle, ROBOT_ADVANCE, 0.06),
        "advance {}",
        f.advance_per_cycle
    );
    assert!(within(f.period, ROBOT_PERIOD, 0.02), "period {}", f.period);
    assert!(
        within(f.lateral_amplitude, ROBOT_AMPLITUDE, 0.10),
        "amplitude {}",
        f.lateral_amplitude
    );
}

#[test]
fn the_robots_own_body_matches_its_free_run() {
    let (r, f) = (
        robot(),
        simulated_with(&PhysicsConfig::default().with_body(sim::Body::Robot)),
    );
    // Period, speed, advance per cycle and the head's lateral amplitude to 3 % (6.67 against
    // 6.76 s, 5.72 against 5.69 cm/s, 38.10 against 38.49 cm, 20.56 against 20.79 cm).
    for (what, sim, real) in [
        ("period", f.period, r.period),
        ("speed", f.speed, r.speed),
        ("advance", f.advance_per_cycle, r.advance_per_cycle),
        ("head amplitude", f.lateral_amplitude, r.lateral_amplitude),
    ] {
        assert!(within(sim, real, 0.03), "{what} {sim} {real}");
    }
    // Each marker's slip to 15 % (mid 1.45 against 1.69 cm, tail 3.52 against 3.19, the
    // tail's largest 5.29 against 5.31).
    for (what, sim, real) in [
        ("mid", f.slip_mid, r.slip_mid),
        ("tail", f.slip_tail, r.slip_tail),
        ("tail max", f.slip_tail_max, r.slip_tail_max),
    ] {
        assert!(within(sim, real, 0.15), "slip {what} {sim} {real}");
    }
}

/// Each marker's lateral swing, peak to peak.
fn swings(tracks: &free_run::Tracks) -> Vec<f64> {
    free_run::marker_swings(tracks).expect("measurable")
}

#[test]
fn the_robots_own_body_swings_as_the_robot_does_from_head_to_tail() {
    // The robot's swing grows from 20.8 cm at the head to 29.1 cm at the tail; the paper's
    // body swings about 20 cm all along, and the robot's shape on wheels at the segments'
    // middles swings 24 to 27 cm. With its wheels ahead of the middles, every marker is
    // within 5 % of the robot's.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/robot/free_run_markers.csv"
    );
    let text = std::fs::read_to_string(path).expect("the robot's free run");
    let real = swings(&sim::io::markers::parse(&text).expect("parses"));
    let config = PhysicsConfig::default().with_body(sim::Body::Robot);
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    let run = free_run::simulate(&config, start, 37.0).expect("free run");
    let simulated = swings(&run.tracks);
    assert_eq!(real.len(), simulated.len());
    assert!(real[13] > real[0] * 1.3, "{real:?}");
    for (k, (s, r)) in simulated.iter().zip(&real).enumerate() {
        assert!(within(*s, *r, 0.05), "marker {k}: {s} against {r}");
    }
}

#[test]
fn the_real_run_reads_as_documented() {
    let f = robot();
    assert!(within(f.speed, ROBOT_SPEED, 0.005), "speed {}", f.speed);
    assert!(within(f.period, ROBOT_PERIOD, 0.005), "period {}", f.period);
    assert!(
        within(f.advance_per_cycle, ROBOT_ADVANCE, 0.005),
        "advance {}",
        f.advance_per_cycle
    );
    assert!(
        within(f.lateral_amplitude, ROBOT_AMPLITUDE, 0.005),
        "amplitude {}",
        f.lateral_amplitude
    );
}

#[test]
fn every_medium_moves_the_robot_forward() {
    for medium in [
        sim::Medium::default(),
        sim::Medium::Granular,
        sim::Medium::Viscous {
            reference_speed: 0.06,
        },
    ] {
        let config = PhysicsConfig {
            medium,
            ..Default::default()
        };
        let start = StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        };
        let run = free_run::simulate(&config, start, 34.0).expect("free run");
        let f = free_run::measure(&run.tracks, 7).expect("measurable");
        // A sane advance for every medium: wheels 39.8, granular 21.8, viscous 11.8 cm.
        assert!(
            f.advance_per_cycle > 0.05 && f.advance_per_cycle < 0.6,
            "{medium}: {f:?}"
        );
        assert!(
            run.tracking.is_none_or(|t| t.max < 0.1),
            "{medium}: tracking {:?}",
            run.tracking
        );
    }
}
