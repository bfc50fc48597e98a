//! The convergence table: one row per mesh and series of the runs at the
//! study's velocity, each measure's mean with its standard error
//! (`convergence.csv`).

use std::fmt::Write as _;

use super::plan::{ConvergenceStudy, Mesh, Pair, Planned};
use crate::study::record::{Measures, Record};
use crate::study::statistics::Moments;

/// The edge of the equilateral triangle of area `area` (mm): the mesh
/// size the table reads from a record, which keeps the mean facet area
/// but not the mean edge length.
pub fn facet_edge(area: f64) -> f64 {
    (4.0 / 3f64.sqrt() * area).sqrt()
}

/// The standard error of the mean, `std / sqrt(n)`; `None` below two values.
pub fn standard_error(m: &Moments) -> Option<f64> {
    (m.n >= 2).then(|| m.std / (m.n as f64).sqrt())
}

/// One mesh and series.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The mesh.
    pub mesh: Mesh,
    /// The series.
    pub series: Pair,
    /// Runs planned.
    pub planned: usize,
    /// Runs that failed (no measures).
    pub failed: usize,
    /// Mesh size per run: [`facet_edge`] of the run's mean facet area (mm).
    pub h: Moments,
    /// Tets per run.
    pub tets: Moments,
    /// Tensile strength (MPa).
    pub strength: Moments,
    /// Strain at the peak.
    pub strain_at_peak: Moments,
    /// Elastic modulus (GPa).
    pub modulus_gpa: Moments,
    /// Fragments.
    pub fragments: Moments,
    /// Projected crack area over the cross-section.
    pub projected_area_ratio: Moments,
    /// Area-weighted standard deviation of the failed facets' z (mm).
    pub std_z: Moments,
    /// Dissipated energy over the projected crack area (N/mm,
    /// [`Measures::dissipated_per_crack_area`]).
    pub energy_per_area: Moments,
    /// Wall time of the explicit loop per run (s).
    pub loop_seconds: Moments,
}

impl Row {
    /// Runs with results.
    pub fn runs(&self) -> usize {
        self.strength.n
    }

    /// Runs neither done nor failed.
    pub fn missing(&self) -> usize {
        self.planned - self.runs() - self.failed
    }
}

/// The rows: per mesh (coarsest first), the series that ran on it at the
/// study's velocity. `runs` and `records` are in the plan's order.
pub fn rows(study: &ConvergenceStudy, runs: &[Planned], records: &[Option<Record>]) -> Vec<Row> {
    let mut out = Vec::new();
    for mesh in study.meshes() {
        for series in study.series() {
            let mine: Vec<Option<&Record>> = runs
                .iter()
                .zip(records)
                .filter(|(r, _)| r.rate.is_none() && r.mesh == mesh && r.pair == series)
                .map(|(_, rec)| rec.as_ref())
                .collect();
            if mine.is_empty() {
                continue;
            }
            let ms: Vec<&Measures> = mine
                .iter()
                .flatten()
                .filter_map(|r| r.measures.as_ref())
                .collect();
            let of = |f: &dyn Fn(&Measures) -> Option<f64>| {
                Moments::of(&ms.iter().filter_map(|m| f(m)).collect::<Vec<_>>())
            };
            out.push(Row {
                mesh,
                series,
                planned: mine.len(),
                failed: mine.iter().flatten().count() - ms.len(),
                h: of(&|m| Some(facet_edge(m.mean_facet_area))),
                tets: of(&|m| Some(m.tets as f64)),
                strength: of(&|m| Some(m.strength)),
                strain_at_peak: of(&|m| Some(m.strain_at_peak)),
                modulus_gpa: of(&|m| m.modulus.map(|e| e / 1e3)),
                fragments: of(&|m| Some(m.fragments as f64)),
                projected_area_ratio: of(&|m| m.crack.map(|c| c.projected_area_ratio)),
                std_z: of(&|m| m.crack.map(|c| c.std_z)),
                energy_per_area: of(&|m| m.dissipated_per_crack_area()),
                loop_seconds: of(&|m| Some(m.loop_seconds)),
            });
        }
    }
    out
}

/// The row of `series` on `mesh`, if it has runs with results.
pub fn row(rows: &[Row], mesh: Mesh, series: Pair) -> Option<&Row> {
    rows.iter()
        .find(|r| r.mesh == mesh && r.series == series && r.runs() > 0)
}

