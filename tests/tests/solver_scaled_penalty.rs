//! Goal: the size-scaled penalty (`cohesive.penalty = "scaled"`, K1 = K2
//! = alpha E / h per element, docs/theory.md#size-scaled-penalty) reaches
//! every path of the solver with each element's own stiffness.
//!
//! Geometry: the paper's specimen, Case 2 mesh (3478 tets in parts, 6644
//! cohesive elements), seed 1; Case 1 for the run.
//!
//! Loading: the same random node displacements in the models compared,
//! scaled through 0.01 ... 2 x the mode I failure opening 2 G1c / sigma_0
//! (elastic, softening, failed), then back to 0.01.
//!
//! Expected:
//! - a uniform scale c on the table's law gives the forces, energies and
//!   damage of the law built with c K1, c K2 (to 1e-12 of the largest
//!   force, energies to 1e-12 relative), on the face assembly and on the
//!   element-by-element one; a scale of exactly 1 gives bitwise the
//!   table's results;
//! - with per-element scales (alpha = 50) the face assembly matches the
//!   element-by-element assembly (1e-12), so each face carries its own
//!   element's stiffness;
//! - a run reports alpha, the element heights and the penalties they gave
//!   (mean K1 = alpha E / h averaged over the elements, to 1e-12), takes
//!   a smaller stable step than the table's penalty on the same mesh (its
//!   penalties are stiffer there) and keeps its energy balance within 1 %;
//! - the scene refuses the scaled penalty with extrinsic insertion and a
//!   non-positive alpha, naming the field.

use hfdem::insertion::{CohesiveMesh, insert};
use hfdem::run::{Quiet, build_model, run, scene_mesh};
use hfdem::scaled_penalty::element_heights;
use hfdem::scene::{Insertion, PenaltyModel, Scene};
use hfdem::solver::{Model, ModelSpec};
use hfdem_kernel::CohesiveLaw;
use hfdem_tests::field::unit_field;

fn case2() -> (Scene, CohesiveMesh) {
    let mut scene = Scene::default();
    scene.mesh.case = 2;
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    (scene, cmesh)
}

/// The Case 2 model with the table's law times `factor` and `scale` on it.
fn model(scene: &Scene, cmesh: &CohesiveMesh, factor: f64, scale: &[f64]) -> Model {
    let mut params = scene.cohesive.params();
    params.normal_stiffness *= factor;
    params.shear_stiffness *= factor;
    let strength = vec![430.0; cmesh.cohesive.len()];
    let spec = ModelSpec {
        elastic: scene.elastic(),
        law: CohesiveLaw::new(params, scene.cohesive.softening()).unwrap(),
        strength: &strength,
        integration: scene.cohesive.integration.into(),
        scale,
    };
    Model::new(cmesh, spec).unwrap()
}

/// Drives `a` and `b` through the same displacements and checks forces
/// (`tol` of the largest), energies (`tol` relative) and damage; `exact`:
/// bitwise. Returns the elements failed at the end.
fn sweep(a: &mut Model, b: &mut Model, tol: f64, exact: bool) -> usize {
    let scene = Scene::default();
    let failure = 2.0 * scene.cohesive.normal_toughness / scene.cohesive.normal_strength;
    let r = unit_field(a.x0.len(), 0x2545_f491_4f6c_dd1d);
    for amplitude in [0.01, 0.05, 0.2, 0.5, 1.0, 2.0, 0.01] {
        for m in [&mut *a, &mut *b] {
            for (ui, r) in m.u.iter_mut().zip(&r) {
                *ui = r.map(|c| c * amplitude * failure);
            }
        }
        let (ea, ra) = a.compute_forces(true);
        let (eb, rb) = b.compute_forces(true);
        assert_eq!((ra, rb), (0, 0));
        if exact {
            assert!(a.force == b.force, "amplitude {amplitude}: forces differ");
            assert_eq!(ea, eb, "amplitude {amplitude}");
        }
        let fmax = b.force.iter().flatten().fold(0.0f64, |m, f| m.max(f.abs()));
        for (i, (x, y)) in a.force.iter().zip(&b.force).enumerate() {
            for d in 0..3 {
                assert!(
                    (x[d] - y[d]).abs() <= tol * fmax,
                    "amplitude {amplitude}: node {i} component {d}: {} against {} (largest {fmax})",
                    x[d],
                    y[d]
                );
            }
        }
        for (x, y, name) in [
            (ea.tets, eb.tets, "tets"),
            (ea.cohesive, eb.cohesive, "cohesive"),
            (ea.dissipated, eb.dissipated, "dissipated"),
        ] {
            assert!(
                (x - y).abs() <= tol * y.abs().max(1e-300),
                "amplitude {amplitude}: {name} {x} against {y}"
            );
        }
        for e in 0..a.cohesive.len() {
            let (x, y) = (a.cohesive.damage(e), b.cohesive.damage(e));
            assert!(
                (x - y).abs() <= 1e-9,
                "amplitude {amplitude}: element {e}: {x} against {y}"
            );
        }
    }
    (0..a.cohesive.len()).filter(|e| a.cohesive.failed(*e)).count()
}

