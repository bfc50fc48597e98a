//! Goal: the invariants of the fuzz target `fuzz/fuzz_targets/capi_block.rs`
//! (no write outside the arrays, refusals exactly where expected, bitwise
//! agreement with `CohesiveLaw::update`) hold on stable, without
//! cargo-fuzz: the target's `check` runs on 4000 seeded ChaCha inputs of
//! 0 to 600 bytes and on hand-made edge cases (empty input, all 0xff).
//! Expected: no panic.

#[path = "../../fuzz/fuzz_targets/capi_block.rs"]
mod capi_block;

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

#[test]
fn fuzz_target_invariants_hold_on_seeded_inputs_works() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x4846_4445_4d07);
    let mut data = vec![0u8; 600];
    for _ in 0..4000 {
        let len = (rng.next_u32() % 600) as usize;
        rng.fill_bytes(&mut data[..len]);
        capi_block::check(&data[..len]);
    }
    for edge in [vec![], vec![0xff; 600], vec![0; 600], vec![1; 600]] {
        capi_block::check(&edge);
    }
}
