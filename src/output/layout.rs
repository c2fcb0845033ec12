//! The layout of a result file, described once: the table [`DATASETS`] of every dataset a
//! time-domain run writes (group, name, axes, unit, description, dtype, storage, when it is
//! written) and the table [`ATTRIBUTES`] of the attributes beyond `units` and `description`.
//!
//! The writers ([`crate::output::hdf5::Hdf5Recorder`], [`crate::output::hdf5_vehicle`],
//! [`crate::output::hdf5_envelopes`]) create every dataset, its shape, chunks and its `units`
//! and `description` attributes from [`DATASETS`] through [`create_streamed`] and
//! [`write_fixed`]; the readers find each dataset and its expected shape through [`dataset`];
//! [`markdown`] renders both tables as the page `docs/reference/result-layout.md` (a test
//! compares the committed page with it and checks real result files against the tables).

use std::fmt::Write as _;

use hdf5::{Dataset, Extent, File, Group, SimpleExtents};

use crate::error::{Error, Result};
use crate::output::hdf5_attrs::{describe_dataset, h5err, string_list_attr, CHUNK_ROWS};

/// An axis of a dataset: what its index counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Recorded instants: the initial state, then every `[output] every`-th step.
    Rows,
    /// Loads (`[[load]]` tables, in order).
    Loads,
    /// Probes (`[output] probes`, in order).
    Probes,
    /// The two rails, left then right (two-rail tracks; attribute `rails`).
    Rails,
    /// Snapshots (the first step at or after each requested snapshot time).
    Snapshots,
    /// Rail nodes of the mesh, left to right.
    RailNodes,
    /// Sleepers of the mesh, left to right.
    Sleepers,
    /// Wheels of all vehicles (leading wheel of each vehicle first, vehicles in the order of
    /// their tables; on two rails left then right per wheelset).
    Wheels,
    /// Degrees of freedom of all vehicles, vehicle after vehicle.
    VehicleDofs,
    /// Unilateral supports (hanging sleepers).
    Supports,
    /// Samples of the (left) rail's profile along the meshed track.
    ProfileSamples,
    /// Samples of the right rail's profile (two rails).
    RightProfileSamples,
    /// Hanging sleepers (those whose ballast is a contact).
    HangingSleepers,
}

impl Axis {
    /// Every axis, in the order of the layout page.
    pub const ALL: [Axis; 13] = [
        Axis::Rows,
        Axis::Loads,
        Axis::Probes,
        Axis::Rails,
        Axis::Snapshots,
        Axis::RailNodes,
        Axis::Sleepers,
        Axis::Wheels,
        Axis::VehicleDofs,
        Axis::Supports,
        Axis::ProfileSamples,
        Axis::RightProfileSamples,
        Axis::HangingSleepers,
    ];

    /// The axis's name in shapes (`rows x probes x rails`).
    pub fn name(self) -> &'static str {
        match self {
            Axis::Rows => "rows",
            Axis::Loads => "loads",
            Axis::Probes => "probes",
            Axis::Rails => "rails",
            Axis::Snapshots => "snapshots",
            Axis::RailNodes => "rail nodes",
            Axis::Sleepers => "sleepers",
            Axis::Wheels => "wheels",
            Axis::VehicleDofs => "dofs",
            Axis::Supports => "supports",
            Axis::ProfileSamples => "samples",
            Axis::RightProfileSamples => "right samples",
            Axis::HangingSleepers => "hanging sleepers",
        }
    }

    /// What the axis counts.
    pub fn meaning(self) -> &'static str {
        match self {
            Axis::Rows => {
                "recorded instants: the initial state, then every `[output] every`-th step"
            }
            Axis::Loads => "loads (`[[load]]` tables, in order)",
            Axis::Probes => "probes (`[output] probes`, in order)",
            Axis::Rails => {
                "2: left, right (two-rail tracks; the dataset's attribute `rails` says so)"
            }
            Axis::Snapshots => "snapshots (each at the first step at or after its requested time)",
            Axis::RailNodes => "rail nodes of the mesh, left to right",
            Axis::Sleepers => "sleepers of the mesh, left to right",
            Axis::Wheels => {
                "wheels of all vehicles (leading wheel of each vehicle first, vehicles in the \
                 order of their tables; two rails: left then right wheel of each wheelset)"
            }
            Axis::VehicleDofs => "degrees of freedom of all vehicles, vehicle after vehicle",
            Axis::Supports => "unilateral supports (hanging sleepers)",
            Axis::ProfileSamples => "samples of the (left) rail's profile along the meshed track",
            Axis::RightProfileSamples => "samples of the right rail's profile (two rails)",
            Axis::HangingSleepers => "hanging sleepers (whose ballast is a contact)",
        }
    }
}

/// When a dataset or an attribute is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    /// In every result file of a run.
    Always,
    /// On a one-rail track.
    OneRail,
    /// On a two-rail track (`[track] rails = 2`).
    TwoRails,
    /// In a run with vehicles or unilateral supports (hanging sleepers).
    Contacts,
    /// In a run with vehicles or unilateral supports on a two-rail track.
    ContactsTwoRails,
    /// When the run linearised its pads about their static state under the loads at t = 0
    /// (a pad with a static curve, a run from the static state).
    PadPreload,
    /// With a `[variation]` of the supports.
    Variation,
    /// For a pad law carried by a fitted Prony series (fractional-Zener, table).
    FittedPad,
}

