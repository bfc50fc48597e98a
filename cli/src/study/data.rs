//! The data every study writes: `runs.csv`, `groups.csv`, `results.json`.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::groups::GroupStats;
use super::record::Record;
use super::spec::RunSpec;
use super::store::json;
use crate::Error;

/// One line per run as CSV.
pub fn runs_csv(specs: &[RunSpec], records: &[Option<Record>]) -> String {
    let mut out = String::from(
        "id,series,group,seed,status,strength_mpa,strain_at_peak,modulus_gpa,fragments,failed_facets,failed_near_z,\
         dissipated_nmm,external_work_nmm,max_balance_error,dt_s,steps,wall_s,ns_per_tet_step,tets,mean_facet_area_mm2,stop\n",
    );
    for (s, r) in specs.iter().zip(records) {
        let _ = write!(out, "{},{},{},{},", s.id, s.series, s.group, s.seed);
        match r.as_ref().map(|r| (&r.measures, &r.error)) {
            None => out.push_str("missing,,,,,,,,,,,,,,,,\n"),
            Some((None, e)) => {
                let _ = writeln!(
                    out,
                    "failed: {},,,,,,,,,,,,,,,,",
                    e.as_deref().unwrap_or("").replace([',', '\n'], ";")
                );
            }
            Some((Some(m), _)) => {
                let _ = writeln!(
                    out,
                    "ok,{:.6},{:.6e},{},{},{},{},{:.6e},{:.6e},{:.4e},{:.6e},{},{:.3},{:.2},{},{:.6e},{}",
                    m.strength,
                    m.strain_at_peak,
                    m.modulus.map(|e| format!("{:.4}", e / 1e3)).unwrap_or_default(),
                    m.fragments,
                    m.failed,
                    m.failed_within_30deg_of_z,
                    m.dissipated,
                    m.external_work,
                    m.max_balance_error,
                    m.dt,
                    m.steps,
                    m.wall_seconds(),
                    m.ns_per_tet_step,
                    m.tets,
                    m.mean_facet_area,
                    m.stop,
                );
            }
        }
    }
    out
}

/// Per-group statistics as CSV.
pub fn groups_csv(stats: &[GroupStats]) -> String {
    let mut out = String::from(
        "series,group,runs,failed,strength_mean_mpa,strength_std_mpa,strength_min_mpa,strength_max_mpa,\
         modulus_mean_gpa,modulus_std_gpa,strain_at_peak_mean,fragments_mean,near_z_share_mean,wall_mean_s,steps_mean,ns_per_tet_step_mean,mean_facet_area_mm2\n",
    );
    for g in stats {
        let _ = writeln!(
            out,
            "{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6e},{:.3},{:.4},{:.3},{:.1},{:.3},{:.6e}",
            g.series,
            g.group,
            g.strength.n,
            g.failed,
            g.strength.mean,
            g.strength.std,
            g.strength.min,
            g.strength.max,
            g.modulus_gpa.mean,
            g.modulus_gpa.std,
            g.strain_at_peak.mean,
            g.fragments.mean,
            g.near_z_share.mean,
            g.wall_seconds.mean,
            g.steps.mean,
            g.ns_per_tet_step.mean,
            g.mean_facet_area.mean,
        );
    }
    out
}

/// The data every study writes: `runs.csv`, `groups.csv` and `results.json`
/// (plan-ordered records, `null` for missing runs, and the group statistics).
pub fn write_data(
    dir: &Path,
    specs: &[RunSpec],
    records: &[Option<Record>],
    stats: &[GroupStats],
) -> Result<(), Error> {
    crate::output::write_text(dir, "runs.csv", &runs_csv(specs, records))?;
    crate::output::write_text(dir, "groups.csv", &groups_csv(stats))?;
    #[derive(Serialize)]
    struct Doc<'a> {
        records: &'a [Option<Record>],
        groups: &'a [GroupStats],
    }
    let path = dir.join("results.json");
    crate::output::write_text(
        dir,
        "results.json",
        &json(
            &path,
            &Doc {
                records,
                groups: stats,
            },
        )?,
    )?;
    Ok(())
}
