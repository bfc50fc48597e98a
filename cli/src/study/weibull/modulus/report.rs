//! The section of the Weibull report that tests the paper's "modulus
//! rises with m0": per measure its trend against m0, and the sentences
//! decided by those trends.

use std::fmt::Write as _;

use super::{DEFINITIONS, Damage, OURS, PAPER_MODULUS_CLAIM, RunModuli};
use crate::study::report::signed_percent;
use crate::study::statistics::{Change, Moments};

/// A measure's change with m0: its moments per m0 (those with runs), the
/// change from the first to the last, and the same-seed differences.
struct Trend {
    per_m0: Vec<(f64, Moments)>,
    change: Option<(f64, f64, Change)>,
    paired: Moments,
}

fn trend(moduli: &[f64], runs: &[RunModuli], pick: &dyn Fn(&RunModuli) -> Option<f64>) -> Trend {
    let per_m0: Vec<(f64, Moments)> = moduli
        .iter()
        .map(|&m0| {
            let v: Vec<f64> = runs.iter().filter(|r| r.m0 == m0).filter_map(pick).collect();
            (m0, Moments::of(&v))
        })
        .collect();
    let with: Vec<&(f64, Moments)> = per_m0.iter().filter(|(_, m)| m.n > 0).collect();
    let change = match with.as_slice() {
        [(a, first), .., (b, last)] => Some((*a, *b, Change::between(first, last))),
        _ => None,
    };
    let diffs: Vec<f64> = change
        .map(|(a, b, _)| {
            runs.iter()
                .filter(|r| r.m0 == a)
                .filter_map(|r| {
                    let twin = runs.iter().find(|t| t.m0 == b && t.seed == r.seed)?;
                    Some(pick(twin)? - pick(r)?)
                })
                .collect()
        })
        .unwrap_or_default();
    Trend {
        per_m0,
        change,
        paired: Moments::of(&diffs),
    }
}

/// A change's direction against its scatter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Rises,
    Falls,
    Flat,
    Unknown,
}

fn verdict(c: &Change) -> Verdict {
    match c.resolved() {
        Some(true) if c.diff() > 0.0 => Verdict::Rises,
        Some(true) => Verdict::Falls,
        Some(false) => Verdict::Flat,
        None => Verdict::Unknown,
    }
}

impl Verdict {
    fn words(self) -> &'static str {
        match self {
            Verdict::Rises => "rises with m0",
            Verdict::Falls => "falls with m0",
            Verdict::Flat => "is flat in m0",
            Verdict::Unknown => "has an unknown scatter (one realization)",
        }
    }
}

impl Trend {
    fn verdict(&self) -> Verdict {
        self.change.map_or(Verdict::Unknown, |(_, _, c)| verdict(&c))
    }

    /// Twice the standard error of the mean same-seed difference, with
    /// at least two shared seeds.
    fn paired_two_se(&self) -> Option<f64> {
        let p = &self.paired;
        (p.n >= 2).then(|| 2.0 * p.std / (p.n as f64).sqrt())
    }

    /// "+x unit (+y %), beyond/within twice its standard error ...; the
    /// same seeds: ...".
    fn change_text(&self, unit: &str, digits: usize) -> String {
        let Some((a, b, c)) = self.change else {
            return "fewer than two m0 have results".into();
        };
        let p = &self.paired;
        let paired = if let Some(two_se) = self.paired_two_se() {
            format!(
                "on the {} shared seeds {:+.digits$} ± {two_se:.digits$} {unit} (2 s.e.), {}",
                p.n,
                p.mean,
                if p.mean.abs() > two_se {
                    "resolved"
                } else {
                    "not resolved"
                }
            )
        } else {
            format!("{} shared seed(s)", p.n)
        };
        let rel = if unit == "%" {
            String::new()
        } else {
            format!(" ({})", signed_percent(c.relative()))
        };
        format!(
            "from m0 = {a} to {b} {:+.digits$} {unit}{rel}, {}; {paired}",
            c.diff(),
            c.resolution(unit)
        )
    }

    /// The mean at m0 (as printed), `None` without runs there.
    fn mean_at(&self, m0: f64) -> Option<f64> {
        self.per_m0
            .iter()
            .find(|(m, s)| *m == m0 && s.n > 0)
            .map(|(_, s)| s.mean)
    }
}

