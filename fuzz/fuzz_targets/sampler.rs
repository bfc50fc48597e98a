//! Arbitrary Weibull parameters and areas: an error or a finite positive
//! strength (`hfdem_tests::invariants`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hfdem_tests::invariants::sampler(data));
