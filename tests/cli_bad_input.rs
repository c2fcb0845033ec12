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

// Issue 20, item 6: friendlier failures.

const IMPULSE: &str = include_str!("../scenarios/impulse_midspan.toml");

/// A 100,000 km track (166,666,667 sleepers of 0.6 m, 10 Timoshenko elements per span:
/// 3.5e9 DOFs, 896 GB at the 256 bytes per DOF of a one-rail run) is refused by `run` and
/// `static` before any of the model is built: exit 2 with the estimate and the available
/// memory, naming `mesh.sleepers`, and no file. Had the model been built first, the run
/// would have died in an allocation (no exit code 2, no message); that the estimate needs no
/// mesh is the unit test `timedomain::memory::tests`.
#[test]
fn a_track_too_large_for_the_memory_is_refused_up_front_with_the_estimate() {
    let text = replace(
        &replace(IMPULSE, "sleepers = 201 ", "sleepers = 166666667 "),
        "duration = 0.5 ",
        "duration = 0.02 ",
    );
    for (args, what) in [
        (&["run", "--quiet"][..], "a one-rail run"),
        (&["static"][..], "a one-rail static state"),
    ] {
        let o = cli::run_out(&text, args, "huge.out");
        println!("{}", o.stderr);
        o.assert_refused(
            &format!("{args:?}: "),
            &[
                "`mesh.sleepers`: 166666667",
                "too large for this machine's memory",
                what,
                "bytes per DOF x 3.5000e9 DOFs",
                "available (MemAvailable of /proc/meminfo)",
                "sleepers fit",
                "at line 30",
                "TRACKDYN_MEMORY_CHECK=off",
            ],
        );
        assert!(
            !o.out_exists() && o.new_files.is_empty(),
            "{:?}",
            o.new_files
        );
    }
}

/// A scenario without one of the track's tables says which table the file lacks, and points
/// at no line (the table is nowhere in the file, whose line 1 is a comment).
#[test]
fn a_missing_table_is_named_without_a_line() {
    let text = replace(
        PAPER,
        "[sleeper]\nspacing = 0.6                # l [m]\nmass_per_length = 122.88     # mu_S \
         [kg/m]\nlength = 2.36                # l_S [m]: whole sleeper 290.0 kg\n",
        "",
    );
    assert!(
        text.starts_with('#') && !text.contains("[sleeper"),
        "{text}"
    );
    let o = receptance(&text);
    println!("{}", o.stderr);
    assert_rejected(
        &o,
        &[
            "no [sleeper] table in ",
            "s.toml",
            "a scenario needs one (the sleepers",
        ],
    );
    assert!(!o.stderr.contains("line"), "{}", o.stderr);
}

/// Files that are not scenarios (an HDF5 result file, a PNG image, other binary content) are
/// named as such, in one short line, never shown; a JSON document (text, one 40 kB line) is
/// "not a TOML scenario" with the syntax error's line and column and at most a short excerpt
/// of that one line.
#[test]
fn a_file_that_is_not_a_toml_scenario_is_named_without_its_content() {
    let dir = tempfile::tempdir().unwrap();
    let mut hdf5 = b"\x89HDF\r\n\x1a\n\0\0\0\0\0\x08\x08\0".to_vec();
    hdf5.extend((0..20_000u32).map(|i| (i % 251) as u8));
    let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR".to_vec();
    png.extend(std::iter::repeat_n(b'A', 20_000));
    let json = format!(
        "{{\"rail_displacement_m\": [{}]}}\n",
        vec!["1.25e-4"; 5000].join(",")
    );
    for (name, bytes, what) in [
        ("result.h5", hdf5, "not a TOML scenario: an HDF5 file"),
        ("figure.png", png, "not a TOML scenario: a PNG image"),
        (
            "data.bin",
            vec![0u8, 1, 2, 200, 255, 10, 65],
            "not a TOML scenario: binary content",
        ),
        (
            "static.json",
            json.into_bytes(),
            "not a TOML scenario: TOML syntax error at line 1, column 1",
        ),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, &bytes).unwrap();
        for command in ["run", "static"] {
            let o = cli::run_args_in(dir.path(), &[command, name]);
            println!("{}", o.stderr);
            o.assert_refused(&format!("{command} {name}: "), &[name, what]);
            assert!(
                o.stderr.len() < 400,
                "{} bytes: {}",
                o.stderr.len(),
                o.stderr
            );
            assert!(o.stderr.lines().count() <= 3, "{}", o.stderr);
            assert!(
                !o.stderr.contains("IHDR") && !o.stderr.contains("AAAA"),
                "{}",
                o.stderr
            );
        }
    }
}

/// A TOML syntax error of a real scenario stays helpful: line, column, the parser's message
/// and the one offending line with a caret.
#[test]
fn a_toml_syntax_error_gives_its_line_column_and_the_one_line() {
    let text = replace(
        PAPER,
        "beam = \"euler-bernoulli\"",
        "beam = \"euler-bernoulli",
    );
    let o = receptance(&text);
    println!("{}", o.stderr);
    assert_rejected(
        &o,
        &[
            "TOML syntax error at line ",
            ", column ",
            "beam = \"euler-bernoulli",
            "^",
        ],
    );
    assert!(!o.stderr.contains("not a TOML scenario"), "{}", o.stderr);
    assert_eq!(o.stderr.lines().count(), 3, "{}", o.stderr);
}

/// `moving --force` without a number (as the other commands' overwrite flag) says that the
/// load is `--force N` and overwriting is `--overwrite`; an existing output of `moving` says
/// `--overwrite` too.
#[test]
fn moving_force_without_a_number_points_at_overwrite() {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_table1.toml");
    let scenario = scenario.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["moving", scenario, "--speed", "30", "--force"][..],
        &["moving", scenario, "--force", "--speed", "30"][..],
        &["critical-speed", scenario, "--force", "yes"][..],
    ] {
        let o = cli::run_args_in(dir.path(), args);
        println!("{}", o.stderr);
        o.assert_refused(
            &format!("{args:?}: "),
            &["--force <N>", "the load is `--force N`", "is `--overwrite`"],
        );
    }
    let out = dir.path().join("m.json");
    std::fs::write(&out, "keep").unwrap();
    let o = cli::run_args_in(
        dir.path(),
        &["moving", scenario, "--speed", "30", "--out", "m.json"],
    );
    o.assert_refused("", &["m.json exists", "pass --overwrite"]);
    assert!(!o.stderr.contains("pass --force"), "{}", o.stderr);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep");
}

/// A run scenario with neither a [[load]] nor a [[vehicle]] says there is nothing to load
/// (`static` and `run`, exit 2).
#[test]
fn a_run_scenario_with_nothing_to_load_says_so() {
    let text = IMPULSE.split("[[load]]").next().unwrap().to_string() + "[output]\nprobes = [0.0]\n";
    for args in [&["static"][..], &["run", "--quiet"][..]] {
        let o = cli::run(&text, args);
        o.assert_refused(
            &format!("{args:?}: "),
            &["nothing to load", "[[load]] or [[vehicle]]"],
        );
        assert!(!o.out_exists());
    }
}
