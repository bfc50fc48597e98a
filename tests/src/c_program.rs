//! Compiling and running the C programs of `tests/c/` against the C ABI
//! (`kernel/include/hfdem.h`, `libhfdem_capi.a`), as a host code would.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder of the verification crate (`tests/`).
pub fn tests_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `libhfdem_capi.a`: cargo builds the staticlib of the `hfdem-capi`
/// dev-dependency next to the running test binary (target/*/deps).
pub fn staticlib() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary has a path");
    let deps = exe.parent().expect("the test binary is in a folder");
    for dir in [deps, deps.parent().unwrap_or(deps)] {
        let lib = dir.join("libhfdem_capi.a");
        if lib.exists() {
            return lib;
        }
    }
    panic!(
        "libhfdem_capi.a not found next to {}: build it with `cargo build -p hfdem-capi`",
        exe.display()
    );
}

/// Compiles `tests/c/{name}.c` (C99, warnings as errors, no FP
/// contraction) into `out_dir` and runs it with `args`; returns its
/// standard output. Panics with the lines containing `FAIL` if it exits
/// non-zero. `CC` chooses the compiler (default `cc`).
pub fn compile_and_run(name: &str, out_dir: &Path, args: &[&Path]) -> String {
    std::fs::create_dir_all(out_dir).expect("output folder");
    let exe = out_dir.join(name);
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-ffp-contract=off",
            "-I",
        ])
        .arg(tests_dir().join("../kernel/include"))
        .arg(tests_dir().join(format!("c/{name}.c")))
        .arg(staticlib())
        .args(["-lpthread", "-ldl", "-lm", "-o"])
        .arg(&exe)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{cc}`: {e}"));
    assert!(status.success(), "C compilation of {name}.c failed");
    let run = Command::new(&exe)
        .args(args)
        .output()
        .expect("the C program runs");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(
        run.status.success(),
        "C program {name} failed:\n{}\n{}",
        String::from_utf8_lossy(&run.stderr),
        stdout
            .lines()
            .filter(|l| l.contains("FAIL"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    stdout
}
