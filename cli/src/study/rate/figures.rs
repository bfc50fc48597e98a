//! The rate study's figures: strength and dynamic increase factor
//! against the strain rate, the mean fragment size against the rate with
//! the rate laws, and the cumulative size distributions at three rates.

use std::path::Path;

use super::table::{MESH_LIMIT, RateRow};
use super::{Geometry, RateStudy};
use crate::Error;
use crate::fragmentation::{Brittle, fit_kimberley, kimberley};
use crate::study::convergence::standard_error;
use crate::study::figures::{Chart, Kind, Series, plot};
use crate::study::record::Record;
use crate::study::spec::RunSpec;
use crate::study::statistics::Moments;

/// DIFs below 1 + this carry no rate effect for the Kimberley fit.
pub const DIF_FLOOR: f64 = 0.02;

/// Points of a law over the rates' range, 12 per decade.
fn curve(rows: &[RateRow], f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let (Some(lo), Some(hi)) = (rows.first(), rows.last()) else {
        return Vec::new();
    };
    let (a, b) = (lo.rate.log10(), hi.rate.log10());
    let n = ((b - a) * 12.0).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| 10f64.powf(a + (b - a) * k as f64 / n as f64))
        .map(|r| (r, f(r)))
        .collect()
}

/// Mean markers, a line through them and ± 1 standard error bars.
fn measured(label: &str, color: usize, points: &[(f64, Moments)]) -> Vec<Series> {
    let means: Vec<(f64, f64)> = points.iter().map(|(x, m)| (*x, m.mean)).collect();
    let bars = points
        .iter()
        .filter_map(|(x, m)| standard_error(m).map(|e| [(*x, m.mean - e), (*x, m.mean + e)]))
        .flatten()
        .collect();
    vec![
        Series {
            label: String::new(),
            color,
            kind: Kind::Line,
            points: means.clone(),
        },
        Series {
            label: label.into(),
            color,
            kind: Kind::Markers,
            points: means,
        },
        Series {
            label: String::new(),
            color,
            kind: Kind::Segments,
            points: bars,
        },
    ]
}

fn line(label: String, color: usize, points: Vec<(f64, f64)>) -> Series {
    Series {
        label,
        color,
        kind: Kind::Line,
        points,
    }
}

/// The Kimberley reference rate fitted to the rows' DIFs.
pub fn kimberley_rate(rows: &[RateRow]) -> Option<f64> {
    let points: Vec<(f64, f64)> = rows.iter().filter_map(|r| Some((r.rate, r.dif?))).collect();
    fit_kimberley(&points, DIF_FLOOR)
}

