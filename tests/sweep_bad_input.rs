//! Bad sweep inputs are clear errors with exit code 2, naming the key (or option) and the run,
//! before anything runs: no output folder is created.

mod common;

use std::path::Path;

use common::sweeps::{copy_of_shipped, trackdyn, trackdyn_ok, REDUCED};

struct Refused {
    stderr: String,
}

/// Runs `trackdyn sweep` on a sweep file whose `[sweep.parameters]` are `parameters` and
/// expects exit code 2, one error line, and no output folder.
fn refused_parameters(parameters: &str) -> Refused {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_of_shipped(
        dir.path(),
        "pad_stiffness_speed.toml",
        &REDUCED,
        Some(parameters),
    );
    refused(dir.path(), &["sweep", file.to_str().unwrap()])
}

fn refused(dir: &Path, args: &[&str]) -> Refused {
    let out = dir.join("out");
    let mut all: Vec<&str> = args.to_vec();
    if args.len() == 2 && args[0] == "sweep" {
        all.extend(["--out", out.to_str().unwrap()]);
    }
    let o = trackdyn(&all);
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(
        stderr.lines().filter(|l| l.starts_with("error")).count(),
        1,
        "{stderr}"
    );
    if args.len() == 2 {
        assert!(!out.exists(), "an output folder was created");
    }
    Refused { stderr }
}

fn assert_says(r: &Refused, needles: &[&str]) {
    for n in needles {
        assert!(r.stderr.contains(n), "stderr lacks {n:?}: {}", r.stderr);
    }
}

#[test]
fn an_unknown_key_path_names_the_run_and_the_key() {
    let r = refused_parameters("\"pad.stifness\" = [1.3e8, 2.6e8]");
    assert_says(
        &r,
        &[
            "run 0 of the sweep (pad.stifness = 130000000.0)",
            "stifness",
        ],
    );
    let r = refused_parameters("\"padd.stiffness\" = [1.3e8]");
    assert_says(&r, &["run 0", "padd"]);
    let r = refused_parameters("\"load.3.speed\" = [10.0]");
    assert_says(&r, &["`load.3.speed`", "indices 0 to 0"]);
}

#[test]
fn a_bad_value_in_one_run_names_that_run_and_nothing_runs() {
    let r = refused_parameters("\"pad.stiffness\" = [2.6e8, 5.2e8, -1.0]");
    assert_says(
        &r,
        &[
            "run 2 of the sweep (pad.stiffness = -1.0)",
            "pad.stiffness",
            "-1",
        ],
    );
    let r = refused_parameters("\"load.0.speed\" = [10.0, 500.0]");
    assert_says(
        &r,
        &[
            "run 1 of the sweep (load.0.speed = 500.0)",
            "load[0].speed",
            "leaves the track",
        ],
    );
}

#[test]
fn empty_lists_bad_ranges_and_no_samples_are_refused() {
    for (parameters, needles) in [
        ("\"pad.stiffness\" = []", &["sweep.parameters.\"pad.stiffness\"", "empty list"][..]),
        (
            "\"load.0.speed\" = { from = 10.0, to = 80.0, step = 0.0 }",
            &["sweep.parameters.\"load.0.speed\".step", "> 0"],
        ),
        (
            "\"load.0.speed\" = { from = 10.0, to = 80.0, step = -10.0 }",
            &["sweep.parameters.\"load.0.speed\".step", "-10"],
        ),
        (
            "\"load.0.speed\" = { from = 80.0, to = 10.0, step = 10.0 }",
            &["sweep.parameters.\"load.0.speed\".from", "must not exceed to = 10"],
        ),
        (
            "\"pad.stiffness\" = { from = 1e9, to = 1e8, count = 4, spacing = \"log\" }",
            &["sweep.parameters.\"pad.stiffness\".from", "must not exceed"],
        ),
        (
            "\"pad.damping\" = { distribution = \"lognormal\", median = 6.3e4, cov = 0.2, samples = 0, seed = 1 }",
            &["sweep.parameters.\"pad.damping\".samples", "integer from 1"],
        ),
    ] {
        let r = refused_parameters(parameters);
        assert_says(&r, needles);
    }
}

