//! Goal: the parallel-part assembly of the element-by-element path (own
//! elements into part slices, elements crossing parts through slots
//! gathered afterwards; the path of meshes that are not fully split)
//! gives the forces, energies and damage of a single-part model, to
//! round-off. The face assembly is switched off in both models here;
//! `solver_face_assembly.rs` checks it against this path.
//!
//! Geometry: the paper's specimen, Case 2 mesh (4 parts of about 870
//! tets; 402 of the 6644 cohesive elements cross parts), every interior
//! facet cohesive, seed 1.
//!
//! Loading: the same random node displacements in both models, scaled
//! through 0.01 ... 2 x the mode I failure opening 2 G1c / sigma_0, so
//! that the elements go from elastic through softening to failed (every
//! branch of the cohesive update, in the slots as in the part slices).
//!
//! Expected: node forces equal to 1e-12 of the largest, energies to
//! 1e-12 relative, and the same damage in every element. The orders of
//! the sums differ (parts, slots), so equality is to round-off, not
//! bitwise; a slot written for the wrong element fails it by O(1).

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh};
use hfdem::scene::Scene;
use hfdem::solver::{Model, ModelSpec};
use hfdem_tests::field::unit_field;

#[test]
fn parts_and_slots_match_one_part() {
    let mut scene = Scene::default();
    scene.mesh.case = 2;
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let mut parts = build_model(&scene, &cmesh).unwrap().model;
    assert!(parts.parts.len() >= 3, "{} parts", parts.parts.len());
    let crossing = parts.cohesive.len() - parts.cross_cohesive;
    assert!(crossing > 100, "{crossing} crossing elements");
    // The same strengths (already capped), in mesh order.
    let mut strength = vec![0.0; cmesh.cohesive.len()];
    for (e, s) in parts.cohesive.source.iter().enumerate() {
        strength[*s as usize] = parts.cohesive.strength[3 * e];
    }
    let spec = ModelSpec {
        elastic: scene.elastic(),
        law: parts.law,
        strength: &strength,
        integration: scene.cohesive.integration.into(),
        scale: &[],
    };
    let mut one = Model::with_part_tets(&cmesh, spec, usize::MAX).unwrap();
    assert!(parts.faces.is_some() && one.faces.is_some());
    parts.faces = None;
    one.faces = None;
    assert_eq!(one.parts.len(), 1);
    assert_eq!(one.cross_cohesive, one.cohesive.len());

    let failure = 2.0 * scene.cohesive.normal_toughness / scene.cohesive.normal_strength;
    let field = unit_field(one.x0.len(), 0x9e37_79b9_7f4a_7c15);
    let mut failed_seen = 0;
    for scale in [0.01, 0.05, 0.2, 0.5, 1.0, 2.0] {
        for m in [&mut parts, &mut one] {
            for (ui, r) in m.u.iter_mut().zip(&field) {
                *ui = r.map(|c| c * scale * failure);
            }
        }
        let (ea, ra) = parts.compute_forces(true);
        let (eb, rb) = one.compute_forces(true);
        assert_eq!(ra, rb);
        let fmax = one.force.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        for (i, (a, b)) in parts.force.iter().zip(&one.force).enumerate() {
            for d in 0..3 {
                assert!(
                    (a[d] - b[d]).abs() <= 1e-12 * fmax,
                    "scale {scale}: node {i} component {d}: {} against {}",
                    a[d],
                    b[d]
                );
            }
        }
        for (x, y, name) in [
            (ea.tets, eb.tets, "tets"),
            (ea.cohesive, eb.cohesive, "cohesive"),
            (ea.dissipated, eb.dissipated, "dissipated"),
        ] {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1e-300),
                "scale {scale}: {name} {x} against {y}"
            );
        }
        // Damage per element, matched through the mesh order.
        let mut damage_one = vec![0.0; cmesh.cohesive.len()];
        for (e, s) in one.cohesive.source.iter().enumerate() {
            damage_one[*s as usize] = one.cohesive.damage(e);
        }
        for (e, s) in parts.cohesive.source.iter().enumerate() {
            assert_eq!(
                parts.cohesive.damage(e),
                damage_one[*s as usize],
                "scale {scale}: element {s}"
            );
        }
        failed_seen = (0..one.cohesive.len())
            .filter(|e| one.cohesive.failed(*e))
            .count();
    }
    // The crossing elements went through damage and failure too.
    let crossing_failed = (parts.cross_cohesive..parts.cohesive.len())
        .filter(|e| parts.cohesive.failed(*e))
        .count();
    assert!(
        failed_seen > 1000 && crossing_failed > 50,
        "{failed_seen} failed, {crossing_failed} crossing"
    );
}
