//! Sweeps on one machine: the shipped pad stiffness x speed sweep (64 runs) gives a summary
//! whose numbers are those of single runs of the same scenarios, the same with 1 and 2 worker
//! threads; a sweep stopped by Ctrl-C resumes and gives the same summary (the library-level
//! resumption test is `tests/sweep_resume.rs`); a receptance sweep gives the numbers of
//! `trackdyn receptance`; shards and merge; Slurm scripts.
//!
//! The runs here are a reduced copy of `scenarios/sweeps/pad_stiffness_speed.toml`: the same
//! base, parameters (8 pad stiffnesses x 8 speeds), metrics and `[sweep.set]`, plus a shorter
//! track and run (`common::sweeps::REDUCED`) so that 64 runs take seconds. The full sweep is
//! run by hand (docs/sweeps.md).

mod common;

use std::path::Path;

use common::replace;
use common::sweeps::{copy_of_shipped, largest, trackdyn, trackdyn_ok, Csv, REDUCED};
use trackdyn::scenario::Scenario;

/// The scenario of one run written by hand from the base file's text (not through the sweep's
/// key paths): the pad stiffness and speed of the run, the `[sweep.set]` of the shipped sweep
/// and the reductions.
fn single_run_scenario(pad_stiffness: f64, speed: f64) -> String {
    let base =
        std::fs::read_to_string(common::sweeps::root().join("scenarios/moving_load_80kmh.toml"))
            .unwrap();
    let t = replace(
        &base,
        "stiffness = 2.6e8",
        &format!("stiffness = {pad_stiffness:?}"),
    );
    let t = replace(&t, "speed = 22.2222222", &format!("speed = {speed:?}"));
    let t = replace(&t, "start = -30.0", "start = -4.0");
    let t = replace(&t, "duration = 2.5", "duration = 0.1");
    let t = replace(&t, "probes = [-0.3, 0.0, 0.3, 10.0]", "probes = [0.0, 0.3]");
    let t = replace(&t, "sleepers = 201", "sleepers = 61");
    replace(
        &t,
        "elements_per_span = 10",
        "elements_per_span = 10\nabsorbing_length = 6.0",
    )
}

