//! HDF5 result files of time-domain runs: a streaming [`Hdf5Recorder`] and a reader,
//! [`read_run`].
//!
//! # Layout
//! Every dataset and attribute of a result file is described once, in the tables of
//! [`crate::output::layout`] ([`layout::DATASETS`], [`layout::ATTRIBUTES`]): the writer creates
//! the datasets from them, the reader finds them and their shapes through them, and the page
//! `docs/reference/result-layout.md` is generated from them. All values in SI units; force and
//! displacement positive downward (into the track), pad and ballast forces positive in
//! compression. On a two-rail track (`[track] rails = 2`) the rail quantities gain a last
//! axis of 2 (left, right; a `rails` attribute `["left", "right"]` on each says so), the
//! sleeper displacement is the bounce, the ballast force that of the whole sleeper, and the
//! roll is added (positive when the left seat moves down).
//!
//! `/pads` is written when the run linearised each pad about its static state under the loads
//! at t = 0 ([`crate::timedomain::pad_preload`]: a pad with a static curve, a run from the static
//! state): each pad's static force (its rest force, attribute `at_rest` [N], included), the
//! tangent stiffness `k_t(F)` of the static curve there and the factor `k_t(F) / k_t(F_rest)` on
//! its dynamic law.
//!
//! # Streaming and atomicity
//! The recorder writes into a temporary file beside the final one (see
//! [`atomic::temporary_path`]) and renames it into place in [`Recorder::finish`]. Probe rows are
//! buffered [`CHUNK_ROWS`] at a time and appended to chunked, resizable datasets, so memory
//! does not grow with the number of steps; each snapshot is written when it arrives. A
//! recorder dropped before `finish` (an error, Ctrl-C) removes its temporary file: no
//! half-written file ever stands under the final name.

use std::path::{Path, PathBuf};

use hdf5::types::VarLenUnicode;
use hdf5::{Dataset, File};

use crate::error::{Error, Result};
use crate::output::atomic;
pub use crate::output::hdf5_attrs::CHUNK_ROWS;
use crate::output::hdf5_attrs::{h5err, string_attr, string_list_attr, write_scalar_attr};
use crate::output::hdf5_vehicle::VehicleSets;
use crate::output::layout::{self, AxisSizes, ChunkLengths};
use crate::timedomain::{
    ProbeRow, RecordLayout, Recorder, RunSummary, Snapshot, VehicleLayout, VehicleRow,
};
use crate::warning::{self, Warning};

/// Value of the root attribute `program`.
pub const PROGRAM: &str = "trackdyn";

/// Value of the root attribute `sign_convention`.
pub const SIGN_CONVENTION: &str =
    "force, displacement and velocity positive downward (into the track); \
pad and ballast forces positive in compression";

/// The probe quantities of `/probes`, in the order of the buffers and of [`ProbeRow`]'s
/// fields (each described in [`layout::DATASETS`]).
const PROBE_SETS: [&str; 5] = [
    "probes/rail_displacement",
    "probes/rail_velocity",
    "probes/sleeper_displacement",
    "probes/pad_force",
    "probes/ballast_force",
];

/// One open streamed dataset: its table entry and the shape of one row (its axes after the
/// first).
struct Stream {
    set: Dataset,
    spec: &'static layout::DatasetSpec,
    row_shape: Vec<usize>,
    /// Values per row (the product of `row_shape`).
    width: usize,
}

impl Stream {
    /// Creates the streamed dataset at `path` of the table for a track of `rails` rails.
    fn create(
        file: &File,
        path: &str,
        rails: usize,
        sizes: &AxisSizes,
        chunks: &ChunkLengths,
    ) -> Result<Self> {
        let spec = layout::dataset(path, rails)?;
        let set = layout::create_streamed(file, spec, sizes, chunks)?;
        let row_shape: Vec<usize> = spec.axes[1..].iter().map(|&a| sizes.of(a)).collect();
        Ok(Stream {
            set,
            spec,
            width: row_shape.iter().product(),
            row_shape,
        })
    }

    /// Appends `rows` rows of `values` from row `start` on.
    fn append(&self, values: &[f64], start: usize, rows: usize) -> Result<()> {
        layout::append_rows(
            &self.set,
            values,
            start,
            rows,
            &self.row_shape,
            self.spec.name,
        )
    }

    /// Checks that one row of `values` has this dataset's width.
    fn check_row(&self, what: &str, values: &[f64]) -> Result<()> {
        check_len(
            what,
            values.len(),
            self.width,
            &format!(
                "per row ({})",
                self.spec.axes[1..]
                    .iter()
                    .map(|a| a.name())
                    .collect::<Vec<_>>()
                    .join(" x ")
            ),
        )
    }
}