#[test]
fn bad_sweep_tables_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let base = common::sweeps::root().join("scenarios/moving_load_80kmh.toml");
    let head = |command: &str, metrics: &str| {
        format!(
            "[sweep]\nbase = {:?}\ncommand = \"{command}\"\nmetrics = {metrics}\n",
            base.display().to_string()
        )
    };
    for (text, needles) in [
        (
            head("run", "[\"max_pad_force\"]") + "[sweep.parameters]\n",
            &["[sweep.parameters] is empty"][..],
        ),
        (
            head("run", "[\"max_force\"]") + "[sweep.parameters]\n\"pad.stiffness\" = [1e8]\n",
            &["sweep.metrics", "unknown metric", "max_pad_force"],
        ),
        (
            head("run", "[\"max_pad_force@7.7\"]") + "[sweep.parameters]\n\"pad.stiffness\" = [1e8]\n",
            &["run 0", "no probe at x = 7.7 m"],
        ),
        (
            head("bands", "[\"max_pad_force\"]") + "[sweep.parameters]\n\"pad.stiffness\" = [1e8]\n",
            &["sweep.command", "receptance"],
        ),
        (
            head("run", "[\"max_pad_force\"]")
                + "combine = \"zip\"\n[sweep.parameters]\n\"pad.stiffness\" = [1e8, 2e8]\n\"load.0.speed\" = [10.0]\n",
            &["zip needs lists of equal length"],
        ),
        (
            head("receptance", "[\"receptance@105\"]")
                + "[sweep.options]\nfrom = 50.0\nto = 150.0\nstep = 10.0\n[sweep.parameters]\n\"pad.stiffness\" = [1e8]\n",
            &["105 Hz is not one of the frequencies"],
        ),
        (
            head("receptance", "[\"max_receptance\"]")
                + "[sweep.options]\nfrom = 50.0\nto = 150.0\nstep = 0.0\n[sweep.parameters]\n\"pad.stiffness\" = [1e8]\n",
            &["sweep.options.step"],
        ),
        (
            "[sweep]\nbase = \"nowhere.toml\"\ncommand = \"run\"\nmetrics = [\"max_pad_force\"]\n[sweep.parameters]\n\"pad.stiffness\" = [1e8]\n".to_string(),
            &["sweep.base", "nowhere.toml"],
        ),
    ] {
        let file = write("s.toml", &text);
        let r = refused(dir.path(), &["sweep", file.to_str().unwrap()]);
        assert_says(&r, needles);
    }
}

#[test]
fn a_shard_outside_the_count_and_bad_options_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_of_shipped(dir.path(), "pad_stiffness_speed.toml", &REDUCED, None);
    let f = file.to_str().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    for (args, needles) in [
        (
            vec!["sweep", f, "--out", o, "--shard", "4/4"],
            &["--shard", "K = 4 must be below N = 4"][..],
        ),
        (
            vec!["sweep", f, "--out", o, "--shard", "0/0"],
            &["--shard", "N must be >= 1"],
        ),
        (
            vec!["sweep", f, "--out", o, "--threads", "0"],
            &["--threads"],
        ),
        (
            vec!["sweep", "slurm", f, "--out", o, "--tasks", "0"],
            &["--tasks"],
        ),
        (
            vec![
                "sweep", "slurm", f, "--out", o, "--tasks", "2", "--time", "1h",
            ],
            &["--time", "1h"],
        ),
    ] {
        let r = refused(dir.path(), &args);
        assert_says(&r, needles);
        assert!(!out.exists(), "{args:?} created the output folder");
    }
}

#[test]
fn a_folder_with_runs_of_another_sweep_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let a = copy_of_shipped(
        dir.path(),
        "pad_stiffness_speed.toml",
        &REDUCED,
        Some("\"pad.stiffness\" = [1.3e8, 2.6e8]"),
    );
    let other = dir.path().join("other");
    std::fs::create_dir(&other).unwrap();
    let b = copy_of_shipped(
        &other,
        "pad_stiffness_speed.toml",
        &REDUCED,
        Some("\"pad.stiffness\" = [5.2e8, 1.04e9]"),
    );
    let (da, db) = (dir.path().join("a"), dir.path().join("b"));
    trackdyn_ok(&[
        "sweep",
        a.to_str().unwrap(),
        "--out",
        da.to_str().unwrap(),
        "-q",
    ]);
    trackdyn_ok(&[
        "sweep",
        b.to_str().unwrap(),
        "--out",
        db.to_str().unwrap(),
        "-q",
    ]);

    // Sweep b into the folder of sweep a.
    let r = refused(
        dir.path(),
        &["sweep", b.to_str().unwrap(), "--out", da.to_str().unwrap()],
    );
    assert_says(
        &r,
        &["holds the runs of another sweep", "choose another --out"],
    );
    // A run of sweep b among those of sweep a.
    std::fs::copy(db.join("runs/run_0001.h5"), da.join("runs/run_0001.h5")).unwrap();
    let r = refused(dir.path(), &["sweep", "merge", da.to_str().unwrap()]);
    assert_says(
        &r,
        &[
            "run_0001.h5",
            "is not run 1 of this sweep",
            "pad.stiffness = 260000000.0",
        ],
    );
    // A run number beyond the sweep's runs.
    std::fs::copy(db.join("runs/run_0001.h5"), da.join("runs/run_0007.h5")).unwrap();
    let r = refused(dir.path(), &["sweep", "merge", da.to_str().unwrap()]);
    assert_says(&r, &["run_0007.h5", "is not a run of this sweep"]);
    // A folder that is no sweep folder.
    let r = refused(
        dir.path(),
        &["sweep", "merge", dir.path().to_str().unwrap()],
    );
    assert_says(&r, &["is not a sweep folder"]);
}

/// A TOML syntax error in a sweep file names its line and column and shows that one line, not
/// toml's multi-line snippet of the file (the scenario files' rule, `scenario::syntax`).
#[test]
fn a_sweep_file_syntax_error_shows_its_line_and_column_and_only_that_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("broken.toml");
    std::fs::write(
        &file,
        "[sweep]\nscenario = \"x.toml\"\nmode = = \"grid\"\n# comment one\n# comment two\n",
    )
    .unwrap();
    let r = refused(dir.path(), &["sweep", file.to_str().unwrap()]);
    assert!(
        r.stderr.contains("TOML syntax error at line 3, column"),
        "{}",
        r.stderr
    );
    assert!(!r.stderr.contains("comment one"), "{}", r.stderr);
    assert!(!r.stderr.contains("scenario = "), "{}", r.stderr);
}
