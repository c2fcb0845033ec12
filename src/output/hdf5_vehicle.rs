//! The `/vehicle` group of a result file (a run with vehicles or unilateral supports): written
//! by [`VehicleSets`] for the [`super::hdf5::Hdf5Recorder`], read back by [`read_vehicles`].
//!
//! Every dataset of the group, its shape, unit and description is an entry of
//! [`crate::output::layout::DATASETS`] (page `docs/reference/result-layout.md`): per-wheel
//! histories (rows x wheels), the vehicles' DOFs (rows x dofs), the unilateral supports'
//! histories (rows x supports), the static wheel loads, the rails' profiles and the sleeper
//! positions. Displacements and forces positive downward, contact forces positive in
//! compression.
//!
//! The group carries `wheels` (a label per wheel, e.g. `vehicle[0] wheel 1`), `wheel_vehicle`
//! (the vehicle of each wheel), `supports` (a label per support); `/vehicle/dofs` carries
//! `dof_names`, `dof_units` and `dof_vehicle`. `/vehicle/profile` is the rail's profile
//! `r(x)` (positive up) sampled along the meshed track (a synthesised random profile is thus
//! in the file); `/vehicle/irregularity` is what each wheel meets, `r(x) - e(s)` with `e` the
//! drop of a wheel flat.

use std::path::Path;

use hdf5::types::VarLenUnicode;
use hdf5::{Dataset, File, H5Type};

use crate::error::{Error, Result};
use crate::output::hdf5_attrs::{h5err, string_list_attr as list_attr, CHUNK_ROWS};
use crate::output::layout::{self, AxisSizes, ChunkLengths};
use crate::timedomain::{VehicleLayout, VehicleRow};

/// The per-wheel datasets, in the order of the buffers (each described in
/// [`layout::DATASETS`]).
const WHEEL_SETS: [&str; 6] = [
    "vehicle/position",
    "vehicle/contact_force",
    "vehicle/compression",
    "vehicle/wheel_displacement",
    "vehicle/rail_displacement",
    "vehicle/irregularity",
];

/// The empty streamed dataset at `path` of the table (rows x its column axis).
fn growing(file: &File, path: &str, sizes: &AxisSizes) -> Result<Dataset> {
    // The vehicle datasets have chunks of CHUNK_ROWS rows whatever the run's length.
    let chunks = ChunkLengths::of_run(0, 0);
    layout::create_streamed(file, layout::dataset(path, 1)?, sizes, &chunks)
}

/// The fixed 1-D dataset at `path` of the table (on a track of `rails` rails) holding
/// `values`.
fn fixed(file: &File, path: &str, rails: usize, values: &[f64]) -> Result<()> {
    layout::write_fixed(file, layout::dataset(path, rails)?, values).map(drop)
}

/// Appends `rows` rows of `columns` values to `set`.
fn append<T: H5Type>(
    set: &Dataset,
    values: &[T],
    start: usize,
    rows: usize,
    columns: usize,
    name: &str,
) -> Result<()> {
    layout::append_rows(set, values, start, rows, &[columns], name)
}

/// The open `/vehicle` datasets of a file being written, with their row buffer (at most
/// [`CHUNK_ROWS`] rows, allocated once).
pub struct VehicleSets {
    wheel_sets: [Dataset; 6],
    in_contact: Dataset,
    dofs: Dataset,
    support_force: Dataset,
    support_compression: Dataset,
    support_in_contact: Dataset,
    wheels: usize,
    dof_count: usize,
    supports: usize,
    buffers: [Vec<f64>; 6],
    contact_buffer: Vec<u8>,
    dof_buffer: Vec<f64>,
    support_buffer: Vec<f64>,
    support_compression_buffer: Vec<f64>,
    support_contact_buffer: Vec<u8>,
    buffered: usize,
    written: usize,
}

