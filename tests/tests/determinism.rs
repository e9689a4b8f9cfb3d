//! The same parameters give bit-identical trajectories: run against itself natively, and
//! against a golden hash that the wasm32 suite (`tests/tests/wasm.rs`) checks too.

use integration::{fingerprint, fingerprint_with};
use sim::physics::Engine;

/// The fingerprint of 600 steps (5 s) of the default single-post scene. Native and wasm32
/// must both produce it; if the physics changes on purpose, update it here and in `wasm.rs`.
pub const GOLDEN: u64 = 0xb815_06a3_ac2c_bdc7;

/// The same with the rapier engine.
pub const RAPIER_GOLDEN: u64 = 0x8032_445e_9181_4d0e;

#[test]
fn a_run_repeats_bit_for_bit() {
    let (a, contacts) = fingerprint(600);
    let (b, _) = fingerprint(600);
    assert_eq!(a, b);
    assert!(contacts > 0, "the scene should include a post contact");
}

#[test]
fn native_matches_the_golden_fingerprint() {
    let (hash, _) = fingerprint(600);
    assert_eq!(hash, GOLDEN, "native fingerprint is {hash:#x}");
}

#[test]
fn rapier_repeats_and_matches_its_golden_fingerprint() {
    let (a, contacts) = fingerprint_with(Engine::Rapier, 600);
    assert!(contacts > 0, "the scene should include a post contact");
    assert_eq!(a, fingerprint_with(Engine::Rapier, 600).0);
    assert_eq!(a, RAPIER_GOLDEN, "native rapier fingerprint is {a:#x}");
}

/// The records of four default trials (every measured angle, window and state). Native and
/// wasm32 must both produce it (`wasm.rs`).
pub const RECORDS_GOLDEN: u64 = 0x1c65_6047_a001_7ac1;

#[test]
fn native_records_match_the_golden_fingerprint() {
    let hash = integration::ensemble_fingerprint(4);
    assert_eq!(
        hash, RECORDS_GOLDEN,
        "native records fingerprint is {hash:#x}"
    );
}
