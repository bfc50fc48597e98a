//! Goal: a host code calling `hfdem_facet_strengths` through the C ABI
//! gives its facets the strengths hfdem's CLI assigns (issue 18), and the
//! stable-step helper `hfdem_stable_step_*` equals the Rust
//! `CohesiveLaw::stable_step`.
//!
//! Setup: (1) the built-in scene on Case 1: its mesh, its cohesive
//! elements and the strengths `hfdem run` assigns them
//! (`run::facet_strengths`), against the C call on the same areas in
//! uneven chunks; (2) `tests/reference/capi_strengths.tsv`, rows of
//! (parameter set, seed, facet number, area, strength) from the Rust
//! `Weibull::facet_strengths` (`HFDEM_BLESS=1` rewrites it), read back by
//! the C program `tests/c/capi_strengths.c` (and the Fortran driver of
//! `kernel/fortran/`); (3) bad calls.
//!
//! Expected: bit-for-bit equality wherever the CLI keeps the sampled
//! strength, the CLI's clamp of the C value where it caps it; every C
//! check ok; `HFDEM_FAILED` with the offending field named and the output
//! untouched for bad input.

use core::ffi::{CStr, c_char};
use core::ptr::{null, null_mut};
use std::fmt::Write;
use std::path::PathBuf;

use hfdem::insertion::insert;
use hfdem::run::{facet_strengths, scene_mesh};
use hfdem::scene::Scene;
use hfdem_capi::*;
use hfdem_kernel::{CohesiveLaw, LawParams, MIN_STRENGTH_FRACTION, Softening, Weibull, WeibullParams};
use hfdem_tests::c_program::{compile_and_run, tests_dir};

const PAPER: [f64; 4] = [11.0, 440.0, 0.013, -11.0];
const SETS: [[f64; 4]; 2] = [PAPER, [11.0, 440.0, 0.013, 11.0]];

/// The C call; `Err(message)` on failure.
fn c_strengths(params: &[f64], seed: u64, first: u64, area: &[f64], out: &mut [f64]) -> Result<(), String> {
    assert!(out.len() >= area.len());
    let mut msg = [1 as c_char; 200];
    // SAFETY: `params` holds params.len() doubles, `area` and `out` at least area.len(), msg 200 bytes.
    let status = unsafe {
        hfdem_facet_strengths(
            params.as_ptr(),
            params.len() as i32,
            seed,
            first,
            area.as_ptr(),
            area.len(),
            out.as_mut_ptr(),
            msg.as_mut_ptr(),
            msg.len(),
        )
    };
    // SAFETY: the library NUL-terminates within the buffer.
    let text = unsafe { CStr::from_ptr(msg.as_ptr()) }
        .to_string_lossy()
        .into_owned();
    match status {
        HFDEM_OK if text.is_empty() => Ok(()),
        HFDEM_FAILED if !text.is_empty() => Err(text),
        _ => panic!("status {status} with message {text:?}"),
    }
}

#[test]
fn c_strengths_equal_what_run_assigns_works() {
    let mut scene = Scene::default();
    scene.mesh.case = 1;
    let mesh = scene_mesh(&scene).unwrap();
    let cmesh = insert(&mesh, &scene.cohesive.region).unwrap();
    let (law, assigned) = facet_strengths(&scene, &cmesh, &[]).unwrap();
    let areas = cmesh.areas();
    let n = areas.len();
    assert!(n > 1000, "a real mesh: {n} facets");
    let w = scene.weibull;
    let params = [w.modulus, w.scale, w.ref_area, w.area_modulus];
    let mut c = vec![0.0; n];
    // Uneven chunks, as a host partitioning its facets would call.
    for (lo, hi) in [(0, 1), (1, 97), (97, 1000), (1000, n)] {
        c_strengths(&params, scene.seed, lo as u64, &areas[lo..hi], &mut c[lo..hi]).unwrap();
    }
    let (hi, lo) = (law.strength_limit(), law.strength_limit() * MIN_STRENGTH_FRACTION);
    let mut capped = 0;
    for (e, (got, want)) in c.iter().zip(&assigned.strength).enumerate() {
        if (lo..=hi).contains(got) {
            assert_eq!(got.to_bits(), want.to_bits(), "facet {e}");
        } else {
            capped += 1;
            assert_eq!(got.clamp(lo, hi).to_bits(), want.to_bits(), "facet {e} (capped)");
        }
    }
    assert_eq!(capped, assigned.capped);
    let range = c
        .iter()
        .fold([f64::INFINITY, 0.0f64], |r, s| [r[0].min(*s), r[1].max(*s)]);
    assert_eq!(range, assigned.range);
}

/// The reference rows: both parameter sets, two seeds, consecutive facet
/// numbers from 0 and from 1e6, and two far ones, over areas of 1e-4 to
/// 0.05 mm^2.
fn reference_text() -> String {
    const AREAS: [f64; 8] = [0.013, 0.012_68, 0.004_5, 0.002, 0.03, 0.05, 1e-4, 0.008_9];
    let mut text = String::from("# set seed first area_bits strength_bits (tests/tests/capi_strengths.rs)\n");
    for (set, params) in SETS.iter().enumerate() {
        let w = Weibull::new(WeibullParams {
            modulus: params[0],
            scale: params[1],
            ref_area: params[2],
            area_modulus: params[3],
        })
        .unwrap();
        for seed in [1u64, 2023] {
            let firsts = (0..12u64)
                .chain(1_000_000..1_000_006)
                .chain([1 << 40, u64::MAX - 1]);
            for (k, first) in firsts.enumerate() {
                let a = AREAS[(k + set) % AREAS.len()];
                let mut s = [0.0];
                w.facet_strengths(seed, first, &[a], &mut s).unwrap();
                // Fixed columns, for Fortran's formatted read.
                writeln!(
                    text,
                    "{set} {seed:>20} {first:>20} {:016x} {:016x}",
                    a.to_bits(),
                    s[0].to_bits()
                )
                .unwrap();
            }
        }
    }
    text
}

