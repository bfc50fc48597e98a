//! `hfdem study pareto`: speed against error of the direct tension scene.
//!
//! Every setting changes knobs of the reference setting (by default v0 =
//! 1 mm/s, 0.5 x the critical step, f64, the base scene's mesh and
//! integration) and runs on the same seeds, so that the errors measure the
//! method, not the random flaws. Per setting and seed:
//!
//! - relative errors of the strength, the modulus and the dissipated
//!   energy: |x - x_ref| / |x_ref|;
//! - the relative L2 distance of the stress-strain curves up to the
//!   earlier of the two peaks, on a uniform strain grid with linear interpolation:
//!   sqrt(sum (s - s_ref)^2 / sum s_ref^2).
//!
//! The table, a log-log chart of wall time against strength error with the
//! Pareto front, and the recommendation (the fastest setting within 1 % of
//! the reference strength) go to `pareto.csv`, `pareto.json`,
//! `pareto.png/svg` and `report.md`.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::figures::{Chart, Kind, Series, plot};
use super::{Ensemble, GroupStats, Measures, Record, RunSpec, group_table, report_header, tag};
use crate::Error;
use crate::scene::{Integration, Precision, Scene, StepRule};

/// The strength error a recommended setting must stay within.
pub const STRENGTH_TOLERANCE: f64 = 0.01;

/// The knobs a setting sets.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Knobs {
    /// Top velocity v0 (mm/s).
    pub velocity: f64,
    /// Cosine ramp of the velocity over `ramp_fraction` of the time to the onset strain.
    pub ramp: bool,
    /// Time step rule.
    pub rule: StepRule,
    /// Fraction of the critical step.
    pub safety: f64,
    /// Table 2 case.
    pub case: u8,
    /// Cohesive integration.
    pub integration: Integration,
    /// Adaptive loading: fast velocity until the first damage (mm/s); 0 = off.
    #[serde(default)]
    pub fast_velocity: f64,
    /// Mass scaling factor (1 = none).
    #[serde(default = "unit")]
    pub mass_scaling: f64,
    /// Floating-point precision of the elements.
    #[serde(default)]
    pub precision: Precision,
}

fn unit() -> f64 {
    1.0
}

/// One setting of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    /// File-name-safe name.
    pub name: String,
    /// Which knob it turns ("reference", "v0", "v0+ramp", "time step", "mesh", "integration", "adaptive loading", "precision", "mass scaling").
    pub knob: String,
    /// Its knobs.
    pub knobs: Knobs,
}

/// Options of the Pareto study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoStudy {
    /// Base scene and the shared seeds.
    pub ensemble: Ensemble,
    /// Reference v0 (mm/s).
    pub reference_velocity: f64,
    /// Reference fraction of the critical step.
    pub reference_safety: f64,
    /// v0 sweep (mm/s), each without and (if `ramps`) with a ramp, at the
    /// reference safety and at each of `velocity_safeties`.
    pub velocities: Vec<f64>,
    /// Also run each v0 with a ramp.
    pub ramps: bool,
    /// Ramp time as a fraction of the time to reach the onset strain
    /// sigma_0/E ([`Scene::onset_strain`]) at v0.
    pub ramp_fraction: f64,
    /// Further safeties the v0 sweep is combined with.
    pub velocity_safeties: Vec<f64>,
    /// Time step safeties at `knob_velocity`.
    pub safeties: Vec<f64>,
    /// The paper's Eq. (9) rule (alpha of the base scene, capped at the critical step) at `knob_velocity`.
    pub paper_rule: bool,
    /// Gauss integration at `knob_velocity` (or nodal, if the base is Gauss).
    pub other_integration: bool,
    /// Other Table 2 cases at `knob_velocity` (a finer mesh is also a different realization of the flaws).
    pub cases: Vec<u8>,
    /// v0 of the time step, integration and mesh knobs (default: the reference v0).
    pub knob_velocity: Option<f64>,
    /// Adaptive loading: fast velocities (mm/s), each tried at every v0 of
    /// `adaptive_velocities`.
    #[serde(default)]
    pub fast_velocities: Vec<f64>,
    /// The v0 (mm/s) adaptive loading is tried at (empty: the knob v0),
    /// at the reference safety and each of `velocity_safeties`.
    #[serde(default)]
    pub adaptive_velocities: Vec<f64>,
    /// Mass scaling factors tried at `knob_velocity`.
    #[serde(default)]
    pub mass_scalings: Vec<f64>,
    /// The v0 (mm/s) the other precision (f32, or f64 if the base is f32)
    /// is tried at, at the reference safety and each of `velocity_safeties`.
    #[serde(default)]
    pub precision_velocities: Vec<f64>,
}

