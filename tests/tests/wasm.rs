//! wasm-bindgen-test suite, run in headless Chromium by `scripts/test`.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

/// Must equal `determinism.rs`'s `GOLDEN`: wasm32 steps the physics bit for bit as natively.
const GOLDEN: u64 = 0xb815_06a3_ac2c_bdc7;

/// Must equal `determinism.rs`'s `RAPIER_GOLDEN`.
const RAPIER_GOLDEN: u64 = 0x8032_445e_9181_4d0e;

#[wasm_bindgen_test]
fn wasm_matches_the_native_fingerprint() {
    let (hash, contacts) = integration::fingerprint(600);
    assert!(contacts > 0, "the scene should include a post contact");
    assert_eq!(hash, GOLDEN, "wasm fingerprint is {hash:#x}");
}

#[wasm_bindgen_test]
fn wasm_matches_the_native_rapier_fingerprint() {
    let (hash, _) = integration::fingerprint_with(sim::physics::Engine::Rapier, 600);
    assert_eq!(hash, RAPIER_GOLDEN, "wasm rapier fingerprint is {hash:#x}");
}

#[wasm_bindgen_test]
fn a_bad_config_is_an_error_in_the_browser_too() {
    let mut config = sim::PhysicsConfig::default();
    config.gait.frequency = -1.0;
    let result = sim::Simulation::new(config, integration::collision_start());
    assert!(result.is_err());
}

/// Must equal `determinism.rs`'s `RECORDS_GOLDEN`: the measured records match natively too.
const RECORDS_GOLDEN: u64 = 0x1c65_6047_a001_7ac1;

#[wasm_bindgen_test]
fn wasm_records_match_the_native_fingerprint() {
    let hash = integration::ensemble_fingerprint(4);
    assert_eq!(
        hash, RECORDS_GOLDEN,
        "wasm records fingerprint is {hash:#x}"
    );
}

/// Must equal `compliance.rs`'s `COMPLIANT_GOLDEN` and `COMPLIANT_RECORDS_GOLDEN`: the
/// compliant engine, its servo torques and its measured records are the same bits in wasm32.
const COMPLIANT_GOLDEN: u64 = 0xec7e_8e17_84b3_52e4;
const COMPLIANT_RECORDS_GOLDEN: u64 = 0x3365_d7f9_9534_2eba;

#[wasm_bindgen_test]
fn wasm_matches_the_native_compliant_goldens() {
    let (hash, contacts) = integration::fingerprint_of(integration::compliant_physics(), 1200);
    assert!(contacts > 0);
    assert_eq!(
        hash, COMPLIANT_GOLDEN,
        "wasm compliant fingerprint is {hash:#x}"
    );
    let records = integration::ensemble_fingerprint_of(integration::compliant_physics(), 4);
    assert_eq!(
        records, COMPLIANT_RECORDS_GOLDEN,
        "wasm compliant records fingerprint is {records:#x}"
    );
}

/// A post that slides and is tethered moves the same bits in wasm32 as natively
/// (`obstacles.rs`), and so measures the same.
#[wasm_bindgen_test]
fn wasm_matches_the_native_yielding_goldens() {
    integration::check_goldens(
        "wasm yielding",
        integration::yielding_physics,
        integration::YIELDING_GOLDENS,
    );
}

/// A box, a wall and an ellipse are met with the same bits in wasm32 as natively.
#[wasm_bindgen_test]
fn wasm_matches_the_native_shapes_goldens() {
    integration::check_goldens(
        "wasm shapes",
        integration::shapes_physics,
        integration::SHAPES_GOLDENS,
    );
}

/// Must equal `robots.rs`'s `PAIR_GOLDEN` and `CROWD_GOLDEN`: robots meet each other with the
/// same bits in wasm32 as natively.
const PAIR_GOLDEN: (u64, usize) = (0x059a_bcb5_9c11_a86a, 8);
const CROWD_GOLDEN: (u64, usize) = (0xc104_7349_9b65_1d5e, 104);

#[wasm_bindgen_test]
fn wasm_pair_and_crowd_match_the_native_goldens() {
    let pair = integration::pair_fingerprint(8);
    assert_eq!(
        pair, PAIR_GOLDEN,
        "wasm pair fingerprint is ({:#x}, {})",
        pair.0, pair.1
    );
    let crowd = integration::crowd_fingerprint(2_400);
    assert_eq!(
        crowd, CROWD_GOLDEN,
        "wasm crowd fingerprint is ({:#x}, {})",
        crowd.0, crowd.1
    );
}
