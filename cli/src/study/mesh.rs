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
use super::{
    Change, Ensemble, GroupStats, Moments, Record, RunSpec, group_table, report_header, signed_percent,
};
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

    /// Each series' meshes with results, coarsest (lowest case) first.
    fn series_points(&self, stats: &[GroupStats]) -> Vec<SeriesPoints> {
        self.series()
            .into_iter()
            .map(|(name, area_modulus)| {
                let mut meshes: Vec<MeshPoint> = stats
                    .iter()
                    .filter(|g| g.series == name && g.strength.n > 0)
                    .filter_map(|g| {
                        let case: u8 = g.group.strip_prefix("case ")?.parse().ok()?;
                        Some(MeshPoint {
                            case,
                            facet_area: g.mean_facet_area.mean,
                            strength: g.strength,
                            modulus_gpa: g.modulus_gpa,
                        })
                    })
                    .collect();
                meshes.sort_by_key(|m| m.case);
                SeriesPoints {
                    name: name.to_string(),
                    area_modulus,
                    meshes,
                }
            })
            .collect()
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

/// One mesh of a series, as the report compares it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MeshPoint {
    /// Table 2 case.
    case: u8,
    /// Mean cohesive facet area of the runs (mm^2).
    facet_area: f64,
    /// Strength (MPa).
    strength: Moments,
    /// Modulus (GPa).
    modulus_gpa: Moments,
}

/// A series' meshes with results, coarsest first.
#[derive(Debug, Clone, PartialEq)]
struct SeriesPoints {
    /// Series name.
    name: String,
    /// Its m_a.
    area_modulus: f64,
    /// Meshes, by increasing case (decreasing mesh size).
    meshes: Vec<MeshPoint>,
}

impl SeriesPoints {
    /// The coarsest and finest mesh, if there are two.
    fn ends(&self) -> Option<(&MeshPoint, &MeshPoint)> {
        match self.meshes.as_slice() {
            [first, .., last] => Some((first, last)),
            _ => None,
        }
    }
}

/// The scene's values the explanation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Context {
    /// m0, the Weibull modulus (not the elastic modulus).
    weibull_modulus: f64,
    /// A0 (mm^2).
    ref_area: f64,
    /// K1 / E (1/mm).
    stiffness_over_youngs: f64,
}

/// Eq. (8)'s factor on the strength of a facet of area `area`:
/// `(A/A0)^(-1/m_a)`.
fn area_factor(area: f64, ref_area: f64, area_modulus: f64) -> f64 {
    (area / ref_area).powf(-1.0 / area_modulus)
}

/// Direction of a sequence of means.
fn trend(values: &[f64]) -> &'static str {
    if values.windows(2).all(|w| w[1] > w[0]) {
        "rises at every refinement"
    } else if values.windows(2).all(|w| w[1] < w[0]) {
        "falls at every refinement"
    } else {
        "does not change monotonically with refinement"
    }
}

/// Per series: the strength from the coarsest to the finest mesh and the
/// spread across meshes against the paper's 7 %.
fn comparison(series: &[SeriesPoints]) -> String {
    let mut out = String::new();
    for s in series {
        let Some((first, last)) = s.ends() else {
            let _ = writeln!(
                out,
                "- {} (m_a = {}): fewer than two meshes have results; no spread.",
                s.name, s.area_modulus
            );
            continue;
        };
        let means: Vec<f64> = s.meshes.iter().map(|m| m.strength.mean).collect();
        let lo = means.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = means.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let spread = (hi - lo) / (means.iter().sum::<f64>() / means.len() as f64);
        let c = Change::between(&first.strength, &last.strength);
        let _ = writeln!(
            out,
            "- {} (m_a = {}): the mean tensile strength {}, from {:.1} MPa (case {}) to {:.1} MPa (case {}), {} ({}); spread across meshes (max - min) / mean = {:.1} %, {} the paper's claimed {:.0} %.",
            s.name,
            s.area_modulus,
            trend(&means),
            c.from,
            first.case,
            c.to,
            last.case,
            signed_percent(c.relative()),
            c.resolution("MPa"),
            100.0 * spread,
            if spread <= PAPER_SPREAD {
                "within"
            } else {
                "outside"
            },
            100.0 * PAPER_SPREAD,
        );
    }
    out
}

