//! Plots of a sweep summary (PNG and SVG):
//!
//! - two numeric key paths combined as a product: `NAME_summary_map`, one map per metric
//!   (first key path down, second across, each cell coloured by the metric and labelled with
//!   its value; both axes and the colour bar with their units);
//! - one numeric key path: `NAME_summary`, each metric against it (markers; joined by a line
//!   when the values ascend, as ranges do; random samples stay markers);
//! - otherwise: `NAME_summary`, each metric against the run number.
//!
//! `NAME` is the sweep folder's name ([`plot_name`]), so that sweeps share a plot folder.
//!
//! Displacements are shown in mm or µm and forces in kN or N (as their size asks); the summary
//! files hold SI values.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use toml::Value;

use crate::error::{Error, Result};
use crate::output::plot::{self, Drawing, Figure, Panel, Series};
use crate::sweep::summary::{MetricColumn, Summary};
use crate::sweep::{Combine, Sweep};

/// Display scale and unit of a metric's SI unit, chosen from the size of its values:
/// displacements in mm or µm, forces in kN or N.
fn display<'a>(unit: &'a str, values: &[f64]) -> (f64, &'a str) {
    let largest = values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    match unit {
        "m" if largest < 1e-4 => (1e6, "µm"),
        "m" => (1e3, "mm"),
        "N" if largest >= 1e3 => (1e-3, "kN"),
        other => (1.0, other),
    }
}

/// The SI unit of a sweep's key path (`pad.stiffness`: `N/m`; `load.0.speed`: `m/s`; the
/// indices of arrays of tables are skipped), from the scenario schema; `None` for a key the
/// schema does not declare.
pub fn key_unit(path: &str) -> Option<&'static str> {
    let parts: Vec<&str> = path
        .split('.')
        .filter(|p| !p.bytes().all(|b| b.is_ascii_digit()))
        .collect();
    let (key, table) = parts.split_last()?;
    crate::scenario::schema::Schema::registered()
        .key(&table.join("."), key)
        .map(|decl| decl.unit)
}

/// Display scale and unit of a parameter axis whose values are in the SI `unit`: stiffness
/// in MN/m or GN/m, forces in kN, lengths in mm or m, as their size asks; other units as
/// they are.
fn axis_display(unit: &str, values: &[f64]) -> (f64, String) {
    let largest = plot::max_abs(values.iter().copied());
    let chosen = match unit {
        "N/m" => Some(plot::stiffness_unit(largest)),
        "N" => Some(plot::force_unit(largest)),
        "m" => Some(plot::length_unit(largest)),
        _ => None,
    };
    match chosen {
        Some(u) => (u.per_si, u.symbol.to_string()),
        None => (1.0, unit.to_string()),
    }
}

/// An axis title: the key path and its unit (`pad.stiffness [MN/m]`), or the key path alone
/// when the unit is unknown or not a physical one.
fn axis_title(key: &str, unit: &str) -> String {
    if unit.is_empty() || matches!(unit, "-" | "name" | "text" | "path" | "bool") {
        key.to_string()
    } else {
        format!("{key} [{unit}]")
    }
}

fn numeric(values: &[Value]) -> Option<Vec<f64>> {
    values
        .iter()
        .map(|v| match v {
            Value::Float(x) => Some(*x),
            Value::Integer(i) => Some(*i as f64),
            _ => None,
        })
        .collect()
}

