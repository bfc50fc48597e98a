//! Goal: the C ABI (`kernel/include/hfdem.h`, `libhfdem_capi.a`) gives bit
//! for bit the results of the Rust `integrate_block`, called from a real C
//! program, in both array layouts and both precisions.
//!
//! Setup: one block of 4 points integrated over 48 steps, openings integer
//! multiples of h = 2^-20 mm (so that a host accumulating increments, as
//! the VUMAT shim does, gets exactly the same totals); Table 1 law with the
//! shear defaults of docs/theory.md#material-table-1-and-shear-defaults, linear softening.
//! - point 0: mode I, strength 440 MPa: load to 60 h (damaged, onset at
//!   about 10 h), unload to 24 h, close to -12 h, reload to 240 h (failed,
//!   delta_c = 2 G1c / sigma_0 is about 191 h), hold;
//! - point 1: the same at 380 MPa;
//! - point 2: mixed mode (d1, d2, d3) = (2, 1, -1) p with the same path p
//!   (a closing with shear, then mixed-mode failure);
//! - point 3: shear d2 = p under a constant closing d1 = -8 h, 400 MPa.
//!
//! Expected: `tests/reference/capi_histories.tsv` holds the Rust f64
//! results (bit patterns); the Rust kernel reproduces it exactly
//! (`HFDEM_BLESS=1` rewrites it), and so do the C program
//! `tests/c/capi_histories.c` (point-fastest and component-fastest layouts,
//! in-place state) and the Fortran VUMAT driver of `kernel/fortran/`. The
//! C program's f32 run equals the Rust f32 `integrate_block`.

use std::path::PathBuf;

use hfdem_tests::c_program::compile_and_run;

use hfdem_kernel::{
    BlockInput, BlockOutput, CohesiveLaw, CohesiveState, LawParams, Opening, Real, Softening, Traction,
    integrate_block,
};

const NP: usize = 4;
const STEPS: usize = 48;
/// Opening unit h = 2^-20 mm.
const H: f64 = 1.0 / 1_048_576.0;
const STRENGTH: [f64; NP] = [440.0, 380.0, 440.0, 400.0];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The load path p(step) in units of h: 0 -> 60 -> 24 -> -12 -> 0 -> 240, hold.
fn path(step: usize) -> i64 {
    let s = step as i64;
    match s {
        0..=12 => 5 * s,
        13..=18 => 60 - 6 * (s - 12),
        19..=24 => 24 - 6 * (s - 18),
        25..=30 => -12 + 2 * (s - 24),
        31..=42 => 20 * (s - 30),
        _ => 240,
    }
}

fn opening(step: usize, point: usize) -> Opening<f64> {
    let p = path(step);
    let (n, s1, s2) = match point {
        0 | 1 => (p, 0, 0),
        2 => (2 * p, p, -p),
        _ => (-8, p, 0),
    };
    Opening {
        normal: n as f64 * H,
        shear1: s1 as f64 * H,
        shear2: s2 as f64 * H,
    }
}

/// One step of one point: the end-of-step traction, state and failure flag.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row<T> {
    traction: Traction<T>,
    state: CohesiveState<T>,
    failed: bool,
}

/// The Rust reference: `integrate_block` over the histories.
fn rust_histories<T: Real>() -> Vec<[Row<T>; NP]> {
    let law = CohesiveLaw::new(LawParams::PAPER.cast::<T>(), Softening::Linear).unwrap();
    let strength = STRENGTH.map(T::from_f64);
    let mut old = [CohesiveState::<T>::default(); NP];
    let mut rows = Vec::new();
    for step in 0..STEPS {
        let open: [Opening<T>; NP] = core::array::from_fn(|p| {
            let o = opening(step, p);
            Opening {
                normal: T::from_f64(o.normal),
                shear1: T::from_f64(o.shear1),
                shear2: T::from_f64(o.shear2),
            }
        });
        let mut new = [CohesiveState::default(); NP];
        let mut traction = [Traction::default(); NP];
        let input = BlockInput {
            strength: &strength,
            opening: &open,
            old: &old,
        };
        let report = integrate_block(
            &law,
            input,
            BlockOutput {
                new: &mut new,
                traction: &mut traction,
            },
        )
        .unwrap();
        assert!(report.all_ok());
        rows.push(core::array::from_fn(|p| Row {
            traction: traction[p],
            state: new[p],
            failed: new[p].is_failed(),
        }));
        old = new;
    }
    rows
}

