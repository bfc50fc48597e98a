//! `hfdem study`: the paper's ensembles (`mesh`, `weibull`), the speed
//! against error sweep (`pareto`), intrinsic against extrinsic cohesive
//! elements (`insertion`), strength models and laws against mesh size
//! (`convergence`) and `merge` of sharded study folders.
//! The defaults are the paper's (v0 = 1 mm/s, 3 realizations, Cases 1-4,
//! m0 = 9..13); every one is an option, so that a quick look can use a
//! high v0, fewer realizations and Case 1.

use std::path::PathBuf;

use crate::Error;
use crate::scene::{CheckpointEvery, InitialVelocity, Scene};
use crate::study::convergence::{ConvergenceStudy, Law, Model, Pair, STUDY_INITIAL, STUDY_VELOCITY};
use crate::study::insertion::InsertionStudy;
use crate::study::mesh::MeshStudy;
use crate::study::pareto::ParetoStudy;
use crate::study::rate::{CUBE, Cube, RATES, RateStudy};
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
    /// Strength models x cohesive laws against mesh size (Table 2 cases and finer), with the rate check; 5 realizations and v0 = 50 mm/s unless told.
    #[command(
        mut_arg("realizations", |a| a.default_value("5")),
        mut_arg("v0", |a| a.help("Top velocity v0 (mm/s); default: 50 on the built-in scene, the scene's own with --scene"))
    )]
    Convergence(ConvergenceArgs),
    /// Dynamic tension across strain rates (linear start, both ends driven) with fragment statistics against the rate laws; 5 realizations unless told.
    #[command(
        mut_arg("realizations", |a| a.default_value("5")),
        mut_arg("v0", |a| a.help("Not used: each rate sets v0 = rate x Lz (refused if given)"))
    )]
    Rate(RateArgs),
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
    /// Initial velocity: `rest` (the paper's) or `linear` in z, the field of
    /// the applied strain rate (no start-up stress wave); default: the scene's.
    #[arg(long)]
    pub initial: Option<InitialVelocity>,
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
    /// Run only these runs (ids as in `runs/`, e.g. `paper-intrinsic-case4-s1-v1`),
    /// in the plan's order; the others stay pending.
    #[arg(long, num_args = 1..)]
    pub only: Vec<String>,
    /// Parallel runs (0: all cores); each run is single-threaded.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Each run writes checkpoints this often (steps, e.g. `20000`, or wall
    /// seconds, e.g. `600s`) into its folder, and a run killed with the
    /// study resumes from its newest usable one when the study is run
    /// again (runs with extrinsic insertion have none yet).
    #[arg(long, value_parser = parse_checkpoint_every)]
    pub checkpoint_every: Option<CheckpointEvery>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `--checkpoint-every`: as `output.checkpoint_every` in a scene file.
