//! Lengths of vectors with the machine's square root.
//!
//! rapier2d's `enhanced-determinism` turns on glam's `libm` feature for the whole build, so
//! glam's `length`, `distance` and `normalize` call `libm::sqrt`. Natively that is the
//! processor's instruction, but on wasm32 (stable Rust) it is libm's integer routine, which
//! took 18 % of a worker's trial (`docs/measurements.md`). `f64::sqrt` is wasm's `f64.sqrt`.
//! Both are IEEE 754's correctly rounded square root, so every result is the same bits.

use glam::DVec2;

/// `|v|`, as `v.length()`.
#[inline]
pub fn length(v: DVec2) -> f64 {
    v.dot(v).sqrt()
}

/// `|a - b|`, as `a.distance(b)`.
#[inline]
pub fn distance(a: DVec2, b: DVec2) -> f64 {
    length(a - b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::Stream;

    #[test]
    fn the_same_bits_as_glams_lengths() {
        let mut stream = Stream::new(7);
        for _ in 0..10_000 {
            let scale = libm::exp(40.0 * (stream.uniform() - 0.5));
            let v = DVec2::new(stream.normal(), stream.normal()) * scale;
            let w = DVec2::new(stream.normal(), stream.normal()) * scale;
            assert_eq!(length(v).to_bits(), v.length().to_bits());
            assert_eq!(distance(v, w).to_bits(), v.distance(w).to_bits());
        }
    }
}
