//! Goal: with extrinsic insertion, the same scene and seed give a bitwise
//! identical stress-strain CSV, summary figures and insertion report on 1
//! and 2 threads, in f64 and in f32 (`precision = "f32"`), and with the
//! shifted law (`cohesive.inserted_law = "shifted"`), through
//! insertion, node splitting, softening and failure.
//!
//! Geometry: the paper's specimen 1.5 x 0.5 x 2.5 mm, Case 2 mesh (several
//! parallel parts of `PART_TETS` tets, so the criterion's tet stresses and
//! facet checks run in parallel), every interior facet a candidate,
//! the scene's Weibull strengths (m0 = 11), seed 3, `cohesive.insertion = "extrinsic"`.
//!
//! Boundary conditions: bottom u_z = 0 (two pins), top v_z = v0 = 3000 mm/s
//! up to a strain of 2e-3 at most (the run stops once broken after the
//! peak): facets are inserted (the model rebuilt with split nodes, the
//! step cut to the bounded one), damaged and failed, and fragments form.
//!
//! Expected: `output::rows_csv` identical byte for byte; peak stress bits,
//! steps, damaged, failed and fragment counts, energies and the insertion
//! report's candidates, inserted, events, first step, bounded step and
//! final step identical: the facets due are listed in candidate order
//! from f64 checks independent of one another, and the rebuilt model's
//! parts are fixed by the mesh, never by the thread count.
//!
//! Also (`inserted_elements_sit_on_their_facets_in_a_multi_part_model`):
//! in the same multi-part model, every inserted element's `source` names
//! the candidate facet it is built on (its reference triangle is that
//! facet's): the state carried over at a split, the contact check, the
//! fragment links and the crack statistics all look facets up by
//! `source`.

use hfdem::insertion::insert;
use hfdem::output::rows_csv;
use hfdem::run::{Cracking, Quiet, build_extrinsic, run, scene_mesh, time_step};
use hfdem::scene::{InsertedLaw, Insertion, Precision, Scene};
use hfdem::solver::PART_TETS;

#[test]
fn one_and_two_threads_identical_through_insertion_and_failure() {
    one_and_two_threads_agree(scene(Precision::F64));
}

#[test]
fn one_and_two_threads_identical_through_insertion_and_failure_in_f32() {
    one_and_two_threads_agree(scene(Precision::F32));
}

/// The same with the shifted law (docs/theory.md#shifted-insertion): its
/// offsets and the energy they bring in are f64 sums in element order.
#[test]
fn one_and_two_threads_identical_with_the_shifted_law() {
    let mut scene = scene(Precision::F64);
    scene.cohesive.inserted_law = InsertedLaw::Shifted;
    one_and_two_threads_agree(scene);
}

/// The scene of these tests (Case 2, seed 3, v0 = 3000 mm/s, extrinsic).
fn scene(precision: Precision) -> Scene {
    let mut scene = Scene {
        precision,
        ..Scene::default()
    };
    scene.mesh.case = 2;
    scene.seed = 3;
    scene.loading.velocity = 3000.0;
    scene.loading.end_strain = 2e-3;
    scene.cohesive.insertion = Insertion::Extrinsic;
    scene
}

#[test]
fn inserted_elements_sit_on_their_facets_in_a_multi_part_model() {
    let scene = scene(Precision::F64);
    let mesh = scene_mesh(&scene).unwrap();
    let candidates = insert(&mesh, &scene.cohesive.region).unwrap();
    let (x, mut model, _, _) = build_extrinsic(&scene, &mesh, &candidates).unwrap();
    let mut dt = time_step(&scene, &model).dt;
    let v0 = scene.loading.velocity;
    model.compute_forces(false);
    // The run's step (see `run/stepper.rs`) until a few dozen elements
    // joined the model (at the rebuilds).
    let mut cracking = Cracking::new(x, scene.time.safety, scene.time.young_fraction);
    let mut steps = 0;
    while model.cohesive.len() < 30 && steps < 4000 {
        model.advance(dt, v0);
        steps += 1;
        let next = cracking.step(&mut model, dt).unwrap();
        model.compute_forces(false);
        if let Some(next) = next {
            model.change_step(dt, next);
            dt = next;
        }
    }
    let x = cracking.extrinsic();
    let c = &model.cohesive;
    let centroid = |p: [[f64; 3]; 3]| [0, 1, 2].map(|i| (p[0][i] + p[1][i] + p[2][i]) / 3.0);
    let elsewhere: Vec<usize> = (0..c.len())
        .filter(|e| {
            let facet = &candidates.cohesive[c.source[*e] as usize];
            let want = centroid(facet.nodes_a.map(|v| candidates.nodes[v as usize]));
            let have = centroid(c.x0[*e]);
            (0..3).any(|i| (want[i] - have[i]).abs() > 1e-9)
        })
        .collect();
    println!(
        "{} parts, {} elements after {steps} steps ({} events); {} whose source is another facet: {:?}",
        model.parts.len(),
        c.len(),
        x.report().events,
        elsewhere.len(),
        &elsewhere[..elsewhere.len().min(10)]
    );
    assert!(
        model.parts.len() >= 2,
        "a single part does not reorder the elements"
    );
    assert!(c.len() >= 30, "too few insertions: {}", c.len());
    assert!(
        elsewhere.is_empty(),
        "{} of {} elements have the source of another facet",
        elsewhere.len(),
        c.len()
    );
}

