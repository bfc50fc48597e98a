//! Fuzz target: the whole explicit loop on tiny random models keeps its
//! invariants (damage never falls, no NaN, no instability, energy
//! balanced; `hfdem_tests::loop_input`).
//!
//! Run: `cargo fuzz run --sanitizer none explicit_loop fuzz/corpus/explicit_loop`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| hfdem_tests::loop_input::explicit_loop(data));
