//! PNG and SVG line plots (plotters, with a vendored DejaVu Sans font so that no system font
//! configuration is needed). A [`Figure`] is a column of [`Panel`]s; each is drawn into both a
//! `.png` and a `.svg`, written atomically.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Error, Result};
use crate::output::atomic;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The vendored font is valid: registering it cannot fail at run time.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Number of time buckets a history is reduced to (two points each: minimum and maximum).
pub const HISTORY_BUCKETS: usize = 1500;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// Filled circles at the points.
    Markers,
    /// A solid line with filled circles at the points.
    LineMarkers,
    /// Shaded spans of the x axis, the whole height of the panel: `x` holds the spans' ends
    /// in pairs (`[lo0, hi0, lo1, hi1, ...]`); `y` is not used (e.g. a track's stop bands).
    Spans,
    /// Vertical lines the whole height of the panel at the `x` values; `y` is not used (e.g.
    /// band edges).
    Verticals,
}

impl Style {
    /// Whether the series is drawn from its points (a line or markers), not across the
    /// whole panel (spans, verticals): only curves set the axis ranges.
    pub fn is_curve(self) -> bool {
        !matches!(self, Style::Spans | Style::Verticals)
    }
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (non-finite values are skipped).
    pub y: Vec<f64>,
    /// Line or markers.
    pub style: Style,
    /// Index into the colour cycle; `None`: the series' position in its panel. Set it to keep
    /// one colour per object (e.g. per probe) across panels that do not draw every object.
    pub colour: Option<usize>,
    /// Line width [px]; `None`: 2 px (1 px for a line denser than half the pixels across).
    pub width: Option<u32>,
    /// A dashed line (so that a curve drawn over another leaves it visible).
    pub dashed: bool,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style: Style::Line,
            colour: None,
            width: None,
            dashed: false,
        }
    }
    /// A line with markers at the points.
    pub fn line_markers(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style: Style::LineMarkers,
            colour: None,
            width: None,
            dashed: false,
        }
    }
    /// Markers.
    pub fn markers(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style: Style::Markers,
            colour: None,
            width: None,
            dashed: false,
        }
    }
    /// Shaded spans `[lo, hi]` of the x axis (see [`Style::Spans`]).
    pub fn spans(label: impl Into<String>, spans: &[[f64; 2]]) -> Self {
        Series {
            label: label.into(),
            x: spans.iter().flatten().copied().collect(),
            y: Vec::new(),
            style: Style::Spans,
            colour: None,
            width: None,
            dashed: false,
        }
    }
    /// Vertical lines at `x` (see [`Style::Verticals`]).
    pub fn verticals(label: impl Into<String>, x: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y: Vec::new(),
            style: Style::Verticals,
            colour: None,
            width: None,
            dashed: false,
        }
    }
    /// The same series drawn `width` px wide.
    pub fn with_width(mut self, width: u32) -> Self {
        self.width = Some(width);
        self
    }
    /// The same series dashed.
    pub fn with_dashes(mut self) -> Self {
        self.dashed = true;
        self
    }
    /// The same series drawn in colour `index` of the cycle.
    pub fn with_colour(mut self, index: usize) -> Self {
        self.colour = Some(index);
        self
    }
}

/// One chart: axes, labels and curves.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// Label of the x axis, with unit.
    pub x_label: String,
    /// Label of the y axis, with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Fixed y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
}

/// A column of panels drawn into one image.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Image width [px].
    pub width: u32,
    /// Height of each panel [px].
    pub panel_height: u32,
    /// Give every panel the same y range (the union of theirs).
    pub shared_y: bool,
    /// Logarithmic x axis (values <= 0 are not drawn); ticks show the values.
    pub log_x: bool,
    /// Logarithmic y axis (values <= 0 are not drawn); ticks show the values.
    pub log_y: bool,
    /// The ticks of the x axis (in data units, also on a log axis); `None`: chosen from the
    /// range (on a log axis 1, 2, 5 times the powers of ten, [`log_ticks`]).
    pub x_ticks: Option<Ticks>,
    /// The ticks of the y axis, as `x_ticks`.
    pub y_ticks: Option<Ticks>,
}

/// Ticks of an axis, in data units.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ticks {
    /// Labelled ticks with a grid line: value and label.
    pub major: Vec<(f64, String)>,
    /// Unlabelled fainter grid lines.
    pub minor: Vec<f64>,
}