/// Open datasets of a file being written.
struct Datasets {
    time: Stream,
    load_force: Stream,
    load_position: Stream,
    /// In the order of [`PROBE_SETS`].
    probes: [Stream; 5],
    /// `/probes/sleeper_roll` (two rails).
    probe_roll: Option<Stream>,
    snapshot_time: Stream,
    snapshot_rail: Stream,
    snapshot_sleeper: Stream,
    /// `/snapshots/sleeper_roll` (two rails).
    snapshot_roll: Option<Stream>,
}

/// Bounded in-memory buffer of probe rows (row-major), allocated once in `begin`.
#[derive(Default)]
struct RowBuffer {
    rows: usize,
    time: Vec<f64>,
    load_force: Vec<f64>,
    load_position: Vec<f64>,
    /// In the order of [`PROBE_SETS`].
    probes: [Vec<f64>; 5],
    /// Sleeper roll (two rails).
    roll: Vec<f64>,
}

impl RowBuffer {
    /// A buffer of [`CHUNK_ROWS`] rows of the datasets `sets`.
    fn for_sets(sets: &Datasets) -> Self {
        let with = |width: usize| Vec::with_capacity(CHUNK_ROWS * width);
        RowBuffer {
            rows: 0,
            time: with(1),
            load_force: with(sets.load_force.width),
            load_position: with(sets.load_position.width),
            probes: std::array::from_fn(|k| with(sets.probes[k].width)),
            roll: with(sets.probe_roll.as_ref().map_or(0, |s| s.width)),
        }
    }

    fn clear(&mut self) {
        self.rows = 0;
        self.time.clear();
        self.load_force.clear();
        self.load_position.clear();
        self.probes.iter_mut().for_each(Vec::clear);
        self.roll.clear();
    }
}

/// A [`Recorder`] that streams a run into an HDF5 file (layout in [`layout::DATASETS`]).
///
/// Life cycle: [`Hdf5Recorder::create`] opens the temporary file; the simulator calls
/// `begin`, `probe_row`/`snapshot` and `finish`; `finish` renames the file to its final name.
/// Dropping the recorder before `finish` removes the temporary file.
pub struct Hdf5Recorder {
    path: PathBuf,
    temporary: PathBuf,
    force: bool,
    file: Option<File>,
    sets: Option<Datasets>,
    buffer: RowBuffer,
    rows_written: usize,
    snapshots_written: usize,
    finished: bool,
    /// The `/vehicle` group ([`crate::output::hdf5_vehicle`]) in a run with vehicles.
    vehicles: Option<VehicleSets>,
    /// The run's warnings as written by `begin` (the run's own warnings after the run are
    /// added to them in `finish`).
    warnings: Vec<Warning>,
}

impl std::fmt::Debug for Hdf5Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Hdf5Recorder")
            .field("path", &self.path)
            .field("temporary", &self.temporary)
            .field("rows_written", &self.rows_written)
            .field("snapshots_written", &self.snapshots_written)
            .field("finished", &self.finished)
            .finish()
    }
}

impl Hdf5Recorder {
    /// Prepares to write the result file `path`: refuses an existing file unless `force`,
    /// creates the parent folder and opens a temporary file beside `path`.
    pub fn create(path: &Path, force: bool) -> Result<Self> {
        atomic::check_writable(path, force)?;
        atomic::ensure_parent(path)?;
        let temporary = atomic::temporary_path(path);
        let file = File::create_excl(&temporary).map_err(|e| {
            Error::Output(format!(
                "HDF5: cannot create {} (for {}): {e}",
                temporary.display(),
                path.display()
            ))
        })?;
        Ok(Hdf5Recorder {
            path: path.to_path_buf(),
            temporary,
            force,
            file: Some(file),
            sets: None,
            buffer: RowBuffer::default(),
            rows_written: 0,
            snapshots_written: 0,
            finished: false,
            vehicles: None,
            warnings: Vec::new(),
        })
    }

    /// The final name of the result file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file being written (removed or renamed at the end).
    pub fn temporary_path(&self) -> &Path {
        &self.temporary
    }

    /// Number of probe rows received so far (written or buffered).
    pub fn rows(&self) -> usize {
        self.rows_written + self.buffer.rows
    }

    /// True once [`Recorder::finish`] has renamed the file to its final name.
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Number of snapshots written so far.
    pub fn snapshots(&self) -> usize {
        self.snapshots_written
    }

    fn file(&self) -> Result<&File> {
        self.file.as_ref().ok_or_else(|| {
            Error::Output(format!("HDF5: {} is already closed", self.path.display()))
        })
    }

