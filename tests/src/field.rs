//! Reproducible node-displacement fields for the assembly tests.

/// `n` vectors with components uniform in [-1, 1), from a 64-bit linear
/// congruential stream started at `seed` (the same on every platform).
pub fn unit_field(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut state = seed;
    let mut unit = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n).map(|_| [unit(), unit(), unit()]).collect()
}