/// Ticks of a logarithmic axis over `[lo, hi]` (both > 0): labelled at 1, 2 and 5 times the
/// powers of ten (every digit over less than about a decade, the powers of ten alone over
/// more than five), with the other digits as fainter lines; labels are plain numbers (0.05,
/// 20, 2000; 1e6 beyond 1e5 and below 1e-3).
pub fn log_ticks(lo: f64, hi: f64) -> Ticks {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return Ticks::default();
    }
    let decades = (hi / lo).log10();
    let labelled: &[f64] = if decades > 5.0 {
        &[1.0]
    } else if decades > 1.3 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    };
    let mut ticks = Ticks::default();
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
        let decade = 10f64.powi(k);
        for digit in 1..=9 {
            let v = digit as f64 * decade;
            if !inside(v) {
                continue;
            }
            if labelled.contains(&(digit as f64)) {
                ticks.major.push((v, format_log_value(v)));
            } else if decades <= 5.0 || digit == 1 {
                ticks.minor.push(v);
            }
        }
    }
    ticks
}

/// A tick value of a log axis as a plain number: `0.05`, `20`, `2000`; `1e6` outside
/// [1e-3, 1e5].
pub fn format_log_value(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() {
        return format!("{v}");
    }
    if !(1e-3..1e5 + 1.0).contains(&a) {
        let exponent = a.log10().floor() as i32;
        let mantissa = v / 10f64.powi(exponent);
        return format!("{}e{exponent}", trim_zeros(&format!("{mantissa:.2}")));
    }
    let decimals = (-(a.log10().floor() as i32)).clamp(0, 6) as usize + 1;
    trim_zeros(&format!("{v:.decimals$}"))
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

impl Figure {
    /// A figure of the given panels, 1000 px wide, 420 px per panel.
    pub fn new(panels: Vec<Panel>) -> Self {
        Figure {
            panels,
            width: 1000,
            panel_height: 420,
            shared_y: false,
            log_x: false,
            log_y: false,
            x_ticks: None,
            y_ticks: None,
        }
    }
}

/// A plot unit chosen from the data: values in SI times `per_si` are in `symbol`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Unit symbol (`mm`, `µm`, `kN`, ...).
    pub symbol: &'static str,
    /// Plot value per SI value (1e3 for mm).
    pub per_si: f64,
}

/// The largest of `units` (ordered largest first) in which `max_abs` (SI) is at least 0.1, so
/// that tick labels are plain numbers (0.53 mm, 9.7 µm, 51 kN, 5.2 GN/m); the smallest if
/// none (or if `max_abs` is zero or not finite).
fn choose_unit(max_abs: f64, units: &[Unit]) -> Unit {
    units
        .iter()
        .copied()
        .find(|u| max_abs.is_finite() && max_abs * u.per_si >= 0.1)
        .unwrap_or(units[units.len() - 1])
}

/// Length unit for values up to `max_abs` [m]: m, mm, µm or nm.
pub fn length_unit(max_abs: f64) -> Unit {
    choose_unit(
        max_abs,
        &[
            Unit {
                symbol: "m",
                per_si: 1.0,
            },
            Unit {
                symbol: "mm",
                per_si: 1e3,
            },
            Unit {
                symbol: "µm",
                per_si: 1e6,
            },
            Unit {
                symbol: "nm",
                per_si: 1e9,
            },
        ],
    )
}

/// Force unit for values up to `max_abs` [N]: MN, kN or N.
pub fn force_unit(max_abs: f64) -> Unit {
    choose_unit(
        max_abs,
        &[
            Unit {
                symbol: "MN",
                per_si: 1e-6,
            },
            Unit {
                symbol: "kN",
                per_si: 1e-3,
            },
            Unit {
                symbol: "N",
                per_si: 1.0,
            },
        ],
    )
}

/// Stiffness unit for values up to `max_abs` [N/m]: GN/m, MN/m (= kN/mm), kN/m or N/m.
pub fn stiffness_unit(max_abs: f64) -> Unit {
    choose_unit(
        max_abs,
        &[
            Unit {
                symbol: "GN/m",
                per_si: 1e-9,
            },
            Unit {
                symbol: "MN/m",
                per_si: 1e-6,
            },
            Unit {
                symbol: "kN/m",
                per_si: 1e-3,
            },
            Unit {
                symbol: "N/m",
                per_si: 1.0,
            },
        ],
    )
}

