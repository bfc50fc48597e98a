//! The convergence study's `report.md`: the command and what the runs
//! cost, the plan per group, the table, the convergence of each series
//! against the targets, the flaw model's same-seed realization, the rate
//! check and the paper's claim beside ours.

use std::fmt::Write as _;

use super::findings::{convergence, cracks, paper_claim, same_seed};
use super::flaw_law::flaw_law;
use super::plan::{ConvergenceStudy, Planned};
use super::rate::{rate_pairs, rate_section};
use super::table::{Row, standard_error};
use crate::scene::Scene;
use crate::study::record::Record;
use crate::study::report::report_header;
use crate::study::statistics::Moments;

/// A duration in words: `2 h 05 min 07 s`, `3 min 02 s`, `41.3 s`.
pub fn duration(seconds: f64) -> String {
    if !(seconds >= 60.0) {
        return format!("{seconds:.1} s");
    }
    let s = seconds.round() as u64;
    let (h, m, s) = (s / 3600, s / 60 % 60, s % 60);
    if h > 0 {
        format!("{h} h {m:02} min {s:02} s")
    } else {
        format!("{m} min {s:02} s")
    }
}

fn list<T: ToString>(xs: &[T]) -> String {
    xs.iter().map(T::to_string).collect::<Vec<_>>().join(",")
}

/// `mean ± standard error` (the mean alone below two values, a dash for none).
fn pm(m: &Moments, scale: f64, digits: usize) -> String {
    match (m.n, standard_error(m)) {
        (0, _) => "–".into(),
        (_, Some(e)) => format!("{:.digits$} ± {:.digits$}", m.mean * scale, e * scale),
        (_, None) => format!("{:.digits$}", m.mean * scale),
    }
}

impl ConvergenceStudy {
    /// The command that plans this study (the shard, jobs and folder aside).
    pub fn command(&self) -> String {
        let b = &self.ensemble.base;
        let mut cmd = String::from("hfdem study convergence");
        if out_of_builtin(b) {
            cmd.push_str(" --scene SCENE.toml");
        }
        let _ = write!(
            cmd,
            " --v0 {} --initial {}",
            b.loading.velocity,
            b.loading.initial.name()
        );
        if b.loading.end_strain != Scene::default().loading.end_strain {
            let _ = write!(cmd, " --end-strain {}", b.loading.end_strain);
        }
        if !b.output.vtu {
            cmd.push_str(" --no-vtu");
        }
        let options = [
            ("realizations", self.ensemble.realizations.to_string()),
            ("first-seed", self.ensemble.first_seed.to_string()),
            ("cases", list(&self.cases)),
            ("models", list(&self.models)),
            ("laws", list(&self.laws)),
            ("h", list(&self.fine_h)),
            ("fine-realizations", self.fine_realizations.to_string()),
            ("best", self.best.to_string()),
            ("rate-cases", list(&self.rate_cases)),
            ("rate-velocity", self.rate_velocity.to_string()),
        ];
        for (flag, value) in options {
            // An empty list is the flag alone.
            let _ = write!(cmd, " --{flag}");
            if !value.is_empty() {
                let _ = write!(cmd, " {value}");
            }
        }
        cmd
    }

    /// The plan per group: runs planned, with results, failed, and the
    /// wall time the missing ones may take (the mean of the group's
    /// finished runs times their number).
    fn plan_table(&self, runs: &[Planned], records: &[Option<Record>]) -> String {
        let mut groups: Vec<String> = Vec::new();
        for r in runs {
            if !groups.contains(&r.group()) {
                groups.push(r.group());
            }
        }
        let mut out = String::from(
            "| group | series | runs planned | with results | failed | mean wall time per run (s) | left to run, estimated |\n|---|---|---|---|---|---|---|\n",
        );
        let (mut left, mut unknown) = (0.0, 0usize);
        for g in &groups {
            let mine: Vec<(&Planned, Option<&Record>)> = runs
                .iter()
                .zip(records)
                .filter(|(r, _)| r.group() == *g)
                .map(|(r, rec)| (r, rec.as_ref()))
                .collect();
            let mut series: Vec<String> = Vec::new();
            for (r, _) in &mine {
                if !series.contains(&r.pair.name()) {
                    series.push(r.pair.name());
                }
            }
            let done: Vec<&Record> = mine.iter().filter_map(|(_, r)| *r).collect();
            let walls: Vec<f64> = done
                .iter()
                .filter_map(|r| r.measures.as_ref().map(|m| m.wall_seconds()))
                .collect();
            let failed = done.len() - walls.len();
            let missing = mine.len() - done.len();
            let wall = Moments::of(&walls);
            let estimate = match (missing, wall.n) {
                (0, _) => "–".to_string(),
                (_, 0) => {
                    unknown += missing;
                    format!("{missing} run(s), no finished run to time")
                }
                _ => {
                    left += missing as f64 * wall.mean;
                    format!("{missing} run(s), {}", duration(missing as f64 * wall.mean))
                }
            };
            let _ = writeln!(
                out,
                "| {g} | {} | {} | {} | {failed} | {} | {estimate} |",
                series.join(", "),
                mine.len(),
                done.len(),
                if wall.n > 0 {
                    format!("{:.1}", wall.mean)
                } else {
                    "–".into()
                },
            );
        }
        let missing: usize = records.iter().filter(|r| r.is_none()).count();
        if missing == 0 {
            out.push_str("\nEvery planned run has a result.\n");
        } else {
            let _ = writeln!(
                out,
                "\n{missing} run(s) have no result yet: about {} of single-run wall time estimated for the groups with a finished run{}.",
                duration(left),
                if unknown > 0 {
                    format!(", plus {unknown} run(s) of groups without one")
                } else {
                    String::new()
                }
            );
        }
        out
    }