/// The share of failed facets within 30 degrees of z against a random
/// orientation's, `1 - cos 30°`.
fn failure_pattern(share: f64) -> String {
    let random = 1.0 - 30f64.to_radians().cos();
    let verdict = if share > 1.5 * random {
        "more than a random orientation gives, as a main crack perpendicular to z implies"
    } else {
        "no more than a random orientation gives: the failed facets do not show a main crack perpendicular to z"
    };
    format!(
        "- Failure pattern (Figure 4: one main crack perpendicular to z): on average {:.0} % of the failed facets have normals within 30 degrees of z against {:.0} % for a random orientation, {verdict}. Look at `runs/<id>/snapshots.pvd` in ParaView coloured by `U3` to see the cracks; fragments per run are in the table.\n",
        100.0 * share,
        100.0 * random
    )
}

/// Why the strengths differ between meshes and between series: every
/// sentence computed from `series`, every explanation included only when
/// the numbers satisfy its premise.
fn explanation(series: &[SeriesPoints], ctx: &Context) -> String {
    let mut out = String::from(
        "Eq. (8) multiplies the strength scale of a facet of area A by (A/A0)^(-1/m_a). Each line compares that factor at the meshes' measured mean facet areas with the measured strengths. A change within twice its standard error (that of two independent means: runs that share a seed are correlated, so it overstates the scatter) is called not resolved and explained by nothing.\n\n",
    );
    for s in series {
        let Some((first, last)) = s.ends() else {
            continue;
        };
        let f1 = area_factor(first.facet_area, ctx.ref_area, s.area_modulus);
        let f2 = area_factor(last.facet_area, ctx.ref_area, s.area_modulus);
        let predicted = f2 / f1 - 1.0;
        let c = Change::between(&first.strength, &last.strength);
        let measured = c.relative();
        let _ = write!(
            out,
            "- {} (m_a = {}, so a larger facet is {}): from case {} to case {} the mean facet area goes from {:.5} to {:.5} mm^2 and the factor from {:.3} to {:.3}, {}. The mean tensile strength changes by {} ({}).",
            s.name,
            s.area_modulus,
            if s.area_modulus < 0.0 {
                "stronger"
            } else {
                "weaker"
            },
            first.case,
            last.case,
            first.facet_area,
            last.facet_area,
            f1,
            f2,
            signed_percent(predicted),
            signed_percent(measured),
            c.resolution("MPa"),
        );
        if c.resolved() == Some(false) {
            out.push_str(" No explanation is drawn from it.\n");
            continue;
        }
        if predicted * measured > 0.0 {
            out.push_str(
                " It moves the way the facet strengths do: the specimen strength follows the facet strengths at the mesh's own facet size (a crack has to break every facet across the section).",
            );
            let rest = measured - predicted;
            let two_se = c.two_se.map(|e| e / c.from);
            match two_se {
                Some(e) if rest.abs() <= e => {
                    let _ = write!(
                        out,
                        " The remainder, {:+.1} points, is within twice the standard error ({:.1} points): the area scaling accounts for the change.",
                        100.0 * rest,
                        100.0 * e
                    );
                }
                _ if rest < 0.0 => {
                    let _ = write!(
                        out,
                        " Beyond the area scaling the finer mesh is weaker by {:.1} points, as the other mesh effects make it: more facets to choose a weakest path from, stress concentrations of smaller elements.",
                        -100.0 * rest
                    );
                }
                _ => {
                    let _ = write!(
                        out,
                        " Beyond the area scaling the finer mesh is stronger by {:.1} points; the weakest-path effect of a finer mesh acts the other way, so this remainder is not explained here.",
                        100.0 * rest
                    );
                }
            }
        } else if measured < 0.0 {
            out.push_str(
                " It moves against the facet strengths: the finer mesh is weaker although its facets are not, so other mesh effects outweigh the area scaling (more facets to choose a weakest path from, stress concentrations of smaller elements).",
            );
        } else if measured > 0.0 {
            out.push_str(
                " It moves against the facet strengths: the finer mesh is stronger although its facets are not. Neither the area scaling nor the weakest-path effect (which weakens a finer mesh) explains that; it is not explained here.",
            );
        }
        out.push('\n');
    }
    between_series(&mut out, series, ctx);
    for s in series.iter().filter(|s| s.area_modulus == ctx.weibull_modulus) {
        let _ = write!(
            out,
            "- Weakest-link scaling ({}: m_a = m0 = {}): the survival probability of an area is the product of its facets' and depends only on the total area, so the strength distribution of a given area does not depend on how it is cut into facets, nor does its weakest facet.",
            s.name, ctx.weibull_modulus
        );
        if let Some((first, last)) = s.ends() {
            let c = Change::between(&first.strength, &last.strength);
            let _ = write!(
                out,
                " The specimen strength {} from case {} to case {} ({}, {}).",
                if c.resolved() == Some(false) {
                    "does not change beyond its scatter"
                } else {
                    "is not mesh-independent: it changes"
                },
                first.case,
                last.case,
                signed_percent(c.relative()),
                c.resolution("MPa"),
            );
        }
        out.push('\n');
    }
    moduli(&mut out, series, ctx);
    out
}

