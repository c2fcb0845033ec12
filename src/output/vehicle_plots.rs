//! Plots of the vehicles of a result file (`/vehicle`, [`crate::output::hdf5_vehicle`]), drawn
//! against the wheels' position along the rail, in one figure `vehicle` (PNG and SVG):
//! - the contact force of each wheel in a panel of its own (the wheels of a vehicle run over
//!   the same positions: one curve would hide another), all in kN on one scale, with the
//!   sleepers marked (markers on the static load's level; the static load as a line);
//! - the displacement of every wheel and of the rail under it (positive down);
//! - the irregularity under every wheel, `r(x) - e(s)` (rail profile minus a flat's drop).
//!
//! - a zoom on the three sleeper bays around the largest contact force: force and
//!   irregularity, every recorded row.
//!
//! Long histories are drawn as their envelope: the minimum and the maximum of each of
//! [`HISTORY_BUCKETS`] buckets as two lines (every peak kept; a zigzag between them would draw
//! miter spikes at its sharp turns). Units from the data.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::output::hdf5_vehicle::{read_vehicles, VehicleData};
use crate::output::plot::HISTORY_BUCKETS;
use crate::output::plot::{length_unit, max_abs, write_figure, Figure, Panel, Series, Unit};

/// The unit of wheel forces in the vehicle figure.
const KILONEWTON: Unit = Unit {
    symbol: "kN",
    per_si: 1e-3,
};

/// File stem of the vehicle figure.
pub const VEHICLE_STEM: &str = "vehicle";

/// The curve of `y` (times `scale`) against `x`: the line itself when it has at most
/// `2 HISTORY_BUCKETS` points, else its envelope (bucket maxima, then minima, unlabelled).
pub(crate) fn curves(
    label: String,
    x: &[f64],
    y: &[f64],
    scale: f64,
    colour: usize,
) -> Vec<Series> {
    let n = x.len().min(y.len());
    if n <= 2 * HISTORY_BUCKETS {
        let values = y[..n].iter().map(|v| v * scale).collect();
        return vec![Series::line(label, x[..n].to_vec(), values).with_colour(colour)];
    }
    let buckets = HISTORY_BUCKETS;
    let (mut xs, mut hi, mut lo) = (
        Vec::with_capacity(buckets),
        Vec::with_capacity(buckets),
        Vec::with_capacity(buckets),
    );
    for b in 0..buckets {
        let (start, end) = (b * n / buckets, (b + 1) * n / buckets);
        let slice = &y[start..end];
        xs.push(0.5 * (x[start] + x[end - 1]));
        hi.push(slice.iter().copied().fold(f64::NEG_INFINITY, f64::max) * scale);
        lo.push(slice.iter().copied().fold(f64::INFINITY, f64::min) * scale);
    }
    vec![
        Series::line(format!("{label} (envelope)"), xs.clone(), hi).with_colour(colour),
        Series::line(String::new(), xs, lo).with_colour(colour),
    ]
}

/// The vehicle figure of `data`.
pub fn vehicle_figure(data: &VehicleData) -> Figure {
    let n = data.wheels.len();
    let positions: Vec<Vec<f64>> = (0..n).map(|w| data.column(&data.position, w)).collect();
    let (lo, hi) = positions
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    // Wheel forces in kN (tens to hundreds of kN), whatever their size.
    let force = KILONEWTON;
    let sleepers: Vec<f64> = data
        .sleeper_x
        .iter()
        .copied()
        .filter(|x| (lo..=hi).contains(x))
        .collect();
    // One panel per wheel, on one force scale: the wheels of a vehicle run over the same
    // positions, and one curve over another would hide it.
    let force_range = {
        let (a, b) = data
            .contact_force
            .iter()
            .chain(&data.static_wheel_load)
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        (a < b).then_some((a * force.per_si, b * force.per_si))
    };
    let force_panels: Vec<(String, Vec<Series>)> = positions
        .iter()
        .enumerate()
        .map(|(w, x)| {
            let mut series = curves(
                data.wheels[w].clone(),
                x,
                &data.column(&data.contact_force, w),
                force.per_si,
                w,
            );
            let static_load = data.static_wheel_load.get(w).copied().unwrap_or(0.0) * force.per_si;
            let (x_lo, x_hi) = x
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            if x_hi > x_lo {
                series.push(
                    Series::line(
                        format!("static load {:.1} kN", static_load),
                        vec![x_lo, x_hi],
                        vec![static_load, static_load],
                    )
                    .with_colour(n + 1),
                );
            }
            let own: Vec<f64> = sleepers
                .iter()
                .copied()
                .filter(|s| (x_lo..=x_hi).contains(s))
                .collect();
            if !own.is_empty() && own.len() <= 400 {
                let level = vec![static_load; own.len()];
                series.push(Series::markers("sleepers", own, level).with_colour(n));
            }
            let column = data.column(&data.contact_force, w);
            let peak = column.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let low = column.iter().copied().fold(f64::INFINITY, f64::min);
            (
                format!(
                    "Contact force of {} against its position, sleepers marked (peak {:.1} kN, \
                     least {:.1} kN)",
                    data.wheels[w],
                    peak * force.per_si,
                    low * force.per_si
                ),
                series,
            )
        })
        .collect();
    let displacement = length_unit(max_abs(
        data.wheel_displacement
            .iter()
            .chain(&data.rail_displacement)
            .copied(),
    ));
    let mut displacement_series = Vec::new();
    for (w, x) in positions.iter().enumerate() {
        displacement_series.extend(curves(
            format!("{} (wheel)", data.wheels[w]),
            x,
            &data.column(&data.wheel_displacement, w),
            displacement.per_si,
            2 * w,
        ));
        displacement_series.extend(curves(
            format!("{} (rail under it)", data.wheels[w]),
            x,
            &data.column(&data.rail_displacement, w),
            displacement.per_si,
            2 * w + 1,
        ));
    }
    let irregularity = length_unit(max_abs(data.irregularity.iter().copied()));
    let mut irregularity_series = Vec::new();
    for (w, x) in positions.iter().enumerate() {
        irregularity_series.extend(curves(
            data.wheels[w].clone(),
            x,
            &data.column(&data.irregularity, w),
            irregularity.per_si,
            w,
        ));
    }
    let lost = data.in_contact.iter().filter(|&&c| c == 0).count();
    let contact_note = if lost == 0 {
        "contact kept throughout".to_string()
    } else {
        format!("contact lost in {lost} wheel-rows")
    };
    let zoom = zoom_panels(data, &positions, force, irregularity);
    let mut panels: Vec<Panel> = force_panels
        .into_iter()
        .enumerate()
        .map(|(w, (title, series))| Panel {
            title: if w == 0 {
                format!("{title}; {contact_note}")
            } else {
                title
            },
            x_label: "wheel position x [m]".into(),
            y_label: format!("contact force [{}], compression", force.symbol),
            series,
            y_range: force_range,
        })
        .collect();
    panels.extend([
        Panel {
            title: "Wheel and rail displacement under the wheel".into(),
            x_label: "wheel position x [m]".into(),
            y_label: format!("displacement [{}], positive down", displacement.symbol),
            series: displacement_series,
            y_range: None,
        },
        Panel {
            title: "Irregularity under the wheel, r(x) - e(s): rail profile minus a flat's drop \
                    (positive: raises the rail)"
                .into(),
            x_label: "wheel position x [m]".into(),
            y_label: format!("irregularity [{}]", irregularity.symbol),
            series: irregularity_series,
            y_range: None,
        },
    ]);
    panels.extend(zoom);
    let mut figure = Figure::new(panels);
    figure.panel_height = if n > 1 { 330 } else { 380 };
    figure
}

