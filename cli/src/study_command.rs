//! `hfdem study`: the paper's ensembles (`mesh`, `weibull`), the speed
//! against error sweep (`pareto`), intrinsic against extrinsic cohesive
//! elements (`insertion`) and `merge` of sharded study folders.
//! The defaults are the paper's (v0 = 1 mm/s, 3 realizations, Cases 1-4,
//! m0 = 9..13); every one is an option, so that a quick look can use a
//! high v0, fewer realizations and Case 1.

use std::path::PathBuf;

use crate::Error;
use crate::scene::Scene;
use crate::study::insertion::InsertionStudy;
use crate::study::mesh::MeshStudy;
use crate::study::pareto::ParetoStudy;
use crate::study::weibull::WeibullStudy;
use crate::study::{Ensemble, Execute, Execution, Plan, Shard, execute, merge};

/// `hfdem study` and its studies.
#[derive(Debug, Clone, clap::Args)]
pub struct StudyArgs {
    /// The study.
    #[command(subcommand)]
    pub study: StudyKind,
}

/// The studies.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum StudyKind {
    /// Section 3.1: Table 2 meshes x realizations (Figures 3a, 3b, 4).
    Mesh(MeshArgs),
    /// Section 3.2: Weibull moduli x realizations (Figures 5, 6a, 6b).
    Weibull(WeibullArgs),
    /// Speed against error of the direct tension scene (Pareto front).
    Pareto(ParetoArgs),
    /// Intrinsic against extrinsic cohesive elements (same facet strengths) and the conforming run, on Table 2 meshes.
    #[command(mut_arg("realizations", |a| a.default_value("1")))]
    Insertion(InsertionArgs),
    /// Merge the `runs/` of sharded study folders and write the outputs.
    Merge(MergeArgs),
}

/// Options every study takes.
#[derive(Debug, Clone, clap::Args)]
pub struct CommonArgs {
    /// Base scene (TOML); default: the built-in paper scene.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Realizations (seeds) per setting.
    #[arg(long, default_value_t = 3)]
    pub realizations: usize,
    /// Seed of the first realization (the others follow).
    #[arg(long, default_value_t = 1)]
    pub first_seed: u64,
    /// Top velocity v0 (mm/s); default: the scene's (the paper's 1 mm/s).
    #[arg(long)]
    pub v0: Option<f64>,
    /// Stop each run at this strain at the latest; default: the scene's.
    #[arg(long)]
    pub end_strain: Option<f64>,
    /// No VTU snapshots in the runs' folders.
    #[arg(long)]
    pub no_vtu: bool,
    /// Study folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard i of n (1-based), e.g. `--shard 2/4`; merge with `hfdem study merge`.
    #[arg(long, default_value = "1/1")]
    pub shard: String,
    /// Parallel runs (0: all cores); each run is single-threaded.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Options of `hfdem study mesh`.
#[derive(Debug, Clone, clap::Args)]
pub struct MeshArgs {
    /// Common options.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Table 2 cases.
    #[arg(long, value_delimiter = ',', default_values_t = [1u8, 2, 3, 4])]
    pub cases: Vec<u8>,
    /// Also run the weakest-link series m_a = +m0 (the paper's m_a = -11 is the first series).
    #[arg(long)]
    pub weakest_link: bool,
    /// Run only the weakest-link series.
    #[arg(long, conflicts_with = "weakest_link")]
    pub only_weakest_link: bool,
}

/// Options of `hfdem study weibull`.
#[derive(Debug, Clone, clap::Args)]
pub struct WeibullArgs {
    /// Common options.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Weibull moduli m0.
    #[arg(long, value_delimiter = ',', default_values_t = [9.0, 10.0, 11.0, 12.0, 13.0])]
    pub m0: Vec<f64>,
    /// Table 2 case of the runs.
    #[arg(long, default_value_t = 2)]
    pub case: u8,
    /// Facet area of Figure 5 (mm^2).
    #[arg(long, default_value_t = 0.01268)]
    pub area: f64,
    /// Monte Carlo samples per m0 for Figure 5.
    #[arg(long, default_value_t = 1_000_000)]
    pub samples: usize,
    /// Histogram bins of Figure 5.
    #[arg(long, default_value_t = 30)]
    pub bins: usize,
}

/// Options of `hfdem study pareto`.
#[derive(Debug, Clone, clap::Args)]
pub struct ParetoArgs {
    /// Common options (`--realizations` are the shared seeds; `--v0` is ignored, see `--ref-v0`).
    #[command(flatten)]
    pub common: CommonArgs,
    /// Reference v0 (mm/s).
    #[arg(long, default_value_t = 1.0)]
    pub ref_v0: f64,
    /// Reference fraction of the critical time step.
    #[arg(long, default_value_t = 0.5)]
    pub ref_safety: f64,
    /// v0 sweep (mm/s).
    #[arg(long, value_delimiter = ',', default_values_t = [3.0, 10.0, 30.0, 100.0, 300.0, 1000.0])]
    pub velocities: Vec<f64>,
    /// No ramped copies of the v0 sweep.
    #[arg(long)]
    pub no_ramps: bool,
    /// Ramp time as a fraction of the time to the onset strain sigma_0/E
    /// (sigma_0 of Eq. 8, the scene's `weibull.scale`).
    #[arg(long, default_value_t = 0.1)]
    pub ramp_fraction: f64,
    /// Further time step safeties the v0 sweep is combined with.
    #[arg(long, value_delimiter = ',', default_values_t = [0.9])]
    pub velocity_safeties: Vec<f64>,
    /// Time step safeties swept at the knob v0.
    #[arg(long, value_delimiter = ',', default_values_t = [0.25, 0.9])]
    pub safeties: Vec<f64>,
    /// Skip the paper's Eq. (9) time step.
    #[arg(long)]
    pub no_paper_rule: bool,
    /// Skip the other cohesive integration rule (Gauss against nodal).
    #[arg(long)]
    pub no_integration: bool,
    /// Other Table 2 cases at the knob v0 (empty: none), e.g. `--cases 2`.
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<u8>,
    /// v0 (mm/s) of the time step, integration and mesh knobs (default: the reference v0).
    #[arg(long)]
    pub knob_v0: Option<f64>,
    /// Adaptive loading: fast velocities (mm/s) until the first damage, each tried at every `--adaptive-v0`.
    #[arg(long, value_delimiter = ',')]
    pub fast_v0: Vec<f64>,
    /// The v0 (mm/s) adaptive loading slows down to (default: the knob v0).
    #[arg(long, value_delimiter = ',')]
    pub adaptive_v0: Vec<f64>,
    /// Mass scaling factors tried at the knob v0.
    #[arg(long, value_delimiter = ',')]
    pub mass_scalings: Vec<f64>,
    /// The v0 (mm/s) the other precision (f32 against the f64 base) is tried at.
    #[arg(long, value_delimiter = ',')]
    pub precision_v0: Vec<f64>,
}

/// Options of `hfdem study insertion` (one realization unless `--realizations`).
#[derive(Debug, Clone, clap::Args)]
pub struct InsertionArgs {
    /// Common options.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Table 2 cases (`--cases 1 2` or `--cases 1,2`).
    #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [1u8, 2, 3, 4])]
    pub cases: Vec<u8>,
}

/// Options of `hfdem study merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// Shard folders of one study.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Merged study folder (default: the first DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl CommonArgs {
    fn ensemble(&self) -> Result<Ensemble, Error> {
        let mut base = match &self.scene {
            Some(p) => Scene::read(p)?,
            None => Scene::default(),
        };
        if let Some(v) = self.v0 {
            base.loading.velocity = v;
        }
        if let Some(e) = self.end_strain {
            base.loading.end_strain = e;
        }
        if self.no_vtu {
            base.output.vtu = false;
        }
        base.threads = 1;
        base.validate()?;
        Ok(Ensemble {
            base,
            realizations: self.realizations,
            first_seed: self.first_seed,
        })
    }

