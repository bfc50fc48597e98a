//! Goal: run every input of the checked-in fuzz corpus through the same
//! invariant checks as the fuzz targets, on stable, so CI exercises them
//! even where cargo-fuzz is not installed.
//!
//! Setup: `fuzz/corpus/<target>/*`; the checks live in
//! `hfdem_tests::invariants` and are shared with `fuzz/fuzz_targets/`.
//! Expected: no invariant violation (a violation panics and fails the test,
//! naming the input file).

use std::path::Path;

fn replay(target: &str, check: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "empty corpus {}", dir.display());
    for file in files {
        let data = std::fs::read(&file).unwrap();
        let run = std::panic::catch_unwind(|| check(&data));
        assert!(run.is_ok(), "invariant broken by corpus input {}", file.display());
    }
}

#[test]
fn damage_monotone_corpus_replays() {
    replay("damage_monotone", hfdem_tests::invariants::damage_monotone);
}

#[test]
fn sampler_corpus_replays() {
    replay("sampler", hfdem_tests::invariants::sampler);
}

#[test]
fn extrinsic_law_corpus_replays() {
    replay("extrinsic_law", hfdem_tests::invariants::extrinsic_law);
}

#[test]
fn scene_file_corpus_replays() {
    replay("scene_file", hfdem_tests::scene_input::scene_file);
}

#[test]
fn explicit_loop_corpus_replays() {
    replay("explicit_loop", hfdem_tests::loop_input::explicit_loop);
}
