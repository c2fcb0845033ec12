//! Implausible values and absurd results warn (issue 20, item 1): the two unit slips of the
//! issue (a pad `stiffness = 100` meant in MN/m, a `speed = 120` meant in km/h) are named
//! with the unit meant and the value in SI on stderr, in the result file's `warnings` (and
//! `warning_kinds`) and counted in the summary line; a value inside its range does not warn; a
//! rail deflection over 50 mm warns after the run; every key with a physical unit has a
//! plausible range; the shipped scenarios do not warn.

mod common;

use std::path::{Path, PathBuf};

use trackdyn::scenario::schema::Document;
use trackdyn::scenario::Scenario;
use trackdyn::sweep::Sweep;
use trackdyn::warning::Warning;

/// A short run of the Table 1 Timoshenko track with one moving load of 100 kN at
/// `speed` [m/s] and the pad `stiffness` [N/m].
fn moving_load_run(stiffness: &str, speed: &str) -> String {
    let track = common::replace(
        &common::track_tables(),
        "stiffness = 2.6e8",
        &format!("stiffness = {stiffness}"),
    );
    format!(
        "{track}\n[mesh]\nsleepers = 41\nelements_per_span = 4\nabsorbing_length = 6.0\n\
         [time]\nstep = 2.0e-5\nduration = 0.002\n\
         [[load]]\nkind = \"moving\"\nforce = 1.0e5\nspeed = {speed}\nstart = -1.0\n\
         [output]\nprobes = [0.0]\n"
    )
}

fn printed_warnings(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .collect()
}

/// The file's root attribute `warning_kinds` (h5py is installed with the test dependencies).
fn warning_kinds(file: &Path) -> Vec<String> {
    let script = "import h5py, sys, json\nf = h5py.File(sys.argv[1], 'r')\n\
                  print(json.dumps([str(k) for k in f.attrs['warning_kinds']]))\n";
    let o = std::process::Command::new("python3")
        .args(["-c", script])
        .arg(file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn a_pad_stiffness_of_100_warns_that_mn_per_m_was_meant_and_the_absurd_deflection_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let text = moving_load_run("100", "20.0");
    let o = common::cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("r.h5"));
    assert_eq!(o.code, 0, "{}", o.stderr);
    let printed = printed_warnings(&o.stderr);
    // The text of issue 20, item 1 (with the SI unit after the value meant).
    let slip = "pad.stiffness = 100 N/m is 1e5 below real pads (1e7–1e10 N/m): MN/m meant? 1e8 N/m";
    assert_eq!(printed.first(), Some(&slip), "{}", o.stderr);
    let absurd = printed
        .iter()
        .find(|w| w.starts_with("the largest rail displacement is"))
        .unwrap_or_else(|| panic!("no absurd-deflection warning: {}", o.stderr));
    assert!(absurd.contains("over 0.05 m (50 mm)"), "{absurd}");
    // The file records the same warnings, in order, with their kinds.
    let file = dir.path().join("r.h5");
    let data = trackdyn::output::hdf5::read_run(&file).unwrap();
    assert_eq!(data.warnings, printed);
    assert!(
        data.max_rail_displacement > 0.05,
        "{}",
        data.max_rail_displacement
    );
    let kinds = warning_kinds(&file);
    assert_eq!(kinds.len(), data.warnings.len());
    assert_eq!(kinds.first().map(String::as_str), Some("implausible_value"));
    assert_eq!(kinds.last().map(String::as_str), Some("absurd_result"));
    // The summary line counts them and repeats the speed and the load.
    let n = printed.len();
    assert!(
        o.stdout.contains(&format!("{n} warnings (on stderr)"))
            && o.stdout.contains("speed 20 m/s (72 km/h)")
            && o.stdout.contains("load 100 kN"),
        "{}",
        o.stdout
    );
}

#[test]
fn a_speed_of_120_warns_that_km_per_h_was_meant() {
    let dir = tempfile::tempdir().unwrap();
    let text = moving_load_run("2.6e8", "120");
    let o = common::cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("r.h5"));
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(
        printed_warnings(&o.stderr),
        [
            "load[0].speed = 120 m/s (432 km/h) is above real trains (0.1–100 m/s): km/h meant? \
          33.33 m/s"
        ],
        "{}",
        o.stderr
    );
    assert!(
        o.stdout.contains("speed 120 m/s (432 km/h)") && o.stdout.contains("1 warning (on"),
        "{}",
        o.stdout
    );
    // A vehicle's speed is checked the same way (the scenario layer, before any model).
    let vehicle = format!(
        "{}\n[[vehicle]]\nkind = \"wheel\"\nspeed = 120\nstart = 0\nunsprung_mass = 600\n\
         static_load = 1e5\n",
        common::track_tables()
    );
    let doc = Document::parse(&vehicle, Path::new("v.toml")).unwrap();
    let w = trackdyn::scenario::plausible::check(&doc);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].to_string()
            .starts_with("vehicle[0].speed = 120 m/s (432 km/h) is above real trains"),
        "{w:?}"
    );
}

