//! What the insertion study's numbers say: sentences computed from the
//! rows, each stated with the measured values, none written in advance.

use std::fmt::Write as _;

use super::plan::Series;
use super::table::{Row, row};
use crate::study::report::signed_percent;
use crate::study::statistics::{Change, Moments};

/// "case 1: a, case 2: b".
fn per_case(items: &[(u8, String)]) -> String {
    items
        .iter()
        .map(|(c, s)| format!("case {c}: {s}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// "on every case" or "on the k of n cases with results".
fn coverage(k: usize, n: usize) -> String {
    if k == n {
        if n == 1 {
            "on the case run".into()
        } else {
            "on every case".into()
        }
    } else {
        format!("on the {k} of {n} cases with results")
    }
}

/// The common sign of `xs` in words (`above`/`below`), `None` if mixed or zero.
fn sign_word(xs: &[f64], above: &'static str, below: &'static str) -> Option<&'static str> {
    if xs.iter().all(|x| *x > 0.0) {
        Some(above)
    } else if xs.iter().all(|x| *x < 0.0) {
        Some(below)
    } else {
        None
    }
}

/// The series' modulus against the conforming run's, per case.
fn modulus_against_conforming(cases: &[u8], rows: &[Row], series: Series) -> Vec<(u8, f64)> {
    cases
        .iter()
        .filter_map(|&c| Some((c, row(rows, c, series)?.modulus_vs_conforming?)))
        .collect()
}

fn modulus_sentences(cases: &[u8], rows: &[Row], out: &mut String) {
    let x = modulus_against_conforming(cases, rows, Series::Extrinsic);
    if let Some(&(worst_case, worst)) = x.iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())) {
        let list: Vec<(u8, String)> = x.iter().map(|(c, v)| (*c, signed_percent(*v))).collect();
        let _ = writeln!(
            out,
            "- Modulus, extrinsic against conforming: within {:.2} % {} ({}); the largest difference is on case {worst_case}.",
            100.0 * worst.abs(),
            coverage(x.len(), cases.len()),
            per_case(&list),
        );
    }
    let i = modulus_against_conforming(cases, rows, Series::Intrinsic);
    if !i.is_empty() {
        let list: Vec<(u8, String)> = i.iter().map(|(c, v)| (*c, signed_percent(*v))).collect();
        let vals: Vec<f64> = i.iter().map(|p| p.1).collect();
        let _ = write!(
            out,
            "- Modulus, intrinsic against conforming: {}. ",
            per_case(&list)
        );
        match sign_word(&vals, "stiffer", "softer") {
            Some(w) => {
                let _ = write!(
                    out,
                    "The intrinsic runs are {w} than the conforming runs {}",
                    coverage(i.len(), cases.len())
                );
                if w == "softer" {
                    out.push_str(" (the penalty compliance of the pre-inserted elements, docs/theory.md#intrinsic-compliance-of-pre-inserted-elements)");
                }
                out.push('.');
            }
            None => out.push_str("The sign differs between cases."),
        }
        if i.len() >= 2 {
            let mags: Vec<f64> = vals.iter().map(|v| v.abs()).collect();
            let (first, last) = (i[0].0, i[i.len() - 1].0);
            if mags.windows(2).all(|w| w[1] > w[0]) {
                let _ = write!(out, " The difference grows from case {first} to case {last}.");
            } else if mags.windows(2).all(|w| w[1] < w[0]) {
                let _ = write!(out, " The difference shrinks from case {first} to case {last}.");
            }
        }
        out.push('\n');
    }
    // Both against conforming on the same cases: which is closer.
    let both: Vec<(u8, f64, f64)> = x
        .iter()
        .filter_map(|&(c, vx)| Some((c, vx, i.iter().find(|p| p.0 == c)?.1)))
        .collect();
    if !both.is_empty() {
        let closer = both.iter().filter(|(_, vx, vi)| vx.abs() < vi.abs()).count();
        let _ = writeln!(
            out,
            "- The extrinsic modulus is closer to the conforming one than the intrinsic modulus on {closer} of {} case(s).",
            both.len()
        );
    }
}

/// A measure the series are compared in.
struct Measure {
    /// Its name, capitalised.
    what: &'static str,
    /// The unit of the scaled values.
    unit: &'static str,
    /// Factor to the unit.
    scale: f64,
    /// Decimals.
    digits: usize,
    /// The measure's moments in a row.
    moments: fn(&Row) -> Moments,
}

