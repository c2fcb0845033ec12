//! Every kind of bad input gets one clear message naming the key, the value and what is
//! allowed (with the line where TOML gives one), exit code 2, and no output file.

mod common;

use std::path::Path;
use std::process::Command;

use common::cli::{self, Outcome};
use common::replace;

const PAPER: &str = include_str!("../scenarios/paper_table1.toml");
const PAPER_TIMOSHENKO: &str = include_str!("../scenarios/paper_table1_timoshenko.toml");

fn receptance(scenario_text: &str) -> Outcome {
    cli::run(
        scenario_text,
        &["receptance", "--from", "1", "--to", "100", "--step", "1"],
    )
}

fn assert_rejected(o: &Outcome, needles: &[&str]) {
    o.assert_refused("", needles);
    assert!(!o.out_exists(), "an output file was written");
    assert_eq!(
        o.stderr
            .trim()
            .lines()
            .filter(|l| l.starts_with("error"))
            .count(),
        1,
        "{}",
        o.stderr
    );
}

#[test]
fn good_scenario_writes_its_output() {
    let o = receptance(PAPER);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.out_exists());
}

#[test]
fn missing_key_is_named() {
    let text = replace(PAPER, "stiffness = 2.6e8            # q_P [N/m]\n", "");
    // The pad's keys depend on its law ([pad] model), so a missing pad key is named by the
    // pad model rather than by the TOML schema.
    assert_rejected(&receptance(&text), &["`pad.stiffness`", "kelvin-voigt"]);
    let text = replace(PAPER, "spacing = 0.6", "");
    assert_rejected(&receptance(&text), &["missing field `spacing`", "line"]);
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let text = replace(PAPER, "[pad]\n", "[pad]\ncolour = \"red\"\n");
    assert_rejected(&receptance(&text), &["unknown field `colour`", "line 13"]);
}

#[test]
fn non_positive_stiffness_is_rejected() {
    let text = replace(PAPER, "stiffness = 2.6e8", "stiffness = -2.6e8");
    assert_rejected(
        &receptance(&text),
        &["`pad.stiffness`", "-260000000", "> 0", "line 13"],
    );
}

#[test]
fn zero_mass_spacing_and_modulus_are_rejected() {
    for (from, to, key) in [
        (
            "mass_per_length = 122.88",
            "mass_per_length = 0.0",
            "sleeper.mass_per_length",
        ),
        ("spacing = 0.6", "spacing = 0.0", "sleeper.spacing"),
        (
            "youngs_modulus = 2.1e11",
            "youngs_modulus = 0",
            "rail.youngs_modulus",
        ),
        (
            "mass_per_length = 60.31",
            "mass_per_length = -60.31",
            "rail.mass_per_length",
        ),
        (
            "stiffness_per_length = 1.525e8",
            "stiffness_per_length = 0.0",
            "ballast.stiffness_per_length",
        ),
    ] {
        let text = replace(PAPER, from, to);
        assert_rejected(&receptance(&text), &[key, "> 0", "line"]);
    }
}

#[test]
fn nan_and_infinity_are_rejected() {
    for value in ["nan", "inf", "-inf"] {
        let text = replace(
            PAPER,
            "second_moment = 3.052e-5",
            &format!("second_moment = {value}"),
        );
        assert_rejected(
            &receptance(&text),
            &["`rail.second_moment`", "finite", "line 8"],
        );
    }
    let text = replace(PAPER, "damping = 6.3e4", "damping = nan");
    assert_rejected(&receptance(&text), &["`pad.damping`", "NaN"]);
}

#[test]
fn empty_or_reversed_frequency_range_is_rejected() {
    let o = cli::run(
        PAPER,
        &["receptance", "--from", "100", "--to", "100", "--step", "1"],
    );
    assert_rejected(&o, &["`--to`", "100", "empty or reversed"]);
    let o = cli::run(
        PAPER,
        &["dispersion", "--from", "200", "--to", "10", "--step", "1"],
    );
    assert_rejected(&o, &["`--to`", "10", "empty or reversed"]);
    let o = cli::run(
        PAPER,
        &["dispersion", "--from", "0", "--to", "10", "--step", "0"],
    );
    assert_rejected(&o, &["`--step`", "> 0"]);
    let o = cli::run(
        PAPER,
        &["receptance", "--from", "-5", "--to", "10", "--step", "1"],
    );
    assert_rejected(&o, &["`--from`", "-5", ">= 0"]);
    let o = cli::run(PAPER, &["bands", "--to", "-1"]);
    assert_rejected(&o, &["`--to`", "-1"]);
    let o = cli::run(PAPER, &["wave", "--frequency", "nan"]);
    assert_rejected(&o, &["`--frequency`", "NaN"]);
}

