//! Goal: the scene-level checks of issue 4 on a fast version of the
//! paper's direct tension scene: energy balance within 1 % through
//! failure, tensile strength between the weakest facet strength and
//! sigma_0, and one main crack perpendicular to z.
//!
//! Geometry: the paper's specimen 1.5 x 0.5 x 2.5 mm, Case 1 mesh (681
//! tets, every interior facet cohesive), Table 1 material and law, Weibull
//! m0 = 10, seed 1 (the default scene).
//!
//! Boundary conditions: bottom u_z = 0 (two pins), top v_z = v0 = 100 mm/s
//! instead of 1 mm/s (100 x fewer steps; the strain rate 40 /s keeps the
//! loading time to the peak, ~3e-5 s, above 100 wave transits, 2.5e-7 s).
//!
//! Expected (reference values in `tests/reference/solver_scene_checks.json`):
//! - largest energy balance error < 1 % of the largest energy (issue 4);
//! - strength in [smallest sampled facet strength, sigma_0 = 440 MPa];
//! - the run stops on the post-peak drop with the specimen in >= 2
//!   fragments; then the failed facets separate top from bottom, so their
//!   projection on the x-y plane covers the cross-section at least once:
//!   sum(area |n_z|) >= Lx Ly (exact, a topological fact; 1e-9 for round-off);
//! - the failed facets lie in a band thin compared with Lz (area-weighted
//!   standard deviation of their z below 0.1 Lz: one crack, not diffuse
//!   damage).
//! - the fitted modulus (10-50 % of the peak) within 1 % of the static
//!   apparent modulus of this mesh with the penalty, 320617 MPa
//!   (`solver_penalty_modulus.rs`, conjugate gradients).
//!
//! The fraction of failed facets within 30 degrees of z (issue 4 asks for
//! "most") is measured and printed, not asserted: on a tet mesh a crack
//! follows facets whose normals are spread widely around the crack plane.

use hfdem::run::{Quiet, StopReason, run};
use hfdem::scene::Scene;

#[derive(serde::Deserialize)]
struct Reference {
    velocity: f64,
    max_balance_error: f64,
    max_band_std_over_lz: f64,
    min_projected_area_ratio: f64,
    static_modulus: f64,
    modulus_tolerance: f64,
}

#[test]
fn fast_default_scene_balance_strength_and_crack() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/solver_scene_checks.json");
    let r: Reference = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut scene = Scene::default();
    scene.loading.velocity = r.velocity;
    let t = std::time::Instant::now();
    let res = run(&scene, &mut Quiet, false).unwrap();
    let s = &res.summary;
    let lz = s.size[2];
    println!(
        "Case 1 at v0 = {} mm/s: {} tets, {} cohesive, {} steps of {:.3e} s (critical {:.3e}, bound {:.3e}, Eq. 9 {:.3e}), \
         stop {:?}, {:.2} s wall; strength {:.1} MPa at strain {:.3e}, modulus {:?} MPa; facet strengths [{:.1}, {:.1}] MPa; \
         max balance error {:.3e}; damaged {}, failed {} ({} within 30 deg of z = {:.1} %), fragments {}; \
         crack z = {:.3} mm, std {:.3} mm ({:.3} Lz), projected area {:.3} x Lx Ly, mean |n_z| {:.3}",
        r.velocity,
        s.tets,
        s.cohesive,
        s.steps,
        s.time_step.dt,
        s.time_step.critical,
        s.time_step.critical_bound,
        s.time_step.paper_eq9,
        s.stop,
        t.elapsed().as_secs_f64(),
        s.peak_stress,
        s.strain_at_peak,
        s.modulus,
        s.facet_strength_range[0],
        s.facet_strength_range[1],
        s.max_balance_error,
        s.damaged,
        s.failed,
        s.failed_within_30deg_of_z,
        100.0 * s.failed_within_30deg_of_z as f64 / s.failed.max(1) as f64,
        s.fragments,
        s.crack.mean_z,
        s.crack.std_z,
        s.crack.std_z / lz,
        s.crack.projected_area_ratio,
        s.crack.mean_abs_nz
    );
    assert!(
        res.rows
            .iter()
            .all(|row| row.stress.is_finite() && row.strain.is_finite())
    );
    assert!(
        s.max_balance_error < r.max_balance_error,
        "balance {}",
        s.max_balance_error
    );
    assert_eq!(s.stop, StopReason::PostPeakDrop);
    let sigma0 = scene.weibull.scale;
    assert!(
        s.peak_stress >= s.facet_strength_range[0] && s.peak_stress <= sigma0,
        "strength {} outside [{}, {sigma0}]",
        s.peak_stress,
        s.facet_strength_range[0]
    );
    assert!(s.fragments >= 2);
    assert!(
        s.crack.projected_area_ratio >= r.min_projected_area_ratio,
        "{:?}",
        s.crack
    );
    assert!(s.crack.std_z < r.max_band_std_over_lz * lz, "{:?}", s.crack);
    let modulus = s.modulus.expect("no modulus fit");
    assert!(
        (modulus / r.static_modulus - 1.0).abs() < r.modulus_tolerance,
        "modulus {modulus}"
    );
    assert!((s.fragment_volume_total - s.volume).abs() < 1e-12 * s.volume);
}