impl Condition {
    /// True when a run with `features` writes what this condition guards.
    pub fn holds(self, features: &RunFeatures) -> bool {
        match self {
            Condition::Always => true,
            Condition::OneRail => features.rails == 1,
            Condition::TwoRails => features.rails == 2,
            Condition::Contacts => features.contacts,
            Condition::ContactsTwoRails => features.contacts && features.rails == 2,
            Condition::PadPreload => features.pad_preload,
            Condition::Variation => features.variation,
            Condition::FittedPad => features.fitted_pad,
        }
    }

    /// False when the condition excludes a track of `rails` rails whatever the rest.
    fn allows_rails(self, rails: usize) -> bool {
        match self {
            Condition::OneRail => rails == 1,
            Condition::TwoRails | Condition::ContactsTwoRails => rails == 2,
            _ => true,
        }
    }

    /// The condition in words (the page's "written" column).
    pub fn describe(self) -> &'static str {
        match self {
            Condition::Always => "always",
            Condition::OneRail => "one rail",
            Condition::TwoRails => "two rails",
            Condition::Contacts => "vehicles or hanging sleepers",
            Condition::ContactsTwoRails => "vehicles or hanging sleepers, two rails",
            Condition::PadPreload => "pads linearised about their static state",
            Condition::Variation => "`[variation]`",
            Condition::FittedPad => "fitted pad law",
        }
    }
}

/// What decides which datasets and attributes a run's file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunFeatures {
    /// Number of rails: 1 or 2.
    pub rails: usize,
    /// The run has vehicles or unilateral supports (group `/vehicle`).
    pub contacts: bool,
    /// The pads were linearised about their static state (group `/pads`).
    pub pad_preload: bool,
    /// The supports scatter (`[variation]`, group `/supports/variation`).
    pub variation: bool,
    /// The pad law is carried by a fitted Prony series (root attributes `pad_fit_error_*`).
    pub fitted_pad: bool,
}

/// The element type of a dataset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dtype {
    /// 64-bit IEEE float.
    F64,
    /// Unsigned 8-bit integer (flags: 1 or 0).
    U8,
}

impl Dtype {
    /// The type's name on the page.
    pub fn name(self) -> &'static str {
        match self {
            Dtype::F64 => "float64",
            Dtype::U8 => "uint8",
        }
    }
}

/// How a dataset is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    /// Written once, contiguous (an empty one is chunked by the HDF5 library, one element per
    /// chunk).
    Fixed,
    /// Grows by rows during the run; chunks of `min(expected rows, CHUNK_ROWS)` rows
    /// ([`CHUNK_ROWS`] when the row count is not known).
    RunRows,
    /// Grows by rows during the run; chunks of [`CHUNK_ROWS`] rows.
    FullRows,
    /// Grows by snapshot; chunks of `expected snapshots` clamped to 1..=64.
    SnapshotTimes,
    /// Grows by snapshot; one snapshot per chunk.
    OneSnapshot,
}

impl Storage {
    /// The storage in words (the page's "storage" column).
    pub fn describe(self) -> &'static str {
        match self {
            Storage::Fixed => "written once",
            Storage::RunRows => "streamed, chunks of min(rows, 1024) rows",
            Storage::FullRows => "streamed, chunks of 1024 rows",
            Storage::SnapshotTimes => "streamed, chunks of min(snapshots, 64)",
            Storage::OneSnapshot => "streamed, one snapshot per chunk",
        }
    }
}

/// One dataset of a result file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DatasetSpec {
    /// Group path without the leading slash (`""`: the root).
    pub group: &'static str,
    /// Name of the dataset in its group.
    pub name: &'static str,
    /// Value of its `units` attribute (SI; `-` for a dimensionless value).
    pub unit: &'static str,
    /// Value of its `description` attribute.
    pub description: &'static str,
    /// Its axes, outermost first (the shape is their sizes).
    pub axes: &'static [Axis],
    /// When it is written.
    pub when: Condition,
    /// Element type.
    pub dtype: Dtype,
    /// How it is stored.
    pub storage: Storage,
}

impl DatasetSpec {
    /// The dataset's path without the leading slash (`probes/x`).
    pub fn path(&self) -> String {
        if self.group.is_empty() {
            self.name.to_string()
        } else {
            format!("{}/{}", self.group, self.name)
        }
    }

    /// True when `path` (with or without a leading slash) names this dataset.
    pub fn is_at(&self, path: &str) -> bool {
        let path = path.strip_prefix('/').unwrap_or(path);
        if self.group.is_empty() {
            path == self.name
        } else {
            path.strip_prefix(self.group)
                .and_then(|rest| rest.strip_prefix('/'))
                == Some(self.name)
        }
    }

    /// The shape in axis names (`rows x probes x rails`).
    pub fn shape_names(&self) -> String {
        self.axes
            .iter()
            .map(|a| a.name())
            .collect::<Vec<_>>()
            .join(" x ")
    }
}

/// The type of an attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttributeType {
    /// A scalar variable-length UTF-8 string.
    Text,
    /// A 1-D array of variable-length UTF-8 strings (possibly empty).
    TextList,
    /// A scalar 64-bit float.
    Float,
    /// A 1-D array of 64-bit floats.
    FloatList,
    /// A scalar unsigned 64-bit integer.
    Integer,
}

impl AttributeType {
    /// The type's name on the page.
    pub fn name(self) -> &'static str {
        match self {
            AttributeType::Text => "string",
            AttributeType::TextList => "array of strings",
            AttributeType::Float => "float64",
            AttributeType::FloatList => "array of float64",
            AttributeType::Integer => "uint64",
        }
    }
}

