//! Verification helpers shared by the tests in `tests/tests/` and by the
//! fuzz targets in `fuzz/` (so that the corpus replay on stable checks the
//! same invariants as the fuzzer).

pub mod c_program;
pub mod field;
pub mod invariants;
pub mod loop_input;
pub mod scene_input;
