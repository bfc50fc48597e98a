//! Arbitrary law parameters, facet strengths and opening histories through
//! the extrinsic law: damage monotone, traction finite and bounded,
//! dissipation non-decreasing and below max G(f), no panic
//! (`hfdem_tests::invariants::extrinsic_law`). Seed corpus
//! `fuzz/corpus/extrinsic_law`, written by `fuzz/scripts/extrinsic_law_seeds.py`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hfdem_tests::invariants::extrinsic_law(data));