/// An attribute of a result file other than a dataset's `units`, `description` and `rails`
/// (every dataset has the first two; every dataset with a [`Axis::Rails`] axis the third).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AttributeSpec {
    /// Path of the group or dataset that carries it, without the leading slash (`""`: the
    /// root).
    pub object: &'static str,
    /// Name of the attribute.
    pub name: &'static str,
    /// Its type.
    pub kind: AttributeType,
    /// Its unit (`-` for text or a dimensionless value).
    pub unit: &'static str,
    /// What it holds.
    pub description: &'static str,
    /// When it is written.
    pub when: Condition,
}

const ROWS: &[Axis] = &[Axis::Rows];
const ROWS_LOADS: &[Axis] = &[Axis::Rows, Axis::Loads];
const ROWS_PROBES: &[Axis] = &[Axis::Rows, Axis::Probes];
const ROWS_PROBES_RAILS: &[Axis] = &[Axis::Rows, Axis::Probes, Axis::Rails];
const ROWS_WHEELS: &[Axis] = &[Axis::Rows, Axis::Wheels];
const ROWS_DOFS: &[Axis] = &[Axis::Rows, Axis::VehicleDofs];
const ROWS_SUPPORTS: &[Axis] = &[Axis::Rows, Axis::Supports];
const PROBES: &[Axis] = &[Axis::Probes];
const SNAPSHOTS: &[Axis] = &[Axis::Snapshots];
const SNAPSHOTS_NODES: &[Axis] = &[Axis::Snapshots, Axis::RailNodes];
const SNAPSHOTS_NODES_RAILS: &[Axis] = &[Axis::Snapshots, Axis::RailNodes, Axis::Rails];
const SNAPSHOTS_SLEEPERS: &[Axis] = &[Axis::Snapshots, Axis::Sleepers];
const RAIL_NODES: &[Axis] = &[Axis::RailNodes];
const SLEEPERS: &[Axis] = &[Axis::Sleepers];
const WHEELS: &[Axis] = &[Axis::Wheels];
const SAMPLES: &[Axis] = &[Axis::ProfileSamples];
const RIGHT_SAMPLES: &[Axis] = &[Axis::RightProfileSamples];
const HANGING: &[Axis] = &[Axis::HangingSleepers];

/// A dataset entry of [`DATASETS`] (float64).
const fn set(
    group: &'static str,
    name: &'static str,
    unit: &'static str,
    axes: &'static [Axis],
    when: Condition,
    storage: Storage,
    description: &'static str,
) -> DatasetSpec {
    DatasetSpec {
        group,
        name,
        unit,
        description,
        axes,
        when,
        dtype: Dtype::F64,
        storage,
    }
}

/// A uint8 entry of [`DATASETS`].
const fn flags(
    group: &'static str,
    name: &'static str,
    axes: &'static [Axis],
    when: Condition,
    storage: Storage,
    description: &'static str,
) -> DatasetSpec {
    DatasetSpec {
        dtype: Dtype::U8,
        ..set(group, name, "-", axes, when, storage, description)
    }
}

use Condition::{
    Always, Contacts, ContactsTwoRails, FittedPad, OneRail, PadPreload, TwoRails, Variation,
};
use Storage::{Fixed, FullRows, OneSnapshot, RunRows, SnapshotTimes};

