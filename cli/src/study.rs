//! Studies: ensembles of direct tension runs that reproduce the paper's
//! figures (Section 3.1 mesh study, Section 3.2 Weibull study) and the
//! speed-against-error sweep the paper could not show.
//!
//! A study is a [`Plan`] (what to run, with the base scene) turned into a
//! list of [`RunSpec`]s, one per realization and setting. The engine
//! ([`execute`]) runs the pending ones in parallel, one single-threaded run
//! per core, each writing `runs/<id>/result.json` when it finishes, so that
//!
//! - a rerun skips finished runs (resume),
//! - `--shard i/n` runs only the specs whose index is `i mod n` (a fixed,
//!   deterministic assignment), and `hfdem study merge` gathers the
//!   `runs/` folders of the shards and writes the study's outputs.
//!
//! Each kind of study turns the [`Record`]s into CSV + JSON data, PNG + SVG
//! figures and a `report.md` ([`mesh`], [`weibull`], [`pareto`]).

pub mod figures;
pub mod mesh;
pub mod pareto;
pub mod weibull;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::run::{Quiet, Summary, run};
use crate::scene::Scene;

/// Which runs of a study this process does: those with `index % count == index_of_shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 0-based (`--shard i/n` takes 1-based `i`).
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// Parses `i/n` with 1 <= i <= n.
    pub fn parse(text: &str) -> Result<Self, Error> {
        let bad = || Error::InvalidValue {
            field: "--shard".into(),
            reason: format!("`{text}` is not i/n with 1 <= i <= n"),
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let i: usize = i.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if i == 0 || n == 0 || i > n {
            return Err(bad());
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }

    /// True if this shard runs the spec at `index` of the plan.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

/// A study: its kind with its options. Stored as `plan.json` in the study
/// folder so that `hfdem study merge` can rebuild the specs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Plan {
    /// Section 3.1: Table 2 meshes x realizations (Figures 3, 4).
    Mesh(mesh::MeshStudy),
    /// Section 3.2: Weibull moduli x realizations (Figures 5, 6).
    Weibull(weibull::WeibullStudy),
    /// Speed against error of the direct tension scene.
    Pareto(pareto::ParetoStudy),
}

impl Plan {
    /// The runs of the study, in their fixed order (shards index into it).
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        let specs = match self {
            Plan::Mesh(s) => s.specs(dir),
            Plan::Weibull(s) => s.specs(dir),
            Plan::Pareto(s) => s.specs(dir),
        }?;
        for s in &specs {
            s.scene.validate()?;
        }
        Ok(specs)
    }

    /// Writes the study's data, figures and report from the records found.
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
    ) -> Result<(), Error> {
        // The data every study writes, then the study's own figures and report.
        let stats = group_stats(specs, records);
        write_data(dir, specs, records, &stats)?;
        match self {
            Plan::Mesh(s) => s.write_outputs(dir, specs, records, &stats),
            Plan::Weibull(s) => s.write_outputs(dir, specs, records, &stats),
            Plan::Pareto(s) => s.write_outputs(dir, specs, records, &stats),
        }
    }

    /// True if a study folder planned as `old` can be resumed with this
    /// plan: every run both plans share has the same name and scene. For
    /// mesh and Weibull studies the plans must be equal; a Pareto study
    /// may add settings and seeds (its run names encode every knob except
    /// the base scene, the first seed, the reference and the ramp
    /// fraction, which must stay).
    pub fn resumes(&self, old: &Plan) -> bool {
        match (self, old) {
            (Plan::Pareto(new), Plan::Pareto(old)) => new.resumes(old),
            _ => self == old,
        }
    }

    /// The study's name.
    pub fn kind(&self) -> &'static str {
        match self {
            Plan::Mesh(_) => "mesh",
            Plan::Weibull(_) => "weibull",
            Plan::Pareto(_) => "pareto",
        }
    }
}

/// Options every study shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ensemble {
    /// The base scene every run starts from (the built-in default scene
    /// unless `--scene` names a file).
    pub base: Scene,
    /// Realizations per setting (the paper: 3).
    pub realizations: usize,
    /// Seed of the first realization; realization r uses `first_seed + r`
    /// (the facet strengths and the mesh).
    pub first_seed: u64,
}

