//! The outputs: folder, CSV rows, VTU snapshots, plot, energy account.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// Outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputScene {
    /// Output folder.
    pub dir: PathBuf,
    /// Rows of `stress_strain.csv` per unit of the onset strain sigma_0/E
    /// ([`Scene::onset_strain`](super::Scene::onset_strain)).
    pub rows_per_onset_strain: usize,
    /// VTU snapshots spread evenly up to the onset strain sigma_0/E
    /// ([`Scene::onset_strain`](super::Scene::onset_strain)), on top of the ones at the peak, just
    /// after failure and at the end.
    pub snapshots: usize,
    /// Write VTU snapshots at all.
    pub vtu: bool,
    /// Write the PNG/SVG stress-strain plot.
    pub plot: bool,
    /// Energy account every this many CSV rows (1 = every row); the
    /// balance is always checked at the snapshots and at the end.
    pub energy_every: usize,
    /// Checkpoints of the run for `hfdem run --resume` (none by default):
    /// every this many steps (`checkpoint_every = 20000`) or wall seconds
    /// (`checkpoint_every = "600 s"`); see [`CheckpointEvery`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_every: Option<CheckpointEvery>,
}

/// How often a run writes its checkpoint (`output.checkpoint_every`).
///
/// A checkpoint is taken at the first step due that the loop keeps whole
/// anyway (a multiple of 50 steps, where the stop criteria look at the
/// model), so writing checkpoints never changes what a run computes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "EveryText", into = "EveryText")]
pub enum CheckpointEvery {
    /// Every this many steps (at least 1).
    Steps(u64),
    /// Every this many seconds of wall time (positive).
    Seconds(f64),
}

/// The scene file's spelling of [`CheckpointEvery`]: an integer (steps)
/// or a text such as `"600 s"`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum EveryText {
    Steps(u64),
    Text(String),
}

impl TryFrom<EveryText> for CheckpointEvery {
    type Error = String;

    fn try_from(t: EveryText) -> Result<Self, String> {
        match t {
            EveryText::Steps(0) => Err("a checkpoint every 0 steps: give at least 1".into()),
            EveryText::Steps(n) => Ok(CheckpointEvery::Steps(n)),
            EveryText::Text(text) => {
                let number = text.trim().strip_suffix('s').map(str::trim_end);
                match number.and_then(|n| n.parse::<f64>().ok()) {
                    Some(x) if x.is_finite() && x > 0.0 => Ok(CheckpointEvery::Seconds(x)),
                    _ => Err(format!(
                        "{text:?}: expected a step count (an integer, e.g. 20000) or wall seconds \
                         (a positive number then s, e.g. \"600 s\")"
                    )),
                }
            }
        }
    }
}

impl From<CheckpointEvery> for EveryText {
    fn from(c: CheckpointEvery) -> Self {
        match c {
            CheckpointEvery::Steps(n) => EveryText::Steps(n),
            CheckpointEvery::Seconds(x) => EveryText::Text(format!("{x} s")),
        }
    }
}

impl Default for OutputScene {
    fn default() -> Self {
        OutputScene {
            dir: PathBuf::from("out"),
            rows_per_onset_strain: 400,
            snapshots: 4,
            vtu: true,
            plot: true,
            energy_every: 1,
            checkpoint_every: None,
        }
    }
}
