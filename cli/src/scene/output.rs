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
        }
    }
}