impl ParetoStudy {
    /// True if a folder planned as `old` can be resumed with this plan:
    /// same base scene, first seed, reference and ramp fraction (the run
    /// names encode every other knob, so settings and seeds may be added).
    pub fn resumes(&self, old: &ParetoStudy) -> bool {
        self.ensemble.base == old.ensemble.base
            && self.ensemble.first_seed == old.ensemble.first_seed
            && self.reference_velocity == old.reference_velocity
            && self.reference_safety == old.reference_safety
            && self.ramp_fraction == old.ramp_fraction
    }

    /// The reference knobs.
    pub fn reference(&self) -> Knobs {
        let b = &self.ensemble.base;
        Knobs {
            velocity: self.reference_velocity,
            ramp: false,
            rule: StepRule::Critical,
            safety: self.reference_safety,
            case: b.mesh.case,
            integration: b.cohesive.integration,
            fast_velocity: 0.0,
            mass_scaling: b.time.mass_scaling,
            precision: b.precision,
        }
    }

    /// The settings, reference first, duplicates dropped.
    pub fn settings(&self) -> Vec<Setting> {
        let r = self.reference();
        let mut out = vec![Setting {
            name: "reference".into(),
            knob: "reference".into(),
            knobs: r,
        }];
        let mut push = |name: String, knob: &str, knobs: Knobs| {
            if !out.iter().any(|s| s.knobs == knobs) {
                out.push(Setting {
                    name,
                    knob: knob.into(),
                    knobs,
                });
            }
        };
        // Names of settings away from the reference safety say so.
        let at_safety = |mut name: String, safety: f64| {
            if safety != r.safety {
                let _ = write!(name, "-safety-{}", tag(safety));
            }
            name
        };
        let mut safeties = vec![r.safety];
        for s in &self.velocity_safeties {
            if !safeties.contains(s) {
                safeties.push(*s);
            }
        }
        for &safety in &safeties {
            for &v in &self.velocities {
                for ramp in [false, true] {
                    if ramp && !self.ramps {
                        continue;
                    }
                    let name = format!("v0-{}{}", tag(v), if ramp { "-ramp" } else { "" });
                    let knob = if ramp { "v0+ramp" } else { "v0" };
                    push(
                        at_safety(name, safety),
                        knob,
                        Knobs {
                            velocity: v,
                            ramp,
                            safety,
                            ..r
                        },
                    );
                }
            }
        }
        let kv = self.knob_velocity.unwrap_or(r.velocity);
        let at = Knobs { velocity: kv, ..r };
        let suffix = if kv != r.velocity {
            format!("-at-v0-{}", tag(kv))
        } else {
            String::new()
        };
        for &s in &self.safeties {
            push(
                format!("safety-{}{suffix}", tag(s)),
                "time step",
                Knobs { safety: s, ..at },
            );
        }
        if self.paper_rule {
            push(
                format!("paper-eq9{suffix}"),
                "time step",
                // Safety 1: Eq. (9) itself sets the step, capped at the critical step.
                Knobs {
                    rule: StepRule::Paper,
                    safety: 1.0,
                    ..at
                },
            );
        }
        if self.other_integration {
            let other = match r.integration {
                Integration::Nodal => Integration::Gauss,
                Integration::Gauss => Integration::Nodal,
            };
            let name = format!(
                "{}{suffix}",
                if other == Integration::Gauss {
                    "gauss"
                } else {
                    "nodal"
                }
            );
            push(
                name,
                "integration",
                Knobs {
                    integration: other,
                    ..at
                },
            );
        }
        for &c in &self.cases {
            push(format!("case-{c}{suffix}"), "mesh", Knobs { case: c, ..at });
        }
        let adaptive_at = if self.adaptive_velocities.is_empty() {
            vec![kv]
        } else {
            self.adaptive_velocities.clone()
        };
        // Like the v0 sweep: at the reference step and each velocity safety;
        // a fast velocity no faster than v0 is no adaptive loading.
        for &safety in &safeties {
            for &v in &adaptive_at {
                for &fast in self.fast_velocities.iter().filter(|f| f.abs() > v.abs()) {
                    push(
                        at_safety(format!("v0-{}-fast-{}", tag(v), tag(fast)), safety),
                        "adaptive loading",
                        Knobs {
                            velocity: v,
                            fast_velocity: fast,
                            safety,
                            ..r
                        },
                    );
                }
            }
        }
        let other = match r.precision {
            Precision::F64 => Precision::F32,
            Precision::F32 => Precision::F64,
        };
        for &safety in &safeties {
            for &v in &self.precision_velocities {
                push(
                    at_safety(format!("v0-{}-{}", tag(v), other.name()), safety),
                    "precision",
                    Knobs {
                        velocity: v,
                        precision: other,
                        safety,
                        ..r
                    },
                );
            }
        }
        for &m in &self.mass_scalings {
            push(
                format!("mass-{}{suffix}", tag(m)),
                "mass scaling",
                Knobs {
                    mass_scaling: m,
                    ..at
                },
            );
        }
        out
    }

