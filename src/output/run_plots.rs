//! Plots of a time-domain result file (PNG and SVG through [`plot::write_figure`]).
//!
//! The plots are drawn from the file read back after the run (so memory stays bounded while
//! the run goes), each named after the result file: `NAME_probes.png` and `.svg` for
//! `NAME.h5` ([`plot_name`]), so that runs of other names share a plot folder; a run replaces
//! (with `force`) and removes its own older plots only ([`is_plot_of`]):
//! - `probes`: rail displacement, sleeper displacement (sleeper nearest each probe) and pad
//!   force against time, one panel each, one curve per probe (a sleeper watched by several
//!   probes is drawn once). The time window is chosen from the response: up to where it stays
//!   below [`QUIET_FRACTION`] of its peak (plus a tenth), the whole record when that is most of
//!   it; the titles say what is shown;
//! - `bowl` (runs with a moving load): the same quantities against the load's position
//!   relative to each probe (the deflection bowl), where the response is above
//!   [`QUIET_FRACTION`] of its peak;
//! - `loads`: force of every load against time (windowed like the probes), and the position
//!   of the loads that move;
//! - `snapshots` (or `snapshots_01`, `snapshots_02`, ... when there are more than
//!   [`SNAPSHOTS_PER_FIGURE`]): one panel per snapshot time, the rail displacement as a line
//!   along x and the sleeper displacements as markers (as Fig. 2 of the source paper), all
//!   panels with the same y range; under a moving load each panel shows the deflection bowl
//!   around the load;
//! - `supports` (runs with hanging sleepers): each sleeper's ballast contact force and
//!   compression against time ([`crate::output::support_plots`]);
//! - `vehicle` (runs with vehicles): contact force, wheel and rail displacement and the
//!   irregularity under each wheel against its position ([`crate::output::vehicle_plots`]).
//!
//! Units are chosen from the data (mm, µm or nm; kN or N; s or ms), so that tick labels are
//! plain numbers; the file holds SI values. Positive values are downward displacement and
//! compressive force, as the axis labels say. Long histories are reduced to the minimum and
//! maximum of each of [`HISTORY_BUCKETS`] time buckets, which keeps every peak visible.

use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::output::atomic;
use crate::output::hdf5::{read_run, RunData, Table};
use crate::output::plot::{
    force_unit, length_unit, time_unit, write_figure, Figure, Panel, Series, Unit,
};

/// Most snapshot panels drawn in one figure; more snapshots give several numbered figures.
pub const SNAPSHOTS_PER_FIGURE: usize = 4;

pub use crate::output::plot::HISTORY_BUCKETS;

/// Fraction of its peak below which a response counts as quiet: the probe histories end
/// where every response stays below it, the bowl spans where one is above it.
pub const QUIET_FRACTION: f64 = 0.01;

/// The kinds of figure a run writes; each is the file `NAME_kind.png` and `.svg` (the
/// snapshots paged as `NAME_snapshots_01`, `NAME_snapshots_02`, ...), `NAME` being the result
/// file's stem ([`plot_name`]).
pub const PLOT_KINDS: [&str; 7] = [
    "probes",
    "bowl",
    "loads",
    "snapshots",
    crate::output::envelope_plot::ENVELOPE_STEM,
    crate::output::vehicle_plots::VEHICLE_STEM,
    crate::output::support_plots::SUPPORT_STEM,
];

/// The name the plots of the result file `result` carry: its file stem (`results/a.h5`:
/// `a`), as the frequency-domain commands name theirs after the scenario (whose stem is a
/// run's default result name).
pub fn plot_name(result: &Path) -> String {
    result
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "run".into())
}

