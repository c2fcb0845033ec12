//! `trackdyn run --checkpoint-every N` and `--resume`, through the binary: a run killed with
//! SIGKILL after a checkpoint and resumed gives a result file identical in every dataset (and
//! every attribute but the wall time) to an uninterrupted run's; a checkpoint of another
//! scenario, a missing checkpoint and `--checkpoint-every 0` are refused with exit code 2.
//!
//! The files are compared with h5py (python3), dataset by dataset, as raw bytes.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::scenario_text;

fn trackdyn(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// The files in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `trackdyn run s.toml --out OUT --checkpoint-every EVERY --quiet`, killed with SIGKILL as
/// soon as its checkpoint file appears. Panics when the run ends before (too short a run to
/// test anything).
fn run_and_kill(dir: &Path, out: &str, every: usize) {
    let checkpoint = dir.join(format!("{out}.checkpoint"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .current_dir(dir)
        .args([
            "run",
            "s.toml",
            "--out",
            out,
            "--quiet",
            "--checkpoint-every",
        ])
        .arg(every.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !checkpoint.exists() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before its first checkpoint");
        }
        assert!(
            started.elapsed() < Duration::from_secs(600),
            "no checkpoint"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    // `Child::kill` sends SIGKILL on Unix: no handler, no clean-up.
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !dir.join(out).exists(),
        "the run finished before it was killed: make it longer"
    );
}

/// Compares two HDF5 files with h5py: the same groups and datasets, every dataset the same
/// shape, type and bytes, every attribute equal except the root's `wall_time`. Returns the
/// number of datasets compared.
fn compare_files(a: &Path, b: &Path) -> usize {
    let script = r#"
import sys, h5py, numpy as np
fa, fb = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
def objects(f):
    d = {"/": f}
    f.visititems(lambda n, o: d.__setitem__(n, o))
    return d
def same(x, y):
    # Strings are objects in numpy (their bytes would be pointers): compared as values.
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype != y.dtype or x.shape != y.shape:
        return False
    if x.dtype.kind == "O":
        return x.tolist() == y.tolist()
    return x.tobytes() == y.tobytes()
oa, ob = objects(fa), objects(fb)
assert sorted(oa) == sorted(ob), (sorted(set(oa) ^ set(ob)))
datasets = 0
for n in oa:
    x, y = oa[n], ob[n]
    assert type(x) == type(y), n
    if isinstance(x, h5py.Dataset):
        datasets += 1
        assert x.shape == y.shape and x.dtype == y.dtype, (n, x.shape, y.shape)
        assert same(x[()], y[()]), n
    ka, kb = sorted(x.attrs), sorted(y.attrs)
    assert ka == kb, (n, ka, kb)
    for k in ka:
        if n == "/" and k == "wall_time":
            continue
        assert same(x.attrs[k], y.attrs[k]), (n, k, x.attrs[k], y.attrs[k])
print(datasets)
"#;
    let o = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(a)
        .arg(b)
        .output()
        .expect("python3 with h5py and numpy is needed by this test (scripts/setup-debian.sh)");
    assert!(
        o.status.success(),
        "{} and {} differ: {}",
        a.display(),
        b.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).trim().parse().unwrap()
}

/// Runs `text` uninterrupted into `reference.h5`, then with checkpoints every `every` steps,
/// killed after the first, and resumed (with `resume_args`) into `resumed.h5`; requires the two
/// result files to be the same and the checkpoint files to be gone. Returns the directory and
/// the number of datasets compared.
fn killed_and_resumed(
    text: &str,
    every: usize,
    resume_args: &[&str],
) -> (tempfile::TempDir, usize) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let o = trackdyn(
        dir.path(),
        &["run", "s.toml", "--out", "reference.h5", "--quiet"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    run_and_kill(dir.path(), "resumed.h5", every);
    let left = names(dir.path());
    assert!(
        left.contains(&"resumed.h5.checkpoint".to_string())
            && left.contains(&"resumed.h5.rows".to_string()),
        "{left:?}"
    );
    // The killed run's temporary result file is left behind (nothing removes it on SIGKILL).
    assert!(
        left.iter().any(|n| n.starts_with(".resumed.tmp-")),
        "{left:?}"
    );

    let mut args = vec![
        "run",
        "s.toml",
        "--out",
        "resumed.h5",
        "--quiet",
        "--resume",
    ];
    args.extend_from_slice(resume_args);
    let o = trackdyn(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.starts_with("run: "), "{stdout}");
    assert_eq!(
        names(dir.path()),
        ["reference.h5", "resumed.h5", "s.toml"],
        "the checkpoint, the row log and the temporary files are removed"
    );
    let datasets = compare_files(
        &dir.path().join("reference.h5"),
        &dir.path().join("resumed.h5"),
    );
    (dir, datasets)
}

/// The impulse run of scenarios/impulse_above_sleeper.toml (25,000 steps, six probes, five
/// snapshots, per-sleeper envelopes), killed after its first checkpoint (step 1000: the
/// snapshots at steps 10 and 50 are before it, those at 100, 250 and 500 after).
#[test]
fn a_killed_impulse_run_resumes_to_the_identical_result_file() {
    let text = scenario_text("impulse_above_sleeper.toml");
    let (_dir, datasets) = killed_and_resumed(&text, 1000, &[]);
    assert!(datasets >= 20, "{datasets} datasets compared");
}

/// A wheel over a dipped joint (scenarios/dipped_joint_100kmh.toml, Hertz contact) on pads
/// with four Maxwell branches (the law of scenarios/pads/paper_table1_eva_pad.toml) and a
/// hanging sleeper: the vehicle's integrator, the contact forces, the branch histories and the
/// unilateral support are carried over the kill. Resumed with another checkpoint interval.
#[test]
fn a_killed_vehicle_run_on_maxwell_pads_resumes_to_the_identical_result_file() {
    let text = scenario_text("dipped_joint_100kmh.toml");
    let pad =
        "[pad]\nstiffness = 1.2e8            # [N/m]\ndamping = 1.65e4             # [N s/m]\n";
    assert!(text.contains(pad));
    let maxwell = "[pad]\nmodel = \"maxwell\"\nstiffness = 1.2e8\n\
                   [[pad.branch]]\nstiffness = 5.120e7\nrelaxation_time = 28.30e-3\n\
                   [[pad.branch]]\nstiffness = 5.374e7\nrelaxation_time = 2.830e-3\n\
                   [[pad.branch]]\nstiffness = 6.813e7\nrelaxation_time = 283.0e-6\n\
                   [[pad.branch]]\nstiffness = 1.042e8\nrelaxation_time = 28.30e-6\n";
    let text = text.replace(pad, maxwell)
        + "\n[[hanging_sleeper]]\nsleeper = 2\ngap = 0.2e-3\ntensionless = true\n";
    let (_dir, datasets) = killed_and_resumed(&text, 500, &["--checkpoint-every", "3000"]);
    assert!(datasets >= 30, "{datasets} datasets compared");
}

/// The same wheel on a two-rail track (a wheelset on sleepers 2.6 m long that roll, the pads'
/// branches in the family coordinates of the two-rail solver).
#[test]
fn a_killed_two_rail_vehicle_run_on_maxwell_pads_resumes_to_the_identical_result_file() {
    let text = scenario_text("dipped_joint_100kmh.toml");
    let pad =
        "[pad]\nstiffness = 1.2e8            # [N/m]\ndamping = 1.65e4             # [N s/m]\n";
    let maxwell = "[track]\nrails = 2\n\n[pad]\nmodel = \"maxwell\"\nstiffness = 1.2e8\n\
                   [[pad.branch]]\nstiffness = 5.120e7\nrelaxation_time = 28.30e-3\n\
                   [[pad.branch]]\nstiffness = 1.042e8\nrelaxation_time = 28.30e-6\n";
    let text = text
        .replace(pad, maxwell)
        .replace("[sleeper]\n", "[sleeper]\nlength = 2.6\n");
    let (_dir, datasets) = killed_and_resumed(&text, 500, &[]);
    assert!(datasets >= 30, "{datasets} datasets compared");
}

/// A checkpoint of another scenario (here: the impulse's peak changed) is refused with exit
/// code 2 naming what differs, and left in place; so is `--resume` without a checkpoint and
/// `--checkpoint-every 0`.
#[test]
fn resume_refuses_another_scenarios_checkpoint_and_a_missing_one() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario_text("impulse_above_sleeper.toml");
    std::fs::write(dir.path().join("s.toml"), &text).unwrap();
    run_and_kill(dir.path(), "run.h5", 1000);
    let other = text.replace("peak = 1.0e4", "peak = 2.0e4");
    assert_ne!(other, text);
    std::fs::write(dir.path().join("s.toml"), &other).unwrap();
    let o = trackdyn(
        dir.path(),
        &["run", "s.toml", "--out", "run.h5", "--quiet", "--resume"],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("run.h5.checkpoint"), "{stderr}");
    assert!(stderr.contains("another run"), "{stderr}");
    assert!(stderr.contains("scenario text"), "{stderr}");
    assert!(
        !stderr.contains("model DOFs"),
        "only what differs: {stderr}"
    );
    assert!(dir.path().join("run.h5.checkpoint").exists());
    assert!(!dir.path().join("run.h5").exists());

    // A fresh run with checkpoints over an existing checkpoint needs --force.
    let o = trackdyn(
        dir.path(),
        &[
            "run",
            "s.toml",
            "--out",
            "run.h5",
            "--quiet",
            "--checkpoint-every",
            "100000",
        ],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--resume") && stderr.contains("--force"),
        "{stderr}"
    );

    let o = trackdyn(
        dir.path(),
        &["run", "s.toml", "--out", "other.h5", "--quiet", "--resume"],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no checkpoint"), "{stderr}");
    assert!(stderr.contains("--checkpoint-every"), "{stderr}");

    let o = trackdyn(
        dir.path(),
        &[
            "run",
            "s.toml",
            "--out",
            "other.h5",
            "--quiet",
            "--checkpoint-every",
            "0",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.path().join("other.h5").exists());
}