/// Distinct values in order of first appearance.
fn distinct(values: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for &v in values {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// Whether the summary of these parameters is drawn as maps.
fn as_maps(numeric: bool, parameters: usize, combine: Combine) -> bool {
    numeric && parameters == 2 && combine == Combine::Product
}

/// The name a sweep's plots carry: its folder's name (`results/pad_stiffness_speed`:
/// `pad_stiffness_speed`, by default the sweep file's name), as a run's plots carry its result
/// file's.
pub fn plot_name(folder: &Path) -> String {
    folder
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "sweep".into())
}

/// The file stem of the plot of `sweep`'s summary under the name `name`: `NAME_summary_map`
/// or `NAME_summary`.
pub fn plot_stem(sweep: &Sweep, name: &str) -> String {
    let p = &sweep.spec.parameters;
    let numeric = p.iter().all(|p| numeric(&p.values).is_some());
    if as_maps(numeric, p.len(), sweep.spec.combine) {
        format!("{name}_summary_map")
    } else {
        format!("{name}_summary")
    }
}

/// Writes the plots of `summary` (a sweep combined as `combine`) into `dir`, named after
/// `name` ([`plot_name`], [`plot_stem`]); returns the files written.
pub fn plot_summary(
    summary: &Summary,
    combine: Combine,
    dir: &Path,
    name: &str,
    force: bool,
) -> Result<Vec<PathBuf>> {
    let columns: Option<Vec<Vec<f64>>> = summary
        .parameters
        .iter()
        .map(|p| numeric(&p.values))
        .collect();
    match columns {
        Some(c) if as_maps(true, c.len(), combine) => {
            let axis = |k: usize| {
                let key = &summary.parameters[k].key;
                let (scale, unit) = axis_display(key_unit(key).unwrap_or(""), &c[k]);
                let shown: Vec<f64> = distinct(&c[k]).iter().map(|v| v * scale).collect();
                (axis_title(key, &unit), shown)
            };
            let ((y_key, y_values), (x_key, x_values)) = (axis(0), axis(1));
            let maps = Maps {
                y_key,
                x_key,
                y_values,
                x_values,
                y_index: distinct(&c[0]),
                x_index: distinct(&c[1]),
                rows: c[0].clone(),
                columns: c[1].clone(),
                metrics: summary.metrics.clone(),
            };
            plot::write_drawing(&maps, dir, &format!("{name}_summary_map"), force)
        }
        Some(c) if c.len() == 1 => {
            let unit = key_unit(&summary.parameters[0].key).unwrap_or("");
            let (x_scale, x_unit) = axis_display(unit, &c[0]);
            let x_label = axis_title(&summary.parameters[0].key, &x_unit);
            let x: &Vec<f64> = &c[0].iter().map(|v| v * x_scale).collect();
            let ascending = x.windows(2).all(|w| w[0] < w[1]);
            let panels = summary
                .metrics
                .iter()
                .map(|m| {
                    let (scale, unit) = display(&m.unit, &m.values);
                    let y: Vec<f64> = m.values.iter().map(|v| v * scale).collect();
                    let mut series = vec![Series::markers("", x.clone(), y.clone())];
                    if ascending {
                        series.push(Series::line("", x.clone(), y));
                    }
                    Panel {
                        title: m.description.clone(),
                        x_label: x_label.clone(),
                        y_label: format!("{} [{unit}]", m.name),
                        series,
                        y_range: None,
                    }
                })
                .collect();
            plot::write_figure(&Figure::new(panels), dir, &format!("{name}_summary"), force)
        }
        _ => {
            let x: Vec<f64> = summary.runs.iter().map(|&r| r as f64).collect();
            let panels = summary
                .metrics
                .iter()
                .map(|m| {
                    let (scale, unit) = display(&m.unit, &m.values);
                    Panel {
                        title: m.description.clone(),
                        x_label: "run".into(),
                        y_label: format!("{} [{unit}]", m.name),
                        series: vec![Series::markers(
                            "",
                            x.clone(),
                            m.values.iter().map(|v| v * scale).collect(),
                        )],
                        y_range: None,
                    }
                })
                .collect();
            plot::write_figure(&Figure::new(panels), dir, &format!("{name}_summary"), force)
        }
    }
}

/// One map per metric over the grid of two key paths.
struct Maps {
    /// Axis titles, with units.
    y_key: String,
    x_key: String,
    /// The distinct values of each key path as labelled (in the axis unit).
    y_values: Vec<f64>,
    x_values: Vec<f64>,
    /// The same in SI, to place the summary rows.
    y_index: Vec<f64>,
    x_index: Vec<f64>,
    /// Per summary row: its value of the first (y) and second (x) key path.
    rows: Vec<f64>,
    columns: Vec<f64>,
    metrics: Vec<MetricColumn>,
}

const MAP_WIDTH: u32 = 640;
/// Width of a map's colour bar with its labels [px].
const BAR_WIDTH: u32 = 130;
/// Left margin and thickness of the colour bar [px] (its labels take the rest of the width).
const BAR_LEFT: i32 = 12;
const BAR_THICKNESS: i32 = 24;
/// Intervals between the colour bar's labelled ticks.
const BAR_TICKS: usize = 5;
const MAP_HEIGHT: u32 = 480;

impl Maps {
    fn grid_columns(&self) -> usize {
        if self.metrics.len() >= 2 {
            2
        } else {
            1
        }
    }
}

/// Viridis (matplotlib), sampled at nine points and interpolated linearly; `t` in [0, 1].
fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A value with three significant digits.
fn three_digits(v: f64) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

impl Drawing for Maps {
    fn size(&self) -> (u32, u32) {
        let c = self.grid_columns() as u32;
        let r = self.metrics.len().div_ceil(c as usize).max(1) as u32;
        (MAP_WIDTH * c, MAP_HEIGHT * r)
    }

    fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: &dyn std::fmt::Display| Error::Output(format!("plot: {e}"));
        area.fill(&WHITE).map_err(|e| err(&e))?;
        let c = self.grid_columns();
        let r = self.metrics.len().div_ceil(c).max(1);
        let cells = area.split_evenly((r, c));
        for (metric, cell) in self.metrics.iter().zip(cells.iter()) {
            self.draw_map(metric, cell).map_err(|e| err(&e))?;
        }
        area.present().map_err(|e| err(&e))?;
        Ok(())
    }
}