impl VehicleSets {
    /// Creates the `/vehicle` group of `file` for `layout`.
    pub fn create(file: &File, layout: &VehicleLayout) -> Result<Self> {
        let group = file.create_group("vehicle").map_err(h5err("vehicle"))?;
        let wheels = layout.wheel_labels.len();
        let dof_count: usize = layout.vehicle_dofs.iter().map(Vec::len).sum();
        let supports = layout.support_labels.len();
        list_attr(&group, "wheels", &layout.wheel_labels)?;
        list_attr(
            &group,
            "wheel_vehicle",
            &layout
                .wheel_vehicle
                .iter()
                .map(|v| format!("vehicle[{v}]"))
                .collect::<Vec<_>>(),
        )?;
        list_attr(&group, "supports", &layout.support_labels)?;
        let sizes = AxisSizes {
            wheels,
            vehicle_dofs: dof_count,
            supports,
            ..AxisSizes::default()
        };
        // Only a two-rail run has the right rail's profile.
        let rails = if layout.right_profile.is_some() { 2 } else { 1 };
        let mut sets = Vec::with_capacity(WHEEL_SETS.len());
        for path in WHEEL_SETS {
            sets.push(growing(file, path, &sizes)?);
        }
        let wheel_sets: [Dataset; 6] = sets
            .try_into()
            .map_err(|_| Error::Output("HDF5 recorder: vehicle datasets".into()))?;
        let in_contact = growing(file, "vehicle/in_contact", &sizes)?;
        let dofs = growing(file, "vehicle/dofs", &sizes)?;
        let (mut names, mut units, mut owner) = (Vec::new(), Vec::new(), Vec::new());
        for (v, list) in layout.vehicle_dofs.iter().enumerate() {
            for (name, unit) in list {
                names.push(name.clone());
                units.push(unit.to_string());
                owner.push(format!("vehicle[{v}]"));
            }
        }
        list_attr(&dofs, "dof_names", &names)?;
        list_attr(&dofs, "dof_units", &units)?;
        list_attr(&dofs, "dof_vehicle", &owner)?;
        let support_force = growing(file, "vehicle/support_force", &sizes)?;
        let support_compression = growing(file, "vehicle/support_compression", &sizes)?;
        let support_in_contact = growing(file, "vehicle/support_in_contact", &sizes)?;
        fixed(
            file,
            "vehicle/static_wheel_load",
            rails,
            &layout.static_wheel_load,
        )?;
        fixed(file, "vehicle/profile/x", rails, &layout.profile_x)?;
        fixed(file, "vehicle/profile/r", rails, &layout.profile_r)?;
        if let Some((x, r)) = &layout.right_profile {
            fixed(file, "vehicle/profile_right/x", rails, x)?;
            fixed(file, "vehicle/profile_right/r", rails, r)?;
        }
        fixed(file, "vehicle/sleeper_x", rails, &layout.sleeper_x)?;
        let with = |w: usize| Vec::with_capacity(CHUNK_ROWS * w);
        Ok(VehicleSets {
            wheel_sets,
            in_contact,
            dofs,
            support_force,
            support_compression,
            support_in_contact,
            wheels,
            dof_count,
            supports,
            buffers: std::array::from_fn(|_| with(wheels)),
            contact_buffer: Vec::with_capacity(CHUNK_ROWS * wheels),
            dof_buffer: with(dof_count),
            support_buffer: with(supports),
            support_compression_buffer: with(supports),
            support_contact_buffer: Vec::with_capacity(CHUNK_ROWS * supports),
            buffered: 0,
            written: 0,
        })
    }

    /// Buffers one row (and appends the buffer to the file when it is full).
    pub fn push(&mut self, row: &VehicleRow<'_>) -> Result<()> {
        let check = |what: &str, got: usize, expected: usize| {
            if got == expected {
                Ok(())
            } else {
                Err(Error::Output(format!(
                    "HDF5 recorder: vehicle {what} has {got} values but the layout has {expected}"
                )))
            }
        };
        let quantities = [
            row.position,
            row.contact_force,
            row.compression,
            row.wheel_displacement,
            row.rail_displacement,
            row.irregularity,
        ];
        for (values, path) in quantities.iter().zip(WHEEL_SETS) {
            check(path, values.len(), self.wheels)?;
        }
        check("in_contact", row.in_contact.len(), self.wheels)?;
        check("dofs", row.vehicle_displacement.len(), self.dof_count)?;
        check("support_force", row.support_force.len(), self.supports)?;
        check(
            "support_compression",
            row.support_compression.len(),
            self.supports,
        )?;
        check(
            "support_in_contact",
            row.support_in_contact.len(),
            self.supports,
        )?;
        for (buffer, values) in self.buffers.iter_mut().zip(quantities) {
            buffer.extend_from_slice(values);
        }
        self.contact_buffer.extend_from_slice(row.in_contact);
        self.dof_buffer.extend_from_slice(row.vehicle_displacement);
        self.support_buffer.extend_from_slice(row.support_force);
        self.support_compression_buffer
            .extend_from_slice(row.support_compression);
        self.support_contact_buffer
            .extend_from_slice(row.support_in_contact);
        self.buffered += 1;
        if self.buffered == CHUNK_ROWS {
            self.flush()?;
        }
        Ok(())
    }

