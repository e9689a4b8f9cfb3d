//! Pair trials: they repeat bit for bit (and their fingerprint with them), a robot that meets
//! nothing goes straight on, a pair that meets is turned, a second gait like the first runs
//! as one gait, a robot 1 of its own body is built of it, and a faster robot overtakes a
//! slower one.

use super::{FirstTouch, PairSetup};
use crate::body::{Gait, Robot};
use crate::physics::{PhysicsConfig, Simulation};

#[test]
fn a_robot_that_meets_nothing_goes_straight_on() {
    let setup = PairSetup::new(PhysicsConfig::default(), 2.0).expect("a valid set-up");
    let dt = setup.physics.integrator.dt;
    let period_steps = (setup.physics.gait.period() / dt).round() as usize;
    for (r, index) in [(0, 4), (1, 4), (0, 7), (1, 11)] {
        let member = setup.start(9, index, r as u64);
        let mut own = setup.physics.clone();
        own.gait.phase += member.phase;
        let mut sim = Simulation::new(own, member.start).expect("a valid run");
        let path: Vec<_> = (0..(setup.duration / dt) as usize)
            .map(|_| {
                sim.step().expect("finite");
                sim.head()
            })
            .collect();
        let theta = setup.theta(r, &path, period_steps);
        assert!(theta.abs() < 0.02, "robot {r} alone turned {theta} rad");
    }
}

#[test]
fn pair_trials_repeat_and_a_pair_that_meets_is_turned() {
    let setup = PairSetup::new(PhysicsConfig::default(), std::f64::consts::FRAC_PI_2)
        .expect("a valid set-up");
    let records: Vec<_> = (0..6)
        .map(|i| setup.run(3, i).expect("a finite trial"))
        .collect();
    assert_eq!(
        setup.run(3, 2).expect("finite"),
        records[2],
        "a trial repeats"
    );
    let met: Vec<_> = records
        .iter()
        .filter(|r| r.first != FirstTouch::None)
        .collect();
    assert!(
        met.len() >= 3,
        "most pairs meet at 90 degrees: {}",
        met.len()
    );
    // Their fingerprint does not depend on the order they finished in, but on every figure.
    let print = crate::experiment::pair_stats::fingerprint(&records);
    let mut shuffled = records.clone();
    shuffled.reverse();
    assert_eq!(crate::experiment::pair_stats::fingerprint(&shuffled), print);
    shuffled[1].theta[1] = f64::from_bits(shuffled[1].theta[1].to_bits() ^ 1);
    assert_ne!(crate::experiment::pair_stats::fingerprint(&shuffled), print);
    for r in &met {
        assert!(r.contact > 0.0);
        assert!(
            r.theta.iter().any(|t| t.abs() > 0.05),
            "trial {}: a pair that met went straight on ({:?})",
            r.index,
            r.theta
        );
    }
}

#[test]
fn a_crossing_angle_outside_a_half_turn_either_way_is_refused() {
    assert!(PairSetup::new(PhysicsConfig::default(), 4.0).is_err());
    assert!(
        PairSetup::new(PhysicsConfig::default(), 0.1).is_err(),
        "side by side"
    );
    let setup = PairSetup::new(PhysicsConfig::default(), -std::f64::consts::PI).expect("valid");
    assert!(setup.turned(0.0).is_err());
    let turned = setup.turned(1.0).expect("valid");
    assert_eq!(
        turned.run(1, 0),
        PairSetup::new(PhysicsConfig::default(), 1.0)
            .expect("valid")
            .run(1, 0)
    );
    assert!(PairSetup::new(PhysicsConfig::default(), f64::NAN).is_err());
}

#[test]
fn a_second_gait_like_the_first_runs_as_one_gait() {
    let physics = PhysicsConfig::default();
    let beta = std::f64::consts::FRAC_PI_2;
    let one = PairSetup::new(physics.clone(), beta).expect("a valid set-up");
    let two = PairSetup::with_other_gait(physics.clone(), beta, physics.gait).expect("valid");
    assert_eq!(two.duration, one.duration);
    for i in 0..2 {
        assert_eq!(
            two.run(5, i).expect("finite"),
            one.run(5, i).expect("finite")
        );
    }
}

