//! The insertion study's `report.md`: the header, a table per case with
//! the three series side by side, and what the numbers say.

use std::fmt::Write as _;

use super::findings::findings;
use super::plan::{CONFORMING_END_STRAIN, InsertionStudy, Series};
use super::table::{InsertionMeans, Row, row};
use crate::study::record::Record;
use crate::study::report::{report_header, signed_percent};
use crate::study::spec::RunSpec;
use crate::study::statistics::Moments;

/// `mean ± std` with `digits` decimals (the mean alone for one run, a dash for none).
pub(super) fn pm(m: &Moments, scale: f64, digits: usize) -> String {
    match m.n {
        0 => "–".into(),
        1 => format!("{:.digits$}", m.mean * scale),
        _ => format!("{:.digits$} ± {:.digits$}", m.mean * scale, m.std * scale),
    }
}

/// An insertion cell: `f` of the row's insertion means, a dash without.
fn ins(r: &Row, f: impl Fn(&InsertionMeans) -> String) -> String {
    r.insertion.as_ref().map_or("–".into(), f)
}

/// One case's table: a line per quantity, a column per series.
fn case_table(rows: &[Row], case: u8) -> String {
    let cols: Vec<Option<&Row>> = Series::ALL.iter().map(|s| row(rows, case, *s)).collect();
    let mut out = String::from("| | intrinsic | extrinsic | conforming |\n|---|---|---|---|\n");
    let mut line = |name: &str, f: &dyn Fn(&Row) -> String| {
        let cells: Vec<String> = cols.iter().map(|r| r.map_or("–".into(), f)).collect();
        let _ = writeln!(out, "| {name} | {} |", cells.join(" | "));
    };
    let failing = |r: &Row, text: String| {
        if r.series == Series::Conforming {
            "(no failure)".into()
        } else {
            text
        }
    };
    line("runs", &|r| {
        let g = &r.stats;
        let failed = if g.failed > 0 {
            format!(" ({} failed)", g.failed)
        } else {
            String::new()
        };
        format!("{}/{}{failed}", g.strength.n, g.planned)
    });
    line("strength (MPa)", &|r| failing(r, pm(&r.stats.strength, 1.0, 1)));
    line("strain at peak (1e-3)", &|r| {
        failing(r, pm(&r.stats.strain_at_peak, 1e3, 3))
    });
    line("modulus (GPa)", &|r| pm(&r.stats.modulus_gpa, 1.0, 1));
    line(
        "modulus vs conforming",
        &|r| match (r.series, r.modulus_vs_conforming) {
            (Series::Conforming, _) => "reference".into(),
            (_, Some(x)) => signed_percent(x),
            (_, None) => "–".into(),
        },
    );
    line("fragments", &|r| pm(&r.stats.fragments, 1.0, 1));
    line("dissipated energy (N mm)", &|r| pm(&r.dissipated, 1.0, 4));
    line("largest energy balance error (%)", &|r| {
        pm(&r.balance_error, 100.0, 2)
    });
    line("steps", &|r| pm(&r.stats.steps, 1.0, 0));
    line("wall time (s)", &|r| pm(&r.stats.wall_seconds, 1.0, 2));
    line("ns per tet-step", &|r| pm(&r.stats.ns_per_tet_step, 1.0, 1));
    line("facets inserted / candidates", &|r| {
        ins(r, |i| {
            format!(
                "{:.1} / {:.0} ({:.2} %)",
                i.inserted,
                i.candidates,
                100.0 * i.inserted / i.candidates
            )
        })
    });
    line("steps with insertions", &|r| {
        ins(r, |i| format!("{:.1}", i.events))
    });
    line("first insertion at step", &|r| {
        ins(r, |i| format!("{:.0}", i.first_step))
    });
    line("nodes: start -> end", &|r| {
        ins(r, |i| format!("{:.0} -> {:.0}", i.nodes_at_start, i.nodes))
    });
    out
}

impl InsertionStudy {
    /// The report.
    pub(super) fn report(&self, specs: &[RunSpec], records: &[Option<Record>], rows: &[Row]) -> String {
        let b = &self.ensemble.base;
        let mut out = report_header(
            "Insertion study: intrinsic against extrinsic cohesive elements",
            specs,
            records,
        );
        let conforming_end = b.loading.end_strain.min(CONFORMING_END_STRAIN);
        let _ = writeln!(
            out,
            "Scene: v0 = {} mm/s (ramp {} s, initial velocity {}), m0 = {}, m_a = {}, sigma_0 = {} MPa, A0 = {} mm^2, time step {:?} x {}, {:?} cohesive integration, {:?} softening, {} realization(s) (seeds from {}), end strain {} (conforming runs: {conforming_end}).\n",
            b.loading.velocity,
            b.loading.ramp_time,
            b.loading.initial.describe(),
            b.weibull.modulus,
            b.weibull.area_modulus,
            b.weibull.scale,
            b.weibull.ref_area,
            b.time.rule,
            b.time.safety,
            b.cohesive.integration,
            b.cohesive.softening,
            self.ensemble.realizations,
            self.ensemble.first_seed,
            b.loading.end_strain,
        );
        out.push_str(
            "Series: `intrinsic` has a cohesive element on every facet of the region before the run (the paper's model); \
             `extrinsic` starts conforming and inserts a facet's element in the step its mean-stress traction reaches its \
             strength (docs/theory.md#extrinsic-insertion); `conforming` has no cohesive element at all and gives the \
             reference modulus. A realization's seed is the same in every series, so the three share the mesh and the \
             intrinsic and extrinsic runs share every facet's Eq. (8) strength. Each modulus is the least-squares slope \
             between 10 % and 50 % of the run's own peak stress; a conforming run never fails, so its peak is the stress \
             at its end strain and it has no strength.\n\n",
        );
        for &case in &self.cases {
            let _ = writeln!(out, "## Case {case}\n");
            if Series::ALL.iter().all(|s| row(rows, case, *s).is_none()) {
                out.push_str("No results yet.\n\n");
                continue;
            }
            out.push_str(&case_table(rows, case));
            out.push('\n');
        }
        out.push_str("## What the numbers say\n\n");
        out.push_str(&findings(&self.cases, rows));
        out.push_str(
            "\n## Files\n\n- `insertion.csv`: one row per case and series (the tables above).\n\
             - `fig_strength.png/svg`, `fig_modulus.png/svg`: strength and modulus per case and series; \
             `fig_stress_strain_case<N>.png/svg`: the runs' curves.\n\
             - `runs.csv`, `groups.csv`, `results.json`: the data; `runs/<id>/`: each run's outputs.\n",
        );
        out
    }
}