impl Ensemble {
    /// The seeds of the realizations.
    pub fn seeds(&self) -> impl Iterator<Item = u64> + '_ {
        (0..self.realizations as u64).map(|r| self.first_seed + r)
    }
}

/// One run of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Unique, file-name-safe id; the run's folder is `runs/<id>`.
    pub id: String,
    /// The group it is aggregated in (a mesh case, an m0, a setting).
    pub group: String,
    /// The series (e.g. the paper's m_a or weakest-link scaling).
    pub series: String,
    /// Seed of the realization.
    pub seed: u64,
    /// The scene, with `output.dir` set to the run's folder.
    pub scene: Scene,
    /// Write the run's own outputs (CSV, summary, VTU, plot).
    pub write: bool,
}

/// What a study keeps of one run's [`Summary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Tets.
    pub tets: usize,
    /// Cohesive elements.
    pub cohesive: usize,
    /// Mean cohesive facet area (mm^2).
    pub mean_facet_area: f64,
    /// Tensile strength: peak engineering stress (MPa).
    pub strength: f64,
    /// Strain at the peak.
    pub strain_at_peak: f64,
    /// Elastic modulus (MPa), fitted between 10 % and 50 % of the peak.
    pub modulus: Option<f64>,
    /// Fragments at the end.
    pub fragments: usize,
    /// Failed cohesive elements at the end.
    pub failed: usize,
    /// Failed facets whose normal lies within 30 degrees of z (crack perpendicular to the load).
    pub failed_within_30deg_of_z: usize,
    /// Dissipated energy at the end (N mm).
    pub dissipated: f64,
    /// External work at the end (N mm).
    pub external_work: f64,
    /// Largest relative energy balance error.
    pub max_balance_error: f64,
    /// Facet strengths capped to the law's limit.
    pub capped_strengths: usize,
    /// Time step (s).
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Why the run stopped.
    pub stop: String,
    /// Wall time of the explicit loop (s).
    pub loop_seconds: f64,
    /// Wall time of the setup (s).
    pub setup_seconds: f64,
    /// Loop wall time per tet per step (ns).
    pub ns_per_tet_step: f64,
}

impl Measures {
    /// The measures of a run's summary.
    pub fn of(s: &Summary) -> Self {
        Measures {
            tets: s.tets,
            cohesive: s.cohesive,
            mean_facet_area: s.mean_facet_area,
            strength: s.peak_stress,
            strain_at_peak: s.strain_at_peak,
            modulus: s.modulus,
            fragments: s.fragments,
            failed: s.failed,
            failed_within_30deg_of_z: s.failed_within_30deg_of_z,
            dissipated: s.energy.dissipated,
            external_work: s.external_work,
            max_balance_error: s.max_balance_error,
            capped_strengths: s.capped_strengths,
            dt: s.time_step.dt,
            steps: s.steps,
            stop: serde_json::to_value(s.stop)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
            loop_seconds: s.loop_seconds,
            setup_seconds: s.setup_seconds,
            ns_per_tet_step: s.ns_per_tet_step,
        }
    }

    /// Wall time of the run: setup and loop (s).
    pub fn wall_seconds(&self) -> f64 {
        self.loop_seconds + self.setup_seconds
    }

    /// The same with the wall-time fields zeroed: what must not depend on
    /// the machine, the shard or the number of parallel runs.
    pub fn without_timing(&self) -> Self {
        Measures {
            loop_seconds: 0.0,
            setup_seconds: 0.0,
            ns_per_tet_step: 0.0,
            ..self.clone()
        }
    }
}

/// One finished run: `runs/<id>/result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The spec's id.
    pub id: String,
    /// The spec's group.
    pub group: String,
    /// The spec's series.
    pub series: String,
    /// The seed.
    pub seed: u64,
    /// The measures, or `None` if the run failed.
    pub measures: Option<Measures>,
    /// Why the run failed (e.g. unstable), if it did.
    pub error: Option<String>,
    /// The stress-strain curve: (strain, stress in MPa) per row.
    pub curve: Vec<[f64; 2]>,
}

