//! The per-sleeper part of a result file (written once, at the end of a run): the envelopes
//! of every sleeper over the run (`/envelopes`), its support properties (`/supports`) and the
//! drawn factors of a `[variation]` (`/supports/variation`), each dataset an entry of
//! [`crate::output::layout::DATASETS`] (page `docs/reference/result-layout.md`).
//!
//! `/supports/variation` (only with a `[variation]`) carries the attributes `cov`,
//! `correlation_length` [m] and `seed`: with the scenario text in the root attributes the drawn
//! values can be checked and reproduced.

use hdf5::File;

use crate::error::Result;
use crate::output::hdf5_attrs::{h5err, write_scalar_attr};
use crate::output::layout;
use crate::timedomain::envelope::Envelopes;

/// Writes the fixed dataset at `path` of the table holding `values`.
fn vector(file: &File, path: &str, values: &[f64]) -> Result<()> {
    layout::write_fixed(file, layout::dataset(path, 1)?, values).map(drop)
}

/// Writes `/envelopes` and `/supports` into `file`.
pub fn write_envelopes(file: &File, e: &Envelopes) -> Result<()> {
    vector(file, "envelopes/x_sleeper", &e.sleeper_x)?;
    vector(file, "envelopes/pad_force_max", &e.pad_force_max)?;
    vector(file, "envelopes/pad_force_min", &e.pad_force_min)?;
    vector(file, "envelopes/ballast_force_max", &e.ballast_force_max)?;
    vector(file, "envelopes/ballast_force_min", &e.ballast_force_min)?;
    vector(
        file,
        "envelopes/sleeper_displacement_max",
        &e.sleeper_displacement_max,
    )?;
    vector(
        file,
        "envelopes/sleeper_displacement_min",
        &e.sleeper_displacement_min,
    )?;
    let column = |f: fn(&crate::support_line::SleeperProperties) -> f64| -> Vec<f64> {
        e.properties.iter().map(f).collect()
    };
    vector(file, "supports/pad_stiffness", &column(|p| p.pad_stiffness))?;
    vector(file, "supports/pad_damping", &column(|p| p.pad_damping))?;
    vector(
        file,
        "supports/ballast_stiffness",
        &column(|p| p.ballast_stiffness),
    )?;
    vector(
        file,
        "supports/ballast_damping",
        &column(|p| p.ballast_damping),
    )?;
    vector(file, "supports/sleeper_mass", &column(|p| p.sleeper_mass))?;
    let hanging: Vec<f64> = e.hanging.iter().map(|&i| i as f64).collect();
    vector(file, "supports/hanging_sleepers", &hanging)?;
    if let Some(d) = &e.drawn {
        let v = file
            .create_group("supports/variation")
            .map_err(h5err("supports/variation"))?;
        write_scalar_attr(&v, "cov", &d.variation.cov)?;
        write_scalar_attr(&v, "correlation_length", &d.variation.correlation_length)?;
        write_scalar_attr(&v, "seed", &d.variation.seed)?;
        vector(file, "supports/variation/ballast_factor", &d.ballast_factor)?;
        vector(file, "supports/variation/pad_factor", &d.pad_factor)?;
    }
    Ok(())
}
