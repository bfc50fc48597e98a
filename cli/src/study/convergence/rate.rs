//! The rate check: each run at the paper's v0 against its twin at the
//! study's v0 (same case, seed and series), the strength and modulus
//! differences flagged above [`RATE_TOLERANCE`].

use std::fmt::Write as _;

use super::plan::{Mesh, Pair, Planned};
use crate::study::record::Record;
use crate::study::report::signed_percent;

/// The largest difference between the study's v0 and the rate check's
/// that keeps the study's setting (issue 16): 1 %.
pub const RATE_TOLERANCE: f64 = 0.01;

/// What a run of the check left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// No result yet.
    Missing,
    /// The run failed (no measures).
    Failed,
    /// Its strength (MPa) and modulus (GPa).
    Done {
        /// Tensile strength (MPa).
        strength: f64,
        /// Elastic modulus (GPa).
        modulus_gpa: Option<f64>,
    },
}

impl Outcome {
    fn of(record: Option<&Record>) -> Self {
        match record {
            None => Outcome::Missing,
            Some(r) => match &r.measures {
                None => Outcome::Failed,
                Some(m) => Outcome::Done {
                    strength: m.strength,
                    modulus_gpa: m.modulus.map(|e| e / 1e3),
                },
            },
        }
    }

    fn strength(self) -> Option<f64> {
        match self {
            Outcome::Done { strength, .. } => Some(strength),
            _ => None,
        }
    }

    fn modulus(self) -> Option<f64> {
        match self {
            Outcome::Done { modulus_gpa, .. } => modulus_gpa,
            _ => None,
        }
    }

    fn word(self) -> Option<&'static str> {
        match self {
            Outcome::Missing => Some("missing"),
            Outcome::Failed => Some("failed"),
            Outcome::Done { .. } => None,
        }
    }
}

/// One rate run and its twin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatePair {
    /// Table 2 case.
    pub case: u8,
    /// The series.
    pub series: Pair,
    /// The seed.
    pub seed: u64,
    /// The run at the rate check's velocity.
    pub slow: Outcome,
    /// Its twin at the study's velocity.
    pub twin: Outcome,
}

impl RatePair {
    /// The twin's strength over the slow run's, minus 1.
    pub fn strength_difference(&self) -> Option<f64> {
        Some(self.twin.strength()? / self.slow.strength()? - 1.0)
    }

    /// The twin's modulus over the slow run's, minus 1.
    pub fn modulus_difference(&self) -> Option<f64> {
        Some(self.twin.modulus()? / self.slow.modulus()? - 1.0)
    }

    /// True if a difference exceeds [`RATE_TOLERANCE`]; `None` until both
    /// runs have results.
    pub fn flagged(&self) -> Option<bool> {
        let s = self.strength_difference()?;
        let over = |x: f64| x.abs() > RATE_TOLERANCE;
        Some(over(s) || self.modulus_difference().is_some_and(over))
    }
}

/// The pairs of the check, in the order of the slow runs. `runs` and
/// `records` are in the plan's order.
pub fn rate_pairs(runs: &[Planned], records: &[Option<Record>]) -> Vec<RatePair> {
    let find = |run: &Planned| {
        runs.iter()
            .position(|r| r == run)
            .and_then(|i| records[i].as_ref())
    };
    runs.iter()
        .filter(|r| r.rate.is_some())
        .filter_map(|slow| {
            let Mesh::Case(case) = slow.mesh else { return None };
            let twin = Planned { rate: None, ..*slow };
            Some(RatePair {
                case,
                series: slow.pair,
                seed: slow.seed,
                slow: Outcome::of(find(slow)),
                twin: Outcome::of(find(&twin)),
            })
        })
        .collect()
}

fn cell(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |v| format!("{v:.digits$}"))
}

/// The check's table (markdown) and its verdict; `study_v` and `rate_v` in mm/s.
pub fn rate_section(pairs: &[RatePair], study_v: f64, rate_v: f64) -> String {
    let mut out = format!(
        "| case | series | seed | strength at {rate_v} mm/s (MPa) | at {study_v} mm/s | difference | modulus at {rate_v} mm/s (GPa) | at {study_v} mm/s | difference | above {:.0} % |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
        100.0 * RATE_TOLERANCE
    );
    for p in pairs {
        let verdict = match p.flagged() {
            Some(true) => "**yes**".to_string(),
            Some(false) => "no".to_string(),
            None => {
                let mut why = Vec::new();
                if let Some(w) = p.slow.word() {
                    why.push(format!("{rate_v} mm/s run {w}"));
                }
                if let Some(w) = p.twin.word() {
                    why.push(format!("{study_v} mm/s twin {w}"));
                }
                why.join(", ")
            }
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {verdict} |",
            p.case,
            p.series,
            p.seed,
            cell(p.slow.strength(), 1),
            cell(p.twin.strength(), 1),
            p.strength_difference().map_or("–".into(), signed_percent),
            cell(p.slow.modulus(), 1),
            cell(p.twin.modulus(), 1),
            p.modulus_difference().map_or("–".into(), signed_percent),
        );
    }
    out.push('\n');
    out.push_str(&verdict(pairs, study_v, rate_v));
    out
}