/// Time unit for an axis spanning `span` [s]: s, ms or µs.
pub fn time_unit(span: f64) -> Unit {
    choose_unit(
        span,
        &[
            Unit {
                symbol: "s",
                per_si: 1.0,
            },
            Unit {
                symbol: "ms",
                per_si: 1e3,
            },
            Unit {
                symbol: "µs",
                per_si: 1e6,
            },
        ],
    )
}

/// Largest absolute finite value of `values` (0 if none).
pub fn max_abs(values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn data_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    (lo <= hi).then_some((lo, hi))
}

/// The range widened by `fraction` of its span on each side; a range of zero span is widened
/// to +-10 % of its value, or to (-1, 1) around zero.
fn widened((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - fraction * span, hi + fraction * span)
    } else if lo != 0.0 {
        (lo - 0.1 * lo.abs(), hi + 0.1 * lo.abs())
    } else {
        (-1.0, 1.0)
    }
}

fn panel_y_range(panel: &Panel) -> Option<(f64, f64)> {
    panel.y_range.or_else(|| {
        data_range(
            panel
                .series
                .iter()
                .filter(|s| s.style.is_curve())
                .flat_map(|s| s.y.iter().copied()),
        )
    })
}

/// The x range of the curves of `panel` [data units], before any widening: on a log axis
/// (`log_x`) the positive values only (a frequency axis from 0 starts at the first line
/// above it); `None` without a drawable value.
pub fn x_axis_range(panel: &Panel, log_x: bool) -> Option<(f64, f64)> {
    data_range(
        panel
            .series
            .iter()
            .filter(|s| s.style.is_curve())
            .flat_map(|s| s.x.iter().copied())
            .filter(|x| !log_x || *x > 0.0),
    )
}

/// The panel with its data (and fixed range) on log10 axes where asked.
fn on_log_axes(panel: &Panel, log_x: bool, log_y: bool) -> Panel {
    let log = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
    let map = |values: &[f64], on: bool| -> Vec<f64> {
        if on {
            values.iter().map(|v| log(*v)).collect()
        } else {
            values.to_vec()
        }
    };
    Panel {
        series: panel
            .series
            .iter()
            .map(|s| Series {
                x: map(&s.x, log_x),
                y: map(&s.y, log_y),
                ..s.clone()
            })
            .collect(),
        y_range: panel
            .y_range
            .map(|(a, b)| if log_y { (log(a), log(b)) } else { (a, b) }),
        ..panel.clone()
    }
}

/// Tick label of a log10 axis at `v` = log10(value): the value to three significant digits.
fn format_log_tick(v: f64) -> String {
    let value = 10f64.powf(v);
    if (1e-2..1e5).contains(&value) {
        let digits = (2 - value.log10().floor() as i32).max(0) as usize;
        format!("{value:.digits$}")
    } else {
        format!("{value:.2e}")
    }
}

/// Font size of legend entries [px].
const LEGEND_FONT: f64 = 14.0;
/// Gap between the legend box and the plotting area's edge [px].
const LEGEND_INSET: i32 = 8;

/// Width and height of the legend box of `panel` [px], `None` without labelled series.
fn legend_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Option<(i32, i32)> {
    let font = TextStyle::from(("sans-serif", LEGEND_FONT).into_font());
    let labels: Vec<&str> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| s.label.as_str())
        .collect();
    if labels.is_empty() {
        return None;
    }
    let width = labels
        .iter()
        .map(|l| {
            area.estimate_text_size(l, &font)
                .map(|(w, _)| w as i32)
                .unwrap_or(8 * l.chars().count() as i32)
        })
        .max()
        .unwrap_or(0);
    Some((width + 46, 20 * labels.len() as i32 + 10))
}

/// Pixel positions of every drawn point of a panel, with line segments sampled every few
/// pixels, in backend coordinates.
fn curve_pixels(panel: &Panel, map: &dyn Fn(f64, f64) -> (i32, i32)) -> Vec<(i32, i32)> {
    let mut pixels = Vec::new();
    for s in panel.series.iter().filter(|s| s.style.is_curve()) {
        let mut previous: Option<(i32, i32)> = None;
        for (x, y) in s.x.iter().zip(&s.y) {
            if !(x.is_finite() && y.is_finite()) {
                previous = None;
                continue;
            }
            let p = map(*x, *y);
            if let (Style::Line | Style::LineMarkers, Some(q)) = (s.style, previous) {
                let steps = ((p.0 - q.0).abs().max((p.1 - q.1).abs()) / 3).max(1);
                for k in 1..steps {
                    pixels.push((q.0 + (p.0 - q.0) * k / steps, q.1 + (p.1 - q.1) * k / steps));
                }
            }
            pixels.push(p);
            previous = Some(p);
        }
    }
    pixels
}

