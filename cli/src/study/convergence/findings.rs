//! What the convergence study's numbers say: per series the change and
//! spread of the mean strength and modulus across meshes against the
//! issue's targets, the cracks, the flaw model's same-seed realization
//! and the paper's claim beside ours. Every sentence is computed from
//! the rows; none is written in advance.

use std::fmt::Write as _;

use super::plan::{ConvergenceStudy, Mesh, Model, Pair, Planned};
use super::table::{Row, row};
use crate::study::mesh::PAPER_SPREAD;
use crate::study::record::{Measures, Record};
use crate::study::report::signed_percent;
use crate::study::statistics::{Change, Moments};

/// Issue 16's target for the mean strength across meshes: within 3 %.
pub const STRENGTH_TARGET: f64 = 0.03;
/// Issue 16's target for the mean modulus across meshes: within 1 %.
pub const MODULUS_TARGET: f64 = 0.01;

/// (max - min) / mean of `xs` (NaN when empty).
pub fn spread(xs: &[f64]) -> f64 {
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (hi - lo) / (xs.iter().sum::<f64>() / xs.len() as f64)
}

fn within(x: f64, target: f64) -> &'static str {
    if x <= target { "within" } else { "outside" }
}

/// A measure the series converge in.
struct Measure {
    what: &'static str,
    unit: &'static str,
    digits: usize,
    target: f64,
    moments: fn(&Row) -> &Moments,
}

const STRENGTH: Measure = Measure {
    what: "strength",
    unit: "MPa",
    digits: 1,
    target: STRENGTH_TARGET,
    moments: |r| &r.strength,
};

const MODULUS: Measure = Measure {
    what: "modulus",
    unit: "GPa",
    digits: 1,
    target: MODULUS_TARGET,
    moments: |r| &r.modulus_gpa,
};

/// The meshes `series` is planned on at the study's velocity, and its rows with results there.
fn series_rows<'a>(study: &ConvergenceStudy, rows: &'a [Row], series: Pair) -> (Vec<Mesh>, Vec<&'a Row>) {
    let planned: Vec<Mesh> = study
        .meshes()
        .into_iter()
        .filter(|m| rows.iter().any(|r| r.mesh == *m && r.series == series))
        .collect();
    let done = planned.iter().filter_map(|m| row(rows, *m, series)).collect();
    (planned, done)
}

/// One measure of one series across its meshes: the change from the
/// coarsest to the finest, the spread, and whether it is within target.
fn measure_clause(done: &[&Row], m: &Measure) -> Option<(String, bool)> {
    let with: Vec<&Row> = done.iter().copied().filter(|r| (m.moments)(r).n > 0).collect();
    let (first, last) = (with.first()?, with.last()?);
    if with.len() < 2 {
        return None;
    }
    let c = Change::between((m.moments)(first), (m.moments)(last));
    let means: Vec<f64> = with.iter().map(|r| (m.moments)(r).mean).collect();
    let s = spread(&means);
    let d = m.digits;
    Some((
        format!(
            "mean {} {:.d$} {u} ({}) -> {:.d$} {u} ({}), {} ({}); spread (max - min)/mean over the {} meshes {:.2} %, {} the {:.0} % target",
            m.what,
            c.from,
            first.mesh,
            c.to,
            last.mesh,
            signed_percent(c.relative()),
            c.resolution(m.unit),
            with.len(),
            100.0 * s,
            within(s, m.target),
            100.0 * m.target,
            u = m.unit,
        ),
        s <= m.target,
    ))
}

/// Per series: strength and modulus from the coarsest to the finest mesh
/// against the targets; then the series within both.
pub(super) fn convergence(study: &ConvergenceStudy, rows: &[Row]) -> String {
    let mut out = String::new();
    let mut both = Vec::new();
    for series in study.series() {
        let (planned, done) = series_rows(study, rows, series);
        if planned.is_empty() {
            continue;
        }
        let missing: Vec<String> = planned
            .iter()
            .filter(|m| !done.iter().any(|r| r.mesh == **m))
            .map(|m| m.group())
            .collect();
        let gaps = if missing.is_empty() {
            String::new()
        } else {
            format!(" (no results yet on {})", missing.join(", "))
        };
        let clauses: Vec<(String, bool)> = [&STRENGTH, &MODULUS]
            .into_iter()
            .filter_map(|m| measure_clause(&done, m))
            .collect();
        if clauses.is_empty() {
            let _ = writeln!(
                out,
                "- {series}{gaps}: results on {} of its {} meshes; no spread yet.",
                done.len(),
                planned.len()
            );
            continue;
        }
        let texts: Vec<&str> = clauses.iter().map(|c| c.0.as_str()).collect();
        let _ = write!(out, "- {series}{gaps}: {}.", texts.join("; "));
        if clauses.len() == 2 && clauses.iter().all(|c| c.1) {
            both.push(series.name());
            out.push_str(" Both targets met");
            if !missing.is_empty() {
                out.push_str(" on the meshes with results");
            }
            out.push('.');
        }
        out.push('\n');
    }
    if both.is_empty() {
        out.push_str(
            "- No series is within both targets (strength 3 %, modulus 1 %) on the meshes it ran on.\n",
        );
    } else {
        let _ = writeln!(
            out,
            "- Within both targets (strength 3 %, modulus 1 %): {}.",
            both.join(", ")
        );
    }
    out
}

