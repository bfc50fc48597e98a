//! The rate study's `report.md`: the setting, the table, and sentences
//! computed from it (the rate effect on strength, the Kimberley fit, the
//! fragment sizes against the laws, the regime of each rate).

use std::fmt::Write as _;

use super::RateStudy;
use super::figures::{DIF_FLOOR, kimberley_rate};
use super::table::{MESH_LIMIT, RateRow, elements_per_fragment};
use crate::fragmentation::{Brittle, kimberley};
use crate::study::convergence::standard_error;
use crate::study::record::Record;
use crate::study::report::report_header;
use crate::study::spec::RunSpec;

/// What sets a rate's fragment size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Fewer than 1.5 major fragments on average: the runs stopped (the
    /// post-peak drop or the end strain) before the pieces separated, so
    /// their fragments say nothing of the rate.
    Unbroken,
    /// At most one crack: 2.5 major fragments or fewer on average
    /// ([`crate::study::rate::MAJOR_SHARE`]); the specimen breaks where its
    /// weakest flaw is, not at a spacing the rate sets.
    Specimen,
    /// Several cracks, but every run's mean fragment is smaller than
    /// [`MESH_LIMIT`] elements.
    Mesh,
    /// Several cracks, and the mesh resolves the fragments.
    Resolved,
}

/// Mean major fragments per run below which a rate's runs are unbroken.
pub const UNBROKEN: f64 = 1.5;

/// Mean major fragments per run at or below which a rate counts as one crack.
pub const ONE_CRACK: f64 = 2.5;

impl Regime {
    /// The regime of a row.
    pub fn of(row: &RateRow) -> Regime {
        if row.major.n > 0 && row.major.mean < UNBROKEN {
            Regime::Unbroken
        } else if row.major.n > 0 && row.major.mean <= ONE_CRACK {
            Regime::Specimen
        } else if row.size.n > 0 && row.mesh_limited == row.size.n {
            Regime::Mesh
        } else {
            Regime::Resolved
        }
    }

    fn name(self) -> &'static str {
        match self {
            Regime::Unbroken => "unbroken at the stop",
            Regime::Specimen => "specimen-limited",
            Regime::Mesh => "mesh-limited",
            Regime::Resolved => "resolved",
        }
    }
}

fn pm(mean: f64, se: Option<f64>, digits: usize) -> String {
    match se {
        Some(e) => format!("{mean:.digits$} ± {e:.digits$}"),
        None => format!("{mean:.digits$}"),
    }
}

/// The report.
pub fn report(
    study: &RateStudy,
    specs: &[RunSpec],
    records: &[Option<Record>],
    (rows, cube): (&[RateRow], &[RateRow]),
) -> String {
    let base = &study.ensemble.base;
    let m = Brittle::of(base);
    let lz = base.specimen.lz;
    let mut out = report_header("Dynamic tension across strain rates (issue 17)", specs, records);
    let wall: f64 = rows.iter().chain(cube).map(|r| r.wall).sum();
    let _ = writeln!(
        out,
        "Setting: Table 2 Case {} mesh, series `{}`, {} realization(s) per rate from seed {}, rates {:?} /s \
         (v0 = rate x Lz, Lz = {lz} mm). Every run starts from the linear velocity field of its rate with both \
         ends driven at ±v0/2 (docs/theory.md#high-rate-loading) and stops after the post-peak drop (the specimen in two pieces) or at strain {}: the fragments \
         are those of that moment (docs/theory.md#fragmentation-and-rate-laws says why not later). \
         The runs took {wall:.1} s of wall time in all (setup and loop, summed over runs; `--jobs` runs them in \
         parallel).\n",
        study.case,
        study.pair.name(),
        study.ensemble.realizations,
        study.ensemble.first_seed,
        study.sorted_rates(),
        base.loading.end_strain,
    );
    let _ = writeln!(
        out,
        "Material (Table 1): bar speed c = sqrt(E/rho) = {:.4e} mm/s, K_IC = sqrt(E' Gc) = {:.2} MPa sqrt(mm), \
         L0 = E Gc / sigma_c^2 = {:.4} mm, eps0 = c sigma_c^3 / (E^2 Gc) = {:.4e} /s (docs/theory.md#fragmentation-and-rate-laws).\n",
        m.bar_speed(),
        m.fracture_toughness(),
        m.cohesive_length(),
        m.characteristic_rate()
    );
    out.push_str("## The bar\n\n");
    table(&mut out, rows);
    out.push('\n');
    findings(&mut out, rows, lz);
    if let (Some(c), false) = (&study.cube, cube.is_empty()) {
        let _ = writeln!(
            out,
            "\n## The cube under uniform expansion\n\nFrom {} /s the study also runs a {} mm cube meshed at h = {} mm \
             (`loading.ends = \"expansion\"`, same strain rate, v0 = rate x side), where the bar's elements are \
             too coarse for the laws' fragment sizes. Its peak stress is the top face's under hydrostatic \
             strain, not a uniaxial strength, so it has no DIF.\n",
            c.from, c.size, c.h
        );
        table(&mut out, cube);
        out.push('\n');
        regimes(&mut out, cube, c.size);
    }
    out.push_str(
        "\nFigures: `fig_strength_rate`, `fig_dif_rate`, `fig_fragment_size_rate`, `fig_size_distribution` \
         (PNG and SVG); data: `rate.csv`, `runs.csv`, each run's `fragments.csv` in `runs/<id>/`.\n",
    );
    out
}