    fn sets(&self, call: &str) -> Result<&Datasets> {
        match &self.sets {
            Some(s) if self.file.is_some() => Ok(s),
            _ => Err(Error::Output(format!(
                "HDF5 recorder: `{call}` called before `begin` or after `finish`"
            ))),
        }
    }

    /// Appends the buffered rows to the datasets and empties the buffer.
    fn flush_rows(&mut self) -> Result<()> {
        let k = self.buffer.rows;
        if k == 0 {
            return Ok(());
        }
        let sets = self.sets("probe_row")?;
        let (start, end) = (self.rows_written, self.rows_written + k);
        let b = &self.buffer;
        sets.time.append(&b.time, start, k)?;
        sets.load_force.append(&b.load_force, start, k)?;
        sets.load_position.append(&b.load_position, start, k)?;
        for (set, values) in sets.probes.iter().zip(&b.probes) {
            set.append(values, start, k)?;
        }
        if let Some(set) = &sets.probe_roll {
            set.append(&b.roll, start, k)?;
        }
        self.rows_written = end;
        self.buffer.clear();
        Ok(())
    }

    /// Flushes, closes and renames the file; on error the temporary file stays for `Drop`.
    fn complete(&mut self, summary: &RunSummary) -> Result<()> {
        self.flush_rows()?;
        if let Some(v) = self.vehicles.as_mut() {
            v.flush()?;
        }
        {
            let file = self.file()?;
            write_scalar_attr(file, "steps", &(summary.steps as u64))?;
            write_scalar_attr(file, "wall_time", &summary.wall_time)?;
            write_scalar_attr(
                file,
                "max_rail_displacement",
                &summary.max_rail_displacement,
            )?;
            if !summary.warnings.is_empty() {
                // The warnings found after the run follow the run's own: both attributes are
                // written again (the file is still the temporary one).
                let mut all = self.warnings.clone();
                all.extend(summary.warnings.iter().cloned());
                for name in ["warnings", "warning_kinds"] {
                    file.delete_attr(name).map_err(h5err(name))?;
                }
                warning_attrs(file, &all)?;
            }
            file.flush().map_err(h5err("flush"))?;
        }
        // Close every object before the file itself so that the file is really closed.
        self.sets = None;
        self.vehicles = None;
        if let Some(file) = self.file.take() {
            file.close().map_err(h5err("close"))?;
        }
        // The final name may have appeared while the run went on.
        atomic::check_writable(&self.path, self.force)?;
        std::fs::rename(&self.temporary, &self.path).map_err(|source| Error::Io {
            context: format!(
                "cannot move {} to {}",
                self.temporary.display(),
                self.path.display()
            ),
            source,
        })?;
        self.finished = true;
        Ok(())
    }
}

impl Drop for Hdf5Recorder {
    fn drop(&mut self) {
        if self.finished {
            return;
        }
        self.sets = None;
        self.vehicles = None;
        if let Some(file) = self.file.take() {
            let _ = file.close();
        }
        let _ = std::fs::remove_file(&self.temporary);
    }
}

fn check_len(what: &str, got: usize, expected: usize, of: &str) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::Output(format!(
            "HDF5 recorder: {what} has {got} values but the layout has {expected} {of}"
        )))
    }
}

/// Writes the root attributes `warnings` (their texts) and `warning_kinds` (their
/// [`Warning::kind`]s, in the same order).
fn warning_attrs(file: &File, warnings: &[Warning]) -> Result<()> {
    string_list_attr(file, "warnings", &warning::texts(warnings))?;
    string_list_attr(file, "warning_kinds", &warning::kinds(warnings))
}

/// Writes the fixed 1-D dataset at `path` of the table.
fn fixed(file: &File, path: &str, rails: usize, values: &[f64]) -> Result<Dataset> {
    layout::write_fixed(file, layout::dataset(path, rails)?, values)
}

/// Writes the attribute `sleeper_x` on `stream` when the table gives it one.
fn sleeper_x_attr(stream: &Stream, sleeper_x: &[f64]) -> Result<()> {
    if layout::carries(&stream.spec.path(), "sleeper_x") {
        stream
            .set
            .new_attr_builder()
            .with_data(sleeper_x)
            .create("sleeper_x")
            .map_err(h5err("sleeper_x"))?;
    }
    Ok(())
}