/// Per series: the crack measures and the energy per crack area from the
/// coarsest to the finest mesh, against G1c (`toughness`, N/mm).
pub(super) fn cracks(study: &ConvergenceStudy, rows: &[Row], toughness: f64) -> String {
    let mut out = String::new();
    for series in study.series() {
        let (_, done) = series_rows(study, rows, series);
        let ends = |f: fn(&Row) -> &Moments| {
            let with: Vec<&&Row> = done.iter().filter(|r| f(r).n > 0).collect();
            Some((f(with.first()?).mean, f(with.last()?).mean, with.len()))
        };
        let (Some(p), Some(z), Some(e)) = (
            ends(|r| &r.projected_area_ratio),
            ends(|r| &r.std_z),
            ends(|r| &r.energy_per_area),
        ) else {
            continue;
        };
        if done.len() < 2 {
            continue;
        }
        let (first, last) = (done[0].mesh, done[done.len() - 1].mesh);
        let _ = writeln!(
            out,
            "- {series}, {first} -> {last}: projected crack area over the section {:.2} -> {:.2}, std_z {:.3} -> {:.3} mm, dissipated energy per projected crack area {:.4} -> {:.4} N/mm ({:.2} -> {:.2} x G1c = {toughness} N/mm).",
            p.0,
            p.1,
            z.0,
            z.1,
            e.0,
            e.1,
            e.0 / toughness,
            e.1 / toughness,
        );
    }
    out
}

/// The flaw model's first seed on every mesh: a table of strength and
/// modulus per mesh and series, and each series' spread; the paper's
/// series with the same seed for contrast. `runs` and `records` are in the plan's order.
pub(super) fn same_seed(study: &ConvergenceStudy, runs: &[Planned], records: &[Option<Record>]) -> String {
    let seed = study.ensemble.first_seed;
    let measures = |mesh: Mesh, series: Pair| -> Option<&Measures> {
        runs.iter()
            .zip(records)
            .find(|(r, _)| r.rate.is_none() && r.seed == seed && r.mesh == mesh && r.pair == series)
            .and_then(|(_, rec)| rec.as_ref()?.measures.as_ref())
    };
    let flaws: Vec<Pair> = study
        .series()
        .into_iter()
        .filter(|p| p.model == Model::Flaws)
        .collect();
    if flaws.is_empty() {
        return "No flaw-model series in this study.\n".into();
    }
    let meshes: Vec<Mesh> = study
        .meshes()
        .into_iter()
        .filter(|m| flaws.iter().any(|p| measures(*m, *p).is_some()))
        .collect();
    if meshes.is_empty() {
        return format!("No flaw-model run with seed {seed} has a result yet.\n");
    }
    let mut out = format!("Seed {seed}: the same flaws in the same specimen on every mesh.\n\n| mesh |");
    for p in &flaws {
        let _ = write!(out, " {p} strength (MPa) | {p} modulus (GPa) |");
    }
    out.push_str("\n|---|");
    out.push_str(&"---|---|".repeat(flaws.len()));
    out.push('\n');
    for &mesh in &meshes {
        let _ = write!(out, "| {mesh} |");
        for &p in &flaws {
            match measures(mesh, p) {
                Some(m) => {
                    let e = m.modulus.map_or("–".into(), |e| format!("{:.1}", e / 1e3));
                    let _ = write!(out, " {:.1} | {e} |", m.strength);
                }
                None => out.push_str(" – | – |"),
            }
        }
        out.push('\n');
    }
    out.push('\n');
    let spreads = |series: Pair| {
        let ms: Vec<&Measures> = study
            .meshes()
            .into_iter()
            .filter_map(|m| measures(m, series))
            .collect();
        let s: Vec<f64> = ms.iter().map(|m| m.strength).collect();
        let e: Vec<f64> = ms.iter().filter_map(|m| m.modulus).collect();
        (ms.len(), spread(&s), (e.len() >= 2).then(|| spread(&e)))
    };
    for &p in &flaws {
        let (n, s, e) = spreads(p);
        if n < 2 {
            let _ = writeln!(out, "- {p}, seed {seed}: results on {n} mesh(es); no spread yet.");
            continue;
        }
        let modulus = e.map_or(String::new(), |e| {
            format!(
                ", modulus {:.2} % ({} the 1 % target)",
                100.0 * e,
                within(e, MODULUS_TARGET)
            )
        });
        let _ = writeln!(
            out,
            "- {p}, seed {seed} over {n} meshes: spread (max - min)/mean of the strength {:.2} % ({} the 3 % target){modulus}.",
            100.0 * s,
            within(s, STRENGTH_TARGET),
        );
    }
    if study.series().contains(&Pair::PAPER) {
        let (n, s, _) = spreads(Pair::PAPER);
        if n >= 2 {
            let _ = writeln!(
                out,
                "- For contrast, {} with seed {seed} (Eq. 8 draws new facet strengths on every mesh) over {n} meshes: strength spread {:.2} %.",
                Pair::PAPER,
                100.0 * s
            );
        }
    }
    out
}