    /// Appends the buffered rows to the file.
    pub fn flush(&mut self) -> Result<()> {
        let k = self.buffered;
        if k == 0 {
            return Ok(());
        }
        let start = self.written;
        for ((set, values), path) in self.wheel_sets.iter().zip(&self.buffers).zip(WHEEL_SETS) {
            append(set, values, start, k, self.wheels, path)?;
        }
        append(
            &self.in_contact,
            &self.contact_buffer,
            start,
            k,
            self.wheels,
            "in_contact",
        )?;
        append(
            &self.dofs,
            &self.dof_buffer,
            start,
            k,
            self.dof_count,
            "dofs",
        )?;
        append(
            &self.support_force,
            &self.support_buffer,
            start,
            k,
            self.supports,
            "support_force",
        )?;
        append(
            &self.support_compression,
            &self.support_compression_buffer,
            start,
            k,
            self.supports,
            "support_compression",
        )?;
        append(
            &self.support_in_contact,
            &self.support_contact_buffer,
            start,
            k,
            self.supports,
            "support_in_contact",
        )?;
        self.written += k;
        self.buffered = 0;
        self.buffers.iter_mut().for_each(Vec::clear);
        self.contact_buffer.clear();
        self.dof_buffer.clear();
        self.support_buffer.clear();
        self.support_compression_buffer.clear();
        self.support_contact_buffer.clear();
        Ok(())
    }
}

/// The `/vehicle` group read back: per-wheel histories `[row][wheel]` flattened row-major.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VehicleData {
    /// Label of each wheel.
    pub wheels: Vec<String>,
    /// Number of rows.
    pub rows: usize,
    /// Wheel positions [m] (rows x wheels).
    pub position: Vec<f64>,
    /// Contact forces [N] (rows x wheels).
    pub contact_force: Vec<f64>,
    /// Wheel displacements [m] (rows x wheels).
    pub wheel_displacement: Vec<f64>,
    /// Rail displacement under each wheel [m] (rows x wheels).
    pub rail_displacement: Vec<f64>,
    /// Irregularity under each wheel [m] (rows x wheels).
    pub irregularity: Vec<f64>,
    /// In contact (rows x wheels).
    pub in_contact: Vec<u8>,
    /// Vehicle DOFs (rows x dofs).
    pub dofs: Vec<f64>,
    /// Names of the DOFs.
    pub dof_names: Vec<String>,
    /// Units of the DOFs.
    pub dof_units: Vec<String>,
    /// Static wheel loads [N].
    pub static_wheel_load: Vec<f64>,
    /// Rail profile samples: positions [m].
    pub profile_x: Vec<f64>,
    /// Rail profile samples: values [m] (two rails: the left rail's).
    pub profile_r: Vec<f64>,
    /// Two rails: the right rail's profile samples, positions and values [m] (`None` in a
    /// one-rail file).
    pub right_profile: Option<(Vec<f64>, Vec<f64>)>,
    /// Sleeper positions [m].
    pub sleeper_x: Vec<f64>,
    /// Label of each unilateral support (hanging sleeper).
    pub supports: Vec<String>,
    /// Force of each unilateral support [N] (rows x supports).
    pub support_force: Vec<f64>,
    /// Compression of each unilateral support [m] (rows x supports; negative: gap open).
    pub support_compression: Vec<f64>,
    /// 1 where the support is closed (rows x supports).
    pub support_in_contact: Vec<u8>,
}

impl VehicleData {
    /// Column `wheel` of a rows x wheels history.
    pub fn column(&self, values: &[f64], wheel: usize) -> Vec<f64> {
        let n = self.wheels.len();
        (0..self.rows).map(|i| values[i * n + wheel]).collect()
    }

