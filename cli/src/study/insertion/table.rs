//! The insertion study's table: one row per case and series, with the
//! modulus against the conforming run of the case (`insertion.csv`).

use std::fmt::Write as _;

use super::plan::{Series, group};
use crate::study::groups::GroupStats;
use crate::study::record::{InsertionMeasures, Measures, Record};
use crate::study::spec::RunSpec;
use crate::study::statistics::Moments;

/// Means of the extrinsic runs' insertion reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsertionMeans {
    /// Runs with a report.
    pub runs: usize,
    /// Candidate facets.
    pub candidates: f64,
    /// Facets inserted.
    pub inserted: f64,
    /// Steps with insertions.
    pub events: f64,
    /// Step of the first insertion.
    pub first_step: f64,
    /// Nodes of the conforming mesh at the start.
    pub nodes_at_start: f64,
    /// Nodes at the end.
    pub nodes: f64,
}

impl InsertionMeans {
    /// The means of `reports`, `None` if there is none.
    pub fn of(reports: &[InsertionMeasures]) -> Option<Self> {
        let n = reports.len();
        let mean = |f: &dyn Fn(&InsertionMeasures) -> f64| reports.iter().map(f).sum::<f64>() / n as f64;
        (n > 0).then(|| InsertionMeans {
            runs: n,
            candidates: mean(&|r| r.candidates as f64),
            inserted: mean(&|r| r.inserted as f64),
            events: mean(&|r| r.events as f64),
            first_step: mean(&|r| r.first_step as f64),
            nodes_at_start: mean(&|r| r.nodes_at_start as f64),
            nodes: mean(&|r| r.nodes as f64),
        })
    }
}

/// One case and series.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Table 2 case.
    pub case: u8,
    /// Series.
    pub series: Series,
    /// The group statistics of the runs.
    pub stats: GroupStats,
    /// Mean modulus over the conforming run's mean modulus of the same
    /// case, minus 1 (`None` without both).
    pub modulus_vs_conforming: Option<f64>,
    /// Extrinsic runs: the means of their insertion reports.
    pub insertion: Option<InsertionMeans>,
    /// Dissipated energy at the end (N mm).
    pub dissipated: Moments,
    /// Largest relative energy balance error of each run.
    pub balance_error: Moments,
}

impl Row {
    /// True if the row has runs with results.
    pub fn has_runs(&self) -> bool {
        self.stats.strength.n > 0
    }
}

/// The rows: per case (in the study's order), the three series.
pub fn rows(cases: &[u8], specs: &[RunSpec], records: &[Option<Record>], stats: &[GroupStats]) -> Vec<Row> {
    let find = |series: Series, case: u8| {
        stats
            .iter()
            .find(|g| g.series == series.name() && g.group == group(case))
            .cloned()
    };
    let mut out = Vec::new();
    for &case in cases {
        let reference = find(Series::Conforming, case).map(|g| g.modulus_gpa.mean);
        for series in Series::ALL {
            let Some(stats) = find(series, case) else { continue };
            let measures: Vec<&Measures> = specs
                .iter()
                .zip(records)
                .filter(|(s, _)| s.series == series.name() && s.group == group(case))
                .filter_map(|(_, r)| r.as_ref()?.measures.as_ref())
                .collect();
            let reports: Vec<InsertionMeasures> = measures.iter().filter_map(|m| m.insertion).collect();
            let of = |f: &dyn Fn(&Measures) -> f64| {
                Moments::of(&measures.iter().map(|m| f(m)).collect::<Vec<_>>())
            };
            let modulus_vs_conforming = reference
                .map(|e| stats.modulus_gpa.mean / e - 1.0)
                .filter(|x| x.is_finite());
            out.push(Row {
                case,
                series,
                modulus_vs_conforming,
                insertion: InsertionMeans::of(&reports),
                dissipated: of(&|m| m.dissipated),
                balance_error: of(&|m| m.max_balance_error),
                stats,
            });
        }
    }
    out
}

