//! The mesh study's outputs: Figures 3a and 3b and `report.md`.

use std::fmt::Write as _;
use std::path::Path;

use super::comparison::{comparison, failure_pattern};
use super::explanation::explanation;
use super::plan::{MeshStudy, TABLE2_FACET_AREA_MM2};
use super::points::Context;
use crate::Error;
use crate::study::figures::{Chart, Kind, Series, mean_and_spread, plot};
use crate::study::groups::GroupStats;
use crate::study::record::Record;
use crate::study::report::{group_table, report_header};
use crate::study::spec::RunSpec;

impl MeshStudy {
    /// Figures 3a, 3b and the report (the data: [`crate::study::Plan::write_outputs`]).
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
            "Scene: v0 = {} mm/s (ramp {} s, initial velocity {}), m0 = {}, sigma_0 = {} MPa, A0 = {} mm^2, time step {:?} x {}, {:?} cohesive integration, {} realizations (seeds from {}), end strain {}.\n",
            b.loading.velocity,
            b.loading.ramp_time,
            b.loading.initial.describe(),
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
        let points = self.series_points(stats);
        out.push_str("\n## Comparison with the paper\n\n");
        out.push_str(&comparison(&points));
        let near_z: Vec<f64> = stats
            .iter()
            .map(|g| g.near_z_share.mean)
            .filter(|v| v.is_finite())
            .collect();
        if !near_z.is_empty() {
            let m = near_z.iter().sum::<f64>() / near_z.len() as f64;
            out.push_str(&failure_pattern(m));
        }
        out.push_str("\n## Why the strengths differ\n\n");
        out.push_str(&explanation(
            &points,
            &Context {
                weibull_modulus: b.weibull.modulus,
                ref_area: b.weibull.ref_area,
                stiffness_over_youngs: b.cohesive.normal_stiffness / b.material.youngs_modulus,
            },
        ));
        if !self.weakest_link {
            out.push_str("\nThe weakest-link series was not run: rerun with `--weakest-link` to show it.\n");
        }
        out.push_str("\n## Files\n\n- `fig3a_stress_strain_<series>.png/svg`: Figure 3a; `fig3b_strength.png/svg`: Figure 3b.\n- `runs.csv`, `groups.csv`, `results.json`: the data; `runs/<id>/`: each run's `stress_strain.csv`, `summary.json`, VTU snapshots and `snapshots.pvd` (Figure 4).\n");
        out
    }
}
