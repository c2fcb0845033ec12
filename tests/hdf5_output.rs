//! The HDF5 result file of a time-domain run: layout, units, values, atomicity.
//!
//! A synthetic driver (tests/common/synthetic.rs) calls the recorder exactly as the simulator
//! does, with values from a closed form, so every value read back can be recomputed here.
//! The runs stream more rows than one chunk ([`CHUNK_ROWS`]) and a number of rows that is
//! not a multiple of it, so both full and partial chunk appends are exercised.

#[path = "common/synthetic.rs"]
mod synthetic;

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::{Mutex, MutexGuard};

use hdf5::types::VarLenUnicode;
use synthetic::SyntheticRun;
use trackdyn::output::hdf5::{read_probes, read_run, Hdf5Recorder, CHUNK_ROWS};
use trackdyn::timedomain::{ProbeRow, Recorder};
use trackdyn::Error;

/// The tests of this file run one at a time. The h5py test starts a Python process, and a
/// child process inherits the descriptors of HDF5 files that other tests have open at that
/// moment (HDF5 does not open them close-on-exec), with their HDF5 file locks: a file renamed
/// into place by another test would stay locked while Python runs, and reading it back would
/// fail with "unable to lock file".
fn serial() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn run_into(path: &Path, force: bool, run: &SyntheticRun) -> trackdyn::Result<()> {
    let mut recorder = Hdf5Recorder::create(path, force)?;
    run.run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .map(|_| ())
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn units(file: &hdf5::File, name: &str) -> String {
    let a = file.dataset(name).unwrap().attr("units").unwrap();
    let s: VarLenUnicode = a.read_scalar().unwrap();
    s.as_str().to_string()
}

fn string_attr(file: &hdf5::File, name: &str) -> String {
    let s: VarLenUnicode = file.attr(name).unwrap().read_scalar().unwrap();
    s.as_str().to_string()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-15 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn streamed_file_has_every_dataset_and_attribute_with_shapes_units_and_values() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let run = SyntheticRun::default();
    assert!(run.expected_rows() > 2 * CHUNK_ROWS && run.expected_rows() % CHUNK_ROWS != 0);
    run_into(&path, false, &run).unwrap();
    assert_eq!(
        names_in(dir.path()),
        vec!["run.h5".to_string()],
        "only the final file remains"
    );

    let layout = run.layout();
    let rows = run.expected_rows();
    let (loads, probes) = (run.loads, run.probes.len());
    let (nodes, sleepers) = (layout.rail_x.len(), layout.sleeper_x.len());
    let snaps = run.snapshot_times.len();
    let file = hdf5::File::open(&path).unwrap();
    let expected: [(&str, Vec<usize>, &str); 14] = [
        ("time", vec![rows], "s"),
        ("load/force", vec![rows, loads], "N"),
        ("load/position", vec![rows, loads], "m"),
        ("probes/x", vec![probes], "m"),
        ("probes/rail_displacement", vec![rows, probes], "m"),
        ("probes/rail_velocity", vec![rows, probes], "m/s"),
        ("probes/sleeper_displacement", vec![rows, probes], "m"),
        ("probes/pad_force", vec![rows, probes], "N"),
        ("probes/ballast_force", vec![rows, probes], "N"),
        ("snapshots/time", vec![snaps], "s"),
        ("snapshots/x_rail", vec![nodes], "m"),
        ("snapshots/rail_displacement", vec![snaps, nodes], "m"),
        ("snapshots/x_sleeper", vec![sleepers], "m"),
        ("snapshots/sleeper_displacement", vec![snaps, sleepers], "m"),
    ];
    for (name, shape, unit) in &expected {
        let set = file.dataset(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&set.shape(), shape, "{name}");
        assert_eq!(units(&file, name), *unit, "units of {name}");
    }
    // Nothing else at the top level, and nothing else in the groups.
    let mut members = file.member_names().unwrap();
    members.sort();
    assert_eq!(members, ["load", "probes", "snapshots", "time"]);
    for (group, expected) in [
        ("load", vec!["force", "position"]),
        (
            "probes",
            vec![
                "ballast_force",
                "pad_force",
                "rail_displacement",
                "rail_velocity",
                "sleeper_displacement",
                "x",
            ],
        ),
        (
            "snapshots",
            vec![
                "rail_displacement",
                "sleeper_displacement",
                "time",
                "x_rail",
                "x_sleeper",
            ],
        ),
    ] {
        let mut m = file.group(group).unwrap().member_names().unwrap();
        m.sort();
        assert_eq!(m, expected, "members of /{group}");
    }

    // Root attributes.
    assert_eq!(string_attr(&file, "program"), "trackdyn");
    assert_eq!(
        string_attr(&file, "program_version"),
        env!("CARGO_PKG_VERSION")
    );
    assert_eq!(string_attr(&file, "scenario"), layout.scenario_text);
    assert!(string_attr(&file, "sign_convention").contains("positive downward"));
    let dt: f64 = file.attr("time_step").unwrap().read_scalar().unwrap();
    assert_eq!(dt, run.time_step);
    let steps: u64 = file.attr("steps").unwrap().read_scalar().unwrap();
    assert_eq!(steps as usize, run.steps);

    // Values, every row.
    let time = file.dataset("time").unwrap().read_raw::<f64>().unwrap();
    for (i, t) in time.iter().enumerate() {
        assert_eq!(*t, run.row_time(i), "time row {i}");
    }
    let table = |name: &str| file.dataset(name).unwrap().read_raw::<f64>().unwrap();
    let probe_x = table("probes/x");
    assert_eq!(probe_x, run.probes);
    let sleeper_x: Vec<f64> = file
        .dataset("probes/sleeper_displacement")
        .unwrap()
        .attr("sleeper_x")
        .unwrap()
        .read_raw()
        .unwrap();
    assert_eq!(sleeper_x, layout.probe_sleeper_x);
    type Field = fn(f64, f64) -> f64;
    let checks: [(&str, Field, bool); 5] = [
        (
            "probes/rail_displacement",
            synthetic::rail_displacement,
            false,
        ),
        ("probes/rail_velocity", synthetic::rail_velocity, false),
        (
            "probes/sleeper_displacement",
            synthetic::sleeper_displacement,
            true,
        ),
        ("probes/pad_force", synthetic::pad_force, true),
        ("probes/ballast_force", synthetic::ballast_force, true),
    ];
    for (name, f, at_sleeper) in checks {
        let values = table(name);
        for i in 0..rows {
            for j in 0..probes {
                let x = if at_sleeper { sleeper_x[j] } else { probe_x[j] };
                let expected = f(x, time[i]);
                assert!(close(values[i * probes + j], expected), "{name}[{i}, {j}]");
            }
        }
    }
    let (force, position) = (table("load/force"), table("load/position"));
    for i in 0..rows {
        for j in 0..loads {
            assert!(close(
                force[i * loads + j],
                synthetic::load_force(j, time[i])
            ));
            assert!(close(
                position[i * loads + j],
                synthetic::load_position(j, time[i])
            ));
        }
    }
    let snapshot_time = table("snapshots/time");
    assert_eq!(table("snapshots/x_rail"), layout.rail_x);
    assert_eq!(table("snapshots/x_sleeper"), layout.sleeper_x);
    let (rail, sleeper) = (
        table("snapshots/rail_displacement"),
        table("snapshots/sleeper_displacement"),
    );
    for k in 0..snaps {
        let t = snapshot_time[k];
        assert_eq!(t, run.snapshot_step(k) as f64 * run.time_step);
        assert!(t >= run.snapshot_times[k]);
        for (n, &x) in layout.rail_x.iter().enumerate() {
            assert!(close(
                rail[k * nodes + n],
                synthetic::rail_displacement(x, t)
            ));
        }
        for (n, &x) in layout.sleeper_x.iter().enumerate() {
            assert!(close(
                sleeper[k * sleepers + n],
                synthetic::sleeper_displacement(x, t)
            ));
        }
    }
    drop(file);

    // The reader gives the same numbers.
    let data = read_run(&path).unwrap();
    assert_eq!(data.time, time);
    assert_eq!(data.scenario, layout.scenario_text);
    assert_eq!(data.warnings, trackdyn::warning::texts(&layout.warnings));
    assert_eq!(data.warnings.len(), 2);
    assert_eq!(data.program_version, env!("CARGO_PKG_VERSION"));
    assert_eq!(data.time_step, run.time_step);
    assert_eq!(data.steps, run.steps);
    assert_eq!(data.probes.x, run.probes);
    assert_eq!(data.probes.sleeper_x, layout.probe_sleeper_x);
    assert_eq!(
        data.probes.pad_force.values,
        table_of(&path, "probes/pad_force")
    );
    assert_eq!(
        (
            data.probes.rail_displacement.rows,
            data.probes.rail_displacement.columns
        ),
        (rows, probes)
    );
    assert_eq!(
        data.probes.rail_displacement.column(1)[7],
        synthetic::rail_displacement(0.3, time[7])
    );
    assert_eq!(data.load.force.values, force);
    assert_eq!(data.snapshots.time, snapshot_time);
    assert_eq!(data.snapshots.rail_displacement.values, rail);
    assert_eq!(
        (
            data.snapshots.sleeper_displacement.rows,
            data.snapshots.sleeper_displacement.columns
        ),
        (snaps, sleepers)
    );
    let probes_only = read_probes(&path).unwrap();
    assert_eq!(probes_only.probes, data.probes);
    assert!(probes_only.snapshots.time.is_empty());
}

fn table_of(path: &Path, name: &str) -> Vec<f64> {
    hdf5::File::open(path)
        .unwrap()
        .dataset(name)
        .unwrap()
        .read_raw()
        .unwrap()
}

#[test]
fn every_nth_step_and_no_probes_no_loads_no_snapshots() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sparse.h5");
    let run = SyntheticRun {
        loads: 0,
        probes: vec![],
        every: 7,
        steps: 3000,
        snapshot_times: vec![],
        ..SyntheticRun::default()
    };
    run_into(&path, false, &run).unwrap();
    let data = read_run(&path).unwrap();
    assert_eq!(data.time.len(), 3000 / 7 + 1);
    assert_eq!(data.time[3], 21.0 * run.time_step);
    assert_eq!(
        (
            data.probes.rail_displacement.rows,
            data.probes.rail_displacement.columns
        ),
        (429, 0)
    );
    assert_eq!((data.load.force.rows, data.load.force.columns), (429, 0));
    assert!(data.snapshots.time.is_empty());
    assert_eq!(data.snapshots.rail_displacement.rows, 0);
    assert_eq!(data.snapshots.x_rail.len(), run.rail_x().len());
}

