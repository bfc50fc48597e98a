//! `hfdem run`: the paper's direct tension test on a scene (the built-in
//! default scene without a file), with a progress bar.

use std::path::PathBuf;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

use crate::Error;
use crate::run::{Progress, Quiet, Summary, continue_run, run};
use crate::scene::{Precision, Scene};

/// Options of `hfdem run`; flags override the scene's fields.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RunArgs {
    /// Scene file (TOML); without it, the built-in default scene (the
    /// paper's specimen, Case 1 mesh, v0 = 1 mm/s, seed 1).
    pub scene: Option<PathBuf>,
    /// Table 2 mesh case 1..4.
    #[arg(long)]
    pub case: Option<u8>,
    /// Seed of the facet strengths (and the mesh).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Weibull modulus m0.
    #[arg(long)]
    pub m0: Option<f64>,
    /// Top velocity v0 (mm/s).
    #[arg(long)]
    pub v0: Option<f64>,
    /// Gmsh mesh file instead of the box mesher.
    #[arg(long, value_name = "FILE.msh")]
    pub mesh: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (0: all cores); more than the machine's cores are
    /// refused unless `--oversubscribe`.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Allow more worker threads than available cores (they spin for
    /// work, so they fight for the cores: slower, not faster).
    #[arg(long)]
    pub oversubscribe: bool,
    /// Scalar type of the explicit loop's element arithmetic.
    #[arg(long, value_enum)]
    pub precision: Option<Precision>,
    /// The Brazilian disk test (docs/theory.md#brazilian-disk): without a
    /// file the built-in default disk scene (D = 4 mm, t = 2 mm, h = D/16,
    /// platens closing at 100 mm/s); a file without `[disk]` gets the
    /// default one. A scene file with `[disk]` runs the disk without it.
    /// `--v0` sets the platens' closing speed.
    #[arg(long, conflicts_with_all = ["case", "mesh", "resume"])]
    pub disk: bool,
    /// Print the built-in default scene as TOML and exit.
    #[arg(long)]
    pub print_scene: bool,
    /// Resume the run in this output folder from its newest usable
    /// checkpoint (written with `output.checkpoint_every`); only
    /// `--threads`, `--oversubscribe` and `--quiet` go with it.
    #[arg(long, value_name = "DIR", conflicts_with_all = [
        "scene", "case", "seed", "m0", "v0", "mesh", "out", "precision", "print_scene"
    ])]
    pub resume: Option<PathBuf>,
    /// No progress bar, only the summary line.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The scene after applying the flags.
pub fn scene(args: &RunArgs) -> Result<Scene, Error> {
    let mut s = match (&args.scene, args.disk) {
        (Some(path), _) => Scene::read(path)?,
        (None, false) => Scene::default(),
        (None, true) => Scene::default_disk(),
    };
    if args.disk && s.disk.is_none() {
        s.disk = Some(crate::scene::DiskScene::default());
    }
    if let Some(c) = args.case {
        s.mesh.case = c;
        s.mesh.h = None;
    }
    if let Some(seed) = args.seed {
        s.seed = seed;
    }
    if let Some(m0) = args.m0 {
        s.weibull.modulus = m0;
    }
    if let Some(v0) = args.v0 {
        match s.disk.as_mut() {
            Some(d) => d.velocity = v0,
            None => s.loading.velocity = v0,
        }
    }
    if let Some(m) = &args.mesh {
        s.mesh.file = Some(m.clone());
    }
    if let Some(o) = &args.out {
        s.output.dir = o.clone();
    }
    if let Some(t) = args.threads {
        s.threads = t;
    }
    if let Some(p) = args.precision {
        s.precision = p;
    }
    s.validate()?;
    Ok(s)
}

/// Progress bar in strain units, with the stress and an ETA.
#[derive(Debug)]
struct Bar {
    bar: ProgressBar,
    expected: f64,
}

impl Progress for Bar {
    fn update(&mut self, strain: f64, stress: f64, step: u64) {
        if strain > self.expected {
            self.expected *= 1.25;
            self.bar.set_length((self.expected * 1e6) as u64);
        }
        self.bar.set_position((strain * 1e6) as u64);
        self.bar.set_message(format!("{stress:8.2} MPa  step {step}"));
    }
}