impl Recorder for Hdf5Recorder {
    fn begin(&mut self, layout: &RecordLayout) -> Result<()> {
        if self.sets.is_some() {
            return Err(Error::Output("HDF5 recorder: `begin` called twice".into()));
        }
        check_len(
            "probe_sleeper_x",
            layout.probe_sleeper_x.len(),
            layout.probe_x.len(),
            "probes",
        )?;
        let rails = layout.rails.max(1);
        if rails > 2 {
            return Err(Error::Output(format!(
                "HDF5 recorder: {rails} rails; a track has 1 or 2"
            )));
        }
        let sizes = AxisSizes {
            loads: layout.load_count,
            probes: layout.probe_x.len(),
            rail_nodes: layout.rail_x.len(),
            sleepers: layout.sleeper_x.len(),
            ..AxisSizes::default()
        };
        // Small runs get small chunks; an unknown row count (0) the full chunk length.
        let chunks = ChunkLengths::of_run(layout.expected_rows, layout.expected_snapshots);
        self.warnings = layout.warnings.clone();
        let file = self.file()?;

        string_attr(file, "program", PROGRAM)?;
        string_attr(file, "program_version", env!("CARGO_PKG_VERSION"))?;
        string_attr(file, "scenario", &layout.scenario_text)?;
        string_attr(file, "sign_convention", SIGN_CONVENTION)?;
        string_attr(
            file,
            "units",
            "SI: s, m, m/s, N; root attributes time_step and wall_time in s, max_rail_displacement in m",
        )?;
        write_scalar_attr(file, "time_step", &layout.time_step)?;
        warning_attrs(file, &layout.warnings)?;
        if !layout.pad.is_empty() {
            string_attr(file, "pad", &layout.pad)?;
        }
        if let Some((magnitude, phase_deg)) = layout.pad_fit_error {
            write_scalar_attr(file, "pad_fit_error_magnitude", &magnitude)?;
            write_scalar_attr(file, "pad_fit_error_phase_deg", &phase_deg)?;
        }
        if let Some(p) = &layout.pad_preload {
            let pads = file.create_group("pads").map_err(h5err("pads"))?;
            write_scalar_attr(&pads, "at_rest", &p.at_rest)?;
            fixed(file, "pads/x", rails, &layout.sleeper_x)?;
            fixed(file, "pads/static_force", rails, &p.static_force)?;
            fixed(file, "pads/tangent_stiffness", rails, &p.tangent_stiffness)?;
            fixed(file, "pads/factor", rails, &p.factor)?;
        }

        let stream = |path: &str| Stream::create(file, path, rails, &sizes, &chunks);
        let two_rails = |path: &str| {
            if rails == 2 {
                stream(path).map(Some)
            } else {
                Ok(None)
            }
        };
        let time = stream("time")?;
        let load_force = stream("load/force")?;
        let load_position = stream("load/position")?;
        fixed(file, "probes/x", rails, &layout.probe_x)?;
        let mut probe_sets = Vec::with_capacity(PROBE_SETS.len());
        for path in PROBE_SETS {
            let set = stream(path)?;
            sleeper_x_attr(&set, &layout.probe_sleeper_x)?;
            probe_sets.push(set);
        }
        let probes: [Stream; 5] = probe_sets
            .try_into()
            .map_err(|_| Error::Output("HDF5 recorder: probe datasets".into()))?;
        let probe_roll = two_rails("probes/sleeper_roll")?;
        if let Some(set) = &probe_roll {
            sleeper_x_attr(set, &layout.probe_sleeper_x)?;
        }

        let snapshot_time = stream("snapshots/time")?;
        fixed(file, "snapshots/x_rail", rails, &layout.rail_x)?;
        let snapshot_rail = stream("snapshots/rail_displacement")?;
        fixed(file, "snapshots/x_sleeper", rails, &layout.sleeper_x)?;
        let snapshot_sleeper = stream("snapshots/sleeper_displacement")?;
        let snapshot_roll = two_rails("snapshots/sleeper_roll")?;

        let sets = Datasets {
            time,
            load_force,
            load_position,
            probes,
            probe_roll,
            snapshot_time,
            snapshot_rail,
            snapshot_sleeper,
            snapshot_roll,
        };
        self.buffer = RowBuffer::for_sets(&sets);
        self.sets = Some(sets);
        Ok(())
    }

