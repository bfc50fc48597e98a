//! Goal: `precision = "f32"` (f32 elements, cohesive points and forces;
//! f64 node displacements, velocities and sums, see
//! `hfdem::scene::Precision`) gives the f64 results of the direct
//! tension scene to within its round-off.
//!
//! Geometry: the paper's specimen 1.5 x 0.5 x 2.5 mm, Case 1 mesh (681
//! tets, every interior facet cohesive), Table 1 material and law, Weibull
//! m0 = 10, seed 1 (the default scene).
//!
//! Boundary conditions: bottom u_z = 0 (two pins), top v_z = v0 = 100 mm/s
//! (as `solver_scene_checks.rs`), stopped on the post-peak drop.
//!
//! Expected (tolerances in `tests/reference/solver_precision.json`), f32
//! against f64, with what was measured (`cargo test -p hfdem-tests
//! --release --test solver_precision -- --nocapture`):
//! - strength within 1e-4 relative. Measured 1.9e-6 (425.2595 against
//!   425.2603 MPa); at v0 = 10 mm/s, 7e-5 (421.990 against 421.960). The
//!   f32 round-off (~1e-6 of a strain) moves the load at which each facet
//!   reaches its onset, and so the peak, by that order.
//! - strain at the peak within one CSV row (`sigma_0/E / 400`, 2.5e-3 of
//!   the peak strain). Measured: the same row.
//! - fitted modulus within 1e-6 relative: the elastic response differs
//!   only by the f32 round-off of each tet's strain and stress (about
//!   1e-6, epsilon 6e-8 times the cancellation in `sum_a u_a grad N_a`),
//!   which the least-squares fit averages. Measured 4.2e-9.
//! - largest energy balance error below 1 % (the scene check) in both.
//!   Measured 0.106 % (f64) and 0.054 % (f32), both at the rows of the
//!   fragmentation after the peak, where the run is chaotic: perturbing
//!   v0 by 1e-8, 1e-7 and +-1e-6 relative in f64 (round-off of the f32
//!   size) moves that largest error to 0.109, 0.104, 0.087 and 0.078 %
//!   (`hfdem run --v0 100.0001`), so it is no measure of f32 round-off.
//! - every row's balance error up to the peak within 1e-6 of the f64 one:
//!   before the fragmentation the two runs follow the same path, and the
//!   balance differs only by the f32 round-off of the energies. Measured
//!   1.5e-7 (largest balance error to the peak 8.25e-5 in both). With the
//!   displacements stored in f32 as well, the largest balance error at
//!   v0 = 10 mm/s was 0.270 % against 0.008 %: the hazard that keeps them
//!   in f64.
//! - the final strain equal to `v0 t / Lz` within 1e-9 relative in both:
//!   no drift of the driven face (f64 accumulation of `dt v0`). Stored in
//!   f32, each step's increment `dt v0` (1.2e-7 mm here) would be rounded
//!   to a multiple of the f32 spacing of `u` near 3e-3 mm (2.3e-10 mm),
//!   the same way every step.
//! - failed facets within 1 (a facet at the edge of failing when the run
//!   stops can flip); dissipated energy within 2e-3 relative. Measured:
//!   26 and 26 failed; dissipation 3.9e-4 apart (at v0 = 10 mm/s, 2.6e-3,
//!   so this bound holds only for this scene).
//! - memory per tet lower in f32. Measured 1109 against 1613 bytes
//!   (with the face assembly's tables, `hfdem::solver::faces`).

use hfdem::run::{Quiet, RunResult, run};
use hfdem::scene::{Precision, Scene};

#[derive(serde::Deserialize)]
struct Reference {
    velocity: f64,
    strength_rel: f64,
    modulus_rel: f64,
    balance_abs_to_peak: f64,
    max_balance_error: f64,
    top_drift_rel: f64,
    failed_abs: usize,
    dissipated_rel: f64,
}

fn go(scene: &Scene, precision: Precision) -> (RunResult, f64) {
    let mut scene = scene.clone();
    scene.precision = precision;
    let t = std::time::Instant::now();
    let r = run(&scene, &mut Quiet, false).unwrap();
    (r, t.elapsed().as_secs_f64())
}

/// `|strain - v0 t / Lz| / strain` of the last row.
fn top_drift(r: &RunResult, v0: f64) -> f64 {
    let last = r.rows.last().unwrap();
    let expected = v0 * last.time / r.summary.size[2];
    (last.strain - expected).abs() / expected
}

