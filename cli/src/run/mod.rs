//! A direct tension run (the paper's Section 3.1), from scene to results:
//! scene -> mesh -> insertion -> strengths -> explicit loop -> outputs;
//! and the Brazilian disk test between two platens (`press.rs`,
//! [`run_disk`]).
//!
//! The loop (`explicit_loop.rs`) steps the model, monitors it, feeds each
//! step to its observers and stops; the outputs are observers: the
//! stress-strain record (`record.rs`), the VTU snapshots (`snapshots.rs`),
//! the crack and fragment statistics (`fracture.rs`) and the progress
//! report (`progress.rs`). What the run reports is in [`Summary`].

mod checkpoints;
mod cracking;
mod damage;
mod explicit_loop;
mod fracture;
mod loading;
mod monitor;
mod observer;
mod press;
mod progress;
mod record;
mod setup;
mod snapshots;
mod state;
mod stepper;
mod stop;
mod summary;

use hfdem_kernel::Real;

pub use self::checkpoints::{CheckpointReport, FOLDER as CHECKPOINT_FOLDER, latest as latest_checkpoint};
pub use self::cracking::Cracking;
pub use self::fracture::{Fracture, fracture};
pub use self::loading::{DAMAGE_CHECK, Loading, SlowDown};
pub use self::press::{DiskReport, DiskResult, DiskRow, run_disk};
pub use self::progress::{Progress, Quiet};
pub use self::setup::{
    FacetStrengths, TimeStep, build_extrinsic, build_model, drive, facet_strengths, scene_mesh, time_step,
};
pub use self::stop::StopReason;
#[cfg(test)]
pub(crate) use self::summary::fixture::example as summary_example;
pub use self::summary::{Crack, Summary};

use self::checkpoints::Checkpoints;
use self::damage::count_damage;
use self::explicit_loop::explicit_loop;
use self::observer::Observer;
use self::progress::Reporter;
use self::record::StressStrain;
use self::setup::Setup;
use self::snapshots::Snapshots;
use self::stepper::Stepper;
use self::stop::StopCriteria;
use self::summary::write_outputs;
use crate::Error;
use crate::fragments::Fragment;
use crate::insertion::insert;
use crate::output::{self, Row};
use crate::scene::{Ends, Insertion, Precision, Scene};
use crate::solver::Model;

/// What a finished run hands back.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The stress-strain record.
    pub rows: Vec<Row>,
    /// The summary.
    pub summary: Summary,
    /// The fragments of the final state (`fragments.csv`).
    pub fragments: Vec<Fragment>,
}

/// Runs a scene to the end, writing its outputs to `scene.output.dir`
/// (unless `write` is false). The model is built and its time step
/// chosen in f64, then the loop runs in `scene.precision`.
pub fn run(scene: &Scene, progress: &mut dyn Progress, write: bool) -> Result<RunResult, Error> {
    run_from(scene, progress, write, None)
}

/// Resumes the run whose output folder is `out_dir` from its newest
/// usable checkpoint (`hfdem run --resume`), on `threads` worker threads
/// if given (the results do not depend on them), and finishes it as
/// [`run`] would have: the same curve, snapshots and summary (its timings
/// and checkpoint report aside).
pub fn resume(
    out_dir: &std::path::Path,
    threads: Option<usize>,
    progress: &mut dyn Progress,
    write: bool,
) -> Result<RunResult, Error> {
    let (file, mut scene) = checkpoints::latest(out_dir)?;
    scene.output.dir = out_dir.to_path_buf();
    if let Some(t) = threads {
        scene.threads = t;
    }
    run_from(&scene, progress, write, Some(file))
}

/// Continues a run from a checkpoint already read ([`latest_checkpoint`])
/// on its scene (whose output folder and threads the caller may have set).
pub fn continue_run(
    scene: &Scene,
    file: crate::checkpoint::File,
    progress: &mut dyn Progress,
    write: bool,
) -> Result<RunResult, Error> {
    run_from(scene, progress, write, Some(file))
}

/// [`run`], from the start or from a checkpoint of the same scene.
fn run_from(
    scene: &Scene,
    progress: &mut dyn Progress,
    write: bool,
    resume: Option<crate::checkpoint::File>,
) -> Result<RunResult, Error> {
    scene.validate()?;
    let started = std::time::Instant::now();
    let mesh = scene_mesh(scene)?;
    let cmesh = insert(&mesh, &scene.cohesive.region)?;
    let (extrinsic, model, facet_strength_range, capped, penalty) = match scene.cohesive.insertion {
        Insertion::Intrinsic => {
            let built = build_model(scene, &cmesh)?;
            (None, built.model, built.range, built.capped, built.penalty)
        }
        Insertion::Extrinsic => {
            let (x, model, range, capped) = build_extrinsic(scene, &mesh, &cmesh)?;
            (Some(x), model, range, capped, None)
        }
    };
    let setup = Setup {
        started,
        time_step: time_step(scene, &model),
        cmesh,
        facet_strength_range,
        capped,
        extrinsic,
        penalty,
    };
    match scene.precision {
        Precision::F64 => simulate(scene, model, setup, progress, write, resume),
        Precision::F32 => simulate(scene, model.cast::<f32>()?, setup, progress, write, resume),
    }
}

