//! Time-domain finite-element simulation of a long but finite track (Newmark-beta).
//!
//! This file fixes the interface between the simulator (which produces results step by step)
//! and the writers (HDF5, plots) that consume them: the simulator calls a [`Recorder`]; it never
//! touches files itself. Memory does not grow with the number of steps: each call hands over
//! one row, which the recorder streams to disk.

use crate::error::Result;
use crate::warning::Warning;

pub mod envelope;
pub mod interaction;
pub mod interaction_spec;
pub mod memory;
pub mod pad_preload;
pub mod scenario;
pub mod simulation;
pub mod state;
pub mod static_state;
pub mod time_step;
pub mod two_rail_branches;
pub mod vehicle_record;
pub mod wheel_summary;

pub use scenario::RunSpec;
pub use simulation::Simulation;
pub use state::RunState;
pub use vehicle_record::{VehicleLayout, VehicleRow};
pub use wheel_summary::WheelSummary;

/// What the user asked to record (`[output]` table of a run scenario).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSettings {
    /// Result file (HDF5) [path].
    pub file: std::path::PathBuf,
    /// Probe positions along the rail [m] (x = 0 at the middle sleeper).
    pub probes: Vec<f64>,
    /// Record every n-th time step (>= 1).
    pub every: usize,
    /// Snapshot times [s], ascending; each is taken at the first step at or after it.
    pub snapshot_times: Vec<f64>,
}

/// Static description of what will be recorded, given to [`Recorder::begin`].
#[derive(Debug, Clone, PartialEq)]
pub struct RecordLayout {
    /// Probe positions [m].
    pub probe_x: Vec<f64>,
    /// Position [m] of the sleeper nearest each probe.
    pub probe_sleeper_x: Vec<f64>,
    /// Rail node positions [m] (snapshot abscissae).
    pub rail_x: Vec<f64>,
    /// Sleeper positions [m].
    pub sleeper_x: Vec<f64>,
    /// Number of rails: 1, or 2 (then the rail quantities of [`ProbeRow`] and [`Snapshot`]
    /// hold two values per probe or node, left then right, and the sleeper roll is recorded).
    pub rails: usize,
    /// Number of loads.
    pub load_count: usize,
    /// Number of probe rows that will be written (steps / every, plus the initial row).
    pub expected_rows: usize,
    /// Number of snapshots that will be written.
    pub expected_snapshots: usize,
    /// Time step [s].
    pub time_step: f64,
    /// The scenario file's text (provenance attribute).
    pub scenario_text: String,
    /// The run's warnings ([`RunSpec::warnings`]): what is legal but unwise and what it costs.
    pub warnings: Vec<Warning>,
    /// How the pad is integrated (root attribute `pad`; empty: not said).
    pub pad: String,
    /// Fit error of a fitted pad law's Prony series over the run's band: largest relative
    /// `|k*|` error [-] and phase error [deg] (root attributes `pad_fit_error_magnitude`,
    /// `pad_fit_error_phase_deg`); `None` for a pad that is its own Prony series.
    pub pad_fit_error: Option<(f64, f64)>,
    /// The pads linearised about their static state under the loads at t = 0
    /// ([`pad_preload`]; group `/pads` of the result file); `None` when every pad runs as
    /// assembled (no static curve, a start from rest, nothing loading the track at t = 0).
    pub pad_preload: Option<PadPreloadRecord>,
}

/// What a run records of its pads' linearisation about their static state
/// ([`pad_preload::PadPreload`]), one entry per pad (sleeper), left to right.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PadPreloadRecord {
    /// Static force of every pad at rest [N] (`pad.preload.value`).
    pub at_rest: f64,
    /// Static force of each pad under the loads at t = 0 [N], compression positive, rest
    /// included (`/pads/static_force`).
    pub static_force: Vec<f64>,
    /// Tangent stiffness of the static curve at that force, `k_t(F)` [N/m]
    /// (`/pads/tangent_stiffness`).
    pub tangent_stiffness: Vec<f64>,
    /// Factor `k_t(F) / k_t(F_rest)` [-] on each pad's dynamic law (`/pads/factor`).
    pub factor: Vec<f64>,
}