impl Maps {
    fn draw_map<DB: DrawingBackend>(
        &self,
        metric: &MetricColumn,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (scale, unit) = display(&metric.unit, &metric.values);
        let (nx, ny) = (self.x_values.len(), self.y_values.len());
        let mut grid = vec![f64::NAN; nx * ny];
        for ((y, x), v) in self.rows.iter().zip(&self.columns).zip(&metric.values) {
            let i = self.y_index.iter().position(|a| a == y);
            let j = self.x_index.iter().position(|a| a == x);
            if let (Some(i), Some(j)) = (i, j) {
                grid[i * nx + j] = v * scale;
            }
        }
        let (lo, hi) = grid
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 1.0) };
        let span = if hi > lo { hi - lo } else { 1.0 };
        let t = |v: f64| (v - lo) / span;

        let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - BAR_WIDTH);
        // Cell (i, j) spans [j - 1/2, j + 1/2] x [i - 1/2, i + 1/2]; labels at the integers.
        let label = |v: f64, values: &[f64]| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < values.len() {
                three_digits(values[i as usize])
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(&map_area)
            .caption(format!("{} [{unit}]", metric.name), ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..(nx as f64 - 0.5), -0.5..(ny as f64 - 0.5))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_key.as_str())
            .y_desc(self.y_key.as_str())
            .x_labels(nx)
            .y_labels(ny)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .x_label_formatter(&|v| label(*v, &self.x_values))
            .y_label_formatter(&|v| label(*v, &self.y_values))
            .draw()?;
        let font_size = if nx <= 8 { 12 } else { 9 };
        for i in 0..ny {
            for j in 0..nx {
                let v = grid[i * nx + j];
                let fill = if v.is_finite() {
                    viridis(t(v))
                } else {
                    RGBColor(200, 200, 200)
                };
                let (x, y) = (j as f64, i as f64);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                    fill.filled(),
                )))?;
                let text_colour = if v.is_finite() && t(v) > 0.6 {
                    BLACK
                } else {
                    WHITE
                };
                let style = ("sans-serif", font_size)
                    .into_font()
                    .color(&text_colour)
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Center,
                    ));
                chart.draw_series(std::iter::once(Text::new(three_digits(v), (x, y), style)))?;
            }
        }
        // Colour bar: a narrow bar, its unit above and its tick labels to its right, drawn
        // here (left-aligned, inside the bar's area, so that none is cut).
        let centre = plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        );
        bar_area.draw(&Text::new(
            format!("[{unit}]"),
            (BAR_LEFT + BAR_THICKNESS / 2, 22),
            TextStyle::from(("sans-serif", 13).into_font()).pos(centre),
        ))?;
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(45)
            .margin_bottom(65)
            .margin_left(BAR_LEFT as u32)
            .margin_right(BAR_WIDTH - (BAR_LEFT + BAR_THICKNESS) as u32)
            .build_cartesian_2d(0.0..1.0, lo..(lo + span))?;
        let steps = 100;
        bar.draw_series((0..steps).map(|k| {
            let a = lo + span * k as f64 / steps as f64;
            let b = lo + span * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                viridis((k as f64 + 0.5) / steps as f64).filled(),
            )
        }))?;
        bar.draw_series(std::iter::once(Rectangle::new(
            [(0.0, lo), (1.0, lo + span)],
            BLACK.mix(0.6),
        )))?;
        let base = bar_area.get_base_pixel();
        let left = TextStyle::from(("sans-serif", 12).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        for k in 0..=BAR_TICKS {
            let v = lo + span * k as f64 / BAR_TICKS as f64;
            let (px, py) = bar.backend_coord(&(1.0, v));
            let (x, y) = (px - base.0, py - base.1);
            bar_area.draw(&PathElement::new(vec![(x, y), (x + 4, y)], BLACK))?;
            bar_area.draw(&Text::new(
                plot::format_tick(v, (lo, lo + span)),
                (x + 7, y),
                left.clone(),
            ))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_three_digit_labels() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(three_digits(123.456), "123");
        assert_eq!(three_digits(1.23456), "1.23");
        assert_eq!(three_digits(0.0123456), "0.0123");
        assert_eq!(three_digits(2.6e8), "2.60e8");
    }
}
