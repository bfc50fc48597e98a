//! The Pareto study's outputs: `pareto.csv`, `pareto.json`, the chart of
//! wall time against strength error and `report.md`.

use std::fmt::Write as _;
use std::path::Path;

use super::plan::{Knobs, ParetoStudy};
use super::table::{ParetoRow, STRENGTH_TOLERANCE, pareto_csv, recommend};
use crate::Error;
use crate::study::figures::{Chart, Kind, Series, plot};
use crate::study::groups::GroupStats;
use crate::study::record::Record;
use crate::study::report::{group_table, report_header};
use crate::study::spec::RunSpec;

impl ParetoStudy {
    /// The table, the chart and the report (the data: [`crate::study::Plan::write_outputs`]).
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
        stats: &[GroupStats],
    ) -> Result<(), Error> {
        let rows = self.rows(specs, records);
        crate::output::write_text(dir, "pareto.csv", &pareto_csv(&rows))?;
        let path = dir.join("pareto.json");
        let text =
            serde_json::to_string_pretty(&rows).map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
        crate::output::write_text(dir, "pareto.json", &text)?;
        self.chart(dir, &rows)?;
        let mut out = report_header("Speed against error (direct tension)", specs, records);
        let r = self.reference();
        let _ = writeln!(
            out,
            "Reference: v0 = {} mm/s, no ramp, {} x the critical step, Case {}, {:?} integration, {}; {} seed(s) from {}, shared by all settings. Wall time is setup + loop of one single-threaded run; unless the study ran with `--jobs 1`, runs shared the cores with each other. Ramps last {} of the time to the onset strain.\n",
            r.velocity,
            r.safety,
            r.case,
            r.integration,
            r.precision.name(),
            self.ensemble.realizations,
            self.ensemble.first_seed,
            self.ramp_fraction
        );
        out.push_str("## Settings\n\nErrors are relative to the reference with the same seed, averaged over the seeds (max in brackets for the strength).\n\n");
        out.push_str("| setting | knob | wall time (s) | speed-up | steps | strength error | modulus error | dissipated energy error | curve L2 error | Pareto front |\n|---|---|---|---|---|---|---|---|---|---|\n");
        let pct = |x: Option<f64>| {
            x.map(|v| format!("{:.2} %", 100.0 * v))
                .unwrap_or_else(|| "-".into())
        };
        for row in &rows {
            let _ = writeln!(
                out,
                "| {} | {} | {:.2} | {} | {:.0} | {} ({}) | {} | {} | {} | {} |",
                row.setting.name,
                row.setting.knob,
                row.wall_seconds,
                row.speedup
                    .map(|s| format!("{s:.1}x"))
                    .unwrap_or_else(|| "-".into()),
                row.steps,
                pct(row.strength_error),
                pct(row.strength_error_max),
                pct(row.modulus_error),
                pct(row.dissipated_error),
                pct(row.curve_error),
                if row.front { "yes" } else { "" },
            );
        }
        out.push_str("\n## Recommendation\n\n");
        match recommend(&rows) {
            Some(best) => {
                let _ = writeln!(
                    out,
                    "The fastest setting within {:.0} % of the reference strength (on every seed) is **{}**: {:.2} s against {:.2} s for the reference, a speed-up of {:.1}x, with a strength error of {} (modulus {}, dissipated energy {}, curve {}).\n",
                    100.0 * STRENGTH_TOLERANCE,
                    best.setting.name,
                    best.wall_seconds,
                    rows[0].wall_seconds,
                    best.speedup.unwrap_or(f64::NAN),
                    pct(best.strength_error),
                    pct(best.modulus_error),
                    pct(best.dissipated_error),
                    pct(best.curve_error),
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "No setting other than the reference has results within {:.0} % of the reference strength on every seed.\n",
                    100.0 * STRENGTH_TOLERANCE
                );
            }
        }
        out.push_str("## Per setting\n\n");
        out.push_str(&group_table(stats));
        out.push_str("\n## Knobs\n\n");
        out.push_str(&knobs_notes(&rows));
        out.push_str(
            "\n## Files\n\n- `pareto.csv`, `pareto.json`: the table; `pareto.png/svg`: wall time against strength error (log-log), Pareto front marked.\n- `runs.csv`, `groups.csv`, `results.json`, `runs/<id>/result.json` (with each run's stress-strain curve).\n",
        );
        crate::output::write_text(dir, "report.md", &out)?;
        Ok(())
    }

    fn chart(&self, dir: &Path, rows: &[ParetoRow]) -> Result<(), Error> {
        let positive: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.strength_error)
            .filter(|e| *e > 0.0)
            .collect();
        let floor = positive.iter().copied().fold(STRENGTH_TOLERANCE, f64::min) / 3.0;
        let point = |r: &ParetoRow| Some((r.wall_seconds, r.strength_error?.max(floor)));
        let mut knobs: Vec<&str> = Vec::new();
        for r in rows {
            if !knobs.contains(&r.setting.knob.as_str()) {
                knobs.push(&r.setting.knob);
            }
        }
        let mut series: Vec<Series> = knobs
            .iter()
            .enumerate()
            .map(|(k, knob)| Series {
                label: if *knob == "reference" {
                    format!("reference (error 0, drawn at {floor:.1e})")
                } else {
                    knob.to_string()
                },
                color: k,
                kind: Kind::Markers,
                points: rows
                    .iter()
                    .filter(|r| r.setting.knob == *knob)
                    .filter_map(point)
                    .collect(),
            })
            .collect();
        let mut front: Vec<(f64, f64)> = rows.iter().filter(|r| r.front).filter_map(point).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let walls: Vec<f64> = rows
            .iter()
            .map(|r| r.wall_seconds)
            .filter(|w| w.is_finite() && *w > 0.0)
            .collect();
        let (w0, w1) = walls
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), w| (a.min(*w), b.max(*w)));
        series.push(Series {
            label: "Pareto front".into(),
            color: 7,
            kind: Kind::Line,
            points: front,
        });
        if w1 > 0.0 {
            series.push(Series {
                label: "1 % of the reference strength".into(),
                color: 3,
                kind: Kind::Segments,
                points: vec![(w0, STRENGTH_TOLERANCE), (w1, STRENGTH_TOLERANCE)],
            });
        }
        plot(
            dir,
            "pareto",
            &Chart {
                title: "Speed against error: direct tension",
                x_label: "wall time per run (s, log scale)",
                y_label: "relative strength error (-, log scale)",
                log_x: true,
                log_y: true,
                y_from_zero: false,
                x_range: None,
            },
            &series,
        )
    }
}

