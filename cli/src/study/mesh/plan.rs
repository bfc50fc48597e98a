//! The mesh study's plan: Table 2's meshes, the series of m_a and the runs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::study::spec::{Ensemble, RunSpec};

/// Table 2: mean mesh size (mm) of each case.
pub const TABLE2_SIZE_MM: [f64; 4] = [0.25, 0.15, 0.1, 0.075];
/// Table 2: mean facet area (mm^2) of each case.
pub const TABLE2_FACET_AREA_MM2: [f64; 4] = [0.038, 0.01268, 0.00611, 0.00336];

/// The series name of the paper's m_a and of weakest-link scaling.
pub const PAPER: &str = "paper";
/// See [`PAPER`].
pub const WEAKEST_LINK: &str = "weakest-link";

/// Options of the mesh study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshStudy {
    /// Base scene and realizations.
    pub ensemble: Ensemble,
    /// Table 2 cases (the paper: 1, 2, 3, 4).
    pub cases: Vec<u8>,
    /// Run the base scene's m_a (the paper's -11).
    pub paper_series: bool,
    /// Run m_a = +m0 (weakest-link) as a second series.
    pub weakest_link: bool,
}

impl MeshStudy {
    /// The series: name and m_a of each.
    pub(super) fn series(&self) -> Vec<(&'static str, f64)> {
        let w = &self.ensemble.base.weibull;
        let mut s = Vec::new();
        if self.paper_series {
            s.push((PAPER, w.area_modulus));
        }
        if self.weakest_link {
            s.push((WEAKEST_LINK, w.modulus));
        }
        s
    }

    /// One run per series, case and realization.
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        if self.cases.is_empty() || self.series().is_empty() || self.ensemble.realizations == 0 {
            return Err(Error::InvalidValue {
                field: "study mesh".into(),
                reason: "needs at least one case, one series and one realization".into(),
            });
        }
        let mut specs = Vec::new();
        for (series, area_modulus) in self.series() {
            for &case in &self.cases {
                for seed in self.ensemble.seeds() {
                    let id = format!("{series}-case{case}-s{seed}");
                    let mut scene = self.ensemble.base.clone();
                    scene.mesh.case = case;
                    scene.mesh.h = None;
                    scene.mesh.file = None;
                    scene.seed = seed;
                    scene.weibull.area_modulus = area_modulus;
                    scene.output.dir = dir.join("runs").join(&id);
                    specs.push(RunSpec {
                        id,
                        group: format!("case {case}"),
                        series: series.to_string(),
                        seed,
                        scene,
                        write: true,
                        keep_fragments: false,
                    });
                }
            }
        }
        Ok(specs)
    }
}
