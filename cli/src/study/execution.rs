//! Executing a plan: this shard's pending runs in parallel, one
//! single-threaded run per core, each recorded when it finishes.

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;

use super::plan::{PLAN, Plan, read_plan};
use super::record::{Measures, Record};
use super::shard::Shard;
use super::spec::RunSpec;
use super::store::{collect, json, read_record, scene_key, write_record};
use crate::Error;
use crate::run::{Quiet, continue_run, latest_checkpoint, run};
use crate::scene::{CheckpointEvery, Insertion};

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
    /// Runs of this shard left out because `--only` did not name them.
    pub left_out: usize,
    /// Runs (executed now or before) that failed.
    pub failed: usize,
    /// Runs of the plan without a result in the folder.
    pub missing: usize,
}

/// How to execute a plan.
#[derive(Debug, Clone, Default)]
pub struct Execute {
    /// This process's shard.
    pub shard: Shard,
    /// Run ids to run (of this shard); empty: every pending run.
    pub only: Vec<String>,
    /// Parallel runs (0: all cores).
    pub jobs: usize,
    /// No progress bar.
    pub quiet: bool,
    /// Checkpoints of each run (in its folder; runs with extrinsic
    /// insertion have none), and resume from them.
    pub checkpoint_every: Option<CheckpointEvery>,
}

/// Runs one spec, single-threaded, and records the outcome; with
/// checkpoints, from the newest usable checkpoint in its folder made for
/// the same scene, if there is one.
fn run_one(spec: &RunSpec, checkpoint_every: Option<CheckpointEvery>) -> Result<Record, Error> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::InvalidValue {
            field: "threads".into(),
            reason: e.to_string(),
        })?;
    let mut scene = spec.scene.clone();
    scene.threads = 1;
    if spec.write && scene.cohesive.insertion == Insertion::Intrinsic {
        scene.output.checkpoint_every = checkpoint_every.or(scene.output.checkpoint_every);
    }
    let resume = scene
        .output
        .checkpoint_every
        .and_then(|_| latest_checkpoint(&scene.output.dir).ok())
        .filter(|(_, s)| scene_key(s) == scene_key(&scene));
    let outcome = pool.install(|| match resume {
        Some((file, _)) => continue_run(&scene, file, &mut Quiet, spec.write),
        None => run(&scene, &mut Quiet, spec.write),
    });
    let (measures, error, curve) = match outcome {
        Ok(r) => (
            Some(Measures {
                fragment_sizes: spec
                    .keep_fragments
                    .then(|| r.fragments.iter().map(|f| f.size).collect()),
                ..Measures::of(&r.summary)
            }),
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
        scene_key: Some(scene_key(&spec.scene)),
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
    if let Some(id) = how.only.iter().find(|id| !specs.iter().any(|s| &s.id == *id)) {
        return Err(Error::InvalidValue {
            field: "--only".into(),
            reason: format!("the {} study has no run `{id}` (ids as in runs/)", plan.kind()),
        });
    }
    let mut pending = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        if !how.shard.owns(i) {
            ex.other_shards += 1;
        } else if !how.only.is_empty() && !how.only.contains(&spec.id) {
            ex.left_out += 1;
        } else if read_record(dir, spec).is_some() {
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
                    match run_one(spec, how.checkpoint_every).and_then(|r| write_record(dir, &r).map(|()| r))
                    {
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