/// "mean ± s.e." of a group (`-` without runs).
fn cell(m: &Moments, digits: usize) -> String {
    match m.n {
        0 => "-".into(),
        1 => format!("{:.digits$}", m.mean),
        n => format!("{:.digits$} ± {:.digits$}", m.mean, m.std / (n as f64).sqrt()),
    }
}

/// The report's section. `fractions`: Figure 5's (m0, Monte Carlo
/// fraction below 350 MPa).
pub(in crate::study::weibull) fn section(
    moduli: &[f64],
    runs: &[RunModuli],
    fractions: &[(f64, f64)],
) -> String {
    let mut out = String::from("## Does the elastic modulus rise with m0? (issue 16)\n\n");
    let _ = writeln!(
        out,
        "The paper (Section 3.2, on Figure 6b): \"{PAPER_MODULUS_CLAIM}\". It prints no modulus values and does not say how it measured the modulus. Below, each run's modulus is read off its stress-strain curve by other definitions (`modulus_definitions.csv`, `fig6b_modulus_definitions.png`); mean ± standard error per m0, and the change from the smallest to the largest m0 against twice its standard error as above, with the same-seed (paired) differences beside it.\n"
    );
    if runs.is_empty() {
        out.push_str("No run has results.\n");
        return out;
    }
    let refit = runs
        .iter()
        .filter_map(|r| Some((r.gpa[OURS]? - r.stored_gpa?).abs()))
        .fold(None, |w: Option<f64>, d| Some(w.map_or(d, |w| w.max(d))));
    if let Some(d) = refit {
        let _ = writeln!(
            out,
            "Refitted from the records' curves, the slope 10-50 % of the peak differs from the runs' own moduli by at most {d:.2e} GPa.\n"
        );
    }
    let t = Trends::of(moduli, runs);
    // The table.
    out.push_str("| measure (mean ± s.e.) |");
    for m0 in moduli {
        let _ = write!(out, " m0 = {m0} |");
    }
    out.push_str(" verdict |\n|---|");
    out.push_str(&"---|".repeat(moduli.len() + 1));
    out.push('\n');
    let mut row = |name: String, t: &Trend, digits: usize| {
        let _ = write!(out, "| {name} |");
        for (_, m) in &t.per_m0 {
            let _ = write!(out, " {} |", cell(m, digits));
        }
        let _ = writeln!(out, " {} |", t.verdict().words());
    };
    for (d, tr) in DEFINITIONS.iter().zip(&t.defs) {
        row(format!("{} (GPa)", d.name()), tr, 1);
    }
    row(
        "bend: 1 - secant at the peak / slope 10-50 % (%)".into(),
        &t.bend,
        2,
    );
    row(
        "stiffness loss: 1 - slope 50-90 % / slope 10-50 % (%)".into(),
        &t.loss,
        2,
    );
    row("damaged facets at 50 % of the peak".into(), &t.half, 1);
    row("damaged facets at 90 % of the peak".into(), &t.ninety, 1);
    row("damaged facets at the peak".into(), &t.at_peak, 1);
    row(
        "damaged facets at the peak (% of the cohesive elements)".into(),
        &t.peak_pct,
        2,
    );
    out.push('\n');
    // 1. Fit window, 2. secant at the peak.
    out.push_str("Fit window and secant:\n\n");
    for (d, tr) in DEFINITIONS.iter().zip(&t.defs) {
        let _ = writeln!(
            out,
            "- the {} {}: {}.",
            d.name(),
            tr.verdict().words(),
            tr.change_text("GPa", 1)
        );
    }
    let _ = writeln!(
        out,
        "- the bend, 1 - secant at the peak / slope 10-50 %, {}: {}{}.",
        t.bend.verdict().words(),
        t.bend.change_text("%", 2),
        bend_shape(&t.bend).map(|b| format!("; {b}")).unwrap_or_default()
    );
    let _ = writeln!(
        out,
        "- the stiffness loss, 1 - slope 50-90 % / slope 10-50 %, {}: {}{}.\n",
        t.loss.verdict().words(),
        t.loss.change_text("%", 2),
        loss_shape(&t.loss).map(|b| format!("; {b}")).unwrap_or_default()
    );
    // 3. Pre-peak damage.
    out.push_str(&damage_text(runs, &t, fractions));
    // What our model predicts.
    out.push_str("\n### What our model predicts\n\n");
    out.push_str(&prediction(&t));
    out
}

