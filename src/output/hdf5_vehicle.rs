//! The `/vehicle` group of a result file (a run with vehicles or unilateral supports): written
//! by [`VehicleSets`] for the [`super::hdf5::Hdf5Recorder`], read back by [`read_vehicles`].
//!
//! `rows` is the number of recorded instants (as `/time`), `wheels` the number of wheels of
//! all vehicles (leading wheel of each vehicle first, vehicles in the order of their tables),
//! `dofs` the number of DOFs of all vehicles, `supports` the number of unilateral supports.
//! Displacements and forces positive downward, contact forces positive in compression.
//!
//! | path | shape | units |
//! | --- | --- | --- |
//! | `/vehicle/position` | rows x wheels | m |
//! | `/vehicle/contact_force` | rows x wheels | N |
//! | `/vehicle/compression` | rows x wheels | m |
//! | `/vehicle/wheel_displacement` | rows x wheels | m |
//! | `/vehicle/rail_displacement` | rows x wheels | m |
//! | `/vehicle/irregularity` | rows x wheels | m |
//! | `/vehicle/in_contact` | rows x wheels | - (uint8: 1 in contact, 0 not) |
//! | `/vehicle/dofs` | rows x dofs | m or rad (attribute `dof_units`) |
//! | `/vehicle/support_force` | rows x supports | N |
//! | `/vehicle/support_compression` | rows x supports | m (sleeper displacement - gap) |
//! | `/vehicle/support_in_contact` | rows x supports | - (uint8: 1 closed, 0 open) |
//! | `/vehicle/static_wheel_load` | wheels | N |
//! | `/vehicle/profile/x`, `/vehicle/profile/r` | samples | m |
//! | `/vehicle/profile_right/x`, `/vehicle/profile_right/r` (two rails) | samples | m |
//!
//! The group carries `wheels` (a label per wheel, e.g. `vehicle[0] wheel 1`), `wheel_vehicle`
//! (the vehicle of each wheel), `supports` (a label per support); `/vehicle/dofs` carries
//! `dof_names`, `dof_units` and `dof_vehicle`. `/vehicle/profile` is the rail's profile
//! `r(x)` (positive up) sampled along the meshed track (a synthesised random profile is thus
//! in the file); `/vehicle/irregularity` is what each wheel meets, `r(x) - e(s)` with `e` the
//! drop of a wheel flat.

use std::path::Path;

use hdf5::types::VarLenUnicode;
use hdf5::{Dataset, Extent, File, Group, H5Type, SimpleExtents};

use crate::error::{Error, Result};
use crate::output::hdf5_attrs::{h5err, string_attr, string_list_attr as list_attr, CHUNK_ROWS};
use crate::timedomain::{VehicleLayout, VehicleRow};

/// The per-wheel datasets, in the order of the buffers: (name, units, description).
const WHEEL_SETS: [(&str, &str, &str); 6] = [
    (
        "position",
        "m",
        "position of each wheel along the rail (x = 0 at the middle sleeper)",
    ),
    (
        "contact_force",
        "N",
        "wheel-rail contact force of each wheel, positive in compression (0: contact lost)",
    ),
    (
        "compression",
        "m",
        "contact compression of each wheel, z_wheel - w_rail + r - e (negative: a gap)",
    ),
    (
        "wheel_displacement",
        "m",
        "displacement of each wheel (its centre), positive downward",
    ),
    (
        "rail_displacement",
        "m",
        "rail displacement under each wheel, positive downward",
    ),
    (
        "irregularity",
        "m",
        "irregularity under each wheel, r(x) - e(s): rail profile (positive up) minus the drop \
         of a wheel flat",
    ),
];

fn describe(set: &Dataset, units: &str, description: &str) -> Result<()> {
    string_attr(set, "units", units)?;
    string_attr(set, "description", description)
}

fn growing<T: H5Type>(
    group: &Group,
    name: &str,
    columns: usize,
    units: &str,
    description: &str,
) -> Result<Dataset> {
    let column_extent = if columns > 0 {
        Extent::fixed(columns)
    } else {
        Extent::resizable(0)
    };
    let set = group
        .new_dataset::<T>()
        .chunk((CHUNK_ROWS, columns.max(1)))
        .shape(SimpleExtents::from_vec(vec![
            Extent::resizable(0),
            column_extent,
        ]))
        .create(name)
        .map_err(h5err(name))?;
    describe(&set, units, description)?;
    Ok(set)
}

fn fixed(group: &Group, name: &str, values: &[f64], units: &str, description: &str) -> Result<()> {
    let set = group
        .new_dataset_builder()
        .with_data(values)
        .create(name)
        .map_err(h5err(name))?;
    describe(&set, units, description)
}