/// Largest `|balance error f64 - balance error f32|` over the rows up to
/// the f64 run's peak stress (same rows in both: the output steps are the
/// same until the stop).
fn balance_gap_to_peak(d: &RunResult, s: &RunResult) -> f64 {
    let peak = d
        .rows
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.stress.total_cmp(&y.1.stress))
        .map(|(i, _)| i)
        .unwrap();
    let mut gap = 0.0f64;
    let mut compared = 0;
    for (x, y) in d.rows[..=peak].iter().zip(&s.rows) {
        assert_eq!(x.step, y.step, "rows of the two runs at different steps");
        if let (Some(ex), Some(ey)) = (x.energy, y.energy) {
            gap = gap.max((ex.balance_error - ey.balance_error).abs());
            compared += 1;
        }
    }
    assert!(compared > peak / 2, "energies at {compared} of {} rows", peak + 1);
    gap
}

#[test]
fn f32_matches_f64_on_the_fast_default_scene() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/solver_precision.json");
    let r: Reference = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut scene = Scene::default();
    scene.loading.velocity = r.velocity;
    let (d, td) = go(&scene, Precision::F64);
    let (s, ts) = go(&scene, Precision::F32);
    let (a, b) = (&d.summary, &s.summary);
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs();
    let modulus = (a.modulus.unwrap(), b.modulus.unwrap());
    let row_strain = scene.onset_strain() / scene.output.rows_per_onset_strain as f64;
    let drift = (top_drift(&d, r.velocity), top_drift(&s, r.velocity));
    println!(
        "Case 1 at v0 = {} mm/s, f64 / f32: strength {:.4} / {:.4} MPa (rel {:.2e}); strain at peak {:.5e} / {:.5e}; \
         modulus {:.2} / {:.2} MPa (rel {:.2e}); max balance error {:.4e} / {:.4e} (diff {:.2e}); \
         failed {} / {}, damaged {} / {}; dissipated {:.5e} / {:.5e} N mm (rel {:.2e}); top drift {:.2e} / {:.2e}; \
         steps {} / {}; {:.0} / {:.0} bytes per tet; wall {td:.2} / {ts:.2} s",
        r.velocity,
        a.peak_stress,
        b.peak_stress,
        rel(a.peak_stress, b.peak_stress),
        a.strain_at_peak,
        b.strain_at_peak,
        modulus.0,
        modulus.1,
        rel(modulus.0, modulus.1),
        a.max_balance_error,
        b.max_balance_error,
        (a.max_balance_error - b.max_balance_error).abs(),
        a.failed,
        b.failed,
        a.damaged,
        b.damaged,
        a.energy.dissipated,
        b.energy.dissipated,
        rel(a.energy.dissipated, b.energy.dissipated),
        drift.0,
        drift.1,
        a.steps,
        b.steps,
        a.memory_bytes as f64 / a.tets as f64,
        b.memory_bytes as f64 / b.tets as f64,
    );
    assert_eq!((a.precision, b.precision), (Precision::F64, Precision::F32));
    assert!(b.failed > 0, "no failure: the f32 slow path was not exercised");
    assert!(rel(a.peak_stress, b.peak_stress) <= r.strength_rel, "strength");
    assert!(
        (a.strain_at_peak - b.strain_at_peak).abs() <= row_strain * (1.0 + 1e-9),
        "strain at peak"
    );
    assert!(rel(modulus.0, modulus.1) <= r.modulus_rel, "modulus");
    assert!(b.max_balance_error < r.max_balance_error, "f32 balance");
    assert!(a.max_balance_error < r.max_balance_error, "f64 balance");
    let balance_to_peak = balance_gap_to_peak(&d, &s);
    println!("largest balance difference to the peak {balance_to_peak:.2e}");
    assert!(
        balance_to_peak <= r.balance_abs_to_peak,
        "balance against f64 to the peak"
    );
    assert!(
        drift.0 <= r.top_drift_rel && drift.1 <= r.top_drift_rel,
        "top drift {drift:?}"
    );
    assert!(a.failed.abs_diff(b.failed) <= r.failed_abs, "failed facets");
    assert!(
        rel(a.energy.dissipated, b.energy.dissipated) <= r.dissipated_rel,
        "dissipation"
    );
    assert_eq!(b.rejected_points, 0);
    assert!(b.memory_bytes < a.memory_bytes);
}