    /// Column `support` of a rows x supports history.
    pub fn support_column<T: Copy>(&self, values: &[T], support: usize) -> Vec<T> {
        let n = self.supports.len();
        (0..self.rows).map(|i| values[i * n + support]).collect()
    }
}

fn read_list(location: &hdf5::Location, name: &str, path: &Path) -> Result<Vec<String>> {
    let err = |e: hdf5::Error| Error::Output(format!("HDF5: {}: {name}: {e}", path.display()));
    let a = location.attr(name).map_err(err)?;
    if a.size() == 0 {
        return Ok(Vec::new());
    }
    let v: Vec<VarLenUnicode> = a.read_raw().map_err(err)?;
    Ok(v.iter().map(|s| s.as_str().to_string()).collect())
}

/// Reads the `/vehicle` group of a result file; `None` when the run had no vehicles. Each
/// dataset is found through [`layout::DATASETS`] and must have the shape the table gives it.
pub fn read_vehicles(path: &Path) -> Result<Option<VehicleData>> {
    let file = File::open(path)
        .map_err(|e| Error::Output(format!("HDF5: cannot open {}: {e}", path.display())))?;
    if !file.link_exists("vehicle") {
        return Ok(None);
    }
    let err = |name: &str, e: hdf5::Error| {
        Error::Output(format!("HDF5: {}: vehicle/{name}: {e}", path.display()))
    };
    let group = file.group("vehicle").map_err(|e| err("", e))?;
    let wheels = read_list(&group, "wheels", path)?;
    let supports = read_list(&group, "supports", path)?;
    let dofs_set = group.dataset("dofs").map_err(|e| err("dofs", e))?;
    let dof_names = read_list(&dofs_set, "dof_names", path)?;
    let right = file.link_exists("vehicle/profile_right");
    let rails = if right { 2 } else { 1 };
    let sizes = AxisSizes {
        rows: layout::leading_length(&file, "vehicle/in_contact")?,
        wheels: wheels.len(),
        vehicle_dofs: dof_names.len(),
        supports: supports.len(),
        sleepers: layout::leading_length(&file, "vehicle/sleeper_x")?,
        profile_samples: layout::leading_length(&file, "vehicle/profile/x")?,
        right_profile_samples: if right {
            layout::leading_length(&file, "vehicle/profile_right/x")?
        } else {
            0
        },
        ..AxisSizes::default()
    };
    let read = |name: &str| -> Result<Vec<f64>> {
        layout::read_values(&file, layout::dataset(name, rails)?, &sizes)
    };
    let flags = |name: &str| -> Result<Vec<u8>> {
        layout::read_values(&file, layout::dataset(name, rails)?, &sizes)
    };
    // Files written before the contact state was recorded have no support_compression or
    // support_in_contact: read as empty.
    let support_in_contact = if file.link_exists("vehicle/support_in_contact") {
        flags("vehicle/support_in_contact")?
    } else {
        Vec::new()
    };
    let support_compression = if file.link_exists("vehicle/support_compression") {
        read("vehicle/support_compression")?
    } else {
        Vec::new()
    };
    let right_profile = if right {
        Some((
            read("vehicle/profile_right/x")?,
            read("vehicle/profile_right/r")?,
        ))
    } else {
        None
    };
    Ok(Some(VehicleData {
        rows: sizes.rows,
        position: read("vehicle/position")?,
        contact_force: read("vehicle/contact_force")?,
        wheel_displacement: read("vehicle/wheel_displacement")?,
        rail_displacement: read("vehicle/rail_displacement")?,
        irregularity: read("vehicle/irregularity")?,
        in_contact: flags("vehicle/in_contact")?,
        dofs: read("vehicle/dofs")?,
        dof_names,
        dof_units: read_list(&dofs_set, "dof_units", path)?,
        static_wheel_load: read("vehicle/static_wheel_load")?,
        profile_x: read("vehicle/profile/x")?,
        profile_r: read("vehicle/profile/r")?,
        right_profile,
        sleeper_x: read("vehicle/sleeper_x")?,
        supports,
        support_force: read("vehicle/support_force")?,
        support_compression,
        support_in_contact,
        wheels,
    }))
}
