//! The study kinds: a [`Plan`] turns into its runs and writes its
//! outputs; `plan.json` keeps it in the study folder.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::data::write_data;
use super::groups::group_stats;
use super::record::Record;
use super::spec::RunSpec;
use super::{convergence, insertion, mesh, pareto, rate, weibull};
use crate::Error;

/// The study folder's plan file.
pub(super) const PLAN: &str = "plan.json";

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
    /// Intrinsic against extrinsic cohesive elements, with the conforming run, on Table 2 meshes.
    Insertion(insertion::InsertionStudy),
    /// Strength models x cohesive laws against mesh size, with the rate check (issue 16).
    Convergence(convergence::ConvergenceStudy),
    /// Dynamic tension across strain rates with fragment statistics (issue 17).
    Rate(rate::RateStudy),
}

impl Plan {
    /// The runs of the study, in their fixed order (shards index into it).
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        let specs = match self {
            Plan::Mesh(s) => s.specs(dir),
            Plan::Weibull(s) => s.specs(dir),
            Plan::Pareto(s) => s.specs(dir),
            Plan::Insertion(s) => s.specs(dir),
            Plan::Convergence(s) => s.specs(dir),
            Plan::Rate(s) => s.specs(dir),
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
            Plan::Insertion(s) => s.write_outputs(dir, specs, records, &stats),
            Plan::Convergence(s) => s.write_outputs(dir, specs, records),
            Plan::Rate(s) => s.write_outputs(dir, specs, records),
        }
    }

    /// True if a study folder planned as `old` can be resumed with this
    /// plan: every run both plans share has the same name and scene. For
    /// mesh, Weibull, insertion and convergence studies the plans must be equal; a Pareto study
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
            Plan::Insertion(_) => "insertion",
            Plan::Convergence(_) => "convergence",
            Plan::Rate(_) => "rate",
        }
    }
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