    fn probe_row(&mut self, row: &ProbeRow<'_>) -> Result<()> {
        let sets = self.sets("probe_row")?;
        sets.load_force.check_row("load_force", row.load_force)?;
        sets.load_position
            .check_row("load_position", row.load_position)?;
        let quantities = [
            row.rail_displacement,
            row.rail_velocity,
            row.sleeper_displacement,
            row.pad_force,
            row.ballast_force,
        ];
        for (set, values) in sets.probes.iter().zip(quantities) {
            set.check_row(set.spec.name, values)?;
        }
        match &sets.probe_roll {
            Some(set) => set.check_row("sleeper_roll", row.sleeper_roll)?,
            None => check_len(
                "sleeper_roll",
                row.sleeper_roll.len(),
                0,
                "probes (two rails)",
            )?,
        }
        let b = &mut self.buffer;
        b.time.push(row.time);
        b.load_force.extend_from_slice(row.load_force);
        b.load_position.extend_from_slice(row.load_position);
        for (buffer, values) in b.probes.iter_mut().zip(quantities) {
            buffer.extend_from_slice(values);
        }
        b.roll.extend_from_slice(row.sleeper_roll);
        b.rows += 1;
        if b.rows == CHUNK_ROWS {
            self.flush_rows()?;
        }
        Ok(())
    }

    fn snapshot(&mut self, snapshot: &Snapshot<'_>) -> Result<()> {
        let sets = self.sets("snapshot")?;
        sets.snapshot_rail
            .check_row("snapshot rail_displacement", snapshot.rail_displacement)?;
        match &sets.snapshot_roll {
            Some(set) => set.check_row("snapshot sleeper_roll", snapshot.sleeper_roll)?,
            None => check_len(
                "snapshot sleeper_roll",
                snapshot.sleeper_roll.len(),
                0,
                "sleepers (two rails)",
            )?,
        }
        sets.snapshot_sleeper.check_row(
            "snapshot sleeper_displacement",
            snapshot.sleeper_displacement,
        )?;
        let n = self.snapshots_written;
        sets.snapshot_time.append(&[snapshot.time], n, 1)?;
        sets.snapshot_rail
            .append(snapshot.rail_displacement, n, 1)?;
        if let Some(set) = &sets.snapshot_roll {
            set.append(snapshot.sleeper_roll, n, 1)?;
        }
        sets.snapshot_sleeper
            .append(snapshot.sleeper_displacement, n, 1)?;
        self.snapshots_written += 1;
        Ok(())
    }

    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        self.sets("finish")?;
        self.complete(summary)
    }

    fn begin_vehicles(&mut self, layout: &VehicleLayout) -> Result<()> {
        self.sets("begin_vehicles")?;
        if self.vehicles.is_some() {
            return Err(Error::Output(
                "HDF5 recorder: `begin_vehicles` called twice".into(),
            ));
        }
        self.vehicles = Some(VehicleSets::create(self.file()?, layout)?);
        Ok(())
    }

    fn vehicle_row(&mut self, row: &VehicleRow<'_>) -> Result<()> {
        self.vehicles
            .as_mut()
            .ok_or_else(|| {
                Error::Output("HDF5 recorder: `vehicle_row` called before `begin_vehicles`".into())
            })?
            .push(row)
    }

    fn envelopes(&mut self, envelopes: &crate::timedomain::envelope::Envelopes) -> Result<()> {
        self.sets("envelopes")?;
        crate::output::hdf5_envelopes::write_envelopes(self.file()?, envelopes)
    }
}

/// A rows x columns matrix of values stored row by row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub columns: usize,
    /// The values, row-major: element (i, j) at `i * columns + j`.
    pub values: Vec<f64>,
}

impl Table {
    /// Row `i`. Panics if `i >= rows` (like slice indexing).
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.columns..(i + 1) * self.columns]
    }

    /// Copy of column `j` (e.g. the history of one probe). Panics if `j >= columns`.
    pub fn column(&self, j: usize) -> Vec<f64> {
        (0..self.rows)
            .map(|i| self.values[i * self.columns + j])
            .collect()
    }

    /// Element (i, j). Panics if out of range.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.columns + j]
    }

    /// Largest absolute finite value (0 for an empty table).
    pub fn max_abs(&self) -> f64 {
        self.values
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0, |m, v| m.max(v.abs()))
    }
}

/// Load histories of a run (columns: loads).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadHistory {
    /// Force of each load [N], positive downward (rows x loads).
    pub force: Table,
    /// Position of each load [m] (rows x loads).
    pub position: Table,
}

/// Probe histories of a run (columns: probes).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProbeHistory {
    /// Probe positions [m].
    pub x: Vec<f64>,
    /// Position [m] of the sleeper nearest each probe.
    pub sleeper_x: Vec<f64>,
    /// Rail displacement [m], positive downward (rows x probes).
    pub rail_displacement: Table,
    /// Rail velocity [m/s], positive downward.
    pub rail_velocity: Table,
    /// Displacement of the nearest sleeper [m], positive downward.
    pub sleeper_displacement: Table,
    /// Pad force of the nearest sleeper [N], positive in compression.
    pub pad_force: Table,
    /// Ballast force under the nearest sleeper [N], positive in compression.
    pub ballast_force: Table,
    /// Number of rails of the run. On two rails `rail_displacement`, `rail_velocity` and
    /// `pad_force` hold the **left** rail, [`ProbeHistory::right`] the right one,
    /// `sleeper_displacement` the bounce and `ballast_force` the whole sleeper's.
    pub rails: usize,
    /// The right rail's histories (two rails).
    pub right: Option<RailHistory>,
    /// Roll of the nearest sleeper [rad] (two rails; empty on one rail).
    pub sleeper_roll: Table,
}