/// A number, empty if not finite.
fn num(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        String::new()
    }
}

/// Mean and standard error columns (`scale` to the column's unit).
fn mean_se(m: &Moments, scale: f64, digits: usize) -> String {
    let se = standard_error(m).map_or(String::new(), |e| num(e * scale, digits));
    format!("{},{se}", num(m.mean * scale, digits))
}

/// `convergence.csv`: one row per mesh and series; `h_mm` is the
/// equilateral edge of the mean facet area ([`facet_edge`]), `mesher_h_mm`
/// the box mesher's target size; `_se` columns are standard errors of the
/// mean (empty below two runs).
pub fn convergence_csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "mesh,series,mesher_h_mm,h_mm,tets_mean,planned,runs,failed,strength_mean_mpa,strength_se_mpa,\
         strain_at_peak_mean,strain_at_peak_se,modulus_mean_gpa,modulus_se_gpa,fragments_mean,fragments_se,\
         projected_area_ratio_mean,projected_area_ratio_se,std_z_mean_mm,std_z_se_mm,\
         dissipated_per_projected_area_mean_n_per_mm,dissipated_per_projected_area_se_n_per_mm,\
         loop_wall_mean_s,loop_wall_se_s\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.mesh.group(),
            r.series,
            num(r.mesh.mesher_h(), 4),
            num(r.h.mean, 5),
            num(r.tets.mean, 1),
            r.planned,
            r.runs(),
            r.failed,
            mean_se(&r.strength, 1.0, 4),
            mean_se(&r.strain_at_peak, 1.0, 8),
            mean_se(&r.modulus_gpa, 1.0, 4),
            mean_se(&r.fragments, 1.0, 3),
            mean_se(&r.projected_area_ratio, 1.0, 4),
            mean_se(&r.std_z, 1.0, 5),
            mean_se(&r.energy_per_area, 1.0, 6),
            mean_se(&r.loop_seconds, 1.0, 3),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facet_edge_and_standard_error_works() {
        // An equilateral triangle of edge 0.3 mm.
        let area = 3f64.sqrt() / 4.0 * 0.09;
        assert!((facet_edge(area) - 0.3).abs() < 1e-12);
        assert_eq!(standard_error(&Moments::of(&[1.0])), None);
        let se = standard_error(&Moments::of(&[1.0, 2.0, 3.0, 4.0])).unwrap();
        assert!((se - 1.2909944487358056 / 2.0).abs() < 1e-12);
    }

    #[test]
    fn csv_rows_have_every_column_works() {
        let row = Row {
            mesh: Mesh::Fine(0.05),
            series: Pair::PAPER,
            planned: 3,
            failed: 1,
            h: Moments::of(&[0.06, 0.062]),
            tets: Moments::of(&[1e5, 1e5]),
            strength: Moments::of(&[400.0, 410.0]),
            strain_at_peak: Moments::of(&[1.3e-3, 1.32e-3]),
            modulus_gpa: Moments::of(&[300.0, 301.0]),
            fragments: Moments::of(&[2.0, 3.0]),
            projected_area_ratio: Moments::of(&[1.1]),
            std_z: Moments::of(&[]),
            energy_per_area: Moments::of(&[0.05, 0.07]),
            loop_seconds: Moments::of(&[10.0, 12.0]),
        };
        assert_eq!(row.missing(), 0);
        let csv = convergence_csv(&[row]);
        let lines: Vec<&str> = csv.lines().collect();
        let header: Vec<&str> = lines[0].split(',').collect();
        let cells: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(cells.len(), header.len(), "{csv}");
        let col = |name: &str| cells[header.iter().position(|h| *h == name).unwrap()];
        assert_eq!((col("mesh"), col("series")), ("h 0.05", "paper-intrinsic"));
        assert_eq!((col("runs"), col("failed")), ("2", "1"));
        assert_eq!(
            (col("strength_mean_mpa"), col("strength_se_mpa")),
            ("405.0000", "5.0000")
        );
        // One value: a mean without a standard error; none: both empty.
        assert_eq!(
            (col("projected_area_ratio_mean"), col("projected_area_ratio_se")),
            ("1.1000", "")
        );
        assert_eq!((col("std_z_mean_mm"), col("std_z_se_mm")), ("", ""));
        assert_eq!(col("loop_wall_se_s"), "1.000");
    }
}