#[test]
fn existing_file_is_not_overwritten_without_force() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("old.h5");
    std::fs::write(&path, b"precious").unwrap();
    let run = SyntheticRun {
        steps: 100,
        ..SyntheticRun::default()
    };
    match run_into(&path, false, &run) {
        Err(e @ Error::OutputExists(_)) => assert!(e.is_input_error()),
        other => panic!("expected OutputExists, got {other:?}"),
    }
    assert_eq!(std::fs::read(&path).unwrap(), b"precious");
    assert_eq!(
        names_in(dir.path()),
        vec!["old.h5".to_string()],
        "no temporary file left"
    );

    run_into(&path, true, &run).unwrap();
    assert_eq!(read_run(&path).unwrap().time.len(), 101);
    assert_eq!(names_in(dir.path()), vec!["old.h5".to_string()]);
}

#[test]
fn file_appearing_during_the_run_is_not_overwritten_without_force() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("late.h5");
    let run = SyntheticRun {
        steps: 10,
        ..SyntheticRun::default()
    };
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    std::fs::write(&path, b"someone else's").unwrap();
    let r = run.run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false));
    assert!(matches!(r, Err(Error::OutputExists(_))), "{r:?}");
    drop(recorder);
    assert_eq!(std::fs::read(&path).unwrap(), b"someone else's");
    assert_eq!(names_in(dir.path()), vec!["late.h5".to_string()]);
}

