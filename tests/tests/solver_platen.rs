//! Goal: the rigid platen of issue 20 (`hfdem::solver::platen`) as a
//! contributor of a whole model: a block dropped on it rebounds with its
//! energy kept and its momentum reversed, a platen pressing into a free
//! block books the work it does, and both are bitwise the same on 1 and 2
//! threads.
//!
//! Geometry: the paper's specimen, Case 1 mesh (681 tets, fully split,
//! intrinsic cohesive elements, seed 1), every node free.
//!
//! Platen: normal +z under the bottom face, frictionless, a penalty of
//! k = 2000 N/mm per bottom node (about 1/30 of a tet's stiffness E h, so
//! the step stays the tets' and facets'; the block on the bottom nodes'
//! springs rings at omega = sqrt(n k / M), an impact of pi / omega
//! spanning hundreds of steps).
//!
//! Expected:
//! - drop (every node at -V z, the platen 1e-4 mm below): the energy
//!   (kinetic + tets + facets + the platen's penalty) stays within 1e-3
//!   of the initial kinetic energy over approach, impact and rebound.
//!   Why 1e-3: the central-difference error of the energy measured at
//!   full steps is of order (omega dt)^2 for the modes the impact
//!   excites; the contact itself is resolved over hundreds of steps, and
//!   a bookkeeping error (the penalty energy left out, say) is of the
//!   order of the energy itself. The block leaves with its vertical
//!   momentum reversed, at least 0.95 of the initial (the rest rings in
//!   the block);
//! - press (the block at rest, the platen rising at 50 mm/s): the work
//!   the platen's motion books equals the energy it gave the block
//!   (kinetic + stored) to 1e-3;
//! - the same displacements, bit for bit, on 1 and 2 threads.

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh, time_step};
use hfdem::scene::Scene;
use hfdem::solver::Model;
use hfdem::solver::platen::{Platen, PlatenSpec};

const K: f64 = 2000.0;

/// The free block and its step.
fn block() -> (Model, f64) {
    let scene = Scene::default();
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let mut model = build_model(&scene, &cmesh).unwrap().model;
    model.update_bc(|flags| flags.fill(0));
    let dt = time_step(&scene, &model).dt;
    (model, dt)
}

/// A frictionless platen under the bottom face, `gap` below it, rising
/// at `velocity`.
fn platen(model: &Model, gap: f64, velocity: f64) -> Platen {
    let zmin = model.x0.iter().map(|x| x[2]).fold(f64::INFINITY, f64::min);
    let nodes: Vec<u32> = (0..model.x0.len() as u32)
        .filter(|&i| model.x0[i as usize][2] <= zmin + 1e-9)
        .collect();
    let spec = PlatenSpec {
        normal: [0.0, 0.0, 1.0],
        offset: zmin - gap,
        velocity,
        tangent_ratio: 0.0,
        friction: 0.0,
    };
    let x0 = nodes.iter().map(|&i| model.x0[i as usize]).collect();
    let k = vec![K; nodes.len()];
    Platen::new(spec, nodes, x0, k).unwrap()
}

fn momentum_z(model: &Model, dt: f64) -> f64 {
    (0..model.x0.len())
        .map(|i| model.mass[i] * model.full_step_velocity(i, dt)[2])
        .sum()
}

/// Steps `model` `steps` times; the largest |energy - supplied| relative
/// to `scale`, and the final displacements' bits.
fn run(model: &mut Model, dt: f64, steps: usize, scale: f64, supplied0: f64) -> (f64, Vec<u64>) {
    let mut worst = 0.0f64;
    model.compute_forces(false);
    for step in 0..steps {
        model.advance(dt, 0.0);
        let (e, _) = model.compute_forces(step % 10 == 0);
        if step % 10 == 0 {
            let total = e.tets + e.cohesive + e.other + model.kinetic(dt);
            let supplied = supplied0 + e.driven;
            worst = worst.max((total - supplied).abs() / scale);
        }
    }
    let bits = model.u.iter().flatten().map(|x| x.to_bits()).collect();
    (worst, bits)
}

#[test]
fn a_dropped_block_rebounds_with_its_energy_works() {
    let (mut model, dt) = block();
    let v = 2000.0;
    for w in model.v.iter_mut() {
        *w = [0.0, 0.0, -v];
    }
    let mass = model.total_mass();
    let (gap, floor) = (1e-4, platen(&model, 1e-4, 0.0));
    let n = floor.nodes();
    model.contributors.push(Box::new(floor));
    let e0 = 0.5 * mass * v * v;
    let p0 = momentum_z(&model, dt);
    // Approach, then the impact (half a period of the block on the n
    // springs, pi sqrt(M / (n k))) and as long again after it.
    let impact = std::f64::consts::PI * (mass / (n as f64 * K)).sqrt();
    let steps = ((gap / v + 2.0 * impact) / dt) as usize;
    let runs: Vec<(f64, Vec<u64>, f64)> = [1, 2]
        .into_iter()
        .map(|threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut m = model.clone();
                let (worst, bits) = run(&mut m, dt, steps, e0, e0);
                (worst, bits, momentum_z(&m, dt))
            })
        })
        .collect();
    let (worst, bits, p1) = &runs[0];
    assert!(bits == &runs[1].1, "1 and 2 threads differ");
    assert!(*worst <= 1e-3, "energy error {worst}");
    assert!(*p1 >= -0.95 * p0 && p0 < 0.0, "momentum {p0} -> {p1}");
    println!(
        "drop: {n} nodes on the platen, impact {impact:.3e} s, {steps} steps, energy error {worst:.3e}, momentum {p0:.4e} -> {p1:.4e}"
    );
}

#[test]
fn a_rising_platen_books_its_work_works() {
    let (mut model, dt) = block();
    model.contributors.push(Box::new(platen(&model, 0.0, 50.0)));
    let steps = (2e-6 / dt) as usize;
    let runs: Vec<(f64, Vec<u64>, f64)> = [1, 2]
        .into_iter()
        .map(|threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut m = model.clone();
                // Absolute residuals (scale 1), then relative to the work.
                let (worst, bits) = run(&mut m, dt, steps, 1.0, 0.0);
                let (e, _) = m.compute_forces(true);
                (worst, bits, e.driven)
            })
        })
        .collect();
    let (worst, bits, given) = &runs[0];
    assert!(bits == &runs[1].1, "1 and 2 threads differ");
    assert!(*given > 0.0, "the platen did no work");
    let rel = worst / given;
    assert!(rel <= 1e-3, "energy error {rel} of the work {given:e}");
    println!("press: {steps} steps, work {given:.4e} N mm, energy error {rel:.3e}");
}