/// The best place for a legend box of `size` in the plotting area `(x, y)` (pixel ranges):
/// its upper-left corner and the number of curve pixels it would hide (fewest first; corners
/// before edges' middles on a tie).
fn legend_place(
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    size: (i32, i32),
    pixels: &[(i32, i32)],
) -> ((i32, i32), usize) {
    let (xr, yr) = plot;
    let (w, h) = size;
    let left = xr.start + LEGEND_INSET;
    let right = xr.end - LEGEND_INSET - w;
    let top = yr.start + LEGEND_INSET;
    let bottom = yr.end - LEGEND_INSET - h;
    let centre_x = (xr.start + xr.end - w) / 2;
    let middle_y = (yr.start + yr.end - h) / 2;
    let candidates = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (centre_x, top),
        (centre_x, bottom),
        (right, middle_y),
        (left, middle_y),
    ];
    let hidden = |(x0, y0): (i32, i32)| {
        pixels
            .iter()
            .filter(|(px, py)| {
                *px >= x0 - 3 && *px <= x0 + w + 3 && *py >= y0 - 3 && *py <= y0 + h + 3
            })
            .count()
    };
    candidates
        .iter()
        .map(|&c| (c, hidden(c)))
        .min_by_key(|&(_, n)| n)
        .unwrap_or(((right, top), 0))
}

/// Everything needed to draw one panel, decided before drawing.
struct Layout {
    x: (f64, f64),
    y: (f64, f64),
    /// Fraction of the plotting height to keep free of data at the top for the legend.
    headroom: f64,
}

fn build_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>>
where
    DB::ErrorType: 'static,
{
    ChartBuilder::on(area)
        .x_label_area_size(45)
        .y_label_area_size(85)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| Error::Output(format!("plot: {e}")))
}

/// The y range after keeping `headroom` of the height free at the top.
fn with_headroom((lo, hi): (f64, f64), headroom: f64) -> (f64, f64) {
    (lo, lo + (hi - lo) / (1.0 - headroom))
}

fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, figure: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: &dyn std::fmt::Display| Error::Output(format!("plot: {e}"));
    area.fill(&WHITE).map_err(|e| err(&e))?;
    let logged: Vec<Panel>;
    let panels: &[Panel] = if figure.log_x || figure.log_y {
        logged = figure
            .panels
            .iter()
            .map(|p| on_log_axes(p, figure.log_x, figure.log_y))
            .collect();
        &logged
    } else {
        &figure.panels
    };
    let shared = if figure.shared_y {
        data_range(
            panels
                .iter()
                .filter_map(panel_y_range)
                .flat_map(|(a, b)| [a, b]),
        )
    } else {
        None
    };
    let areas = area.split_evenly((panels.len().max(1), 1));
    // The plotting areas below the titles (the titles are drawn here, once).
    let mut bodies = Vec::with_capacity(areas.len());
    for (panel, sub) in panels.iter().zip(areas.iter()) {
        let inner = sub.margin(12, 12, 12, 20);
        // A long title is set smaller rather than clipped.
        let available = inner.dim_in_pixel().0 as f64 - 10.0;
        let width = inner
            .estimate_text_size(&panel.title, &("sans-serif", 20.0).into_font().into())
            .map(|(w, _)| w as f64)
            .unwrap_or(0.0);
        let size = if width > available {
            (20.0 * available / width).max(11.0)
        } else {
            20.0
        };
        bodies.push(
            inner
                .titled(&panel.title, ("sans-serif", size))
                .map_err(|e| err(&e))?,
        );
    }
    // First pass: ranges, and the headroom a legend needs where it would hide data.
    let mut layouts = Vec::with_capacity(panels.len());
    for (panel, body) in panels.iter().zip(&bodies) {
        let x = data_range(
            panel
                .series
                .iter()
                .filter(|s| s.style.is_curve())
                .flat_map(|s| s.x.iter().copied()),
        )
        .unwrap_or((0.0, 1.0));
        // Markers at the ends are drawn whole; lines run to the edges.
        let markers = panel
            .series
            .iter()
            .any(|s| s.style.is_curve() && s.style != Style::Line);
        let x = if x.1 > x.0 && !markers {
            x
        } else {
            widened(x, 0.015)
        };
        let y = panel
            .y_range
            .or(shared)
            .or_else(|| panel_y_range(panel))
            .map(|r| widened(r, 0.05))
            .unwrap_or((-1.0, 1.0));
        let mut headroom = 0.0;
        if let Some(size) = legend_size(area, panel) {
            let chart = build_chart(body, x, y)?;
            let plot = chart.plotting_area().get_pixel_range();
            let pixels = curve_pixels(panel, &|a, b| chart.backend_coord(&(a, b)));
            let (_, hidden) = legend_place(&plot, size, &pixels);
            if hidden > 0 {
                let height = (plot.1.end - plot.1.start).max(1) as f64;
                headroom = ((size.1 + 2 * LEGEND_INSET) as f64 / height).min(0.6);
            }
        }
        layouts.push(Layout { x, y, headroom });
    }
    // Panels on one y scale keep it: they all get the largest headroom.
    if shared.is_some() || panels.iter().all(|p| p.y_range.is_some()) {
        let most = layouts.iter().map(|l| l.headroom).fold(0.0, f64::max);
        for l in &mut layouts {
            l.headroom = most;
        }
    }
    for ((panel, body), layout) in panels.iter().zip(&bodies).zip(&layouts) {
        let (x, y) = (layout.x, with_headroom(layout.y, layout.headroom));
        let mut chart = build_chart(body, x, y)?;
        // Axes with ticks of their own (log axes, or ticks given): the plain mesh leaves them
        // out and they are drawn below.
        let x_ticks = axis_ticks(figure.x_ticks.as_ref(), figure.log_x, x);
        let y_ticks = axis_ticks(figure.y_ticks.as_ref(), figure.log_y, y);
        {
            let y_format = |v: &f64| {
                if figure.log_y {
                    format_log_tick(*v)
                } else {
                    format_tick(*v, y)
                }
            };
            let x_format = |v: &f64| {
                if figure.log_x {
                    format_log_tick(*v)
                } else {
                    format_tick(*v, x)
                }
            };
            let mut mesh = chart.configure_mesh();
            mesh.x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 15))
                .max_light_lines(4)
                .y_label_formatter(&y_format)
                .x_label_formatter(&x_format);
            if x_ticks.is_some() {
                mesh.x_labels(0);
            }
            if y_ticks.is_some() {
                mesh.y_labels(0);
            }
            mesh.draw().map_err(|e| err(&e))?;
        }
        let (x_pixels, y_pixels) = chart.plotting_area().get_pixel_range();
        let label_font = TextStyle::from(("sans-serif", 14).into_font());
        if let Some(ticks) = &x_ticks {
            for (v, faint) in ticks.lines() {
                let shade = if faint {
                    BLACK.mix(0.06)
                } else {
                    BLACK.mix(0.2)
                };
                chart
                    .draw_series(LineSeries::new([(v, y.0), (v, y.1)], shade))
                    .map_err(|e| err(&e))?;
            }
            for (v, label) in &ticks.major {
                let (px, _) = chart.backend_coord(&(*v, y.0));
                let bottom = y_pixels.end;
                area.draw(&PathElement::new(
                    vec![(px, bottom), (px, bottom + 5)],
                    BLACK,
                ))
                .map_err(|e| err(&e))?;
                area.draw(&Text::new(
                    label.as_str(),
                    (px, bottom + 8),
                    label_font.clone().pos(Pos::new(HPos::Center, VPos::Top)),
                ))
                .map_err(|e| err(&e))?;
            }
        }
        if let Some(ticks) = &y_ticks {
            for (v, faint) in ticks.lines() {
                let shade = if faint {
                    BLACK.mix(0.06)
                } else {
                    BLACK.mix(0.2)
                };
                chart
                    .draw_series(LineSeries::new([(x.0, v), (x.1, v)], shade))
                    .map_err(|e| err(&e))?;
            }
            for (v, label) in &ticks.major {
                let (_, py) = chart.backend_coord(&(x.0, *v));
                let left = x_pixels.start;
                area.draw(&PathElement::new(vec![(left - 5, py), (left, py)], BLACK))
                    .map_err(|e| err(&e))?;
                area.draw(&Text::new(
                    label.as_str(),
                    (left - 8, py),
                    label_font.clone().pos(Pos::new(HPos::Right, VPos::Center)),
                ))
                .map_err(|e| err(&e))?;
            }
        }
        // Spans and verticals first, under the curves.
        for (i, s) in panel.series.iter().enumerate() {
            let colour = COLOURS[s.colour.unwrap_or(i) % COLOURS.len()];
            match s.style {
                Style::Spans => {
                    let spans: Vec<(f64, f64)> =
                        s.x.chunks_exact(2)
                            .filter(|p| p[0].is_finite() && p[1].is_finite())
                            .map(|p| (p[0].max(x.0), p[1].min(x.1)))
                            .filter(|(a, b)| a < b)
                            .collect();
                    chart
                        .draw_series(spans.into_iter().map(|(a, b)| {
                            Rectangle::new([(a, y.0), (b, y.1)], colour.mix(0.12).filled())
                        }))
                        .map_err(|e| err(&e))?;
                }
                Style::Verticals => {
                    for v in
                        s.x.iter()
                            .filter(|v| v.is_finite() && (x.0..=x.1).contains(*v))
                    {
                        chart
                            .draw_series(DashedLineSeries::new(
                                [(*v, y.0), (*v, y.1)],
                                6,
                                4,
                                colour.stroke_width(1),
                            ))
                            .map_err(|e| err(&e))?;
                    }
                }
                _ => {}
            }
        }
        for (i, s) in panel.series.iter().enumerate() {
            if !s.style.is_curve() {
                continue;
            }
            let colour = COLOURS[s.colour.unwrap_or(i) % COLOURS.len()];
            let points: Vec<(f64, f64)> =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .map(|(a, b)| (*a, *b))
                    .collect();
            // A dense line (more points than half the pixels across) is drawn 1 px wide: a
            // wider polyline is drawn with miter joins, which spike far out of the chart at
            // the sharp turns of a dense, rapidly varying history.
            let pixels_across = chart.plotting_area().get_pixel_range().0.len();
            let width = s.width.unwrap_or(if points.len() > pixels_across / 2 {
                1
            } else {
                2
            });
            match s.style {
                Style::Line => draw_line(&mut chart, points, colour.stroke_width(width), s.dashed)?,
                Style::Markers => {
                    chart
                        .draw_series(
                            points
                                .into_iter()
                                .map(|p| Circle::new(p, 4, colour.filled())),
                        )
                        .map_err(|e| err(&e))?;
                }
                Style::LineMarkers => {
                    chart
                        .draw_series(points.iter().map(|p| Circle::new(*p, 4, colour.filled())))
                        .map_err(|e| err(&e))?;
                    let style = colour.stroke_width(s.width.unwrap_or(2));
                    draw_line(&mut chart, points, style, s.dashed)?
                }
                Style::Spans | Style::Verticals => {}
            };
        }
        if let Some(size) = legend_size(area, panel) {
            let plot = chart.plotting_area().get_pixel_range();
            let pixels = curve_pixels(panel, &|a, b| chart.backend_coord(&(a, b)));
            let (corner, _) = legend_place(&plot, size, &pixels);
            draw_legend(area, panel, corner, size).map_err(|e| err(&e))?;
        }
    }
    area.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Draws a polyline, solid or dashed.
