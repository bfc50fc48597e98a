//! The checked-in C header `kernel/include/hfdem.h` equals the output of
//! cbindgen run on `kernel/src/ffi.rs` with `kernel/cbindgen.toml`.
//!
//! Goal: CI fails when the C ABI and its header disagree.
//! Expected: byte-for-byte equality. `HFDEM_BLESS=1 cargo test -p
//! hfdem-tests --test capi_header` rewrites the header after a deliberate
//! change of the ABI.

use std::path::PathBuf;

fn kernel_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kernel")
}

#[test]
fn header_matches_cbindgen_output_works() {
    let kernel = kernel_dir();
    let config =
        cbindgen::Config::from_file(kernel.join("cbindgen.toml")).expect("kernel/cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(kernel.join("src/ffi.rs"))
        .generate()
        .expect("cbindgen generates the header");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("header is UTF-8");
    let path = kernel.join("include/hfdem.h");
    if std::env::var_os("HFDEM_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("header written");
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        stored == fresh,
        "kernel/include/hfdem.h is stale: regenerate it with \
         `HFDEM_BLESS=1 cargo test -p hfdem-tests --test capi_header`"
    );
    for symbol in [
        "hfdem_law_init_f64",
        "hfdem_integrate_f32",
        "HfdemBlockF64",
        "HFDEM_NSTATEV 3",
    ] {
        assert!(fresh.contains(symbol), "header lacks {symbol}");
    }
}
