//! The paper's "the elastic modulus rises with m0" (Section 3.2, Figure
//! 6b) tested on the study's own runs (issue 16): the modulus read off
//! each run's stress-strain curve by other definitions (least-squares
//! slopes over other windows of the peak, the pre-peak secant at 90 % of
//! the peak, the secant at the peak), how much the curve bends before the
//! peak, and the facets damaged before the peak where the run folders
//! keep them (`runs/<id>/stress_strain.csv`, column `damaged_facets`: the
//! records keep strain and stress only). Every sentence of the report's
//! section is decided by the numbers printed beside it.

use std::fmt::Write as _;
use std::path::Path;

use crate::Error;
use crate::output::{Row, fit_modulus};
use crate::study::figures::{Chart, mean_and_spread, plot};
use crate::study::record::Record;
use crate::study::spec::RunSpec;

mod report;

pub(super) use self::report::section;

/// The paper's claim, Section 3.2 on Figure 6b (it prints no modulus
/// values and does not say how the modulus was measured).
pub const PAPER_MODULUS_CLAIM: &str = "material with smaller m_0 (i.e., more heterogeneous material with a higher number of bigger flaws) exhibits lower tensile strength and elastic modulus";

/// A way to read an elastic modulus off a stress-strain curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Definition {
    /// Least-squares slope over the rows up to the peak with stress in
    /// `[lo, hi]` x the peak (the runs' own modulus: 0.1, 0.5).
    Slope(f64, f64),
    /// Secant from the origin to the first crossing of this fraction of
    /// the peak before the peak (strain interpolated between rows).
    Secant(f64),
    /// Strength over strain at the peak.
    PeakSecant,
}

/// The definitions compared, the runs' own first.
pub(super) const DEFINITIONS: [Definition; 5] = [
    Definition::Slope(0.1, 0.5),
    Definition::Slope(0.1, 0.9),
    Definition::Slope(0.5, 0.9),
    Definition::Secant(0.9),
    Definition::PeakSecant,
];
/// Index in [`DEFINITIONS`] of the runs' own modulus.
const OURS: usize = 0;
/// Index in [`DEFINITIONS`] of the slope 50-90 %.
const UPPER: usize = 2;
/// Index in [`DEFINITIONS`] of the secant at the peak.
const AT_PEAK: usize = 4;

fn pct(x: f64) -> f64 {
    (100.0 * x).round()
}

impl Definition {
    /// Its name in the report.
    pub(super) fn name(self) -> String {
        match self {
            Definition::Slope(lo, hi) => format!(
                "slope {}-{} % of the peak{}",
                pct(lo),
                pct(hi),
                if self == DEFINITIONS[OURS] { " (ours)" } else { "" }
            ),
            Definition::Secant(f) => format!("pre-peak secant at {} % of the peak", pct(f)),
            Definition::PeakSecant => "secant at the peak (strength / strain at peak)".into(),
        }
    }

    /// Its column in `modulus_definitions.csv`.
    fn key(self) -> String {
        match self {
            Definition::Slope(lo, hi) => format!("slope_{}_{}_gpa", pct(lo), pct(hi)),
            Definition::Secant(f) => format!("secant_{}_gpa", pct(f)),
            Definition::PeakSecant => "secant_peak_gpa".into(),
        }
    }

    /// The modulus (MPa) of `curve` (strain, stress in MPa per row) whose
    /// peak, read from every step, is `peak` MPa at `strain_at_peak`;
    /// `None` if the rows up to the peak do not give it.
    pub(super) fn of(self, curve: &[[f64; 2]], peak: f64, strain_at_peak: f64) -> Option<f64> {
        let last = peak_row(curve.iter().map(|p| p[0]), strain_at_peak)?;
        match self {
            Definition::Slope(lo, hi) => {
                let rows: Vec<Row> = curve[..=last]
                    .iter()
                    .map(|p| Row {
                        strain: p[0],
                        stress: p[1],
                        ..Row::default()
                    })
                    .collect();
                fit_modulus(&rows, last, peak, lo, hi)
            }
            Definition::Secant(f) => {
                let target = f * peak;
                let i = curve[..=last].iter().position(|p| p[1] >= target)?;
                let [e1, s1] = curve[i];
                let [e0, s0] = *curve.get(i.checked_sub(1)?)?;
                let e = e0 + (target - s0) * (e1 - e0) / (s1 - s0);
                (e > 0.0).then(|| target / e)
            }
            Definition::PeakSecant => (strain_at_peak > 0.0).then(|| peak / strain_at_peak),
        }
    }
}

/// The row at or last before the peak: the last whose strain is not past
/// `strain_at_peak` (allowing the CSV's ten significant digits).
fn peak_row(
    mut strains: impl DoubleEndedIterator<Item = f64> + ExactSizeIterator,
    strain_at_peak: f64,
) -> Option<usize> {
    strains.rposition(|e| e <= strain_at_peak * (1.0 + 1e-9))
}

/// Damaged cohesive elements (some damage: past their strength,
/// softening) at three points of the rise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Damage {
    /// At the first row reaching 50 % of the peak (the top of our fit window).
    pub(super) half: usize,
    /// At the first row reaching 90 % of the peak.
    pub(super) ninety: usize,
    /// At the row at or last before the peak.
    pub(super) peak: usize,
}

