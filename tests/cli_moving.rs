//! `trackdyn moving` and `trackdyn critical-speed` from the command line: the JSON keys of
//! issue 9, plots, and every bad input (speed <= 0 or not finite, a range with step <= 0, a
//! frequency < 0, an observation point outside a bay, too many points) refused with one clear
//! message, exit code 2 and nothing written.

mod common;

use common::cli::{self, Outcome};

const PAPER: &str = include_str!("../scenarios/paper_table1.toml");

/// `trackdyn ARGS[0] s.toml ARGS[1..] --out result.json` on the Table 1 track.
fn run(args: &[&str]) -> Outcome {
    cli::run(PAPER, args)
}

fn assert_rejected(args: &[&str], needles: &[&str]) {
    let o = run(args);
    o.assert_refused(&format!("{args:?}: "), needles);
    assert!(!o.out_exists(), "{args:?}: an output file was written");
    let errors = o.stderr.lines().filter(|l| l.starts_with("error")).count();
    assert_eq!(errors, 1, "{args:?}: {}", o.stderr);
}

#[test]
fn moving_writes_the_keys_of_the_issue() {
    let o = run(&[
        "moving", "--speed", "80", "--force", "80000", "--at", "midspan", "--from", "-3", "--to",
        "3", "--step", "0.05",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stdout.contains("largest rail deflection"), "{}", o.stdout);
    let j = o.out_json().unwrap();
    for key in [
        "speed_m_s",
        "force_n",
        "frequency_hz",
        "observation_x_m",
        "load_position_m",
        "time_s",
        "rail_displacement_m",
        "sleeper_displacement_m",
        "under_load",
    ] {
        assert!(j.get(key).is_some(), "missing {key}");
    }
    assert_eq!(j["speed_m_s"], 80.0);
    assert_eq!(j["observation_x_m"], 0.3);
    let n = j["load_position_m"].as_array().unwrap().len();
    assert_eq!(n, 121);
    assert_eq!(j["time_s"].as_array().unwrap().len(), n);
    assert_eq!(j["rail_displacement_m"].as_array().unwrap().len(), n);
    let t1 = j["time_s"][120].as_f64().unwrap();
    assert!((t1 - 3.0 / 80.0).abs() < 1e-12, "t = x_L / v");
    let under = &j["under_load"];
    assert!(under["load_position_m"].as_array().unwrap().len() >= 3);
    assert_eq!(
        under["load_position_m"].as_array().unwrap().len(),
        under["rail_displacement_m"].as_array().unwrap().len()
    );
}

#[test]
fn critical_speed_writes_the_keys_of_the_issue_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("plots");
    let o = run(&[
        "critical-speed",
        "--from",
        "300",
        "--to",
        "500",
        "--step",
        "20",
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let j = o.out_json().unwrap();
    assert_eq!(j["speeds_m_s"].as_array().unwrap().len(), 11);
    assert_eq!(j["max_rail_displacement_m"].as_array().unwrap().len(), 11);
    let v = j["critical_speed_m_s"].as_f64().unwrap();
    assert!(
        (v - 402.0).abs() < 2.0,
        "{v} (docs/models/moving_loads.md: about 402 m/s)"
    );
    assert!(plots.join("s_critical_speed.png").exists());
    assert!(plots.join("s_critical_speed.svg").exists());
}

#[test]
fn bad_speeds_are_refused() {
    for v in ["0", "-80", "nan", "inf"] {
        assert_rejected(&["moving", "--speed", v], &["`--speed`"]);
    }
    assert_rejected(&["critical-speed", "--from", "0"], &["`--from`"]);
    assert_rejected(&["critical-speed", "--from", "-5"], &["`--from`"]);
    assert_rejected(
        &["critical-speed", "--from", "300", "--to", "200"],
        &["`--to`"],
    );
}

#[test]
fn bad_ranges_frequencies_points_and_positions_are_refused() {
    assert_rejected(&["moving", "--speed", "80", "--step", "0"], &["`--step`"]);
    assert_rejected(
        &["moving", "--speed", "80", "--step", "-0.1"],
        &["`--step`"],
    );
    assert_rejected(&["critical-speed", "--step", "0"], &["`--step`"]);
    assert_rejected(&["critical-speed", "--step", "-5"], &["`--step`"]);
    assert_rejected(
        &["moving", "--speed", "80", "--from", "3", "--to", "-3"],
        &["`--to`"],
    );
    assert_rejected(
        &["moving", "--speed", "80", "--frequency", "-1"],
        &["`--frequency`"],
    );
    assert_rejected(
        &["moving", "--speed", "80", "--at", "0.7"],
        &["`--at`", "bay"],
    );
    assert_rejected(&["moving", "--speed", "80", "--at", "-0.1"], &["`--at`"]);
    assert_rejected(&["moving", "--speed", "80", "--at", "rail"], &["`--at`"]);
    assert_rejected(
        &["moving", "--speed", "80", "--step", "1e-6"],
        &["`--step`", "at most"],
    );
    assert_rejected(
        &[
            "critical-speed",
            "--from",
            "1",
            "--to",
            "90000",
            "--step",
            "0.001",
        ],
        &["`--step`", "at most"],
    );
    assert_rejected(
        &["moving", "--speed", "80", "--force", "nan"],
        &["`--force`"],
    );
}