#[test]
fn timoshenko_rail_without_shear_data_is_rejected() {
    let text = replace(
        PAPER_TIMOSHENKO,
        "shear_modulus = 8.1e10       # G [Pa]\n",
        "",
    );
    assert_rejected(&receptance(&text), &["`rail.shear_modulus`", "Timoshenko"]);
    let text = replace(PAPER, "beam = \"euler-bernoulli\"", "beam = \"timoshenko\"");
    assert_rejected(&receptance(&text), &["shear_modulus"]);
    let text = replace(PAPER, "beam = \"euler-bernoulli\"", "beam = \"rayleigh\"");
    assert_rejected(
        &receptance(&text),
        &[
            "unknown variant `rayleigh`",
            "euler-bernoulli",
            "timoshenko",
        ],
    );
}

#[test]
fn position_outside_the_track_is_rejected() {
    let receptance_with = |option: &str, value: &str| {
        cli::run(
            PAPER,
            &[
                "receptance",
                "--from",
                "1",
                "--to",
                "10",
                "--step",
                "1",
                option,
                value,
            ],
        )
    };
    assert_rejected(
        &receptance_with("--at", "1e9"),
        &["`--at`", "1e9", "finite position"],
    );
    assert_rejected(
        &receptance_with("--at", "middle"),
        &["`--at`", "middle", "sleeper, midspan"],
    );
    assert_rejected(
        &receptance_with("--response", "inf"),
        &["`--response`", "inf"],
    );
}

#[test]
fn existing_output_is_not_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.json");
    std::fs::write(&out, "keep").unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_table1.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["bands"])
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep");
}

#[test]
fn json_output_has_the_documented_shape() {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_table1.toml");
    let run = |args: &[&str]| cli::json(args, &scenario);
    let b = run(&["bands", "--to", "2000"]);
    assert_eq!(b["passing_bands_hz"].as_array().unwrap().len(), 3);
    let edge = &b["band_edges"][1];
    assert_eq!(edge["sleeper_vs_rail"], "in-phase");
    assert_eq!(edge["adjacent_rail_points"], "out-of-phase");
    let d = run(&["dispersion", "--from", "0", "--to", "100", "--step", "10"]);
    assert_eq!(d["frequency_hz"].as_array().unwrap().len(), 11);
    assert_eq!(
        d["waves"][1]["decay_db_per_m"].as_array().unwrap().len(),
        11
    );
    let r = run(&[
        "receptance",
        "--from",
        "0",
        "--to",
        "100",
        "--step",
        "50",
        "--at",
        "midspan",
    ]);
    assert_eq!(r["rail"]["re"].as_array().unwrap().len(), 3);
    assert!(r["rail"]["re"][0].as_f64().unwrap() > 0.0);
    assert_eq!(r["sleeper"]["im"].as_array().unwrap().len(), 3);
    assert_eq!(r["sleeper_x_m"], 0.0);
    let far = run(&[
        "receptance",
        "--from",
        "0",
        "--to",
        "100",
        "--step",
        "50",
        "--sleeper",
        "3",
    ]);
    assert!((far["sleeper_x_m"].as_f64().unwrap() - 1.8).abs() < 1e-12);
    let (near, away) = (
        r["sleeper"]["re"][0].as_f64().unwrap(),
        far["sleeper"]["re"][0].as_f64().unwrap(),
    );
    assert!(away.abs() < near.abs(), "{away} vs {near}");
    let p = run(&["pad-study", "--from", "10", "--to", "20", "--step", "5"]);
    assert_eq!(p["curves"].as_array().unwrap().len(), 4);
}