/// Every dataset a result file of a run can hold, group by group. A path appears once per
/// rail count (a one-rail and a two-rail entry where the two differ).
pub static DATASETS: &[DatasetSpec] = &[
    set(
        "",
        "time",
        "s",
        ROWS,
        Always,
        RunRows,
        "time of each recorded row",
    ),
    set(
        "load",
        "force",
        "N",
        ROWS_LOADS,
        Always,
        RunRows,
        "force of each load, positive downward",
    ),
    set(
        "load",
        "position",
        "m",
        ROWS_LOADS,
        Always,
        RunRows,
        "position of each load along the rail (x = 0 at the middle sleeper)",
    ),
    set(
        "probes",
        "x",
        "m",
        PROBES,
        Always,
        Fixed,
        "probe positions along the rail (x = 0 at the middle sleeper)",
    ),
    set(
        "probes",
        "rail_displacement",
        "m",
        ROWS_PROBES,
        OneRail,
        RunRows,
        "rail displacement at each probe, positive downward",
    ),
    set(
        "probes",
        "rail_displacement",
        "m",
        ROWS_PROBES_RAILS,
        TwoRails,
        RunRows,
        "rail displacement at each probe on each rail (last axis: left, right; attribute rails), \
         positive downward",
    ),
    set(
        "probes",
        "rail_velocity",
        "m/s",
        ROWS_PROBES,
        OneRail,
        RunRows,
        "rail velocity at each probe, positive downward",
    ),
    set(
        "probes",
        "rail_velocity",
        "m/s",
        ROWS_PROBES_RAILS,
        TwoRails,
        RunRows,
        "rail velocity at each probe on each rail (last axis: left, right; attribute rails), \
         positive downward",
    ),
    set(
        "probes",
        "sleeper_displacement",
        "m",
        ROWS_PROBES,
        OneRail,
        RunRows,
        "displacement of the sleeper nearest each probe (see attribute sleeper_x), positive \
         downward",
    ),
    set(
        "probes",
        "sleeper_displacement",
        "m",
        ROWS_PROBES,
        TwoRails,
        RunRows,
        "bounce of the sleeper nearest each probe (see attribute sleeper_x), positive downward",
    ),
    set(
        "probes",
        "pad_force",
        "N",
        ROWS_PROBES,
        OneRail,
        RunRows,
        "force in the pad of the sleeper nearest each probe, positive in compression",
    ),
    set(
        "probes",
        "pad_force",
        "N",
        ROWS_PROBES_RAILS,
        TwoRails,
        RunRows,
        "force in the pad under each rail at the sleeper nearest each probe (last axis: left, \
         right; attribute rails), positive in compression",
    ),
    set(
        "probes",
        "ballast_force",
        "N",
        ROWS_PROBES,
        OneRail,
        RunRows,
        "force in the ballast under the sleeper nearest each probe, positive in compression",
    ),
    set(
        "probes",
        "ballast_force",
        "N",
        ROWS_PROBES,
        TwoRails,
        RunRows,
        "vertical force in the ballast under the whole sleeper nearest each probe, positive in \
         compression",
    ),
    set(
        "probes",
        "sleeper_roll",
        "rad",
        ROWS_PROBES,
        TwoRails,
        RunRows,
        "roll of the sleeper nearest each probe (see attribute sleeper_x), positive when the \
         left seat moves down",
    ),
    set(
        "snapshots",
        "time",
        "s",
        SNAPSHOTS,
        Always,
        SnapshotTimes,
        "time of each snapshot",
    ),
    set(
        "snapshots",
        "x_rail",
        "m",
        RAIL_NODES,
        Always,
        Fixed,
        "rail node positions",
    ),
    set(
        "snapshots",
        "rail_displacement",
        "m",
        SNAPSHOTS_NODES,
        OneRail,
        OneSnapshot,
        "rail displacement at every rail node, one row per snapshot, positive downward",
    ),
    set(
        "snapshots",
        "rail_displacement",
        "m",
        SNAPSHOTS_NODES_RAILS,
        TwoRails,
        OneSnapshot,
        "rail displacement at every rail node on each rail (last axis: left, right; attribute \
         rails), one row per snapshot, positive downward",
    ),
    set(
        "snapshots",
        "x_sleeper",
        "m",
        SLEEPERS,
        Always,
        Fixed,
        "sleeper positions",
    ),
    set(
        "snapshots",
        "sleeper_displacement",
        "m",
        SNAPSHOTS_SLEEPERS,
        OneRail,
        OneSnapshot,
        "displacement of every sleeper, one row per snapshot, positive downward",
    ),
    set(
        "snapshots",
        "sleeper_displacement",
        "m",
        SNAPSHOTS_SLEEPERS,
        TwoRails,
        OneSnapshot,
        "bounce of every sleeper, one row per snapshot, positive downward",
    ),
    set(
        "snapshots",
        "sleeper_roll",
        "rad",
        SNAPSHOTS_SLEEPERS,
        TwoRails,
        OneSnapshot,
        "roll of every sleeper, one row per snapshot, positive when the left seat moves down",
    ),
    set(
        "pads",
        "x",
        "m",
        SLEEPERS,
        PadPreload,
        Fixed,
        "sleeper (pad) positions",
    ),
    set(
        "pads",
        "static_force",
        "N",
        SLEEPERS,
        PadPreload,
        Fixed,
        "static force of each pad under the loads at t = 0, compression positive, its force at \
         rest (attribute at_rest) included, on the pad's static curve",
    ),
    set(
        "pads",
        "tangent_stiffness",
        "N/m",
        SLEEPERS,
        PadPreload,
        Fixed,
        "tangent stiffness dF/du of the pad's static curve at its static force",
    ),
    set(
        "pads",
        "factor",
        "-",
        SLEEPERS,
        PadPreload,
        Fixed,
        "factor k_t(F) / k_t(F_rest) on each pad's dynamic law (its linearisation)",
    ),
    set(
        "vehicle",
        "position",
        "m",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "position of each wheel along the rail (x = 0 at the middle sleeper)",
    ),
    set(
        "vehicle",
        "contact_force",
        "N",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "wheel-rail contact force of each wheel, positive in compression (0: contact lost)",
    ),
    set(
        "vehicle",
        "compression",
        "m",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "contact compression of each wheel, z_wheel - w_rail + r - e (negative: a gap)",
    ),
    set(
        "vehicle",
        "wheel_displacement",
        "m",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "displacement of each wheel (its centre), positive downward",
    ),
    set(
        "vehicle",
        "rail_displacement",
        "m",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "rail displacement under each wheel, positive downward",
    ),
    set(
        "vehicle",
        "irregularity",
        "m",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "irregularity under each wheel, r(x) - e(s): rail profile (positive up) minus the drop \
         of a wheel flat",
    ),
    flags(
        "vehicle",
        "in_contact",
        ROWS_WHEELS,
        Contacts,
        FullRows,
        "1 where the wheel is in contact with the rail (contact force > 0), else 0",
    ),
    set(
        "vehicle",
        "dofs",
        "m or rad (see attribute dof_units)",
        ROWS_DOFS,
        Contacts,
        FullRows,
        "displacement of every vehicle DOF (bounce positive downward, pitch positive when the \
         front moves down), vehicles one after the other (attributes dof_names, dof_units, \
         dof_vehicle)",
    ),
    set(
        "vehicle",
        "support_force",
        "N",
        ROWS_SUPPORTS,
        Contacts,
        FullRows,
        "force of each unilateral support (hanging sleeper on its ballast), positive in \
         compression (attribute supports of /vehicle names them)",
    ),
    set(
        "vehicle",
        "support_compression",
        "m",
        ROWS_SUPPORTS,
        Contacts,
        FullRows,
        "compression of each unilateral support: the sleeper's displacement (down positive) \
         minus its gap; negative while the gap is open",
    ),
    flags(
        "vehicle",
        "support_in_contact",
        ROWS_SUPPORTS,
        Contacts,
        FullRows,
        "1 where the unilateral support is closed (compression > 0: the hanging sleeper is \
         down on its ballast), else 0",
    ),
    set(
        "vehicle",
        "static_wheel_load",
        "N",
        WHEELS,
        Contacts,
        Fixed,
        "static load of each wheel (contact force of the static equilibrium)",
    ),
    set(
        "vehicle/profile",
        "x",
        "m",
        SAMPLES,
        Contacts,
        Fixed,
        "positions of the samples of the rail's profile",
    ),
    set(
        "vehicle/profile",
        "r",
        "m",
        SAMPLES,
        Contacts,
        Fixed,
        "the rail's profile r(x) (sum of the irregularities), positive up (raises the rail \
         surface); empty for a smooth rail; on two rails the left rail's",
    ),
    set(
        "vehicle/profile_right",
        "x",
        "m",
        RIGHT_SAMPLES,
        ContactsTwoRails,
        Fixed,
        "positions of the samples of the right rail's profile (two rails)",
    ),
    set(
        "vehicle/profile_right",
        "r",
        "m",
        RIGHT_SAMPLES,
        ContactsTwoRails,
        Fixed,
        "the right rail's profile r(x), positive up; empty for a smooth right rail",
    ),
    set(
        "vehicle",
        "sleeper_x",
        "m",
        SLEEPERS,
        Contacts,
        Fixed,
        "sleeper positions",
    ),
    set(
        "envelopes",
        "x_sleeper",
        "m",
        SLEEPERS,
        Always,
        Fixed,
        "position of each sleeper",
    ),
    set(
        "envelopes",
        "pad_force_max",
        "N",
        SLEEPERS,
        Always,
        Fixed,
        "largest rail-seat (pad) force of each sleeper over the whole run (every step), \
         compression positive",
    ),
    set(
        "envelopes",
        "pad_force_min",
        "N",
        SLEEPERS,
        Always,
        Fixed,
        "smallest rail-seat (pad) force of each sleeper over the whole run (every step), \
         compression positive",
    ),
    set(
        "envelopes",
        "ballast_force_max",
        "N",
        SLEEPERS,
        Always,
        Fixed,
        "largest ballast force under each sleeper (per rail) over the whole run (every step), \
         compression positive",
    ),
    set(
        "envelopes",
        "ballast_force_min",
        "N",
        SLEEPERS,
        Always,
        Fixed,
        "smallest ballast force under each sleeper (per rail) over the whole run (every step), \
         compression positive",
    ),
    set(
        "envelopes",
        "sleeper_displacement_max",
        "m",
        SLEEPERS,
        Always,
        Fixed,
        "largest displacement of each sleeper over the whole run (every step), down positive",
    ),
    set(
        "envelopes",
        "sleeper_displacement_min",
        "m",
        SLEEPERS,
        Always,
        Fixed,
        "smallest displacement of each sleeper over the whole run (every step), down positive",
    ),
    set(
        "supports",
        "pad_stiffness",
        "N/m",
        SLEEPERS,
        Always,
        Fixed,
        "pad stiffness per rail seat of each sleeper (after zones and variation)",
    ),
    set(
        "supports",
        "pad_damping",
        "N s/m",
        SLEEPERS,
        Always,
        Fixed,
        "pad viscous damping per rail seat of each sleeper",
    ),
    set(
        "supports",
        "ballast_stiffness",
        "N/m",
        SLEEPERS,
        Always,
        Fixed,
        "ballast stiffness under the whole sleeper (after zones and variation)",
    ),
    set(
        "supports",
        "ballast_damping",
        "N s/m",
        SLEEPERS,
        Always,
        Fixed,
        "ballast viscous damping under the whole sleeper",
    ),
    set(
        "supports",
        "sleeper_mass",
        "kg",
        SLEEPERS,
        Always,
        Fixed,
        "mass of the whole sleeper",
    ),
    set(
        "supports",
        "hanging_sleepers",
        "-",
        HANGING,
        Always,
        Fixed,
        "mesh index (0 = leftmost) of each hanging sleeper, whose ballast is a contact",
    ),
    set(
        "supports/variation",
        "ballast_factor",
        "-",
        SLEEPERS,
        Variation,
        Fixed,
        "lognormal factor (mean 1) drawn for the ballast stiffness of each sleeper",
    ),
    set(
        "supports/variation",
        "pad_factor",
        "-",
        SLEEPERS,
        Variation,
        Fixed,
        "lognormal factor (mean 1) drawn for the pad stiffness of each sleeper",
    ),
];

