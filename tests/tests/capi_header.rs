//! The checked-in C header `kernel/include/hfdem.h` equals the output of
//! cbindgen run on `kernel/src/ffi/mod.rs` with `kernel/cbindgen.toml`.
//! cbindgen follows the `mod` declarations of `mod.rs` into the other files
//! of `kernel/src/ffi/`, items before nested modules and the modules in
//! declaration order (so each file is read once: passing them all to
//! `with_src` would duplicate the functions).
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
        .with_src(kernel.join("src/ffi/mod.rs"))
        .generate()
        .expect("cbindgen generates the header");
    // Every file of the module was read (cbindgen lists them in a depfile).
    let depfile = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hfdem-header.d");
    bindings.generate_depfile(kernel.join("include/hfdem.h"), depfile.clone());
    let sources = std::fs::read_to_string(&depfile).expect("depfile written");
    for entry in std::fs::read_dir(kernel.join("src/ffi")).expect("kernel/src/ffi is a folder") {
        let file = entry
            .expect("folder entry")
            .path()
            .canonicalize()
            .expect("path resolves");
        if file.extension().is_some_and(|e| e == "rs") {
            let name = file.to_string_lossy().replace(' ', "\\ ");
            assert!(
                sources.contains(&name),
                "cbindgen did not read {}",
                file.display()
            );
        }
    }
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
