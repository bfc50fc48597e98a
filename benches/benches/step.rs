//! One explicit step (tets, cohesive elements through the kernel, boundary
//! conditions, node update: `Model::forces_then_advance`, the step the run
//! takes between output rows) on the Table 2 meshes, on one and two threads,
//! in f64 and in f32 (`precision = "f32"`).
//! Throughput is in tet-steps, so criterion's time per element is the ns
//! per tet-step of BENCHMARKS.md.
//!
//! Every sample times the same stretch of the loading: the model starts
//! again from the loaded state every [`WINDOW`] steps (untimed), as
//! `hfdem bench` times its steps from that state. Stepped on without
//! restarts, the sudden load rings on, more weak faces take the kernel's
//! path the longer it runs, and the figure depends on how many iterations
//! criterion picks (so on the machine's speed).
//!
//! Run: `cargo bench -p hfdem-benches --bench step`.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh, time_step};
use hfdem::scene::Scene;
use hfdem::solver::Model;
use hfdem_kernel::Real;
use std::time::{Duration, Instant};

/// Steps timed from each restart (see the module documentation).
const WINDOW: u64 = 300;

/// The `hfdem` binary's allocator (node arrays on cache lines).
#[global_allocator]
static ALLOCATOR: hfdem::allocator::LineAligned = hfdem::allocator::LineAligned;

/// The default scene's model for `case`, loaded to 30 % of the onset
/// strain (all cohesive elements still elastic, as for most of a run).
fn model(case: u8) -> (Model, f64) {
    let mut scene = Scene::default();
    scene.mesh.case = case;
    let mesh = scene_mesh(&scene).unwrap();
    let cmesh = insert(&mesh, &scene.cohesive.region).unwrap();
    let mut model = build_model(&scene, &cmesh).unwrap().model;
    let dt = time_step(&scene, &model).dt;
    let strain = 0.3 * 440.0 / 335_000.0;
    for (u, x) in model.u.iter_mut().zip(&model.x0) {
        u[2] = strain * x[2];
    }
    model.compute_forces(false);
    (model, dt)
}

/// Times steps of `model` on one and two threads; `name` says which case
/// and precision.
fn bench_model<T: Real>(group: &mut BenchmarkGroup<'_, WallTime>, name: &str, model: &Model<T>, dt: f64) {
    group.throughput(Throughput::Elements(model.tets.len() as u64));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(BenchmarkId::new(name, format!("{threads}threads")), |b| {
            pool.install(|| {
                b.iter_custom(|iters| {
                    let mut timed = Duration::ZERO;
                    let mut left = iters;
                    while left > 0 {
                        let n = left.min(WINDOW);
                        // One untimed step starts the model's threads.
                        let mut m = model.clone();
                        m.forces_then_advance(dt, 1.0);
                        let t = Instant::now();
                        for _ in 0..n {
                            // A step between output rows, as the run takes it.
                            m.forces_then_advance(dt, 1.0);
                        }
                        timed += t.elapsed();
                        left -= n;
                    }
                    timed
                })
            })
        });
    }
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("explicit_step");
    group.sample_size(20);
    for case in [1u8, 2] {
        let (model, dt) = model(case);
        bench_model(&mut group, &format!("case{case}"), &model, dt);
        bench_model(
            &mut group,
            &format!("case{case}_f32"),
            &model.cast::<f32>().unwrap(),
            dt,
        );
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
