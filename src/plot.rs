//! Plotting with plotters' SVG backend and a bundled font (DejaVu Sans, see
//! `assets/fonts/DejaVuSans-LICENSE.txt`), so no system font library is needed.

use plotters::coord::ranged1d::{BoldPoints, DefaultFormatting, KeyPointHint, LightPoints, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::ops::Range;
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

/// How an axis of a panel is scaled and where its ticks go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Axis {
    /// Linear with plotters' own ticks, labelled with two decimals on x and three on y; the y
    /// axis is log₁₀ when the panel says `log_y` (labels `1.0e2`). The look of [`panels`].
    #[default]
    Auto,
    /// Linear with ticks at whole numbers, every 1, 2, 5, 10, 20, … so that at most
    /// [`MAX_TICKS`] are labelled (a log₂ ratio of a performance profile); an axis shorter
    /// than two units is ticked at halves or quarters.
    Integers,
    /// Logarithmic (base 10) with ticks at the powers of ten, labelled as plain numbers
    /// (`0.1`, `1`, `10`, `1000`; `1e5` beyond), and at 2 and 5 times them when fewer than three
    /// powers of ten lie on the axis; light lines at the other integer multiples. The axis
    /// starts at the largest of 1, 2 or 5 times a power of ten at or below the smallest positive
    /// value, and non-positive values are drawn there (a data profile starts at κ = 0).
    Log10,
    /// A fraction: from 0 to 1 (wider only if the data leave it), ticks every 0.1 labelled
    /// with one decimal.
    Fraction,
}

/// The scales of a panel's two axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Axes {
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
}

/// The most labelled ticks an [`Axis::Integers`] axis gets.
pub const MAX_TICKS: usize = 10;

/// Pixel size of one panel.
const PANEL: (u32, u32) = (520, 380);

/// Writes `panels` in a grid of `cols` columns as SVG at `svg` and as PNG next to it (same
/// name, `.png`), every axis [`Axis::Auto`].
pub fn panels(svg: &Path, title: &str, cols: usize, panels: &[Panel]) -> Result<(), PlotError> {
    let scaled: Vec<(&Panel, Axes)> = panels.iter().map(|p| (p, Axes::default())).collect();
    figure(svg, title, cols, &scaled)
}