#[test]
fn reference_file_matches_kernel_works() {
    let text = reference_text();
    let path = tests_dir().join("reference/capi_strengths.tsv");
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
fn c_program_matches_reference_works() {
    let reference = tests_dir().join("reference/capi_strengths.tsv");
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("capi_c");
    let out = compile_and_run("capi_strengths", &out_dir, &[&reference]);
    let checks: Vec<&str> = out.lines().filter(|l| l.starts_with("check ")).collect();
    assert!(checks.len() >= 12, "C checks did not run:\n{out}");
    assert!(checks.iter().all(|l| l.ends_with(" ok")), "C checks:\n{out}");
    assert!(
        out.lines().last().is_some_and(|l| l.ends_with(" 0 failed")),
        "{out}"
    );
}

#[test]
fn bad_input_is_named_and_writes_nothing_works() {
    let areas: Vec<f64> = (0..200).map(|i| 0.01 + 1e-5 * f64::from(i)).collect();
    let mut out = vec![-7.0; 200];
    // A bad area in the second chunk of the checking pass (64 per chunk).
    let mut bad = areas.clone();
    bad[100] = f64::NAN;
    let err = c_strengths(&PAPER, 1, 0, &bad, &mut out).unwrap_err();
    assert!(err.contains("area[100]"), "{err}");
    bad[100] = -0.01;
    let err = c_strengths(&PAPER, 1, 0, &bad, &mut out).unwrap_err();
    assert!(err.contains("area[100]"), "{err}");
    assert!(out.iter().all(|s| *s == -7.0), "nothing written on failure");
    for (k, name) in ["params[0]", "params[1]", "params[2]", "params[3]"]
        .iter()
        .enumerate()
    {
        let mut p = PAPER;
        p[k] = if k == 3 { 0.0 } else { -1.0 };
        let err = c_strengths(&p, 1, 0, &areas, &mut out).unwrap_err();
        assert!(err.contains(name), "{err}");
    }
    let err = c_strengths(&PAPER[..3], 1, 0, &areas, &mut out).unwrap_err();
    assert!(err.contains("nparams"), "{err}");
    let err = c_strengths(&PAPER, 1, u64::MAX - 10, &areas, &mut out).unwrap_err();
    assert!(err.contains("overflow"), "{err}");
    assert!(out.iter().all(|s| *s == -7.0), "nothing written on failure");
    // Null arrays with n > 0, and an empty call.
    // SAFETY: null pointers are documented inputs; no array is read for n = 0.
    let status =
        unsafe { hfdem_facet_strengths(PAPER.as_ptr(), 4, 1, 0, null(), 3, null_mut(), null_mut(), 0) };
    assert_eq!(status, HFDEM_FAILED);
    // SAFETY: as above.
    let status =
        unsafe { hfdem_facet_strengths(PAPER.as_ptr(), 4, 1, 0, null(), 0, null_mut(), null_mut(), 0) };
    assert_eq!(status, HFDEM_OK);
    c_strengths(&PAPER, 1, 0, &areas, &mut out).unwrap();
    assert!(out.iter().all(|s| s.is_finite() && *s > 0.0));
}

#[test]
fn stable_step_equals_rust_works() {
    let props = [4.6e7, 1.5e8, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0];
    let mut law = HfdemLawF64 {
        props: [0.0; 8],
        tag: 0,
        reserved: 0,
    };
    // SAFETY: 8 props, law writable, no message.
    assert_eq!(
        unsafe { hfdem_law_init_f64(&mut law, props.as_ptr(), 8, null_mut(), 0) },
        HFDEM_OK
    );
    let rust = CohesiveLaw::new(
        LawParams {
            shear_stiffness: 1.5e8,
            ..LawParams::PAPER
        },
        Softening::Linear,
    )
    .unwrap();
    for d in [0.0, 0.25, 0.69, 0.7, 1.0] {
        for (m1, m2) in [(1e-10, 1e-10), (2e-10, 7e-9), (1e-12, 1e30)] {
            // SAFETY: `law` was initialised above.
            let c = unsafe { hfdem_stable_step_f64(&law, d, m1, m2) };
            assert_eq!(
                c.to_bits(),
                rust.stable_step(d, m1, m2).unwrap().to_bits(),
                "D {d}"
            );
        }
    }
    // The shear branch governs below D = 1 - K1/K2 (about 0.69).
    // SAFETY: as above.
    let (a, b) = unsafe {
        (
            hfdem_stable_step_f64(&law, 0.0, 1e-10, 1e-10),
            hfdem_stable_step_f64(&law, 1.0, 1e-10, 1e-10),
        )
    };
    assert!((b / a - (1.5e8f64 / 4.6e7).sqrt()).abs() < 1e-12, "{a} {b}");
    // SAFETY: a null law is a documented input.
    assert!(unsafe { hfdem_stable_step_f64(null(), 0.0, 1e-10, 1e-10) }.is_nan());
    // SAFETY: as above.
    assert!(unsafe { hfdem_stable_step_f64(&law, 0.0, 0.0, 1e-10) }.is_nan());
}
