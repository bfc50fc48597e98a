//! `hfdem bench`: the ns per tet-step of the explicit loop on this
//! machine, for the Table 2 meshes, on one thread and on all of them, in
//! each precision asked for.

use std::time::Instant;

use hfdem_kernel::Real;

use crate::Error;
use crate::insertion::insert;
use crate::run::{build_model, scene_mesh, time_step};
use crate::scene::{Precision, Scene};
use crate::solver::Model;
use crate::solver::lanes::Isa;

/// Options of `hfdem bench`.
#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// Table 2 cases to time.
    #[arg(long, value_delimiter = ',', default_values_t = [1u8, 2])]
    pub cases: Vec<u8>,
    /// Steps per timing (after 10 % as many warm-up steps).
    #[arg(long, default_value_t = 2000)]
    pub steps: usize,
    /// Precisions to time (see the scene's `precision`).
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Precision::F64])]
    pub precision: Vec<Precision>,
    /// Timings per configuration; the fastest and the median are shown
    /// (on a shared machine the fastest is the machine's speed, the
    /// others add what its neighbours took).
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Instruction sets of the face-assembly loop to time (default: the
    /// best this CPU has).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub isa: Vec<IsaArg>,
}

/// The values of `--isa` (the solver's [`Isa`] knows no command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum IsaArg {
    /// The x86-64 baseline (SSE2).
    Baseline,
    /// AVX2.
    Avx2,
}

impl From<IsaArg> for Isa {
    fn from(a: IsaArg) -> Self {
        match a {
            IsaArg::Baseline => Isa::Baseline,
            IsaArg::Avx2 => Isa::Avx2,
        }
    }
}

/// One timing.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Timing {
    /// Table 2 case.
    pub case: u8,
    /// Tets.
    pub tets: usize,
    /// Cohesive elements.
    pub cohesive: usize,
    /// Threads used by the loop.
    pub threads: usize,
    /// Scalar type of the element arithmetic.
    pub precision: Precision,
    /// Instruction set of the face-assembly loop (None: element assembly).
    pub isa: Option<Isa>,
    /// Wall time per tet per step (ns), cohesive elements included: the
    /// fastest of the repeats.
    pub ns_per_tet_step: f64,
    /// The median of the repeats (ns).
    pub median_ns_per_tet_step: f64,
    /// Model memory (bytes per tet, cohesive elements included).
    pub bytes_per_tet: f64,
}

/// Times `steps` explicit steps of `model` (elastic, loaded to 30 % of
/// the onset strain), each [`Model::forces_then_advance`].
pub fn time_steps<T: Real>(model: &mut Model<T>, dt: f64, steps: usize) -> f64 {
    let strain = 0.3 * 440.0 / 335_000.0;
    for (u, x) in model.u.iter_mut().zip(&model.x0) {
        u[2] = strain * x[2];
    }
    // A step between output rows, as `run` takes it: the forces of the
    // current displacements, then the node update.
    for _ in 0..steps / 10 {
        model.forces_then_advance(dt, 1.0);
    }
    let t = Instant::now();
    for _ in 0..steps {
        model.forces_then_advance(dt, 1.0);
    }
    1e9 * t.elapsed().as_secs_f64() / (steps as f64 * model.tets.len() as f64)
}

/// What to time besides the model: its case, scalar type and step, on
/// how many threads and for how many steps.
#[derive(Debug, Clone, Copy)]
struct Job {
    precision: Precision,
    case: u8,
    dt: f64,
    threads: usize,
    steps: usize,
    repeats: usize,
    isa: Isa,
}

/// Times `model` (in the scalar type `job.precision` names) on a pool of
/// `job.threads` threads.
fn timing<T: Real>(model: &Model<T>, job: Job) -> Result<Timing, Error> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(job.threads)
        .build()
        .map_err(|e| Error::InvalidValue {
            field: "threads".into(),
            reason: e.to_string(),
        })?;
    let mut m = model.clone();
    let mut model = model.clone();
    if let Some(faces) = model.faces.as_mut() {
        faces.isa = job.isa;
    }
    let model = &model;
    let mut ns: Vec<f64> = (0..job.repeats.max(1))
        .map(|_| {
            m.clone_from(model);
            pool.install(|| time_steps(&mut m, job.dt, job.steps))
        })
        .collect();
    ns.sort_by(f64::total_cmp);
    Ok(Timing {
        case: job.case,
        tets: m.tets.len(),
        cohesive: m.cohesive.len(),
        threads: pool.install(|| m.threads_used()),
        precision: job.precision,
        isa: m.faces.as_ref().map(|f| f.isa),
        ns_per_tet_step: ns[0],
        median_ns_per_tet_step: ns[ns.len() / 2],
        bytes_per_tet: m.memory_bytes() as f64 / m.tets.len() as f64,
    })
}

/// Runs `hfdem bench`.
pub fn run(args: &BenchArgs) -> Result<(), Error> {
    let isas = if args.isa.is_empty() {
        vec![Isa::detect()]
    } else {
        args.isa.iter().map(|i| Isa::from(*i)).collect()
    };
    if let Some(isa) = isas.iter().find(|i| !i.available()) {
        return Err(Error::InvalidValue {
            field: "isa".into(),
            reason: format!("this CPU cannot run {}", isa.name()),
        });
    }
    let all = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!(
        "{:>4} {:>7} {:>8} {:>7} {:>9} {:>8} {:>14} {:>8} {:>12}",
        "case", "tets", "cohesive", "threads", "precision", "isa", "ns/tet-step", "median", "bytes/tet"
    );
    for case in &args.cases {
        let mut scene = Scene::default();
        scene.mesh.case = *case;
        scene.validate()?;
        let mesh = scene_mesh(&scene)?;
        let cmesh = insert(&mesh, &scene.cohesive.region)?;
        let model = build_model(&scene, &cmesh)?.model;
        let dt = time_step(&scene, &model).dt;
        let mut threads = vec![1];
        if all > 1 {
            threads.push(all);
        }
        for n in threads {
            for (precision, isa) in args
                .precision
                .iter()
                .flat_map(|p| isas.iter().map(move |i| (p, *i)))
            {
                let job = Job {
                    precision: *precision,
                    case: *case,
                    dt,
                    threads: n,
                    steps: args.steps,
                    repeats: args.repeats,
                    isa,
                };
                let t = match precision {
                    Precision::F64 => timing(&model, job)?,
                    Precision::F32 => timing(&model.cast::<f32>()?, job)?,
                };
                println!(
                    "{:>4} {:>7} {:>8} {:>7} {:>9} {:>8} {:>14.1} {:>8.1} {:>12.0}",
                    t.case,
                    t.tets,
                    t.cohesive,
                    t.threads,
                    t.precision.name(),
                    t.isa.map_or("elements", Isa::name),
                    t.ns_per_tet_step,
                    t.median_ns_per_tet_step,
                    t.bytes_per_tet
                );
            }
        }
    }
    Ok(())
}