/// The explicit loop of [`run`] on a model in scalar type `T`, with its
/// observers, and the outputs.
fn simulate<T: Real>(
    scene: &Scene,
    mut model: Model<T>,
    setup: Setup,
    progress: &mut dyn Progress,
    write: bool,
    resume: Option<crate::checkpoint::File>,
) -> Result<RunResult, Error> {
    let Setup {
        started,
        cmesh,
        facet_strength_range,
        capped,
        time_step: ts,
        extrinsic,
        penalty,
    } = setup;
    let [lx, ly, lz] = model.size;
    let area = lx * ly;
    let setup_seconds = started.elapsed().as_secs_f64();
    let out = &scene.output;
    let onset_strain = scene.onset_strain();

    let mut record = StressStrain::new(area, out.energy_every);
    let mut snapshots =
        (write && out.vtu).then(|| Snapshots::new(&out.dir, &cmesh, area, onset_strain, out.snapshots));
    let mut reporter = Reporter(progress);
    let criteria = StopCriteria::new(&scene.loading, &cmesh, area);
    let loading = Loading::new(
        drive(scene, &model),
        lz,
        scene.loading.ends,
        scene.loading.initial,
    );
    match scene.loading.ends {
        Ends::Top => {}
        Ends::Both => model.drive_bottom(),
        Ends::Expansion => model.drive_expansion(),
    }
    let sample_strain = onset_strain / out.rows_per_onset_strain as f64;
    let cracking = extrinsic.map(|x| Cracking::new(x, scene.time.safety, scene.time.young_fraction));
    let mut stepper = Stepper::start(&mut model, loading, ts.dt, sample_strain, cracking);
    let (stop, checkpoints) = {
        let mut observers: Vec<&mut dyn Observer<T>> = vec![&mut record];
        if let Some(s) = snapshots.as_mut() {
            observers.push(s);
        }
        observers.push(&mut reporter);
        if let Some(file) = &resume {
            let mut r = file.reader();
            r.bytes("scene")?;
            stepper.restore(&mut r)?;
            model.restore_state(&mut r)?;
            for o in observers.iter_mut() {
                o.restore(&mut r)?;
            }
            r.end()?;
        }
        let mut checkpoints = match write {
            true => Checkpoints::new(scene, stepper.state().step)?,
            false => None,
        };
        let stop = explicit_loop(
            &mut model,
            &mut stepper,
            &criteria,
            &mut observers,
            checkpoints.as_mut(),
        )?;
        (stop, checkpoints)
    };

    let rows = record.into_rows();
    let snapshots = snapshots.map(Snapshots::into_list).unwrap_or_default();
    let fracture = fracture(&model, &cmesh, area, stepper.dt());
    let volumes = fracture.volumes();
    let end = stepper.state();
    let loop_seconds = stepper.seconds();
    let (damaged, failed) = count_damage(&model);
    let summary = Summary {
        crack: fracture.crack,
        tets: model.tets.len(),
        nodes: model.x0.len(),
        cohesive: model.cohesive.len(),
        mean_facet_area: summary::mean_facet_area(&cmesh),
        size: model.size,
        time_step: ts,
        steps: end.step,
        time: end.time,
        stop,
        slow_down: stepper.slow_down(),
        peak_stress: end.peak.stress,
        strain_at_peak: end.peak.strain,
        modulus: output::fit_modulus(&rows, end.peak.sample, end.peak.stress, 0.1, 0.5),
        modulus_fit: "least-squares slope of stress against strain, rows before the peak with stress in [10 %, 50 %] of the peak",
        damaged,
        failed,
        failed_within_30deg_of_z: fracture.failed_within_30deg_of_z,
        fragments: fracture.fragments.len(),
        fragment_volume_total: volumes.iter().sum(),
        fragment_volumes: volumes.iter().take(20).copied().collect(),
        volume: model.geo.iter().map(|g| g.volume.to_f64()).sum(),
        facet_strength_range,
        capped_strengths: capped,
        strength_limit: model.law.strength_limit().to_f64(),
        energy: end.energy.unwrap_or_default(),
        external_work: end.work,
        max_balance_error: stepper.max_balance_error(),
        max_balance_error_to_peak: stepper.max_balance_error_to_peak(),
        rejected_points: stepper.rejected(),
        loop_seconds,
        setup_seconds,
        ns_per_tet_step: 1e9 * loop_seconds / (end.step.max(1) as f64 * model.tets.len().max(1) as f64),
        threads: model.threads_used(),
        precision: scene.precision,
        memory_bytes: model.memory_bytes(),
        insertion: stepper.insertion(),
        final_dt: stepper.insertion().map(|_| stepper.dt()),
        penalty,
        checkpoints: checkpoints.as_ref().map(Checkpoints::report),
        disk: None,
    };
    if write {
        write_outputs(&out.dir, scene, &rows, &summary, &snapshots)?;
        output::write_text(
            &out.dir,
            "fragments.csv",
            &crate::fragments::csv(&fracture.fragments),
        )?;
        if let Some(c) = &checkpoints {
            c.remove()?;
        }
    }
    Ok(RunResult {
        rows,
        summary,
        fragments: fracture.fragments,
    })
}