/// The difference between the first two series at each shared mesh
/// against Eq. (8)'s ratio of their facet strengths.
fn between_series(out: &mut String, series: &[SeriesPoints], ctx: &Context) {
    let [a, b, ..] = series else { return };
    let shared: Vec<(&MeshPoint, &MeshPoint)> = a
        .meshes
        .iter()
        .filter_map(|m| Some((m, b.meshes.iter().find(|n| n.case == m.case)?)))
        .collect();
    if shared.is_empty() {
        return;
    }
    let _ = write!(
        out,
        "- {} against {} at equal mesh (same facets; Eq. (8) puts the ratio of their facet strengths at (A/A0)^(1/m_b - 1/m_a)):",
        a.name, b.name
    );
    let (mut resolved, mut sign_off, mut size_off) = (0, Vec::new(), Vec::new());
    let mut signs = Vec::new();
    for (i, (ma, mb)) in shared.iter().enumerate() {
        let predicted = area_factor(ma.facet_area, ctx.ref_area, a.area_modulus)
            / area_factor(mb.facet_area, ctx.ref_area, b.area_modulus)
            - 1.0;
        let c = Change::between(&mb.strength, &ma.strength);
        let _ = write!(
            out,
            "{} case {} (A/A0 = {:.2}): {} measured, {} from Eq. (8){}",
            if i == 0 { "" } else { ";" },
            ma.case,
            ma.facet_area / ctx.ref_area,
            signed_percent(c.relative()),
            signed_percent(predicted),
            if c.resolved() == Some(false) {
                " (not resolved)"
            } else {
                ""
            }
        );
        signs.push(predicted > 0.0);
        if c.resolved() == Some(false) {
            continue;
        }
        resolved += 1;
        if c.relative() * predicted <= 0.0 {
            sign_off.push(ma.case.to_string());
        } else if c
            .two_se
            .is_some_and(|e| (c.relative() - predicted).abs() > e / c.from)
        {
            size_off.push(ma.case.to_string());
        }
    }
    let _ = write!(
        out,
        ". Of {resolved} resolved meshes, {} have the sign of Eq. (8) and {} its size within twice the standard error",
        resolved - sign_off.len(),
        resolved - sign_off.len() - size_off.len()
    );
    if resolved == 0 {
        out.push_str(": no difference between the series is resolved.\n");
        return;
    }
    if sign_off.is_empty() && size_off.is_empty() {
        out.push_str(": the difference between the series is the area scaling of Eq. (8)");
    } else if sign_off.is_empty() {
        let _ = write!(
            out,
            ": the difference between the series has the sign of the area scaling of Eq. (8), not its size at case {}",
            size_off.join(", ")
        );
    } else {
        let _ = write!(
            out,
            "; at case {} the sign differs, so there the difference is not the area scaling of Eq. (8)",
            sign_off.join(", ")
        );
    }
    if sign_off.is_empty() && signs.iter().any(|s| *s) && signs.iter().any(|s| !*s) {
        out.push_str(", which changes sign where the facet area crosses A0");
    }
    out.push_str(".\n");
}