fn draw_line<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    points: Vec<(f64, f64)>,
    style: ShapeStyle,
    dashed: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: &dyn std::fmt::Display| Error::Output(format!("plot: {e}"));
    if dashed {
        chart
            .draw_series(DashedLineSeries::new(points, 10, 6, style))
            .map_err(|e| err(&e))?;
    } else {
        chart
            .draw_series(LineSeries::new(points, style))
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

impl Ticks {
    /// Every grid line: (value, faint), the minor ones first.
    fn lines(&self) -> Vec<(f64, bool)> {
        self.minor
            .iter()
            .map(|v| (*v, true))
            .chain(self.major.iter().map(|(v, _)| (*v, false)))
            .collect()
    }
}

/// The ticks of an axis spanning `range` (in plot coordinates: log10 of the values on a log
/// axis), in plot coordinates and inside the range: the given ticks, or on a log axis
/// [`log_ticks`]; `None` for an axis the mesh labels itself.
fn axis_ticks(given: Option<&Ticks>, log: bool, (lo, hi): (f64, f64)) -> Option<Ticks> {
    let ticks = match (given, log) {
        (Some(t), _) => t.clone(),
        (None, true) => log_ticks(10f64.powf(lo), 10f64.powf(hi)),
        (None, false) => return None,
    };
    let at = |v: f64| if log { v.log10() } else { v };
    let inside = |p: f64| p.is_finite() && p >= lo - 1e-9 * (hi - lo) && p <= hi + 1e-9 * (hi - lo);
    Some(Ticks {
        major: ticks
            .major
            .into_iter()
            .map(|(v, l)| (at(v), l))
            .filter(|(p, _)| inside(*p))
            .collect(),
        minor: ticks
            .minor
            .into_iter()
            .map(at)
            .filter(|p| inside(*p))
            .collect(),
    })
}

/// Draws the legend box of `panel` with its upper-left corner at `corner` (backend pixels).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    (x0, y0): (i32, i32),
    (w, h): (i32, i32),
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        WHITE.mix(0.9).filled(),
    ))?;
    area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], BLACK))?;
    let font = TextStyle::from(("sans-serif", LEGEND_FONT).into_font());
    let mut row = 0;
    for (i, s) in panel.series.iter().enumerate() {
        if s.label.is_empty() {
            continue;
        }
        let colour = COLOURS[s.colour.unwrap_or(i) % COLOURS.len()];
        let y = y0 + 15 + 20 * row;
        match s.style {
            Style::Spans => {
                area.draw(&Rectangle::new(
                    [(x0 + 8, y - 7), (x0 + 32, y + 7)],
                    colour.mix(0.25).filled(),
                ))?;
            }
            Style::Verticals => {
                area.draw(&PathElement::new(
                    vec![(x0 + 20, y - 8), (x0 + 20, y - 3)],
                    colour.stroke_width(1),
                ))?;
                area.draw(&PathElement::new(
                    vec![(x0 + 20, y + 1), (x0 + 20, y + 8)],
                    colour.stroke_width(1),
                ))?;
            }
            Style::Markers => {
                area.draw(&Circle::new((x0 + 20, y), 4, colour.filled()))?;
            }
            Style::Line | Style::LineMarkers => {
                let width = s.width.unwrap_or(2);
                if s.dashed {
                    for (a, b) in [(8, 16), (20, 28)] {
                        area.draw(&PathElement::new(
                            vec![(x0 + a, y), (x0 + b, y)],
                            colour.stroke_width(width),
                        ))?;
                    }
                } else {
                    area.draw(&PathElement::new(
                        vec![(x0 + 8, y), (x0 + 32, y)],
                        colour.stroke_width(width),
                    ))?;
                }
                if s.style == Style::LineMarkers {
                    area.draw(&Circle::new((x0 + 20, y), 4, colour.filled()))?;
                }
            }
        }
        area.draw(&Text::new(
            s.label.as_str(),
            (x0 + 40, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        row += 1;
    }
    Ok(())
}

/// Tick label on an axis spanning `range`: a plain decimal with as many digits as the tick
/// spacing needs (about a tenth of the span), trailing zeros removed; scientific only for
/// magnitudes of a million and more or spans below 1e-4. Values within rounding of zero print
/// as 0.
pub(crate) fn format_tick(v: f64, (lo, hi): (f64, f64)) -> String {
    let span = (hi - lo).abs();
    if v.abs() <= 1e-9 * span {
        return "0".into();
    }
    let largest = lo.abs().max(hi.abs());
    if largest >= 1e6 || span < 1e-4 {
        return format!("{v:.2e}");
    }
    let step = span / 10.0;
    let decimals = (1 - step.log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Something drawn into a PNG and an SVG of the same size: a [`Figure`], or another kind of
/// chart of the output module (e.g. the maps of a sweep summary).
pub(crate) trait Drawing {
    /// Image size [px].
    fn size(&self) -> (u32, u32);
    /// Draws into `area`.
    fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static;
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        (
            self.width,
            self.panel_height * self.panels.len().max(1) as u32,
        )
    }
    fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        draw(area, self)
    }
}

/// Draws `figure` into `dir/stem.png` and `dir/stem.svg` (atomically; an existing file is
/// replaced only with `force`). Returns the two paths.
pub fn write_figure(figure: &Figure, dir: &Path, stem: &str, force: bool) -> Result<Vec<PathBuf>> {
    write_drawing(figure, dir, stem, force)
}

/// Draws `drawing` into `dir/stem.png` and `dir/stem.svg`, as [`write_figure`].
pub(crate) fn write_drawing(
    drawing: &impl Drawing,
    dir: &Path,
    stem: &str,
    force: bool,
) -> Result<Vec<PathBuf>> {
    register_font();
    let (w, h) = drawing.size();
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    atomic::check_writable(&png, force)?;
    atomic::check_writable(&svg, force)?;

    let mut svg_text = String::new();
    {
        let root = SVGBackend::with_string(&mut svg_text, (w, h)).into_drawing_area();
        drawing.draw_on(&root)?;
    }
    let mut pixels = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        drawing.draw_on(&root)?;
    }
    let image = image::RgbImage::from_raw(w, h, pixels)
        .ok_or_else(|| Error::Output("plot: pixel buffer size".into()))?;
    let mut png_bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut png_bytes),
            image::ImageOutputFormat::Png,
        )
        .map_err(|e| Error::Output(format!("plot: PNG encoding: {e}")))?;
    atomic::write_bytes(&png, force, &png_bytes)?;
    atomic::write_bytes(&svg, force, svg_text.as_bytes())?;
    Ok(vec![png, svg])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_plain_decimals_with_the_digits_the_spacing_needs() {
        assert_eq!(format_tick(8.0, (-2.0, 10.0)), "8");
        assert_eq!(format_tick(0.25, (0.0, 1.0)), "0.25");
        assert_eq!(format_tick(0.005, (0.0, 0.02)), "0.005");
        assert_eq!(format_tick(-165.0, (-197.0, -163.0)), "-165");
        assert_eq!(format_tick(1e-12, (0.0, 1.0)), "0");
        assert_eq!(format_tick(2.5e9, (0.0, 1e10)), "2.50e9");
    }

    #[test]
    fn units_put_the_data_between_a_tenth_and_a_thousand() {
        assert_eq!(length_unit(9.7e-6).symbol, "µm");
        assert_eq!(length_unit(5.3e-4).symbol, "mm");
        assert_eq!(length_unit(3.8e-5).symbol, "µm");
        assert_eq!(length_unit(2.0e-9).symbol, "nm");
        assert_eq!(length_unit(0.0).symbol, "nm");
        assert_eq!(force_unit(3100.0).symbol, "kN");
        assert_eq!(force_unit(50.0).symbol, "N");
        assert_eq!(stiffness_unit(1.0e10).symbol, "GN/m");
        assert_eq!(time_unit(0.021).symbol, "ms");
        assert_eq!(time_unit(2.5).symbol, "s");
    }

    #[test]
    fn log_ticks_are_plain_one_two_five_values() {
        // 1 Hz to 2.5 kHz (3.4 decades): 1, 2, 5 of each decade, the other digits faint.
        let t = log_ticks(1.0, 2500.0);
        let labels: Vec<&str> = t.major.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(
            labels,
            ["1", "2", "5", "10", "20", "50", "100", "200", "500", "1000", "2000"]
        );
        assert!(t.minor.contains(&300.0) && !t.minor.contains(&200.0));
        // Decay rates 0.05 to 50 dB/m.
        let t = log_ticks(0.05, 50.0);
        assert_eq!(t.major.first().map(|(_, l)| l.as_str()), Some("0.05"));
        assert_eq!(t.major.last().map(|(_, l)| l.as_str()), Some("50"));
        // Less than a decade: every digit.
        assert_eq!(log_ticks(2.0, 8.0).major.len(), 7);
        assert_eq!(format_log_value(2e6), "2e6");
        assert_eq!(format_log_value(31.5), "31.5");
    }

    #[test]
    fn the_legend_goes_where_it_hides_no_curve() {
        let plot = (0..400, 0..300);
        // A curve along the top right: the legend goes to the upper left.
        let pixels: Vec<(i32, i32)> = (200..400).map(|x| (x, 20)).collect();
        let (corner, hidden) = legend_place(&plot, (100, 50), &pixels);
        assert_eq!(hidden, 0);
        assert_eq!(corner, (LEGEND_INSET, LEGEND_INSET));
        // Curves everywhere: the fewest hidden.
        let pixels: Vec<(i32, i32)> = (0..400).flat_map(|x| [(x, 20), (x, 280)]).collect();
        let (_, hidden) = legend_place(&plot, (100, 50), &pixels);
        assert_eq!(hidden, 0, "the middle of an edge is free");
    }
}