    fn scene(&self, k: &Knobs, seed: u64) -> Scene {
        let mut s = self.ensemble.base.clone();
        s.seed = seed;
        s.loading.velocity = k.velocity;
        s.loading.ramp_time = if k.ramp {
            self.ramp_fraction * s.onset_strain() * s.specimen.lz / k.velocity.abs()
        } else {
            0.0
        };
        s.time.rule = k.rule;
        s.time.safety = k.safety;
        s.mesh.case = k.case;
        s.mesh.h = None;
        s.mesh.file = None;
        s.cohesive.integration = k.integration;
        s.loading.fast_velocity = k.fast_velocity;
        s.time.mass_scaling = k.mass_scaling;
        s.precision = k.precision;
        s
    }

    /// One run per setting and seed.
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        if self.ensemble.realizations == 0 {
            return Err(Error::InvalidValue {
                field: "--realizations".into(),
                reason: "needs at least one".into(),
            });
        }
        if !(self.ramp_fraction > 0.0 && self.ramp_fraction.is_finite()) {
            return Err(Error::InvalidValue {
                field: "--ramp-fraction".into(),
                reason: "must be finite and positive".into(),
            });
        }
        let mut specs = Vec::new();
        for setting in self.settings() {
            for seed in self.ensemble.seeds() {
                let id = format!("{}-s{seed}", setting.name);
                let mut scene = self.scene(&setting.knobs, seed);
                scene.output.dir = dir.join("runs").join(&id);
                specs.push(RunSpec {
                    id,
                    group: setting.name.clone(),
                    series: setting.knob.clone(),
                    seed,
                    scene,
                    write: false,
                });
            }
        }
        Ok(specs)
    }

    /// The table, the chart and the report (the data: [`super::Plan::write_outputs`]).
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

    fn rows(&self, specs: &[RunSpec], records: &[Option<Record>]) -> Vec<ParetoRow> {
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

/// The four error measures of each seed of a setting (against the
/// reference run with the same seed).
#[derive(Debug, Default)]
struct Errors {
    values: [Vec<f64>; 4],
}

impl Errors {
    fn add(&mut self, r: &Record, reference: &Record) {
        let (Some(m), Some(rf)) = (&r.measures, &reference.measures) else {
            return;
        };
        let rel = |x: f64, y: f64| (y != 0.0).then(|| ((x - y) / y).abs());
        let values = [
            rel(m.strength, rf.strength),
            m.modulus.zip(rf.modulus).and_then(|(a, b)| rel(a, b)),
            rel(m.dissipated, rf.dissipated),
            curve_distance(&r.curve, &reference.curve),
        ];
        for (v, store) in values.into_iter().zip(&mut self.values) {
            if let Some(v) = v {
                store.push(v);
            }
        }
    }

    fn mean(&self, k: usize) -> Option<f64> {
        let v = &self.values[k];
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }

    fn max(&self, k: usize) -> Option<f64> {
        self.values[k].iter().copied().reduce(f64::max)
    }
}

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

fn pareto_csv(rows: &[ParetoRow]) -> String {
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

/// Linear interpolation of a curve of (strain, stress) at `x`, held
/// constant outside its strain range.
fn interpolate(curve: &[[f64; 2]], x: f64) -> f64 {
    let k = curve.partition_point(|p| p[0] < x);
    match (k.checked_sub(1).and_then(|i| curve.get(i)), curve.get(k)) {
        (Some(a), Some(b)) if b[0] > a[0] => a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]),
        (_, Some(b)) => b[1],
        (Some(a), None) => a[1],
        (None, None) => f64::NAN,
    }
}

