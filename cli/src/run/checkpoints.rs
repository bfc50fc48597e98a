//! Checkpoints of a running loop, and where a resumed run finds them
//! (issue 19; the file format is [`crate::checkpoint`]).
//!
//! With `output.checkpoint_every`, the loop writes
//! `<output.dir>/checkpoint/step-NNNNNNNNNNNN.ckpt` at the first step due
//! that it keeps whole anyway (a multiple of the stop criteria's
//! fragment check), atomically, and keeps the two newest: if the newest
//! is found truncated or corrupt, the one before it is used. A checkpoint
//! holds the scene (JSON), the stepper's state, the model's changing
//! state and each observer's record, in that order; the folder is removed
//! once the run has written its results.

use std::path::{Path, PathBuf};
use std::time::Instant;

use hfdem_kernel::Real;
use serde::Serialize;

use super::observer::Observer;
use super::stepper::Stepper;
use super::stop::FRAGMENT_CHECK;
use crate::Error;
use crate::checkpoint::{self, Writer};
use crate::output::write_atomic;
use crate::scene::{CheckpointEvery, Scene};
use crate::solver::Model;

/// Checkpoint files of a run live in this subfolder of its output folder.
pub const FOLDER: &str = "checkpoint";
/// Checkpoints kept: the newest and the one before it.
const KEEP: usize = 2;

/// What the checkpoints of a run cost (in `summary.json` when it wrote any).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct CheckpointReport {
    /// Checkpoints written by this piece of the run.
    pub written: usize,
    /// Size of the last one (bytes).
    pub bytes: u64,
    /// Bytes per tet of the last one.
    pub bytes_per_tet: f64,
    /// Wall time of writing them, summed (s): building, checksum, write, fsync, rename.
    pub seconds: f64,
    /// The step this piece of the run resumed from, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resumed_from_step: Option<u64>,
}

/// The checkpoint schedule of a run, and what it wrote.
#[derive(Debug)]
pub struct Checkpoints {
    dir: PathBuf,
    every: CheckpointEvery,
    scene_json: String,
    last_step: u64,
    last_time: Instant,
    report: CheckpointReport,
}

impl Checkpoints {
    /// The schedule of `scene` (`None` without `output.checkpoint_every`),
    /// counting from `step` (0, or the step a resumed run starts from). A
    /// run started from step 0 removes the checkpoints an earlier run left
    /// in its folder (its results replace that run's).
    pub fn new(scene: &Scene, step: u64) -> Result<Option<Self>, Error> {
        let Some(every) = scene.output.checkpoint_every else {
            return Ok(None);
        };
        let dir = scene.output.dir.join(FOLDER);
        if step == 0 {
            match std::fs::remove_dir_all(&dir) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(Error::io(&dir, e)),
                _ => {}
            }
        }
        let scene_json = serde_json::to_string(scene).map_err(|e| Error::Checkpoint {
            path: scene.output.dir.join(FOLDER),
            reason: format!("the scene cannot be written as JSON: {e}"),
        })?;
        Ok(Some(Checkpoints {
            dir,
            every,
            scene_json,
            last_step: step,
            last_time: Instant::now(),
            report: CheckpointReport {
                resumed_from_step: (step > 0).then_some(step),
                ..CheckpointReport::default()
            },
        }))
    }

    /// Writes a checkpoint if one is due after this step (and the model
    /// is the step's own, not moved on by a fused update).
    pub fn after_step<T: Real>(
        &mut self,
        model: &Model<T>,
        stepper: &Stepper,
        observers: &[&mut dyn Observer<T>],
    ) -> Result<(), Error> {
        let step = stepper.state().step;
        if stepper.fused() || !step.is_multiple_of(FRAGMENT_CHECK) {
            return Ok(());
        }
        let due = match self.every {
            CheckpointEvery::Steps(n) => step - self.last_step >= n,
            CheckpointEvery::Seconds(s) => self.last_time.elapsed().as_secs_f64() >= s,
        };
        if due {
            self.write(model, stepper, observers)?;
        }
        Ok(())
    }

    fn write<T: Real>(
        &mut self,
        model: &Model<T>,
        stepper: &Stepper,
        observers: &[&mut dyn Observer<T>],
    ) -> Result<(), Error> {
        let started = Instant::now();
        let step = stepper.state().step;
        let mut w = Writer::new();
        w.bytes(self.scene_json.as_bytes());
        stepper.save(&mut w);
        model.save_state(&mut w);
        for o in observers {
            o.save(&mut w);
        }
        let bytes = w.into_file();
        std::fs::create_dir_all(&self.dir).map_err(|e| Error::io(&self.dir, e))?;
        write_atomic(&self.dir.join(format!("step-{step:012}.ckpt")), &bytes)?;
        for old in files(&self.dir)?.into_iter().skip(KEEP) {
            std::fs::remove_file(&old).map_err(|e| Error::io(&old, e))?;
        }
        self.last_step = step;
        self.last_time = Instant::now();
        let r = &mut self.report;
        r.written += 1;
        r.bytes = bytes.len() as u64;
        r.bytes_per_tet = bytes.len() as f64 / model.tets.len().max(1) as f64;
        r.seconds += started.elapsed().as_secs_f64();
        Ok(())
    }

    /// What the checkpoints cost.
    pub fn report(&self) -> CheckpointReport {
        self.report
    }

    /// Removes the checkpoint folder (the run has written its results).
    pub fn remove(&self) -> Result<(), Error> {
        match std::fs::remove_dir_all(&self.dir) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&self.dir, e)),
            _ => Ok(()),
        }
    }
}

/// The checkpoint files in `dir`, newest (highest step) first.
fn files(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut found: Vec<(u64, PathBuf)> = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
        let path = entry.map_err(|e| Error::io(dir, e))?.path();
        let step = path
            .file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.strip_prefix("step-"))
            .and_then(|n| n.strip_suffix(".ckpt"))
            .and_then(|n| n.parse::<u64>().ok());
        if let Some(step) = step {
            found.push((step, path));
        }
    }
    found.sort_by_key(|f| std::cmp::Reverse(f.0));
    Ok(found.into_iter().map(|(_, p)| p).collect())
}

/// The newest usable checkpoint of the run in `out_dir`, with its scene:
/// a truncated or corrupt one is reported on stderr and the one before it
/// tried; fails if none is usable.
pub fn latest(out_dir: &Path) -> Result<(checkpoint::File, Scene), Error> {
    let dir = out_dir.join(FOLDER);
    let candidates = files(&dir).map_err(|_| Error::Checkpoint {
        path: dir.clone(),
        reason: "no checkpoint folder: was the run started with output.checkpoint_every?".into(),
    })?;
    let mut reasons = Vec::new();
    for path in candidates {
        match checkpoint::read(&path).and_then(|f| {
            let mut r = f.reader();
            let json = r.bytes("scene")?;
            let scene: Scene =
                serde_json::from_slice(json).map_err(|e| r.mismatch("scene", &e.to_string()))?;
            Ok((f, scene))
        }) {
            Ok(found) => return Ok(found),
            Err(e) => {
                eprintln!("{e}; trying the previous checkpoint");
                reasons.push(e.to_string());
            }
        }
    }
    Err(Error::Checkpoint {
        path: dir,
        reason: if reasons.is_empty() {
            "no checkpoint file (step-N.ckpt) in it".into()
        } else {
            format!("no usable checkpoint: {}", reasons.join("; "))
        },
    })
}