/// The notes on the knobs of the table: one per knob the table holds, and
/// for each mass-scaled setting the check of its equivalence with the
/// unscaled setting at v0 x sqrt(f), against that setting's row if the
/// study has one.
fn knobs_notes(rows: &[ParetoRow]) -> String {
    let has = |knob: &str| rows.iter().any(|r| r.setting.knob == knob);
    let mut out = String::new();
    if has("precision") {
        out.push_str("- f32 against f64 (`--precision-v0`): f32 elements, states and forces, f64 nodes and sums (`scene::Precision`).\n");
    }
    if has("adaptive loading") {
        out.push_str("- Adaptive loading (`--fast-v0` at `--adaptive-v0`): fast while nothing is damaged, a slow-down of two wave transits to v0 once damage starts.\n");
    }
    if has("mesh") {
        out.push_str("- The mesh knob changes the flaws too (another mesh, other facets), so its error mixes discretisation and realization.\n");
    }
    for r in rows.iter().filter(|r| r.setting.knob == "mass scaling") {
        let k = &r.setting.knobs;
        let Some(reference) = rows.first().map(|r| r.setting.knobs) else {
            continue;
        };
        let f = k.mass_scaling / reference.mass_scaling;
        let v = k.velocity * f.sqrt();
        let twin = rows.iter().find(|o| {
            let ok = &o.setting.knobs;
            (ok.velocity - v).abs() <= 1e-12 * v.abs()
                && ok.mass_scaling == reference.mass_scaling
                && Knobs {
                    velocity: k.velocity,
                    mass_scaling: k.mass_scaling,
                    ..*ok
                } == *k
        });
        let _ = write!(
            out,
            "- Mass scaling by f = {f} (`{}`) is the unscaled scene at v0 x sqrt(f) = {v} mm/s with the same steps and curve (`tests/tests/solver_loading_knobs.rs`); ",
            r.setting.name
        );
        let pct = |x: Option<f64>| x.map_or_else(|| "-".into(), |v| format!("{:.2} %", 100.0 * v));
        match twin {
            Some(t) => {
                let same = r.steps == t.steps
                    && [
                        (r.strength_error, t.strength_error),
                        (r.curve_error, t.curve_error),
                    ]
                    .iter()
                    .all(|(a, b)| match (a, b) {
                        (Some(a), Some(b)) => (a - b).abs() <= 1e-4,
                        (None, None) => true,
                        _ => false,
                    });
                let _ = writeln!(
                    out,
                    "against `{}`: {:.0} and {:.0} steps, strength errors {} and {}, curve errors {} and {}: {}.",
                    t.setting.name,
                    r.steps,
                    t.steps,
                    pct(r.strength_error),
                    pct(t.strength_error),
                    pct(r.curve_error),
                    pct(t.curve_error),
                    if same {
                        "the same, as the equivalence says"
                    } else {
                        "they differ, against the equivalence"
                    }
                );
            }
            None => out.push_str("this study has no such setting to compare it with.\n"),
        }
    }
    if rows.iter().any(|r| r.setting.knob != "reference") {
        out.push_str(
            "- A setting whose knobs repeat an earlier one's appears once, under the earlier name.\n",
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Integration, Precision, StepRule};
    use crate::study::pareto::plan::Setting;

    fn row(name: &str, knob: &str, knobs: Knobs, steps: f64, strength_error: f64) -> ParetoRow {
        ParetoRow {
            setting: Setting {
                name: name.into(),
                knob: knob.into(),
                knobs,
            },
            runs: 1,
            wall_seconds: 1.0,
            steps,
            speedup: Some(1.0),
            strength_error: Some(strength_error),
            strength_error_max: Some(strength_error),
            modulus_error: Some(0.0),
            dissipated_error: Some(0.0),
            curve_error: Some(0.0059),
            front: false,
        }
    }

    fn mass_rows(twin_steps: f64) -> Vec<ParetoRow> {
        let r = Knobs {
            velocity: 1.0,
            ramp: false,
            rule: StepRule::Critical,
            safety: 0.5,
            case: 1,
            integration: Integration::Nodal,
            fast_velocity: 0.0,
            mass_scaling: 1.0,
            precision: Precision::F64,
        };
        vec![
            row("reference", "reference", r, 4_725_600.0, 0.0),
            row("v0-100", "v0", Knobs { velocity: 100.0, ..r }, twin_steps, 0.0054),
            row(
                "mass-100-at-v0-10",
                "mass scaling",
                Knobs {
                    velocity: 10.0,
                    mass_scaling: 100.0,
                    ..r
                },
                48_100.0,
                0.0054,
            ),
        ]
    }

    #[test]
    fn knobs_notes_check_mass_scaling_works() {
        let same = knobs_notes(&mass_rows(48_100.0));
        assert!(same.contains("against `v0-100`: 48100 and 48100 steps"), "{same}");
        assert!(same.contains("the same, as the equivalence says"), "{same}");
        assert!(!same.contains("f32 against f64"), "{same}");
        let differ = knobs_notes(&mass_rows(47_000.0));
        assert!(
            differ.contains("they differ, against the equivalence"),
            "{differ}"
        );
    }

    #[test]
    fn knobs_notes_without_twin_fails() {
        let mut rows = mass_rows(48_100.0);
        rows.remove(1);
        let text = knobs_notes(&rows);
        assert!(
            text.contains("this study has no such setting to compare it with"),
            "{text}"
        );
    }
}