fn append<T: H5Type>(
    set: &Dataset,
    values: &[T],
    start: usize,
    rows: usize,
    columns: usize,
    name: &str,
) -> Result<()> {
    let end = start + rows;
    set.resize((end, columns)).map_err(h5err(name))?;
    if columns == 0 || rows == 0 {
        return Ok(());
    }
    let view = ndarray::ArrayView2::from_shape((rows, columns), values)
        .map_err(|e| Error::Output(format!("HDF5: {name}: {e}")))?;
    set.write_slice(view, (start..end, ..)).map_err(h5err(name))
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
        let mut sets = Vec::with_capacity(WHEEL_SETS.len());
        for (name, units, description) in WHEEL_SETS {
            sets.push(growing::<f64>(&group, name, wheels, units, description)?);
        }
        let wheel_sets: [Dataset; 6] = sets
            .try_into()
            .map_err(|_| Error::Output("HDF5 recorder: vehicle datasets".into()))?;
        let in_contact = growing::<u8>(
            &group,
            "in_contact",
            wheels,
            "-",
            "1 where the wheel is in contact with the rail (contact force > 0), else 0",
        )?;
        let dofs = growing::<f64>(
            &group,
            "dofs",
            dof_count,
            "m or rad (see attribute dof_units)",
            "displacement of every vehicle DOF (bounce positive downward, pitch positive when \
             the front moves down), vehicles one after the other (attributes dof_names, \
             dof_units, dof_vehicle)",
        )?;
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
        let support_force = growing::<f64>(
            &group,
            "support_force",
            supports,
            "N",
            "force of each unilateral support (hanging sleeper on its ballast), positive in \
             compression (attribute supports of /vehicle names them)",
        )?;
        let support_compression = growing::<f64>(
            &group,
            "support_compression",
            supports,
            "m",
            "compression of each unilateral support: the sleeper's displacement (down positive) \
             minus its gap; negative while the gap is open",
        )?;
        let support_in_contact = growing::<u8>(
            &group,
            "support_in_contact",
            supports,
            "-",
            "1 where the unilateral support is closed (compression > 0: the hanging sleeper is \
             down on its ballast), else 0",
        )?;
        fixed(
            &group,
            "static_wheel_load",
            &layout.static_wheel_load,
            "N",
            "static load of each wheel (contact force of the static equilibrium)",
        )?;
        let profile = group.create_group("profile").map_err(h5err("profile"))?;
        fixed(
            &profile,
            "x",
            &layout.profile_x,
            "m",
            "positions of the samples of the rail's profile",
        )?;
        fixed(
            &profile,
            "r",
            &layout.profile_r,
            "m",
            "the rail's profile r(x) (sum of the irregularities), positive up (raises the rail \
             surface); empty for a smooth rail; on two rails the left rail's",
        )?;
        if let Some((x, r)) = &layout.right_profile {
            let right = group
                .create_group("profile_right")
                .map_err(h5err("profile_right"))?;
            fixed(
                &right,
                "x",
                x,
                "m",
                "positions of the samples of the right rail's profile (two rails)",
            )?;
            fixed(
                &right,
                "r",
                r,
                "m",
                "the right rail's profile r(x), positive up; empty for a smooth right rail",
            )?;
        }
        fixed(
            &group,
            "sleeper_x",
            &layout.sleeper_x,
            "m",
            "sleeper positions",
        )?;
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
        for (values, (name, _, _)) in quantities.iter().zip(WHEEL_SETS) {
            check(name, values.len(), self.wheels)?;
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
        for ((set, values), (name, _, _)) in
            self.wheel_sets.iter().zip(&self.buffers).zip(WHEEL_SETS)
        {
            append(set, values, start, k, self.wheels, name)?;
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

/// Reads the `/vehicle` group of a result file; `None` when the run had no vehicles.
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
    let raw = |name: &str| -> Result<Vec<f64>> {
        let set = group.dataset(name).map_err(|e| err(name, e))?;
        if set.size() == 0 {
            return Ok(Vec::new());
        }
        set.read_raw::<f64>().map_err(|e| err(name, e))
    };
    let contact_set = group
        .dataset("in_contact")
        .map_err(|e| err("in_contact", e))?;
    let rows = contact_set.shape().first().copied().unwrap_or(0);
    let in_contact = if contact_set.size() == 0 {
        Vec::new()
    } else {
        contact_set
            .read_raw::<u8>()
            .map_err(|e| err("in_contact", e))?
    };
    let dofs_set = group.dataset("dofs").map_err(|e| err("dofs", e))?;
    // Files written before the contact state was recorded have no support_compression or
    // support_in_contact: read as empty.
    let support_contact = match group.dataset("support_in_contact") {
        Ok(set) if set.size() > 0 => set
            .read_raw::<u8>()
            .map_err(|e| err("support_in_contact", e))?,
        _ => Vec::new(),
    };
    let support_compression = if group.link_exists("support_compression") {
        raw("support_compression")?
    } else {
        Vec::new()
    };
    let samples = |group_name: &str, name: &str| -> Result<Vec<f64>> {
        let profile = group.group(group_name).map_err(|e| err(group_name, e))?;
        let set = profile.dataset(name).map_err(|e| err(name, e))?;
        if set.size() == 0 {
            return Ok(Vec::new());
        }
        set.read_raw::<f64>().map_err(|e| err(name, e))
    };
    let profile_raw = |name: &str| samples("profile", name);
    let right_profile = if group.link_exists("profile_right") {
        Some((
            samples("profile_right", "x")?,
            samples("profile_right", "r")?,
        ))
    } else {
        None
    };
    Ok(Some(VehicleData {
        rows,
        position: raw("position")?,
        contact_force: raw("contact_force")?,
        wheel_displacement: raw("wheel_displacement")?,
        rail_displacement: raw("rail_displacement")?,
        irregularity: raw("irregularity")?,
        in_contact,
        dofs: raw("dofs")?,
        dof_names: read_list(&dofs_set, "dof_names", path)?,
        dof_units: read_list(&dofs_set, "dof_units", path)?,
        static_wheel_load: raw("static_wheel_load")?,
        profile_x: profile_raw("x")?,
        profile_r: profile_raw("r")?,
        right_profile,
        sleeper_x: raw("sleeper_x")?,
        supports: read_list(&group, "supports", path)?,
        support_force: raw("support_force")?,
        support_compression,
        support_in_contact: support_contact,
        wheels,
    }))
}
