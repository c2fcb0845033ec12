//! Shared helpers of the time-domain tests: an in-memory recorder and scenario text builders.
#![allow(dead_code)]

use std::path::Path;
use std::sync::atomic::AtomicBool;

use trackdyn::scenario::Scenario;
use trackdyn::timedomain::{ProbeRow, RecordLayout, Recorder, RunSummary, Snapshot};
use trackdyn::Result;

/// The track tables of `scenarios/paper_table1_timoshenko.toml`.
pub fn track_tables() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_table1_timoshenko.toml"),
    )
    .unwrap()
}

/// The same with the Euler-Bernoulli rail of `scenarios/paper_table1.toml`.
pub fn euler_track_tables() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_table1.toml"),
    )
    .unwrap()
}

/// Parses the Table 1 Timoshenko track followed by `run_tables`.
pub fn parse(run_tables: &str) -> Result<Scenario> {
    let text = format!("{}\n{}", track_tables(), run_tables);
    Scenario::from_str(&text, Path::new("test.toml"))
}

/// Parses a scenario file of `scenarios/`.
pub fn scenario_file(name: &str) -> Scenario {
    Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

/// Everything a run hands over, kept in memory.
#[derive(Debug, Default)]
pub struct MemoryRecorder {
    pub layout: Option<RecordLayout>,
    pub time: Vec<f64>,
    pub load_force: Vec<Vec<f64>>,
    pub load_position: Vec<Vec<f64>>,
    pub rail_displacement: Vec<Vec<f64>>,
    pub rail_velocity: Vec<Vec<f64>>,
    pub sleeper_displacement: Vec<Vec<f64>>,
    pub pad_force: Vec<Vec<f64>>,
    pub ballast_force: Vec<Vec<f64>>,
    pub snapshot_time: Vec<f64>,
    pub snapshot_rail: Vec<Vec<f64>>,
    pub snapshot_sleeper: Vec<Vec<f64>>,
    pub summary: Option<RunSummary>,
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
        self.pad_force.push(row.pad_force.to_vec());
        self.ballast_force.push(row.ballast_force.to_vec());
        Ok(())
    }
    fn snapshot(&mut self, snapshot: &Snapshot<'_>) -> Result<()> {
        self.snapshot_time.push(snapshot.time);
        self.snapshot_rail.push(snapshot.rail_displacement.to_vec());
        self.snapshot_sleeper
            .push(snapshot.sleeper_displacement.to_vec());
        Ok(())
    }
    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        self.summary = Some(summary.clone());
        Ok(())
    }
}

impl MemoryRecorder {
    /// History of probe `probe`'s rail displacement [m].
    pub fn rail_history(&self, probe: usize) -> Vec<f64> {
        self.rail_displacement.iter().map(|r| r[probe]).collect()
    }
}

/// Runs a scenario's simulation into memory.
pub fn run(scenario: &Scenario) -> MemoryRecorder {
    let spec = scenario.run.as_ref().expect("a run scenario");
    let mut simulation = trackdyn::timedomain::Simulation::new(&scenario.track, spec).unwrap();
    let mut recorder = MemoryRecorder::default();
    simulation
        .run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
    recorder
}