/// The per-rail probe histories of one rail of a two-rail run (rows x probes).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RailHistory {
    /// Rail displacement [m], positive downward.
    pub rail_displacement: Table,
    /// Rail velocity [m/s], positive downward.
    pub rail_velocity: Table,
    /// Pad force [N], positive in compression.
    pub pad_force: Table,
}

impl ProbeHistory {
    /// The displacement history of rail `rail` (0: the only or the left rail, 1: the right
    /// rail) at probe `probe` [m].
    pub fn rail_displacement_on(&self, rail: usize, probe: usize) -> Option<Vec<f64>> {
        match rail {
            0 => Some(self.rail_displacement.column(probe)),
            1 => self
                .right
                .as_ref()
                .map(|r| r.rail_displacement.column(probe)),
            _ => None,
        }
    }
}

/// Snapshots of the whole track (rows: snapshots).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SnapshotSet {
    /// Snapshot times [s].
    pub time: Vec<f64>,
    /// Rail node positions [m].
    pub x_rail: Vec<f64>,
    /// Rail displacement [m], positive downward (snapshots x rail nodes).
    pub rail_displacement: Table,
    /// Sleeper positions [m].
    pub x_sleeper: Vec<f64>,
    /// Sleeper displacement (two rails: bounce) [m], positive downward (snapshots x sleepers).
    pub sleeper_displacement: Table,
    /// On two rails `rail_displacement` is the left rail and this the right one.
    pub right_rail_displacement: Option<Table>,
    /// Sleeper roll [rad] (two rails; empty on one rail).
    pub sleeper_roll: Table,
}

/// Everything a result file holds, read back by [`read_run`] (or [`read_probes`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunData {
    /// Root attribute `program_version` of the writer.
    pub program_version: String,
    /// The scenario file's text.
    pub scenario: String,
    /// Integration time step [s].
    pub time_step: f64,
    /// The run's warnings (root attribute `warnings`; empty in files written before it
    /// existed).
    pub warnings: Vec<String>,
    /// How the pad was integrated (root attribute `pad`; empty when the file has none).
    pub pad: String,
    /// A fitted pad law's fit error, `|k*|` [-] and phase [deg] (root attributes
    /// `pad_fit_error_magnitude`, `pad_fit_error_phase_deg`); `None` when not fitted.
    pub pad_fit_error: Option<(f64, f64)>,
    /// The pads' linearisation about their static state (group `/pads`); `None` when the file
    /// has none.
    pub pad_preload: Option<crate::timedomain::PadPreloadRecord>,
    /// Number of time steps taken (root attribute `steps`).
    pub steps: usize,
    /// Wall-clock time of the stepping [s].
    pub wall_time: f64,
    /// Largest absolute rail displacement of the run [m].
    pub max_rail_displacement: f64,
    /// Time of each recorded row [s].
    pub time: Vec<f64>,
    /// Load histories.
    pub load: LoadHistory,
    /// Probe histories.
    pub probes: ProbeHistory,
    /// Snapshots (empty when read by [`read_probes`]).
    pub snapshots: SnapshotSet,
}

struct Reader<'a> {
    file: File,
    path: &'a Path,
}

