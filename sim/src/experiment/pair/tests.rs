//! Pair trials: they repeat bit for bit (and their fingerprint with them), a robot that meets
//! nothing goes straight on, and a pair that meets is turned.

use super::{FirstTouch, PairSetup};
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