    fn how(&self) -> Result<Execute, Error> {
        Ok(Execute {
            shard: Shard::parse(&self.shard)?,
            jobs: self.jobs,
            quiet: self.quiet,
        })
    }

    fn out(&self, default: &str) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from(default))
    }
}

/// The plan, folder and execution options of a study command.
pub fn plan(kind: &StudyKind) -> Result<Option<(Plan, PathBuf, Execute)>, Error> {
    Ok(Some(match kind {
        StudyKind::Mesh(a) => (
            Plan::Mesh(MeshStudy {
                ensemble: a.common.ensemble()?,
                cases: a.cases.clone(),
                paper_series: !a.only_weakest_link,
                weakest_link: a.weakest_link || a.only_weakest_link,
            }),
            a.common.out("study-mesh"),
            a.common.how()?,
        ),
        StudyKind::Weibull(a) => (
            Plan::Weibull(WeibullStudy {
                ensemble: a.common.ensemble()?,
                moduli: a.m0.clone(),
                case: a.case,
                figure5_area: a.area,
                samples: a.samples,
                bins: a.bins,
            }),
            a.common.out("study-weibull"),
            a.common.how()?,
        ),
        StudyKind::Pareto(a) => (
            Plan::Pareto(ParetoStudy {
                ensemble: a.common.ensemble()?,
                reference_velocity: a.ref_v0,
                reference_safety: a.ref_safety,
                velocities: a.velocities.clone(),
                ramps: !a.no_ramps,
                ramp_fraction: a.ramp_fraction,
                velocity_safeties: a.velocity_safeties.clone(),
                safeties: a.safeties.clone(),
                paper_rule: !a.no_paper_rule,
                other_integration: !a.no_integration,
                cases: a.cases.clone(),
                knob_velocity: a.knob_v0,
                fast_velocities: a.fast_v0.clone(),
                adaptive_velocities: a.adaptive_v0.clone(),
                mass_scalings: a.mass_scalings.clone(),
                precision_velocities: a.precision_v0.clone(),
            }),
            a.common.out("study-pareto"),
            a.common.how()?,
        ),
        StudyKind::Insertion(a) => (
            Plan::Insertion(InsertionStudy {
                ensemble: a.common.ensemble()?,
                cases: a.cases.clone(),
            }),
            a.common.out("study-insertion"),
            a.common.how()?,
        ),
        StudyKind::Merge(_) => return Ok(None),
    }))
}

fn summary_line(kind: &str, dir: &std::path::Path, ex: &Execution) -> String {
    format!(
        "study {kind}: {} runs planned, {} executed now, {} already done, {} left to other shards, {} failed, {} missing; report in {}",
        ex.planned,
        ex.executed,
        ex.skipped,
        ex.other_shards,
        ex.failed,
        ex.missing,
        dir.join("report.md").display()
    )
}

/// Runs `hfdem study ...`.
pub fn run(args: &StudyArgs) -> Result<(), Error> {
    if let StudyKind::Merge(m) = &args.study {
        let out = m.out.clone().unwrap_or_else(|| m.dirs[0].clone());
        let (plan, _, ex) = merge(&m.dirs, &out)?;
        println!("{}", summary_line(plan.kind(), &out, &ex));
        return Ok(());
    }
    if let Some((plan, dir, how)) = plan(&args.study)? {
        let (_, ex) = execute(&plan, &dir, how)?;
        println!("{}", summary_line(plan.kind(), &dir, &ex));
    }
    Ok(())
}