impl Record {
    /// The stress-strain curve as a plot line (strain in 10^-3, MPa).
    pub fn curve_series(&self, label: String, color: usize) -> figures::Series {
        figures::Series {
            label,
            color,
            kind: figures::Kind::Line,
            points: self.curve.iter().map(|p| (p[0] * 1e3, p[1])).collect(),
        }
    }
}

impl Record {
    /// The record with wall times zeroed (see [`Measures::without_timing`]).
    pub fn without_timing(&self) -> Self {
        Record {
            measures: self.measures.as_ref().map(Measures::without_timing),
            ..self.clone()
        }
    }
}

/// What [`execute`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Execution {
    /// Runs in the plan.
    pub planned: usize,
    /// Runs this call executed.
    pub executed: usize,
    /// Runs of this shard skipped because their result existed.
    pub skipped: usize,
    /// Runs left to other shards.
    pub other_shards: usize,
    /// Runs (executed now or before) that failed.
    pub failed: usize,
    /// Runs of the plan without a result in the folder.
    pub missing: usize,
}

/// How to execute a plan.
#[derive(Debug, Clone, Copy, Default)]
pub struct Execute {
    /// This process's shard.
    pub shard: Shard,
    /// Parallel runs (0: all cores).
    pub jobs: usize,
    /// No progress bar.
    pub quiet: bool,
}

const RESULT: &str = "result.json";
const PLAN: &str = "plan.json";

fn json<T: Serialize>(path: &Path, value: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(value).map_err(|e| Error::io(path, std::io::Error::other(e)))
}

/// Reads a run's result, `None` if absent or unreadable (then it is rerun).
pub fn read_record(dir: &Path, id: &str) -> Option<Record> {
    let text = std::fs::read_to_string(dir.join("runs").join(id).join(RESULT)).ok()?;
    let r: Record = serde_json::from_str(&text).ok()?;
    (r.id == id).then_some(r)
}

/// Writes a run's result atomically (temporary file, then rename), so a
/// killed study never leaves a half-written result that resume would trust.
fn write_record(dir: &Path, record: &Record) -> Result<(), Error> {
    let run_dir = dir.join("runs").join(&record.id);
    std::fs::create_dir_all(&run_dir).map_err(|e| Error::io(&run_dir, e))?;
    let tmp = run_dir.join("result.json.tmp");
    std::fs::write(&tmp, json(&tmp, record)?).map_err(|e| Error::io(&tmp, e))?;
    let path = run_dir.join(RESULT);
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))
}

/// Runs one spec, single-threaded, and records the outcome.
fn run_one(spec: &RunSpec) -> Result<Record, Error> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::InvalidValue {
            field: "threads".into(),
            reason: e.to_string(),
        })?;
    let mut scene = spec.scene.clone();
    scene.threads = 1;
    let outcome = pool.install(|| run(&scene, &mut Quiet, spec.write));
    let (measures, error, curve) = match outcome {
        Ok(r) => (
            Some(Measures::of(&r.summary)),
            None,
            r.rows.iter().map(|row| [row.strain, row.stress]).collect(),
        ),
        // A failed run (e.g. unstable at a too large step) is a result of
        // the study too; I/O errors are not.
        Err(e @ Error::Io { .. }) => return Err(e),
        Err(e) => (None, Some(e.to_string()), Vec::new()),
    };
    Ok(Record {
        id: spec.id.clone(),
        group: spec.group.clone(),
        series: spec.series.clone(),
        seed: spec.seed,
        measures,
        error,
        curve,
    })
}

fn progress_bar(len: usize, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(len as u64);
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs  {msg}  ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.enable_steady_tick(Duration::from_millis(500));
    }
    bar
}