/// The [`Damage`] of a run's `stress_strain.csv` text; `None` if a column
/// is missing, a row does not parse or the curve does not reach the points.
pub(super) fn damage_of_csv(text: &str, peak: f64, strain_at_peak: f64) -> Option<Damage> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next()?.split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (e, s, d) = (col("strain")?, col("stress_mpa")?, col("damaged_facets")?);
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((
                f.get(e)?.parse::<f64>().ok()?,
                f.get(s)?.parse::<f64>().ok()?,
                f.get(d)?.parse::<usize>().ok()?,
            ))
        })
        .collect::<Option<Vec<_>>>()?;
    let last = peak_row(rows.iter().map(|r| r.0), strain_at_peak)?;
    let first = |f: f64| rows[..=last].iter().find(|r| r.1 >= f * peak).map(|r| r.2);
    Some(Damage {
        half: first(0.5)?,
        ninety: first(0.9)?,
        peak: rows[last].2,
    })
}

/// What the analysis keeps of one run.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RunModuli {
    /// The run's id.
    pub(super) id: String,
    /// Its m0.
    pub(super) m0: f64,
    /// Its seed.
    pub(super) seed: u64,
    /// The modulus by each of [`DEFINITIONS`] (GPa).
    pub(super) gpa: [Option<f64>; DEFINITIONS.len()],
    /// The run's own modulus, from its summary (GPa).
    pub(super) stored_gpa: Option<f64>,
    /// Its cohesive elements.
    pub(super) cohesive: usize,
    /// Its damaged facets before the peak, if its folder keeps the curve's CSV.
    pub(super) damage: Option<Damage>,
}

impl RunModuli {
    /// How much the curve bends before the peak: 1 - secant at the peak /
    /// slope 10-50 % (%).
    fn bend_percent(&self) -> Option<f64> {
        Some(100.0 * (1.0 - self.gpa[AT_PEAK]? / self.gpa[OURS]?))
    }

    /// The tangent stiffness lost before the peak: 1 - slope 50-90 % /
    /// slope 10-50 % (%); unlike the secant, blind to an offset of the
    /// curve at the origin.
    fn loss_percent(&self) -> Option<f64> {
        Some(100.0 * (1.0 - self.gpa[UPPER]? / self.gpa[OURS]?))
    }
}

/// The analysis of every finished run of the study (`dir`: the study folder).
pub(super) fn analyse(dir: &Path, specs: &[RunSpec], records: &[Option<Record>]) -> Vec<RunModuli> {
    specs
        .iter()
        .zip(records)
        .filter_map(|(s, r)| {
            let r = r.as_ref()?;
            let m = r.measures.as_ref()?;
            let csv = dir.join("runs").join(&r.id).join("stress_strain.csv");
            Some(RunModuli {
                id: r.id.clone(),
                m0: s.scene.weibull.modulus,
                seed: s.seed,
                gpa: DEFINITIONS.map(|d| d.of(&r.curve, m.strength, m.strain_at_peak).map(|e| e / 1e3)),
                stored_gpa: m.modulus.map(|e| e / 1e3),
                cohesive: m.cohesive,
                damage: std::fs::read_to_string(csv)
                    .ok()
                    .and_then(|t| damage_of_csv(&t, m.strength, m.strain_at_peak)),
            })
        })
        .collect()
}

/// `modulus_definitions.csv`: one row per run.
pub(super) fn csv(runs: &[RunModuli]) -> String {
    let opt = |x: Option<f64>| x.map(|v| format!("{v:.6}")).unwrap_or_default();
    let mut out = String::from("id,m0,seed,");
    for d in DEFINITIONS {
        let _ = write!(out, "{},", d.key());
    }
    out.push_str("stored_modulus_gpa,cohesive,damaged_at_50,damaged_at_90,damaged_at_peak\n");
    for r in runs {
        let _ = write!(out, "{},{},{},", r.id, r.m0, r.seed);
        for g in r.gpa {
            let _ = write!(out, "{},", opt(g));
        }
        let dmg = |f: fn(&Damage) -> usize| r.damage.as_ref().map(|d| f(d).to_string()).unwrap_or_default();
        let _ = writeln!(
            out,
            "{},{},{},{},{}",
            opt(r.stored_gpa),
            r.cohesive,
            dmg(|d| d.half),
            dmg(|d| d.ninety),
            dmg(|d| d.peak)
        );
    }
    out
}

/// `fig6b_modulus_definitions.png/svg`: every definition against m0.
pub(super) fn figure(dir: &Path, moduli: &[f64], runs: &[RunModuli]) -> Result<(), Error> {
    let mut series = Vec::new();
    for (k, d) in DEFINITIONS.iter().enumerate() {
        let data: Vec<(f64, Vec<f64>)> = moduli
            .iter()
            .map(|&m0| {
                (
                    // Side by side, so that the bars do not hide each other.
                    m0 + 0.06 * (k as f64 - 0.5 * (DEFINITIONS.len() - 1) as f64),
                    runs.iter()
                        .filter(|r| r.m0 == m0)
                        .filter_map(|r| r.gpa[k])
                        .collect(),
                )
            })
            .collect();
        series.extend(mean_and_spread(&d.name(), k, &data));
    }
    let lo = moduli.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = moduli.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    plot(
        dir,
        "fig6b_modulus_definitions",
        &Chart {
            title: "Elastic modulus against m0 by definition (mean ± 1 std; offset in m0 to be seen)",
            x_label: "Weibull modulus m0 (-)",
            y_label: "elastic modulus (GPa)",
            log_x: false,
            log_y: false,
            y_from_zero: false,
            x_range: Some((lo - 0.5, hi + 0.5)),
        },
        &series,
    )
}

#[cfg(test)]
mod tests;