/// The table of one specimen's rates.
fn table(out: &mut String, rows: &[RateRow]) {
    out.push_str(
        "| rate (1/s) | v0 (mm/s) | runs | peak stress (MPa) ± s.e. | DIF | strain at peak (1e-3) | dissipated (N mm) | \
         fragments | major fragments | mean size (mm) ± s.e. | elements across | runs < 3 elements | Grady (mm) | Glenn-Chudnovsky (mm) | \
         Zhou et al. (mm) | regime | wall (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            *out,
            "| {} | {} | {} | {} | {} | {:.3} | {:.4e} | {:.1} | {:.1} | {} | {} | {} | {:.3e} | {:.3e} | {:.3e} | {} | {:.1} |",
            r.rate,
            r.v0,
            r.strength.n,
            pm(r.strength.mean, standard_error(&r.strength), 1),
            r.dif.map_or("-".into(), |d| format!("{d:.3}")),
            r.strain_at_peak.mean * 1e3,
            r.dissipated.mean,
            r.fragments.mean,
            r.major.mean,
            if r.size.n > 0 {
                pm(r.size.mean, standard_error(&r.size), 4)
            } else {
                "-".into()
            },
            if r.size.n > 0 {
                format!("{:.1}", elements_per_fragment(r.size.mean, r.element))
            } else {
                "-".into()
            },
            r.mesh_limited,
            r.grady,
            r.glenn_chudnovsky,
            r.zhou,
            Regime::of(r).name(),
            r.wall
        );
    }
}

fn findings(out: &mut String, rows: &[RateRow], lz: f64) {
    let (Some(lo), Some(hi)) = (rows.first(), rows.last()) else {
        return;
    };
    out.push_str("## Findings\n\n");
    let _ = writeln!(
        out,
        "- Strength: {:.1} MPa at {} /s, {:.1} MPa at {} /s (DIF {}).{}",
        lo.strength.mean,
        lo.rate,
        hi.strength.mean,
        hi.rate,
        hi.dif.map_or("-".into(), |d| format!("{d:.3}")),
        match rows.iter().find(|r| r.dif.is_some_and(|d| d > 1.0 + DIF_FLOOR)) {
            Some(r) => format!(
                " The first rate whose mean exceeds the lowest rate's by more than {:.0} % is {} /s.",
                100.0 * DIF_FLOOR,
                r.rate
            ),
            None => format!(
                " No rate raises the mean by more than {:.0} %.",
                100.0 * DIF_FLOOR
            ),
        }
    );
    if let Some(rate0) = kimberley_rate(rows) {
        let worst = rows
            .iter()
            .filter_map(|r| Some((r.rate, r.dif? - kimberley(r.rate, rate0))))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        let _ = writeln!(
            out,
            "- Kimberley et al. (2013), sigma / sigma_0 = 1 + (rate / rate_0)^(2/3), fitted to the DIFs above {:.2}: \
             rate_0 = {rate0:.3e} /s{}.",
            1.0 + DIF_FLOOR,
            worst.map_or(String::new(), |(r, d)| format!(
                "; its largest miss is {d:+.3} in DIF, at {r} /s"
            ))
        );
    }
    regimes(out, rows, lz);
}