/// One-paragraph text summary.
pub fn summary_text(s: &Summary) -> String {
    format!(
        "{} tets, {} cohesive elements; dt = {:.3e} s (critical {:.3e} s, Eq. 9 {:.3e} s{}), {} steps, {:.1} s ({:.1} ns per tet-step, {} threads, {})\n\
         strength {:.2} MPa at strain {:.4e}; modulus {} (fit 10-50 % of peak)\n\
         damaged {} / failed {} facets ({} failed within 30 deg of z); crack at z = {:.3} mm (band {:.3} mm, projected area {:.2} x Lx Ly); {} fragments; capped strengths {}\n\
         energy: work {:.4e}, tets {:.4e}, cohesive {:.4e}, kinetic {:.4e}, dissipated {:.4e} N mm; max balance error {:.3} %",
        s.tets,
        s.cohesive,
        s.time_step.dt,
        s.time_step.critical,
        s.time_step.paper_eq9,
        if s.time_step.paper_exceeds_critical {
            ", above critical"
        } else {
            ""
        },
        s.steps,
        s.loop_seconds,
        s.ns_per_tet_step,
        s.threads,
        s.precision.name(),
        s.peak_stress,
        s.strain_at_peak,
        s.modulus
            .map(|e| format!("{:.1} GPa", e / 1e3))
            .unwrap_or_else(|| "n/a".into()),
        s.damaged,
        s.failed,
        s.failed_within_30deg_of_z,
        s.crack.mean_z,
        s.crack.std_z,
        s.crack.projected_area_ratio,
        s.fragments,
        s.capped_strengths,
        s.external_work,
        s.energy.tets,
        s.energy.cohesive,
        s.energy.kinetic,
        s.energy.dissipated,
        100.0 * s.max_balance_error,
    ) + &s.insertion.map(|i| insertion_text(&i, s)).unwrap_or_default()
}

/// The extrinsic-insertion line of [`summary_text`].
fn insertion_text(i: &crate::solver::extrinsic::InsertionReport, s: &Summary) -> String {
    format!(
        "\nextrinsic insertion: {} of {} facets inserted in {} steps (first at step {}); nodes {} -> {}; \
         step bounded by the inserted facets (critical {:.3e} s) from step {} for {} of {} steps; \
         criterion {:.2} s, splitting {:.2} s{}",
        i.inserted,
        i.candidates,
        i.events,
        i.first_step,
        i.nodes_at_start,
        s.nodes,
        i.bounded_critical_step,
        i.bounded_step_from,
        i.bounded_steps,
        s.steps,
        i.criterion_seconds,
        i.split_seconds,
        if s.energy.inserted > 0.0 {
            format!(
                "; energy brought in by the shifted elements {:.4e} N mm (in the balance)",
                s.energy.inserted
            )
        } else {
            String::new()
        },
    )
}

/// Refuses `requested` worker threads above the `cores` available unless
/// `oversubscribe`: the loop's workers spin while they wait for each
/// other, so extra threads only take cores from the ones doing the work.
pub fn check_threads(requested: usize, cores: usize, oversubscribe: bool) -> Result<(), Error> {
    if requested > cores && !oversubscribe {
        return Err(Error::InvalidValue {
            field: "threads".into(),
            reason: format!(
                "{requested} threads on {cores} available cores: the loop's workers spin while they \
                 wait, so threads beyond the cores make it slower; give at most {cores} (0: all), \
                 or --oversubscribe"
            ),
        });
    }
    Ok(())
}