/// The verdict, computed from the pairs.
fn verdict(pairs: &[RatePair], study_v: f64, rate_v: f64) -> String {
    let done: Vec<&RatePair> = pairs.iter().filter(|p| p.flagged().is_some()).collect();
    if done.is_empty() {
        return "No pair of the rate check has both runs yet.\n".into();
    }
    let worst = |f: fn(&RatePair) -> Option<f64>| {
        done.iter()
            .filter_map(|p| Some((f(p)?, *p)))
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
    };
    let mut out = String::new();
    let flagged: Vec<String> = done
        .iter()
        .filter(|p| p.flagged() == Some(true))
        .map(|p| format!("case {} {}", p.case, p.series))
        .collect();
    let coverage = if done.len() == pairs.len() {
        format!("all {} pairs", pairs.len())
    } else {
        format!(
            "the {} of {} pairs with both runs (the others are missing)",
            done.len(),
            pairs.len()
        )
    };
    let describe = |what: &str, w: Option<(f64, &RatePair)>| {
        w.map(|(d, p)| {
            format!(
                "the largest {what} difference is {} (case {} {})",
                signed_percent(d),
                p.case,
                p.series
            )
        })
    };
    let largest: Vec<String> = [
        describe("strength", worst(RatePair::strength_difference)),
        describe("modulus", worst(RatePair::modulus_difference)),
    ]
    .into_iter()
    .flatten()
    .collect();
    if flagged.is_empty() {
        let _ = writeln!(
            out,
            "Verdict: on {coverage}, v0 = {study_v} mm/s gives the strength and modulus of v0 = {rate_v} mm/s within {:.0} % ({}): the study's setting holds on these meshes.",
            100.0 * RATE_TOLERANCE,
            largest.join("; "),
        );
    } else {
        let _ = writeln!(
            out,
            "Verdict: on {coverage}, {} of {} differ by more than {:.0} % ({}; {}): v0 = {study_v} mm/s does not hold everywhere, and the studies should move to a setting that does (issue 16).",
            flagged.len(),
            done.len(),
            100.0 * RATE_TOLERANCE,
            flagged.join(", "),
            largest.join("; "),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(slow: f64, twin: f64, slow_e: f64, twin_e: f64) -> RatePair {
        let done = |strength, e| Outcome::Done {
            strength,
            modulus_gpa: Some(e),
        };
        RatePair {
            case: 2,
            series: Pair::PAPER,
            seed: 1,
            slow: done(slow, slow_e),
            twin: done(twin, twin_e),
        }
    }

    #[test]
    fn flags_follow_the_tolerance_works() {
        let ok = pair(400.0, 403.0, 300.0, 300.3);
        assert!((ok.strength_difference().unwrap() - 0.0075).abs() < 1e-12);
        assert_eq!(ok.flagged(), Some(false));
        // The modulus alone can flag a pair.
        assert_eq!(pair(400.0, 401.0, 300.0, 304.0).flagged(), Some(true));
        let missing = RatePair {
            twin: Outcome::Missing,
            ..ok
        };
        assert_eq!(missing.flagged(), None);
        let text = rate_section(&[ok, missing], 100.0, 1.0);
        assert!(
            text.contains("| 2 | paper-intrinsic | 1 | 400.0 | 403.0 | +0.75 % |"),
            "{text}"
        );
        assert!(text.contains("100 mm/s twin missing"), "{text}");
        assert!(text.contains("on the 1 of 2 pairs with both runs"), "{text}");
        assert!(text.contains("the study's setting holds"), "{text}");
        let bad = rate_section(&[ok, pair(400.0, 420.0, 300.0, 300.0)], 100.0, 1.0);
        assert!(bad.contains("1 of 2 differ by more than 1 %"), "{bad}");
        assert!(bad.contains("the largest strength difference is +5.0 %"), "{bad}");
        assert_eq!(
            rate_section(&[missing], 100.0, 1.0).lines().last(),
            Some("No pair of the rate check has both runs yet.")
        );
    }
}
