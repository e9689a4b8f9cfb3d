//! The compliant engine against known answers: very stiff servos give the ideal engine's free
//! run and post collisions; servos with no torque leave the body limp; and its records are the
//! same bits natively and in wasm32 (`wasm.rs` checks the same goldens).

use integration::{collision_start, compliant_physics, ensemble_fingerprint_of, fingerprint_of};
use sim::physics::Engine;
use sim::{PhysicsConfig, Placement, Plan, PostLayout, Servos, Setup, Simulation};

/// The fingerprint of 1200 steps (10 s) of the compliant scene ([`compliant_physics`]), torques
/// included. If the physics changes on purpose, update it here and in `wasm.rs`.
pub const COMPLIANT_GOLDEN: u64 = 0xec7e_8e17_84b3_52e4;

/// The records of four trials of the compliant scene.
pub const COMPLIANT_RECORDS_GOLDEN: u64 = 0x3365_d7f9_9534_2eba;

fn stiff(engine: Engine) -> PhysicsConfig {
    let mut config = PhysicsConfig::default();
    config.integrator.engine = engine;
    config.servos.stiffness = 1e4;
    config
}

/// At 10^4 N m/rad the servos track to a few microradians, and the compliant engine's
/// calibrating free run is the ideal engine's to 2 % (its shape follows the gait a step's
/// backward difference behind, not exactly), and so are its post collisions: the same
/// interaction class in at least 90 % of 40 trials and a median change of theta under 0.5°.
#[test]
fn very_stiff_servos_give_the_ideal_engines_runs() {
    let setups: Vec<Setup> = [Engine::Ideal, Engine::Compliant]
        .into_iter()
        .map(|e| Setup::new(stiff(e), 120.0).expect("valid"))
        .collect();
    let (ideal, compliant) = (&setups[0], &setups[1]);
    for (name, a, b) in [
        ("advance", ideal.advance, compliant.advance),
        (
            "lateral amplitude",
            ideal.lateral_amplitude,
            compliant.lateral_amplitude,
        ),
    ] {
        assert!((a - b).abs() < 0.02 * a, "{name}: ideal {a}, compliant {b}");
    }
    let trials = 40;
    let records: Vec<Vec<_>> = setups
        .iter()
        .map(|setup| {
            let plan = Plan::new(setup.clone(), Placement::Random, 1, trials);
            plan.indices().map(|i| plan.run(i).outcome).collect()
        })
        .collect();
    let (mut same, mut changes) = (0, Vec::new());
    for (a, b) in records[0].iter().zip(&records[1]) {
        if let (Ok(a), Ok(b)) = (a, b) {
            same += usize::from(a.interaction == b.interaction);
            changes.push((a.theta - b.theta).abs().to_degrees());
        }
    }
    changes.sort_by(f64::total_cmp);
    let median = changes[changes.len() / 2];
    assert!(
        same * 10 >= trials as usize * 9,
        "{same} of {trials} trials agree on the class"
    );
    assert!(median < 0.5, "median |change of theta| {median}°");
}

/// Twenty seconds of the free gait: with no torque at all the body lies still; the same stiff
/// servos without the limit take it half a metre and more.
#[test]
fn with_no_torque_the_body_is_limp_and_does_not_advance() {
    let advance = |limit: Option<f64>| {
        let mut config = PhysicsConfig {
            posts: PostLayout::None,
            ..Default::default()
        };
        config.integrator.engine = Engine::Compliant;
        config.servos.torque_limit = limit;
        let start = collision_start();
        let mut sim = Simulation::new(config, start).expect("valid");
        while sim.time() < 20.0 {
            sim.step().expect("finite");
        }
        assert!(
            sim.servo_torques()
                .iter()
                .all(|t| t.abs() <= limit.unwrap_or(f64::MAX))
        );
        sim.head().distance(start.head)
    };
    let (limp, driven) = (advance(Some(0.0)), advance(None));
    assert!(limp < 1e-3, "with no torque the head moved {limp} m");
    assert!(driven > 0.5, "with the servos it moved {driven} m");
}

/// No servo gives more than its limit at any step: weak motors (0.05 N m) and a tighter limit
/// on soft springs, at the post, 20 s each.
#[test]
fn no_servo_passes_its_limit_at_any_step() {
    for (stiffness, limit) in [(50.0, 0.05), (0.5, 0.03)] {
        let mut config = PhysicsConfig::default();
        config.integrator.engine = Engine::Compliant;
        config.servos.stiffness = stiffness;
        config.servos.torque_limit = Some(limit);
        let mut sim = Simulation::new(config, collision_start()).expect("valid");
        let mut at_limit = 0;
        while sim.time() < 20.0 {
            sim.step().expect("finite");
            for (j, tau) in sim.servo_torques().iter().enumerate() {
                assert!(
                    tau.abs() <= limit * (1.0 + 1e-9),
                    "k {stiffness}: joint {} gives {tau} N m at {} s",
                    j + 1,
                    sim.time()
                );
                at_limit += usize::from(tau.abs() > limit * 0.999);
            }
        }
        assert!(
            at_limit > 100,
            "k {stiffness}: the limit binds ({at_limit} servo steps)"
        );
    }
}

#[test]
fn compliant_runs_repeat_and_match_their_goldens() {
    let (a, contacts) = fingerprint_of(compliant_physics(), 1200);
    assert!(contacts > 0, "the scene should include a post contact");
    assert_eq!(a, fingerprint_of(compliant_physics(), 1200).0);
    assert_eq!(
        a, COMPLIANT_GOLDEN,
        "native compliant fingerprint is {a:#x}"
    );
    let records = ensemble_fingerprint_of(compliant_physics(), 4);
    assert_eq!(
        records, COMPLIANT_RECORDS_GOLDEN,
        "native compliant records fingerprint is {records:#x}"
    );
}

/// The presets are valid, and the compliant ones let the shape depart from the gait more than
/// the paper's: ten seconds of the free gait each.
#[test]
fn the_compliant_presets_track_the_gait_less_closely() {
    let rms = |servos: Servos| {
        let mut config = PhysicsConfig {
            posts: PostLayout::None,
            servos,
            ..Default::default()
        };
        config.integrator.engine = Engine::Compliant;
        let mut sim = Simulation::new(config, collision_start()).expect("a preset is valid");
        while sim.time() < 10.0 {
            sim.step().expect("finite");
        }
        sim.tracking().expect("tracked").rms
    };
    assert_eq!(Servos::default(), Servos::PAPER);
    let paper = rms(Servos::PAPER);
    assert!(
        paper < 0.1f64.to_radians(),
        "the paper's servos: {paper} rad"
    );
    for (name, servos) in [("soft", Servos::SOFT), ("weak", Servos::WEAK)] {
        let got = rms(servos);
        assert!(got > 10.0 * paper, "{name}: {got} rad against {paper}");
    }
}