/// The measures compared between extrinsic and intrinsic runs.
const MEASURES: [Measure; 3] = [
    Measure {
        what: "Strength",
        unit: "MPa",
        scale: 1.0,
        digits: 1,
        moments: |r| r.stats.strength,
    },
    Measure {
        what: "Strain at peak",
        unit: "x 1e-3",
        scale: 1e3,
        digits: 3,
        moments: |r| r.stats.strain_at_peak,
    },
    Measure {
        what: "Dissipated energy",
        unit: "N mm",
        scale: 1.0,
        digits: 4,
        moments: |r| r.dissipated,
    },
];

/// Extrinsic against intrinsic for one measure, per case: the change and its resolution.
fn change_sentence(cases: &[u8], rows: &[Row], m: &Measure, out: &mut String) {
    let (unit, digits) = (m.unit, m.digits);
    let changes: Vec<(u8, Change)> = cases
        .iter()
        .filter_map(|&c| {
            let i = row(rows, c, Series::Intrinsic)?;
            let x = row(rows, c, Series::Extrinsic)?;
            let (mut a, mut b) = ((m.moments)(i), (m.moments)(x));
            for v in [&mut a, &mut b] {
                v.mean *= m.scale;
                v.std *= m.scale;
            }
            (a.n > 0 && b.n > 0).then(|| (c, Change::between(&a, &b)))
        })
        .collect();
    if changes.is_empty() {
        return;
    }
    let list: Vec<(u8, String)> = changes
        .iter()
        .map(|(c, ch)| {
            // The resolution where the scatter is known; the sentence
            // below says once when it is not.
            let resolution = match ch.two_se {
                Some(_) => format!(", {}", ch.resolution(unit)),
                None => String::new(),
            };
            let text = format!(
                "{:.digits$} -> {:.digits$} {unit} ({}{resolution})",
                ch.from,
                ch.to,
                signed_percent(ch.relative()),
            );
            (*c, text)
        })
        .collect();
    let _ = write!(out, "- {}, intrinsic -> extrinsic: {}.", m.what, per_case(&list));
    let rel: Vec<f64> = changes.iter().map(|(_, ch)| ch.relative()).collect();
    let known = changes.iter().filter(|(_, ch)| ch.resolved().is_some()).count();
    let resolved = changes
        .iter()
        .filter(|(_, ch)| ch.resolved() == Some(true))
        .count();
    let scatter = if known == 0 {
        "fewer than two realizations per case: the scatter is unknown".to_string()
    } else {
        format!(
            "beyond twice its standard error on {resolved} of the {known} case(s) with several realizations"
        )
    };
    match sign_word(&rel, "higher", "lower") {
        Some(w) => {
            let _ = write!(
                out,
                " The extrinsic {} is {w} {} ({scatter}).",
                m.what.to_lowercase(),
                coverage(changes.len(), cases.len()),
            );
        }
        None if known == 0 => {
            let _ = write!(out, " ({scatter}.)");
        }
        None => {}
    }
    out.push('\n');
}