/// Every measure's trend.
struct Trends {
    /// Per [`DEFINITIONS`].
    defs: Vec<Trend>,
    bend: Trend,
    loss: Trend,
    half: Trend,
    ninety: Trend,
    at_peak: Trend,
    /// Damaged at the peak, % of the cohesive elements.
    peak_pct: Trend,
}

impl Trends {
    fn of(moduli: &[f64], runs: &[RunModuli]) -> Self {
        let dmg = |f: fn(&Damage) -> usize| move |r: &RunModuli| r.damage.as_ref().map(|d| f(d) as f64);
        let dmg_pct = |f: fn(&Damage) -> usize| {
            move |r: &RunModuli| {
                r.damage
                    .as_ref()
                    .map(|d| 100.0 * f(d) as f64 / r.cohesive.max(1) as f64)
            }
        };
        Trends {
            defs: (0..DEFINITIONS.len())
                .map(|k| trend(moduli, runs, &move |r: &RunModuli| r.gpa[k]))
                .collect(),
            bend: trend(moduli, runs, &RunModuli::bend_percent),
            loss: trend(moduli, runs, &RunModuli::loss_percent),
            half: trend(moduli, runs, &dmg(|d| d.half)),
            ninety: trend(moduli, runs, &dmg(|d| d.ninety)),
            at_peak: trend(moduli, runs, &dmg(|d| d.peak)),
            peak_pct: trend(moduli, runs, &dmg_pct(|d| d.peak)),
        }
    }
}

/// The pre-peak damage paragraph (3.), from the runs' CSVs where present.
fn damage_text(runs: &[RunModuli], t: &Trends, fractions: &[(f64, f64)]) -> String {
    let (half, at_peak, peak_pct) = (&t.half, &t.at_peak, &t.peak_pct);
    let with = runs.iter().filter(|r| r.damage.is_some()).count();
    let weak = match (fractions.first(), fractions.last()) {
        (Some((a, fa)), Some((b, fb))) if a != b => format!(
            "Figure 5 puts {:.1} % of the facets below 350 MPa at m0 = {a} and {:.1} % at m0 = {b}",
            100.0 * fa,
            100.0 * fb
        ),
        _ => "Figure 5 has fewer than two m0".into(),
    };
    let mut out = String::from("Pre-peak damage of weak facets: ");
    if with == 0 {
        let _ = writeln!(
            out,
            "the records keep strain and stress per row but no damage count, and no run folder here keeps its `stress_strain.csv` (column `damaged_facets`), so the facets damaged before the peak cannot be counted. What exists: {weak}. Missing: the damaged facets at the peak (or per row) in the records."
        );
        return out;
    }
    let _ = write!(
        out,
        "counted from `runs/<id>/stress_strain.csv` (column `damaged_facets`; the records keep no damage count) for {with} of {} runs. {weak}.",
        runs.len()
    );
    if let Some((a, b, c)) = at_peak.change {
        let pa = peak_pct.mean_at(a).unwrap_or(f64::NAN);
        let pb = peak_pct.mean_at(b).unwrap_or(f64::NAN);
        let _ = write!(
            out,
            " At the peak {:.1} facets ({pa:.2} % of the cohesive elements) are damaged at m0 = {a} and {:.1} ({pb:.2} %) at m0 = {b}: the count {} ({}).",
            c.from,
            c.to,
            verdict(&c).words(),
            at_peak.change_text("facets", 1)
        );
    }
    let most_half = half
        .per_m0
        .iter()
        .map(|(_, m)| m.max)
        .fold(0.0, |w: f64, x| if x > w { x } else { w });
    if most_half == 0.0 {
        out.push_str(" No run has a damaged facet at 50 % of the peak: below it every cohesive element is on its linear penalty branch, so the slope 10-50 % cannot see the weak facets.\n");
    } else {
        let list: Vec<String> = half
            .per_m0
            .iter()
            .filter(|(_, m)| m.n > 0)
            .map(|(m0, m)| format!("{m0}: {:.1}", m.mean))
            .collect();
        let _ = writeln!(
            out,
            " At 50 % of the peak, the top of our fit window, some facets are already damaged (mean per m0 {}; at most {most_half:.0} in a run).",
            list.join(", ")
        );
    }
    out
}

