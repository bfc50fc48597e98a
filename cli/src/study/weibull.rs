//! `hfdem study weibull`: the paper's Section 3.2. Weibull moduli m0 x
//! realizations on one mesh -> Figure 5 (Monte Carlo facet strengths
//! against the Eq. (8) density at the Case 2 facet area, with the fraction
//! below 350 MPa), Figure 6a (stress-strain curves), Figure 6b (strength
//! and elastic modulus against m0).

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::figures::{Chart, Kind, Series, mean_and_spread, plot, strength_histogram};
use super::{Ensemble, GroupStats, Record, RunSpec, group_table, report_header, tag};
use crate::Error;
use crate::strength_stats::{StrengthSample, histogram_csv, statistics};

/// Figure 5: the paper's fractions of facets below 350 MPa for m0 = 9..13
/// (A = 0.01268 mm^2, m_a = -11).
pub const PAPER_FRACTIONS: [(f64, f64); 5] = [
    (9.0, 0.122),
    (10.0, 0.099),
    (11.0, 0.079),
    (12.0, 0.064),
    (13.0, 0.051),
];

/// Options of the Weibull study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeibullStudy {
    /// Base scene and realizations.
    pub ensemble: Ensemble,
    /// Weibull moduli (the paper: 9, 10, 11, 12, 13).
    pub moduli: Vec<f64>,
    /// Table 2 case of the runs (the paper: Case 2).
    pub case: u8,
    /// Facet area of Figure 5 (mm^2; the paper: Case 2's 0.01268).
    pub figure5_area: f64,
    /// Monte Carlo samples per m0 for Figure 5.
    pub samples: usize,
    /// Histogram bins of Figure 5.
    pub bins: usize,
}