/// The row of `series` on `case`, if it has runs with results.
pub fn row(rows: &[Row], case: u8, series: Series) -> Option<&Row> {
    rows.iter()
        .find(|r| r.case == case && r.series == series && r.has_runs())
}

fn num(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        String::new()
    }
}

fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6e}")
    } else {
        String::new()
    }
}

fn mean(m: &Moments, digits: usize) -> String {
    num(m.mean, digits)
}

/// `insertion.csv`.
pub fn insertion_csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "case,series,runs,failed,strength_mean_mpa,strength_std_mpa,strain_at_peak_mean,modulus_mean_gpa,modulus_std_gpa,\
         modulus_vs_conforming,fragments_mean,dissipated_mean_nmm,max_balance_error_mean,steps_mean,wall_mean_s,ns_per_tet_step_mean,\
         inserted_mean,candidates_mean,events_mean,first_step_mean,nodes_at_start_mean,nodes_final_mean\n",
    );
    for r in rows {
        let g = &r.stats;
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},",
            r.case,
            r.series.name(),
            g.strength.n,
            g.failed,
            mean(&g.strength, 6),
            num(g.strength.std, 6),
            sci(g.strain_at_peak.mean),
            mean(&g.modulus_gpa, 6),
            num(g.modulus_gpa.std, 6),
            r.modulus_vs_conforming.map(sci).unwrap_or_default(),
            mean(&g.fragments, 3),
            sci(r.dissipated.mean),
            sci(r.balance_error.mean),
            mean(&g.steps, 1),
            mean(&g.wall_seconds, 3),
            mean(&g.ns_per_tet_step, 3),
        );
        match &r.insertion {
            Some(i) => {
                let _ = writeln!(
                    out,
                    "{:.3},{:.3},{:.3},{:.1},{:.1},{:.1}",
                    i.inserted, i.candidates, i.events, i.first_step, i.nodes_at_start, i.nodes
                );
            }
            None => out.push_str(",,,,,\n"),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insertion_means_works() {
        let r = |inserted, nodes| InsertionMeasures {
            candidates: 10,
            inserted,
            events: 2,
            first_step: 100,
            nodes_at_start: 50,
            nodes,
        };
        let m = InsertionMeans::of(&[r(4, 60), r(6, 70)]).unwrap();
        assert_eq!((m.runs, m.inserted, m.nodes, m.candidates), (2, 5.0, 65.0, 10.0));
        assert_eq!(InsertionMeans::of(&[]), None);
    }

    #[test]
    fn csv_rows_have_every_column_works() {
        let stats = GroupStats {
            series: "intrinsic".into(),
            group: "case 1".into(),
            planned: 1,
            failed: 0,
            strength: Moments::of(&[400.0]),
            modulus_gpa: Moments::of(&[300.0]),
            strain_at_peak: Moments::of(&[1.3e-3]),
            fragments: Moments::of(&[2.0]),
            near_z_share: Moments::of(&[]),
            wall_seconds: Moments::of(&[1.0]),
            steps: Moments::of(&[1000.0]),
            ns_per_tet_step: Moments::of(&[50.0]),
            mean_facet_area: Moments::of(&[0.04]),
        };
        let row = Row {
            case: 1,
            series: Series::Intrinsic,
            stats,
            modulus_vs_conforming: Some(-0.05),
            insertion: None,
            dissipated: Moments::of(&[0.06]),
            balance_error: Moments::of(&[1e-3]),
        };
        let csv = insertion_csv(&[row]);
        let lines: Vec<&str> = csv.lines().collect();
        let columns = lines[0].split(',').count();
        assert_eq!(lines[1].split(',').count(), columns);
        assert!(lines[1].starts_with("1,intrinsic,1,0,400.000000,"));
        assert!(lines[1].contains("-5.000000e-2"));
    }
}
