//! Posts that yield: a post too heavy to push, or held by a tether too stiff to stretch, is the
//! fixed post, trial by trial; a light or soft one changes the collision; and yielding posts
//! run only where they can (the ideal engine).

use integration::{ensemble_fingerprint_of, fingerprint_of, yielding_physics};
use sim::experiment::{Ensemble, Interaction, MapGrid, Plan, TrialRecord};
use sim::physics::Engine;
use sim::{Give, PhysicsConfig, Placement, Setup};

/// A post yielding every way at once (`yielding_physics`): the scene's steps, with where the
/// post is. `wasm.rs` checks the same goldens in wasm32.
pub const YIELDING_GOLDEN: u64 = 0x1c7c_06f7_e8d2_9aa8;
/// The same physics' first four records.
pub const YIELDING_RECORDS_GOLDEN: u64 = 0x701c_b52f_7052_2f79;

/// The paper's single post, yielding as `give` says.
fn physics(give: Option<Give>) -> PhysicsConfig {
    PhysicsConfig {
        give,
        ..PhysicsConfig::default()
    }
}

/// 24 grid trials of the paper's set-up with posts that yield as `give` says.
fn trials(give: Option<Give>) -> (Vec<TrialRecord>, Ensemble) {
    let setup = Setup::new(physics(give), 120.0).expect("set-up");
    let plan = Plan::new(setup, Placement::Grid, 3, 24);
    let mut ensemble = Ensemble::new(MapGrid::default());
    let records: Vec<TrialRecord> = plan
        .inputs()
        .map(|input| plan.setup.run(input.index, input.start))
        .collect();
    for r in &records {
        ensemble.add(r);
    }
    (records, ensemble)
}

/// Compares each trial's scattering angle with the fixed post's: returns the largest
/// difference in degrees, and how many trials touched the post.
fn against_fixed(give: Give, fixed: &[TrialRecord]) -> (f64, usize) {
    let (records, _) = trials(Some(give));
    let (mut worst, mut touched) = (0.0f64, 0);
    for (a, b) in records.iter().zip(fixed) {
        let (Ok(m), Ok(f)) = (&a.outcome, &b.outcome) else {
            assert_eq!(a.outcome.is_ok(), b.outcome.is_ok(), "trial {}", a.index);
            continue;
        };
        assert_eq!(m.interaction, f.interaction, "trial {}", a.index);
        touched += usize::from(m.interaction != Interaction::None);
        let (a, b) = (m, f);
        worst = worst.max((a.theta - b.theta).abs().to_degrees());
    }
    (worst, touched)
}

#[test]
fn a_post_too_heavy_to_push_or_too_stiffly_tethered_is_the_fixed_post() {
    let (fixed, fixed_ensemble) = trials(None);
    for (give, what) in [
        (Give::sliding(1e5, 0.5), "a 100 t sliding post"),
        (Give::tethered(1.0, 1e8, 1.0), "a post on a 1e8 N/m tether"),
    ] {
        let (worst, touched) = against_fixed(give, &fixed);
        assert!(touched >= 12, "{what}: {touched} of 24 trials touched it");
        assert!(
            worst < 0.01,
            "{what}: theta {worst} degrees from the fixed post's"
        );
    }
    // And a light, soft one is not.
    let (worst, _) = against_fixed(Give::tethered(0.05, 5.0, 0.5), &fixed);
    assert!(
        worst > 2.0,
        "a 50 g post on a 5 N/m tether: at most {worst} degrees off"
    );
    let stats = fixed_ensemble.statistics(PhysicsConfig::default().gait.omega(), 1);
    assert!(
        stats.used >= 20,
        "{} of 24 fixed trials measured",
        stats.used
    );
}

#[test]
fn posts_that_yield_run_in_the_ideal_engine_only() {
    let mut config = physics(Some(Give::sliding(0.2, 0.3)));
    config.validate().expect("ideal");
    config.integrator.engine = Engine::Compliant;
    let error = config.validate().expect_err("compliant").to_string();
    assert!(error.contains("ideal engine"), "{error}");
    config.integrator.engine = Engine::Ideal;
    config.give = Some(Give::sliding(-1.0, 0.3));
    let error = config.validate().expect_err("a negative mass").to_string();
    assert!(error.contains("give.mass"), "{error}");
}

#[test]
fn a_yielding_post_repeats_and_matches_its_goldens() {
    let (a, contacts) = fingerprint_of(yielding_physics(), 1200);
    assert!(contacts > 0, "the scene should include a post contact");
    assert_eq!(a, fingerprint_of(yielding_physics(), 1200).0);
    assert_eq!(a, YIELDING_GOLDEN, "native yielding fingerprint is {a:#x}");
    let records = ensemble_fingerprint_of(yielding_physics(), 4);
    assert_eq!(
        records, YIELDING_RECORDS_GOLDEN,
        "native yielding records fingerprint is {records:#x}"
    );
}