impl WeibullStudy {
    /// One run per m0 and realization.
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        if self.moduli.is_empty() || self.ensemble.realizations == 0 {
            return Err(Error::InvalidValue {
                field: "study weibull".into(),
                reason: "needs at least one m0 and one realization".into(),
            });
        }
        let mut specs = Vec::new();
        for &m0 in &self.moduli {
            for seed in self.ensemble.seeds() {
                let id = format!("m0-{}-case{}-s{seed}", tag(m0), self.case);
                let mut scene = self.ensemble.base.clone();
                scene.mesh.case = self.case;
                scene.mesh.h = None;
                scene.mesh.file = None;
                scene.seed = seed;
                scene.weibull.modulus = m0;
                scene.output.dir = dir.join("runs").join(&id);
                specs.push(RunSpec {
                    id,
                    group: format!("m0 = {m0}"),
                    series: format!("case {}", self.case),
                    seed,
                    scene,
                    write: true,
                });
            }
        }
        Ok(specs)
    }

    /// The Monte Carlo sample of Figure 5 for `m0`: the base scene's
    /// Eq. (8) parameters at the Figure 5 facet area, 350 MPa threshold.
    fn figure5_sample(&self, m0: f64) -> StrengthSample {
        StrengthSample {
            weibull: hfdem_kernel::WeibullParams {
                modulus: m0,
                ..self.ensemble.base.weibull.params()
            },
            area: self.figure5_area,
            threshold: 350.0,
            samples: self.samples,
            bins: self.bins,
            seed: self.ensemble.first_seed,
        }
    }

    /// Figures 5, 6a, 6b and the report (the data: [`super::Plan::write_outputs`]).
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
        stats: &[GroupStats],
    ) -> Result<(), Error> {
        // Figure 5.
        let mut fig5 = Vec::new();
        let mut fractions =
            String::from("m0,area_mm2,m_a,samples,fraction_below_350,cdf_below_350,paper_fraction\n");
        let mut table5 = Vec::new();
        for (k, &m0) in self.moduli.iter().enumerate() {
            let s = statistics(&self.figure5_sample(m0))?;
            crate::output::write_text(
                dir,
                &format!("fig5_histogram_m0-{}.csv", tag(m0)),
                &histogram_csv(&s),
            )?;
            strength_histogram(
                dir,
                &format!("fig5_m0-{}", tag(m0)),
                &format!(
                    "Figure 5: facet strengths, m0 = {m0}, A = {} mm^2",
                    self.figure5_area
                ),
                &s,
            )?;
            let paper = PAPER_FRACTIONS.iter().find(|p| p.0 == m0).map(|p| p.1);
            let _ = writeln!(
                fractions,
                "{m0},{},{},{},{:.6},{:.6},{}",
                self.figure5_area,
                self.ensemble.base.weibull.area_modulus,
                s.samples,
                s.fraction_below,
                s.cdf_below,
                paper.map(|p| p.to_string()).unwrap_or_default()
            );
            table5.push((m0, s.fraction_below, s.cdf_below, paper));
            let centres = |i: usize| -> Vec<(f64, f64)> {
                s.histogram.iter().map(|h| (0.5 * (h[0] + h[1]), h[i])).collect()
            };
            fig5.push(Series {
                label: format!("m0 = {m0}: Monte Carlo"),
                color: k,
                kind: Kind::Hollow,
                points: centres(2),
            });
            fig5.push(Series {
                label: format!("m0 = {m0}: Eq. (8)"),
                color: k,
                kind: Kind::Line,
                points: centres(3),
            });
        }
        crate::output::write_text(dir, "fig5_fractions.csv", &fractions)?;
        let title5 = format!("Figure 5: facet strengths at A = {} mm^2", self.figure5_area);
        plot(
            dir,
            "fig5_strength_histograms",
            &Chart {
                title: &title5,
                x_label: "facet strength (MPa)",
                y_label: "probability density (1/MPa)",
                log_x: false,
                log_y: false,
                y_from_zero: true,
                x_range: None,
            },
            &fig5,
        )?;
        // Figure 6a.
        let curves: Vec<Series> = specs
            .iter()
            .zip(records)
            .filter_map(|(s, r)| Some((s, r.as_ref()?)))
            .map(|(s, r)| {
                r.curve_series(
                    format!("m0 = {} seed {}", s.scene.weibull.modulus, s.seed),
                    self.moduli
                        .iter()
                        .position(|m| *m == s.scene.weibull.modulus)
                        .unwrap_or(0),
                )
            })
            .collect();
        plot(
            dir,
            "fig6a_stress_strain",
            &Chart {
                title: "Figure 6a: direct tension for Weibull moduli m0",
                x_label: "engineering strain (10^-3)",
                y_label: "engineering stress (MPa)",
                log_x: false,
                log_y: false,
                y_from_zero: true,
                x_range: None,
            },
            &curves,
        )?;
        // Figure 6b: strength and modulus against m0.
        let per_m0 = |f: &dyn Fn(&super::Measures) -> Option<f64>| -> Vec<(f64, Vec<f64>)> {
            self.moduli
                .iter()
                .map(|&m0| {
                    let v = specs
                        .iter()
                        .zip(records)
                        .filter(|(s, _)| s.scene.weibull.modulus == m0)
                        .filter_map(|(_, r)| f(r.as_ref()?.measures.as_ref()?))
                        .collect();
                    (m0, v)
                })
                .collect()
        };
        let strength = per_m0(&|m| Some(m.strength));
        let modulus = per_m0(&|m| m.modulus.map(|e| e / 1e3));
        for (stem, what, unit, data, kind) in [
            (
                "fig6b_strength",
                "tensile strength",
                "MPa",
                &strength,
                Kind::Markers,
            ),
            ("fig6b_modulus", "elastic modulus", "GPa", &modulus, Kind::Hollow),
        ] {
            let mut s = vec![Series {
                label: "runs".into(),
                color: 0,
                kind,
                points: data
                    .iter()
                    .flat_map(|(x, v)| v.iter().map(move |y| (*x, *y)))
                    .collect(),
            }];
            s.extend(mean_and_spread(what, 0, data));
            let title = format!("Figure 6b: {what} against m0 (mean ± 1 std)");
            let y = format!("{what} ({unit})");
            plot(
                dir,
                stem,
                &Chart {
                    title: &title,
                    x_label: "Weibull modulus m0 (-)",
                    y_label: &y,
                    log_x: false,
                    log_y: false,
                    y_from_zero: false,
                    x_range: Some((
                        self.moduli.iter().copied().fold(f64::INFINITY, f64::min) - 0.5,
                        self.moduli.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.5,
                    )),
                },
                &s,
            )?;
        }
        let report = self.report(specs, records, stats, &table5, &strength, &modulus);
        crate::output::write_text(dir, "report.md", &report)?;
        Ok(())
    }

    fn report(
        &self,
        specs: &[RunSpec],
        records: &[Option<Record>],
        stats: &[GroupStats],
        table5: &[(f64, f64, f64, Option<f64>)],
        strength: &[(f64, Vec<f64>)],
        modulus: &[(f64, Vec<f64>)],
    ) -> String {
        let b = &self.ensemble.base;
        let mut out = report_header("Weibull study (Section 3.2, Figures 5 and 6)", specs, records);
        let _ = writeln!(
            out,
            "Scene: Case {} mesh, v0 = {} mm/s (ramp {} s), m_a = {}, sigma_0 = {} MPa, A0 = {} mm^2, time step {:?} x {}, {} realizations (seeds from {}), end strain {}.\n",
            self.case,
            b.loading.velocity,
            b.loading.ramp_time,
            b.weibull.area_modulus,
            b.weibull.scale,
            b.weibull.ref_area,
            b.time.rule,
            b.time.safety,
            self.ensemble.realizations,
            self.ensemble.first_seed,
            b.loading.end_strain,
        );
        out.push_str("## Figure 5: facets below 350 MPa\n\n| m0 | Monte Carlo | Eq. (8) CDF | paper | difference (points) |\n|---|---|---|---|---|\n");
        for (m0, mc, cdf, paper) in table5 {
            let _ = writeln!(
                out,
                "| {m0} | {:.2} % | {:.2} % | {} | {} |",
                100.0 * mc,
                100.0 * cdf,
                paper
                    .map(|p| format!("{:.1} %", 100.0 * p))
                    .unwrap_or_else(|| "-".into()),
                paper
                    .map(|p| format!("{:+.2}", 100.0 * (mc - p)))
                    .unwrap_or_else(|| "-".into()),
            );
        }
        let _ = writeln!(
            out,
            "\n({} samples each at A = {} mm^2; the paper's values are read from Figure 5 and agree with the CDF of Eq. (8) with exp[-...], THEORY.md.)\n",
            self.samples, self.figure5_area
        );
        out.push_str("## Per m0\n\n");
        out.push_str(&group_table(stats));
        out.push_str("\n## Comparison with the paper\n\n");
        for (what, data) in [("strength", strength), ("modulus", modulus)] {
            let means: Vec<(f64, f64)> = data
                .iter()
                .filter(|(_, v)| !v.is_empty())
                .map(|(m0, v)| (*m0, super::Moments::of(v).mean))
                .collect();
            if means.len() < 2 {
                let _ = writeln!(out, "- {what}: fewer than two m0 have results; no trend.");
                continue;
            }
            let rising = means.windows(2).filter(|w| w[1].1 > w[0].1).count();
            let verdict = if rising == means.len() - 1 {
                "rises with m0 at every step, as the paper reports"
            } else if rising == 0 {
                "falls with m0, against the paper"
            } else {
                "does not rise monotonically with m0 (the paper reports a rise)"
            };
            let list: Vec<String> = means.iter().map(|(m, v)| format!("{m}: {v:.1}")).collect();
            let _ = writeln!(
                out,
                "- mean {what} {verdict}: {} ({} of {} steps rising).",
                list.join(", "),
                rising,
                means.len() - 1
            );
        }
        out.push_str(
            "\nThe modulus is the fitted slope between 10 % and 50 % of the peak; it drops below E = 335 GPa through the compliance of the penalty springs (K1 h / E is 10 to 34) and through facets that start to soften before the peak, which are more numerous for small m0. With few realizations the trends can be hidden by the scatter between realizations: compare the spread in the table with the differences between m0.\n\n",
        );
        out.push_str("## Files\n\n- `fig5_strength_histograms.png/svg` (all m0), `fig5_m0-<m0>.png/svg` (one each), `fig5_fractions.csv`, `fig5_histogram_m0-<m0>.csv`.\n- `fig6a_stress_strain.png/svg`, `fig6b_strength.png/svg`, `fig6b_modulus.png/svg`.\n- `runs.csv`, `groups.csv`, `results.json`; `runs/<id>/` with each run's outputs and VTU failure pattern (Figure 7).\n");
        out
    }
}