fn one_and_two_threads_agree(scene: Scene) {
    let precision = scene.precision;
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            assert_eq!(rayon::current_num_threads(), threads);
            let t = std::time::Instant::now();
            let r = run(&scene, &mut Quiet, false).unwrap();
            (r, t.elapsed().as_secs_f64())
        })
    };
    let (one, t1) = go(1);
    let (two, t2) = go(2);
    let s = &one.summary;
    let x = s.insertion.expect("extrinsic run without an insertion report");
    let x2 = two
        .summary
        .insertion
        .expect("extrinsic run without an insertion report");
    println!(
        "Case 2 extrinsic ({}, {:?}): {} tets (~{} parts), {} nodes (from {}), {} candidates, {} inserted in {} events \
         (first at step {}, bounded step {:.3e} s from step {}), {} steps (stop: {:?}), {} rows; strength {:.1} MPa, \
         damaged {}, failed {}, fragments {}; dt {:.3e} -> {:.3e} s; balance error {:.2e}; \
         criterion {:.2} s, split {:.2} s; 1 thread {t1:.2} s, 2 threads {t2:.2} s",
        precision.name(),
        scene.cohesive.inserted_law,
        s.tets,
        s.tets.div_ceil(PART_TETS),
        s.nodes,
        x.nodes_at_start,
        x.candidates,
        x.inserted,
        x.events,
        x.first_step,
        x.bounded_critical_step,
        x.bounded_step_from,
        s.steps,
        s.stop,
        one.rows.len(),
        s.peak_stress,
        s.damaged,
        s.failed,
        s.fragments,
        s.time_step.dt,
        s.final_dt.unwrap_or(0.0),
        s.max_balance_error,
        x.criterion_seconds,
        x.split_seconds
    );
    assert!(s.tets >= 3 * PART_TETS, "mesh too small for several parts");
    assert!(x.inserted > 0 && x.first_step > 0, "no insertion");
    assert!(
        x.events > 1,
        "one insertion event only: splitting of a split model not covered"
    );
    assert!(s.nodes > x.nodes_at_start, "no node split");
    assert_eq!(
        s.cohesive, x.inserted,
        "the model's elements are the inserted facets"
    );
    assert!(s.damaged > 0, "no damage");
    assert!(
        s.failed > 0,
        "no failure: the test would not cover softening to failure"
    );
    assert_eq!(s.rejected_points, 0);
    assert_eq!(
        (one.summary.precision, two.summary.precision),
        (precision, precision)
    );
    assert_eq!(one.summary.threads, 1);
    assert_eq!(two.summary.threads, 2);
    let (a, b) = (rows_csv(&one.rows), rows_csv(&two.rows));
    if a != b {
        let line = a.lines().zip(b.lines()).position(|(x, y)| x != y);
        panic!("CSV differs from line {line:?}");
    }
    assert_eq!(s.peak_stress.to_bits(), two.summary.peak_stress.to_bits());
    assert_eq!(s.steps, two.summary.steps);
    assert_eq!((s.nodes, s.cohesive), (two.summary.nodes, two.summary.cohesive));
    assert_eq!(
        (s.damaged, s.failed, s.fragments),
        (two.summary.damaged, two.summary.failed, two.summary.fragments)
    );
    assert_eq!(s.energy, two.summary.energy);
    assert_eq!(s.external_work.to_bits(), two.summary.external_work.to_bits());
    assert_eq!(
        (x.candidates, x.inserted, x.events, x.first_step, x.nodes_at_start),
        (
            x2.candidates,
            x2.inserted,
            x2.events,
            x2.first_step,
            x2.nodes_at_start
        )
    );
    assert_eq!(x.bounded_step_from, x2.bounded_step_from);
    assert_eq!(
        x.bounded_critical_step.to_bits(),
        x2.bounded_critical_step.to_bits()
    );
    assert_eq!(
        s.final_dt.map(f64::to_bits),
        two.summary.final_dt.map(f64::to_bits)
    );
}