/// The smallest and the largest mean over the m0 with runs.
fn range(t: &Trend) -> Option<(f64, f64)> {
    let means = t.per_m0.iter().filter(|(_, m)| m.n > 0).map(|(_, m)| m.mean);
    let lo = means.clone().reduce(f64::min)?;
    Some((lo, means.reduce(f64::max)?))
}

/// The tangent stiffness loss in words, from its means per m0.
fn loss_shape(loss: &Trend) -> Option<String> {
    let (lo, hi) = range(loss)?;
    let more = match loss.verdict() {
        Verdict::Falls => ", more at small m0",
        Verdict::Rises => ", less at small m0",
        _ => "",
    };
    Some(if lo > 0.0 {
        format!(
            "at every m0 the slope 50-90 % lies {lo:.2} to {hi:.2} % below the slope 10-50 %: the curve softens before the peak{more}"
        )
    } else if hi < 0.0 {
        format!(
            "at every m0 the slope 50-90 % lies {:.2} to {:.2} % above the slope 10-50 %: the curve stiffens before the peak",
            -hi, -lo
        )
    } else {
        format!(
            "the slope 50-90 % lies within {:.2} % of the slope 10-50 % (loss {lo:.2} to {hi:.2} %, both signs)",
            lo.abs().max(hi.abs())
        )
    })
}

/// The shape of the curve before the peak, from the bend's means per m0.
fn bend_shape(bend: &Trend) -> Option<String> {
    let (lo, hi) = range(bend)?;
    let range = format!("bend {lo:.2} to {hi:.2} %");
    Some(if hi < 0.0 {
        format!(
            "at every m0 the secant at the peak lies above the slope 10-50 % ({range}): the curve does not bend down before the peak"
        )
    } else if lo > 0.0 {
        format!(
            "at every m0 the secant at the peak lies below the slope 10-50 % ({range}): the curve bends down before the peak{}",
            match bend.verdict() {
                Verdict::Falls => ", more at small m0",
                Verdict::Rises => ", less at small m0",
                _ => "",
            }
        )
    } else {
        format!(
            "the secant at the peak lies within {:.2} % of the slope 10-50 % ({range}, both signs)",
            lo.abs().max(hi.abs())
        )
    })
}

