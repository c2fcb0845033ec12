//! `trackdyn decay-rate` end to end: the JSON of the issue (`frequency_hz`,
//! `decay_rate_db_per_m`, `wave_decay_db_per_m`), a simulated hammer test processed from its
//! result file like a measurement, and the bad inputs (as for `receptance`: exit code 2, the
//! option or key named, nothing written).

mod common;

use std::path::{Path, PathBuf};

use common::cli;
use serde_json::Value;

const HAMMER: &str = include_str!("../scenarios/decay_rate_hammer.toml");
const PAPER: &str = include_str!("../scenarios/paper_table1.toml");

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The Floquet rate in one-third-octave bands: the keys, the ISO 3095 limits beside
/// the bands, and a plot; the hammer run of `scenarios/decay_rate_hammer.toml` processed from
/// its result file agrees with the Floquet rate of the same track in every band 100-2500 Hz
/// (within 1 dB/m and 10 %), and the document carries both.
#[test]
fn decay_rate_from_scenario_and_from_a_hammer_result_file() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = write(dir.path(), "hammer.toml", HAMMER);
    let s = scenario.to_str().unwrap();
    let ran = cli::run_args_in(
        dir.path(),
        &[
            "decay-rate",
            s,
            "--third-octave",
            "--json",
            "--plot",
            "plots",
        ],
    );
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let v: Value = serde_json::from_str(&ran.stdout).unwrap();
    let n = v["frequency_hz"].as_array().unwrap().len();
    assert_eq!(v["decay_rate_db_per_m"].as_array().unwrap().len(), n);
    assert_eq!(v["wave_decay_db_per_m"].as_array().unwrap().len(), n);
    assert_eq!(v["bands"], "third-octave");
    assert_eq!(v["frequency_hz"][0], 63.0);
    let limits = v["iso3095_vertical_lower_limit_db_per_m"]
        .as_array()
        .unwrap();
    assert!(limits[0].is_null());
    assert!(dir
        .path()
        .join("plots/hammer_decay_rate_third_octave.png")
        .exists());
    let ran = cli::run_args_in(dir.path(), &["run", s]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let r = common::hammer_file_third_octave_rate(dir.path());
    common::assert_hammer_rate_is_floquets(&r);
    let bands = r["frequency_hz"].as_array().unwrap();
    for (i, band) in bands.iter().enumerate() {
        let band = band.as_f64().unwrap();
        let fl = r["floquet_decay_rate_db_per_m"][i].as_f64().unwrap();
        // the Floquet rate at the run's lines equals the scenario's rate at its own lines
        // to the band averaging (1.5 vs 1 Hz lines)
        if let Some(j) = v["frequency_hz"]
            .as_array()
            .unwrap()
            .iter()
            .position(|f| f.as_f64() == Some(band))
        {
            let own = v["decay_rate_db_per_m"][j].as_f64().unwrap();
            assert!((own / fl - 1.0).abs() < 0.02, "{band}: {own} vs {fl}");
        }
    }
}

fn assert_rejected(code: i32, err: &str, out_exists: bool, needles: &[&str]) {
    assert_eq!(code, 2, "{err}");
    assert!(!out_exists, "an output file was written");
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}: {err}");
    }
}

/// Bad inputs as for `receptance`, and those of a result file.
#[test]
fn decay_rate_bad_inputs_are_refused_naming_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let paper = write(dir.path(), "paper.toml", PAPER);
    let p = paper.to_str().unwrap();
    let out = dir.path().join("r.json");
    let o = out.to_str().unwrap();
    for (args, needles) in [
        (vec!["--from", "200", "--to", "100"], vec!["`--to`", "100"]),
        (vec!["--step", "0"], vec!["`--step`", "0"]),
        (vec!["--from", "-5"], vec!["`--from`", "-5"]),
        (
            vec!["--rail", "left"],
            vec!["`--rail`", "left", "rails = 2"],
        ),
        (
            vec![
                "--from",
                "1",
                "--to",
                "60",
                "--step",
                "30",
                "--third-octave",
            ],
            vec!["one-third-octave band"],
        ),
    ] {
        let mut all = vec!["decay-rate", p, "--out", o];
        all.extend(args);
        let ran = cli::run_args_in(dir.path(), &all);
        assert_rejected(ran.code, &ran.stderr, out.exists(), &needles);
    }
    let bad = write(
        dir.path(),
        "bad.toml",
        &PAPER.replace("stiffness = 2.6e8", "stiffness = -2.6e8"),
    );
    let ran = cli::run_args_in(
        dir.path(),
        &["decay-rate", bad.to_str().unwrap(), "--out", o],
    );
    assert_rejected(
        ran.code,
        &ran.stderr,
        out.exists(),
        &["`pad.stiffness`", "-260000000"],
    );
    std::fs::write(&out, "keep").unwrap();
    let ran = cli::run_args_in(dir.path(), &["decay-rate", p, "--out", o]);
    assert_eq!(ran.code, 2);
    assert!(ran.stderr.contains("--force"), "{}", ran.stderr);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep");
    std::fs::remove_file(&out).unwrap();
    // a short run whose probes are not at the EN 15461 positions
    let short = HAMMER
        .replace("sleepers = 201", "sleepers = 41")
        .replace("duration = 0.5 ", "duration = 0.01 ")
        .replace("[time]", "absorbing_length = 4.0\n\n[time]")
        .replace("probes = [0.3, 0.45,", "probes = [0.3, 0.46,")
        .replace("9.9, 12.3, 14.7, 18.3, 21.9, 25.5, 29.1, 32.7, 39.9]", "]")
        .replace("\"decay_rate_hammer.h5\"", "\"short.h5\"");
    let s = write(dir.path(), "short.toml", &short);
    let ran = cli::run_args_in(dir.path(), &["run", s.to_str().unwrap()]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let ran = cli::run_args_in(dir.path(), &["decay-rate", "short.h5", "--out", o]);
    assert_rejected(
        ran.code,
        &ran.stderr,
        out.exists(),
        &["output.probes", "x = 0.4500"],
    );
    let ran = cli::run_args_in(
        dir.path(),
        &["decay-rate", "short.h5", "--step", "2", "--out", o],
    );
    assert_rejected(ran.code, &ran.stderr, out.exists(), &["`--step`"]);
    let ran = cli::run_args_in(
        dir.path(),
        &["decay-rate", "short.h5", "--rail", "both", "--out", o],
    );
    assert_rejected(ran.code, &ran.stderr, out.exists(), &["`--rail`"]);
}