#[test]
fn a_robot_of_its_own_body_is_built_of_it_and_robot_0s_body_runs_as_one() {
    let physics = PhysicsConfig::default();
    let beta = std::f64::consts::FRAC_PI_2;
    let one = PairSetup::new(physics.clone(), beta).expect("a valid set-up");
    let same = PairSetup::with_other_robot(physics.clone(), beta, (physics.gait, physics.robot))
        .expect("valid");
    assert_eq!(
        same.run(5, 0).expect("finite"),
        one.run(5, 0).expect("finite")
    );
    let short = Robot {
        joints: 8,
        ..Robot::real()
    };
    let two =
        PairSetup::with_other_robot(physics.clone(), beta, (physics.gait, short)).expect("valid");
    let crowd = two.crowd(5, 0).expect("valid");
    assert_eq!([crowd.shapes(0).len(), crowd.shapes(1).len()], [13, 9]);
    assert_eq!(two.body(1), short);
    assert!(
        (two.advance(1) - one.advance).abs() > 1e-3,
        "its own free advance: {} m against {} m",
        two.advance(1),
        one.advance
    );
    let none = Robot {
        joints: 0,
        ..physics.robot
    };
    let why =
        PairSetup::with_other_robot(physics, beta, (Gait::default(), none)).expect_err("no joints");
    assert!(why.to_string().contains("robot 1's gait and body"), "{why}");
}

#[test]
fn a_faster_robot_starts_behind_a_slower_one_touches_it_and_overtakes() {
    let physics = PhysicsConfig::default();
    let mut fast = physics.gait;
    fast.frequency *= 2.0;
    let setup = PairSetup::with_other_gait(physics.clone(), 0.0, fast).expect("valid");
    let dt = physics.integrator.dt;
    for i in 0..2 {
        let record = setup.run(1, i).expect("finite");
        assert!(record.contact > 0.0, "trial {i}: they never touched");
        assert!(
            !record.still_touching,
            "trial {i}: still touching at the end"
        );
        assert_eq!(record.first, FirstTouch::HeadOneOnBody, "trial {i}");
        let mut crowd = setup.crowd(1, i).expect("valid");
        assert!(crowd.head(1).y < crowd.head(0).y, "robot 1 starts behind");
        for _ in 0..(setup.duration / dt).ceil() as usize {
            crowd.step().expect("finite");
        }
        // Robot 1's head more than a body length ahead: it has passed.
        assert!(
            crowd.head(1).y > crowd.head(0).y + physics.robot.body_length(),
            "trial {i}: robot 1 ended at {:?}, robot 0 at {:?}",
            crowd.head(1),
            crowd.head(0)
        );
    }
    // Overtaking needs two gaits, and a faster robot behind.
    let why = PairSetup::new(physics.clone(), 0.0).expect_err("one gait at 0");
    assert!(why.to_string().contains("overtaking"), "{why}");
    let mut slow = physics.gait;
    slow.frequency /= 2.0;
    let why = PairSetup::with_other_gait(physics, 0.0, slow).expect_err("slower behind");
    assert!(why.to_string().contains("times as fast"), "{why}");
}

#[test]
fn reading_the_free_runs_changes_no_pair_trial() {
    let physics = PhysicsConfig::default();
    let dt = physics.integrator.dt;
    let mut fast = physics.gait;
    fast.frequency *= 2.0;
    let setups = [
        PairSetup::new(physics.clone(), std::f64::consts::FRAC_PI_2).expect("valid"),
        PairSetup::new(physics.clone(), std::f64::consts::PI).expect("valid"),
        PairSetup::with_other_gait(physics.clone(), 0.0, fast).expect("valid"),
        PairSetup::with_other_robot(
            physics.clone(),
            std::f64::consts::FRAC_PI_2,
            (physics.gait, Robot::real()),
        )
        .expect("valid"),
    ];
    let mut read_any = 0;
    for (setup, trials) in setups.iter().zip([6, 3, 2, 2]) {
        let steps = (setup.duration / dt).ceil() as usize;
        for index in 0..trials {
            let read = setup.run(4, index).expect("finite");
            let stepped = setup.run_stepped(4, index).expect("finite");
            let beta = setup.beta.to_degrees();
            assert_eq!(read.first, stepped.first, "{beta} degrees, trial {index}");
            assert_eq!(read.still_touching, stepped.still_touching);
            assert_eq!(read.starts, stepped.starts);
            for r in 0..2 {
                let turned = (read.theta[r] - stepped.theta[r]).abs();
                assert!(
                    turned < 1e-6,
                    "{beta} degrees, trial {index}: theta by {turned}"
                );
                assert!((read.tau_max[r] - stepped.tau_max[r]).abs() <= dt * 1.001);
            }
            assert!((read.contact - stepped.contact).abs() <= dt * 1.001);
            // It did read: the approach is taken up from the kept runs.
            let mut runs = setup
                .free_runs(4, index, steps)
                .expect("the ideal engine keeps them");
            let mut crowd = setup.crowd(4, index).expect("valid");
            let mut heads = [Vec::new(), Vec::new()];
            let approach = runs.approach(&mut crowd, &mut heads).expect("it fits");
            assert_eq!(crowd.steps() as usize, approach);
            assert_eq!(heads[0].len(), approach);
            read_any += usize::from(approach > 0);
        }
    }
    assert!(
        read_any >= 10,
        "most trials read their approach: {read_any} of 13"
    );
}