/// One recorded row at one instant. Slices are indexed like [`RecordLayout`].
#[derive(Debug, Clone, Copy)]
pub struct ProbeRow<'a> {
    /// Time [s].
    pub time: f64,
    /// Force of each load [N], positive downward.
    pub load_force: &'a [f64],
    /// Position of each load [m].
    pub load_position: &'a [f64],
    /// Rail displacement at each probe [m], positive downward; on two rails two values per
    /// probe, left then right (`probes x rails`, row-major).
    pub rail_displacement: &'a [f64],
    /// Rail velocity at each probe [m/s] (`probes x rails`).
    pub rail_velocity: &'a [f64],
    /// Displacement (on two rails: bounce) of the sleeper nearest each probe [m].
    pub sleeper_displacement: &'a [f64],
    /// Roll of that sleeper [rad], positive when the left seat moves down; empty on one rail
    /// (zeros on two rails with `sleeper.roll = false`).
    pub sleeper_roll: &'a [f64],
    /// Force in the pad of that sleeper [N], positive in compression (`probes x rails`).
    pub pad_force: &'a [f64],
    /// Force in the ballast under that sleeper [N], positive in compression (one rail: the
    /// rail's half of the ballast; two rails: the whole sleeper's vertical ballast force).
    pub ballast_force: &'a [f64],
}

/// A snapshot of the whole track at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// Time [s].
    pub time: f64,
    /// Rail displacement at every rail node [m] (`nodes x rails`, row-major: on two rails
    /// left then right per node).
    pub rail_displacement: &'a [f64],
    /// Displacement (bounce) of every sleeper [m].
    pub sleeper_displacement: &'a [f64],
    /// Roll of every sleeper [rad]; empty on one rail.
    pub sleeper_roll: &'a [f64],
}