/// The modulus from the coarsest to the finest mesh; the penalty-spring
/// compliance named only if the modulus falls with refinement.
fn moduli(out: &mut String, series: &[SeriesPoints], ctx: &Context) {
    let mut parts = Vec::new();
    let mut falls = true;
    let mut ends = None;
    for s in series {
        let Some((first, last)) = s.ends() else {
            continue;
        };
        if !(first.modulus_gpa.n > 0 && last.modulus_gpa.n > 0) {
            continue;
        }
        let c = Change::between(&first.modulus_gpa, &last.modulus_gpa);
        falls &= c.diff() < 0.0 && c.resolved() != Some(false);
        ends = Some((first.case, last.case));
        parts.push(format!(
            "{}: {:.1} to {:.1} GPa, {}",
            s.name,
            c.from,
            c.to,
            signed_percent(c.relative())
        ));
    }
    let Some((c1, c2)) = ends else { return };
    let kh = |case: u8| {
        TABLE2_SIZE_MM
            .get(usize::from(case).wrapping_sub(1))
            .map_or(f64::NAN, |h| ctx.stiffness_over_youngs * h)
    };
    if falls {
        let _ = writeln!(
            out,
            "- The elastic modulus falls with refinement in every series ({}): a mesh effect apart from the strengths, the compliance of the penalty springs, with more interfaces per unit length in a finer mesh (K1 h / E from {:.1} at case {c1} to {:.1} at case {c2}).",
            parts.join("; "),
            kh(c1),
            kh(c2)
        );
    } else {
        let _ = writeln!(
            out,
            "- The elastic modulus does not fall with refinement in every series ({}), so the compliance of the penalty springs, which grows as the mesh is refined, is not what the table shows.",
            parts.join("; ")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(case: u8, strengths: &[f64], modulus: f64) -> MeshPoint {
        MeshPoint {
            case,
            facet_area: TABLE2_FACET_AREA_MM2[usize::from(case) - 1],
            strength: Moments::of(strengths),
            modulus_gpa: Moments::of(&[modulus, modulus + 0.1, modulus - 0.1]),
        }
    }

    fn series(name: &str, area_modulus: f64, strengths: [[f64; 3]; 4]) -> SeriesPoints {
        SeriesPoints {
            name: name.into(),
            area_modulus,
            meshes: (1..=4u8)
                .map(|c| point(c, &strengths[usize::from(c) - 1], 320.0 - 14.0 * f64::from(c)))
                .collect(),
        }
    }

    const CTX: Context = Context {
        weibull_modulus: 11.0,
        ref_area: 0.013,
        stiffness_over_youngs: 4.6e7 / 335e3,
    };

    /// The stored mesh study's strengths: the paper series falls, the
    /// weakest-link series rises with refinement.
    fn measured() -> Vec<SeriesPoints> {
        vec![
            series(
                PAPER,
                -11.0,
                [
                    [400.0, 414.0, 428.0],
                    [343.0, 360.0, 377.0],
                    [343.0, 355.0, 367.0],
                    [333.0, 344.0, 355.0],
                ],
            ),
            series(
                WEAKEST_LINK,
                11.0,
                [
                    [320.0, 337.0, 354.0],
                    [338.0, 355.0, 372.0],
                    [392.0, 400.0, 408.0],
                    [392.0, 402.0, 412.0],
                ],
            ),
        ]
    }

    #[test]
    fn explanation_follows_the_measured_trends_works() {
        let text = explanation(&measured(), &CTX);
        // The paper series falls by 16.9 %, the weakest-link series rises by 19.3 %.
        assert!(
            text.contains("The mean tensile strength changes by -16.9 %"),
            "{text}"
        );
        assert!(
            text.contains("The mean tensile strength changes by +19.3 %"),
            "{text}"
        );
        assert_eq!(
            text.matches("It moves the way the facet strengths do").count(),
            2,
            "{text}"
        );
        assert!(!text.contains("It moves against"), "{text}");
        assert!(
            text.contains("changes sign where the facet area crosses A0"),
            "{text}"
        );
        assert!(
            text.contains("The elastic modulus falls with refinement in every series"),
            "{text}"
        );
        assert!(text.contains("is not mesh-independent"), "{text}");
        let cmp = comparison(&measured());
        assert!(
            cmp.contains("paper (m_a = -11): the mean tensile strength falls at every refinement"),
            "{cmp}"
        );
        assert!(
            cmp.contains("weakest-link (m_a = 11): the mean tensile strength rises at every refinement"),
            "{cmp}"
        );
    }

    #[test]
    fn explanation_opposite_trends_fails() {
        // The same numbers with the meshes' strengths reversed: each series
        // now moves against its facet strengths, and the paragraph says so.
        let reversed: Vec<SeriesPoints> = measured()
            .into_iter()
            .map(|mut s| {
                let strengths: Vec<Moments> = s.meshes.iter().rev().map(|m| m.strength).collect();
                for (m, st) in s.meshes.iter_mut().zip(strengths) {
                    m.strength = st;
                }
                s
            })
            .collect();
        let (before, after) = (explanation(&measured(), &CTX), explanation(&reversed, &CTX));
        assert_ne!(before, after);
        assert!(
            !after.contains("It moves the way the facet strengths do"),
            "{after}"
        );
        assert!(
            after.contains("the finer mesh is stronger although its facets are not"),
            "{after}"
        );
        assert!(
            after.contains("the finer mesh is weaker although its facets are not"),
            "{after}"
        );
        assert!(
            after.contains("the sign differs, so there the difference is not the area scaling"),
            "{after}"
        );
        let cmp = comparison(&reversed);
        assert!(
            cmp.contains("paper (m_a = -11): the mean tensile strength rises at every refinement"),
            "{cmp}"
        );
    }

    #[test]
    fn explanation_unresolved_change_fails() {
        // Equal means within the scatter: no explanation is drawn.
        let flat = series(PAPER, -11.0, [[350.0, 360.0, 370.0]; 4]);
        let text = explanation(std::slice::from_ref(&flat), &CTX);
        assert!(
            text.contains("not resolved). No explanation is drawn from it."),
            "{text}"
        );
        assert!(!text.contains("It moves"), "{text}");
        let mut stiff = flat;
        for m in &mut stiff.meshes {
            m.modulus_gpa = Moments::of(&[300.0, 300.1, 299.9]);
        }
        let text = explanation(&[stiff], &CTX);
        assert!(
            text.contains("The elastic modulus does not fall with refinement"),
            "{text}"
        );
    }

    #[test]
    fn failure_pattern_works() {
        assert!(failure_pattern(0.23).contains("23 % of the failed facets"));
        assert!(failure_pattern(0.23).contains("as a main crack perpendicular to z implies"));
        assert!(failure_pattern(0.14).contains("do not show a main crack"));
    }
}
