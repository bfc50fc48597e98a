//! Goal: the face assembly (each tet computes its own nodes' forces: its
//! internal force plus the fast-path pull of the cohesive elements on its
//! faces, the other elements once by their owner through slots) gives
//! the forces, energies and damage of the element-by-element assembly,
//! to round-off, through every branch of the cohesive law; and its SSE2
//! and AVX2 block loops give bitwise the same result.
//!
//! Geometry: the paper's specimen, Case 2 mesh (3478 tets in 4 parts,
//! 6644 cohesive elements, every interior facet), seed 1; f64 and f32.
//!
//! Loading: the same random node displacements in both models, scaled
//! through 0.01 ... 2 x the mode I failure opening 2 G1c / sigma_0 (from
//! elastic through softening to failed, so the fast path, the slow path
//! and the refresh of the fast-path limits all run), then back to 0.01
//! (failed elements stay on the slow path).
//!
//! Expected: node forces equal to 1e-12 of the largest in f64 (4e-6 in
//! f32: the two paths round the jumps differently), energies to 1e-12
//! (f32: 1e-5) relative, the same damage in every element; SSE2 against
//! AVX2: bitwise equal forces, energies, displacements and velocities, in
//! f64 and f32, with energies and in the fused step, at jumps that keep
//! every element on the fast path and at jumps that send them all to the
//! kernel. A face given the wrong partner, sign or stiffness fails the
//! comparison by O(1); an AVX2 gather that reads the wrong component
//! fails the bitwise one.

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh};
use hfdem::scene::Scene;
use hfdem::solver::Model;
use hfdem::solver::lanes::Isa;
use hfdem_kernel::Real;
use hfdem_tests::field::unit_field;

fn field(n: usize) -> Vec<[f64; 3]> {
    unit_field(n, 0x9e37_79b9_7f4a_7c15)
}

fn compare<T: Real>(faces: &mut Model<T>, tol_force: f64, tol_energy: f64) {
    let mut elements = faces.clone();
    elements.faces = None;
    let scene = Scene::default();
    let failure = 2.0 * scene.cohesive.normal_toughness / scene.cohesive.normal_strength;
    let r = field(faces.x0.len());
    let mut failed = 0;
    for scale in [0.01, 0.05, 0.2, 0.5, 1.0, 2.0, 0.01] {
        for m in [&mut *faces, &mut elements] {
            for (ui, r) in m.u.iter_mut().zip(&r) {
                *ui = r.map(|c| c * scale * failure);
            }
        }
        let (ea, ra) = faces.compute_forces(true);
        let (eb, rb) = elements.compute_forces(true);
        assert_eq!(ra, rb);
        let fmax = elements
            .force
            .iter()
            .flatten()
            .fold(0.0f64, |a, b| a.max(b.to_f64().abs()));
        for (i, (a, b)) in faces.force.iter().zip(&elements.force).enumerate() {
            for d in 0..3 {
                let (a, b) = (a[d].to_f64(), b[d].to_f64());
                assert!(
                    (a - b).abs() <= tol_force * fmax,
                    "scale {scale}: node {i} component {d}: {a} against {b} (largest {fmax})"
                );
            }
        }
        for (x, y, name) in [
            (ea.tets, eb.tets, "tets"),
            (ea.cohesive, eb.cohesive, "cohesive"),
            (ea.dissipated, eb.dissipated, "dissipated"),
        ] {
            assert!(
                (x - y).abs() <= tol_energy * y.abs().max(1e-300),
                "scale {scale}: {name} {x} against {y}"
            );
        }
        for e in 0..elements.cohesive.len() {
            assert_eq!(
                faces.cohesive.damage(e),
                elements.cohesive.damage(e),
                "scale {scale}: element {e}"
            );
        }
        failed = (0..faces.cohesive.len())
            .filter(|e| faces.cohesive.failed(*e))
            .count();
    }
    assert!(failed > 1000, "{failed} failed");
}

fn case2() -> Model {
    let mut scene = Scene::default();
    scene.mesh.case = 2;
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let model = build_model(&scene, &cmesh).unwrap().model;
    assert!(model.faces.is_some(), "a fully split mesh gets the face assembly");
    assert!(model.parts.len() >= 3, "{} parts", model.parts.len());
    model
}

#[test]
fn faces_match_elements_f64() {
    compare(&mut case2(), 1e-12, 1e-12);
}

#[test]
fn faces_match_elements_f32() {
    compare(&mut case2().cast::<f32>().unwrap(), 1e-6, 1e-6);
}

/// Steps `models` (one per ISA, the same state) three times, each a
/// force evaluation with energies, a node update, then a fused step, and
/// checks every model against the first bitwise.
fn isas_agree<T: Real>(models: &mut [Model<T>], isas: &[Isa]) {
    let bits = |m: &Model<T>| {
        let f: Vec<[f64; 3]> = m.force.iter().map(|f| f.map(T::to_f64)).collect();
        (f, m.u.clone(), m.v.clone())
    };
    for _ in 0..3 {
        let (first, rest) = models.split_first_mut().unwrap();
        let (ea, _) = first.compute_forces(true);
        for (m, isa) in rest.iter_mut().zip(&isas[1..]) {
            let (eb, _) = m.compute_forces(true);
            assert_eq!(ea, eb, "{isa:?}");
            assert!(bits(first) == bits(m), "{isa:?}");
        }
        for m in models.iter_mut() {
            m.advance(1e-9, 1.0);
            m.forces_then_advance(1e-9, 1.0);
        }
        let (first, rest) = models.split_first().unwrap();
        for (m, isa) in rest.iter().zip(&isas[1..]) {
            assert!(bits(first) == bits(m), "{isa:?}, fused step");
        }
    }
}

#[test]
fn sse2_and_avx2_loops_agree_bitwise() {
    let isas: Vec<Isa> = [Isa::Baseline, Isa::Avx2]
        .into_iter()
        .filter(|i| i.available())
        .collect();
    if isas.len() < 2 {
        eprintln!("only the baseline loop runs on this CPU");
        return;
    }
    let case2 = case2();
    let r = field(case2.x0.len());
    let scene = Scene::default();
    let failure = 2.0 * scene.cohesive.normal_toughness / scene.cohesive.normal_strength;
    fn with_isa<T: Real>(mut m: Model<T>, isa: Isa) -> Model<T> {
        m.faces.as_mut().unwrap().isa = isa;
        m
    }
    // Small jumps keep every element on the fast path, large ones send
    // them all to the kernel.
    for scale in [1e-4, 0.3] {
        let mut base = case2.clone();
        for (ui, r) in base.u.iter_mut().zip(&r) {
            *ui = r.map(|c| c * scale * failure);
        }
        let mut f64s: Vec<Model> = isas.iter().map(|i| with_isa(base.clone(), *i)).collect();
        isas_agree(&mut f64s, &isas);
        let f32 = base.cast::<f32>().unwrap();
        let mut f32s: Vec<Model<f32>> = isas.iter().map(|i| with_isa(f32.clone(), *i)).collect();
        isas_agree(&mut f32s, &isas);
    }
}
