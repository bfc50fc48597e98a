//! Goal: the same scene and seed give a bitwise identical stress-strain
//! CSV (and summary figures) on 1 and 2 threads, in f64 and in f32
//! (`precision = "f32"`).
//!
//! Geometry: the paper's specimen 1.5 x 0.5 x 2.5 mm, Case 2 mesh (several
//! parallel parts of `explicit::PART_TETS` tets, plus elements crossing
//! parts), every interior facet cohesive, Weibull m0 = 10, seed 3.
//!
//! Boundary conditions: bottom u_z = 0 (two pins), top v_z = v0 = 3000 mm/s
//! up to a strain of 2e-3, past the peak: damage, failure and fragments
//! all occur, so the cohesive slow path and the part/cross-part assembly
//! are exercised.
//!
//! Expected: `output::rows_csv` identical byte for byte; strength, damage
//! and fragment counts identical (the parts are fixed by the mesh, never
//! by the thread count: see `explicit.rs`).

use hfdem::output::rows_csv;
use hfdem::run::{Quiet, run};
use hfdem::scene::{Precision, Scene};
use hfdem::solver::PART_TETS;

#[test]
fn one_and_two_threads_give_identical_csv() {
    one_and_two_threads_agree(Precision::F64);
}

#[test]
fn one_and_two_threads_give_identical_csv_in_f32() {
    one_and_two_threads_agree(Precision::F32);
}

fn one_and_two_threads_agree(precision: Precision) {
    let mut scene = Scene {
        precision,
        ..Scene::default()
    };
    scene.mesh.case = 2;
    scene.seed = 3;
    scene.loading.velocity = 3000.0;
    scene.loading.end_strain = 2e-3;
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
    println!(
        "Case 2 ({}): {} tets (~{} parts), {} cohesive, {} steps, {} rows; strength {:.1} MPa, damaged {}, failed {}, \
         fragments {}; 1 thread {t1:.2} s, 2 threads {t2:.2} s",
        precision.name(),
        s.tets,
        s.tets.div_ceil(PART_TETS),
        s.cohesive,
        s.steps,
        one.rows.len(),
        s.peak_stress,
        s.damaged,
        s.failed,
        s.fragments
    );
    assert!(s.tets >= 3 * PART_TETS, "mesh too small for several parts");
    assert!(s.failed > 0, "no failure: the test would not cover the slow path");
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
    assert_eq!(
        (s.damaged, s.failed, s.fragments),
        (two.summary.damaged, two.summary.failed, two.summary.fragments)
    );
    assert_eq!(s.energy, two.summary.energy);
}