/// "What our model predicts": which definitions rise with m0, by how
/// much, and what the bend and the damage say of the mechanism.
fn prediction(all: &Trends) -> String {
    let (trends, half, at_peak, peak_pct, bend, loss) = (
        &all.defs,
        &all.half,
        &all.at_peak,
        &all.peak_pct,
        &all.bend,
        &all.loss,
    );
    let defs = || {
        DEFINITIONS
            .iter()
            .zip(trends)
            .filter_map(|(d, t)| Some((d.name(), t, t.change?.2)))
    };
    let named = |v: Verdict| -> Vec<String> {
        defs()
            .filter(|(_, t, _)| t.verdict() == v)
            .map(|(name, _, c)| {
                format!(
                    "the {name} ({:+.1} GPa, {})",
                    c.diff(),
                    signed_percent(c.relative())
                )
            })
            .collect()
    };
    let (rising, flat, falling) = (named(Verdict::Rises), named(Verdict::Flat), named(Verdict::Falls));
    let unknown = named(Verdict::Unknown);
    let mut out = String::new();
    if !unknown.is_empty() {
        let _ = write!(
            out,
            "Of unknown scatter (one realization at an end of the m0 range): {}. ",
            unknown.join("; ")
        );
    }
    if !flat.is_empty() {
        let _ = write!(out, "Flat in m0: {}. ", flat.join("; "));
    }
    if !falling.is_empty() {
        let _ = write!(out, "Falling with m0: {}. ", falling.join("; "));
    }
    if rising.is_empty() && flat.is_empty() && falling.is_empty() {
        out.push_str("Without the scatter this study cannot say whether our model gives the paper's rise (lower modulus at smaller m0); rerun it with more realizations.");
    } else if rising.is_empty() {
        out.push_str("No definition of the modulus rises with m0 beyond its scatter: our model does not give the paper's rise (lower modulus at smaller m0) with any of them.");
        let bound = defs()
            .filter_map(|(name, _, c)| Some((name, c.diff() + c.two_se?, c.from)))
            .reduce(|w, x| if x.1 > w.1 { x } else { w });
        if let Some((name, up, from)) = bound {
            let _ = write!(
                out,
                " The largest rise the scatter leaves open (change plus twice its standard error) is {up:+.1} GPa ({}), for the {name}.",
                signed_percent(up / from)
            );
        }
    } else {
        let _ = write!(out, "Rising with m0: {}. ", rising.join("; "));
        let rising_names: Vec<String> = defs()
            .filter(|(_, t, _)| t.verdict() == Verdict::Rises)
            .map(|(n, _, _)| n)
            .collect();
        let largest = defs()
            .filter(|(_, t, _)| t.verdict() == Verdict::Rises)
            .map(|(name, _, c)| (name, c.relative()))
            .reduce(|w, x| if x.1 > w.1 { x } else { w });
        let _ = write!(
            out,
            "So our model gives the paper's direction (lower modulus at smaller m0) {}, by up to {} ({}); the paper prints no values to compare the size with.",
            if trends[OURS].verdict() == Verdict::Rises {
                "with our own definition too".to_string()
            } else {
                format!(
                    "if the paper's modulus is the {}, not with our slope 10-50 %",
                    rising_names.join(" or the ")
                )
            },
            largest.as_ref().map(|l| signed_percent(l.1)).unwrap_or_default(),
            largest.map(|l| l.0).unwrap_or_default(),
        );
    }
    // Rises resolved only on the shared seeds.
    let paired: Vec<String> = defs()
        .filter(|(_, t, _)| t.verdict() != Verdict::Rises)
        .filter(|(_, t, _)| t.paired_two_se().is_some_and(|e| t.paired.mean > e))
        .map(|(name, t, c)| {
            format!(
                "the {name} ({:+.1} GPa, {})",
                t.paired.mean,
                signed_percent(t.paired.mean / c.from)
            )
        })
        .collect();
    if !paired.is_empty() {
        let _ = write!(
            out,
            " On the shared seeds alone (paired differences, {} seeds) {} {} beyond twice the standard error of the mean difference.",
            trends.iter().map(|t| t.paired.n).max().unwrap_or(0),
            paired.join(" and "),
            if paired.len() == 1 { "rises" } else { "rise" }
        );
    }
    // The mechanism: does the curve bend, and how many facets are damaged.
    if let Some(shape) = bend_shape(bend) {
        let _ = write!(out, " Mechanism: {shape}");
        if let Some(l) = loss_shape(loss) {
            let _ = write!(out, "; {l}");
        }
        let shares: Vec<f64> = peak_pct
            .per_m0
            .iter()
            .filter(|(_, m)| m.n > 0)
            .map(|(_, m)| m.mean)
            .collect();
        if let (Some(lo), Some(hi)) = (
            shares.iter().copied().reduce(f64::min),
            shares.iter().copied().reduce(f64::max),
        ) {
            let _ = write!(
                out,
                ", with {lo:.2} to {hi:.2} % of the cohesive elements damaged at the peak (the count {})",
                at_peak.verdict().words()
            );
        }
        out.push('.');
        let bends_more = bend.verdict() == Verdict::Falls || loss.verdict() == Verdict::Falls;
        match (at_peak.verdict() == Verdict::Falls, bends_more) {
            (true, true) => out.push_str(" The mechanism shows in the numbers: more facets are damaged at the peak at small m0 and the curve bends more before it."),
            (false, true) => out.push_str(" The curve bends more before the peak at small m0, but the damaged facets at the peak do not resolve the cause here."),
            (true, false) => out.push_str(" More facets are damaged at the peak at small m0, though the curve's bend is not resolved."),
            (false, false) if [bend, loss, at_peak].iter().all(|t| t.verdict() == Verdict::Flat) => {
                out.push_str(" Neither the bend, the stiffness loss nor the damaged facets at the peak change with m0 beyond their scatter.")
            }
            (false, false) => {}
        }
    }
    let none_early =
        half.per_m0.iter().all(|(_, m)| m.n == 0 || m.max == 0.0) && half.per_m0.iter().any(|(_, m)| m.n > 0);
    if none_early && trends[OURS].verdict() == Verdict::Flat {
        out.push_str(
            " No facet is damaged by 50 % of the peak, which is why the slope 10-50 % does not follow.",
        );
    }
    out.push('\n');
    out
}