impl Reader<'_> {
    fn err(&self, what: &str, e: impl std::fmt::Display) -> Error {
        Error::Output(format!("HDF5: {}: {what}: {e}", self.path.display()))
    }

    /// The entry of the table at `path` for a file of `rails` rails.
    fn spec(&self, path: &str, rails: usize) -> Result<&'static layout::DatasetSpec> {
        layout::dataset(path, rails).map_err(|e| self.err(path, e))
    }

    /// The values of the dataset at `path`, of the shape the table gives it for `sizes`.
    fn values(&self, path: &str, rails: usize, sizes: &AxisSizes) -> Result<Vec<f64>> {
        layout::read_values(&self.file, self.spec(path, rails)?, sizes)
    }

    /// The length of the dataset at `path`'s first axis (an axis size of the file).
    fn length(&self, path: &str) -> Result<usize> {
        layout::leading_length(&self.file, path)
    }

    /// A 2-D dataset (its table entry's axes sized by `sizes`) as a [`Table`].
    fn table(&self, path: &str, rails: usize, sizes: &AxisSizes) -> Result<Table> {
        let spec = self.spec(path, rails)?;
        let shape = sizes.shape(spec);
        let [rows, columns] = shape[..] else {
            return Err(self.err(path, "the table gives it no 2-D shape"));
        };
        Ok(Table {
            rows,
            columns,
            values: layout::read_values(&self.file, spec, sizes)?,
        })
    }

    /// A per-rail dataset: `rows x columns` on one rail, `rows x columns x 2` on two rails
    /// (as the table says), split into the left (or only) and the right rail.
    fn rail_tables(
        &self,
        path: &str,
        rails: usize,
        sizes: &AxisSizes,
    ) -> Result<(Table, Option<Table>)> {
        if rails == 1 {
            return Ok((self.table(path, rails, sizes)?, None));
        }
        let spec = self.spec(path, rails)?;
        let shape = sizes.shape(spec);
        let [rows, columns, 2] = shape[..] else {
            return Err(self.err(path, "the table gives it no rows x columns x rails shape"));
        };
        let values = layout::read_values::<f64>(&self.file, spec, sizes)?;
        let side = |r: usize| Table {
            rows,
            columns,
            values: values.iter().skip(r).step_by(2).copied().collect(),
        };
        Ok((side(0), Some(side(1))))
    }

    fn string_attr(&self, name: &str) -> Result<String> {
        let a = self.file.attr(name).map_err(|e| self.err(name, e))?;
        let v: VarLenUnicode = a.read_scalar().map_err(|e| self.err(name, e))?;
        Ok(v.as_str().to_string())
    }

    /// True when the file has a root attribute `name`.
    fn has_attr(&self, name: &str) -> Result<bool> {
        Ok(self
            .file
            .attr_names()
            .map_err(|e| self.err(name, e))?
            .iter()
            .any(|n| n == name))
    }

    /// A 1-D string attribute; empty when the file has none of that name.
    fn string_list_attr(&self, name: &str) -> Result<Vec<String>> {
        if !self.has_attr(name)? {
            return Ok(Vec::new());
        }
        let a = self.file.attr(name).map_err(|e| self.err(name, e))?;
        if a.size() == 0 {
            return Ok(Vec::new());
        }
        let v: Vec<VarLenUnicode> = a.read_raw().map_err(|e| self.err(name, e))?;
        Ok(v.iter().map(|s| s.as_str().to_string()).collect())
    }

    fn f64_attr(&self, name: &str) -> Result<f64> {
        let a = self.file.attr(name).map_err(|e| self.err(name, e))?;
        a.read_scalar().map_err(|e| self.err(name, e))
    }

    fn u64_attr(&self, name: &str) -> Result<u64> {
        let a = self.file.attr(name).map_err(|e| self.err(name, e))?;
        a.read_scalar().map_err(|e| self.err(name, e))
    }

    fn sleeper_x(&self, probes: usize) -> Result<Vec<f64>> {
        let name = "probes/sleeper_displacement";
        let a = self
            .file
            .dataset(name)
            .and_then(|set| set.attr("sleeper_x"))
            .map_err(|e| self.err("probes/sleeper_displacement@sleeper_x", e))?;
        let v = if probes == 0 {
            Vec::new()
        } else {
            a.read_raw::<f64>().map_err(|e| self.err("sleeper_x", e))?
        };
        if v.len() != probes {
            return Err(self.err(
                "sleeper_x",
                format!("{} values for {probes} probes", v.len()),
            ));
        }
        Ok(v)
    }
}