/// Writes `panels`, each with the scales of its axes, in a grid of `cols` columns as SVG at
/// `svg` and as PNG next to it (same name, `.png`).
pub fn figure(
    svg: &Path,
    title: &str,
    cols: usize,
    panels: &[(&Panel, Axes)],
) -> Result<(), PlotError> {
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
    panels: &[(&Panel, Axes)],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| e.to_string())?;
    for (area, (panel, axes)) in body.split_evenly((rows, cols)).iter().zip(panels) {
        draw_panel(area, panel, *axes)?;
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

/// The legend's box as fractions of a panel's plotting area (about 436 × 290 pixels): 18
/// pixels a line and 8 a character of the longest label (13-pixel DejaVu Sans), its line
/// sample and the margins, at least a tenth and at most 60% of either side.
fn legend_box(series: &[Series]) -> (f64, f64) {
    let chars = series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let width = (8.0 * chars as f64 + 60.0) / 436.0;
    let height = (18.0 * series.len() as f64 + 24.0) / 290.0;
    (width.clamp(0.1, 0.6), height.clamp(0.1, 0.6))
}

/// Where the legend goes: the corner whose box (`size`, fractions of the width and height) the
/// lines cross least, sampled at their points and 16 points per segment (ties go to the first
/// of upper left, upper right, lower right, lower left). When every corner is crossed, the y
/// range grows at the top by a band a little higher than the box and the legend sits upper
/// left in it. Returns the corner and the (possibly raised) top of the y range.
fn legend_place(
    lines: &[Vec<(f64, f64)>],
    x: (f64, f64),
    (y0, y1): (f64, f64),
    size: (f64, f64),
) -> (SeriesLabelPosition, f64) {
    match emptiest_corner(lines, x, (y0, y1), size) {
        (corner, 0) => (corner, y1),
        _ => {
            let band = (size.1 + 0.04).min(0.6);
            (
                SeriesLabelPosition::UpperLeft,
                y1 + band / (1.0 - band) * (y1 - y0),
            )
        }
    }
}

/// The corner whose legend box the lines cross least, with the number of crossings.
fn emptiest_corner(
    lines: &[Vec<(f64, f64)>],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (width, height): (f64, f64),
) -> (SeriesLabelPosition, usize) {
    let (w, h) = (width * (x1 - x0), height * (y1 - y0));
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

/// An axis ready to draw: where its values go, its range and its ticks.
struct Scale {
    axis: Axis,
    /// Values are drawn at their log₁₀.
    log: bool,
    /// The drawn range (in log₁₀ units when `log`).
    range: (f64, f64),
}

impl Scale {
    /// The scale of `axis` for `values` (finite; positive ones only when `log_y` asks an
    /// [`Axis::Auto`] axis for log₁₀); `None` when there is nothing to draw.
    fn new(axis: Axis, values: &[f64], log_y: bool) -> Option<Self> {
        let log = matches!(axis, Axis::Log10) || (axis == Axis::Auto && log_y);
        let range = match axis {
            Axis::Auto if log => padded(values.iter().map(|v| v.log10()))?,
            Axis::Auto | Axis::Integers => padded(values.iter().copied())?,
            Axis::Log10 => {
                let positive: Vec<f64> = values.iter().copied().filter(|&v| v > 0.0).collect();
                let (_, hi) = padded(positive.iter().map(|v| v.log10()))?;
                let smallest = positive.iter().copied().fold(f64::INFINITY, f64::min);
                let lo = round_down_125(smallest).log10();
                (lo, hi.max(lo + 0.3))
            }
            Axis::Fraction => {
                let (lo, hi) = padded(values.iter().copied())?;
                (lo.min(-0.03), hi.max(1.03))
            }
        };
        Some(Self { axis, log, range })
    }

    /// Where `v` is drawn.
    fn at(&self, v: f64) -> f64 {
        match (self.log, v > 0.0) {
            (false, _) => v,
            (true, true) => v.log10(),
            (true, false) => self.range.0,
        }
    }

    /// The coordinate with its bold (labelled) and light ticks over `range` (the drawn range,
    /// which the legend may have raised above `self.range`).
    fn coordinate(&self, (lo, hi): (f64, f64)) -> Ticked {
        let (bold, light) = match self.axis {
            Axis::Auto => {
                // plotters' own choice, as its mesh makes it for a plain range.
                let plain = RangedCoordf64::from(lo..hi);
                (
                    plain.key_points(BoldPoints(11)),
                    plain.key_points(LightPoints::new(11, 110)),
                )
            }
            Axis::Integers => integer_ticks(lo, hi),
            Axis::Log10 => decade_ticks(lo, hi),
            Axis::Fraction => ((0..=10).map(|k| f64::from(k) / 10.0).collect(), Vec::new()),
        };
        Ticked {
            inner: RangedCoordf64::from(lo..hi),
            bold,
            light,
        }
    }

    /// The tick label of the drawn coordinate `v`.
    fn label(&self, v: f64, is_x: bool) -> String {
        match self.axis {
            Axis::Auto if self.log => format!("{:.1e}", 10f64.powf(v)),
            Axis::Auto => {
                // Two decimals on x and three on y, more when the range is too narrow for them
                // to tell its ticks apart.
                let (lo, hi) = self.range;
                let needed = (-(hi - lo).log10()).ceil() + 1.0;
                let least = if is_x { 2 } else { 3 };
                let decimals = (needed.clamp(0.0, 12.0) as usize).max(least);
                format!("{v:.decimals$}")
            }
            // Shortest form: `3`, and `0.5` or `0.25` on a short axis.
            Axis::Integers => format!("{v}"),
            Axis::Log10 => plain_number(10f64.powf(v)),
            Axis::Fraction => format!("{v:.1}"),
        }
    }
}

/// A linear `f64` coordinate with chosen bold (labelled) and light ticks. (plotters'
/// `WithKeyPoints` over an `f64` range has no value formatter, so its mesh cannot be labelled.)
struct Ticked {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

/// Ticks at whole numbers in [lo, hi]: every 1, 2, 5, 10, 20, … (the first step with at most
/// [`MAX_TICKS`] of them), light lines at the whole numbers between when the step is larger.
/// A range holding fewer than three whole numbers is ticked every 0.5 (or 0.25) instead, so
/// that a short axis still has three labels.
fn integer_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let within = |step: f64| {
        let (first, last) = ((lo / step).ceil(), (hi / step).floor());
        (first as i64..=last as i64)
            .map(|k| k as f64 * step)
            .collect::<Vec<f64>>()
    };
    if within(1.0).len() < 3 {
        let step = if within(0.5).len() >= 3 { 0.5 } else { 0.25 };
        return (within(step), Vec::new());
    }
    // 1, 2, 5 times 10^0 … 10^300: a finite range finds its step.
    let step = (0..900)
        .map(|k| [1.0, 2.0, 5.0][k % 3] * 10f64.powi(k as i32 / 3))
        .find(|&step| within(step).len() <= MAX_TICKS)
        .unwrap_or(f64::MAX);
    let light = if step > 1.0 && (hi - lo) <= 100.0 {
        within(1.0)
    } else {
        Vec::new()
    };
    (within(step), light)
}

/// Ticks on a log₁₀ axis over [lo, hi] (in log₁₀ units): at the powers of ten, or at 1, 2 and
/// 5 times them when fewer than three powers lie in the range; light lines at the other
/// integer multiples of the powers of ten.
fn decade_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let multiples = |factors: &[f64]| -> Vec<f64> {
        (lo.floor() as i32..=hi.ceil() as i32)
            .flat_map(|k| factors.iter().map(move |&m| (m * 10f64.powi(k)).log10()))
            .filter(|&v| v >= lo - 1e-9 && v <= hi + 1e-9)
            .collect()
    };
    let decades = multiples(&[1.0]);
    let bold = if decades.len() >= 3 {
        decades
    } else {
        multiples(&[1.0, 2.0, 5.0])
    };
    let all = multiples(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    let light = all
        .into_iter()
        .filter(|v| !bold.iter().any(|b| (b - v).abs() < 1e-9))
        .collect();
    (bold, light)
}

/// The largest of 1, 2 and 5 times a power of ten that is at most `x` (> 0): where a log axis
/// starts.
fn round_down_125(x: f64) -> f64 {
    let power = 10f64.powf((x.log10() + 1e-9).floor());
    let factor = [5.0, 2.0, 1.0]
        .into_iter()
        .find(|&m| m * power <= x * (1.0 + 1e-9))
        .unwrap_or(1.0);
    factor * power
}

/// `x` (a tick on a log axis, 1, 2 or 5 times a power of ten up to rounding) as a plain
/// decimal from 0.001 to 99999 (`0.02`, `5`, `1000`) and as `1e5`-style beyond.
fn plain_number(x: f64) -> String {
    let magnitude = (x.log10() + 1e-9).floor();
    if (-3.0..5.0).contains(&magnitude) {
        let decimals = (-magnitude).max(0.0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.0e}")
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    axes: Axes,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let auto_log_y = panel.log_y && axes.y == Axis::Auto;
    let kept: Vec<Vec<(f64, f64)>> = panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .copied()
                .filter(|&(x, y)| x.is_finite() && y.is_finite() && (!auto_log_y || y > 0.0))
                .collect()
        })
        .collect();
    let values = |pick: fn(&(f64, f64)) -> f64| kept.iter().flatten().map(pick).collect::<Vec<_>>();
    let (Some(sx), Some(sy)) = (
        Scale::new(axes.x, &values(|p| p.0), false),
        Scale::new(axes.y, &values(|p| p.1), panel.log_y),
    ) else {
        return Err(format!("panel '{}' has no data", panel.title));
    };
    let lines: Vec<Vec<(f64, f64)>> = kept
        .iter()
        .map(|line| line.iter().map(|&(x, y)| (sx.at(x), sy.at(y))).collect())
        .collect();
    let (x0, x1) = sx.range;
    let (y0, y1) = sy.range;
    let (legend, y1) = if panel.series.len() > 1 {
        legend_place(&lines, (x0, x1), (y0, y1), legend_box(&panel.series))
    } else {
        (SeriesLabelPosition::UpperLeft, y1)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(sx.coordinate((x0, x1)), sy.coordinate((y0, y1)))
        .map_err(|x| e(&x))?;
    let x_format = |v: &f64| sx.label(*v, true);
    let y_format = |v: &f64| sy.label(*v, false);
    chart
        .configure_mesh()
        .x_desc(panel.x.as_str())
        .y_desc(panel.y.as_str())
        .x_label_formatter(&x_format)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_ticks_are_whole_and_at_most_max_ticks() {
        let (bold, light) = integer_ticks(-0.7, 14.4);
        assert_eq!(bold, [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]);
        assert_eq!(light.len(), 15);
        let (bold, light) = integer_ticks(-0.2, 4.5);
        assert_eq!(bold, [0.0, 1.0, 2.0, 3.0, 4.0]);
        assert!(light.is_empty());
        assert!(integer_ticks(0.0, 1234.0).0.len() <= MAX_TICKS);
        // Short axes: halves, then quarters.
        assert_eq!(integer_ticks(-0.06, 1.2).0, [0.0, 0.5, 1.0]);
        assert_eq!(integer_ticks(-0.02, 0.6).0, [0.0, 0.25, 0.5]);
        let labels: Vec<String> = [0.0, 0.25, 2.0, 14.0]
            .iter()
            .map(|v| format!("{v}"))
            .collect();
        assert_eq!(labels, ["0", "0.25", "2", "14"]);
    }

    #[test]
    fn decade_ticks_read_as_plain_numbers() {
        let (bold, _) = decade_ticks(-1.0, 3.1);
        let labels: Vec<String> = bold.iter().map(|&v| plain_number(10f64.powf(v))).collect();
        assert_eq!(labels, ["0.1", "1", "10", "100", "1000"]);
        // Less than two decades: 1, 2 and 5 times the powers.
        let (bold, light) = decade_ticks(0.0, 1.5);
        let labels: Vec<String> = bold.iter().map(|&v| plain_number(10f64.powf(v))).collect();
        assert_eq!(labels, ["1", "2", "5", "10", "20"]);
        assert!(light.iter().any(|&v| (v - 3f64.log10()).abs() < 1e-12));
        assert_eq!(plain_number(1e6), "1e6");
        for (x, start) in [
            (0.55, 0.5),
            (1.0, 1.0),
            (3.0, 2.0),
            (0.012, 0.01),
            (700.0, 500.0),
        ] {
            assert!((round_down_125(x) / start - 1.0).abs() < 1e-12, "{x}");
        }
        assert_eq!(plain_number(0.02), "0.02");
    }
}