#[test]
fn sixty_four_runs_on_two_cores_equal_single_runs_and_one_thread() {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_of_shipped(dir.path(), "pad_stiffness_speed.toml", &REDUCED, None);
    let file = file.to_str().unwrap();
    let two = dir.path().join("two");
    let one = dir.path().join("one");
    let said = trackdyn_ok(&[
        "sweep",
        file,
        "--out",
        two.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(
        said.contains("64 runs (64 ran, 0 already complete, 0 failed)"),
        "{said}"
    );
    trackdyn_ok(&[
        "sweep",
        file,
        "--out",
        one.to_str().unwrap(),
        "--threads",
        "1",
        "-q",
    ]);

    // Identical with 1 and 2 threads: the CSV byte for byte, the HDF5 values bit for bit.
    let csv_two = std::fs::read(two.join("summary.csv")).unwrap();
    assert_eq!(csv_two, std::fs::read(one.join("summary.csv")).unwrap());
    let h5 = |d: &Path, name: &str| -> Vec<f64> {
        hdf5::File::open(d.join("summary.h5"))
            .unwrap()
            .dataset(name)
            .unwrap()
            .read_raw()
            .unwrap()
    };
    for name in [
        "metrics/max_pad_force",
        "metrics/max_rail_displacement",
        "parameters/pad.stiffness",
    ] {
        let (a, b) = (h5(&two, name), h5(&one, name));
        assert_eq!(a.len(), 64);
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}"
        );
    }

    let csv = Csv::read(&two.join("summary.csv"));
    assert_eq!(
        csv.header,
        [
            "run",
            "pad.stiffness",
            "load.0.speed",
            "max_pad_force",
            "max_rail_displacement",
            "max_sleeper_displacement",
            "max_ballast_force"
        ]
    );
    assert_eq!(csv.rows.len(), 64);
    let stiffness = csv.column("pad.stiffness");
    let speed = csv.column("load.0.speed");
    let pad_force = csv.column("max_pad_force");
    let rail = csv.column("max_rail_displacement");
    let sleeper = csv.column("max_sleeper_displacement");
    let ballast = csv.column("max_ballast_force");
    // The values of the sweep file: 65 MN/m times 2^i (log spacing), 10 (j + 1) m/s; the first
    // key path varies slowest.
    for (row, (k, v)) in stiffness.iter().zip(&speed).enumerate() {
        assert_eq!(*k, 6.5e7 * 2f64.powi((row / 8) as i32), "run {row}");
        assert_eq!(*v, 10.0 * (row % 8 + 1) as f64, "run {row}");
        assert_eq!(csv.column("run")[row], row as f64);
    }
    // Every number equals that of a single run of the same scenario, written by hand.
    let singles: Vec<[f64; 4]> = {
        use rayon::prelude::*;
        (0..64)
            .into_par_iter()
            .map(|row| {
                let text = single_run_scenario(stiffness[row], speed[row]);
                let scenario = Scenario::from_str(&text, Path::new("single.toml")).unwrap();
                let r = common::run(&scenario);
                [
                    largest(&r.pad_force),
                    largest(&r.rail_displacement),
                    largest(&r.sleeper_displacement),
                    largest(&r.ballast_force),
                ]
            })
            .collect()
    };
    for (row, single) in singles.iter().enumerate() {
        assert_eq!(
            [pad_force[row], rail[row], sleeper[row], ballast[row]],
            *single,
            "run {row}"
        );
    }
    // And the physics reads right: a stiffer pad carries more of the wheel load and lets the
    // rail deflect less, where the load passes the probes within the 0.1 s of the reduced run
    // (from -4 m: 50 m/s and faster). Slower loads stay 3 m or more before the probes, where a
    // stiffer pad, which spreads the load over fewer sleepers, gives less.
    for j in 4..8 {
        for i in 1..8 {
            assert!(pad_force[i * 8 + j] > pad_force[(i - 1) * 8 + j]);
            assert!(rail[i * 8 + j] < rail[(i - 1) * 8 + j]);
        }
    }
}

/// An interrupted sweep, through the binary with a real Ctrl-C (SIGINT): the sweep stops with exit code 1,
/// leaves only complete runs, and the same command finishes it; its summary equals that of an
/// uninterrupted sweep.
#[test]
fn ctrl_c_stops_the_sweep_and_the_same_command_resumes_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_of_shipped(dir.path(), "pad_stiffness_speed.toml", &REDUCED, None);
    let out = dir.path().join("out");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--threads",
            "2",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first complete run, then interrupt.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let complete = |d: &Path| -> usize {
        std::fs::read_dir(d.join("runs"))
            .map(|r| {
                r.filter(|e| {
                    let n = e
                        .as_ref()
                        .unwrap()
                        .file_name()
                        .to_string_lossy()
                        .into_owned();
                    n.starts_with("run_") && n.ends_with(".h5")
                })
                .count()
            })
            .unwrap_or(0)
    };
    while complete(&out) == 0 {
        assert!(std::time::Instant::now() < deadline, "no run completed");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was interrupted"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = child.id().to_string();
    // The shell's own kill (no procps needed), to this process id only.
    assert!(std::process::Command::new("sh")
        .args(["-c", &format!("kill -INT {pid}")])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("interrupted (Ctrl-C)"), "{stderr}");
    assert!(!out.join("summary.csv").exists());
    let done = complete(&out);
    assert!(done < 64, "the sweep was not interrupted");
    let leftovers: Vec<String> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");

    let said = trackdyn_ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        said.contains(&format!(
            "({} ran, {done} already complete, 0 failed)",
            64 - done
        )),
        "{said}"
    );
    let whole = dir.path().join("whole");
    trackdyn_ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        whole.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(out.join("summary.csv")).unwrap(),
        std::fs::read(whole.join("summary.csv")).unwrap()
    );
}

