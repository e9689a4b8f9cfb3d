//! Robots meeting robots, natively: a pair ensemble and a crowd repeat and match their goldens
//! (which `wasm.rs` checks in wasm32 too).

/// The first eight pair trials at 90 degrees: their records' fingerprint, and how many met.
pub const PAIR_GOLDEN: (u64, usize) = (0x059a_bcb5_9c11_a86a, 8);
/// A crowd of six, 2,400 steps: its heads' fingerprint, and the steps in which robots touched.
pub const CROWD_GOLDEN: (u64, usize) = (0xc104_7349_9b65_1d5e, 104);

#[test]
fn a_pair_ensemble_repeats_and_matches_its_golden() {
    let first = integration::pair_fingerprint(8);
    assert_eq!(integration::pair_fingerprint(8), first, "it repeats");
    assert!(first.1 > 0, "some pairs met");
    assert_eq!(
        first, PAIR_GOLDEN,
        "pair fingerprint is ({:#x}, {})",
        first.0, first.1
    );
}

#[test]
fn a_crowd_repeats_and_matches_its_golden() {
    let first = integration::crowd_fingerprint(2_400);
    assert_eq!(integration::crowd_fingerprint(2_400), first, "it repeats");
    assert!(first.1 > 0, "robots of the crowd met");
    assert_eq!(
        first, CROWD_GOLDEN,
        "crowd fingerprint is ({:#x}, {})",
        first.0, first.1
    );
}