/// An entry of [`ATTRIBUTES`].
const fn attr(
    object: &'static str,
    name: &'static str,
    kind: AttributeType,
    unit: &'static str,
    when: Condition,
    description: &'static str,
) -> AttributeSpec {
    AttributeSpec {
        object,
        name,
        kind,
        unit,
        description,
        when,
    }
}

use AttributeType::{Float, FloatList, Integer, Text, TextList};

/// The `sleeper_x` attribute's description.
const SLEEPER_X: &str = "position of the sleeper used for each probe";

/// Every attribute of a result file beyond the datasets' `units`, `description` and `rails`.
pub static ATTRIBUTES: &[AttributeSpec] = &[
    attr("", "program", Text, "-", Always, "`trackdyn`"),
    attr(
        "",
        "program_version",
        Text,
        "-",
        Always,
        "version of trackdyn that wrote the file",
    ),
    attr(
        "",
        "scenario",
        Text,
        "-",
        Always,
        "the full text of the scenario file",
    ),
    attr(
        "",
        "sign_convention",
        Text,
        "-",
        Always,
        "the sign convention: force, displacement and velocity positive downward (into the \
         track), pad and ballast forces positive in compression",
    ),
    attr(
        "",
        "units",
        Text,
        "-",
        Always,
        "`SI` and the units of the numeric root attributes",
    ),
    attr("", "time_step", Float, "s", Always, "integration time step"),
    attr(
        "",
        "warnings",
        TextList,
        "-",
        Always,
        "the run's warnings, as printed on stderr (possibly none): implausible scenario values \
         with the unit probably meant, what is legal but unwise and what it costs, then what \
         the results say is absurd (found after the run)",
    ),
    attr(
        "",
        "warning_kinds",
        TextList,
        "-",
        Always,
        "the kind of each warning, in the order of `warnings`: `implausible_value`, \
         `absurd_result`, `coarse_time_step`, `coarse_load_path`, `coarse_record`, \
         `fast_pad_relaxation`, `pad_temperature_shift`, `pad_table_band`, \
         `pad_preload_uniform`",
    ),
    attr(
        "",
        "pad",
        Text,
        "-",
        Always,
        "how the pad was integrated: its law, temperature, preload and Prony series",
    ),
    attr(
        "",
        "pad_fit_error_magnitude",
        Float,
        "-",
        FittedPad,
        "largest relative `|k*|` error of the fitted Prony series over the run's band",
    ),
    attr(
        "",
        "pad_fit_error_phase_deg",
        Float,
        "deg",
        FittedPad,
        "largest phase error of the fitted Prony series over the run's band",
    ),
    attr(
        "",
        "steps",
        Integer,
        "-",
        Always,
        "number of time steps taken (written when the run finishes)",
    ),
    attr(
        "",
        "wall_time",
        Float,
        "s",
        Always,
        "wall-clock time of the stepping (written when the run finishes)",
    ),
    attr(
        "",
        "max_rail_displacement",
        Float,
        "m",
        Always,
        "largest absolute rail displacement seen at a probe or snapshot (written when the run \
         finishes)",
    ),
    attr(
        "probes/sleeper_displacement",
        "sleeper_x",
        FloatList,
        "m",
        Always,
        SLEEPER_X,
    ),
    attr(
        "probes/pad_force",
        "sleeper_x",
        FloatList,
        "m",
        Always,
        SLEEPER_X,
    ),
    attr(
        "probes/ballast_force",
        "sleeper_x",
        FloatList,
        "m",
        Always,
        SLEEPER_X,
    ),
    attr(
        "probes/sleeper_roll",
        "sleeper_x",
        FloatList,
        "m",
        TwoRails,
        SLEEPER_X,
    ),
    attr(
        "pads",
        "at_rest",
        Float,
        "N",
        PadPreload,
        "static force of every pad at rest (`pad.preload.value`)",
    ),
    attr(
        "vehicle",
        "wheels",
        TextList,
        "-",
        Contacts,
        "a label per wheel, e.g. `vehicle[0] wheel 1`",
    ),
    attr(
        "vehicle",
        "wheel_vehicle",
        TextList,
        "-",
        Contacts,
        "the vehicle of each wheel, e.g. `vehicle[0]`",
    ),
    attr(
        "vehicle",
        "supports",
        TextList,
        "-",
        Contacts,
        "a label per unilateral support",
    ),
    attr(
        "vehicle/dofs",
        "dof_names",
        TextList,
        "-",
        Contacts,
        "name of each vehicle DOF",
    ),
    attr(
        "vehicle/dofs",
        "dof_units",
        TextList,
        "-",
        Contacts,
        "unit of each vehicle DOF (`m` or `rad`)",
    ),
    attr(
        "vehicle/dofs",
        "dof_vehicle",
        TextList,
        "-",
        Contacts,
        "the vehicle of each DOF, e.g. `vehicle[0]`",
    ),
    attr(
        "supports/variation",
        "cov",
        Float,
        "-",
        Variation,
        "coefficient of variation of the drawn factors (`[variation] cov`)",
    ),
    attr(
        "supports/variation",
        "correlation_length",
        Float,
        "m",
        Variation,
        "correlation length of the underlying Gaussian field",
    ),
    attr(
        "supports/variation",
        "seed",
        Integer,
        "-",
        Variation,
        "the seed of the draw (the same seed gives the same track on every machine)",
    ),
];

