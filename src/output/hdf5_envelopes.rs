//! The per-sleeper part of a result file (written once, at the end of a run):
//!
//! | path | shape | units |
//! | --- | --- | --- |
//! | `/envelopes/x_sleeper` | sleepers | m |
//! | `/envelopes/pad_force_max`, `/envelopes/pad_force_min` | sleepers | N |
//! | `/envelopes/ballast_force_max`, `/envelopes/ballast_force_min` | sleepers | N |
//! | `/envelopes/sleeper_displacement_max`, `/envelopes/sleeper_displacement_min` | sleepers | m |
//! | `/supports/pad_stiffness`, `/supports/pad_damping` | sleepers | N/m, N s/m (per rail seat) |
//! | `/supports/ballast_stiffness`, `/supports/ballast_damping` | sleepers | N/m, N s/m (whole sleeper) |
//! | `/supports/sleeper_mass` | sleepers | kg (whole sleeper) |
//! | `/supports/variation/ballast_factor`, `/supports/variation/pad_factor` | sleepers | - |
//! | `/supports/hanging_sleepers` | hanging sleepers | - (mesh index, 0 = leftmost) |
//!
//! `/supports/variation` (only with a `[variation]`) carries the attributes `cov`,
//! `correlation_length` [m] and `seed`: with the scenario text in the root attributes the drawn
//! values can be checked and reproduced.

use hdf5::File;

use crate::error::Result;
use crate::output::hdf5_attrs::{describe_dataset, write_scalar_attr};
use crate::timedomain::envelope::Envelopes;

fn vector(group: &hdf5::Group, name: &str, values: &[f64], units: &str, what: &str) -> Result<()> {
    let set = group
        .new_dataset_builder()
        .with_data(values)
        .create(name)
        .map_err(|e| crate::error::Error::Output(format!("HDF5: {name}: {e}")))?;
    describe_dataset(&set, units, what)
}

fn group(file: &File, name: &str) -> Result<hdf5::Group> {
    file.create_group(name)
        .map_err(|e| crate::error::Error::Output(format!("HDF5: {name}: {e}")))
}

/// Writes `/envelopes` and `/supports` into `file`.
pub fn write_envelopes(file: &File, e: &Envelopes) -> Result<()> {
    let g = group(file, "envelopes")?;
    vector(
        &g,
        "x_sleeper",
        &e.sleeper_x,
        "m",
        "position of each sleeper",
    )?;
    let over = "over the whole run (every step)";
    vector(
        &g,
        "pad_force_max",
        &e.pad_force_max,
        "N",
        &format!("largest rail-seat (pad) force of each sleeper {over}, compression positive"),
    )?;
    vector(
        &g,
        "pad_force_min",
        &e.pad_force_min,
        "N",
        &format!("smallest rail-seat (pad) force of each sleeper {over}, compression positive"),
    )?;
    vector(
        &g,
        "ballast_force_max",
        &e.ballast_force_max,
        "N",
        &format!(
            "largest ballast force under each sleeper (per rail) {over}, compression positive"
        ),
    )?;
    vector(
        &g,
        "ballast_force_min",
        &e.ballast_force_min,
        "N",
        &format!(
            "smallest ballast force under each sleeper (per rail) {over}, compression positive"
        ),
    )?;
    vector(
        &g,
        "sleeper_displacement_max",
        &e.sleeper_displacement_max,
        "m",
        &format!("largest displacement of each sleeper {over}, down positive"),
    )?;
    vector(
        &g,
        "sleeper_displacement_min",
        &e.sleeper_displacement_min,
        "m",
        &format!("smallest displacement of each sleeper {over}, down positive"),
    )?;
    let s = group(file, "supports")?;
    let column = |f: fn(&crate::support_line::SleeperProperties) -> f64| -> Vec<f64> {
        e.properties.iter().map(f).collect()
    };
    vector(
        &s,
        "pad_stiffness",
        &column(|p| p.pad_stiffness),
        "N/m",
        "pad stiffness per rail seat of each sleeper (after zones and variation)",
    )?;
    vector(
        &s,
        "pad_damping",
        &column(|p| p.pad_damping),
        "N s/m",
        "pad viscous damping per rail seat of each sleeper",
    )?;
    vector(
        &s,
        "ballast_stiffness",
        &column(|p| p.ballast_stiffness),
        "N/m",
        "ballast stiffness under the whole sleeper (after zones and variation)",
    )?;
    vector(
        &s,
        "ballast_damping",
        &column(|p| p.ballast_damping),
        "N s/m",
        "ballast viscous damping under the whole sleeper",
    )?;
    vector(
        &s,
        "sleeper_mass",
        &column(|p| p.sleeper_mass),
        "kg",
        "mass of the whole sleeper",
    )?;
    let hanging: Vec<f64> = e.hanging.iter().map(|&i| i as f64).collect();
    vector(
        &s,
        "hanging_sleepers",
        &hanging,
        "-",
        "mesh index (0 = leftmost) of each hanging sleeper, whose ballast is a contact",
    )?;
    if let Some(d) = &e.drawn {
        let v = group(file, "supports/variation")?;
        write_scalar_attr(&v, "cov", &d.variation.cov)?;
        write_scalar_attr(&v, "correlation_length", &d.variation.correlation_length)?;
        write_scalar_attr(&v, "seed", &d.variation.seed)?;
        vector(
            &v,
            "ballast_factor",
            &d.ballast_factor,
            "-",
            "lognormal factor (mean 1) drawn for the ballast stiffness of each sleeper",
        )?;
        vector(
            &v,
            "pad_factor",
            &d.pad_factor,
            "-",
            "lognormal factor (mean 1) drawn for the pad stiffness of each sleeper",
        )?;
    }
    Ok(())
}
