//! The default step against a fine reference step, on a fixed set of trials
//! (`docs/physics.md`, "Accuracy against a fine step").
//!
//! `data/accuracy_reference.json` holds 40 single-post trials from seed 1 (their head starts
//! and their measures) run at dt = 1/1000 s, written by
//! `WRITE=tests/data/accuracy_reference.json cargo run --release -p sim --example accuracy -- 40`.
//! Each trial is run here at the default step from the same start and compared with it.

use sim::PhysicsConfig;
use sim::experiment::accuracy::{Accuracy, Figures};
use sim::experiment::trial::Setup;
use sim::glam::DVec2;

#[test]
fn the_default_step_keeps_the_fixed_trials_as_near_the_fine_step_as_it_was() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/accuracy_reference.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let reference: Vec<(DVec2, Option<Figures>)> = serde_json::from_str(&text).expect("JSON");
    assert_eq!(reference.len(), 40);
    let setup = Setup::new(PhysicsConfig::default(), 120.0).expect("default set-up");
    let ours: Vec<Option<Figures>> = reference
        .iter()
        .enumerate()
        .map(|(k, (start, _))| Figures::of_record(&setup.run(k as u64, *start)))
        .collect();
    let theirs: Vec<Option<Figures>> = reference.iter().map(|(_, f)| *f).collect();
    let a = Accuracy::compare(&ours, &theirs, setup.physics.integrator.dt);
    // On this set: median 0.28 degrees, 95th percentile 1.27, every class the same. The
    // bound asks 0.3 and 1: the median meets it, the 95th percentile does not at the default
    // step (docs/physics.md says by how much, and what a finer step gives). This holds the
    // step's error where it is, so that no change to the integration makes it worse.
    assert_eq!(a.unmatched, 0, "{a:?}");
    assert!(a.theta_median_deg <= 0.3, "{a:?}");
    assert!(a.theta_p95_deg <= 1.3, "{a:?}");
    assert_eq!(a.same_class, 1.0, "{a:?}");
}
