//! Per-group statistics: the runs of a study grouped by (series, group).

use serde::{Deserialize, Serialize};

use super::record::{Measures, Record};
use super::spec::RunSpec;
use super::statistics::Moments;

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
