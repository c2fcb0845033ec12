//! `trackdyn static` and `trackdyn fe-receptance` of non-uniform tracks (issue 11), and every
//! bad input of the support tables: a clear error naming the key, exit code 2, nothing
//! written.

mod common;

use common::cli;
use nalgebra::{DMatrix, DVector};
use serde_json::Value;

const PAPER: &str = include_str!("../scenarios/paper_table1.toml");

/// Table 1 (Euler-Bernoulli) on 41 sleepers, 4 elements per span, no absorbing zones (a
/// static solve does not see damping), a 100 kN load standing above the middle sleeper.
fn scenario(extra: &str) -> String {
    format!(
        r#"{PAPER}
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 0.0
[time]
step = 1.0e-4
duration = 0.01
start_from_static = true
[[load]]
kind = "moving"
force = 1.0e5
speed = 0.0
start = 0.0
{extra}
"#
    )
}

fn static_json(text: &str) -> Value {
    let o = cli::run(text, &["static", "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    serde_json::from_str(&o.stdout).unwrap()
}

fn column(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("no {key}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The independent solution: the slope-deflection (stiffness) method of an Euler-Bernoulli
/// beam with its DOFs at the sleepers only (deflection and slope; the member stiffness
/// `EI/l^3 [12, 6l; 6l, 4l^2 ...]` is exact for a uniform beam loaded at its ends), each
/// support a spring of pad and ballast in series (statically the sleeper carries nothing),
/// the sleepers in `missing` left out, the load at the middle sleeper; dense LU. Returns the
/// rail deflection at each sleeper.
fn slope_deflection(sleepers: usize, load: f64, missing: &[usize]) -> Vec<f64> {
    let (ei, l): (f64, f64) = (2.1e11 * 3.052e-5, 0.6);
    let (kp, kb) = (2.6e8, 1.525e8 * 2.36 / 2.0);
    let spring = kp * kb / (kp + kb);
    let n = 2 * sleepers;
    let mut k = DMatrix::<f64>::zeros(n, n);
    for e in 0..sleepers - 1 {
        let (a, b) = (2 * e, 2 * e + 2);
        let c = ei / l.powi(3);
        let member = [
            [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
            [6.0 * l * c, 4.0 * l * l * c, -6.0 * l * c, 2.0 * l * l * c],
            [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
            [6.0 * l * c, 2.0 * l * l * c, -6.0 * l * c, 4.0 * l * l * c],
        ];
        let dofs = [a, a + 1, b, b + 1];
        for i in 0..4 {
            for j in 0..4 {
                k[(dofs[i], dofs[j])] += member[i][j];
            }
        }
    }
    for s in (0..sleepers).filter(|s| !missing.contains(s)) {
        k[(2 * s, 2 * s)] += spring;
    }
    let mut f = DVector::<f64>::zeros(n);
    f[2 * (sleepers / 2)] = load;
    let u = k.lu().solve(&f).unwrap();
    (0..sleepers).map(|s| u[2 * s]).collect()
}

fn at_sleepers(v: &Value) -> Vec<f64> {
    let x = column(v, "x_rail");
    let w = column(v, "rail_displacement_m");
    column(v, "x_sleeper")
        .iter()
        .map(|xs| w[x.iter().position(|xr| (xr - xs).abs() < 1e-9).unwrap()])
        .collect()
}

fn max_relative(a: &[f64], b: &[f64]) -> f64 {
    let peak = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / peak
}

/// Issue 11, "done when": with the middle sleeper hanging by 5 mm (more than the 0.875 mm it
/// then deflects) `trackdyn static` gives the rail deflection of the rail on the remaining
/// supports (independent slope-deflection solution, exact for Euler-Bernoulli) to 1e-9; with
/// `gap = 0` it is the uniform track's; with a 0.3 mm gap the contact closes and the
/// deflection under the load and the sleeper's ballast force lie strictly between.
#[test]
fn static_with_a_hanging_sleeper_equals_the_rail_on_the_remaining_supports() {
    let n = 41;
    let uniform_ref = slope_deflection(n, 1.0e5, &[]);
    let missing_ref = slope_deflection(n, 1.0e5, &[n / 2]);
    let uniform = static_json(&scenario(""));
    let mut keys: Vec<&str> = uniform
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    let mut expected = vec![
        "x_rail",
        "rail_displacement_m",
        "x_sleeper",
        "sleeper_displacement_m",
        "pad_force_n",
        "ballast_force_n",
        // Issue 20, item 2: the loads the state is under.
        "loads",
    ];
    expected.sort();
    assert_eq!(
        keys, expected,
        "the JSON keys of issues 11 and 20, no others"
    );
    let e = max_relative(&at_sleepers(&uniform), &uniform_ref);
    println!("uniform vs slope-deflection: {e:e}");
    assert!(e < 1e-9, "{e}");

    let hanging = |gap: f64| {
        static_json(&scenario(&format!(
            "[[hanging_sleeper]]\nsleeper = 0\ngap = {gap:e}\ntensionless = true\n"
        )))
    };
    let open = hanging(5.0e-3);
    let e = max_relative(&at_sleepers(&open), &missing_ref);
    let w_open = at_sleepers(&open)[n / 2];
    println!(
        "hanging by 5 mm vs the rail without that support: {e:e}; deflection {:.4} mm, sleeper {:.4} mm",
        w_open * 1e3,
        column(&open, "sleeper_displacement_m")[n / 2] * 1e3
    );
    assert!(e < 1e-9, "{e}");
    assert!(column(&open, "sleeper_displacement_m")[n / 2] < 5.0e-3);
    assert_eq!(column(&open, "ballast_force_n")[n / 2], 0.0);

    let closed = hanging(0.0);
    let e = max_relative(&at_sleepers(&closed), &uniform_ref);
    println!("gap 0 vs uniform: {e:e}");
    assert!(e < 1e-9, "{e}");

    let between = hanging(3.0e-4);
    let w = at_sleepers(&between)[n / 2];
    let f = column(&between, "ballast_force_n")[n / 2];
    let f_uniform = column(&uniform, "ballast_force_n")[n / 2];
    let w_uniform = uniform_ref[n / 2];
    println!(
        "gap 0.3 mm: deflection {:.4} mm between {:.4} and {:.4}; ballast force {:.1} N of {:.1}",
        w * 1e3,
        w_uniform * 1e3,
        w_open * 1e3,
        f,
        f_uniform
    );
    assert!(w > w_uniform && w < w_open);
    assert!(f > 0.0 && f < f_uniform);
    // the contact holds the sleeper at gap + f / k_b
    let u = column(&between, "sleeper_displacement_m")[n / 2];
    let kb = 1.525e8 * 2.36 / 2.0;
    assert!((u - (3.0e-4 + f / kb)).abs() < 1e-12, "{u}");
    // the load is carried: the ballast forces sum to the load
    let total: f64 = column(&between, "ballast_force_n").iter().sum();
    assert!((total / 1.0e5 - 1.0).abs() < 1e-9, "{total}");
}

/// A soft zone carries less and spreads the load: the static pad force above a sleeper with
/// a quarter of the ballast stiffness is below the uniform track's, and the load still sums.
#[test]
fn a_soft_zone_redistributes_the_static_load() {
    let uniform = static_json(&scenario(""));
    let soft = static_json(&scenario(
        "[[zone]]\nsleepers = [0, 0]\nballast.stiffness = 9.0e7\n",
    ));
    let (pu, ps) = (
        column(&uniform, "pad_force_n"),
        column(&soft, "pad_force_n"),
    );
    println!(
        "pad force under the load: {} N uniform, {} N soft",
        pu[20], ps[20]
    );
    assert!(ps[20] < pu[20]);
    assert!(ps[19] > pu[19]);
    let total: f64 = ps.iter().sum();
    assert!((total / 1.0e5 - 1.0).abs() < 1e-9);
}

/// `fe-receptance` runs on a scenario with zones and writes the receptance JSON.
#[test]
fn fe_receptance_writes_the_receptance() {
    let o = cli::run(
        &scenario("[[zone]]\nfrom = -3.0\nto = 3.0\nballast.stiffness = 9.0e7\n"),
        &[
            "fe-receptance",
            "--at",
            "0",
            "--from",
            "50",
            "--to",
            "200",
            "--step",
            "50",
            "--json",
        ],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["frequency_hz"].as_array().unwrap().len(), 4);
    assert_eq!(v["rail"]["re"].as_array().unwrap().len(), 4);
    assert!(o.out_exists());
}

fn assert_rejected(text: &str, needles: &[&str]) {
    for command in [&["static"][..], &cli::SHORT_FE_RECEPTANCE] {
        let o = cli::run(text, command);
        o.assert_refused(&format!("{command:?}: "), needles);
        assert!(!o.out_exists(), "an output file was written");
    }
}

/// Every bad input of issue 11: a zone outside the track, from >= to, an unknown key in a
/// zone, a negative gap, cov < 0, an index out of range (zone and hanging sleeper), a ramp
/// longer than its zone, two hanging tables on one sleeper, a support table without a run.
#[test]
fn bad_support_inputs_are_clear_errors_with_exit_code_2() {
    assert_rejected(
        &scenario("[[zone]]\nfrom = 0.0\nto = 13.0\nballast.stiffness = 9.0e7\n"),
        &["zone[0].to", "13", "[-12, 12] m"],
    );
    assert_rejected(
        &scenario("[[zone]]\nfrom = 2.0\nto = 1.0\nballast.stiffness = 9.0e7\n"),
        &["zone[0].to", "greater than zone[0].from"],
    );
    assert_rejected(
        &scenario("[[zone]]\nfrom = 0.0\nto = 1.0\nballast.stifness = 9.0e7\n"),
        &["unknown field `stifness`"],
    );
    assert_rejected(
        &scenario("[[zone]]\nfrom = 0.0\nto = 1.0\nrail.stiffness = 9.0e7\n"),
        &["unknown field `rail`"],
    );
    assert_rejected(
        &scenario("[[hanging_sleeper]]\nsleeper = 0\ngap = -1.0e-3\n"),
        &["hanging_sleeper[0].gap", "-0.001"],
    );
    assert_rejected(
        &scenario("[variation]\ncov = -0.3\ncorrelation_length = 3.0\nseed = 1\n"),
        &["variation.cov", "-0.3"],
    );
    assert_rejected(
        &scenario("[[zone]]\nsleepers = [0, 21]\nballast.stiffness = 9.0e7\n"),
        &["zone[0].sleepers[1]", "21", "from -20 to 20"],
    );
    assert_rejected(
        &scenario("[[hanging_sleeper]]\nsleeper = -21\ngap = 1.0e-3\n"),
        &["hanging_sleeper[0].sleeper", "-21", "from -20 to 20"],
    );
    assert_rejected(
        &scenario(
            "[[zone]]\nfrom = -1.0\nto = 1.0\nballast.stiffness = 9.0e7\nramp = \"cosine\"\nramp_length = 1.5\n",
        ),
        &["zone[0].ramp_length", "do not fit"],
    );
    assert_rejected(
        &scenario(
            "[[hanging_sleeper]]\nsleeper = 1\ngap = 1.0e-3\n[[hanging_sleeper]]\nsleeper = 1\ngap = 2.0e-3\n",
        ),
        &["hanging_sleeper[1].sleeper", "already hangs"],
    );
    assert_rejected(
        &scenario("[[zone]]\nfrom = 0.0\nto = 1.0\nballast.stiffness = -9.0e7\n"),
        &["zone[0].ballast.stiffness", "-90000000"],
    );
    let frequency_only =
        format!("{PAPER}\n[[zone]]\nfrom = 0.0\nto = 1.0\nballast.stiffness = 9.0e7\n");
    assert_rejected(&frequency_only, &["time", "[[zone]]"]);
}