/// The entry of [`DATASETS`] at `path` (with or without a leading slash) on a track of `rails`
/// rails; an error naming the path when the table has none.
pub fn dataset(path: &str, rails: usize) -> Result<&'static DatasetSpec> {
    DATASETS
        .iter()
        .find(|s| s.is_at(path) && s.when.allows_rails(rails))
        .ok_or_else(|| {
            Error::Output(format!(
                "result layout: no dataset `{path}` on a track of {rails} rail(s) in the table"
            ))
        })
}

/// The datasets a run with `features` writes, in the order of [`DATASETS`].
pub fn datasets_of(features: &RunFeatures) -> impl Iterator<Item = &'static DatasetSpec> + '_ {
    DATASETS.iter().filter(|s| s.when.holds(features))
}

/// The attributes a run with `features` writes, in the order of [`ATTRIBUTES`].
pub fn attributes_of(features: &RunFeatures) -> impl Iterator<Item = &'static AttributeSpec> + '_ {
    ATTRIBUTES.iter().filter(|a| a.when.holds(features))
}

/// The size of every axis of one result file (the shape of a dataset is the sizes of its
/// axes; [`Axis::Rails`] is always 2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AxisSizes {
    /// Recorded rows.
    pub rows: usize,
    /// Loads.
    pub loads: usize,
    /// Probes.
    pub probes: usize,
    /// Snapshots.
    pub snapshots: usize,
    /// Rail nodes.
    pub rail_nodes: usize,
    /// Sleepers.
    pub sleepers: usize,
    /// Wheels.
    pub wheels: usize,
    /// Vehicle DOFs.
    pub vehicle_dofs: usize,
    /// Unilateral supports.
    pub supports: usize,
    /// Samples of the (left) rail's profile.
    pub profile_samples: usize,
    /// Samples of the right rail's profile.
    pub right_profile_samples: usize,
    /// Hanging sleepers.
    pub hanging_sleepers: usize,
}

