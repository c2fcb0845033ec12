//! The plot of the hanging sleepers of a result file (`supports.png`, `.svg`): for every
//! unilateral support of `/vehicle` ([`crate::output::hdf5_vehicle`]) its contact force and
//! its compression (the sleeper's displacement minus its gap; negative while the gap is open)
//! against time, so that one sees when each hanging sleeper comes down on its ballast and
//! when it lifts off again. Long histories are drawn as their envelope
//! ([`crate::output::vehicle_plots`]).

use std::path::{Path, PathBuf};

use hdf5::File;

use crate::error::{Error, Result};
use crate::output::hdf5_vehicle::{read_vehicles, VehicleData};
use crate::output::plot::{
    force_unit, length_unit, max_abs, time_unit, write_figure, Figure, Panel,
};
use crate::output::vehicle_plots::curves;

/// File stem of the hanging sleepers' figure.
pub const SUPPORT_STEM: &str = "supports";

/// The figure of the unilateral supports of `data`, recorded at the times `time` [s].
pub fn support_figure(data: &VehicleData, time: &[f64]) -> Figure {
    let span = time.last().copied().unwrap_or(0.0) - time.first().copied().unwrap_or(0.0);
    let t = time_unit(span);
    let tx: Vec<f64> = time.iter().map(|x| x * t.per_si).collect();
    let force = force_unit(max_abs(data.support_force.iter().copied()));
    let length = length_unit(max_abs(data.support_compression.iter().copied()));
    let mut forces = Vec::new();
    let mut compressions = Vec::new();
    for (j, label) in data.supports.iter().enumerate() {
        let f = data.support_column(&data.support_force, j);
        forces.extend(curves(label.clone(), &tx, &f, force.per_si, j));
        if !data.support_compression.is_empty() {
            let d = data.support_column(&data.support_compression, j);
            compressions.extend(curves(label.clone(), &tx, &d, length.per_si, j));
        }
    }
    let mut panels = vec![Panel {
        title: "hanging sleepers: ballast contact force (0 while the gap is open)".into(),
        x_label: format!("time [{}]", t.symbol),
        y_label: format!("contact force [{}]", force.symbol),
        series: forces,
        y_range: None,
    }];
    if !compressions.is_empty() {
        panels.push(Panel {
            title: "hanging sleepers: sleeper displacement minus gap (> 0: down on the ballast)"
                .into(),
            x_label: format!("time [{}]", t.symbol),
            y_label: format!("compression [{}]", length.symbol),
            series: compressions,
            y_range: None,
        });
    }
    Figure::new(panels)
}

/// Writes `NAME_supports.png` and `.svg` (`name`: the run's plot name) of the result file
/// `result` into `dir` when it has
/// unilateral supports (hanging sleepers); returns the files written (none otherwise).
pub fn plot_supports(result: &Path, dir: &Path, name: &str, force: bool) -> Result<Vec<PathBuf>> {
    let data = match read_vehicles(result)? {
        Some(data) if !data.supports.is_empty() && data.rows > 0 => data,
        _ => return Ok(Vec::new()),
    };
    let err = |e: hdf5::Error| Error::Output(format!("HDF5: {}: time: {e}", result.display()));
    let file = File::open(result).map_err(err)?;
    let time: Vec<f64> = file.dataset("time").map_err(err)?.read_raw().map_err(err)?;
    write_figure(
        &support_figure(&data, &time),
        dir,
        &format!("{name}_{SUPPORT_STEM}"),
        force,
    )
}
