//! The studies' figures: x-y charts of lines, markers, error bars and
//! histogram bars, optionally on log axes, as PNG and SVG (plotters, with
//! the vendored DejaVu Sans so PNG text needs no system fonts), and the
//! Eq. (8) strength histogram of Figures 2 and 5 ([`strength_histogram`],
//! also drawn by `hfdem strengths --plot`).

use std::path::Path;

use plotters::prelude::*;

use crate::Error;
use crate::strength_stats::StrengthStats;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A polyline through the points.
    Line,
    /// A filled circle at each point.
    Markers,
    /// A hollow circle at each point.
    Hollow,
    /// Consecutive point pairs joined: error bars, whiskers.
    Segments,
    /// Histogram bars from y = 0, each point the bar's centre, of this width in x units.
    Bars(f64),
}

/// One series of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: not in the legend).
    pub label: String,
    /// Colour index into the palette (the same index is the same colour).
    pub color: usize,
    /// How it is drawn.
    pub kind: Kind,
    /// Points (x, y) in data units.
    pub points: Vec<(f64, f64)>,
}

/// Title, axis labels with units, and log axes.
#[derive(Debug, Clone, Copy)]
pub struct Chart<'a> {
    /// Title.
    pub title: &'a str,
    /// x label with units.
    pub x_label: &'a str,
    /// y label with units.
    pub y_label: &'a str,
    /// Log x axis (points with x <= 0 are dropped).
    pub log_x: bool,
    /// Log y axis (points with y <= 0 are dropped).
    pub log_y: bool,
    /// Start the y axis at 0 (histograms, strengths).
    pub y_from_zero: bool,
    /// Fixed x range in data units (default: from the data).
    pub x_range: Option<(f64, f64)>,
}

/// The palette: distinct colours for up to 10 series, then Palette99.
pub fn color(k: usize) -> RGBAColor {
    const C: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    match C.get(k) {
        Some((r, g, b)) => RGBColor(*r, *g, *b).to_rgba(),
        None => Palette99::pick(k).to_rgba(),
    }
}

fn transform(chart: &Chart<'_>, (x, y): (f64, f64)) -> Option<(f64, f64)> {
    let x = if chart.log_x {
        (x > 0.0).then(|| x.log10())?
    } else {
        x
    };
    let y = if chart.log_y {
        (y > 0.0).then(|| y.log10())?
    } else {
        y
    };
    (x.is_finite() && y.is_finite()).then_some((x, y))
}

