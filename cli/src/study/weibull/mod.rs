//! `hfdem study weibull`: the paper's Section 3.2. Weibull moduli m0 x
//! realizations on one mesh -> Figure 5 (Monte Carlo facet strengths
//! against the Eq. (8) density at the Case 2 facet area, with the fraction
//! below 350 MPa), Figure 6a (stress-strain curves), Figure 6b (strength
//! and elastic modulus against m0), and the paper's "modulus rises with
//! m0" tested with other definitions of the modulus ([`modulus`]).

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::figures::{Chart, Kind, Series, mean_and_spread, plot, strength_histogram};
use super::groups::GroupStats;
use super::mesh::TABLE2_SIZE_MM;
use super::record::{Measures, Record};
use super::report::{group_table, report_header, signed_percent};
use super::spec::{Ensemble, RunSpec, tag};
use super::statistics::{Change, Moments};
use crate::Error;
use crate::strength_stats::{StrengthSample, histogram_csv, statistics};

mod modulus;

pub use self::modulus::PAPER_MODULUS_CLAIM;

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
                    keep_fragments: false,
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
        let per_m0 = |f: &dyn Fn(&Measures) -> Option<f64>| -> Vec<(f64, Vec<f64>)> {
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
        // The modulus by other definitions.
        let moduli = modulus::analyse(dir, specs, records);
        crate::output::write_text(dir, "modulus_definitions.csv", &modulus::csv(&moduli))?;
        modulus::figure(dir, &self.moduli, &moduli)?;
        let fractions: Vec<(f64, f64)> = table5.iter().map(|t| (t.0, t.1)).collect();
        let section = modulus::section(&self.moduli, &moduli, &fractions);
        let report = self.report(specs, records, stats, &table5, &section);
        crate::output::write_text(dir, "report.md", &report)?;
        Ok(())
    }

    fn report(
        &self,
        specs: &[RunSpec],
        records: &[Option<Record>],
        stats: &[GroupStats],
        table5: &[(f64, f64, f64, Option<f64>)],
        modulus_section: &str,
    ) -> String {
        let b = &self.ensemble.base;
        let mut out = report_header("Weibull study (Section 3.2, Figures 5 and 6)", specs, records);
        let _ = writeln!(
            out,
            "Scene: Case {} mesh, v0 = {} mm/s (ramp {} s, initial velocity {}), m_a = {}, sigma_0 = {} MPa, A0 = {} mm^2, time step {:?} x {}, {} realizations (seeds from {}), end strain {}.\n",
            self.case,
            b.loading.velocity,
            b.loading.ramp_time,
            b.loading.initial.describe(),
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
        out.push_str(&figure5_note(self.samples, self.figure5_area, table5));
        out.push_str("## Per m0\n\n");
        out.push_str(&group_table(stats));
        let points: Vec<PerWeibullModulus> = self
            .moduli
            .iter()
            .filter_map(|&m0| {
                let g = stats.iter().find(|g| g.group == format!("m0 = {m0}"))?;
                Some(PerWeibullModulus {
                    m0,
                    strength: g.strength,
                    modulus_gpa: g.modulus_gpa,
                })
            })
            .collect();
        out.push_str("\n## Comparison with the paper\n\n");
        out.push_str(&comparison(&points));
        out.push('\n');
        out.push_str(&elastic_modulus_note(
            &points,
            table5,
            &ElasticContext {
                youngs_gpa: b.material.youngs_modulus / 1e3,
                stiffness_times_size: b.cohesive.normal_stiffness
                    * TABLE2_SIZE_MM
                        .get(usize::from(self.case).wrapping_sub(1))
                        .copied()
                        .unwrap_or(f64::NAN)
                    / b.material.youngs_modulus,
                case: self.case,
            },
        ));
        out.push('\n');
        out.push_str(modulus_section);
        out.push('\n');
        out.push_str("## Files\n\n- `fig5_strength_histograms.png/svg` (all m0), `fig5_m0-<m0>.png/svg` (one each), `fig5_fractions.csv`, `fig5_histogram_m0-<m0>.csv`.\n- `fig6a_stress_strain.png/svg`, `fig6b_strength.png/svg`, `fig6b_modulus.png/svg`, `fig6b_modulus_definitions.png/svg`; `modulus_definitions.csv` (per run: the modulus by each definition, the stored one, the damaged facets at 50 %, 90 % of the peak and at it).\n- `runs.csv`, `groups.csv`, `results.json`; `runs/<id>/` with each run's outputs and VTU failure pattern (Figure 7).\n");
        out
    }
}

/// One m0 of the study, as the report compares it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PerWeibullModulus {
    /// m0.
    m0: f64,
    /// Strength (MPa).
    strength: Moments,
    /// Modulus (GPa).
    modulus_gpa: Moments,
}