/// Force and irregularity of the wheel with the largest force, every row, over the three
/// sleeper bays around it (none when the record is no longer than that).
fn zoom_panels(
    data: &VehicleData,
    positions: &[Vec<f64>],
    force: crate::output::plot::Unit,
    irregularity: crate::output::plot::Unit,
) -> Vec<Panel> {
    let n = data.wheels.len();
    let Some((row, wheel)) = (0..data.rows)
        .flat_map(|i| (0..n).map(move |w| (i, w)))
        .max_by(|a, b| {
            data.contact_force[a.0 * n + a.1].total_cmp(&data.contact_force[b.0 * n + b.1])
        })
    else {
        return Vec::new();
    };
    let bay = match data.sleeper_x.as_slice() {
        [a, b, ..] => (b - a).abs(),
        _ => return Vec::new(),
    };
    let centre = positions[wheel][row];
    let (lo, hi) = (centre - 1.5 * bay, centre + 1.5 * bay);
    let x = &positions[wheel];
    let rows: Vec<usize> = (0..data.rows)
        .filter(|&i| (lo..=hi).contains(&x[i]))
        .collect();
    if rows.len() < 3 || rows.len() == data.rows {
        return Vec::new();
    }
    let pick = |values: &[f64], scale: f64| -> (Vec<f64>, Vec<f64>) {
        (
            rows.iter().map(|&i| x[i]).collect(),
            rows.iter()
                .map(|&i| values[i * n + wheel] * scale)
                .collect(),
        )
    };
    let (fx, fy) = pick(&data.contact_force, force.per_si);
    let (rx, ry) = pick(&data.irregularity, irregularity.per_si);
    let sleepers: Vec<f64> = data
        .sleeper_x
        .iter()
        .copied()
        .filter(|s| (lo..=hi).contains(s))
        .collect();
    let p0 = data.static_wheel_load.get(wheel).copied().unwrap_or(0.0) * force.per_si;
    let mut series = vec![Series::line(data.wheels[wheel].clone(), fx, fy).with_colour(wheel)];
    if !sleepers.is_empty() {
        series.push(
            Series::markers("sleepers", sleepers.clone(), vec![p0; sleepers.len()]).with_colour(n),
        );
    }
    vec![
        Panel {
            title: format!(
                "Zoom: contact force of {} over the three sleeper bays around its peak",
                data.wheels[wheel]
            ),
            x_label: "wheel position x [m]".into(),
            y_label: format!("contact force [{}], compression", force.symbol),
            series,
            y_range: None,
        },
        Panel {
            title: format!("Zoom: irregularity under {}", data.wheels[wheel]),
            x_label: "wheel position x [m]".into(),
            y_label: format!("irregularity [{}]", irregularity.symbol),
            series: vec![Series::line(data.wheels[wheel].clone(), rx, ry).with_colour(wheel)],
            y_range: None,
        },
    ]
}

/// Writes the vehicle figure `NAME_vehicle` (`name`: the run's plot name) of the result file
/// `result` into `dir` when it has a `/vehicle`
/// group with wheels; returns the files written (none for a run without vehicles).
pub fn plot_vehicles(result: &Path, dir: &Path, name: &str, force: bool) -> Result<Vec<PathBuf>> {
    match read_vehicles(result)? {
        Some(data) if !data.wheels.is_empty() && data.rows > 0 => write_figure(
            &vehicle_figure(&data),
            dir,
            &format!("{name}_{VEHICLE_STEM}"),
            force,
        ),
        _ => Ok(Vec::new()),
    }
}