/// The regime lines and the mesh-limited count of one specimen's rates
/// (`lz`: its height).
fn regimes(out: &mut String, rows: &[RateRow], lz: f64) {
    for regime in [Regime::Unbroken, Regime::Specimen, Regime::Mesh, Regime::Resolved] {
        let these: Vec<&RateRow> = rows.iter().filter(|r| Regime::of(r) == regime).collect();
        if these.is_empty() {
            continue;
        }
        let rates: Vec<String> = these.iter().map(|r| r.rate.to_string()).collect();
        let line = match regime {
            Regime::Unbroken => format!(
                "- Unbroken at the stop at {} /s ({} major fragments on average): the runs stopped at their \
                 post-peak drop or end strain before the pieces separated, so their fragments say nothing of \
                 the rate; they would need the post-peak phase that creates energy today \
                 (docs/theory.md#fragmentation-and-rate-laws).",
                rates.join(", "),
                these
                    .iter()
                    .map(|r| format!("{:.1}", r.major.mean))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Regime::Specimen => format!(
                "- One crack at {} /s ({} major fragments on average): the weakest flaw, not the rate, places it (the \
                 flaw-governed regime of Levy & Molinari 2010); Grady's size there, {}, {} the specimen's height \
                 Lz = {lz} mm.",
                rates.join(", "),
                these
                    .iter()
                    .map(|r| format!("{:.1}", r.major.mean))
                    .collect::<Vec<_>>()
                    .join(", "),
                these
                    .iter()
                    .map(|r| format!("{:.3} mm", r.grady))
                    .collect::<Vec<_>>()
                    .join(", "),
                if these.iter().all(|r| r.grady > lz) {
                    "exceeds"
                } else {
                    "does not always exceed"
                }
            ),
            Regime::Mesh => format!(
                "- Mesh-limited at {} /s: several cracks, and every run's mean fragment is under {MESH_LIMIT} elements ({:.3} mm), so \
                 the mesh, not the physics, sets the size; the laws there: Grady {}, Zhou et al. {}.",
                rates.join(", "),
                MESH_LIMIT * these[0].element,
                these
                    .iter()
                    .map(|r| format!("{:.3e}", r.grady))
                    .collect::<Vec<_>>()
                    .join(", "),
                these
                    .iter()
                    .map(|r| format!("{:.3e}", r.zhou))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Regime::Resolved => format!(
                "- Resolved at {} /s: mean size over Grady's {}, over Glenn & Chudnovsky's {}, over Zhou et al.'s {}.",
                rates.join(", "),
                ratios(&these, |r| r.grady),
                ratios(&these, |r| r.glenn_chudnovsky),
                ratios(&these, |r| r.zhou)
            ),
        };
        let _ = writeln!(out, "{line}");
    }
    let flagged: usize = rows.iter().map(|r| r.mesh_limited).sum();
    let _ = writeln!(
        out,
        "- Runs flagged mesh-limited (mean fragment under {MESH_LIMIT} elements): {flagged} of {}.",
        rows.iter().map(|r| r.size.n).sum::<usize>()
    );
}

fn ratios(rows: &[&RateRow], law: fn(&RateRow) -> f64) -> String {
    rows.iter()
        .filter(|r| r.size.n > 0)
        .map(|r| format!("{:.2}", r.size.mean / law(r)))
        .collect::<Vec<_>>()
        .join(", ")
}
