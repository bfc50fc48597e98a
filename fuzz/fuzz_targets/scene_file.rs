//! Fuzz target: any scene text is refused with a message or starts a run
//! whose first steps stay finite (`hfdem_tests::scene_input`).
//!
//! Run: `cargo fuzz run --sanitizer none scene_file fuzz/corpus/scene_file`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| hfdem_tests::scene_input::scene_file(data));
