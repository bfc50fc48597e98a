//! `hfdem study mesh`: the paper's Section 3.1 mesh study. Table 2's
//! meshes x realizations -> Figure 3a (stress-strain curves), Figure 3b
//! (strength per mesh: runs, mean and spread), Figure 4 data (each run's
//! VTU failure pattern in `runs/<id>/snapshots.pvd`, coloured by U3).
//!
//! Besides the paper's m_a (-11, larger facets stronger) it can run the
//! weakest-link series m_a = +m0 (larger facets weaker, Eq. (8) with the
//! factor A/A0), which is what mesh objectivity of the strength needs.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::figures::{Chart, Kind, Series, mean_and_spread, plot};
use super::{Ensemble, GroupStats, Record, RunSpec, group_table, report_header};
use crate::Error;

/// The paper's claim for Figure 3: strengths of the four meshes within 7 %.
pub const PAPER_SPREAD: f64 = 0.07;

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
    fn series(&self) -> Vec<(&'static str, f64)> {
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
                    });
                }
            }
        }
        Ok(specs)
    }

    /// Figures 3a, 3b and the report (the data: [`super::Plan::write_outputs`]).
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
        stats: &[GroupStats],
    ) -> Result<(), Error> {
        for (k, (series, _)) in self.series().iter().enumerate() {
            let curves: Vec<Series> = specs
                .iter()
                .zip(records)
                .filter(|(s, _)| s.series == *series)
                .filter_map(|(s, r)| Some((s, r.as_ref()?)))
                .map(|(s, r)| {
                    r.curve_series(
                        format!("case {} seed {}", s.scene.mesh.case, s.seed),
                        self.cases
                            .iter()
                            .position(|c| *c == s.scene.mesh.case)
                            .unwrap_or(0),
                    )
                })
                .collect();
            let title = format!(
                "Figure 3a: direct tension, Table 2 meshes (m_a = {})",
                self.series()[k].1
            );
            plot(
                dir,
                &format!("fig3a_stress_strain_{series}"),
                &Chart {
                    title: &title,
                    x_label: "engineering strain (10^-3)",
                    y_label: "engineering stress (MPa)",
                    log_x: false,
                    log_y: false,
                    y_from_zero: true,
                    x_range: None,
                },
                &curves,
            )?;
        }
        let mut fig3b = Vec::new();
        for (k, (series, _)) in self.series().iter().enumerate() {
            let offset = 0.08 * k as f64;
            let mut groups = Vec::new();
            let mut runs = Vec::new();
            for &case in &self.cases {
                let v: Vec<f64> = specs
                    .iter()
                    .zip(records)
                    .filter(|(s, _)| s.series == *series && s.scene.mesh.case == case)
                    .filter_map(|(_, r)| r.as_ref()?.measures.as_ref().map(|m| m.strength))
                    .collect();
                let x = f64::from(case) + offset;
                runs.extend(v.iter().map(|y| (x, *y)));
                groups.push((x, v));
            }
            fig3b.push(Series {
                label: format!("{series} runs"),
                color: k,
                kind: Kind::Markers,
                points: runs,
            });
            fig3b.extend(mean_and_spread(series, k, &groups));
        }
        plot(
            dir,
            "fig3b_strength",
            &Chart {
                title: "Figure 3b: tensile strength per mesh (mean ± 1 std)",
                x_label: "Table 2 mesh case (1: h = 0.25 mm ... 4: h = 0.075 mm)",
                y_label: "tensile strength (MPa)",
                log_x: false,
                log_y: false,
                y_from_zero: false,
                x_range: Some((
                    f64::from(*self.cases.iter().min().unwrap_or(&1)) - 0.5,
                    f64::from(*self.cases.iter().max().unwrap_or(&4)) + 0.5,
                )),
            },
            &fig3b,
        )?;
        crate::output::write_text(dir, "report.md", &self.report(specs, records, stats))?;
        Ok(())
    }

    fn report(&self, specs: &[RunSpec], records: &[Option<Record>], stats: &[GroupStats]) -> String {
        let b = &self.ensemble.base;
        let mut out = report_header("Mesh study (Section 3.1, Figures 3 and 4)", specs, records);
        let _ = writeln!(
            out,
            "Scene: v0 = {} mm/s (ramp {} s), m0 = {}, sigma_0 = {} MPa, A0 = {} mm^2, time step {:?} x {}, {:?} cohesive integration, {} realizations (seeds from {}), end strain {}.\n",
            b.loading.velocity,
            b.loading.ramp_time,
            b.weibull.modulus,
            b.weibull.scale,
            b.weibull.ref_area,
            b.time.rule,
            b.time.safety,
            b.cohesive.integration,
            self.ensemble.realizations,
            self.ensemble.first_seed,
            b.loading.end_strain,
        );
        out.push_str("## Per mesh\n\n");
        out.push_str(&group_table(stats));
        out.push_str("\nFacet areas against Table 2:\n\n| series | group | mean facet area (mm^2) | Table 2 (mm^2) |\n|---|---|---|---|\n");
        for g in stats {
            let case: usize = g.group.trim_start_matches("case ").parse().unwrap_or(0);
            let table = TABLE2_FACET_AREA_MM2
                .get(case.wrapping_sub(1))
                .copied()
                .unwrap_or(f64::NAN);
            let _ = writeln!(
                out,
                "| {} | {} | {:.5} | {:.5} |",
                g.series, g.group, g.mean_facet_area.mean, table
            );
        }
        out.push_str("\n## Comparison with the paper\n\n");
        for (series, ma) in self.series() {
            let means: Vec<(String, f64)> = stats
                .iter()
                .filter(|g| g.series == series && g.strength.n > 0)
                .map(|g| (g.group.clone(), g.strength.mean))
                .collect();
            if means.len() < 2 {
                let _ = writeln!(
                    out,
                    "- {series} (m_a = {ma}): fewer than two meshes have results; no spread."
                );
                continue;
            }
            let lo = means.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
            let hi = means.iter().map(|m| m.1).fold(f64::NEG_INFINITY, f64::max);
            let all = means.iter().map(|m| m.1).sum::<f64>() / means.len() as f64;
            let spread = (hi - lo) / all;
            let trend = if means.windows(2).all(|w| w[1].1 >= w[0].1) {
                "rises with mesh refinement"
            } else if means.windows(2).all(|w| w[1].1 <= w[0].1) {
                "falls with mesh refinement"
            } else {
                "shows no monotone trend with mesh refinement"
            };
            let _ = writeln!(
                out,
                "- {series} (m_a = {ma}): the mean strength {trend}, {:.1} to {:.1} MPa; spread across meshes (max - min) / mean = {:.1} % ({} the paper's claimed 7 %).",
                lo,
                hi,
                100.0 * spread,
                if spread <= PAPER_SPREAD {
                    "within"
                } else {
                    "outside"
                },
            );
        }
        let near_z: Vec<f64> = stats
            .iter()
            .map(|g| g.near_z_share.mean)
            .filter(|v| v.is_finite())
            .collect();
        if !near_z.is_empty() {
            let m = near_z.iter().sum::<f64>() / near_z.len() as f64;
            let _ = writeln!(
                out,
                "- Failure pattern (Figure 4: one main crack perpendicular to z): on average {:.0} % of the failed facets have normals within 30 degrees of z (a random facet orientation gives about 13 %). Look at `runs/<id>/snapshots.pvd` in ParaView coloured by `U3` to see the cracks; fragments per run are in the table.",
                100.0 * m
            );
        }
        out.push_str(
            "\nWhy the series differ: Eq. (8) scales the facet strength with (A/A0)^(-1/m_a). With the paper's m_a = -11 a larger facet is *stronger*, so a coarser mesh (larger facets) is stronger and a finer one weaker: the strength is not mesh-objective by construction, and any agreement within 7 % depends on how far the other effects (more facets to choose a weakest path from, stress concentrations of smaller elements) compensate. Weakest-link scaling, m_a = +m0, makes a larger facet weaker, as a larger area holds more flaws; it is the choice that keeps the strength distribution of a given area independent of how it is cut into facets. That makes the *weakest facet* of an area mesh-independent, not the specimen strength: a crack has to break every facet across the section, so the strength also follows the typical facet strength at the mesh's own facet size, which weakest-link scaling raises as facets shrink. The modulus column shows a third mesh effect, the compliance of the penalty springs (more interfaces per unit length in a finer mesh).\n",
        );
        if !self.weakest_link {
            out.push_str("\nThe weakest-link series was not run: rerun with `--weakest-link` to show it.\n");
        }
        out.push_str("\n## Files\n\n- `fig3a_stress_strain_<series>.png/svg`: Figure 3a; `fig3b_strength.png/svg`: Figure 3b.\n- `runs.csv`, `groups.csv`, `results.json`: the data; `runs/<id>/`: each run's `stress_strain.csv`, `summary.json`, VTU snapshots and `snapshots.pvd` (Figure 4).\n");
        out
    }
}
