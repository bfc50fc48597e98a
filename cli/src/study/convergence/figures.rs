//! The convergence figures: mean strength and mean modulus against the
//! mesh size h on a log axis, one line per series, error bars of one
//! standard error.

use std::path::Path;

use super::plan::Pair;
use super::table::{Row, standard_error};
use crate::Error;
use crate::study::figures::{Chart, Kind, Series, plot};
use crate::study::statistics::Moments;

/// Relative x offset between neighbouring series (so that their error
/// bars do not hide each other): 1.5 % of h.
const OFFSET: f64 = 0.015;

/// A row's moments of one measure.
pub type Measure = fn(&Row) -> &Moments;

/// The lines of one measure: per series its means against h (coarsest
/// first), hollow markers, and ± 1 standard error bars.
pub fn lines(series: &[Pair], rows: &[Row], measure: Measure) -> Vec<Series> {
    let mut out = Vec::new();
    let centre = (series.len() as f64 - 1.0) / 2.0;
    for (k, &s) in series.iter().enumerate() {
        let shift = 1.0 + OFFSET * (k as f64 - centre);
        let points: Vec<(f64, &Moments)> = rows
            .iter()
            .filter(|r| r.series == s && measure(r).n > 0 && r.h.n > 0)
            .map(|r| (r.h.mean * shift, measure(r)))
            .collect();
        if points.is_empty() {
            continue;
        }
        let means: Vec<(f64, f64)> = points.iter().map(|(x, m)| (*x, m.mean)).collect();
        let bars: Vec<(f64, f64)> = points
            .iter()
            .filter_map(|(x, m)| {
                let e = standard_error(m)?;
                Some([(*x, m.mean - e), (*x, m.mean + e)])
            })
            .flatten()
            .collect();
        out.push(Series {
            label: String::new(),
            color: k,
            kind: Kind::Line,
            points: means.clone(),
        });
        out.push(Series {
            label: s.name(),
            color: k,
            kind: Kind::Hollow,
            points: means,
        });
        out.push(Series {
            label: String::new(),
            color: k,
            kind: Kind::Segments,
            points: bars,
        });
    }
    out
}

/// `fig_strength_h` and `fig_modulus_h` (PNG and SVG).
pub fn figures(dir: &Path, series: &[Pair], rows: &[Row]) -> Result<(), Error> {
    let panels: [(&str, &str, &str, Measure); 2] = [
        ("fig_strength_h", "tensile strength", "MPa", |r| &r.strength),
        ("fig_modulus_h", "elastic modulus", "GPa", |r| &r.modulus_gpa),
    ];
    for (stem, what, unit, measure) in panels {
        let title = format!("{what} against mesh size (mean ± 1 standard error)");
        let y = format!("{what} ({unit})");
        plot(
            dir,
            stem,
            &Chart {
                title: &title,
                x_label: "h: equilateral edge of the mean facet area (mm, log; series offset by 1.5 % for legibility)",
                y_label: &y,
                log_x: true,
                log_y: false,
                y_from_zero: false,
                x_range: None,
            },
            &lines(series, rows, measure),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::convergence::plan::{Law, Mesh, Model};

    fn row(series: Pair, h: f64, strength: &[f64]) -> Row {
        let none = Moments::of(&[]);
        Row {
            mesh: Mesh::Fine(h),
            series,
            planned: strength.len(),
            failed: 0,
            h: Moments::of(&vec![h; strength.len()]),
            tets: none,
            strength: Moments::of(strength),
            strain_at_peak: none,
            modulus_gpa: none,
            fragments: none,
            projected_area_ratio: none,
            std_z: none,
            energy_per_area: none,
            loop_seconds: none,
        }
    }

    #[test]
    fn lines_carry_means_and_standard_error_bars_works() {
        let best = Pair {
            model: Model::Flaws,
            law: Law::Extrinsic,
        };
        let rows = [
            row(Pair::PAPER, 0.2, &[400.0, 410.0]),
            row(Pair::PAPER, 0.1, &[390.0]),
            row(best, 0.2, &[420.0, 424.0]),
        ];
        let l = lines(&[Pair::PAPER, best], &rows, |r| &r.strength);
        assert_eq!(l.len(), 6);
        assert_eq!(l[1].label, "paper-intrinsic");
        // The paper's series sits 0.75 % left of h, the best pair 0.75 % right.
        assert!((l[1].points[0].0 - 0.2 * 0.9925).abs() < 1e-12);
        assert!((l[4].points[0].0 - 0.2 * 1.0075).abs() < 1e-12);
        assert_eq!(l[1].points[1].1, 390.0);
        // One bar (two points) for the mesh with two runs, none for one run.
        assert_eq!(l[2].points.len(), 2);
        assert!((l[2].points[1].1 - 410.0).abs() < 1e-9, "{:?}", l[2].points);
        let no_modulus = lines(&[Pair::PAPER], &rows, |r| &r.modulus_gpa);
        assert!(no_modulus.is_empty());
    }
}