/// Consumer of simulation results (HDF5 writer, in-memory collector in tests, ...).
pub trait Recorder {
    /// Called once before the first row.
    fn begin(&mut self, layout: &RecordLayout) -> Result<()>;
    /// Called for the initial state and then every `every`-th step.
    fn probe_row(&mut self, row: &ProbeRow<'_>) -> Result<()>;
    /// Called at each snapshot time.
    fn snapshot(&mut self, snapshot: &Snapshot<'_>) -> Result<()>;
    /// Called once after [`Recorder::begin`] in a run with vehicles (or unilateral supports).
    /// The default ignores it.
    fn begin_vehicles(&mut self, _layout: &VehicleLayout) -> Result<()> {
        Ok(())
    }
    /// Called with every probe row (just after it) in a run with vehicles. The default ignores
    /// it.
    fn vehicle_row(&mut self, _row: &VehicleRow<'_>) -> Result<()> {
        Ok(())
    }
    /// Called once after the last step, with the run's summary.
    fn finish(&mut self, summary: &RunSummary) -> Result<()>;
    /// Called every `N` steps of a run asked to keep checkpoints
    /// ([`Simulation::run_resumable`]), after the rows and snapshots of that step, with the
    /// whole state of the run: a checkpointing recorder
    /// ([`crate::output::checkpoint::CheckpointRecorder`]) saves it. The default ignores it.
    fn checkpoint(&mut self, _state: &RunState) -> Result<()> {
        Ok(())
    }
    /// Receives the per-sleeper envelopes of the whole run, once, just before
    /// [`Recorder::finish`]. The default ignores them.
    fn envelopes(&mut self, envelopes: &envelope::Envelopes) -> Result<()> {
        let _ = envelopes;
        Ok(())
    }
}

/// What a finished run reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunSummary {
    /// Number of time steps taken.
    pub steps: usize,
    /// Wall-clock time of the stepping [s].
    pub wall_time: f64,
    /// Largest absolute rail displacement seen at any probe row or snapshot [m].
    pub max_rail_displacement: f64,
    /// Each wheel's contact force extremes and loss of contact over t = 0 and every step, in
    /// the order of the `/vehicle` datasets (empty without vehicles).
    pub wheels: Vec<WheelSummary>,
    /// What the results say is absurd ([`Warning::AbsurdResult`]), found after the run and
    /// added to the run's warnings in the result file; empty: nothing absurd.
    pub warnings: Vec<Warning>,
}

/// A [`Recorder`] that keeps everything in memory, row by row: for short runs (validation,
/// tests, library users who post-process directly). Long runs should stream to a file instead
/// (`output::hdf5::Hdf5Recorder`): this one grows with the number of rows.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct MemoryRecorder {
    /// The layout given to [`Recorder::begin`].
    pub layout: Option<RecordLayout>,
    /// Time of each row [s].
    pub time: Vec<f64>,
    /// Force of each load, per row [N].
    pub load_force: Vec<Vec<f64>>,
    /// Position of each load, per row [m].
    pub load_position: Vec<Vec<f64>>,
    /// Rail displacement at each probe, per row [m].
    pub rail_displacement: Vec<Vec<f64>>,
    /// Rail velocity at each probe, per row [m/s].
    pub rail_velocity: Vec<Vec<f64>>,
    /// Displacement of the sleeper nearest each probe, per row [m].
    pub sleeper_displacement: Vec<Vec<f64>>,
    /// Roll of that sleeper, per row [rad] (empty rows on one rail).
    pub sleeper_roll: Vec<Vec<f64>>,
    /// Pad force of that sleeper, per row [N].
    pub pad_force: Vec<Vec<f64>>,
    /// Ballast force under that sleeper, per row [N].
    pub ballast_force: Vec<Vec<f64>>,
    /// Time of each snapshot [s].
    pub snapshot_time: Vec<f64>,
    /// Rail displacement at every node, per snapshot [m].
    pub snapshot_rail: Vec<Vec<f64>>,
    /// Displacement of every sleeper, per snapshot [m].
    pub snapshot_sleeper: Vec<Vec<f64>>,
    /// Roll of every sleeper, per snapshot [rad] (empty on one rail).
    pub snapshot_roll: Vec<Vec<f64>>,
    /// The summary given to [`Recorder::finish`].
    pub summary: Option<RunSummary>,
    /// The vehicles' layout, in a run with vehicles.
    pub vehicle_layout: Option<VehicleLayout>,
    /// Position of each wheel, per row [m].
    pub wheel_position: Vec<Vec<f64>>,
    /// Contact force of each wheel, per row [N].
    pub contact_force: Vec<Vec<f64>>,
    /// Displacement of each wheel, per row [m].
    pub wheel_displacement: Vec<Vec<f64>>,
    /// Rail displacement under each wheel, per row [m].
    pub wheel_rail_displacement: Vec<Vec<f64>>,
    /// Irregularity under each wheel, per row [m].
    pub wheel_irregularity: Vec<Vec<f64>>,
    /// Every vehicle's DOFs, per row [m, rad].
    pub vehicle_displacement: Vec<Vec<f64>>,
    /// Force of each unilateral support, per row [N].
    pub support_force: Vec<Vec<f64>>,
    /// Compression of each unilateral support, per row [m] (negative: gap open).
    pub support_compression: Vec<Vec<f64>>,
    /// 1 where each unilateral support is closed, per row.
    pub support_in_contact: Vec<Vec<u8>>,
    /// The per-sleeper envelopes given to [`Recorder::envelopes`].
    pub envelopes: Option<envelope::Envelopes>,
}

