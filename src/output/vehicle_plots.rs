//! Plots of the vehicles of a result file (`/vehicle`, [`crate::output::hdf5_vehicle`]), drawn
//! against the wheels' position along the rail, in one figure `vehicle` (PNG and SVG):
//! - the contact force of every wheel, with the sleepers marked (markers on the static load's
//!   level; the static load as a thin line);
//! - the displacement of every wheel and of the rail under it (positive down);
//! - the irregularity under every wheel, `r(x) - e(s)` (rail profile minus a flat's drop).
//!
//! Long histories are reduced like the probe histories (minimum and maximum per bucket, every
//! peak kept). Units from the data.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::output::hdf5_vehicle::{read_vehicles, VehicleData};
use crate::output::plot::{force_unit, length_unit, max_abs, write_figure, Figure, Panel, Series};
use crate::output::run_plots::{min_max_decimate, HISTORY_BUCKETS};

/// File stem of the vehicle figure.
pub const VEHICLE_STEM: &str = "vehicle";

fn decimated(x: &[f64], y: &[f64], scale: f64) -> (Vec<f64>, Vec<f64>) {
    let scaled: Vec<f64> = y.iter().map(|v| v * scale).collect();
    min_max_decimate(x, &scaled, HISTORY_BUCKETS)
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
    let force = force_unit(max_abs(data.contact_force.iter().copied()));
    let mut force_series = Vec::new();
    for w in 0..n {
        let (x, y) = decimated(
            &positions[w],
            &data.column(&data.contact_force, w),
            force.per_si,
        );
        force_series.push(Series::line(data.wheels[w].clone(), x, y).with_colour(w));
    }
    let p0 = data.static_wheel_load.iter().copied().fold(0.0, f64::max) * force.per_si;
    let sleepers: Vec<f64> = data
        .sleeper_x
        .iter()
        .copied()
        .filter(|x| (lo..=hi).contains(x))
        .collect();
    if hi > lo {
        force_series.push(
            Series::line(
                format!("static load {p0:.1} {}", force.symbol),
                vec![lo, hi],
                vec![p0, p0],
            )
            .with_colour(n + 1),
        );
    }
    if !sleepers.is_empty() && sleepers.len() <= 400 {
        let level = vec![p0; sleepers.len()];
        force_series.push(Series::markers("sleepers", sleepers, level).with_colour(n));
    }
    let displacement = length_unit(max_abs(
        data.wheel_displacement
            .iter()
            .chain(&data.rail_displacement)
            .copied(),
    ));
    let mut displacement_series = Vec::new();
    for w in 0..n {
        let (x, y) = decimated(
            &positions[w],
            &data.column(&data.wheel_displacement, w),
            displacement.per_si,
        );
        displacement_series.push(Series::line(format!("{} (wheel)", data.wheels[w]), x, y));
        let (x, y) = decimated(
            &positions[w],
            &data.column(&data.rail_displacement, w),
            displacement.per_si,
        );
        displacement_series.push(Series::line(
            format!("{} (rail under it)", data.wheels[w]),
            x,
            y,
        ));
    }
    let irregularity = length_unit(max_abs(data.irregularity.iter().copied()));
    let mut irregularity_series = Vec::new();
    for w in 0..n {
        let (x, y) = decimated(
            &positions[w],
            &data.column(&data.irregularity, w),
            irregularity.per_si,
        );
        irregularity_series.push(Series::line(data.wheels[w].clone(), x, y).with_colour(w));
    }
    let lost = data.in_contact.iter().filter(|&&c| c == 0).count();
    let contact_note = if lost == 0 {
        "contact kept throughout".to_string()
    } else {
        format!("contact lost in {lost} wheel-rows")
    };
    let peak = data
        .contact_force
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let mut figure = Figure::new(vec![
        Panel {
            title: format!(
                "Wheel-rail contact force against the wheel's position, sleepers marked (peak \
                 {:.1} {}; {contact_note})",
                peak * force.per_si,
                force.symbol
            ),
            x_label: "wheel position x [m]".into(),
            y_label: format!("contact force [{}], compression", force.symbol),
            series: force_series,
            y_range: None,
        },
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
    figure.panel_height = 380;
    figure
}

/// Writes the vehicle figure of the result file `result` into `dir` when it has a `/vehicle`
/// group with wheels; returns the files written (none for a run without vehicles).
pub fn plot_vehicles(result: &Path, dir: &Path, force: bool) -> Result<Vec<PathBuf>> {
    match read_vehicles(result)? {
        Some(data) if !data.wheels.is_empty() && data.rows > 0 => {
            write_figure(&vehicle_figure(&data), dir, VEHICLE_STEM, force)
        }
        _ => Ok(Vec::new()),
    }
}
