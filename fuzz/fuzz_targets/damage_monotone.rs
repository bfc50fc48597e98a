//! Arbitrary law parameters and opening histories through the batch API:
//! damage never decreases, no NaN, no panic (`hfdem_tests::invariants`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hfdem_tests::invariants::damage_monotone(data));