fn parse_checkpoint_every(text: &str) -> Result<CheckpointEvery, String> {
    let t = text.trim();
    let value = match t.parse::<u64>() {
        Ok(n) => serde_json::Value::from(n),
        Err(_) => serde_json::Value::from(t),
    };
    serde_json::from_value(value).map_err(|e| e.to_string())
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

/// Options of `hfdem study rate`.
#[derive(Debug, Clone, clap::Args)]
pub struct RateArgs {
    /// Common options.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Strain rates eps_dot = v0 / Lz (1/s).
    #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = RATES)]
    pub rates: Vec<f64>,
    /// Table 2 mesh case.
    #[arg(long, default_value_t = 1)]
    pub case: u8,
    /// Strength model and cohesive law (`model-law`, as in `study convergence`).
    #[arg(long, default_value = "flaws-extrinsic")]
    pub series: Pair,
    /// From this strain rate (1/s) up, also a cube under uniform expansion (0: none).
    #[arg(long, default_value_t = CUBE.from)]
    pub cube_from: f64,
    /// The cube's side (mm).
    #[arg(long, default_value_t = CUBE.size)]
    pub cube_size: f64,
    /// The cube's mesh size (mm, the box mesher's h).
    #[arg(long, default_value_t = CUBE.h)]
    pub cube_h: f64,
}

/// Options of `hfdem study convergence` (5 realizations on the cases
/// unless `--realizations`; v0 = 50 mm/s unless `--v0` or `--scene`).
#[derive(Debug, Clone, clap::Args)]
pub struct ConvergenceArgs {
    /// Common options (`--v0`: the study's v0, default 50 mm/s on the
    /// built-in scene and the scene's own with `--scene`).
    #[command(flatten)]
    pub common: CommonArgs,
    /// Table 2 cases, every series on each (`--cases` alone: none).
    #[arg(long, num_args = 0.., value_delimiter = ',', default_values_t = [1u8, 2, 3, 4])]
    pub cases: Vec<u8>,
    /// Mesh sizes past the cases (mm, the box mesher's h), the paper's series and `--best` only (`--h` alone: none).
    #[arg(long = "h", num_args = 0.., value_delimiter = ',', default_values_t = [0.05, 0.035])]
    pub fine_h: Vec<f64>,
    /// Realizations (seeds from `--first-seed`) on the fine meshes.
    #[arg(long, default_value_t = 2)]
    pub fine_realizations: usize,
    /// Strength models on the cases: paper (Eq. 8, the scene's m_a), weakest-link (m_a = +m0), flaws.
    #[arg(long, value_delimiter = ',', default_values_t = Model::ALL)]
    pub models: Vec<Model>,
    /// Cohesive laws on the cases: intrinsic, scaled (K1 = alpha E / h_facet), extrinsic (shifted law).
    #[arg(long, value_delimiter = ',', default_values_t = Law::ALL)]
    pub laws: Vec<Law>,
    /// The series run with paper-intrinsic on the fine meshes and in the rate check.
    #[arg(long, default_value = "flaws-extrinsic")]
    pub best: Pair,
    /// Table 2 cases of the rate check, first seed (`--rate-cases` alone: no check).
    #[arg(long, num_args = 0.., value_delimiter = ',', default_values_t = [2u8, 3, 4])]
    pub rate_cases: Vec<u8>,
    /// The rate check's v0 (mm/s; the paper's).
    #[arg(long, default_value_t = 1.0)]
    pub rate_velocity: f64,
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
        if let Some(i) = self.initial {
            base.loading.initial = i;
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
            only: self.only.clone(),
            jobs: self.jobs,
            quiet: self.quiet,
            checkpoint_every: self.checkpoint_every,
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
        StudyKind::Convergence(a) => {
            let mut ensemble = a.common.ensemble()?;
            if a.common.scene.is_none() {
                if a.common.v0.is_none() {
                    ensemble.base.loading.velocity = STUDY_VELOCITY;
                }
                if a.common.initial.is_none() {
                    ensemble.base.loading.initial = STUDY_INITIAL;
                }
            }
            (
                Plan::Convergence(ConvergenceStudy {
                    ensemble,
                    cases: a.cases.clone(),
                    fine_h: a.fine_h.clone(),
                    fine_realizations: a.fine_realizations,
                    models: a.models.clone(),
                    laws: a.laws.clone(),
                    best: a.best,
                    rate_cases: a.rate_cases.clone(),
                    rate_velocity: a.rate_velocity,
                }),
                a.common.out("studies/convergence"),
                a.common.how()?,
            )
        }
        StudyKind::Rate(a) => {
            if a.common.v0.is_some() {
                return Err(Error::InvalidValue {
                    field: "--v0".into(),
                    reason: "the rate study sets v0 = rate x Lz for each rate (give --rates)".into(),
                });
            }
            (
                Plan::Rate(RateStudy {
                    ensemble: a.common.ensemble()?,
                    rates: a.rates.clone(),
                    case: a.case,
                    pair: a.series,
                    cube: (a.cube_from > 0.0).then_some(Cube {
                        from: a.cube_from,
                        size: a.cube_size,
                        h: a.cube_h,
                    }),
                }),
                a.common.out("studies/rate"),
                a.common.how()?,
            )
        }
        StudyKind::Merge(_) => return Ok(None),
    }))
}

fn summary_line(kind: &str, dir: &std::path::Path, ex: &Execution) -> String {
    format!(
        "study {kind}: {} runs planned, {} executed now, {} already done, {} left to other shards, {} left out by --only, {} failed, {} missing; report in {}",
        ex.planned,
        ex.executed,
        ex.skipped,
        ex.other_shards,
        ex.left_out,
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

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(subcommand)]
        study: StudyKind,
    }

    fn convergence(args: &[&str]) -> ConvergenceStudy {
        let cli = Cli::try_parse_from(std::iter::once("study").chain(args.iter().copied())).unwrap();
        match plan(&cli.study).unwrap() {
            Some((Plan::Convergence(s), dir, _)) => {
                assert_eq!(dir, PathBuf::from("studies/convergence"));
                s
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn convergence_defaults_and_command_round_trip_works() {
        let s = convergence(&["convergence"]);
        assert_eq!(s.ensemble.base.loading.velocity, STUDY_VELOCITY);
        assert_eq!(s.ensemble.base.loading.initial, STUDY_INITIAL);
        assert_eq!((s.ensemble.realizations, s.fine_realizations), (5, 2));
        assert_eq!(
            (s.cases.as_slice(), s.fine_h.as_slice()),
            (&[1, 2, 3, 4][..], &[0.05, 0.035][..])
        );
        assert_eq!(
            (s.models.len(), s.laws.len(), s.best.name()),
            (3, 3, "flaws-extrinsic".into())
        );
        assert_eq!((s.rate_cases.as_slice(), s.rate_velocity), (&[2, 3, 4][..], 1.0));
        // studies/README.md: 4 x 9 x 5 on the cases, 2 x 2 x 2 fine, 3 x 2 slow (their twins are case runs).
        assert_eq!(s.runs().len(), 180 + 8 + 6);
        // The report's command plans the same study, empty lists included.
        let other = convergence(&[
            "convergence",
            "--v0",
            "50",
            "--initial",
            "rest",
            "--cases",
            "--h",
            "0.2",
            "--rate-cases",
            "--models",
            "flaws",
            "--best",
            "weakest-link-scaled",
        ]);
        assert_eq!((other.cases.len(), other.rate_cases.len()), (0, 0));
        assert_eq!(other.ensemble.base.loading.velocity, 50.0);
        assert_eq!(other.ensemble.base.loading.initial, InitialVelocity::Rest);
        for study in [s, other] {
            let command = study.command();
            let words: Vec<&str> = command.split_whitespace().skip(2).collect();
            assert_eq!(convergence(&words), study, "{command}");
        }
    }
}