/// The paper's claim of mesh independence beside the spreads measured here.
pub(super) fn paper_claim(study: &ConvergenceStudy, rows: &[Row]) -> String {
    let mut out = format!(
        "- The paper (Section 3.1, Figure 3b) calls its model mesh-independent: the strengths of its four Table 2 meshes lie within {:.0} %.\n",
        100.0 * PAPER_SPREAD
    );
    let spread_of = |series: Pair, cases_only: bool| {
        let means: Vec<(Mesh, f64)> = rows
            .iter()
            .filter(|r| r.series == series && r.runs() > 0)
            .filter(|r| !cases_only || matches!(r.mesh, Mesh::Case(_)))
            .map(|r| (r.mesh, r.strength.mean))
            .collect();
        let v: Vec<f64> = means.iter().map(|m| m.1).collect();
        (means.len() >= 2).then(|| (spread(&v), means.len()))
    };
    match spread_of(Pair::PAPER, true) {
        Some((s, n)) => {
            let _ = writeln!(
                out,
                "- Ours, {} on the {n} Table 2 case(s) with results: strength spread (max - min)/mean {:.1} %, {} the paper's {:.0} %.",
                Pair::PAPER,
                100.0 * s,
                within(s, PAPER_SPREAD),
                100.0 * PAPER_SPREAD
            );
        }
        None => {
            let _ = writeln!(
                out,
                "- Ours: {} has results on fewer than two Table 2 cases; no spread yet.",
                Pair::PAPER
            );
        }
    }
    let mut seen = Vec::new();
    for series in [Pair::PAPER, study.best] {
        if seen.contains(&series) {
            continue;
        }
        seen.push(series);
        let fine = rows
            .iter()
            .any(|r| r.series == series && r.runs() > 0 && matches!(r.mesh, Mesh::Fine(_)));
        if let (true, Some((s, n))) = (fine, spread_of(series, false)) {
            let _ = writeln!(
                out,
                "- {series} on all {n} meshes with results, the fine ones included: strength spread {:.1} %, {} the paper's {:.0} % and {} the issue's 3 %.",
                100.0 * s,
                within(s, PAPER_SPREAD),
                100.0 * PAPER_SPREAD,
                within(s, STRENGTH_TARGET),
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use crate::study::convergence::plan::Law;
    use crate::study::spec::Ensemble;

    const BEST: Pair = Pair {
        model: Model::Flaws,
        law: Law::Extrinsic,
    };

    fn study() -> ConvergenceStudy {
        ConvergenceStudy {
            ensemble: Ensemble {
                base: Scene::default(),
                realizations: 2,
                first_seed: 1,
            },
            cases: vec![1, 2],
            fine_h: vec![0.05],
            fine_realizations: 2,
            models: vec![Model::Paper, Model::Flaws],
            laws: vec![Law::Intrinsic, Law::Extrinsic],
            best: BEST,
            rate_cases: vec![],
            rate_velocity: 1.0,
        }
    }

    fn row(mesh: Mesh, series: Pair, strength: &[f64], modulus: &[f64]) -> Row {
        let none = Moments::of(&[]);
        Row {
            mesh,
            series,
            planned: 2,
            failed: 0,
            h: Moments::of(&[0.1]),
            tets: none,
            strength: Moments::of(strength),
            strain_at_peak: none,
            modulus_gpa: Moments::of(modulus),
            fragments: none,
            projected_area_ratio: Moments::of(&[1.1]),
            std_z: Moments::of(&[0.05]),
            energy_per_area: Moments::of(&[0.08]),
            loop_seconds: none,
        }
    }

    fn rows() -> Vec<Row> {
        vec![
            row(Mesh::Case(1), Pair::PAPER, &[410.0, 418.0], &[320.0, 320.2]),
            row(Mesh::Case(1), BEST, &[400.0, 402.0], &[316.0, 316.2]),
            row(Mesh::Case(2), Pair::PAPER, &[358.0, 362.0], &[306.0, 306.2]),
            row(Mesh::Case(2), BEST, &[401.0, 405.0], &[316.1, 316.3]),
            row(Mesh::Fine(0.05), Pair::PAPER, &[], &[]),
            row(Mesh::Fine(0.05), BEST, &[402.0, 404.0], &[316.0, 316.4]),
        ]
    }

    #[test]
    fn spread_works() {
        assert!((spread(&[99.0, 101.0]) - 0.02).abs() < 1e-12);
        assert!(spread(&[]).is_nan());
    }

    #[test]
    fn convergence_sentences_follow_the_numbers_works() {
        let text = convergence(&study(), &rows());
        assert!(
            text.contains(
                "- flaws-extrinsic: mean strength 401.0 MPa (case 1) -> 403.0 MPa (h 0.05), +0.50 %"
            ),
            "{text}"
        );
        assert!(text.contains("within the 3 % target; mean modulus"), "{text}");
        assert!(
            text.contains("within the 1 % target. Both targets met."),
            "{text}"
        );
        // The paper's series: 414 -> 360 MPa on the two cases with results.
        assert!(
            text.contains("- paper-intrinsic (no results yet on h 0.05): mean strength 414.0 MPa (case 1) -> 360.0 MPa (case 2), -13.0 % (beyond twice"),
            "{text}"
        );
        assert!(text.contains("13.95 %, outside the 3 % target"), "{text}");
        assert!(text.contains("Within both targets (strength 3 %, modulus 1 %): flaws-extrinsic."));
        // Series planned but without two meshes: said so, no spread.
        let mut only = rows();
        only.retain(|r| r.mesh == Mesh::Case(1));
        let text = convergence(&study(), &only);
        assert!(
            text.contains("results on 1 of its 1 meshes; no spread yet"),
            "{text}"
        );
        assert!(text.contains("No series is within both targets"), "{text}");
    }

    #[test]
    fn paper_claim_and_cracks_works() {
        let text = paper_claim(&study(), &rows());
        assert!(text.contains("within 7 %"), "{text}");
        assert!(
            text.contains("paper-intrinsic on the 2 Table 2 case(s) with results: strength spread (max - min)/mean 14.0 %, outside the paper's 7 %"),
            "{text}"
        );
        assert!(
            text.contains("flaws-extrinsic on all 3 meshes with results, the fine ones included: strength spread 0.5 %, within the paper's 7 % and within the issue's 3 %"),
            "{text}"
        );
        let c = cracks(&study(), &rows(), 0.04);
        assert!(
            c.contains(
                "- flaws-extrinsic, case 1 -> h 0.05: projected crack area over the section 1.10 -> 1.10"
            ),
            "{c}"
        );
        assert!(c.contains("(2.00 -> 2.00 x G1c = 0.04 N/mm)"), "{c}");
    }

    #[test]
    fn same_seed_table_works() {
        let st = study();
        let runs = st.runs();
        let records: Vec<Option<Record>> = runs
            .iter()
            .map(|r| {
                let wanted = r.pair == BEST && r.seed == 1 && r.mesh != Mesh::Case(2);
                wanted.then(|| {
                    let mut m = Measures::of(&crate::run::summary_example());
                    m.strength = if r.mesh == Mesh::Case(1) { 400.0 } else { 408.0 };
                    m.modulus = Some(316e3);
                    Record {
                        id: r.id(),
                        group: r.group(),
                        series: r.pair.name(),
                        seed: r.seed,
                        measures: Some(m),
                        error: None,
                        curve: Vec::new(),
                        scene_key: None,
                    }
                })
            })
            .collect();
        let text = same_seed(&st, &runs, &records);
        assert!(text.contains("| case 1 | – | – | 400.0 | 316.0 |"), "{text}");
        assert!(!text.contains("| case 2 |"), "{text}");
        assert!(text.contains("| h 0.05 | – | – | 408.0 | 316.0 |"), "{text}");
        assert!(
            text.contains("- flaws-intrinsic, seed 1: results on 0 mesh(es); no spread yet."),
            "{text}"
        );
        assert!(
            text.contains("- flaws-extrinsic, seed 1 over 2 meshes: spread (max - min)/mean of the strength 1.98 % (within the 3 % target), modulus 0.00 % (within the 1 % target)."),
            "{text}"
        );
        let none: Vec<Option<Record>> = vec![None; runs.len()];
        assert_eq!(
            same_seed(&st, &runs, &none),
            "No flaw-model run with seed 1 has a result yet.\n"
        );
    }
}