#[test]
fn uniform_scale_is_the_law_with_scaled_penalties_works() {
    let (scene, cmesh) = case2();
    let n = cmesh.cohesive.len();
    for faces in [true, false] {
        let mut scaled = model(&scene, &cmesh, 1.0, &vec![3.0; n]);
        let mut stiff = model(&scene, &cmesh, 3.0, &[]);
        assert_eq!(scaled.faces.is_some(), stiff.faces.is_some());
        assert!(scaled.faces.is_some(), "Case 2 gets the face assembly");
        if !faces {
            scaled.faces = None;
            stiff.faces = None;
        }
        let failed = sweep(&mut scaled, &mut stiff, 1e-12, false);
        assert!(failed > 1000, "faces {faces}: {failed} failed");
        let mut one = model(&scene, &cmesh, 1.0, &vec![1.0; n]);
        let mut table = model(&scene, &cmesh, 1.0, &[]);
        if !faces {
            one.faces = None;
            table.faces = None;
        }
        sweep(&mut one, &mut table, 0.0, true);
    }
}

#[test]
fn faces_match_elements_with_scaled_penalties_works() {
    let (mut scene, cmesh) = case2();
    scene.cohesive.penalty = PenaltyModel::Scaled;
    let built = build_model(&scene, &cmesh).unwrap();
    let mut faces = built.model;
    assert!(faces.faces.is_some());
    let scale = &faces.cohesive.scale;
    let lo = scale.iter().fold(f64::INFINITY, |a, b| a.min(*b));
    let hi = scale.iter().fold(0.0f64, |a, b| a.max(*b));
    assert!(hi > 2.0 * lo, "scales {lo}..{hi} should vary across the mesh");
    let mut elements = faces.clone();
    elements.faces = None;
    let failed = sweep(&mut faces, &mut elements, 1e-12, false);
    assert!(failed > 1000, "{failed} failed");
}

#[test]
fn scaled_run_reports_its_penalty_and_keeps_its_balance_works() {
    let mut scene = Scene::default();
    scene.loading.velocity = 100.0;
    scene.output.vtu = false;
    let table = run(&scene, &mut Quiet, false).unwrap().summary;
    scene.cohesive.penalty = PenaltyModel::Scaled;
    scene.cohesive.penalty_alpha = 50.0;
    let scaled = run(&scene, &mut Quiet, false).unwrap().summary;
    assert!(table.penalty.is_none());
    let p = scaled.penalty.expect("a scaled run reports its penalty");
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let h = element_heights(&cmesh);
    let e = scene.material.youngs_modulus;
    let mean = h.iter().map(|h| 50.0 * e / h).sum::<f64>() / h.len() as f64;
    assert_eq!(p.alpha, 50.0);
    assert!(
        (p.normal_stiffness[1] / mean - 1.0).abs() < 1e-12,
        "{p:?} against {mean}"
    );
    assert!(p.height[0] > 0.0 && p.height[0] <= p.height[1] && p.height[1] <= p.height[2]);
    assert!(
        (p.table_over_mean - scene.cohesive.normal_stiffness / mean).abs() < 1e-12,
        "{p:?}"
    );
    // Case 1: alpha E / h is stiffer than the table's K1 on most elements.
    assert!(p.table_over_mean < 1.0, "{p:?}");
    assert!(
        scaled.time_step.critical < table.time_step.critical,
        "critical step {} (scaled) against {} (table)",
        scaled.time_step.critical,
        table.time_step.critical
    );
    assert!(
        scaled.max_balance_error < 0.01,
        "balance {}",
        scaled.max_balance_error
    );
    assert!(scaled.peak_stress > 300.0 && scaled.failed > 0, "{scaled:?}");
}

#[test]
fn scaled_penalty_is_refused_where_it_does_not_apply_works() {
    let mut scene = Scene::default();
    scene.cohesive.penalty = PenaltyModel::Scaled;
    scene.validate().unwrap();
    let mut x = scene.clone();
    x.cohesive.insertion = Insertion::Extrinsic;
    let e = x.validate().unwrap_err().to_string();
    assert!(e.contains("cohesive.penalty"), "{e}");
    for alpha in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut a = scene.clone();
        a.cohesive.penalty_alpha = alpha;
        let e = a.validate().unwrap_err().to_string();
        assert!(e.contains("cohesive.penalty_alpha"), "{alpha}: {e}");
    }
    // The table penalty ignores alpha (it is not read).
    let mut t = Scene::default();
    t.cohesive.penalty_alpha = -1.0;
    t.validate().unwrap();
}
