//! The pieces every study's `report.md` shares: the header, the per-group
//! table and signed percentages.

use std::fmt::Write as _;

use super::groups::GroupStats;
use super::record::Record;
use super::spec::RunSpec;

/// A report's header: what ran, how many results there are, what is missing.
pub fn report_header(title: &str, specs: &[RunSpec], records: &[Option<Record>]) -> String {
    let mut out = format!("# {title}\n\n");
    let done = records.iter().flatten().count();
    let failed = records.iter().flatten().filter(|r| r.measures.is_none()).count();
    let _ = writeln!(
        out,
        "{done} of {} runs have results ({failed} failed).{}\n",
        specs.len(),
        if done < specs.len() {
            " **Partial study**: the tables cover only the runs present (run the other shards and `hfdem study merge`)."
        } else {
            ""
        }
    );
    for r in records.iter().flatten() {
        if let Some(e) = &r.error {
            let _ = writeln!(out, "- run `{}` failed: {e}", r.id);
        }
    }
    if failed > 0 {
        out.push('\n');
    }
    out
}

/// The per-group table of a report (markdown): strength mean, std, min,
/// max; modulus; strain at peak; fragments; wall time; steps; ns per tet-step.
pub fn group_table(stats: &[GroupStats]) -> String {
    let mut out = String::from(
        "| series | group | runs | strength mean (MPa) | std | min | max | modulus (GPa) | strain at peak (1e-3) | fragments | near-z share of failed facets | wall time (s) | steps | ns per tet-step |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for g in stats {
        let s = &g.strength;
        let _ = writeln!(
            out,
            "| {} | {} | {}/{}{} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} ± {:.1} | {:.3} | {:.1} | {:.2} | {:.1} | {:.0} | {:.1} |",
            g.series,
            g.group,
            s.n,
            g.planned,
            if g.failed > 0 {
                format!(" ({} failed)", g.failed)
            } else {
                String::new()
            },
            s.mean,
            s.std,
            s.min,
            s.max,
            g.modulus_gpa.mean,
            g.modulus_gpa.std,
            g.strain_at_peak.mean * 1e3,
            g.fragments.mean,
            g.near_z_share.mean,
            g.wall_seconds.mean,
            g.steps.mean,
            g.ns_per_tet_step.mean,
        );
    }
    out
}

/// A relative change as a signed percentage, with two decimals below 1 %.
pub fn signed_percent(x: f64) -> String {
    if (100.0 * x).abs() < 1.0 {
        format!("{:+.2} %", 100.0 * x)
    } else {
        format!("{:+.1} %", 100.0 * x)
    }
}