impl Recorder for MemoryRecorder {
    fn begin(&mut self, layout: &RecordLayout) -> Result<()> {
        self.layout = Some(layout.clone());
        Ok(())
    }
    fn probe_row(&mut self, row: &ProbeRow<'_>) -> Result<()> {
        self.time.push(row.time);
        self.load_force.push(row.load_force.to_vec());
        self.load_position.push(row.load_position.to_vec());
        self.rail_displacement.push(row.rail_displacement.to_vec());
        self.rail_velocity.push(row.rail_velocity.to_vec());
        self.sleeper_displacement
            .push(row.sleeper_displacement.to_vec());
        self.sleeper_roll.push(row.sleeper_roll.to_vec());
        self.pad_force.push(row.pad_force.to_vec());
        self.ballast_force.push(row.ballast_force.to_vec());
        Ok(())
    }
    fn snapshot(&mut self, snapshot: &Snapshot<'_>) -> Result<()> {
        self.snapshot_time.push(snapshot.time);
        self.snapshot_rail.push(snapshot.rail_displacement.to_vec());
        self.snapshot_sleeper
            .push(snapshot.sleeper_displacement.to_vec());
        self.snapshot_roll.push(snapshot.sleeper_roll.to_vec());
        Ok(())
    }
    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        self.summary = Some(summary.clone());
        Ok(())
    }
    fn begin_vehicles(&mut self, layout: &VehicleLayout) -> Result<()> {
        self.vehicle_layout = Some(layout.clone());
        Ok(())
    }
    fn vehicle_row(&mut self, row: &VehicleRow<'_>) -> Result<()> {
        self.wheel_position.push(row.position.to_vec());
        self.contact_force.push(row.contact_force.to_vec());
        self.wheel_displacement
            .push(row.wheel_displacement.to_vec());
        self.wheel_rail_displacement
            .push(row.rail_displacement.to_vec());
        self.wheel_irregularity.push(row.irregularity.to_vec());
        self.vehicle_displacement
            .push(row.vehicle_displacement.to_vec());
        self.support_force.push(row.support_force.to_vec());
        self.support_compression
            .push(row.support_compression.to_vec());
        self.support_in_contact
            .push(row.support_in_contact.to_vec());
        Ok(())
    }
    fn envelopes(&mut self, envelopes: &envelope::Envelopes) -> Result<()> {
        self.envelopes = Some(envelopes.clone());
        Ok(())
    }
}

impl MemoryRecorder {
    /// Number of rails of the recorded run (1 before `begin`).
    pub fn rails(&self) -> usize {
        self.layout.as_ref().map_or(1, |l| l.rails.max(1))
    }

    /// History of probe `probe`'s rail displacement [m] (on two rails: the left rail).
    pub fn rail_history(&self, probe: usize) -> Vec<f64> {
        self.rail_history_on(probe, 0)
    }

    /// History of probe `probe`'s displacement of rail `rail` [m] (0: the only or the left
    /// rail, 1: the right rail).
    pub fn rail_history_on(&self, probe: usize, rail: usize) -> Vec<f64> {
        let rails = self.rails();
        self.rail_displacement
            .iter()
            .map(|r| r[probe * rails + rail])
            .collect()
    }

    /// History of the roll of the sleeper nearest probe `probe` [rad] (two rails).
    pub fn roll_history(&self, probe: usize) -> Vec<f64> {
        self.sleeper_roll.iter().map(|r| r[probe]).collect()
    }

    /// History of the displacement of the sleeper nearest probe `probe` [m].
    pub fn sleeper_history(&self, probe: usize) -> Vec<f64> {
        self.sleeper_displacement.iter().map(|r| r[probe]).collect()
    }

    /// History of the summed force of all loads [N].
    pub fn total_force_history(&self) -> Vec<f64> {
        self.load_force.iter().map(|r| r.iter().sum()).collect()
    }

    /// History of wheel `wheel`'s contact force [N].
    pub fn contact_force_history(&self, wheel: usize) -> Vec<f64> {
        self.contact_force.iter().map(|r| r[wheel]).collect()
    }

    /// History of wheel `wheel`'s position [m].
    pub fn wheel_position_history(&self, wheel: usize) -> Vec<f64> {
        self.wheel_position.iter().map(|r| r[wheel]).collect()
    }

    /// History of the position of load `load` [m].
    pub fn load_position_history(&self, load: usize) -> Vec<f64> {
        self.load_position.iter().map(|r| r[load]).collect()
    }
}