fn insertion_and_cost(cases: &[u8], rows: &[Row], out: &mut String) {
    let inserted: Vec<(u8, String)> = cases
        .iter()
        .filter_map(|&c| {
            let x = row(rows, c, Series::Extrinsic)?;
            let i = x.insertion?;
            Some((
                c,
                format!(
                    "{:.1} of {:.0} facets ({:.2} %) in {:.1} steps, the first at step {:.0} of {:.0}",
                    i.inserted,
                    i.candidates,
                    100.0 * i.inserted / i.candidates,
                    i.events,
                    i.first_step,
                    x.stats.steps.mean
                ),
            ))
        })
        .collect();
    if !inserted.is_empty() {
        let _ = writeln!(
            out,
            "- Extrinsic insertion, mean per run: {}.",
            per_case(&inserted)
        );
    }
    let fragments: Vec<(u8, String)> = cases
        .iter()
        .filter_map(|&c| {
            let i = row(rows, c, Series::Intrinsic)?;
            let x = row(rows, c, Series::Extrinsic)?;
            Some((
                c,
                format!(
                    "{:.1} intrinsic, {:.1} extrinsic",
                    i.stats.fragments.mean, x.stats.fragments.mean
                ),
            ))
        })
        .collect();
    if !fragments.is_empty() {
        let _ = writeln!(out, "- Fragments (mean): {}.", per_case(&fragments));
    }
    let cost: Vec<(u8, f64, f64, f64)> = cases
        .iter()
        .filter_map(|&c| {
            let i = row(rows, c, Series::Intrinsic)?;
            let x = row(rows, c, Series::Extrinsic)?;
            let ratio = |f: &dyn Fn(&Row) -> f64| f(x) / f(i);
            Some((
                c,
                ratio(&|r| r.stats.wall_seconds.mean),
                ratio(&|r| r.stats.steps.mean),
                ratio(&|r| r.stats.ns_per_tet_step.mean),
            ))
        })
        .filter(|(_, w, s, n)| w.is_finite() && s.is_finite() && n.is_finite())
        .collect();
    if !cost.is_empty() {
        let list: Vec<(u8, String)> = cost
            .iter()
            .map(|(c, w, s, n)| {
                (
                    *c,
                    format!("{w:.2} x the wall time, {s:.2} x the steps, {n:.2} x the ns per tet-step"),
                )
            })
            .collect();
        let _ = write!(out, "- Cost, extrinsic against intrinsic: {}.", per_case(&list));
        let w: Vec<f64> = cost.iter().map(|p| p.1 - 1.0).collect();
        if let Some(word) = sign_word(&w, "slower", "faster") {
            let _ = write!(
                out,
                " The extrinsic runs are {word} {}.",
                coverage(cost.len(), cases.len())
            );
        }
        out.push_str(" (Wall times depend on the machine and on the runs sharing it.)\n");
    }
}

/// The report's findings, one item per comparison with data.
pub(super) fn findings(cases: &[u8], rows: &[Row]) -> String {
    let mut out = String::new();
    modulus_sentences(cases, rows, &mut out);
    for m in &MEASURES {
        change_sentence(cases, rows, m, &mut out);
    }
    insertion_and_cost(cases, rows, &mut out);
    if out.is_empty() {
        out.push_str("No case has results of two series to compare yet.\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::groups::GroupStats;

    fn row_of(case: u8, series: Series, strength: f64, modulus: f64, vs: Option<f64>) -> Row {
        let one = |x: f64| Moments::of(&[x]);
        Row {
            case,
            series,
            stats: GroupStats {
                series: series.name().into(),
                group: format!("case {case}"),
                planned: 1,
                failed: 0,
                strength: one(strength),
                modulus_gpa: one(modulus),
                strain_at_peak: one(1.3e-3),
                fragments: one(2.0),
                near_z_share: Moments::of(&[]),
                wall_seconds: one(1.0),
                steps: one(1000.0),
                ns_per_tet_step: one(50.0),
                mean_facet_area: one(0.04),
            },
            modulus_vs_conforming: vs,
            insertion: None,
            dissipated: one(0.06),
            balance_error: one(1e-3),
        }
    }

    #[test]
    fn sentences_follow_the_numbers_works() {
        let rows = vec![
            row_of(1, Series::Intrinsic, 430.0, 300.0, Some(-0.05)),
            row_of(1, Series::Extrinsic, 420.0, 316.0, Some(-0.001)),
            row_of(1, Series::Conforming, 600.0, 316.3, None),
            row_of(2, Series::Intrinsic, 410.0, 290.0, Some(-0.08)),
            row_of(2, Series::Extrinsic, 415.0, 316.0, Some(0.002)),
            row_of(2, Series::Conforming, 600.0, 315.4, None),
        ];
        let text = findings(&[1, 2], &rows);
        assert!(text.contains("within 0.20 % on every case"), "{text}");
        assert!(
            text.contains("softer than the conforming runs on every case"),
            "{text}"
        );
        assert!(text.contains("grows from case 1 to case 2"), "{text}");
        assert!(
            text.contains("closer to the conforming one than the intrinsic modulus on 2 of 2"),
            "{text}"
        );
        // Strength: one case lower, one higher: no common verdict.
        assert!(text.contains("case 1: 430.0 -> 420.0 MPa (-2.3 %"), "{text}");
        assert!(!text.contains("The extrinsic strength is"), "{text}");
        // A missing case is not claimed.
        let text = findings(&[1, 2, 3], &rows);
        assert!(text.contains("on the 2 of 3 cases with results"), "{text}");
        assert_eq!(
            findings(&[1], &[]),
            "No case has results of two series to compare yet.\n"
        );
    }
}
