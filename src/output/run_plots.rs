//! Plots of a time-domain result file (PNG and SVG through [`plot::write_figure`]).
//!
//! The plots are drawn from the file read back after the run (so memory stays bounded while
//! the run goes):
//! - `probes`: rail displacement, sleeper displacement (sleeper nearest each probe) and pad
//!   force against time, one panel each, one curve per probe;
//! - `loads`: force and position of every load against time;
//! - `snapshots` (or `snapshots_01`, `snapshots_02`, ... when there are more than
//!   [`SNAPSHOTS_PER_FIGURE`]): one panel per snapshot time, the rail displacement as a line
//!   along x and the sleeper displacements as markers (as Fig. 2 of the source paper), all
//!   panels with the same y range.
//!
//! Displacements are drawn in mm and forces in kN (the file holds m and N); positive values are
//! downward displacement and compressive force, as the axis labels say. Long histories are
//! reduced to the minimum and maximum of each of [`HISTORY_BUCKETS`] time buckets, which keeps
//! every peak visible.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::output::atomic;
use crate::output::hdf5::{read_run, RunData, Table};
use crate::output::plot::{write_figure, Figure, Panel, Series};

/// Most snapshot panels drawn in one figure; more snapshots give several numbered figures.
pub const SNAPSHOTS_PER_FIGURE: usize = 4;

/// Number of time buckets a history is reduced to (two points each: minimum and maximum).
pub const HISTORY_BUCKETS: usize = 1500;

/// Displacement plot unit: m to mm.
const MM: f64 = 1e3;
/// Force plot unit: N to kN.
const KN: f64 = 1e-3;

/// File stems (without extension) of the figures written for a run with `probes` probes,
/// `loads` loads and `snapshots` snapshots; each stem gives a `.png` and a `.svg`.
pub fn plot_stems(probes: usize, loads: usize, snapshots: usize) -> Vec<String> {
    let mut stems = Vec::new();
    if probes > 0 {
        stems.push("probes".to_string());
    }
    if loads > 0 {
        stems.push("loads".to_string());
    }
    let pages = snapshots.div_ceil(SNAPSHOTS_PER_FIGURE);
    if pages == 1 {
        stems.push("snapshots".to_string());
    } else {
        stems.extend((1..=pages).map(|p| format!("snapshots_{p:02}")));
    }
    stems
}

/// Refuses to go on if a plot file that would be written exists and `force` is not set (to be
/// called before a long run, so that it does not fail at the end).
pub fn check_plots_writable(
    dir: &Path,
    probes: usize,
    loads: usize,
    snapshots: usize,
    force: bool,
) -> Result<()> {
    for stem in plot_stems(probes, loads, snapshots) {
        for ext in ["png", "svg"] {
            atomic::check_writable(&dir.join(format!("{stem}.{ext}")), force)?;
        }
    }
    Ok(())
}

/// Reads the result file `result` and writes its plots into `dir` (created if needed); an
/// existing plot file is replaced only with `force`. Returns the files written.
pub fn plot_result_file(result: &Path, dir: &Path, force: bool) -> Result<Vec<PathBuf>> {
    let data = read_run(result)?;
    plot_run(&data, dir, force)
}

/// Writes the plots of `data` into `dir` (see the [module docs](self)). Returns the files
/// written.
pub fn plot_run(data: &RunData, dir: &Path, force: bool) -> Result<Vec<PathBuf>> {
    let p = &data.probes;
    let loads = data.load.force.columns;
    let snapshots = data.snapshots.time.len();
    check_plots_writable(dir, p.x.len(), loads, snapshots, force)?;
    let mut written = Vec::new();
    if !p.x.is_empty() {
        written.extend(write_figure(&probe_figure(data), dir, "probes", force)?);
    }
    if loads > 0 {
        written.extend(write_figure(&load_figure(data), dir, "loads", force)?);
    }
    let stems = plot_stems(0, 0, snapshots);
    for (page, stem) in snapshot_figures(data)?.iter().zip(stems) {
        written.extend(write_figure(page, dir, &stem, force)?);
    }
    Ok(written)
}