#[test]
fn values_inside_their_plausible_ranges_do_not_warn() {
    let dir = tempfile::tempdir().unwrap();
    let text = moving_load_run("2.6e8", "33.33");
    let o = common::cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("r.h5"));
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(printed_warnings(&o.stderr).is_empty(), "{}", o.stderr);
    assert!(o.stdout.contains("no warnings"), "{}", o.stdout);
    let file = dir.path().join("r.h5");
    assert!(trackdyn::output::hdf5::read_run(&file)
        .unwrap()
        .warnings
        .is_empty());
    assert!(warning_kinds(&file).is_empty());
}

#[test]
fn the_frequency_domain_commands_print_the_unit_slip() {
    let text = common::replace(
        &common::euler_track_tables(),
        "stiffness = 2.6e8",
        "stiffness = 100",
    );
    let o = common::cli::run(
        &text,
        &["receptance", "--from", "100", "--to", "200", "--step", "50"],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stderr
            .contains("warning: pad.stiffness = 100 N/m is 1e5 below real pads"),
        "{}",
        o.stderr
    );
}

/// Units that are not physical quantities (a count, a name, a ratio) and the sweep file's own
/// keys (their values are those of the swept scenario keys, which are checked in every run).
fn physical(key: &serde_json::Value) -> bool {
    let unit = key["unit"].as_str().unwrap();
    let table = key["table"].as_str().unwrap_or("");
    !matches!(
        unit,
        "-" | "name" | "text" | "path" | "bool" | "count" | "of the key"
    ) && !table.starts_with("sweep")
        && !unit.contains("of the key")
}

#[test]
fn every_key_with_a_physical_unit_has_a_plausible_range() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["keys", "--json"])
        .output()
        .unwrap();
    let keys: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    // The coefficient c of the power curve F = c u^m has the unit N/m^m, which depends on the
    // exponent: no one range fits it.
    let exempt = ["pad.preload.coefficient"];
    let missing: Vec<String> = keys
        .iter()
        .filter(|k| physical(k) && k["plausible"].is_null())
        .map(|k| format!("{} [{}]", k["key"].as_str().unwrap(), k["unit"]))
        .filter(|k| !exempt.iter().any(|e| k.starts_with(&format!("{e} "))))
        .collect();
    assert!(
        missing.is_empty(),
        "keys without a plausible range: {missing:#?}"
    );
    // And the ranges are ranges.
    for k in &keys {
        if let Some(r) = k["plausible"].as_array() {
            let (lo, hi) = (r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
            assert!(lo < hi, "{}: {lo} >= {hi}", k["key"]);
        }
    }
}

fn toml_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            toml_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "toml") {
            found.push(path);
        }
    }
}

/// A shipped scenario may go outside the plausible ranges on purpose only when its comments
/// say so with these words.
const ON_PURPOSE: &str = "warns on purpose";

#[test]
fn the_shipped_scenarios_and_sweeps_have_no_implausible_values() {
    let mut files = Vec::new();
    toml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"),
        &mut files,
    );
    files.sort();
    let mut problems = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let warnings: Vec<Warning> = if text.contains("[sweep]") {
            let sweep = Sweep::from_file(file).unwrap();
            sweep.runs.iter().flat_map(|r| r.warnings.clone()).collect()
        } else {
            Scenario::from_file(file).unwrap().warnings
        };
        let implausible: Vec<String> = warnings
            .iter()
            .filter(|w| w.kind() == "implausible_value")
            .map(Warning::to_string)
            .collect();
        if !implausible.is_empty() && !text.contains(ON_PURPOSE) {
            problems.push(format!("{}: {implausible:?}", file.display()));
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

/// A contact force over 10 MN is an absurd result and warns on its own (the deflection below
/// its limit), with the limit and the value; a force of real track (a P1 peak of a few hundred
/// kN) does not (limits of `timedomain::simulation`).
#[test]
fn a_contact_force_over_10_mn_is_an_absurd_result_and_a_real_one_is_not() {
    use trackdyn::timedomain::simulation::{absurd_results, ABSURD_CONTACT_FORCE};
    let absurd = absurd_results(0.004, 2.0e7);
    assert_eq!(absurd.len(), 1, "{absurd:?}");
    assert_eq!(absurd[0].kind(), "absurd_result");
    let text = absurd[0].to_string();
    assert!(text.contains("contact force"), "{text}");
    assert_eq!(ABSURD_CONTACT_FORCE, 1.0e7);
    assert!(absurd_results(0.004, 4.0e5).is_empty());
}