    /// The report.
    pub(super) fn report(
        &self,
        specs: &[crate::study::spec::RunSpec],
        runs: &[Planned],
        records: &[Option<Record>],
        rows: &[Row],
    ) -> String {
        let b = &self.ensemble.base;
        let mut out = report_header(
            "Convergence study: strength and modulus against mesh size",
            specs,
            records,
        );
        let walls: Vec<f64> = records
            .iter()
            .flatten()
            .filter_map(|r| r.measures.as_ref().map(|m| m.wall_seconds()))
            .collect();
        let total: f64 = walls.iter().sum();
        let _ = writeln!(
            out,
            "Command: `{}`{}\n\nRun wall time: {}{}, setup + loop seconds summed over the {} run(s) with results (runs that shared the cores overlap, so the elapsed time is shorter).\n",
            self.command(),
            if out_of_builtin(b) {
                " (the base scene is not the built-in one: it is `ensemble.base` in `plan.json`)."
            } else {
                "."
            },
            duration(total),
            if total >= 60.0 {
                format!(" ({total:.0} s)")
            } else {
                String::new()
            },
            walls.len(),
        );
        let _ = writeln!(
            out,
            "Scene: v0 = {} mm/s (ramp {} s, initial velocity {}), m0 = {}, m_a = {} (the `paper` model; `weakest-link` uses m_a = +m0), sigma_0 = {} MPa, A0 = {} mm^2, flaw model V0 = {} mm^3 and sigma_i/sigma_0 = {}, K1 = {} N/mm^3, G1c = {} N/mm, time step {:?} x {}, end strain {}; {} realization(s) on the Table 2 cases and {} on the fine meshes, seeds from {}.\n",
            b.loading.velocity,
            b.loading.ramp_time,
            b.loading.initial.describe(),
            b.weibull.modulus,
            b.weibull.area_modulus,
            b.weibull.scale,
            b.weibull.ref_area,
            b.flaws.ref_volume,
            b.flaws.intrinsic_ratio,
            b.cohesive.normal_stiffness,
            b.cohesive.normal_toughness,
            b.time.rule,
            b.time.safety,
            b.loading.end_strain,
            self.ensemble.realizations,
            self.fine_realizations,
            self.ensemble.first_seed,
        );
        out.push_str(
            "Series `model-law`. Models: `paper` is Eq. (8) with the scene's m_a, `weakest-link` Eq. (8) with m_a = +m0, \
             `flaws` the flaw model, whose flaws live in the specimen so that a seed is the same specimen on every mesh \
             (docs/theory.md#flaw-model). Laws: `intrinsic` pre-inserts every element with the scene's penalty, `scaled` \
             pre-inserts them with a penalty K1 = alpha E / h_facet, `extrinsic` inserts an element when its facet's traction \
             reaches its strength, with the shifted intrinsic law (docs/theory.md#shifted-insertion). The fine meshes run \
             the paper's series and the best pair only. h is the edge of the equilateral triangle of the mean facet area, \
             sqrt(4 A / sqrt 3), read from each run's record (which keeps the mean facet area, not the mean edge length); \
             the box mesher's target size is in `convergence.csv` (`mesher_h_mm`). ± is one standard error of the mean \
             (std / sqrt n). The dissipated energy per crack area divides the energy dissipated by the end of the run by \
             the projected crack area, the sum over failed facets of area x |n_z| (`projected_area_ratio` x Lx Ly).\n\n",
        );
        out.push_str("## Plan\n\n");
        out.push_str(&self.plan_table(runs, records));
        out.push_str("\n## Per mesh and series\n\n");
        out.push_str(&table(rows));
        out.push_str("\n## Convergence against the targets\n\n");
        out.push_str(
            "Per series, from its coarsest to its finest mesh with results; the targets (issue 16: strength within 3 %, \
             modulus within 1 %) are read as the spread (max - min)/mean of the series' means over every mesh it ran on.\n\n",
        );
        out.push_str(&convergence(self, rows));
        let crack_lines = cracks(self, rows, b.cohesive.normal_toughness);
        if !crack_lines.is_empty() {
            out.push_str("\nCracks, from the coarsest to the finest mesh:\n\n");
            out.push_str(&crack_lines);
        }
        out.push_str("\n## The flaw model's same-seed realization across meshes\n\n");
        out.push_str(&same_seed(self, runs, records));
        out.push_str("\n## The flaw model against the law it was derived from\n\n");
        out.push_str(&flaw_law(self, runs, records));
        out.push_str("\n## Rate check\n\n");
        if self.rate_cases.is_empty() {
            out.push_str("Not run (no `--rate-cases`).\n");
        } else {
            let _ = writeln!(
                out,
                "Each run at v0 = {} mm/s (first seed, constant velocity from rest as in the paper, ramp and end time stretched to the same strains) against its twin at the study's v0 = {} mm/s (initial velocity {}); a difference is the twin's value over the slow run's, minus 1.\n",
                self.rate_velocity,
                b.loading.velocity,
                b.loading.initial.name()
            );
            out.push_str(&rate_section(
                &rate_pairs(runs, records),
                b.loading.velocity,
                self.rate_velocity,
            ));
        }
        out.push_str("\n## The paper's claim and ours\n\n");
        out.push_str(&paper_claim(self, rows));
        out.push_str(
            "\n## Files\n\n- `convergence.csv`: one row per mesh and series (the table above, with standard errors).\n\
             - `fig_strength_h.png/svg`, `fig_modulus_h.png/svg`: mean strength and modulus against h with standard-error bars.\n\
             - `runs.csv`, `groups.csv`, `results.json`: the data (the rate runs are the groups `case N at V mm/s`); `runs/<id>/`: each run's outputs.\n",
        );
        out
    }
}