/// Runs `hfdem run`.
pub fn execute(args: &RunArgs) -> Result<(), Error> {
    let (scene, mut checkpoint) = match &args.resume {
        Some(dir) => {
            let (file, mut scene) = crate::run::latest_checkpoint(dir)?;
            scene.output.dir = dir.clone();
            if let Some(t) = args.threads {
                scene.threads = t;
            }
            scene.validate()?;
            eprintln!("resuming {} from {}", dir.display(), file.path.display());
            (scene, Some(file))
        }
        None => (scene(args)?, None),
    };
    if args.print_scene {
        print!("{}", toml::to_string(&scene).unwrap_or_default());
        return Ok(());
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    check_threads(scene.threads, cores, args.oversubscribe)?;
    if scene.disk.is_some() {
        return execute_disk(&scene);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(scene.threads)
        .build()
        .map_err(|e| Error::InvalidValue {
            field: "threads".into(),
            reason: e.to_string(),
        })?;
    let result = pool.install(|| {
        let mut go = |p: &mut dyn Progress| match checkpoint.take() {
            Some(file) => continue_run(&scene, file, p, true),
            None => run(&scene, p, true),
        };
        if args.quiet {
            go(&mut Quiet)
        } else {
            let expected = 1.2 * scene.onset_strain();
            let bar = ProgressBar::new((expected * 1e6) as u64);
            bar.set_style(
                ProgressStyle::with_template("{elapsed_precise} [{bar:30}] strain {pos}e-6 {msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            bar.enable_steady_tick(Duration::from_millis(500));
            let mut p = Bar { bar, expected };
            let r = go(&mut p);
            p.bar.finish_and_clear();
            r
        }
    })?;
    println!("{}", summary_text(&result.summary));
    if result.summary.max_balance_error > 0.01 {
        eprintln!(
            "warning: energy balance error {:.2} % exceeds 1 %: the run is not energy-consistent (time step, loading rate?)",
            100.0 * result.summary.max_balance_error
        );
        if scene.cohesive.insertion == crate::scene::Insertion::Extrinsic
            && scene.cohesive.inserted_law == crate::scene::InsertedLaw::Rigid
        {
            eprintln!(
                "  with extrinsic insertion, facets arrested below s/K1 are stiffer than the step \
                 resolves: cohesive.inserted_law = \"shifted\" bounds them (docs/theory.md#shifted-insertion)"
            );
        }
    }
    println!("results in {}", scene.output.dir.display());
    Ok(())
}

/// One-paragraph text summary of a disk run.
pub fn disk_text(s: &Summary) -> String {
    let Some(d) = &s.disk else {
        return summary_text(s);
    };
    format!(
        "Brazilian disk D = {} mm, t = {} mm, h = {} mm: {} tets, {} cohesive elements; platens on {} + {} rim nodes (arc +-{} deg), closing at {} mm/s; dt = {:.3e} s, {} steps, {:.1} s ({:.1} ns per tet-step, {} threads)\n\
         P_max {:.4} N at approach {:.4e} mm: sigma_t = 2 P_max / (pi D t) = {:.2} MPa; stop: {:?}\n\
         damaged {} / failed {} facets; diametral offset (mean |x| / R of failed facets) {:.3}, {} within R/4 of x = 0, \
         {} under the platens (|z| > 0.8 R); {} fragments\n\
         platens' work {:.4e} N mm, integral of P d(approach) {:.4e} N mm; max balance error {:.3} % ({:.3} % to the peak)\n\
         Weibull (Hertz field): V_eff / V = {:.4}; weakest-link scaling predicts sigma_t = {:.3} x the [specimen] bar's direct tensile strength",
        d.diameter,
        d.thickness,
        d.h,
        s.tets,
        s.cohesive,
        d.platen_nodes[0],
        d.platen_nodes[1],
        d.loading_arc_deg,
        d.velocity,
        s.time_step.dt,
        s.steps,
        s.loop_seconds,
        s.ns_per_tet_step,
        s.threads,
        d.peak_load,
        d.approach_at_peak,
        d.tensile_strength,
        s.stop,
        s.damaged,
        s.failed,
        d.diametral_offset,
        d.failed_near_diameter,
        d.failed_under_platens,
        s.fragments,
        d.platen_work,
        d.load_work,
        100.0 * s.max_balance_error,
        100.0 * s.max_balance_error_to_peak,
        d.weibull_effective_volume,
        d.weibull_ratio_to_bar,
    )
}

/// Runs a disk scene (`hfdem run --disk`).
fn execute_disk(scene: &Scene) -> Result<(), Error> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(scene.threads)
        .build()
        .map_err(|e| Error::InvalidValue {
            field: "threads".into(),
            reason: e.to_string(),
        })?;
    let result = pool.install(|| crate::run::run_disk(scene, &mut Quiet, true))?;
    println!("{}", disk_text(&result.summary));
    println!("results in {}", scene.output.dir.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_above_the_cores_are_refused_naming_the_limit_works() {
        assert!(check_threads(0, 2, false).is_ok(), "0 means all cores");
        assert!(check_threads(2, 2, false).is_ok());
        let e = check_threads(100_000, 2, false).unwrap_err().to_string();
        assert!(
            e.contains("threads") && e.contains("at most 2") && e.contains("--oversubscribe"),
            "{e}"
        );
        assert!(check_threads(3, 2, true).is_ok());
    }
}