/// A frequency-domain sweep of `base` (a file of `scenarios/`) with `options` (extra lines of
/// `[sweep.options]`): the receptance of each run equals `trackdyn receptance --json` with
/// `cli` of the same scenario, written by hand. Returns the summary.
fn receptance_sweep_against_the_command(base: &str, options: &str, cli: &[&str]) -> Csv {
    let dir = tempfile::tempdir().unwrap();
    let base = common::sweeps::root().join("scenarios").join(base);
    let sweep = dir.path().join("pads.toml");
    std::fs::write(
        &sweep,
        format!(
            "[sweep]\nbase = {:?}\ncommand = \"receptance\"\nmetrics = [\"max_receptance\", \"peak_frequency\", \"receptance@100\", \"dynamic_stiffness@500\", \"sleeper_receptance@100\"]\n[sweep.options]\nfrom = 50.0\nto = 1500.0\nstep = 10.0\nat = \"midspan\"\n{options}\n[sweep.parameters]\n\"pad.stiffness\" = [2.6e8, 1.04e9]\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    trackdyn_ok(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let csv = Csv::read(&out.join("summary.csv"));
    let text = std::fs::read_to_string(&base).unwrap();
    for (row, k) in [2.6e8, 1.04e9].iter().enumerate() {
        let scenario = dir.path().join(format!("single_{row}.toml"));
        let single = replace(&text, "stiffness = 2.6e8", &format!("stiffness = {k:?}"));
        std::fs::write(&scenario, single).unwrap();
        let mut args = vec![
            "receptance",
            scenario.to_str().unwrap(),
            "--from",
            "50",
            "--to",
            "1500",
            "--step",
            "10",
            "--at",
            "midspan",
            "--json",
        ];
        args.extend(cli);
        let json: serde_json::Value = serde_json::from_str(&trackdyn_ok(&args)).unwrap();
        let f: Vec<f64> = json["frequency_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let h = |part: &str, i: usize| {
            let re = json[part]["re"][i].as_f64().unwrap();
            let im = json[part]["im"][i].as_f64().unwrap();
            re.hypot(im)
        };
        let rail: Vec<f64> = (0..f.len()).map(|i| h("rail", i)).collect();
        let peak = rail.iter().cloned().fold(0.0, f64::max);
        let at = |g: f64| f.iter().position(|x| *x == g).unwrap();
        assert_eq!(csv.column("max_receptance")[row], peak);
        let peak_at = rail.iter().position(|v| *v == peak).unwrap();
        assert_eq!(csv.column("peak_frequency")[row], f[peak_at]);
        assert_eq!(csv.column("receptance@100")[row], rail[at(100.0)]);
        assert_eq!(
            csv.column("dynamic_stiffness@500")[row],
            1.0 / rail[at(500.0)]
        );
        assert_eq!(
            csv.column("sleeper_receptance@100")[row],
            h("sleeper", at(100.0))
        );
    }
    csv
}

#[test]
fn receptance_sweep_equals_the_receptance_command() {
    let csv = receptance_sweep_against_the_command("paper_table1.toml", "", &[]);
    // A stiffer pad stiffens the track at 500 Hz (paper Fig. 4).
    let k500 = csv.column("dynamic_stiffness@500");
    assert!(k500[1] > k500[0], "{k500:?}");
}

#[test]
fn two_rail_receptance_sweep_equals_the_receptance_command() {
    receptance_sweep_against_the_command(
        "paper_table1_two_rails.toml",
        "rail = \"left\"",
        &["--rail", "left"],
    );
}

/// A shard runs only its share and writes no summary; merge reports what is missing and, once
/// the other shard ran, gives the summary of the local sweep.
#[test]
fn shards_and_merge_give_the_local_summary() {
    let dir = tempfile::tempdir().unwrap();
    let parameters =
        "\"pad.stiffness\" = [1.3e8, 5.2e8, 2.08e9]\n\"load.0.speed\" = [30.0, 60.0]\n";
    let file = copy_of_shipped(
        dir.path(),
        "pad_stiffness_speed.toml",
        &REDUCED,
        Some(parameters),
    );
    let file = file.to_str().unwrap();
    let shards = dir.path().join("shards");
    let shards_s = shards.to_str().unwrap();
    let said = trackdyn_ok(&["sweep", file, "--out", shards_s, "--shard", "1/2", "-q"]);
    assert!(said.contains("shard 1/2: 3 runs (3 ran"), "{said}");
    assert!(!shards.join("summary.csv").exists());
    let o = trackdyn(&["sweep", "merge", shards_s]);
    assert_eq!(o.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("3 of 6 runs in the summary"), "{stdout}");
    assert!(
        stdout.contains("missing (not run, still running or interrupted): run 0, 2, 4"),
        "{stdout}"
    );
    // K from SLURM_ARRAY_TASK_ID, as in a job array.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["sweep", file, "--out", shards_s, "--shard", "2", "-q"])
        .env("SLURM_ARRAY_TASK_ID", "0")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = trackdyn_ok(&[
        "sweep",
        "merge",
        shards_s,
        "--plot",
        dir.path().join("plots").to_str().unwrap(),
    ]);
    assert!(said.contains("6 of 6 runs in the summary"), "{said}");
    // Named after the sweep folder (`shards`).
    assert!(dir.path().join("plots/shards_summary_map.png").exists());
    let local = dir.path().join("local");
    trackdyn_ok(&["sweep", file, "--out", local.to_str().unwrap(), "-q"]);
    assert_eq!(
        std::fs::read(shards.join("summary.csv")).unwrap(),
        std::fs::read(local.join("summary.csv")).unwrap()
    );
}

/// The shipped sweeps parse and every one of their runs checks out (the full runs are made by
/// hand: docs/sweeps.md).
#[test]
fn the_shipped_sweeps_check_out() {
    for (name, runs) in [
        ("pad_stiffness_speed.toml", 64),
        ("pad_damping_lognormal.toml", 40),
    ] {
        let path = common::sweeps::root().join("scenarios/sweeps").join(name);
        let sweep = trackdyn::sweep::Sweep::from_file(&path).unwrap();
        assert_eq!(sweep.runs.len(), runs, "{name}");
        assert!(
            sweep.warnings(&(0..runs).collect::<Vec<_>>()).is_empty(),
            "{name}"
        );
    }
}

#[test]
fn slurm_scripts_hold_the_array_the_shards_and_the_dependent_merge() {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_of_shipped(dir.path(), "pad_stiffness_speed.toml", &REDUCED, None);
    let out = dir.path().join("cluster");
    let said = trackdyn_ok(&[
        "sweep",
        "slurm",
        file.to_str().unwrap(),
        "--tasks",
        "8",
        "--out",
        out.to_str().unwrap(),
        "--partition",
        "compute",
        "--time",
        "1:00:00",
        "--cpus",
        "4",
    ]);
    assert!(said.contains("submit with: sh "), "{said}");
    let array = std::fs::read_to_string(out.join("slurm/array.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-7",
        "#SBATCH --cpus-per-task=4",
        "#SBATCH --partition=compute",
        "#SBATCH --time=1:00:00",
        "--shard \"${SLURM_ARRAY_TASK_ID}/8\"",
        "--threads \"${SLURM_CPUS_PER_TASK:-4}\"",
    ] {
        assert!(array.contains(line), "{line}: {array}");
    }
    let submit = std::fs::read_to_string(out.join("slurm/submit.sh")).unwrap();
    assert!(
        submit.contains("--dependency=afterok:\"$array\""),
        "{submit}"
    );
    let merge = std::fs::read_to_string(out.join("slurm/merge.sbatch")).unwrap();
    assert!(merge.contains(" sweep merge "), "{merge}");
    assert!(out.join("sweep.json").exists() && out.join("slurm/logs").is_dir());
    // Scripts are not replaced without --force.
    let o = trackdyn(&[
        "sweep",
        "slurm",
        file.to_str().unwrap(),
        "--tasks",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
}
