//! The Pareto table: per setting its wall time, speed-up and errors, its
//! place on the Pareto front of (wall time, strength error), the
//! recommended setting and `pareto.csv`.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::errors::Errors;
use super::plan::{ParetoStudy, Setting};
use crate::study::record::{Measures, Record};
use crate::study::spec::RunSpec;

/// The strength error a recommended setting must stay within.
pub const STRENGTH_TOLERANCE: f64 = 0.01;

/// One row of the Pareto table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoRow {
    /// The setting.
    pub setting: Setting,
    /// Runs with results.
    pub runs: usize,
    /// Mean wall time per run (s).
    pub wall_seconds: f64,
    /// Mean steps per run.
    pub steps: f64,
    /// Reference wall time / this wall time.
    pub speedup: Option<f64>,
    /// Mean relative strength error over the seeds.
    pub strength_error: Option<f64>,
    /// Largest relative strength error over the seeds.
    pub strength_error_max: Option<f64>,
    /// Mean relative modulus error.
    pub modulus_error: Option<f64>,
    /// Mean relative error of the dissipated energy.
    pub dissipated_error: Option<f64>,
    /// Mean relative L2 distance of the curves up to the earlier of the two peaks.
    pub curve_error: Option<f64>,
    /// On the Pareto front of (wall time, strength error).
    pub front: bool,
}

/// The fastest row whose strength error stays within [`STRENGTH_TOLERANCE`] on every seed.
pub fn recommend(rows: &[ParetoRow]) -> Option<&ParetoRow> {
    rows.iter()
        .filter(|r| r.setting.knob != "reference")
        .filter(|r| r.strength_error_max.is_some_and(|e| e <= STRENGTH_TOLERANCE))
        .filter(|r| r.wall_seconds.is_finite())
        .min_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds))
}

impl ParetoStudy {
    /// The table's rows, one per setting, reference first.
    pub(super) fn rows(&self, specs: &[RunSpec], records: &[Option<Record>]) -> Vec<ParetoRow> {
        let settings = self.settings();
        let reference = |seed: u64| {
            specs
                .iter()
                .zip(records)
                .find(|(s, _)| s.group == settings[0].name && s.seed == seed)
                .and_then(|(_, r)| r.as_ref())
                .filter(|r| r.measures.is_some())
        };
        let mut rows: Vec<ParetoRow> = settings
            .iter()
            .map(|setting| {
                let mine: Vec<&Record> = specs
                    .iter()
                    .zip(records)
                    .filter(|(s, _)| s.group == setting.name)
                    .filter_map(|(_, r)| r.as_ref())
                    .filter(|r| r.measures.is_some())
                    .collect();
                let mut e = Errors::default();
                for r in &mine {
                    if let Some(rf) = reference(r.seed) {
                        e.add(r, rf);
                    }
                }
                let ms: Vec<&Measures> = mine.iter().filter_map(|r| r.measures.as_ref()).collect();
                let n = ms.len().max(1) as f64;
                ParetoRow {
                    setting: setting.clone(),
                    runs: ms.len(),
                    wall_seconds: if ms.is_empty() {
                        f64::NAN
                    } else {
                        ms.iter().map(|m| m.wall_seconds()).sum::<f64>() / n
                    },
                    steps: ms.iter().map(|m| m.steps as f64).sum::<f64>() / n,
                    speedup: None,
                    strength_error: e.mean(0),
                    strength_error_max: e.max(0),
                    modulus_error: e.mean(1),
                    dissipated_error: e.mean(2),
                    curve_error: e.mean(3),
                    front: false,
                }
            })
            .collect();
        let ref_wall = rows[0].wall_seconds;
        for r in &mut rows {
            r.speedup =
                (r.wall_seconds.is_finite() && ref_wall.is_finite()).then(|| ref_wall / r.wall_seconds);
        }
        let pts: Vec<Option<(f64, f64)>> = rows
            .iter()
            .map(|r| Some((r.wall_seconds, r.strength_error?)).filter(|p| p.0.is_finite()))
            .collect();
        for (i, p) in pts.iter().enumerate() {
            if let Some((w, e)) = p {
                rows[i].front = !pts
                    .iter()
                    .flatten()
                    .any(|(w2, e2)| w2 <= w && e2 <= e && (w2 < w || e2 < e));
            }
        }
        rows
    }
}

/// The table as CSV (`pareto.csv`).
pub(super) fn pareto_csv(rows: &[ParetoRow]) -> String {
    let mut out = String::from(
        "setting,knob,v0_mm_s,ramp,rule,safety,case,integration,runs,wall_s,speedup,steps,strength_error,strength_error_max,modulus_error,dissipated_error,curve_l2_error,pareto_front,within_1pct\n",
    );
    let f = |x: Option<f64>| x.map(|v| format!("{v:.6e}")).unwrap_or_default();
    for r in rows {
        let k = &r.setting.knobs;
        let _ = writeln!(
            out,
            "{},{},{},{},{:?},{},{},{:?},{},{:.4},{},{:.0},{},{},{},{},{},{},{}",
            r.setting.name,
            r.setting.knob,
            k.velocity,
            k.ramp,
            k.rule,
            k.safety,
            k.case,
            k.integration,
            r.runs,
            r.wall_seconds,
            r.speedup.map(|s| format!("{s:.3}")).unwrap_or_default(),
            r.steps,
            f(r.strength_error),
            f(r.strength_error_max),
            f(r.modulus_error),
            f(r.dissipated_error),
            f(r.curve_error),
            r.front,
            r.strength_error_max.is_some_and(|e| e <= STRENGTH_TOLERANCE),
        );
    }
    out
}