/// File stems (without extension) of the figures written for a run named `name` with
/// `probes` probes, `loads` loads (`moving`: one of them moves) and `snapshots` snapshots;
/// each stem gives a `.png` and a `.svg`. (The envelope, vehicle and support figures are
/// added when the file holds them: `NAME_envelopes`, `NAME_vehicle`, `NAME_supports`.)
pub fn plot_stems(
    name: &str,
    probes: usize,
    loads: usize,
    moving: bool,
    snapshots: usize,
) -> Vec<String> {
    let mut stems = Vec::new();
    if probes > 0 {
        stems.push(format!("{name}_probes"));
        if moving {
            stems.push(format!("{name}_bowl"));
        }
    }
    if loads > 0 {
        stems.push(format!("{name}_loads"));
    }
    let pages = snapshots.div_ceil(SNAPSHOTS_PER_FIGURE);
    if pages == 1 {
        stems.push(format!("{name}_snapshots"));
    } else {
        stems.extend((1..=pages).map(|p| format!("{name}_snapshots_{p:02}")));
    }
    stems
}

/// Whether `file_name` is a plot file of the run named `name`: `NAME_KIND.png` or `.svg`
/// for a kind of [`PLOT_KINDS`], or a snapshot page `NAME_snapshots_NN` (digits). The
/// plots of another name never match (`a_probes.png` is not a plot of `a_b`, nor
/// `a_b_probes.png` one of `a`).
pub fn is_plot_of(name: &str, file_name: &str) -> bool {
    let Some(stem) = file_name
        .strip_suffix(".png")
        .or_else(|| file_name.strip_suffix(".svg"))
    else {
        return false;
    };
    let Some(kind) = stem
        .strip_prefix(name)
        .and_then(|rest| rest.strip_prefix('_'))
    else {
        return false;
    };
    if PLOT_KINDS.contains(&kind) {
        return true;
    }
    kind.strip_prefix("snapshots_")
        .is_some_and(|page| !page.is_empty() && page.bytes().all(|b| b.is_ascii_digit()))
}