#[test]
fn aborted_recorder_leaves_no_final_and_no_temporary_file() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("aborted.h5");

    // Dropped after some chunks were written, without finish.
    let run = SyntheticRun::default();
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    let temporary = recorder.temporary_path().to_path_buf();
    recorder.begin(&run.layout()).unwrap();
    let zeros = vec![0.0; run.probes.len()];
    let loads = vec![0.0; run.loads];
    for i in 0..(CHUNK_ROWS + 10) {
        recorder
            .probe_row(&ProbeRow {
                time: i as f64 * run.time_step,
                load_force: &loads,
                load_position: &loads,
                rail_displacement: &zeros,
                rail_velocity: &zeros,
                sleeper_displacement: &zeros,
                sleeper_roll: &[],
                pad_force: &zeros,
                ballast_force: &zeros,
            })
            .unwrap();
    }
    assert_eq!(recorder.rows(), CHUNK_ROWS + 10);
    assert!(
        temporary.exists(),
        "the run writes into {}",
        temporary.display()
    );
    assert!(!path.exists());
    drop(recorder);
    assert!(
        names_in(dir.path()).is_empty(),
        "left: {:?}",
        names_in(dir.path())
    );

    // Cancelled (Ctrl-C sets the flag) in the middle of a run.
    let run = SyntheticRun {
        cancel_at_step: Some(1500),
        ..SyntheticRun::default()
    };
    let cancel = AtomicBool::new(false);
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    let r = run.run(&mut recorder, &mut |_, _| {}, &cancel);
    assert!(r.is_err());
    drop(recorder);
    assert!(
        names_in(dir.path()).is_empty(),
        "left: {:?}",
        names_in(dir.path())
    );

    // Dropped before begin.
    drop(Hdf5Recorder::create(&path, false).unwrap());
    assert!(names_in(dir.path()).is_empty());
}

