//! The frequency-domain commands on a two-rail track (issue 8) and the open band of `bands`
//! (issue 7, item 3), end to end through the binary: JSON shapes, the bracketed Table 3 values
//! from `trackdyn bands scenarios/paper_table1_two_rails.toml`, one-rail output unchanged,
//! and the bad inputs of the two-rail keys (exit code 2, the key named, nothing written).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::cli::{self, json, Outcome};
use common::replace;
use serde_json::Value;

const TWO_RAILS: &str = include_str!("../scenarios/paper_table1_two_rails.toml");

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

fn table(args: &[&str], file: &Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .arg(args[0])
        .arg(file)
        .args(&args[1..])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

fn edges(family: &Value) -> Vec<(f64, String, String)> {
    family["band_edges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["frequency_hz"].as_f64().unwrap(),
                e["sleeper_vs_rail"].as_str().unwrap().to_string(),
                e["adjacent_rail_points"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// Issue 8, "Done when": `trackdyn bands scenarios/paper_table1_two_rails.toml` gives the
/// symmetric family of today (the one-rail bands of paper_table1.toml, identical) and an
/// antisymmetric family whose edges match the paper's bracketed Table 3 values (154.4, 271.7,
/// 487.0, 1547.3 Hz) within 0.1 Hz with Table 3's phase classification.
#[test]
fn two_rail_bands_give_both_families_and_table3_brackets() {
    let two = json(&["bands"], &scenario("paper_table1_two_rails.toml"));
    let one = json(&["bands"], &scenario("paper_table1.toml"));
    let families = two["families"].as_array().unwrap();
    assert_eq!(families.len(), 2);
    assert_eq!(families[0]["motion"], "symmetric");
    assert_eq!(families[1]["motion"], "antisymmetric");
    let mut symmetric = families[0].clone();
    symmetric.as_object_mut().unwrap().remove("motion");
    assert_eq!(symmetric, one, "the symmetric family is the one-rail model");
    let anti = edges(&families[1]);
    let table3 = [
        (154.4, "in-phase", "in-phase"),
        (271.7, "in-phase", "out-of-phase"),
        (487.0, "out-of-phase", "in-phase"),
        (1547.3, "out-of-phase", "out-of-phase"),
    ];
    for (paper, sleeper, neighbours) in table3 {
        let (f, s, n) = anti
            .iter()
            .min_by(|a, b| (a.0 - paper).abs().total_cmp(&(b.0 - paper).abs()))
            .unwrap();
        println!("antisymmetric edge {f:.3} Hz (paper [{paper}]): {s}, {n}");
        assert!((f - paper).abs() <= 0.1, "{f} vs [{paper}]");
        assert_eq!(
            (s.as_str(), n.as_str()),
            (sleeper, neighbours),
            "{paper} Hz"
        );
    }
    let text = table(&["bands"], &scenario("paper_table1_two_rails.toml"));
    assert!(text.contains("== symmetric family") && text.contains("== antisymmetric family"));
    assert!(
        text.contains("(154.4, 271.7)") && text.contains("(156.2, 263.9)"),
        "{text}"
    );
}

/// Issue 7, item 3: the default range covers Table 2 (its last edge, 5690.0 Hz, is the 2nd
/// pinned-pinned mode, 5689.6 Hz: validation/paper.toml) and the band cut by the range is
/// shown open: `(lo, > to)` in the table, upper value `null` and `"open": true` in the JSON.
#[test]
fn bands_cover_table2_by_default_and_show_the_open_band() {
    let file = scenario("paper_table1.toml");
    let text = table(&["bands"], &file);
    assert!(text.contains("(1547.1, 5689.6)"), "{text}");
    assert!(text.contains("> 6000)"), "{text}");
    let cut = table(&["bands", "--to", "3000"], &file);
    assert!(cut.contains("(1547.1, > 3000)"), "{cut}");
    let b = json(&["bands", "--to", "3000"], &file);
    let last = b["passing_bands_hz"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert!((last[0].as_f64().unwrap() - 1547.05).abs() < 0.01);
    assert!(last[1].is_null(), "{last}");
    let bands = b["bands"].as_array().unwrap();
    let open: Vec<&Value> = bands.iter().filter(|b| b["open"] == true).collect();
    assert_eq!(open.len(), 1, "{bands:?}");
    assert_eq!(open[0]["kind"], "passing");
    assert!(open[0]["upper_hz"].is_null());
    assert_eq!(b["to_hz"], 3000.0);
    // closed bands keep their numbers
    assert!((b["stopping_bands_hz"][1][1].as_f64().unwrap() - 481.36).abs() < 0.01);
    assert_eq!(
        bands.iter().filter(|b| b["open"] == false).count(),
        bands.len() - 1
    );
}

/// Issue 8, item 2: the receptance of a two-rail track has the keys `rail`, `other_rail`,
/// `sleeper`, `sleeper_bounce`, `sleeper_roll`; `--rail both` gives both rails alike and no
/// roll and equals the one-rail command's numbers; the one-rail document keeps today's keys.
#[test]
fn two_rail_receptance_has_the_issue_keys_and_both_equals_one_rail() {
    let range = ["--from", "50", "--to", "150", "--step", "50"];
    let mut args = vec!["receptance"];
    args.extend(range);
    let left = json(&args, &scenario("paper_table1_two_rails.toml"));
    for key in [
        "rail",
        "other_rail",
        "sleeper",
        "sleeper_bounce",
        "sleeper_roll",
    ] {
        assert_eq!(left[key]["re"].as_array().unwrap().len(), 3, "{key}");
    }
    assert_eq!(left["rail_load"], "left");
    let magnitude = |v: &Value, key: &str, i: usize| {
        let (re, im) = (
            v[key]["re"][i].as_f64().unwrap(),
            v[key]["im"][i].as_f64().unwrap(),
        );
        re.hypot(im)
    };
    // docs/models/two_rails.md at 100 Hz: 5.67e-9 and 1.63e-10 m/N
    assert!((magnitude(&left, "rail", 1) / 5.67e-9 - 1.0).abs() < 5e-3);
    assert!((magnitude(&left, "other_rail", 1) / 1.63e-10 - 1.0).abs() < 5e-3);
    let mut both_args = args.clone();
    both_args.extend(["--rail", "both"]);
    let both = json(&both_args, &scenario("paper_table1_two_rails.toml"));
    let one = json(&args, &scenario("paper_table1.toml"));
    assert_eq!(both["rail"], one["rail"]);
    assert_eq!(both["other_rail"], one["rail"]);
    assert_eq!(both["sleeper"], one["sleeper"]);
    assert_eq!(both["sleeper_bounce"], one["sleeper"]);
    assert_eq!(magnitude(&both, "sleeper_roll", 0), 0.0);
    let keys: Vec<&String> = one.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        [
            "force_x_m",
            "frequency_hz",
            "rail",
            "response_x_m",
            "sleeper",
            "sleeper_x_m",
            "units"
        ]
    );
}

/// `dispersion`, `wave` and `pad-study` run on both families of a two-rail track.
#[test]
fn dispersion_wave_and_pad_study_work_on_two_rails() {
    let file = scenario("paper_table1_two_rails.toml");
    let d = json(
        &[
            "dispersion",
            "--from",
            "100",
            "--to",
            "300",
            "--step",
            "100",
        ],
        &file,
    );
    let families = d["families"].as_array().unwrap();
    assert_eq!(families[0]["motion"], "symmetric");
    assert_eq!(families[1]["motion"], "antisymmetric");
    assert_eq!(
        families[1]["waves"][0]["decay_db_per_m"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    // 200 Hz lies in the first passing band of both families: the least attenuated wave of
    // the antisymmetric one decays less (its band is wider, 154.4-271.7 Hz)
    let decay = |i: usize| {
        families[i]["waves"][0]["decay_db_per_m"][1]
            .as_f64()
            .unwrap()
    };
    assert!(decay(1) < decay(0), "{} vs {}", decay(1), decay(0));
    let w = json(&["wave", "--frequency", "200"], &file);
    assert_eq!(w["families"][1]["motion"], "antisymmetric");
    assert!(w["families"][1]["rail"].as_array().unwrap().len() == 4);
    let p = json(
        &["pad-study", "--from", "10", "--to", "20", "--step", "5"],
        &file,
    );
    assert_eq!(p["rail_load"], "left");
    assert_eq!(p["curves"].as_array().unwrap().len(), 4);
}

fn assert_rejected(o: &Outcome, needles: &[&str]) {
    o.assert_refused("", needles);
    assert!(!o.out_exists(), "an output file was written");
}

const RECEPTANCE: [&str; 7] = ["receptance", "--from", "1", "--to", "10", "--step", "1"];

/// Issue 8, "Done when": every new bad input gives exit code 2, a message naming the key, and
/// no output file.
#[test]
fn bad_two_rail_inputs_are_refused_naming_the_key() {
    // a rolling sleeper given by its mass alone: the roll inertia cannot be formed
    let by_mass = replace(
        TWO_RAILS,
        "mass_per_length = 122.88     # mu_S [kg/m]\nlength = 2.36",
        "mass = 290.0\n#",
    );
    let by_mass = by_mass.replace("stiffness_per_length = 1.525e8", "stiffness = 3.599e8");
    let by_mass = by_mass.replace("damping_per_length = 6.95e4", "damping = 1.64e5");
    assert_rejected(
        &cli::run(&by_mass, &RECEPTANCE),
        &["sleeper.rotational_inertia", "sleeper.length"],
    );
    // ... and with the inertia given, the ballast's rotational values are asked for
    let with_inertia = replace(
        &by_mass,
        "[ballast]",
        "rotational_inertia = 134.6\n\n[ballast]",
    );
    assert_rejected(
        &cli::run(&with_inertia, &RECEPTANCE),
        &["ballast.rotational_stiffness"],
    );
    // without roll the sleeper needs no rotational data
    let no_roll = replace(&by_mass, "roll = true", "roll = false");
    let o = cli::run(&no_roll, &RECEPTANCE);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for (key, table) in [
        ("rotational_inertia", "[ballast]"),
        ("rotational_stiffness", "# rotational_stiffness"),
        ("rotational_damping", "# rotational_stiffness"),
    ] {
        let text = replace(TWO_RAILS, table, &format!("{key} = -1.0\n{table}"));
        let prefix = if key == "rotational_inertia" {
            "sleeper"
        } else {
            "ballast"
        };
        assert_rejected(
            &cli::run(&text, &["bands"]),
            &[&format!("`{prefix}.{key}`"), "-1", "line"],
        );
    }
    let three = replace(TWO_RAILS, "rails = 2", "rails = 3");
    assert_rejected(
        &cli::run(&three, &["bands"]),
        &["`track.rails`", "3", "1", "2"],
    );
    // a force on one rail of a one-rail track
    let one_rail = replace(TWO_RAILS, "rails = 2", "rails = 1");
    let mut args = RECEPTANCE.to_vec();
    args.extend(["--rail", "left"]);
    assert_rejected(
        &cli::run(&one_rail, &args),
        &["`--rail`", "left", "rails = 2"],
    );
    let mut args = RECEPTANCE.to_vec();
    args.extend(["--rail", "right"]);
    assert_rejected(&cli::run(TWO_RAILS, &args), &["--rail", "right"]);
}
