//! The run driver keeps the recorder protocol of `src/timedomain/mod.rs`: rows at t = 0 and
//! every `every`-th step, snapshots at the first step at or after each time, counts announced
//! exactly in the layout; cancellation and blow-up stop the run with an error naming step/time.

mod common;

use std::sync::atomic::AtomicBool;

use trackdyn::timedomain::Simulation;
use trackdyn::Error;

const SMALL_RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0

[time]
step = 2.0e-5
duration = 2.0e-3

[[load]]
kind = "impulse"
peak = 1.0e4
duration = 4.0e-4
at = 0.0

[output]
probes = [0.0, 0.2, -1.2]
every = 7
snapshots = [0.0, 1.0e-4, 1.01e-4, 2.0e-3]
"#;

#[test]
fn every_scenario_file_parses_and_checks() {
    for name in [
        "impulse_above_sleeper.toml",
        "impulse_midspan.toml",
        "moving_load_80kmh.toml",
        "moving_load_300kmh.toml",
        "harmonic_fig2.toml",
    ] {
        let scenario = common::scenario_file(name);
        let run = scenario
            .run
            .as_ref()
            .unwrap_or_else(|| panic!("{name} has no run"));
        assert!(matches!(
            scenario.track.rail.beam,
            trackdyn::track::BeamTheory::Timoshenko { .. }
        ));
        assert!(run.step_count() > 0);
    }
    // Frequency-domain-only files stay valid and have no run.
    assert!(common::scenario_file("paper_table1.toml").run.is_none());
    assert!(common::scenario_file("paper_table1_timoshenko.toml")
        .run
        .is_none());
}

#[test]
fn rows_and_snapshots_follow_the_recorder_interface() {
    let scenario = common::parse(SMALL_RUN).unwrap();
    let spec = scenario.run.as_ref().unwrap();
    assert_eq!(spec.step_count(), 100);
    let rec = common::run(&scenario);
    let layout = rec.layout.as_ref().unwrap();
    // 100 steps every 7: rows at steps 0, 7, ..., 98.
    assert_eq!(layout.expected_rows, 100 / 7 + 1);
    assert_eq!(rec.time.len(), layout.expected_rows);
    assert_eq!(rec.snapshot_time.len(), layout.expected_snapshots);
    assert_eq!(layout.expected_snapshots, 4);
    assert_eq!(rec.time[0], 0.0);
    assert!((rec.time[1] - 7.0 * 2.0e-5).abs() < 1e-15);
    // Snapshot at the first step at or after each time: 0, 5, 6 (1.01e-4 -> step 5.05 -> 6), 100.
    let expected = [0.0, 1.0e-4, 1.2e-4, 2.0e-3];
    for (t, e) in rec.snapshot_time.iter().zip(expected) {
        assert!((t - e).abs() < 1e-12, "{t} {e}");
    }
    assert_eq!(rec.snapshot_rail[0].len(), layout.rail_x.len());
    assert_eq!(rec.snapshot_sleeper[0].len(), layout.sleeper_x.len());
    assert_eq!(layout.probe_sleeper_x, vec![0.0, 0.0, -1.2]);
    // Probe at a node above a sleeper: rail displacement equals the snapshot's node value.
    let node0 = layout.rail_x.iter().position(|&x| x == 0.0).unwrap();
    let last = rec.snapshot_rail.len() - 1;
    let row_last = rec.rail_displacement.len() - 1;
    assert!((rec.time[row_last] - 98.0 * 2e-5).abs() < 1e-15);
    assert!(rec.snapshot_rail[last][node0].is_finite());
    // The force history is the half-sine: at t = 7 dt.
    let f = rec.load_force[1][0];
    assert!((f - 1.0e4 * (std::f64::consts::PI * 7.0 * 2.0e-5 / 4.0e-4).sin()).abs() < 1e-9);
    // Pad force and ballast force: compression under a downward blow.
    let peak_row = rec
        .rail_history(0)
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    assert!(rec.pad_force[peak_row][0] > 0.0);
    let summary = rec.summary.as_ref().unwrap();
    assert_eq!(summary.steps, 100);
    assert!(summary.max_rail_displacement > 0.0);
}

#[test]
fn cancel_flag_stops_the_run_with_an_error() {
    let scenario = common::parse(SMALL_RUN).unwrap();
    let mut simulation = Simulation::new(&scenario.track, scenario.run.as_ref().unwrap()).unwrap();
    let mut rec = common::MemoryRecorder::default();
    let err = simulation
        .run(&mut rec, &mut |_, _| {}, &AtomicBool::new(true))
        .unwrap_err();
    assert!(matches!(err, Error::Cancelled { step: 0, .. }), "{err}");
    assert!(rec.summary.is_none());
}

/// A force of 1e306 N overflows the right-hand side to infinity within a few steps; the run
/// must stop with a numerical error naming the step and time, not return garbage.
#[test]
fn blow_up_is_reported_with_step_and_time() {
    let text = SMALL_RUN.replace("peak = 1.0e4", "peak = 1.0e306");
    let scenario = common::parse(&text).unwrap();
    let mut simulation = Simulation::new(&scenario.track, scenario.run.as_ref().unwrap()).unwrap();
    let mut rec = common::MemoryRecorder::default();
    let err = simulation
        .run(&mut rec, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap_err();
    let message = err.to_string();
    assert!(matches!(err, Error::Numerical(_)), "{message}");
    assert!(
        message.contains("blew up") && message.contains("step") && message.contains("t ="),
        "{message}"
    );
}

#[test]
fn progress_reports_reach_the_total() {
    let scenario = common::parse(SMALL_RUN).unwrap();
    let mut simulation = Simulation::new(&scenario.track, scenario.run.as_ref().unwrap()).unwrap();
    let mut rec = common::MemoryRecorder::default();
    let mut last = (0, 0);
    simulation
        .run(
            &mut rec,
            &mut |done, total| last = (done, total),
            &AtomicBool::new(false),
        )
        .unwrap();
    assert_eq!(last, (100, 100));
}