#[test]
fn rows_that_do_not_match_the_layout_are_errors() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.h5");
    let run = SyntheticRun::default();
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    let short = vec![0.0; run.probes.len() - 1];
    let full = vec![0.0; run.probes.len()];
    let loads = vec![0.0; run.loads];
    let row = ProbeRow {
        time: 0.0,
        load_force: &loads,
        load_position: &loads,
        rail_displacement: &full,
        rail_velocity: &full,
        sleeper_displacement: &full,
        sleeper_roll: &[],
        pad_force: &short,
        ballast_force: &full,
    };
    assert!(
        matches!(recorder.probe_row(&row), Err(Error::Output(_))),
        "row before begin"
    );
    recorder.begin(&run.layout()).unwrap();
    match recorder.probe_row(&row) {
        Err(Error::Output(m)) => assert!(m.contains("pad_force"), "{m}"),
        other => panic!("{other:?}"),
    }
    assert!(recorder.begin(&run.layout()).is_err(), "begin twice");
    drop(recorder);
    assert!(names_in(dir.path()).is_empty());
}

#[test]
fn unwritable_destination_is_an_error_not_a_panic() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("a_file");
    std::fs::write(&blocker, b"x").unwrap();
    // The parent "folder" is a regular file.
    let r = Hdf5Recorder::create(&blocker.join("run.h5"), false);
    assert!(r.is_err());
    assert!(!r.unwrap_err().is_input_error());
    let r = read_run(&dir.path().join("missing.h5"));
    assert!(matches!(r, Err(Error::Io { .. })), "{r:?}");
    std::fs::write(dir.path().join("junk.h5"), b"not an HDF5 file").unwrap();
    let r = read_run(&dir.path().join("junk.h5"));
    assert!(matches!(r, Err(Error::Output(_))), "{r:?}");
}

/// h5py (the way most users will open the file) reads every dataset and the string
/// attributes as `str`.
#[test]
fn h5py_reads_the_file() {
    let _serial = serial();
    let available = std::process::Command::new("python3")
        .args(["-c", "import h5py, numpy"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        available,
        "python3 with h5py and numpy is needed by this test: run the project's setup script \
         (it installs them), or `pip install h5py numpy`"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("for_python.h5");
    let run = SyntheticRun::default();
    run_into(&path, false, &run).unwrap();
    let script = r#"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
names = []
f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    u = f[n].attrs["units"]
    assert isinstance(u, str), (n, type(u))
assert isinstance(f.attrs["scenario"], str)
assert isinstance(f.attrs["program_version"], str)
assert f.attrs["program"] == "trackdyn"
warnings = list(f.attrs["warnings"])
assert all(isinstance(w, str) for w in warnings), [type(w) for w in warnings]
assert warnings == sys.argv[2:], (warnings, sys.argv[2:])
kinds = list(f.attrs["warning_kinds"])
assert kinds == ["coarse_time_step"] * len(warnings), kinds
t = f["time"][:]
w = f["probes/rail_displacement"][:]
x = f["probes/x"][:]
assert w.shape == (t.size, x.size), w.shape
i = 1234
expected = 1e-3 * np.exp(-20 * t[i]) * np.sin(2 * np.pi * 50 * t[i]) * np.exp(-x[1]**2 / (2 * 1.5**2))
assert abs(w[i, 1] - expected) < 1e-15, (w[i, 1], expected)
print(len(names), t.size, f["snapshots/rail_displacement"].shape[0], float(f.attrs["time_step"]))
"#;
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(&path)
        .args(synthetic::WARNINGS)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "h5py failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        stdout.split_whitespace().collect::<Vec<_>>(),
        ["14", &run.expected_rows().to_string(), "3", "0.0001"]
    );
}
