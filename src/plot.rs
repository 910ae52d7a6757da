//! Plotting with plotters' SVG backend and a bundled font (DejaVu Sans, see
//! `assets/fonts/DejaVuSans-LICENSE.txt`), so no system font library is needed.

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::path::Path;
use std::sync::Once;
use thiserror::Error;

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// A figure could not be drawn or written.
#[derive(Debug, Error)]
#[error("cannot draw '{path}': {message}")]
pub struct PlotError {
    /// The output file.
    pub path: String,
    /// What went wrong.
    pub message: String,
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y); non-positive values are skipped on log axes.
    pub points: Vec<(f64, f64)>,
}

/// Axis labels and title of a chart.
#[derive(Debug, Clone)]
pub struct Labels<'a> {
    /// Chart title.
    pub title: &'a str,
    /// x-axis label.
    pub x: &'a str,
    /// y-axis label.
    pub y: &'a str,
}

fn ensure_font() {
    REGISTER.call_once(|| {
        // The bundled TTF is valid; registration cannot fail for it.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Okabe–Ito's colour-blind-safe colours with black and grey in place of yellow: eight
/// distinguishable lines, enough for every variant set `stride bench` ships.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(140, 140, 140),
];

/// Writes a log–log line chart with markers and a legend as SVG.
pub fn loglog_svg(path: &Path, labels: &Labels, series: &[Series]) -> Result<(), PlotError> {
    ensure_font();
    let err = |e: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let positive: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .copied()
                .filter(|&(x, y)| x > 0.0 && y > 0.0)
                .collect()
        })
        .collect();
    let all = positive.iter().flatten();
    let (x0, x1) = all
        .clone()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (y0, y1) = all.fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    if x0 > x1 || y0 > y1 {
        return Err(err(&"no positive data to plot"));
    }
    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(labels.title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(
            (x0 / 2.0..x1 * 2.0).log_scale(),
            (y0 / 4.0..y1 * 4.0).log_scale(),
        )
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(|e| err(&e))?;
    for (k, (s, points)) in series.iter().zip(&positive).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|e| err(&e))?
            .label(s.label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
            });
        chart
            .draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
            .map_err(|e| err(&e))?;
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.9))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// One panel of a multi-panel figure: a line chart on linear axes (or a log₁₀ y-axis).
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel title, e.g. `(a) serial`.
    pub title: String,
    /// x-axis label.
    pub x: String,
    /// y-axis label.
    pub y: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic y-axis (non-positive values are skipped).
    pub log_y: bool,
    /// Mark the data points (for sparse data such as a speed grid).
    pub markers: bool,
}

/// Pixel size of one panel.
const PANEL: (u32, u32) = (520, 380);

/// Writes `panels` in a grid of `cols` columns as SVG at `svg` and as PNG next to it (same
/// name, `.png`).
pub fn panels(svg: &Path, title: &str, cols: usize, panels: &[Panel]) -> Result<(), PlotError> {
    ensure_font();
    let err = |path: &Path, message: String| PlotError {
        path: path.display().to_string(),
        message,
    };
    let cols = cols.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (PANEL.0 * cols as u32, PANEL.1 * rows as u32 + 40);
    let root = SVGBackend::new(svg, size).into_drawing_area();
    draw_panels(&root, title, rows, cols, panels).map_err(|m| err(svg, m))?;
    root.present().map_err(|e| err(svg, e.to_string()))?;
    drop(root);
    let png = svg.with_extension("png");
    let root = BitMapBackend::new(&png, size).into_drawing_area();
    draw_panels(&root, title, rows, cols, panels).map_err(|m| err(&png, m))?;
    root.present().map_err(|e| err(&png, e.to_string()))
}

fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    rows: usize,
    cols: usize,
    panels: &[Panel],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| e.to_string())?;
    for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    Ok(())
}

/// The data range with 5% padding (a flat series gets a unit-relative range).
fn padded(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return None;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.05 * lo.abs().max(1e-3)
    };
    Some((lo - pad, hi + pad))
}