impl AxisSizes {
    /// The size of `axis`.
    pub fn of(&self, axis: Axis) -> usize {
        match axis {
            Axis::Rows => self.rows,
            Axis::Loads => self.loads,
            Axis::Probes => self.probes,
            Axis::Rails => 2,
            Axis::Snapshots => self.snapshots,
            Axis::RailNodes => self.rail_nodes,
            Axis::Sleepers => self.sleepers,
            Axis::Wheels => self.wheels,
            Axis::VehicleDofs => self.vehicle_dofs,
            Axis::Supports => self.supports,
            Axis::ProfileSamples => self.profile_samples,
            Axis::RightProfileSamples => self.right_profile_samples,
            Axis::HangingSleepers => self.hanging_sleepers,
        }
    }

    /// The shape of `spec` in a file of these sizes.
    pub fn shape(&self, spec: &DatasetSpec) -> Vec<usize> {
        spec.axes.iter().map(|&a| self.of(a)).collect()
    }
}

/// The chunk lengths along the growing axis of one file's streamed datasets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChunkLengths {
    /// Rows per chunk of the [`Storage::RunRows`] datasets.
    pub rows: usize,
    /// Snapshots per chunk of the [`Storage::SnapshotTimes`] datasets.
    pub snapshot_times: usize,
}

impl ChunkLengths {
    /// The chunk lengths of a run of `expected_rows` rows (0: unknown) and
    /// `expected_snapshots` snapshots.
    pub fn of_run(expected_rows: usize, expected_snapshots: usize) -> Self {
        ChunkLengths {
            rows: match expected_rows {
                0 => CHUNK_ROWS,
                n => n.min(CHUNK_ROWS),
            },
            snapshot_times: expected_snapshots.clamp(1, 64),
        }
    }

    /// The chunk length along the growing axis of `storage` (`None`: not chunked).
    fn along(&self, storage: Storage) -> Option<usize> {
        match storage {
            Storage::Fixed => None,
            Storage::RunRows => Some(self.rows),
            Storage::FullRows => Some(CHUNK_ROWS),
            Storage::SnapshotTimes => Some(self.snapshot_times),
            Storage::OneSnapshot => Some(1),
        }
    }
}

/// The group `path` of `file` (`""`: the root), created when it does not exist yet.
fn group_of(file: &File, path: &str) -> Result<Group> {
    if path.is_empty() {
        file.group("/").map_err(h5err("/"))
    } else if file.link_exists(path) {
        file.group(path).map_err(h5err(path))
    } else {
        file.create_group(path).map_err(h5err(path))
    }
}

/// Creates the empty streamed dataset `spec` in `file`: its growing first axis starts at 0
/// rows, every other axis has its size in `sizes` (an empty axis is left resizable, since
/// HDF5 chunks cannot be empty), chunks as `spec.storage` and `chunks` say; writes its `units`
/// and `description` attributes and, with a [`Axis::Rails`] axis, `rails = ["left", "right"]`.
pub fn create_streamed(
    file: &File,
    spec: &DatasetSpec,
    sizes: &AxisSizes,
    chunks: &ChunkLengths,
) -> Result<Dataset> {
    let path = spec.path();
    let first = chunks.along(spec.storage).ok_or_else(|| {
        Error::Output(format!(
            "result layout: `{path}` is written once, not streamed"
        ))
    })?;
    let mut extents = vec![Extent::resizable(0)];
    let mut chunk = vec![first.max(1)];
    for &axis in &spec.axes[1..] {
        let n = sizes.of(axis);
        extents.push(match axis {
            Axis::Rails => Extent::fixed(n),
            _ if n > 0 => Extent::fixed(n),
            _ => Extent::resizable(0),
        });
        chunk.push(n.max(1));
    }
    let group = group_of(file, spec.group)?;
    let builder = match spec.dtype {
        Dtype::F64 => group.new_dataset::<f64>(),
        Dtype::U8 => group.new_dataset::<u8>(),
    };
    let set = builder
        .chunk(chunk)
        .shape(SimpleExtents::from_vec(extents))
        .create(spec.name)
        .map_err(h5err(&path))?;
    describe_dataset(&set, spec.unit, spec.description)?;
    if spec.axes.contains(&Axis::Rails) {
        string_list_attr(&set, "rails", &["left".to_string(), "right".to_string()])?;
    }
    Ok(set)
}

/// Writes the fixed 1-D float dataset `spec` holding `values` into `file`, with its `units`
/// and `description` attributes.
pub fn write_fixed(file: &File, spec: &DatasetSpec, values: &[f64]) -> Result<Dataset> {
    let path = spec.path();
    if spec.storage != Storage::Fixed || spec.dtype != Dtype::F64 || spec.axes.len() != 1 {
        return Err(Error::Output(format!(
            "result layout: `{path}` is not a fixed 1-D float dataset"
        )));
    }
    let set = group_of(file, spec.group)?
        .new_dataset_builder()
        .with_data(values)
        .create(spec.name)
        .map_err(h5err(&path))?;
    describe_dataset(&set, spec.unit, spec.description)?;
    Ok(set)
}

