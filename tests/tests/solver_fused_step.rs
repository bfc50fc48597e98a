//! Goal: `Model::forces_then_advance` (the face assembly's forces with
//! the node update fused into the same pass) is bitwise
//! `compute_forces(false)` followed by `advance`, on one thread and on
//! two, through damage and failure.
//!
//! Geometry: the paper's specimen, Case 2 mesh (3478 tets in 4 parts,
//! every interior facet cohesive), seed 1; f64 and f32.
//!
//! Loading: the run's boundary conditions (bottom u_z = 0 and two pins,
//! top driven at v_z), from random node displacements of 0.6 x the mode
//! I failure opening, so that some elements are on the slow path from
//! the first step (their tets are updated in the second pass), with the
//! top driven at 2e5 mm/s; 60 steps of 0.9 x the critical step.
//!
//! Expected: displacements, velocities, the forces of the top and bottom
//! nodes (the reactions the loop reads; a fused step stores no others
//! where a block's faces are all fast) and every point state bitwise
//! equal after every step; damaged and failed elements present.

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh, time_step};
use hfdem::scene::Scene;
use hfdem::solver::Model;
use hfdem_kernel::Real;
use hfdem_tests::field::unit_field;

fn field(n: usize) -> Vec<[f64; 3]> {
    unit_field(n, 0x2545_f491_4f6c_dd1d)
}

fn bits<T: Real>(m: &Model<T>) -> [Vec<u64>; 4] {
    [
        m.u.iter().flatten().map(|x| x.to_bits()).collect(),
        m.v.iter().flatten().map(|x| x.to_bits()).collect(),
        m.top
            .iter()
            .chain(&m.bottom)
            .flat_map(|i| m.force[*i as usize])
            .map(|x| x.to_f64().to_bits())
            .collect(),
        (0..m.cohesive.len())
            .map(|e| m.cohesive.damage(e).to_bits())
            .collect(),
    ]
}

/// `steps` of both, on `threads` threads; returns the damaged and failed
/// elements at the end.
fn check<T: Real>(mut separate: Model<T>, dt: f64, threads: usize, steps: usize) -> (usize, usize) {
    let scene = Scene::default();
    let failure = 2.0 * scene.cohesive.normal_toughness / scene.cohesive.normal_strength;
    // A band of random openings across the middle (slow path from the
    // start), nothing elsewhere (fast path until the top's motion
    // arrives).
    for ((u, x), r) in separate
        .u
        .iter_mut()
        .zip(&separate.x0)
        .zip(field(separate.x0.len()))
    {
        if (1.0..1.2).contains(&x[2]) {
            *u = r.map(|c| c * 0.6 * failure);
        }
    }
    let mut fused = separate.clone();
    let faces = fused
        .faces
        .as_ref()
        .expect("the fused step needs the face assembly");
    assert!(
        faces.keep_force.iter().any(|k| !k),
        "every block keeps its forces: the unstored path is not tested"
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        separate.compute_forces(false);
        for step in 0..steps {
            // Both at u(n+1), with the forces of u(n).
            separate.advance(dt, V_TOP);
            fused.forces_then_advance(dt, V_TOP);
            let names = ["displacements", "velocities", "forces", "damage"];
            for ((a, b), name) in bits(&separate).iter().zip(&bits(&fused)).zip(names) {
                assert!(a == b, "step {step}, {threads} threads: {name} differ");
            }
            separate.compute_forces(false);
        }
    });
    let damaged = (0..fused.cohesive.len())
        .filter(|e| fused.cohesive.damage(*e) > 0.0)
        .count();
    let failed = (0..fused.cohesive.len())
        .filter(|e| fused.cohesive.failed(*e))
        .count();
    (damaged, failed)
}

const V_TOP: f64 = 2e5;

fn case2() -> (Model, f64) {
    let mut scene = Scene::default();
    scene.mesh.case = 2;
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let model = build_model(&scene, &cmesh).unwrap().model;
    let dt = time_step(&scene, &model).dt;
    assert!(model.parts.len() >= 3, "{} parts", model.parts.len());
    (model, dt)
}

#[test]
fn fused_step_is_bitwise_the_separate_one_f64() {
    let (model, dt) = case2();
    for threads in [1, 2] {
        let (damaged, failed) = check(model.clone(), dt, threads, 60);
        println!("f64, {threads} threads: {damaged} damaged, {failed} failed");
        assert!(
            damaged > failed && failed > 0,
            "{damaged} damaged, {failed} failed"
        );
    }
}

#[test]
fn fused_step_is_bitwise_the_separate_one_f32() {
    let (model, dt) = case2();
    let (damaged, failed) = check(model.cast::<f32>().unwrap(), dt, 2, 60);
    println!("f32, 2 threads: {damaged} damaged, {failed} failed");
    assert!(
        damaged > failed && failed > 0,
        "{damaged} damaged, {failed} failed"
    );
}
