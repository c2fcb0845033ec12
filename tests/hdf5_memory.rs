//! Memory of a streamed run does not grow with the number of steps: the recorder keeps one
//! bounded chunk of rows in memory. A run of 400,001 rows holds 144 MB of probe and load
//! values; the resident memory of this test process (alone in its test binary, so no other
//! test allocates meanwhile) must grow by far less than that between row 20,000 and the end.

#![cfg(target_os = "linux")]

#[path = "common/synthetic.rs"]
mod synthetic;

use std::sync::atomic::AtomicBool;

use synthetic::SyntheticRun;
use trackdyn::output::hdf5::Hdf5Recorder;

/// Resident set size of this process [bytes], from /proc/self/status.
fn resident_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    let kb: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kb * 1024
}

#[test]
fn streaming_400k_rows_keeps_memory_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.h5");
    let run = SyntheticRun {
        probes: (0..8).map(|i| 0.3 * i as f64).collect(),
        steps: 400_000,
        snapshot_times: vec![],
        ..SyntheticRun::default()
    };
    // (1 time + 2 x 2 load + 5 x 8 probe) values per row.
    let data_bytes = run.expected_rows() as u64 * (1 + 4 + 40) * 8;
    assert!(data_bytes > 140_000_000);
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    let mut early = 0;
    let mut late = 0;
    let mut progress = |step: usize, total: usize| {
        if step == 20_000 {
            early = resident_bytes();
        }
        if step == total {
            late = resident_bytes();
        }
    };
    run.run(&mut recorder, &mut progress, &AtomicBool::new(false))
        .unwrap();
    drop(recorder);
    let growth = late.saturating_sub(early);
    assert!(
        growth < 16_000_000,
        "resident memory grew by {growth} bytes over the run ({data_bytes} bytes of data)"
    );
    let data = trackdyn::output::hdf5::read_probes(&path).unwrap();
    assert_eq!(data.time.len(), 400_001);
    assert_eq!(data.probes.pad_force.columns, 8);
}