/// Runs this shard's pending specs of `plan` in `dir`, in parallel, then
/// writes the study's outputs from every result present in `dir` (a shard
/// writes them for its share; `merge` for all).
pub fn execute(plan: &Plan, dir: &Path, how: Execute) -> Result<(Vec<Option<Record>>, Execution), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let specs = plan.specs(dir)?;
    let plan_path = dir.join(PLAN);
    if plan_path.exists() && !read_plan(dir).is_ok_and(|old| plan.resumes(&old)) {
        return Err(Error::InvalidValue {
            field: "--out".into(),
            reason: format!(
                "{} holds a different {} study (plan.json); resume needs the same options, or use another folder",
                dir.display(),
                plan.kind()
            ),
        });
    }
    crate::output::write_text(dir, PLAN, &json(&plan_path, plan)?)?;
    let mut ex = Execution {
        planned: specs.len(),
        ..Execution::default()
    };
    let mut pending = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        if !how.shard.owns(i) {
            ex.other_shards += 1;
        } else if read_record(dir, &spec.id).is_some() {
            ex.skipped += 1;
        } else {
            pending.push(spec);
        }
    }
    let jobs = if how.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        how.jobs
    }
    .max(1);
    // Plain worker threads pulling the next pending run: a rayon worker
    // would steal further runs while it waits for a run's own pool, and
    // start more runs than cores.
    let bar = progress_bar(pending.len(), how.quiet);
    let first_error: Mutex<Option<Error>> = Mutex::new(None);
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(pending.len()) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = pending.get(k) else { break };
                    if first_error.lock().map(|e| e.is_some()).unwrap_or(true) {
                        break;
                    }
                    match run_one(spec).and_then(|r| write_record(dir, &r).map(|()| r)) {
                        Ok(r) => bar.set_message(match &r.measures {
                            Some(m) => {
                                format!("{}: {:.1} MPa in {:.1} s", r.id, m.strength, m.wall_seconds())
                            }
                            None => format!("{}: failed", r.id),
                        }),
                        Err(e) => {
                            if let Ok(mut slot) = first_error.lock() {
                                slot.get_or_insert(e);
                            }
                        }
                    }
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    ex.executed = pending.len();
    let records = collect(dir, &specs);
    ex.failed = records.iter().flatten().filter(|r| r.measures.is_none()).count();
    ex.missing = records.iter().filter(|r| r.is_none()).count();
    plan.write_outputs(dir, &specs, &records)?;
    Ok((records, ex))
}

/// The records of `specs` present in `dir`, in the plan's order.
pub fn collect(dir: &Path, specs: &[RunSpec]) -> Vec<Option<Record>> {
    specs.iter().map(|s| read_record(dir, &s.id)).collect()
}

/// Reads a study folder's `plan.json`.
pub fn read_plan(dir: &Path) -> Result<Plan, Error> {
    let path = dir.join(PLAN);
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::SceneFile {
        path: path.clone(),
        line: e.line(),
        reason: e.to_string(),
    })
}