/// The note under the Figure 5 table: how far the paper's fractions lie
/// from the Eq. (8) CDF, against the paper's one decimal.
fn figure5_note(samples: usize, area: f64, table5: &[(f64, f64, f64, Option<f64>)]) -> String {
    let worst = table5
        .iter()
        .filter_map(|(_, _, cdf, paper)| Some((100.0 * (cdf - (*paper)?)).abs()))
        .fold(None, |w: Option<f64>, d| Some(w.map_or(d, |w| w.max(d))));
    let verdict = match worst {
        // The paper prints one decimal: half a unit of it is 0.05 points.
        Some(d) if d <= 0.05 + 1e-9 => format!(
            "the paper's values, read from Figure 5, agree with the CDF of Eq. (8) with exp[-...] (docs/theory.md#eq-8-facet-strengths) to their one decimal (at most {d:.2} points apart)"
        ),
        Some(d) => format!(
            "the paper's values, read from Figure 5, differ from the CDF of Eq. (8) with exp[-...] (docs/theory.md#eq-8-facet-strengths) by up to {d:.2} points, more than their one decimal"
        ),
        None => "no m0 of this study has a value in the paper".into(),
    };
    format!("\n({samples} samples each at A = {area} mm^2; {verdict}.)\n\n")
}

/// Per measure: the means against m0, the direction against the paper's
/// rise, and the change from the smallest to the largest m0 against its scatter.
fn comparison(points: &[PerWeibullModulus]) -> String {
    let mut out = String::from(
        "A change is resolved if it exceeds twice the standard error of the difference of two independent means (runs at different m0 share their seeds and are correlated, so this overstates the scatter).\n\n",
    );
    type Pick = fn(&PerWeibullModulus) -> Moments;
    let measures: [(&str, &str, Pick); 2] = [
        ("tensile strength", "MPa", |p| p.strength),
        ("elastic modulus", "GPa", |p| p.modulus_gpa),
    ];
    for (what, unit, pick) in measures {
        let with: Vec<(f64, Moments)> = points
            .iter()
            .map(|p| (p.m0, pick(p)))
            .filter(|(_, m)| m.n > 0)
            .collect();
        let [(m_first, first), .., (m_last, last)] = with.as_slice() else {
            let _ = writeln!(out, "- {what}: fewer than two m0 have results; no trend.");
            continue;
        };
        let rising = with.windows(2).filter(|w| w[1].1.mean > w[0].1.mean).count();
        let steps = with.len() - 1;
        let c = Change::between(first, last);
        let verdict = match (rising == steps, rising == 0, c.resolved()) {
            (_, _, Some(false)) => "does not change with m0 beyond its scatter (the paper reports a rise)",
            (true, _, _) => "rises with m0 at every step, as the paper reports",
            (_, true, _) => "falls with m0 at every step, against the paper's rise",
            _ => "does not rise monotonically with m0 (the paper reports a rise)",
        };
        let list: Vec<String> = with.iter().map(|(m, v)| format!("{m}: {:.1}", v.mean)).collect();
        let _ = writeln!(
            out,
            "- mean {what} {verdict}: {} ({rising} of {steps} steps rising); from m0 = {m_first} to {m_last} it changes by {:+.1} {unit}, {} ({}).",
            list.join(", "),
            c.diff(),
            signed_percent(c.relative()),
            c.resolution(unit),
        );
    }
    out
}

/// The scene's values the elastic modulus note needs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ElasticContext {
    /// E (GPa).
    youngs_gpa: f64,
    /// K1 h / E at the study's mesh size h (Table 2).
    stiffness_times_size: f64,
    /// The Table 2 case of the runs.
    case: u8,
}

