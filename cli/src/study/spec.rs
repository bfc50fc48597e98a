//! What a study runs: the options every study shares and its runs, each
//! with the id that names its folder.

use serde::{Deserialize, Serialize};

use crate::scene::Scene;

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
    /// Keep every fragment's equivalent size in the record (studies of
    /// fragmentation; the others keep the count only).
    pub keep_fragments: bool,
}

/// Formats a number for a file name (`10`, `10.5`, `0.25`).
pub fn tag(x: f64) -> String {
    let s = format!("{x}");
    s.replace('-', "m")
}