/// The plot files of the run named `name` in `dir` (none when `dir` does not exist).
fn plots_of(dir: &Path, name: &str) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .filter(|e| is_plot_of(name, &e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    files.sort();
    files
}

/// Refuses to go on if a plot file of the run whose result file is `result` exists in `dir`
/// and `force` is not set (to be called before a long run, so that it does not fail at the
/// end): any file of that run's plot names counts, written now or by an earlier run of the
/// same name.
pub fn check_plots_writable(dir: &Path, result: &Path, force: bool) -> Result<()> {
    if force {
        return Ok(());
    }
    match plots_of(dir, &plot_name(result)).into_iter().next() {
        Some(existing) => Err(Error::OutputExists(existing)),
        None => Ok(()),
    }
}

/// Reads the result file `result` and writes its plots into `dir` (created if needed), named
/// after the result file ([`plot_name`], [`plot_stems`]); an existing plot file of that name
/// is replaced only with `force`, and then the run's older plots that this one does not
/// write (e.g. `NAME_snapshots_07` of a run with more snapshots) are removed; the plots of
/// other names are never touched. Returns the files written.
pub fn plot_result_file(result: &Path, dir: &Path, force: bool) -> Result<Vec<PathBuf>> {
    check_plots_writable(dir, result, force)?;
    let name = plot_name(result);
    let data = read_run(result)?;
    let mut written = plot_run(&data, dir, &name, force)?;
    written.extend(crate::output::envelope_plot::plot_envelopes(
        result, dir, &name, force,
    )?);
    written.extend(crate::output::vehicle_plots::plot_vehicles(
        result, dir, &name, force,
    )?);
    written.extend(crate::output::support_plots::plot_supports(
        result, dir, &name, force,
    )?);
    for stale in plots_of(dir, &name) {
        if !written.contains(&stale) {
            std::fs::remove_file(&stale).map_err(|e| {
                Error::Output(format!(
                    "cannot remove the older plot {}: {e}",
                    stale.display()
                ))
            })?;
        }
    }
    Ok(written)
}

/// Writes the plots of `data` into `dir` under the run name `name` (see the
/// [module docs](self) and [`plot_stems`]). Returns the files written.
pub fn plot_run(data: &RunData, dir: &Path, name: &str, force: bool) -> Result<Vec<PathBuf>> {
    let p = &data.probes;
    let loads = data.load.force.columns;
    let snapshots = data.snapshots.time.len();
    let moving = moving_load(data);
    for stem in plot_stems(name, p.x.len(), loads, moving.is_some(), snapshots) {
        for ext in ["png", "svg"] {
            atomic::check_writable(&dir.join(format!("{stem}.{ext}")), force)?;
        }
    }
    let mut written = Vec::new();
    if !p.x.is_empty() {
        let stem = format!("{name}_probes");
        written.extend(write_figure(&probe_figure(data), dir, &stem, force)?);
        if let Some(load) = moving {
            let stem = format!("{name}_bowl");
            written.extend(write_figure(&bowl_figure(data, load), dir, &stem, force)?);
        }
    }
    if loads > 0 {
        let stem = format!("{name}_loads");
        written.extend(write_figure(&load_figure(data), dir, &stem, force)?);
    }
    let stems = plot_stems(name, 0, 0, false, snapshots);
    for (page, stem) in snapshot_figures(data, moving)?.iter().zip(stems) {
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

/// The first load whose position changes during the record.
fn moving_load(data: &RunData) -> Option<usize> {
    let position = &data.load.position;
    (0..position.columns).find(|&j| {
        let column = position.column(j);
        column
            .iter()
            .any(|x| (x - column[0]).abs() > 1e-9 * (1.0 + column[0].abs()))
    })
}

/// A history of column `column` of `table`, times `unit`, over the rows `rows`, against
/// `abscissa` (time or distance), reduced by [`min_max_decimate`].
fn curve(
    label: String,
    abscissa: &[f64],
    table: &Table,
    column: usize,
    rows: Range<usize>,
    unit: Unit,
) -> Series {
    let values: Vec<f64> = table.column(column)[rows.clone()]
        .iter()
        .map(|v| v * unit.per_si)
        .collect();
    let (t, v) = min_max_decimate(&abscissa[rows], &values, HISTORY_BUCKETS);
    Series::line(label, t, v)
}

/// First and last time [s] at which a column of `table` reaches [`QUIET_FRACTION`] of the
/// table's peak (`None` for a table of zeros).
fn active_span(time: &[f64], table: &Table) -> Option<(f64, f64)> {
    let peak = table.max_abs();
    if peak <= 0.0 {
        return None;
    }
    let loud = |i: &usize| {
        table
            .row(*i)
            .iter()
            .any(|v| v.abs() >= QUIET_FRACTION * peak)
    };
    let rows = table.rows.min(time.len());
    let first = (0..rows).find(loud)?;
    let last = (0..rows).rev().find(loud)?;
    Some((time[first], time[last]))
}

/// The time window of a plot of `tables`: the rows to draw, and a title suffix saying what
/// is shown. The window runs from where the first table first reaches [`QUIET_FRACTION`] of
/// its peak to where the last one does so for the last time, widened by a tenth on each side
/// (from the record's start when that is near); the whole record when that is 80 % of it or
/// more.
fn time_window(time: &[f64], tables: &[&Table]) -> (Range<usize>, String) {
    let whole = (0..time.len(), String::new());
    let (Some(&first), Some(&last)) = (time.first(), time.last()) else {
        return whole;
    };
    let total = last - first;
    let Some((on, off)) = tables
        .iter()
        .filter_map(|t| active_span(time, t))
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    else {
        return whole;
    };
    let margin = 0.1 * (off - on);
    let (start, end) = (on - margin, off + margin);
    // From the start when the quiet lead-in would be less than a tenth of the window.
    let start = if start - first < 0.1 * (end - first) {
        first
    } else {
        start
    };
    if total <= 0.0 || end - start >= 0.8 * total {
        return whole;
    }
    // A few rows more at each end, so that the quiet ends show (and a spike has some width).
    let low = time
        .iter()
        .take_while(|&&t| t < start)
        .count()
        .saturating_sub(5);
    let high = (time.iter().take_while(|&&t| t <= end).count() + 5).min(time.len());
    let (shown_from, shown_to) = (time[low] - first, time[high - 1] - first);
    let unit = time_unit(total);
    let short = time_unit(shown_to);
    let quiet = format_number(100.0 * QUIET_FRACTION);
    let what = if low == 0 {
        format!(
            ", first {} of {} (below {quiet} % of the peak after {})",
            format_time(shown_to, short),
            format_time(total, unit),
            format_time(off - first, short)
        )
    } else {
        format!(
            ", {} to {} of {} (below {quiet} % of the peak outside {} to {})",
            format_time(shown_from, short),
            format_time(shown_to, short),
            format_time(total, unit),
            format_time(on - first, short),
            format_time(off - first, short)
        )
    };
    (low..high, what)
}

/// `21 ms`, `0.5 s`.
fn format_time(t: f64, unit: Unit) -> String {
    format!("{} {}", format_significant(t * unit.per_si), unit.symbol)
}

/// Up to three significant digits, no trailing zeros.
fn format_significant(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (2 - v.abs().log10().floor() as i32).clamp(0, 9) as usize;
    format_number(format!("{v:.decimals$}").parse().unwrap_or(v))
}

/// For each distinct sleeper watched by the probes: its position and the probes watching it
/// (their indices), in probe order.
fn watched_sleepers(sleeper_x: &[f64]) -> Vec<(f64, Vec<usize>)> {
    let mut sleepers: Vec<(f64, Vec<usize>)> = Vec::new();
    for (j, &x) in sleeper_x.iter().enumerate() {
        match sleepers.iter_mut().find(|(s, _)| (s - x).abs() < 1e-9) {
            Some((_, probes)) => probes.push(j),
            None => sleepers.push((x, vec![j])),
        }
    }
    sleepers
}

/// `sleeper x = 0 m (probes x = 0, 0.3 m)`.
fn sleeper_label(sleeper: f64, probes: &[usize], probe_x: &[f64]) -> String {
    let xs: Vec<String> = probes.iter().map(|&j| format_number(probe_x[j])).collect();
    let noun = if probes.len() > 1 { "probes" } else { "probe" };
    format!(
        "sleeper x = {} m ({noun} x = {} m)",
        format_number(sleeper),
        xs.join(", ")
    )
}

/// The three probe panels (rail, sleeper, pad) over the rows `rows` against `abscissa(x)`,
/// the abscissa of each row for a curve of the rail or sleeper at `x` [m].
fn probe_panels(
    data: &RunData,
    rows: Range<usize>,
    abscissa: &dyn Fn(f64) -> Vec<f64>,
    x_label: &str,
    titles: [String; 3],
) -> Vec<Panel> {
    let p = &data.probes;
    let sleepers = watched_sleepers(&p.sleeper_x);
    let length = length_unit(
        p.rail_displacement
            .max_abs()
            .max(p.sleeper_displacement.max_abs()),
    );
    let force = force_unit(p.pad_force.max_abs());
    let rail = (0..p.x.len())
        .map(|j| {
            curve(
                format!("probe x = {} m", format_number(p.x[j])),
                &abscissa(p.x[j]),
                &p.rail_displacement,
                j,
                rows.clone(),
                length,
            )
            .with_colour(j)
        })
        .collect();
    let per_sleeper = |table: &Table, unit: Unit| -> Vec<Series> {
        sleepers
            .iter()
            .map(|(x, probes)| {
                let j = probes[0];
                curve(
                    sleeper_label(*x, probes, &p.x),
                    &abscissa(*x),
                    table,
                    j,
                    rows.clone(),
                    unit,
                )
                .with_colour(j)
            })
            .collect()
    };
    let [rail_title, sleeper_title, pad_title] = titles;
    let panel = |title: String, y_label: String, series: Vec<Series>| Panel {
        title,
        x_label: x_label.to_string(),
        y_label,
        series,
        y_range: None,
    };
    // Two rails: the usual tables hold the left rail; the right one gets its own panel (and
    // unit: a blow on one rail leaves the other some 30 dB lower).
    let right_panel = p.right.as_ref().map(|right| {
        let unit = length_unit(right.rail_displacement.max_abs());
        let series = (0..p.x.len())
            .map(|j| {
                curve(
                    format!("probe x = {} m", format_number(p.x[j])),
                    &abscissa(p.x[j]),
                    &right.rail_displacement,
                    j,
                    rows.clone(),
                    unit,
                )
                .with_colour(j)
            })
            .collect();
        panel(
            rail_title.replacen("Rail displacement", "Right rail displacement", 1),
            format!("right rail displacement [{}], + down", unit.symbol),
            series,
        )
    });
    let (rail_title, sleeper_title, pad_title) = if right_panel.is_some() {
        (
            rail_title.replacen("Rail displacement", "Left rail displacement", 1),
            sleeper_title.replacen("Displacement of the sleeper", "Bounce of the sleeper", 1),
            pad_title.replacen("Pad force", "Left pad force", 1),
        )
    } else {
        (rail_title, sleeper_title, pad_title)
    };
    let mut panels = vec![
        panel(
            rail_title,
            format!("rail displacement [{}], + down", length.symbol),
            rail,
        ),
        panel(
            sleeper_title,
            format!("sleeper displacement [{}], + down", length.symbol),
            per_sleeper(&p.sleeper_displacement, length),
        ),
        panel(
            pad_title,
            format!("pad force [{}], + compression", force.symbol),
            per_sleeper(&p.pad_force, force),
        ),
    ];
    if let Some(right) = right_panel {
        panels.insert(1, right);
    }
    panels
}

/// The time unit for the rows `rows` of `time` (by the latest time shown) and the times in it.
fn time_axis(time: &[f64], rows: &Range<usize>) -> (Unit, Vec<f64>) {
    let latest = rows
        .clone()
        .last()
        .and_then(|i| time.get(i))
        .map_or(0.0, |t| t.abs());
    let unit = time_unit(latest);
    (unit, time.iter().map(|t| t * unit.per_si).collect())
}

fn probe_figure(data: &RunData) -> Figure {
    let p = &data.probes;
    let (rows, shown) = time_window(
        &data.time,
        &[&p.rail_displacement, &p.sleeper_displacement, &p.pad_force],
    );
    let (unit, time) = time_axis(&data.time, &rows);
    Figure::new(probe_panels(
        data,
        rows,
        &|_| time.clone(),
        &format!("time [{}]", unit.symbol),
        [
            format!("Rail displacement at the probes{shown}"),
            format!("Displacement of the sleeper nearest each probe{shown}"),
            format!("Pad force of that sleeper{shown}"),
        ],
    ))
}

fn load_figure(data: &RunData) -> Figure {
    let loads = data.load.force.columns;
    let (rows, shown) = time_window(&data.time, &[&data.load.force]);
    let (unit, time) = time_axis(&data.time, &rows);
    let force = force_unit(data.load.force.max_abs());
    let moves = |j: usize| {
        let x = data.load.position.column(j);
        x.iter()
            .any(|v| (v - x[0]).abs() > 1e-9 * (1.0 + x[0].abs()))
    };
    let label = |j: usize| {
        if moves(j) {
            format!("load {}", j + 1)
        } else {
            format!(
                "load {} at x = {} m",
                j + 1,
                format_number(data.load.position.get(0, j))
            )
        }
    };
    let mut panels = vec![Panel {
        title: format!("Load force{shown}"),
        x_label: format!("time [{}]", unit.symbol),
        y_label: format!("force [{}], + down", force.symbol),
        series: (0..loads)
            .map(|j| curve(label(j), &time, &data.load.force, j, rows.clone(), force))
            .collect(),
        y_range: None,
    }];
    let moving: Vec<usize> = (0..loads).filter(|&j| moves(j)).collect();
    if !moving.is_empty() {
        let (unit, time) = time_axis(&data.time, &(0..data.time.len()));
        let metres = Unit {
            symbol: "m",
            per_si: 1.0,
        };
        panels.push(Panel {
            title: "Position of the moving loads".into(),
            x_label: format!("time [{}]", unit.symbol),
            y_label: "position x [m]".into(),
            series: moving
                .iter()
                .map(|&j| {
                    curve(
                        label(j),
                        &time,
                        &data.load.position,
                        j,
                        0..data.time.len(),
                        metres,
                    )
                    .with_colour(j)
                })
                .collect(),
            y_range: None,
        });
    }
    Figure::new(panels)
}

/// The deflection bowl: each probe's response against the position of load `load` relative
/// to the probe (the sleeper's responses relative to the sleeper), where some response is
/// above [`QUIET_FRACTION`] of its peak, widened by two sleeper spacings.
fn bowl_figure(data: &RunData, load: usize) -> Figure {
    let p = &data.probes;
    let position = data.load.position.column(load);
    let rows = data.time.len().min(position.len());
    let (t0, t1) = (data.time[0], data.time[rows - 1]);
    let speed = (position[rows - 1] - position[0]) / (t1 - t0);
    // Relative positions where a response is above the quiet level.
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (table, xs) in [
        (&p.rail_displacement, &p.x),
        (&p.sleeper_displacement, &p.sleeper_x),
        (&p.pad_force, &p.sleeper_x),
    ] {
        let peak = table.max_abs();
        for (i, load_x) in position.iter().enumerate().take(rows) {
            for (v, x) in table.row(i).iter().zip(xs.iter()) {
                if v.abs() >= QUIET_FRACTION * peak && peak > 0.0 {
                    lo = lo.min(load_x - x);
                    hi = hi.max(load_x - x);
                }
            }
        }
    }
    // Two sleeper spacings on each side (a tenth of the span if the file has no sleepers).
    let margin = match data.snapshots.x_sleeper.as_slice() {
        [a, b, ..] => 2.0 * (b - a).abs(),
        _ => 0.1 * (hi - lo),
    };
    let (lo, hi) = if lo <= hi {
        (lo - margin, hi + margin)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    };
    let abscissa = |x: f64| -> Vec<f64> {
        position[..rows]
            .iter()
            .map(|pos| {
                let d = pos - x;
                if (lo..=hi).contains(&d) {
                    d
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    let direction = if speed >= 0.0 { "+x" } else { "-x" };
    let about = format!(
        "against the position of load {} relative to it ({} km/h towards {direction})",
        load + 1,
        format_significant(3.6 * speed.abs())
    );
    let mut figure = Figure::new(probe_panels(
        data,
        0..rows,
        &abscissa,
        &format!(
            "x_load - x [m]: the load's position relative to the probe or sleeper ({} before it \
             passes, {} after)",
            if speed >= 0.0 { "< 0" } else { "> 0" },
            if speed >= 0.0 { "> 0" } else { "< 0" }
        ),
        [
            format!("Deflection bowl: rail displacement at each probe {about}"),
            format!("Sleeper displacement {about}"),
            format!("Pad force {about}"),
        ],
    ));
    figure.panel_height = 400;
    figure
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

/// Position [m] of load `load` at time `t` [s], interpolated between the recorded rows.
fn load_position_at(data: &RunData, load: usize, t: f64) -> f64 {
    let x = data.load.position.column(load);
    let time = &data.time;
    let n = time.len().min(x.len());
    if n == 0 {
        return 0.0;
    }
    let i = time[..n].partition_point(|&ti| ti <= t);
    if i == 0 {
        return x[0];
    }
    if i >= n {
        return x[n - 1];
    }
    let (t0, t1) = (time[i - 1], time[i]);
    let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
    x[i - 1] + f * (x[i] - x[i - 1])
}

/// The window of the snapshots relative to the moving load `load`: the offsets
/// `x - x_load` where some snapshot's rail displacement reaches 1 % of the largest one,
/// widened by two sleeper spacings on each side (the deflection bowl travels with the load);
/// with each snapshot's load position. `None` when the displacement is zero everywhere.
fn bowl_window(data: &RunData, load: usize) -> Option<((f64, f64), Vec<f64>)> {
    let s = &data.snapshots;
    let peak = s.rail_displacement.max_abs();
    if peak <= 0.0 {
        return None;
    }
    let at: Vec<f64> = s
        .time
        .iter()
        .map(|&t| load_position_at(data, load, t))
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, x_load) in at.iter().enumerate().take(s.rail_displacement.rows) {
        for (xi, w) in s.x_rail.iter().zip(s.rail_displacement.row(k)) {
            if w.abs() >= 0.01 * peak {
                lo = lo.min(xi - x_load);
                hi = hi.max(xi - x_load);
            }
        }
    }
    let spacing = match s.x_sleeper.as_slice() {
        [a, b, ..] => (b - a).abs(),
        _ => 0.0,
    };
    (lo <= hi).then_some(((lo - 2.0 * spacing, hi + 2.0 * spacing), at))
}

/// The snapshot figures (pages of [`SNAPSHOTS_PER_FIGURE`] panels). With a moving load
/// (`moving`: its index) each panel shows the deflection bowl around the load
/// ([`bowl_window`]); otherwise all panels show where the rail moves ([`snapshot_window`]).
fn snapshot_figures(data: &RunData, moving: Option<usize>) -> Result<Vec<Figure>> {
    let s = &data.snapshots;
    if s.time.is_empty() {
        return Ok(Vec::new());
    }
    let (first, last) = (
        s.x_rail.first().copied().unwrap_or(0.0),
        s.x_rail.last().copied().unwrap_or(0.0),
    );
    let bowl = moving.and_then(|load| bowl_window(data, load).map(|w| (load, w)));
    let fixed = snapshot_window(data);
    let window = |k: usize| -> (f64, f64) {
        match &bowl {
            Some((_, ((lo, hi), at))) => ((at[k] + lo).max(first), (at[k] + hi).min(last)),
            None => fixed,
        }
    };
    let x_label = match &bowl {
        Some((load, ((lo, hi), _))) => format!(
            "x along the track [m] (the bowl around load {}: x_load {} to x_load + {} m, where \
             |w| >= 1% of its peak; track {} to {} m)",
            load + 1,
            if *lo < 0.0 {
                format!("- {}", format_significant(-lo))
            } else {
                format!("+ {}", format_significant(*lo))
            },
            format_significant(*hi),
            format_number(first),
            format_number(last)
        ),
        None => {
            let (lo, hi) = fixed;
            if lo > first || hi < last {
                format!(
                    "x along the track [m] (shown where |w| >= 1% of its peak; track {} to {} m)",
                    format_number(first),
                    format_number(last)
                )
            } else {
                "x along the track [m]".to_string()
            }
        }
    };
    let unit = length_unit(
        s.rail_displacement
            .max_abs()
            .max(s.sleeper_displacement.max_abs()),
    );
    let inside = |(lo, hi): (f64, f64), x: &[f64], row: &[f64]| -> (Vec<f64>, Vec<f64>) {
        x.iter()
            .zip(row)
            .filter(|(xi, _)| (lo..=hi).contains(*xi))
            .map(|(xi, w)| (*xi, w * unit.per_si))
            .unzip()
    };
    let clock = time_unit(s.time.iter().fold(0.0, |m: f64, t| m.max(t.abs())));
    let mut panels = Vec::with_capacity(s.time.len());
    let (mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..s.time.len() {
        let shown = window(k);
        let (xr, wr) = inside(shown, &s.x_rail, s.rail_displacement.row(k));
        let (xs, ws) = inside(shown, &s.x_sleeper, s.sleeper_displacement.row(k));
        // Two rails: the right rail beside the left one, on the same scale.
        let right = s
            .right_rail_displacement
            .as_ref()
            .map(|right| inside(shown, &s.x_rail, right.row(k)));
        let right_values = right.as_ref().map_or(&[][..], |(_, w)| &w[..]);
        for w in wr
            .iter()
            .chain(&ws)
            .chain(right_values)
            .filter(|w| w.is_finite())
        {
            y_lo = y_lo.min(*w);
            y_hi = y_hi.max(*w);
        }
        let mut series = match right {
            None => vec![Series::line("rail", xr, wr)],
            Some((x_right, w_right)) => vec![
                Series::line("left rail", xr, wr),
                Series::line("right rail", x_right, w_right).with_colour(1),
            ],
        };
        let sleeper_label = if s.right_rail_displacement.is_some() {
            "sleepers (bounce)"
        } else {
            "sleepers"
        };
        series.push(Series::markers(sleeper_label, xs, ws));
        let load_at = match &bowl {
            Some((load, (_, at))) => {
                format!(", load {} at x = {} m", load + 1, format_significant(at[k]))
            }
            None => String::new(),
        };
        panels.push(Panel {
            title: format!(
                "{} and sleepers at t = {} {}{load_at}",
                if s.right_rail_displacement.is_some() {
                    "Rails"
                } else {
                    "Rail"
                },
                format_number(s.time[k] * clock.per_si),
                clock.symbol
            ),
            x_label: x_label.clone(),
            y_label: format!("displacement [{}], + down", unit.symbol),
            series,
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
    fn stems_carry_the_run_name_and_page_the_snapshots() {
        assert_eq!(
            plot_stems("a", 2, 1, false, 3),
            ["a_probes", "a_loads", "a_snapshots"]
        );
        assert_eq!(
            plot_stems("a", 2, 1, true, 3),
            ["a_probes", "a_bowl", "a_loads", "a_snapshots"]
        );
        assert_eq!(plot_stems("a", 0, 0, false, 0), Vec::<String>::new());
        assert_eq!(
            plot_stems("a", 1, 0, false, 5),
            ["a_probes", "a_snapshots_01", "a_snapshots_02"]
        );
        assert_eq!(
            plot_name(Path::new("results/moving_load_80kmh.h5")),
            "moving_load_80kmh"
        );
    }

    #[test]
    fn a_run_owns_only_the_plots_of_its_own_name() {
        for own in [
            "a_probes.png",
            "a_probes.svg",
            "a_snapshots.svg",
            "a_snapshots_07.png",
            "a_envelopes.png",
            "a_vehicle.svg",
            "a_supports.png",
            "a_bowl.png",
            "a_loads.svg",
        ] {
            assert!(is_plot_of("a", own), "{own}");
        }
        for other in [
            "a_b_probes.png",
            "b_probes.png",
            "a_probes.h5",
            "a_snapshots_.png",
            "a_snapshots_x1.png",
            "a.png",
            "a_probes_old.png",
            "probes.png",
        ] {
            assert!(!is_plot_of("a", other), "{other}");
        }
        // A run whose name extends another's: neither owns the other's files.
        assert!(!is_plot_of("a_b", "a_probes.png"));
        assert!(!is_plot_of("a", "a_snapshots_probes.png"));
        assert!(is_plot_of("a_snapshots", "a_snapshots_probes.png"));
    }

    #[test]
    fn the_time_window_ends_a_tenth_after_the_response_is_quiet() {
        // 1 s in 1 ms rows; one column that decays as exp(-10 t): below 1 % after
        // ln(100) / 10 = 0.46 s, so 0.51 s are shown.
        let time: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let values: Vec<f64> = time.iter().map(|t| (-10.0 * t).exp()).collect();
        let table = Table {
            rows: time.len(),
            columns: 1,
            values,
        };
        let (rows, title) = time_window(&time, &[&table]);
        assert_eq!(rows, 0..507 + 5, "{title}");
        assert_eq!(
            title,
            ", first 0.511 s of 1 s (below 1 % of the peak after 0.46 s)"
        );
        // A response that lasts: the whole record, no suffix.
        let lasting = Table {
            rows: time.len(),
            columns: 1,
            values: time.iter().map(|t| (-1.0 * t).exp()).collect(),
        };
        assert_eq!(
            time_window(&time, &[&lasting]),
            (0..time.len(), String::new())
        );
        // A passing load: quiet before 0.6 s and after 0.705 s: shown from 0.5895 s to
        // 0.7155 s (a tenth of 0.105 s on each side), plus 5 rows.
        let passing = Table {
            rows: time.len(),
            columns: 1,
            values: (0..time.len())
                .map(|i| if (600..=705).contains(&i) { 1.0 } else { 0.0 })
                .collect(),
        };
        let (rows, title) = time_window(&time, &[&passing]);
        assert_eq!(rows, 585..721, "{title}");
        assert_eq!(
            title,
            ", 0.585 s to 0.72 s of 1 s (below 1 % of the peak outside 0.6 s to 0.705 s)"
        );
    }

    #[test]
    fn probes_on_one_sleeper_share_its_curve() {
        let sleepers = watched_sleepers(&[0.0, 0.0, 0.6, -1.2, 0.6]);
        assert_eq!(
            sleepers,
            vec![(0.0, vec![0, 1]), (0.6, vec![2, 4]), (-1.2, vec![3])]
        );
        assert_eq!(
            sleeper_label(0.0, &[0, 1], &[0.0, 0.3]),
            "sleeper x = 0 m (probes x = 0, 0.3 m)"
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