/// Where the legend goes: the corner whose box (40% of the width, 35% of the height) the lines
/// cross least, sampled at their points and 16 points per segment (ties go to the first of
/// upper left, upper right, lower right, lower left). When every corner is crossed, the y range
/// grows by 45% at the top and the legend sits upper left in the empty band. Returns the corner
/// and the (possibly raised) top of the y range.
fn legend_place(
    lines: &[Vec<(f64, f64)>],
    x: (f64, f64),
    (y0, y1): (f64, f64),
) -> (SeriesLabelPosition, f64) {
    match emptiest_corner(lines, x, (y0, y1)) {
        (corner, 0) => (corner, y1),
        _ => (SeriesLabelPosition::UpperLeft, y1 + 0.45 * (y1 - y0)),
    }
}

/// The corner whose legend box the lines cross least, with the number of crossings.
fn emptiest_corner(
    lines: &[Vec<(f64, f64)>],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> (SeriesLabelPosition, usize) {
    let (w, h) = (0.4 * (x1 - x0), 0.35 * (y1 - y0));
    let corners = [
        (SeriesLabelPosition::UpperLeft, x0, y1 - h),
        (SeriesLabelPosition::UpperRight, x1 - w, y1 - h),
        (SeriesLabelPosition::LowerRight, x1 - w, y0),
        (SeriesLabelPosition::LowerLeft, x0, y0),
    ];
    let samples = || {
        lines
            .iter()
            .flat_map(|line| {
                line.windows(2).flat_map(|seg| {
                    let ((ax, ay), (bx, by)) = (seg[0], seg[1]);
                    (0..=16).map(move |k| {
                        let t = k as f64 / 16.0;
                        (ax + t * (bx - ax), ay + t * (by - ay))
                    })
                })
            })
            .chain(lines.iter().flatten().copied())
    };
    let crossings = |&(_, cx, cy): &(SeriesLabelPosition, f64, f64)| {
        samples()
            .filter(|&(x, y)| x >= cx && x <= cx + w && y >= cy && y <= cy + h)
            .count()
    };
    let mut best = (corners[0].0.clone(), crossings(&corners[0]));
    for corner in &corners[1..] {
        let count = crossings(corner);
        if count < best.1 {
            best = (corner.0.clone(), count);
        }
    }
    best
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let lines: Vec<Vec<(f64, f64)>> = panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter(|&&(x, y)| x.is_finite() && y.is_finite() && (!panel.log_y || y > 0.0))
                .map(|&(x, y)| (x, if panel.log_y { y.log10() } else { y }))
                .collect()
        })
        .collect();
    let all = || lines.iter().flatten();
    let (Some((x0, x1)), Some((y0, y1))) = (padded(all().map(|p| p.0)), padded(all().map(|p| p.1)))
    else {
        return Err(format!("panel '{}' has no data", panel.title));
    };
    let (legend, y1) = if panel.series.len() > 1 {
        legend_place(&lines, (x0, x1), (y0, y1))
    } else {
        (SeriesLabelPosition::UpperLeft, y1)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    let log_y = panel.log_y;
    let y_format = move |v: &f64| {
        if log_y {
            format!("{:.1e}", 10f64.powf(*v))
        } else {
            format!("{v:.3}")
        }
    };
    chart
        .configure_mesh()
        .x_desc(panel.x.as_str())
        .y_desc(panel.y.as_str())
        .x_label_formatter(&|v| format!("{v:.2}"))
        .y_label_formatter(&y_format)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|x| e(&x))?;
    for (k, (s, points)) in panel.series.iter().zip(&lines).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|x| e(&x))?
            .label(s.label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
            });
        if panel.markers {
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(|x| e(&x))?;
        }
    }
    if panel.series.len() > 1 {
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.9))
            .label_font(("sans-serif", 13))
            .position(legend)
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}