/// True if the base scene differs from the built-in one in more than the
/// options the command line sets.
fn out_of_builtin(b: &Scene) -> bool {
    let mut builtin = Scene::default();
    builtin.loading.velocity = b.loading.velocity;
    builtin.loading.initial = b.loading.initial;
    builtin.loading.end_strain = b.loading.end_strain;
    builtin.output.vtu = b.output.vtu;
    builtin.threads = b.threads;
    *b != builtin
}

/// The table of the rows (markdown).
fn table(rows: &[Row]) -> String {
    let mut out = String::from(
        "| mesh | series | h (mm) | tets | runs | strength (MPa) | strain at peak (1e-3) | modulus (GPa) | fragments | projected area ratio | std_z (mm) | dissipated / projected crack area (N/mm) | loop wall time (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let runs = match (r.failed, r.missing()) {
            (0, 0) => format!("{}/{}", r.runs(), r.planned),
            (f, m) => format!("{}/{} ({f} failed, {m} missing)", r.runs(), r.planned),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {runs} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.mesh,
            r.series,
            if r.h.n > 0 {
                format!("{:.4}", r.h.mean)
            } else {
                "–".into()
            },
            if r.tets.n > 0 {
                format!("{:.0}", r.tets.mean)
            } else {
                "–".into()
            },
            pm(&r.strength, 1.0, 1),
            pm(&r.strain_at_peak, 1e3, 3),
            pm(&r.modulus_gpa, 1.0, 1),
            pm(&r.fragments, 1.0, 1),
            pm(&r.projected_area_ratio, 1.0, 2),
            pm(&r.std_z, 1.0, 3),
            pm(&r.energy_per_area, 1.0, 4),
            pm(&r.loop_seconds, 1.0, 1),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duration_works() {
        assert_eq!(duration(41.34), "41.3 s");
        assert_eq!(duration(182.0), "3 min 02 s");
        assert_eq!(duration(7507.0), "2 h 05 min 07 s");
        assert_eq!(duration(f64::NAN), "NaN s");
    }

    #[test]
    fn pm_works() {
        assert_eq!(pm(&Moments::of(&[]), 1.0, 1), "–");
        assert_eq!(pm(&Moments::of(&[1.0]), 1.0, 1), "1.0");
        assert_eq!(pm(&Moments::of(&[1.0, 3.0]), 1.0, 1), "2.0 ± 1.0");
    }
}