/// Reduces a history to the minimum and maximum of each of `buckets` consecutive groups of
/// samples, in time order (the curve's envelope and every peak are kept).
pub fn min_max_decimate(time: &[f64], values: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    let n = time.len().min(values.len());
    if n <= 2 * buckets || buckets == 0 {
        return (time[..n].to_vec(), values[..n].to_vec());
    }
    let mut t = Vec::with_capacity(2 * buckets);
    let mut v = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let (start, end) = (b * n / buckets, (b + 1) * n / buckets);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if values[i] < values[lo] {
                lo = i;
            }
            if values[i] > values[hi] {
                hi = i;
            }
        }
        let (first, second) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        t.push(time[first]);
        v.push(values[first]);
        if second != first {
            t.push(time[second]);
            v.push(values[second]);
        }
    }
    (t, v)
}

fn history(label: String, time: &[f64], table: &Table, column: usize, scale: f64) -> Series {
    let values: Vec<f64> = table.column(column).iter().map(|v| v * scale).collect();
    let (t, v) = min_max_decimate(time, &values, HISTORY_BUCKETS);
    Series::line(label, t, v)
}

fn probe_figure(data: &RunData) -> Figure {
    let p = &data.probes;
    let t = &data.time;
    let at = |x: f64| format!("x = {} m", format_number(x));
    let panel = |title: &str, y_label: &str, series: Vec<Series>| Panel {
        title: title.to_string(),
        x_label: "time [s]".into(),
        y_label: y_label.to_string(),
        series,
        y_range: None,
    };
    let rail = (0..p.x.len())
        .map(|j| {
            history(
                format!("probe {}", at(p.x[j])),
                t,
                &p.rail_displacement,
                j,
                MM,
            )
        })
        .collect();
    let sleeper = (0..p.x.len())
        .map(|j| {
            history(
                format!("sleeper {} (probe {})", at(p.sleeper_x[j]), at(p.x[j])),
                t,
                &p.sleeper_displacement,
                j,
                MM,
            )
        })
        .collect();
    let pad = (0..p.x.len())
        .map(|j| {
            history(
                format!("sleeper {}", at(p.sleeper_x[j])),
                t,
                &p.pad_force,
                j,
                KN,
            )
        })
        .collect();
    Figure::new(vec![
        panel(
            "Rail displacement at the probes",
            "rail displacement [mm], + down",
            rail,
        ),
        panel(
            "Displacement of the sleeper nearest each probe",
            "sleeper displacement [mm], + down",
            sleeper,
        ),
        panel(
            "Pad force of the sleeper nearest each probe",
            "pad force [kN], + compression",
            pad,
        ),
    ])
}

fn load_figure(data: &RunData) -> Figure {
    let t = &data.time;
    let loads = data.load.force.columns;
    let force = (0..loads)
        .map(|j| history(format!("load {}", j + 1), t, &data.load.force, j, KN))
        .collect();
    let position = (0..loads)
        .map(|j| history(format!("load {}", j + 1), t, &data.load.position, j, 1.0))
        .collect();
    Figure::new(vec![
        Panel {
            title: "Load force".into(),
            x_label: "time [s]".into(),
            y_label: "force [kN], + down".into(),
            series: force,
            y_range: None,
        },
        Panel {
            title: "Load position".into(),
            x_label: "time [s]".into(),
            y_label: "position x [m]".into(),
            series: position,
            y_range: None,
        },
    ])
}