/// Relative L2 distance between two stress-strain curves over strains from
/// 0 to the earlier of their two peaks, on 200 uniform strain points:
/// sqrt(sum (s - s_ref)^2 / sum s_ref^2). Up to the earlier peak, because
/// the stress of a brittle specimen falls by hundreds of MPa within a
/// strain of 1e-5 after its peak: a curve peaking 0.3 % earlier would
/// otherwise be compared post-peak and score 14 %, a figure about the
/// peak strain rather than the curve. `None` if either curve is empty.
pub fn curve_distance(curve: &[[f64; 2]], reference: &[[f64; 2]]) -> Option<f64> {
    let peak_of = |c: &[[f64; 2]]| c.iter().copied().max_by(|a, b| a[1].total_cmp(&b[1]));
    let end = peak_of(reference)?[0].min(peak_of(curve)?[0]);
    if !(end > 0.0) {
        return None;
    }
    let n = 200;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 1..=n {
        let x = end * i as f64 / n as f64;
        let r = interpolate(reference, x);
        let d = interpolate(curve, x) - r;
        num += d * d;
        den += r * r;
    }
    (den > 0.0).then(|| (num / den).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_distance_works() {
        let a: Vec<[f64; 2]> = (0..=10).map(|i| [i as f64 * 1e-4, i as f64 * 30.0]).collect();
        assert_eq!(curve_distance(&a, &a), Some(0.0));
        let b: Vec<[f64; 2]> = a.iter().map(|p| [p[0], 1.1 * p[1]]).collect();
        assert!((curve_distance(&b, &a).unwrap() - 0.1).abs() < 1e-12);
        assert!(curve_distance(&[], &a).is_none());
        assert_eq!(interpolate(&a, 0.5e-4), 15.0);
        // A curve that peaks earlier and drops is compared up to its peak.
        let mut c = a[..8].to_vec();
        c.push([8e-4, 0.0]);
        assert_eq!(curve_distance(&c, &a), Some(0.0));
    }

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

    #[test]
    fn settings_reference_first_no_duplicates_works() {
        let p = ParetoStudy {
            ensemble: Ensemble {
                base: Scene::default(),
                realizations: 1,
                first_seed: 1,
            },
            reference_velocity: 1.0,
            reference_safety: 0.5,
            velocities: vec![1.0, 10.0],
            ramps: true,
            ramp_fraction: 0.1,
            velocity_safeties: vec![0.5, 0.9],
            safeties: vec![0.5, 0.9],
            paper_rule: true,
            other_integration: true,
            cases: vec![1, 2],
            knob_velocity: None,
            fast_velocities: vec![1.0, 100.0],
            adaptive_velocities: vec![],
            mass_scalings: vec![4.0],
            precision_velocities: vec![10.0],
        };
        let s = p.settings();
        assert_eq!(s[0].name, "reference");
        for (i, a) in s.iter().enumerate() {
            assert!(
                s[i + 1..].iter().all(|b| b.knobs != a.knobs && b.name != a.name),
                "{}",
                a.name
            );
        }
        // v0 {1, 10} x ramp {no, yes} x safety {0.5, 0.9} minus the reference, then
        // safety 0.9 at v0 = 1 is a duplicate, paper rule, gauss, case 2,
        // adaptive loading at v0 = 1 (v_fast = 1 is none) x safety {0.5, 0.9},
        // f32 at v0 = 10 x safety {0.5, 0.9}, mass scaling.
        assert_eq!(s.len(), 8 + 3 + 2 + 2 + 1);
        assert_eq!(s[11].name, "v0-1-fast-100");
        assert_eq!(s[12].name, "v0-1-fast-100-safety-0.9");
        assert_eq!(s[13].name, "v0-10-f32");
        assert_eq!(s[14].name, "v0-10-f32-safety-0.9");
        assert_eq!(s[15].name, "mass-4");
    }
}