/// Why the elastic modulus lies where it does, each cause named only when
/// the measured moduli satisfy its premise.
fn elastic_modulus_note(
    points: &[PerWeibullModulus],
    table5: &[(f64, f64, f64, Option<f64>)],
    ctx: &ElasticContext,
) -> String {
    let with: Vec<&PerWeibullModulus> = points.iter().filter(|p| p.modulus_gpa.n > 0).collect();
    let mut out = String::from("The elastic modulus is the fitted slope between 10 % and 50 % of the peak.");
    let (Some(first), Some(last)) = (with.first(), with.last()) else {
        out.push_str(" No run has one.\n");
        return out;
    };
    let lo = with
        .iter()
        .map(|p| p.modulus_gpa.mean)
        .fold(f64::INFINITY, f64::min);
    let hi = with
        .iter()
        .map(|p| p.modulus_gpa.mean)
        .fold(f64::NEG_INFINITY, f64::max);
    let range = |a: String, b: String| if a == b { a } else { format!("{a} to {b}") };
    let means = range(format!("{lo:.1}"), format!("{hi:.1}"));
    if hi < ctx.youngs_gpa {
        let _ = write!(
            out,
            " Its means, {means} GPa, lie {} % below E = {} GPa: the penalty springs add their compliance in series with the tets (K1 h / E = {:.1} at the Case {} mesh size).",
            range(
                format!("{:.1}", 100.0 * (1.0 - hi / ctx.youngs_gpa)),
                format!("{:.1}", 100.0 * (1.0 - lo / ctx.youngs_gpa))
            ),
            ctx.youngs_gpa,
            ctx.stiffness_times_size,
            ctx.case,
        );
    } else {
        let _ = write!(
            out,
            " Its means, {means} GPa, do not all lie below E = {} GPa, so the penalty springs' compliance does not show.",
            ctx.youngs_gpa
        );
    }
    if with.len() < 2 {
        out.push('\n');
        return out;
    }
    let weak = |m0: f64| table5.iter().find(|t| t.0 == m0).map(|t| 100.0 * t.1);
    let fractions = match (weak(first.m0), weak(last.m0)) {
        (Some(a), Some(b)) => format!(
            " ({a:.1} % of the facets below 350 MPa at m0 = {}, {b:.1} % at m0 = {}, Figure 5)",
            first.m0, last.m0
        ),
        _ => String::new(),
    };
    let c = Change::between(&first.modulus_gpa, &last.modulus_gpa);
    let _ = write!(
        out,
        " From m0 = {} to {} the elastic modulus changes by {:+.2} GPa ({}).",
        first.m0,
        last.m0,
        c.diff(),
        c.resolution("GPa")
    );
    if c.resolved() == Some(false) {
        let _ = write!(
            out,
            " Weak facets are more numerous for small m0{fractions}, but those that soften before the peak do not lower the fitted slope measurably."
        );
    } else if c.diff() > 0.0 {
        let _ = write!(
            out,
            " A larger modulus at larger m0 is what facets softening before the peak give, as they are more numerous for small m0{fractions}."
        );
    } else {
        let _ = write!(
            out,
            " A smaller modulus at larger m0 is not what facets softening before the peak give (they are more numerous for small m0{fractions}); it is not explained here."
        );
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(strength: [[f64; 3]; 2], modulus: [[f64; 3]; 2]) -> Vec<PerWeibullModulus> {
        [9.0, 13.0]
            .iter()
            .enumerate()
            .map(|(k, &m0)| PerWeibullModulus {
                m0,
                strength: Moments::of(&strength[k]),
                modulus_gpa: Moments::of(&modulus[k]),
            })
            .collect()
    }

    const TABLE5: [(f64, f64, f64, Option<f64>); 2] = [
        (9.0, 0.1222, 0.1220, Some(0.122)),
        (13.0, 0.0512, 0.0512, Some(0.051)),
    ];

    const CTX: ElasticContext = ElasticContext {
        youngs_gpa: 335.0,
        stiffness_times_size: 20.6,
        case: 2,
    };

    #[test]
    fn comparison_and_modulus_note_follow_the_numbers_works() {
        // The stored study: the strength rises, the modulus stays.
        let flat = points(
            [[327.1, 341.9, 362.3], [355.1, 376.4, 388.0]],
            [[306.2, 306.5, 306.8], [306.5, 306.7, 306.9]],
        );
        let cmp = comparison(&flat);
        assert!(
            cmp.contains("mean tensile strength rises with m0 at every step"),
            "{cmp}"
        );
        assert!(
            cmp.contains("mean elastic modulus does not change with m0 beyond its scatter"),
            "{cmp}"
        );
        let note = elastic_modulus_note(&flat, &TABLE5, &CTX);
        assert!(note.contains("below E = 335 GPa"), "{note}");
        assert!(
            note.contains("do not lower the fitted slope measurably"),
            "{note}"
        );
        assert!(
            note.contains("12.2 % of the facets below 350 MPa at m0 = 9"),
            "{note}"
        );
        // A resolved rise of the modulus: the softening facets are named as its cause.
        let rising = points(
            [[327.1, 341.9, 362.3], [355.1, 376.4, 388.0]],
            [[300.0, 300.2, 300.4], [306.5, 306.7, 306.9]],
        );
        let note2 = elastic_modulus_note(&rising, &TABLE5, &CTX);
        assert_ne!(note, note2);
        assert!(
            note2.contains("is what facets softening before the peak give"),
            "{note2}"
        );
    }

    #[test]
    fn comparison_falling_strength_fails() {
        let falling = points(
            [[375.1, 376.4, 378.0], [327.1, 330.9, 332.3]],
            [[306.5, 306.7, 306.9], [300.0, 300.2, 300.4]],
        );
        let cmp = comparison(&falling);
        assert!(
            cmp.contains("mean tensile strength falls with m0 at every step, against the paper's rise"),
            "{cmp}"
        );
        let note = elastic_modulus_note(&falling, &TABLE5, &CTX);
        assert!(
            note.contains("is not what facets softening before the peak give"),
            "{note}"
        );
    }

    #[test]
    fn figure5_note_works() {
        assert!(figure5_note(10, 0.01268, &TABLE5).contains("agree with the CDF"));
        let off = [(9.0, 0.13, 0.13, Some(0.122))];
        assert!(figure5_note(10, 0.01268, &off).contains("differ from the CDF"));
    }
}