/// The x window of the snapshot panels: where some snapshot's rail displacement reaches 1% of
/// the largest one, widened by two sleeper spacings on each side (the whole track if the
/// displacement is zero everywhere).
fn snapshot_window(data: &RunData) -> (f64, f64) {
    let s = &data.snapshots;
    let x = &s.x_rail;
    let (first, last) = (
        x.first().copied().unwrap_or(0.0),
        x.last().copied().unwrap_or(0.0),
    );
    let peak = s.rail_displacement.max_abs();
    if peak <= 0.0 {
        return (first, last);
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..s.rail_displacement.rows {
        for (xi, w) in x.iter().zip(s.rail_displacement.row(k)) {
            if w.abs() >= 0.01 * peak {
                lo = lo.min(*xi);
                hi = hi.max(*xi);
            }
        }
    }
    let spacing = match s.x_sleeper.as_slice() {
        [a, b, ..] => (b - a).abs(),
        _ => 0.0,
    };
    (
        (lo - 2.0 * spacing).max(first),
        (hi + 2.0 * spacing).min(last),
    )
}

fn snapshot_figures(data: &RunData) -> Result<Vec<Figure>> {
    let s = &data.snapshots;
    if s.time.is_empty() {
        return Ok(Vec::new());
    }
    let (lo, hi) = snapshot_window(data);
    let x_label = match (s.x_rail.first(), s.x_rail.last()) {
        (Some(&first), Some(&last)) if lo > first || hi < last => format!(
            "x along the track [m] (shown where |w| >= 1% of its peak; track {} to {} m)",
            format_number(first),
            format_number(last)
        ),
        _ => "x along the track [m]".to_string(),
    };
    let inside = |x: &[f64], row: &[f64]| -> (Vec<f64>, Vec<f64>) {
        x.iter()
            .zip(row)
            .filter(|(xi, _)| (lo..=hi).contains(*xi))
            .map(|(xi, w)| (*xi, w * MM))
            .unzip()
    };
    let mut panels = Vec::with_capacity(s.time.len());
    let (mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..s.time.len() {
        let (xr, wr) = inside(&s.x_rail, s.rail_displacement.row(k));
        let (xs, ws) = inside(&s.x_sleeper, s.sleeper_displacement.row(k));
        for w in wr.iter().chain(&ws).filter(|w| w.is_finite()) {
            y_lo = y_lo.min(*w);
            y_hi = y_hi.max(*w);
        }
        panels.push(Panel {
            title: format!("Rail and sleepers at t = {} s", format_number(s.time[k])),
            x_label: x_label.clone(),
            y_label: "displacement [mm], + down".into(),
            series: vec![
                Series::line("rail", xr, wr),
                Series::markers("sleepers", xs, ws),
            ],
            y_range: None,
        });
    }
    if y_lo > y_hi {
        return Err(Error::Output(
            "plot: the snapshots hold no finite displacement".into(),
        ));
    }
    // One y range for every panel of every figure, symmetric enough to show zero.
    let range = (y_lo.min(0.0), y_hi.max(0.0));
    let range = if range.1 > range.0 {
        range
    } else {
        (-1.0, 1.0)
    };
    let mut figures = Vec::new();
    let mut panels = panels.into_iter().peekable();
    while panels.peek().is_some() {
        let page: Vec<Panel> = panels
            .by_ref()
            .take(SNAPSHOTS_PER_FIGURE)
            .map(|mut p| {
                p.y_range = Some(range);
                p
            })
            .collect();
        figures.push(Figure::new(page));
    }
    Ok(figures)
}

/// Short decimal text of a number: up to 6 decimals, trailing zeros removed.
fn format_number(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_every_peak_and_time_order() {
        let t: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-5).collect();
        let mut v: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 7.0 * t).sin())
            .collect();
        v[54_321] = 3.0;
        v[77_777] = -2.5;
        let (dt, dv) = min_max_decimate(&t, &v, 500);
        assert!(dv.len() <= 1000);
        assert!(dt.windows(2).all(|w| w[0] < w[1]));
        assert!(dv.contains(&3.0) && dv.contains(&-2.5));
        let short = min_max_decimate(&t[..50], &v[..50], 500);
        assert_eq!(short.1, v[..50].to_vec());
    }

    #[test]
    fn stems_page_the_snapshots() {
        assert_eq!(plot_stems(2, 1, 3), ["probes", "loads", "snapshots"]);
        assert_eq!(plot_stems(0, 0, 0), Vec::<String>::new());
        assert_eq!(
            plot_stems(1, 0, 5),
            ["probes", "snapshots_01", "snapshots_02"]
        );
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(format_number(0.3), "0.3");
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(0.00450), "0.0045");
        assert_eq!(format_number(12.0), "12");
    }
}