/// Escapes `|` for a Markdown table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The page `docs/reference/result-layout.md`: the axes, [`DATASETS`] and [`ATTRIBUTES`] as
/// Markdown tables.
pub fn markdown() -> String {
    let mut page = String::new();
    page.push_str(
        "# Result file layout (HDF5)\n\n\
         <!-- Generated from src/output/layout.rs by `trackdyn::output::layout::markdown()`; \
         do not edit. Regenerate with `TRACKDYN_BLESS=1 cargo test --release --test \
         result_layout`. -->\n\n\
         What `trackdyn run` writes into its result file. All values are SI. Force, \
         displacement and velocity are positive **downward** (into the track); pad and ballast \
         forces are positive in **compression**. x = 0 is at the middle sleeper. Every dataset \
         has a `units` and a `description` attribute (strings); every dataset with a `rails` \
         axis has a `rails` attribute `[\"left\", \"right\"]`. The same table drives the writer \
         and the reader (`src/output/layout.rs`).\n\n\
         ## Axes\n\n\
         A dataset's shape is the sizes of its axes, outermost first.\n\n\
         | axis | counts |\n| --- | --- |\n",
    );
    for axis in Axis::ALL {
        let _ = writeln!(page, "| {} | {} |", axis.name(), cell(axis.meaning()));
    }
    page.push_str(
        "\n## Datasets\n\n\
         \"Written\" says which runs hold the dataset: `one rail` and `two rails` entries of \
         the same path are its two forms.\n\n\
         | path | shape | unit | type | written | storage | description |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for s in DATASETS {
        let _ = writeln!(
            page,
            "| `/{}` | {} | {} | {} | {} | {} | {} |",
            s.path(),
            s.shape_names(),
            cell(s.unit),
            s.dtype.name(),
            s.when.describe(),
            s.storage.describe(),
            cell(s.description)
        );
    }
    page.push_str(
        "\n## Attributes\n\n\
         Beyond each dataset's `units`, `description` and `rails`. `/` is the root.\n\n\
         | on | attribute | type | unit | written | description |\n\
         | --- | --- | --- | --- | --- | --- |\n",
    );
    for a in ATTRIBUTES {
        let _ = writeln!(
            page,
            "| `/{}` | `{}` | {} | {} | {} | {} |",
            a.object,
            a.name,
            a.kind.name(),
            cell(a.unit),
            a.when.describe(),
            cell(a.description)
        );
    }
    page
}

/// Appends `rows` rows of `values` (row-major, each row of shape `row_shape`: the dataset's
/// axes after the first) to the streamed dataset `set` from row `start` on.
pub(crate) fn append_rows<T: hdf5::H5Type>(
    set: &Dataset,
    values: &[T],
    start: usize,
    rows: usize,
    row_shape: &[usize],
    name: &str,
) -> Result<()> {
    let end = start + rows;
    let shape_error = |e: ndarray::ShapeError| Error::Output(format!("HDF5: {name}: {e}"));
    match *row_shape {
        [] => {
            set.resize((end,)).map_err(h5err(name))?;
            set.write_slice(values, start..end).map_err(h5err(name))
        }
        [columns] => {
            set.resize((end, columns)).map_err(h5err(name))?;
            if columns == 0 || rows == 0 {
                return Ok(());
            }
            let view =
                ndarray::ArrayView2::from_shape((rows, columns), values).map_err(shape_error)?;
            set.write_slice(view, (start..end, ..)).map_err(h5err(name))
        }
        [columns, depth] => {
            set.resize((end, columns, depth)).map_err(h5err(name))?;
            if columns == 0 || rows == 0 {
                return Ok(());
            }
            let view = ndarray::ArrayView3::from_shape((rows, columns, depth), values)
                .map_err(shape_error)?;
            set.write_slice(view, (start..end, .., ..))
                .map_err(h5err(name))
        }
        _ => Err(Error::Output(format!(
            "HDF5: {name}: rows of shape {row_shape:?} are not written by this program"
        ))),
    }
}

/// True when [`ATTRIBUTES`] gives the dataset or group `object` the attribute `name`.
pub fn carries(object: &str, name: &str) -> bool {
    ATTRIBUTES
        .iter()
        .any(|a| a.object == object && a.name == name)
}

/// Reads the whole dataset `spec` of `file` (row-major), requiring the shape the table gives
/// it in a file of `sizes`; an error names the file, the dataset and both shapes.
pub fn read_values<T: hdf5::H5Type>(
    file: &File,
    spec: &DatasetSpec,
    sizes: &AxisSizes,
) -> Result<Vec<T>> {
    let path = spec.path();
    let err = |e: &dyn std::fmt::Display| {
        Error::Output(format!("HDF5: {}: {path}: {e}", file.filename()))
    };
    let set = file.dataset(&path).map_err(|e| err(&e))?;
    let (expected, found) = (sizes.shape(spec), set.shape());
    if expected != found {
        return Err(err(&format!(
            "expected shape {expected:?} ({}), found {found:?}",
            spec.shape_names()
        )));
    }
    if set.size() == 0 {
        return Ok(Vec::new());
    }
    set.read_raw::<T>().map_err(|e| err(&e))
}

/// The length of the first axis of the dataset at `path` of `file` (0 when it has none).
pub fn leading_length(file: &File, path: &str) -> Result<usize> {
    let set = file
        .dataset(path)
        .map_err(|e| Error::Output(format!("HDF5: {}: {path}: {e}", file.filename())))?;
    Ok(set.shape().first().copied().unwrap_or(0))
}