fn hex(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

/// The reference file, fixed-width so that Fortran reads it with
/// `(I4,1X,I2,10(1X,Z16),1X,I1)`.
fn reference_text(rows: &[[Row<f64>; NP]]) -> String {
    let mut text = String::from(
        "# hfdem C ABI reference histories (tests/tests/capi_histories.rs; HFDEM_BLESS=1 regenerates).\n\
         # Law: props = 4.6e7 4.6e7 440 440 0.04 0.04 2 0 (K1 K2 sigma_0 tau_0 G1c Gsc gamma linear).\n\
         # Columns: step point, then IEEE-754 binary64 bit patterns of strength (MPa), opening d1 d2 d3 (mm),\n\
         # traction t1 t2 t3 (MPa), state delta_max (mm) D dissipated (N/mm); then the failure flag.\n",
    );
    for (step, row) in rows.iter().enumerate() {
        for (p, r) in row.iter().enumerate() {
            let o = opening(step, p);
            let values = [
                STRENGTH[p],
                o.normal,
                o.shear1,
                o.shear2,
                r.traction.normal,
                r.traction.shear1,
                r.traction.shear2,
                r.state.max_opening,
                r.state.damage,
                r.state.dissipated,
            ];
            let cols: Vec<String> = values.iter().map(|&v| hex(v)).collect();
            text += &format!("{step:4} {p:2} {} {}\n", cols.join(" "), u8::from(r.failed));
        }
    }
    text
}

/// Parses C output lines `RUN step point t1 t2 t3 dmax D G failed` into
/// bit patterns.
fn c_rows(output: &str, run: &str) -> Vec<(usize, usize, [u64; 6], bool)> {
    output
        .lines()
        .filter(|l| l.starts_with(run))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            assert_eq!(f.len(), 10, "bad line {l}");
            let bits = core::array::from_fn(|i| u64::from_str_radix(f[3 + i], 16).unwrap());
            (f[1].parse().unwrap(), f[2].parse().unwrap(), bits, f[9] == "1")
        })
        .collect()
}

fn row_bits<T: Real>(r: &Row<T>, to_bits: fn(T) -> u64) -> [u64; 6] {
    let t = r.traction;
    let s = r.state;
    [
        t.normal,
        t.shear1,
        t.shear2,
        s.max_opening,
        s.damage,
        s.dissipated,
    ]
    .map(to_bits)
}

#[test]
fn rust_matches_reference_file_works() {
    let rows = rust_histories::<f64>();
    // The histories exercise what they claim to: damage, unloading, closing, failure.
    let last = rows[STEPS - 1];
    assert!(last.iter().all(|r| r.failed), "every point fails by the end");
    assert!(rows[12][0].state.damage > 0.0 && rows[12][0].state.damage < 1.0);
    assert!(rows[24][0].traction.normal < 0.0, "closing carries contact");
    assert!(rows[24][3].state.damage > 0.0, "shear under closing damages");
    let text = reference_text(&rows);
    let path = root().join("reference/capi_histories.tsv");
    if std::env::var_os("HFDEM_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        stored == text,
        "{} differs from the kernel; HFDEM_BLESS=1 regenerates it",
        path.display()
    );
}

#[test]
fn c_program_matches_rust_bitwise_works() {
    let reference = root().join("reference/capi_histories.tsv");
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("capi_c");
    let out = compile_and_run("capi_histories", &out_dir, &[&reference]);
    let checks: Vec<&str> = out.lines().filter(|l| l.starts_with("check ")).collect();
    assert!(checks.len() >= 12, "C status checks did not run:\n{out}");
    assert!(
        checks.iter().all(|l| l.ends_with(" ok")),
        "C status checks:\n{}",
        checks.join("\n")
    );
    let want64 = rust_histories::<f64>();
    for run in ["f64pf", "f64cf"] {
        let got = c_rows(&out, run);
        assert_eq!(got.len(), STEPS * NP, "{run}: row count");
        for (step, p, bits, failed) in got {
            let want = &want64[step][p];
            assert_eq!(bits, row_bits(want, f64::to_bits), "{run} step {step} point {p}");
            assert_eq!(failed, want.failed, "{run} step {step} point {p}: failure flag");
        }
    }
    let want32 = rust_histories::<f32>();
    let got = c_rows(&out, "f32cf");
    assert_eq!(got.len(), STEPS * NP, "f32cf: row count");
    for (step, p, bits, failed) in got {
        let want = &want32[step][p];
        assert_eq!(
            bits,
            row_bits(want, |x: f32| u64::from(x.to_bits())),
            "f32cf step {step} point {p}"
        );
        assert_eq!(failed, want.failed, "f32cf step {step} point {p}: failure flag");
    }
}
