//! Results people can look at: `stress_strain.csv`, `summary.json`, VTU
//! snapshots with a `.pvd` series for ParaView, and PNG/SVG plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;

use crate::Error;

/// One row of the stress-strain record.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Row {
    /// Step number.
    pub step: u64,
    /// Time (s).
    pub time: f64,
    /// Engineering strain: top displacement / Lz.
    pub strain: f64,
    /// Engineering stress: top reaction / (Lx Ly) (MPa).
    pub stress: f64,
    /// Bottom reaction / (Lx Ly) (MPa); its difference from `stress` shows how dynamic the run is.
    pub bottom_stress: f64,
    /// Cohesive elements with some damage.
    pub damaged: usize,
    /// Cohesive elements failed.
    pub failed: usize,
    /// Energies (N mm), when computed at this row.
    pub energy: Option<EnergyRow>,
}

/// Energy account at one row (N mm).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct EnergyRow {
    /// External work done by the top face.
    pub external: f64,
    /// Strain energy of the tets.
    pub tets: f64,
    /// Recoverable energy of the cohesive elements.
    pub cohesive: f64,
    /// Kinetic energy.
    pub kinetic: f64,
    /// Dissipated energy.
    pub dissipated: f64,
    /// `external - (tets + cohesive + kinetic + dissipated)`, relative to
    /// the largest of those terms seen so far.
    pub balance_error: f64,
    /// Damaged cohesive points in penalty contact (closed normal
    /// opening): where they are, the balance carries the contact's
    /// integration error (docs/theory.md#why-the-rate-study-stops-at-the-post-peak-drop).
    pub damaged_closed: usize,
}

/// The stress-strain record as CSV (energy columns empty where not computed).
pub fn rows_csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "step,time_s,strain,stress_mpa,bottom_stress_mpa,damaged_facets,failed_facets,\
         external_work_nmm,tet_energy_nmm,cohesive_energy_nmm,kinetic_energy_nmm,dissipated_nmm,balance_error,damaged_closed_points\n",
    );
    for r in rows {
        let _ = write!(
            out,
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{},{}",
            r.step, r.time, r.strain, r.stress, r.bottom_stress, r.damaged, r.failed
        );
        match r.energy {
            Some(e) => {
                let _ = writeln!(
                    out,
                    ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{}",
                    e.external,
                    e.tets,
                    e.cohesive,
                    e.kinetic,
                    e.dissipated,
                    e.balance_error,
                    e.damaged_closed
                );
            }
            None => out.push_str(",,,,,,,\n"),
        }
    }
    out
}

/// Writes `text` to `dir/name`, creating `dir`.
pub fn write_text(dir: &Path, name: &str, text: &str) -> Result<PathBuf, Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let path = dir.join(name);
    write_atomic(&path, text.as_bytes())?;
    Ok(path)
}

/// Writes `bytes` to `path` atomically: a temporary file beside it,
/// flushed to disk, then renamed over `path`, so that a killed process
/// leaves either the old file or the new one, never half of one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    use std::io::Write;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let mut file = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
    file.write_all(bytes).map_err(|e| Error::io(&tmp, e))?;
    file.sync_all().map_err(|e| Error::io(&tmp, e))?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// A curve for [`plot_curves`]: label and (x, y) points.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// Axes and title of a plot.
#[derive(Debug, Clone)]
pub struct PlotSpec<'a> {
    /// Title.
    pub title: &'a str,
    /// x label with units.
    pub x_label: &'a str,
    /// y label with units.
    pub y_label: &'a str,
}

static FONT: Once = Once::new();

/// Registers the vendored DejaVu Sans (also used by the study figures) for plotters' `ab_glyph` backend, so
/// PNG text needs no system fonts.
pub fn register_font() {
    FONT.call_once(|| {
        static BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, BYTES);
    });
}

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::io(path, std::io::Error::other(e.to_string()))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    spec: &PlotSpec<'_>,
    curves: &[Curve],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let pts = curves.iter().flat_map(|c| c.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in pts {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
    }
    if !(x1 > x0) {
        (x0, x1) = (0.0, 1.0);
    }
    if !(y1 > y0) {
        (y0, y1) = (0.0, 1.0);
    }
    let pad = 0.05 * (y1 - y0);
    let mut chart = ChartBuilder::on(&root)
        .caption(spec.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(spec.x_label)
        .y_desc(spec.y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, c) in curves.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(c.points.iter().copied(), color.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(c.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    if curves.len() > 1 || curves.iter().any(|c| !c.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Plots `curves` as `stem.png` and `stem.svg` in `dir`.
pub fn plot_curves(dir: &Path, stem: &str, spec: &PlotSpec<'_>, curves: &[Curve]) -> Result<(), Error> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let png = dir.join(format!("{stem}.png"));
    draw(
        BitMapBackend::new(&png, (900, 600)).into_drawing_area(),
        spec,
        curves,
    )
    .map_err(|e| plot_error(&png, e))?;
    let svg = dir.join(format!("{stem}.svg"));
    draw(
        SVGBackend::new(&svg, (900, 600)).into_drawing_area(),
        spec,
        curves,
    )
    .map_err(|e| plot_error(&svg, e))?;
    Ok(())
}

/// Least-squares slope of `stress` against `strain` over the rows up to
/// row `peak_index` (the row at or last before the peak) whose stress
/// lies in `[lo, hi] x peak` (`peak`: the peak stress, MPa, read from
/// every step): the elastic modulus (MPa). `None` if fewer than 3 rows
/// qualify or `peak_index` is past the rows.
pub fn fit_modulus(rows: &[Row], peak_index: usize, peak: f64, lo: f64, hi: f64) -> Option<f64> {
    rows.get(peak_index)?;
    let pts: Vec<(f64, f64)> = rows[..=peak_index]
        .iter()
        .filter(|r| r.stress >= lo * peak && r.stress <= hi * peak)
        .map(|r| (r.strain, r.stress))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_atomic_replaces_whole_and_leaves_no_temporary_works() {
        let dir = std::env::temp_dir().join(format!("hfdem-atomic-{}", std::process::id()));
        let path = write_text(&dir, "summary.json", "{\"a\": 1}").unwrap();
        write_text(&dir, "summary.json", "{\"a\": 2}").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "{\"a\": 2}");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["summary.json"], "no temporary file left");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn fit_modulus_works() {
        let rows: Vec<Row> = (0..=100)
            .map(|i| Row {
                strain: i as f64 * 1e-5,
                stress: 3e5 * i as f64 * 1e-5 + 0.1,
                ..Row::default()
            })
            .collect();
        let e = fit_modulus(&rows, 100, rows[100].stress, 0.1, 0.5).unwrap();
        assert!((e - 3e5).abs() < 1e-6 * 3e5);
        assert!(fit_modulus(&rows[..2], 1, rows[1].stress, 0.1, 0.5).is_none());
    }

    #[test]
    fn plot_writes_png_and_svg_works() {
        let dir = std::env::temp_dir().join(format!("hfdem-plot-{}", std::process::id()));
        let c = Curve {
            label: "a".into(),
            points: vec![(0.0, 0.0), (1.0, 2.0)],
        };
        plot_curves(
            &dir,
            "p",
            &PlotSpec {
                title: "t",
                x_label: "x (-)",
                y_label: "y (MPa)",
            },
            &[c],
        )
        .unwrap();
        assert!(std::fs::metadata(dir.join("p.png")).unwrap().len() > 1000);
        assert!(
            std::fs::read_to_string(dir.join("p.svg"))
                .unwrap()
                .contains("<svg")
        );
        let _ = std::fs::remove_dir_all(dir);
    }
}