/// Writes `fig_strength_rate`, `fig_dif_rate`, `fig_fragment_size_rate`
/// and `fig_size_distribution` (PNG and SVG).
pub fn figures(
    dir: &Path,
    study: &RateStudy,
    (rows, cube): (&[RateRow], &[RateRow]),
    specs: &[RunSpec],
    records: &[Option<Record>],
) -> Result<(), Error> {
    let chart = |title, y_label, log_y| Chart {
        title,
        x_label: "strain rate (1/s)",
        y_label,
        log_x: true,
        log_y,
        y_from_zero: !log_y,
        x_range: None,
    };
    let name = study.pair.name();
    let strength: Vec<(f64, Moments)> = rows.iter().map(|r| (r.rate, r.strength)).collect();
    let fit = kimberley_rate(rows);
    let reference = rows.first().map(|r| r.strength.mean);
    let mut s = measured(&format!("{name}: peak stress ± 1 s.e."), 0, &strength);
    if let (Some(rate0), Some(s0)) = (fit, reference) {
        s.push(line(
            format!("Kimberley et al. (2013), fitted rate {rate0:.3e} /s"),
            1,
            curve(rows, |r| s0 * kimberley(r, rate0)),
        ));
    }
    plot(
        dir,
        "fig_strength_rate",
        &chart("Peak stress against strain rate", "peak stress (MPa)", false),
        &s,
    )?;

    let dif: Vec<(f64, f64)> = rows.iter().filter_map(|r| Some((r.rate, r.dif?))).collect();
    let mut d = vec![
        line(String::new(), 0, dif.clone()),
        Series {
            label: format!("{name}: mean peak / mean at the lowest rate"),
            color: 0,
            kind: Kind::Markers,
            points: dif,
        },
    ];
    if let Some(rate0) = fit {
        d.push(line(
            format!("1 + (rate / {rate0:.3e})^(2/3)"),
            1,
            curve(rows, |r| kimberley(r, rate0)),
        ));
    }
    plot(
        dir,
        "fig_dif_rate",
        &chart("Dynamic increase factor", "DIF", true),
        &d,
    )?;

    let m = Brittle::of(&study.ensemble.base);
    let sizes: Vec<(f64, Moments)> = rows
        .iter()
        .filter(|r| r.size.n > 0)
        .map(|r| (r.rate, r.size))
        .collect();
    let mut f = measured(
        &format!("{name}: volume-weighted mean fragment size ± 1 s.e."),
        0,
        &sizes,
    );
    f.push(line("Grady (1988)".into(), 1, curve(rows, |r| m.grady(r))));
    f.push(line(
        "Glenn & Chudnovsky (1986)".into(),
        2,
        curve(rows, |r| m.glenn_chudnovsky(r)),
    ));
    f.push(line(
        "Zhou, Molinari & Ramesh (2006)".into(),
        3,
        curve(rows, |r| m.zhou_molinari_ramesh(r)),
    ));
    let cube_sizes: Vec<(f64, Moments)> = cube
        .iter()
        .filter(|r| r.size.n > 0)
        .map(|r| (r.rate, r.size))
        .collect();
    if !cube_sizes.is_empty() {
        f.extend(measured(
            "cube under expansion: volume-weighted mean size",
            5,
            &cube_sizes,
        ));
    }
    if let Some(e) = cube.first().map(|r| r.element) {
        f.push(line(
            format!("{MESH_LIMIT} cube elements ({:.3} mm)", MESH_LIMIT * e),
            6,
            curve(rows, |_| MESH_LIMIT * e),
        ));
    }
    if let Some(e) = rows.first().map(|r| r.element) {
        f.push(line(
            format!("{MESH_LIMIT} elements ({:.3} mm)", MESH_LIMIT * e),
            4,
            curve(rows, |_| MESH_LIMIT * e),
        ));
    }
    plot(
        dir,
        "fig_fragment_size_rate",
        &chart("Fragment size against strain rate", "fragment size (mm)", true),
        &f,
    )?;

    // Three rates: the lowest, the middle and the highest with sizes.
    let picks: Vec<&RateRow> = match sizes.len() {
        0 => Vec::new(),
        n => {
            let mut k = vec![0, n / 2, n - 1];
            k.dedup();
            k.into_iter()
                .filter_map(|i| rows.iter().find(|r| r.rate == sizes[i].0))
                .collect()
        }
    };
    let mut c = Vec::new();
    let mut picks: Vec<(&RateRow, Geometry)> = picks.into_iter().map(|r| (r, Geometry::Bar)).collect();
    if let Some(r) = cube.iter().rev().find(|r| r.size.n > 0) {
        picks.push((r, Geometry::Cube));
    }
    for (k, (row, geometry)) in picks.iter().enumerate() {
        let group = geometry.group(row.rate);
        let mut pooled: Vec<f64> = specs
            .iter()
            .zip(records)
            .filter(|(s, _)| s.group == group)
            .filter_map(|(_, r)| r.as_ref()?.measures.as_ref()?.fragment_sizes.clone())
            .flatten()
            .collect();
        pooled.sort_by(|a, b| b.total_cmp(a));
        let n = pooled.len() as f64;
        let points = pooled
            .iter()
            .enumerate()
            .map(|(i, s)| (*s, (i + 1) as f64 / n))
            .collect();
        c.push(Series {
            label: format!(
                "{} /s ({} fragments, {} runs)",
                row.rate,
                pooled.len(),
                row.size.n
            ),
            color: k,
            kind: Kind::Line,
            points,
        });
    }
    let size_chart = Chart {
        title: "Cumulative fragment size distribution",
        x_label: "equivalent size s (mm)",
        y_label: "fraction of fragments of size >= s",
        log_x: true,
        log_y: true,
        y_from_zero: false,
        x_range: None,
    };
    plot(dir, "fig_size_distribution", &size_chart, &c)
}