/// Tick label of `v`; on a linear axis spanning `span`, with enough
/// decimals to tell ticks about `span / 10` apart.
fn tick(log: bool, span: f64, v: f64) -> String {
    let v = if log { 10f64.powf(v) } else { v };
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let decimals = if log {
        if a >= 100.0 || a == 0.0 {
            0
        } else if a >= 1.0 {
            2
        } else {
            4
        }
    } else {
        let step = span.abs() / 10.0;
        if step > 0.0 && step.is_finite() {
            (-step.log10()).ceil().clamp(0.0, 6.0) as usize
        } else {
            0
        }
    };
    let text = format!("{v:.decimals$}");
    if decimals > 0 && log {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The corner for the legend: the one whose box (40 % of the width, 40 %
/// of the height) holds the fewest data points, upper left on a tie.
fn legend_corner(data: &[Vec<(f64, f64)>], x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::LowerLeft, false, false),
        (SeriesLabelPosition::LowerRight, true, false),
    ];
    let inside = |v: f64, (lo, hi): (f64, f64), high: bool| {
        let t = (v - lo) / (hi - lo);
        if high { t > 0.6 } else { t < 0.4 }
    };
    let count = |right: bool, top: bool| {
        data.iter()
            .flatten()
            .filter(|(px, py)| inside(*px, x, right) && inside(*py, y, top))
            .count()
    };
    corners
        .into_iter()
        .map(|(pos, right, top)| (count(right, top), pos))
        .min_by_key(|(n, _)| *n)
        .map_or(SeriesLabelPosition::UpperLeft, |(_, pos)| pos)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart<'_>,
    series: &[Series],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| s.points.iter().filter_map(|p| transform(chart, *p)).collect())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (s, pts) in series.iter().zip(&data) {
        let half = match s.kind {
            Kind::Bars(w) if !chart.log_x => 0.5 * w,
            _ => 0.0,
        };
        for (x, y) in pts {
            x0 = x0.min(x - half);
            x1 = x1.max(x + half);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
    }
    if chart.y_from_zero && !chart.log_y {
        y0 = y0.min(0.0);
    }
    if !(x1 > x0) {
        (x0, x1) = if x0.is_finite() {
            (x0 - 0.5, x0 + 0.5)
        } else {
            (0.0, 1.0)
        };
    }
    if !(y1 > y0) {
        (y0, y1) = if y0.is_finite() {
            (y0 - 0.5, y0 + 0.5)
        } else {
            (0.0, 1.0)
        };
    }
    let mut xpad = 0.04 * (x1 - x0);
    if let Some(r) = chart
        .x_range
        .and_then(|(a, b)| Some((transform(chart, (a, 1.0))?.0, transform(chart, (b, 1.0))?.0)))
    {
        (x0, x1, xpad) = (r.0, r.1, 0.0);
    }
    let ypad = 0.06 * (y1 - y0);
    let ylo = if chart.y_from_zero && !chart.log_y && y0 >= 0.0 {
        0.0
    } else {
        y0 - ypad
    };
    let mut ctx = ChartBuilder::on(&root)
        .caption(chart.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d((x0 - xpad)..(x1 + xpad), ylo..(y1 + ypad))
        .map_err(|e| e.to_string())?;
    let (lx, ly) = (chart.log_x, chart.log_y);
    let (sx, sy) = (x1 + xpad - (x0 - xpad), y1 + ypad - ylo);
    let fx = move |v: &f64| tick(lx, sx, *v);
    let fy = move |v: &f64| tick(ly, sy, *v);
    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    let corner = legend_corner(&data, (x0 - xpad, x1 + xpad), (ylo, y1 + ypad));
    let mut legend = false;
    for (s, pts) in series.iter().zip(data) {
        let c = color(s.color);
        let drawn = match s.kind {
            Kind::Line => ctx.draw_series(LineSeries::new(pts, c.stroke_width(2))),
            Kind::Markers => ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, c.filled()))),
            Kind::Hollow => ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, 5, c.stroke_width(2)))),
            Kind::Segments => ctx.draw_series(
                pts.chunks(2)
                    .filter(|p| p.len() == 2)
                    .map(|p| PathElement::new(vec![p[0], p[1]], c.stroke_width(2))),
            ),
            Kind::Bars(w) => {
                ctx.draw_series(pts.into_iter().map(|(x, y)| {
                    Rectangle::new([(x - 0.5 * w, 0.0), (x + 0.5 * w, y)], c.mix(0.45).filled())
                }))
            }
        }
        .map_err(|e| e.to_string())?;
        if !s.label.is_empty() {
            legend = true;
            let kind = s.kind;
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                    match kind {
                        Kind::Line | Kind::Segments => {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)).into_dyn()
                        }
                        Kind::Markers => Circle::new((x + 10, y), 4, c.filled()).into_dyn(),
                        Kind::Hollow => Circle::new((x + 10, y), 5, c.stroke_width(2)).into_dyn(),
                        Kind::Bars(_) => {
                            Rectangle::new([(x, y - 5), (x + 20, y + 5)], c.mix(0.45).filled()).into_dyn()
                        }
                    }
                });
        }
    }
    if legend {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(corner)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Draws `series` as `dir/stem.png` and `dir/stem.svg`.
pub fn plot(dir: &Path, stem: &str, chart: &Chart<'_>, series: &[Series]) -> Result<(), Error> {
    crate::output::register_font();
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let fail = |p: &Path, e: String| Error::io(p, std::io::Error::other(e));
    let png = dir.join(format!("{stem}.png"));
    draw(
        BitMapBackend::new(&png, (960, 640)).into_drawing_area(),
        chart,
        series,
    )
    .map_err(|e| fail(&png, e))?;
    let svg = dir.join(format!("{stem}.svg"));
    draw(
        SVGBackend::new(&svg, (960, 640)).into_drawing_area(),
        chart,
        series,
    )
    .map_err(|e| fail(&svg, e))?;
    Ok(())
}

/// Mean marker and mean ± one standard deviation bar per x of a sample
/// `(x, values)`: the "mean and spread" series of Figures 3b and 6b.
pub fn mean_and_spread(label: &str, color: usize, groups: &[(f64, Vec<f64>)]) -> [Series; 3] {
    let mut mean = Vec::new();
    let mut bars = Vec::new();
    for (x, v) in groups {
        if v.is_empty() {
            continue;
        }
        let m = super::statistics::Moments::of(v);
        mean.push((*x, m.mean));
        bars.push((*x, m.mean - m.std));
        bars.push((*x, m.mean + m.std));
    }
    [
        Series {
            label: String::new(),
            color,
            kind: Kind::Line,
            points: mean.clone(),
        },
        Series {
            label: format!("{label} mean ± 1 std"),
            color,
            kind: Kind::Hollow,
            points: mean,
        },
        Series {
            label: String::new(),
            color,
            kind: Kind::Segments,
            points: bars,
        },
    ]
}

/// Figures 2 and 5: the histogram of a Monte Carlo sample of Eq. (8)
/// strengths against the Eq. (8) density, as `dir/stem.png` and `.svg`.
pub fn strength_histogram(dir: &Path, stem: &str, title: &str, stats: &StrengthStats) -> Result<(), Error> {
    let width = stats.histogram.first().map_or(1.0, |h| h[1] - h[0]);
    let bars = Series {
        label: format!(
            "Monte Carlo, {} samples ({:.2} % below {} MPa)",
            stats.samples,
            100.0 * stats.fraction_below,
            stats.threshold_mpa
        ),
        color: 1,
        kind: Kind::Bars(width),
        points: stats
            .histogram
            .iter()
            .map(|h| (0.5 * (h[0] + h[1]), h[2]))
            .collect(),
    };
    let density = Series {
        label: "Eq. (8) density".into(),
        color: 2,
        kind: Kind::Line,
        points: stats
            .histogram
            .iter()
            .map(|h| (0.5 * (h[0] + h[1]), h[3]))
            .collect(),
    };
    plot(
        dir,
        stem,
        &Chart {
            title,
            x_label: "facet strength (MPa)",
            y_label: "probability density (1/MPa)",
            log_x: false,
            log_y: false,
            y_from_zero: true,
            x_range: None,
        },
        &[bars, density],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_tell_close_values_apart_works() {
        assert_eq!(tick(false, 440.0, 200.0), "200");
        assert_eq!(tick(false, 1.5, 0.5), "0.5");
        assert_eq!(tick(false, 1.2, 306.4), "306.4");
        assert_eq!(tick(false, 0.6, 306.4), "306.40");
        assert_ne!(tick(false, 1.2, 306.2), tick(false, 1.2, 306.4));
        assert_eq!(tick(true, 2.0, 2.0), "100");
        assert_eq!(tick(true, 2.0, -2.0), "0.01");
    }

    #[test]
    fn legend_goes_to_the_emptiest_corner_works() {
        let upper_left = vec![vec![(0.1, 0.9), (0.2, 0.8), (0.9, 0.9), (0.9, 0.1)]];
        let c = legend_corner(&upper_left, (0.0, 1.0), (0.0, 1.0));
        assert!(matches!(c, SeriesLabelPosition::LowerLeft), "{c:?}");
        let c = legend_corner(&[vec![(0.5, 0.5)]], (0.0, 1.0), (0.0, 1.0));
        assert!(matches!(c, SeriesLabelPosition::UpperLeft), "{c:?}");
    }

    #[test]
    fn plot_log_axes_and_bars_works() {
        let dir = std::env::temp_dir().join(format!("hfdem-figures-{}", std::process::id()));
        let series = [
            Series {
                label: "bars".into(),
                color: 0,
                kind: Kind::Bars(0.5),
                points: vec![(1.0, 2.0), (1.5, 3.0)],
            },
            Series {
                label: "line".into(),
                color: 1,
                kind: Kind::Line,
                points: vec![(1.0, 1.0), (2.0, 4.0)],
            },
        ];
        let chart = Chart {
            title: "t",
            x_label: "x (mm)",
            y_label: "y (MPa)",
            log_x: false,
            log_y: false,
            y_from_zero: true,
            x_range: None,
        };
        plot(&dir, "bars", &chart, &series).unwrap();
        plot(
            &dir,
            "log",
            &Chart {
                log_x: true,
                log_y: true,
                ..chart
            },
            &series[1..],
        )
        .unwrap();
        for f in ["bars.png", "bars.svg", "log.png", "log.svg"] {
            assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 500, "{f}");
        }
        let _ = std::fs::remove_dir_all(dir);
    }
}