fn copy_dir(from: &Path, to: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(to).map_err(|e| Error::io(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let entry = entry.map_err(|e| Error::io(from, e))?;
        let src = entry.path();
        let dst = to.join(entry.file_name());
        if src.is_dir() {
            copy_dir(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(|e| Error::io(&src, e))?;
        }
    }
    Ok(())
}

/// `hfdem study merge`: gathers the finished runs of the shard folders
/// `dirs` (which must hold the same plan) into `out` and writes the study's
/// outputs there. `out` may be one of `dirs`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Plan, Vec<Option<Record>>, Execution), Error> {
    let first = dirs.first().ok_or_else(|| Error::InvalidValue {
        field: "DIR".into(),
        reason: "give at least one study folder".into(),
    })?;
    let plan = read_plan(first)?;
    for d in &dirs[1..] {
        if read_plan(d)? != plan {
            return Err(Error::InvalidValue {
                field: "DIR".into(),
                reason: format!("{} holds a different plan from {}", d.display(), first.display()),
            });
        }
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let specs = plan.specs(out)?;
    for spec in &specs {
        if read_record(out, &spec.id).is_some() {
            continue;
        }
        if let Some(d) = dirs.iter().find(|d| read_record(d, &spec.id).is_some()) {
            copy_dir(&d.join("runs").join(&spec.id), &out.join("runs").join(&spec.id))?;
        }
    }
    let plan_path = out.join(PLAN);
    crate::output::write_text(out, PLAN, &json(&plan_path, &plan)?)?;
    let records = collect(out, &specs);
    let ex = Execution {
        planned: specs.len(),
        failed: records.iter().flatten().filter(|r| r.measures.is_none()).count(),
        missing: records.iter().filter(|r| r.is_none()).count(),
        ..Execution::default()
    };
    plan.write_outputs(out, &specs, &records)?;
    Ok((plan, records, ex))
}

/// Mean, sample standard deviation, min and max of a sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for n < 2).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Moments {
    /// The moments of `xs` (all NaN when empty).
    pub fn of(xs: &[f64]) -> Self {
        let n = xs.len();
        if n == 0 {
            return Moments {
                n,
                mean: f64::NAN,
                std: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
            };
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Moments {
            n,
            mean,
            std: var.sqrt(),
            min: xs.iter().copied().fold(f64::INFINITY, f64::min),
            max: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// The change of a mean from one group to another, with the scatter that
/// says whether the realizations resolve it: what a report's sentence about
/// a trend is computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// Mean of the first group.
    pub from: f64,
    /// Mean of the second group.
    pub to: f64,
    /// Twice the standard error of `to - from`, `2 sqrt(s_a^2/n_a +
    /// s_b^2/n_b)`; `None` if a group has fewer than two values (its
    /// scatter is unknown).
    pub two_se: Option<f64>,
}

impl Change {
    /// From group `a` to group `b`.
    pub fn between(a: &Moments, b: &Moments) -> Self {
        let two_se = (a.n >= 2 && b.n >= 2)
            .then(|| 2.0 * (a.std * a.std / a.n as f64 + b.std * b.std / b.n as f64).sqrt());
        Change {
            from: a.mean,
            to: b.mean,
            two_se,
        }
    }

    /// `to - from`.
    pub fn diff(&self) -> f64 {
        self.to - self.from
    }

    /// `(to - from) / from`.
    pub fn relative(&self) -> f64 {
        self.diff() / self.from
    }

    /// True if the change exceeds twice its standard error; `None` if the
    /// scatter is unknown.
    pub fn resolved(&self) -> Option<bool> {
        self.two_se.map(|e| self.diff().abs() > e)
    }

    /// How the change compares with its scatter, in words (`unit`: of the
    /// means, e.g. "MPa").
    pub fn resolution(&self, unit: &str) -> String {
        match self.two_se {
            Some(e) if self.diff().abs() > e => {
                format!("beyond twice its standard error, {e:.1} {unit}")
            }
            Some(e) => format!("within twice its standard error, {e:.1} {unit}: not resolved"),
            None => "a single realization: its scatter is unknown".into(),
        }
    }
}

/// A relative change as a signed percentage, with two decimals below 1 %.
pub fn signed_percent(x: f64) -> String {
    if (100.0 * x).abs() < 1.0 {
        format!("{:+.2} %", 100.0 * x)
    } else {
        format!("{:+.1} %", 100.0 * x)
    }
}

/// Per-group statistics of a study: the rows of `groups.csv` and the
/// report's tables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupStats {
    /// Series.
    pub series: String,
    /// Group.
    pub group: String,
    /// Runs planned in the group.
    pub planned: usize,
    /// Runs that failed.
    pub failed: usize,
    /// Strength (MPa).
    pub strength: Moments,
    /// Modulus (GPa).
    pub modulus_gpa: Moments,
    /// Strain at the peak.
    pub strain_at_peak: Moments,
    /// Fragments.
    pub fragments: Moments,
    /// Share of the failed facets within 30 degrees of z.
    pub near_z_share: Moments,
    /// Wall time per run (s).
    pub wall_seconds: Moments,
    /// Steps per run.
    pub steps: Moments,
    /// ns per tet-step.
    pub ns_per_tet_step: Moments,
    /// Mean cohesive facet area (mm^2).
    pub mean_facet_area: Moments,
}

/// Groups the records by (series, group) in the order the specs first name them.
pub fn group_stats(specs: &[RunSpec], records: &[Option<Record>]) -> Vec<GroupStats> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for s in specs {
        let k = (s.series.clone(), s.group.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(series, group)| {
            let mine: Vec<&Record> = specs
                .iter()
                .zip(records)
                .filter(|(s, _)| s.series == series && s.group == group)
                .filter_map(|(_, r)| r.as_ref())
                .collect();
            let planned = specs
                .iter()
                .filter(|s| s.series == series && s.group == group)
                .count();
            let ms: Vec<&Measures> = mine.iter().filter_map(|r| r.measures.as_ref()).collect();
            let m = |f: &dyn Fn(&Measures) -> Option<f64>| {
                Moments::of(&ms.iter().filter_map(|m| f(m)).collect::<Vec<_>>())
            };
            GroupStats {
                planned,
                failed: mine.len() - ms.len(),
                strength: m(&|m| Some(m.strength)),
                modulus_gpa: m(&|m| m.modulus.map(|e| e / 1e3)),
                strain_at_peak: m(&|m| Some(m.strain_at_peak)),
                fragments: m(&|m| Some(m.fragments as f64)),
                near_z_share: m(&|m| {
                    (m.failed > 0).then(|| m.failed_within_30deg_of_z as f64 / m.failed as f64)
                }),
                wall_seconds: m(&|m| Some(m.wall_seconds())),
                steps: m(&|m| Some(m.steps as f64)),
                ns_per_tet_step: m(&|m| Some(m.ns_per_tet_step)),
                mean_facet_area: m(&|m| Some(m.mean_facet_area)),
                series,
                group,
            }
        })
        .collect()
}

/// The per-group table of a report (markdown): strength mean, std, min,
/// max; modulus; strain at peak; fragments; wall time; steps; ns per tet-step.
pub fn group_table(stats: &[GroupStats]) -> String {
    let mut out = String::from(
        "| series | group | runs | strength mean (MPa) | std | min | max | modulus (GPa) | strain at peak (1e-3) | fragments | near-z share of failed facets | wall time (s) | steps | ns per tet-step |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for g in stats {
        let s = &g.strength;
        let _ = writeln!(
            out,
            "| {} | {} | {}/{}{} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} ± {:.1} | {:.3} | {:.1} | {:.2} | {:.1} | {:.0} | {:.1} |",
            g.series,
            g.group,
            s.n,
            g.planned,
            if g.failed > 0 {
                format!(" ({} failed)", g.failed)
            } else {
                String::new()
            },
            s.mean,
            s.std,
            s.min,
            s.max,
            g.modulus_gpa.mean,
            g.modulus_gpa.std,
            g.strain_at_peak.mean * 1e3,
            g.fragments.mean,
            g.near_z_share.mean,
            g.wall_seconds.mean,
            g.steps.mean,
            g.ns_per_tet_step.mean,
        );
    }
    out
}

/// One line per run as CSV.
pub fn runs_csv(specs: &[RunSpec], records: &[Option<Record>]) -> String {
    let mut out = String::from(
        "id,series,group,seed,status,strength_mpa,strain_at_peak,modulus_gpa,fragments,failed_facets,failed_near_z,\
         dissipated_nmm,external_work_nmm,max_balance_error,dt_s,steps,wall_s,ns_per_tet_step,tets,mean_facet_area_mm2,stop\n",
    );
    for (s, r) in specs.iter().zip(records) {
        let _ = write!(out, "{},{},{},{},", s.id, s.series, s.group, s.seed);
        match r.as_ref().map(|r| (&r.measures, &r.error)) {
            None => out.push_str("missing,,,,,,,,,,,,,,,,\n"),
            Some((None, e)) => {
                let _ = writeln!(
                    out,
                    "failed: {},,,,,,,,,,,,,,,,",
                    e.as_deref().unwrap_or("").replace([',', '\n'], ";")
                );
            }
            Some((Some(m), _)) => {
                let _ = writeln!(
                    out,
                    "ok,{:.6},{:.6e},{},{},{},{},{:.6e},{:.6e},{:.4e},{:.6e},{},{:.3},{:.2},{},{:.6e},{}",
                    m.strength,
                    m.strain_at_peak,
                    m.modulus.map(|e| format!("{:.4}", e / 1e3)).unwrap_or_default(),
                    m.fragments,
                    m.failed,
                    m.failed_within_30deg_of_z,
                    m.dissipated,
                    m.external_work,
                    m.max_balance_error,
                    m.dt,
                    m.steps,
                    m.wall_seconds(),
                    m.ns_per_tet_step,
                    m.tets,
                    m.mean_facet_area,
                    m.stop,
                );
            }
        }
    }
    out
}

/// Per-group statistics as CSV.
pub fn groups_csv(stats: &[GroupStats]) -> String {
    let mut out = String::from(
        "series,group,runs,failed,strength_mean_mpa,strength_std_mpa,strength_min_mpa,strength_max_mpa,\
         modulus_mean_gpa,modulus_std_gpa,strain_at_peak_mean,fragments_mean,near_z_share_mean,wall_mean_s,steps_mean,ns_per_tet_step_mean,mean_facet_area_mm2\n",
    );
    for g in stats {
        let _ = writeln!(
            out,
            "{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6e},{:.3},{:.4},{:.3},{:.1},{:.3},{:.6e}",
            g.series,
            g.group,
            g.strength.n,
            g.failed,
            g.strength.mean,
            g.strength.std,
            g.strength.min,
            g.strength.max,
            g.modulus_gpa.mean,
            g.modulus_gpa.std,
            g.strain_at_peak.mean,
            g.fragments.mean,
            g.near_z_share.mean,
            g.wall_seconds.mean,
            g.steps.mean,
            g.ns_per_tet_step.mean,
            g.mean_facet_area.mean,
        );
    }
    out
}

/// The data every study writes: `runs.csv`, `groups.csv` and `results.json`
/// (plan-ordered records, `null` for missing runs, and the group statistics).
pub fn write_data(
    dir: &Path,
    specs: &[RunSpec],
    records: &[Option<Record>],
    stats: &[GroupStats],
) -> Result<(), Error> {
    crate::output::write_text(dir, "runs.csv", &runs_csv(specs, records))?;
    crate::output::write_text(dir, "groups.csv", &groups_csv(stats))?;
    #[derive(Serialize)]
    struct Doc<'a> {
        records: &'a [Option<Record>],
        groups: &'a [GroupStats],
    }
    let path = dir.join("results.json");
    crate::output::write_text(
        dir,
        "results.json",
        &json(
            &path,
            &Doc {
                records,
                groups: stats,
            },
        )?,
    )?;
    Ok(())
}

/// A report's header: what ran, how many results there are, what is missing.
pub fn report_header(title: &str, specs: &[RunSpec], records: &[Option<Record>]) -> String {
    let mut out = format!("# {title}\n\n");
    let done = records.iter().flatten().count();
    let failed = records.iter().flatten().filter(|r| r.measures.is_none()).count();
    let _ = writeln!(
        out,
        "{done} of {} runs have results ({failed} failed).{}\n",
        specs.len(),
        if done < specs.len() {
            " **Partial study**: the tables cover only the runs present (run the other shards and `hfdem study merge`)."
        } else {
            ""
        }
    );
    for r in records.iter().flatten() {
        if let Some(e) = &r.error {
            let _ = writeln!(out, "- run `{}` failed: {e}", r.id);
        }
    }
    if failed > 0 {
        out.push('\n');
    }
    out
}

/// Formats a number for a file name (`10`, `10.5`, `0.25`).
pub fn tag(x: f64) -> String {
    let s = format!("{x}");
    s.replace('-', "m")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_parse_works() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 1, count: 3 });
        assert!(Shard::parse("0/3").is_err());
        assert!(Shard::parse("4/3").is_err());
        assert!(Shard::parse("x").is_err());
        let s = [Shard::parse("1/2").unwrap(), Shard::parse("2/2").unwrap()];
        for i in 0..10 {
            assert_eq!(s.iter().filter(|s| s.owns(i)).count(), 1);
        }
    }

    #[test]
    fn change_resolution_works() {
        let a = Moments::of(&[100.0, 102.0, 98.0]);
        let b = Moments::of(&[120.0, 122.0, 118.0]);
        let c = Change::between(&a, &b);
        assert_eq!((c.diff(), c.relative()), (20.0, 0.2));
        assert_eq!(c.resolved(), Some(true));
        assert!(c.resolution("MPa").starts_with("beyond"));
        let near = Moments::of(&[101.0, 103.0, 99.0]);
        assert_eq!(Change::between(&a, &near).resolved(), Some(false));
        assert_eq!(Change::between(&Moments::of(&[1.0]), &b).resolved(), None);
    }

    #[test]
    fn moments_works() {
        let m = Moments::of(&[1.0, 2.0, 3.0]);
        assert_eq!((m.n, m.mean, m.std, m.min, m.max), (3, 2.0, 1.0, 1.0, 3.0));
        assert!(Moments::of(&[]).mean.is_nan());
    }
}