fn read(path: &Path, with_snapshots: bool) -> Result<RunData> {
    std::fs::metadata(path).map_err(|source| Error::Io {
        context: format!("cannot read result file {}", path.display()),
        source,
    })?;
    let file = File::open(path)
        .map_err(|e| Error::Output(format!("HDF5: cannot open {}: {e}", path.display())))?;
    let r = Reader { file, path };
    // The axis sizes of the file, from the datasets that span each axis alone.
    let rows = r.length("time")?;
    let probe_count = r.length("probes/x")?;
    let loads = r
        .file
        .dataset("load/force")
        .map_err(|e| r.err("load/force", e))?
        .shape()
        .get(1)
        .copied()
        .unwrap_or(0);
    let rails = match r.file.dataset("probes/rail_displacement") {
        Ok(set) if set.ndim() == 3 => 2,
        Ok(_) => 1,
        Err(e) => return Err(r.err("probes/rail_displacement", e)),
    };
    let sizes = AxisSizes {
        rows,
        loads,
        probes: probe_count,
        snapshots: r.length("snapshots/time")?,
        rail_nodes: r.length("snapshots/x_rail")?,
        sleepers: r.length("snapshots/x_sleeper")?,
        ..AxisSizes::default()
    };
    let time = r.values("time", rails, &sizes)?;
    let x = r.values("probes/x", rails, &sizes)?;
    let load = LoadHistory {
        force: r.table("load/force", rails, &sizes)?,
        position: r.table("load/position", rails, &sizes)?,
    };
    let probe_table = |path: &str| r.table(path, rails, &sizes);
    let rail_table = |path: &str| r.rail_tables(path, rails, &sizes);
    let (rail_displacement, right_displacement) = rail_table("probes/rail_displacement")?;
    let (rail_velocity, right_velocity) = rail_table("probes/rail_velocity")?;
    let (pad_force, right_pad) = rail_table("probes/pad_force")?;
    let right = match (right_displacement, right_velocity, right_pad) {
        (Some(rail_displacement), Some(rail_velocity), Some(pad_force)) => Some(RailHistory {
            rail_displacement,
            rail_velocity,
            pad_force,
        }),
        _ => None,
    };
    let probes = ProbeHistory {
        sleeper_x: r.sleeper_x(probe_count)?,
        x,
        rail_displacement,
        rail_velocity,
        sleeper_displacement: probe_table("probes/sleeper_displacement")?,
        pad_force,
        ballast_force: probe_table("probes/ballast_force")?,
        rails,
        right,
        sleeper_roll: if rails == 2 {
            probe_table("probes/sleeper_roll")?
        } else {
            Table::default()
        },
    };
    let snapshots = if with_snapshots {
        let (rail_displacement, right_rail_displacement) =
            r.rail_tables("snapshots/rail_displacement", rails, &sizes)?;
        SnapshotSet {
            rail_displacement,
            right_rail_displacement,
            sleeper_roll: if rails == 2 {
                r.table("snapshots/sleeper_roll", rails, &sizes)?
            } else {
                Table::default()
            },
            sleeper_displacement: r.table("snapshots/sleeper_displacement", rails, &sizes)?,
            time: r.values("snapshots/time", rails, &sizes)?,
            x_rail: r.values("snapshots/x_rail", rails, &sizes)?,
            x_sleeper: r.values("snapshots/x_sleeper", rails, &sizes)?,
        }
    } else {
        SnapshotSet::default()
    };
    let steps = r.u64_attr("steps")?;
    Ok(RunData {
        program_version: r.string_attr("program_version")?,
        scenario: r.string_attr("scenario")?,
        time_step: r.f64_attr("time_step")?,
        warnings: r.string_list_attr("warnings")?,
        pad: if r.has_attr("pad")? {
            r.string_attr("pad")?
        } else {
            String::new()
        },
        pad_fit_error: if r.has_attr("pad_fit_error_magnitude")? {
            Some((
                r.f64_attr("pad_fit_error_magnitude")?,
                r.f64_attr("pad_fit_error_phase_deg")?,
            ))
        } else {
            None
        },
        pad_preload: if r.file.link_exists("pads") {
            Some(crate::timedomain::PadPreloadRecord {
                at_rest: r
                    .file
                    .group("pads")
                    .and_then(|g| g.attr("at_rest"))
                    .and_then(|a| a.read_scalar::<f64>())
                    .map_err(|e| r.err("pads/at_rest", e))?,
                static_force: r.values("pads/static_force", rails, &sizes)?,
                tangent_stiffness: r.values("pads/tangent_stiffness", rails, &sizes)?,
                factor: r.values("pads/factor", rails, &sizes)?,
            })
        } else {
            None
        },
        steps: usize::try_from(steps).map_err(|e| r.err("steps", e))?,
        wall_time: r.f64_attr("wall_time")?,
        max_rail_displacement: r.f64_attr("max_rail_displacement")?,
        time,
        load,
        probes,
        snapshots,
    })
}

/// Reads a whole result file written by [`Hdf5Recorder`]: attributes, histories and
/// snapshots. Shapes are checked against each other.
pub fn read_run(path: &Path) -> Result<RunData> {
    read(path, true)
}

/// Reads a result file without its snapshots (which can be large):
/// [`RunData::snapshots`] is left empty.
pub fn read_probes(path: &Path) -> Result<RunData> {
    read(path, false)
}

/// The `scenario` root attribute of a result file (the text of the scenario that was run),
/// without reading its datasets.
pub fn read_scenario_text(path: &Path) -> Result<String> {
    let file = File::open(path)
        .map_err(|e| Error::Output(format!("HDF5: cannot open {}: {e}", path.display())))?;
    Reader { file, path }.string_attr("scenario")
}
