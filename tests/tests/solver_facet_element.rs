//! Goal: hfdem's batched cohesive loop (`solver::cohesive::forces`: the
//! elastic fast path plus kernel batches) equals the kernel's six-node
//! facet element (`hfdem_kernel::element::facet`, through the CLI's
//! reference path `forces_reference`), element by element, through every
//! branch of the law (issue 18); the fused face loop is checked against
//! the batched one in `solver_face_assembly.rs`.
//!
//! Setup: the paper's specimen, Case 1 mesh (every interior facet
//! cohesive), seed 1; the same random node displacements in both copies,
//! scaled through 0.01 ... 2 x the mode I failure opening 2 G1c / sigma_0
//! and back to 0.01, so that elements go from elastic through softening
//! to failed; nodal and Gauss rules, the Table 1 penalty and the
//! size-scaled one, f64 and f32.
//!
//! Expected: in f64, the same damage and dissipated energy in every point
//! bit for bit, node forces to 1e-12 of the largest (the fast path's
//! closed form `K2 d + (K1 - K2)(d.n) n` rounds differently from the
//! kernel's frame), energies to 1e-12 relative, and node forces bit for
//! bit wherever an element left the fast path; in f32 (the loop forms
//! jumps in f64 before rounding, the element from rounded displacements)
//! forces to 2e-6 of the largest (measured: 3.8e-7 nodal, 5.0e-7 Gauss;
//! f64: 3.4e-16) and the same failed elements but 1 %.

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh};
use hfdem::scene::{Integration, PenaltyModel, Scene};
use hfdem::solver::Model;
use hfdem::solver::cohesive::{NodeForces, PointLaw, forces, forces_reference};
use hfdem_kernel::Real;
use hfdem_kernel::nalgebra::Scalar;
use hfdem_tests::field::unit_field;

fn model(integration: Integration, penalty: PenaltyModel) -> Model {
    let mut scene = Scene::default();
    scene.cohesive.integration = integration;
    scene.cohesive.penalty = penalty;
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    build_model(&scene, &cmesh).unwrap().model
}

/// Runs the displacement sequence on two copies; returns the number of
/// elements failed at the end and the largest force difference relative
/// to the largest force.
fn compare<T: Real + Scalar>(mut batched: Model<T>, bitwise: bool) -> (usize, f64) {
    let mut element = batched.clone();
    let law = batched.law;
    let failure = 2.0 * 0.04 / 440.0;
    let r = unit_field(batched.x0.len(), 0x5eed_f00d);
    let n = batched.x0.len();
    let mut worst = 0.0f64;
    for scale in [0.01, 0.05, 0.2, 0.5, 1.0, 2.0, 0.01] {
        let u: Vec<[f64; 3]> = r.iter().map(|v| v.map(|c| c * scale * failure)).collect();
        let was_elastic = batched.cohesive.elastic.clone();
        let mut fa = vec![[T::ZERO; 3]; n];
        let mut fb = vec![[T::ZERO; 3]; n];
        let (ea, ca) = forces(
            PointLaw::Intrinsic(&law),
            batched.cohesive.chunk(),
            &u,
            NodeForces {
                f: &mut fa,
                offset: 0,
            },
            true,
        );
        let (eb, cb) = forces_reference(
            &law,
            element.cohesive.chunk(),
            &u,
            NodeForces {
                f: &mut fb,
                offset: 0,
            },
            true,
        );
        assert_eq!(ca.rejected, cb.rejected, "scale {scale}");
        assert_eq!(ea.damaged_closed, eb.damaged_closed, "scale {scale}");
        let fmax = fb.iter().flatten().fold(0.0f64, |a, b| a.max(b.to_f64().abs()));
        let diff = fa
            .iter()
            .flatten()
            .zip(fb.iter().flatten())
            .fold(0.0f64, |a, (x, y)| a.max((x.to_f64() - y.to_f64()).abs()));
        worst = worst.max(diff / fmax);
        if bitwise {
            for (x, y, name) in [
                (ea.elastic, eb.elastic, "elastic"),
                (ea.dissipated, eb.dissipated, "dissipated"),
            ] {
                assert!(
                    (x - y).abs() <= 1e-12 * y.abs().max(1e-300),
                    "scale {scale}: {name} {x} against {y}"
                );
            }
            let c = &batched.cohesive;
            for e in 0..c.len() {
                for g in 0..3 {
                    let (a, b) = (c.state[3 * e + g], element.cohesive.state[3 * e + g]);
                    assert_eq!(
                        a.damage.to_f64().to_bits(),
                        b.damage.to_f64().to_bits(),
                        "scale {scale}: element {e}"
                    );
                    assert_eq!(
                        a.dissipated.to_f64().to_bits(),
                        b.dissipated.to_f64().to_bits(),
                        "scale {scale}: element {e}"
                    );
                }
            }
            // Nodes whose every element left the fast path: bitwise.
            let mut slow_only = vec![true; n];
            for (e, nodes) in c.nodes.iter().enumerate() {
                if was_elastic[e] && !(c.state[3 * e].damage.to_f64() > 0.0) {
                    for k in nodes {
                        slow_only[*k as usize] = false;
                    }
                }
            }
            let exact = (0..n)
                .filter(|&i| slow_only[i])
                .all(|i| (0..3).all(|d| fa[i][d].to_f64().to_bits() == fb[i][d].to_f64().to_bits()));
            assert!(exact, "scale {scale}: a node off the fast path differs");
        }
    }
    let failed = (0..batched.cohesive.len())
        .filter(|e| batched.cohesive.failed(*e))
        .count();
    let failed_ref = (0..element.cohesive.len())
        .filter(|e| element.cohesive.failed(*e))
        .count();
    assert!(
        failed.abs_diff(failed_ref) <= failed / 100,
        "{failed} against {failed_ref} failed"
    );
    (failed, worst)
}

#[test]
fn batched_loop_equals_facet_element_f64() {
    for integration in [Integration::Nodal, Integration::Gauss] {
        for penalty in [PenaltyModel::Table, PenaltyModel::Scaled] {
            let (failed, worst) = compare(model(integration, penalty), true);
            assert!(failed > 100, "{integration:?} {penalty:?}: {failed} failed");
            assert!(
                worst <= 1e-12,
                "{integration:?} {penalty:?}: forces differ by {worst:e} of the largest"
            );
        }
    }
}

#[test]
fn batched_loop_equals_facet_element_f32() {
    for integration in [Integration::Nodal, Integration::Gauss] {
        let (failed, worst) = compare(
            model(integration, PenaltyModel::Table).cast::<f32>().unwrap(),
            false,
        );
        assert!(failed > 100, "{integration:?}: {failed} failed");
        assert!(
            worst <= 2e-6,
            "{integration:?}: forces differ by {worst:e} of the largest"
        );
    }
}
