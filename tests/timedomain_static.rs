//! Static deflection of the meshed track under a point load, above a sleeper and at mid-span.
//!
//! Reference (independent of the finite elements): flexibility method on a long simply
//! supported Timoshenko beam resting on the same discrete supports, each a spring of the static
//! support stiffness `k_p k_b / (k_p + k_b)`. The beam's Green's function is the bending part
//! `g_b(x, s) = (L - s) x (L^2 - (L - s)^2 - x^2) / (6 EI L)` for `x <= s` (symmetric) plus the
//! shear part `g_s = (L - s) x / (kGA L)` for `x <= s` (Timoshenko & Gere; the shear deflection
//! of a statically determinate beam is `V / kGA` integrated). Unknown support reactions follow
//! from `(I + G K_s) w = F g`. The supports at +-30 m make the ends irrelevant (the static
//! deflection decays by ~exp(-1.6 x) [x in m]).
//!
//! The interdependent interpolation element is exact statically, so the two agree to round-off;
//! the tolerance is 0.5 % against the Floquet static receptance (test at the end,
//! enabled when the Floquet receptance lands).

mod common;

use nalgebra::{DMatrix, DVector};
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::timedomain::simulation::static_deflection;
use trackdyn::track::Track;

fn reference_static(track: &Track, sleepers: usize, load_x: f64, response_x: f64) -> f64 {
    let ei = track.rail.bending_stiffness();
    let shear = track.rail.shear_stiffness();
    let spacing = track.sleeper_spacing();
    let half = ((sleepers - 1) / 2) as f64 * spacing;
    // Simply supported beam from -half - spacing to half + spacing.
    let origin = -half - spacing;
    let length = 2.0 * (half + spacing);
    let green = |x: f64, s: f64| {
        let (x, s) = (x - origin, s - origin);
        let (a, b) = if x <= s { (x, s) } else { (s, x) };
        let bending = (length - b) * a * (length * length - (length - b).powi(2) - a * a)
            / (6.0 * ei * length);
        let shear_part = shear.map_or(0.0, |kga| (length - b) * a / (kga * length));
        bending + shear_part
    };
    let k_s = track.support().static_stiffness();
    let xs: Vec<f64> = (0..sleepers).map(|j| -half + j as f64 * spacing).collect();
    let n = sleepers;
    let mut a = DMatrix::<f64>::identity(n, n);
    let mut rhs = DVector::<f64>::zeros(n);
    for i in 0..n {
        rhs[i] = green(xs[i], load_x);
        for j in 0..n {
            a[(i, j)] += green(xs[i], xs[j]) * k_s;
        }
    }
    let w = a.lu().solve(&rhs).unwrap();
    green(response_x, load_x)
        - (0..n)
            .map(|j| k_s * w[j] * green(response_x, xs[j]))
            .sum::<f64>()
}

fn fe_static(track: &Track, load_x: f64, response_x: f64) -> f64 {
    let mesh = Mesh::new(101, 10, track.sleeper_spacing()).unwrap();
    let model = TrackModel::new(track, mesh.clone(), AbsorbingZone::default()).unwrap();
    static_deflection(&model, &[(load_x, 1.0)], response_x).unwrap()
}

#[test]
fn static_deflection_above_sleeper_and_mid_span_matches_discrete_support_beam() {
    for track in [Track::paper_table1_timoshenko(), Track::paper_table1()] {
        for x in [0.0, 0.3, 0.12] {
            let fe = fe_static(&track, x, x);
            let reference = reference_static(&track, 101, x, x);
            let error = (fe - reference) / reference;
            println!(
                "{:?} x = {x}: FE {fe:.6e} m/N, reference {reference:.6e} m/N, {error:.1e}",
                track.rail.beam
            );
            assert!(error.abs() < 1e-8, "x = {x}: {error:e}");
        }
        // Transfer: load above the sleeper, response 1.5 m away.
        let fe = fe_static(&track, 0.0, 1.5);
        let reference = reference_static(&track, 101, 0.0, 1.5);
        assert!(
            ((fe - reference) / reference).abs() < 1e-6,
            "{fe} {reference}"
        );
    }
}

/// The check against the Floquet solver's static receptance (frequency 0), to 0.5 %.
#[test]
fn static_deflection_matches_floquet_static_receptance() {
    use trackdyn::floquet::Receptance;
    for track in [Track::paper_table1_timoshenko(), Track::paper_table1()] {
        let receptance = Receptance::new(&track.periodic_rail());
        for x in [0.0, 0.3] {
            let floquet = receptance.transfer(0.0, x, x).unwrap();
            let fe = fe_static(&track, x, x);
            let error = (fe - floquet.re) / floquet.re;
            println!("x = {x}: FE {fe:e}, Floquet {floquet}, relative {error:e}");
            assert!(error.abs() < 5e-3, "x = {x}: FE {fe:e}, Floquet {floquet}");
            assert!(floquet.im.abs() < 1e-9 * floquet.re.abs());
        }
    }
}

// Issue 20, item 2: `trackdyn static` includes the vehicles.

/// The track and run tables of `scenarios/dipped_joint_100kmh.toml` (its wheel: 900 kg
/// unsprung mass, static_load 98.1 kN, starting at x = -6 m), without its vehicle, contact,
/// irregularity and output tables; `two_rails` puts it on two rails (whole sleepers, 2.6 m
/// long for their roll inertia).
fn dipped_joint_track(two_rails: bool) -> String {
    let text = common::scenario_text("dipped_joint_100kmh.toml");
    let track = text.split("[[vehicle]]").next().unwrap().to_string();
    if two_rails {
        format!(
            "[track]\nrails = 2\n{}",
            common::replace(&track, "[sleeper]\n", "[sleeper]\nlength = 2.6\n")
        )
    } else {
        track
    }
}

/// `trackdyn static --json` of `text`, required to succeed.
fn static_json(text: &str) -> serde_json::Value {
    let o = common::cli::run(text, &["static"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    o.out_json().unwrap()
}

/// `static` of the scenario with its one wheel equals `static` of the same track under the
/// equivalent `[[load]]`: the same position (the wheel's start, x = -6 m) and force, the
/// static_load of 98.1 kN (docs/models/vehicle.md: `static_load` is the whole static wheel
/// load, the unsprung mass's weight included; on two rails it is per wheel, each wheel of
/// the wheelset on its rail, the load `rail = "both"`), on one and on two rails: every
/// displacement and force of the JSON to 1e-12 of its peak (round-off: the same solve of
/// the same load vector). The wheel's line of `loads` gives its position, rail and force.
#[test]
fn static_of_one_wheel_equals_static_of_its_static_load_on_one_and_two_rails() {
    let wheel = "[[vehicle]]\nkind = \"wheel\"\nunsprung_mass = 900.0\nstatic_load = 98.1e3\n\
                 speed = 27.7777778\nstart = -6.0\n[contact]\nmodel = \"hertz\"\n\
                 wheel_radius = 0.46\n";
    let load = "[[load]]\nkind = \"moving\"\nforce = 98.1e3\nspeed = 27.7777778\nstart = -6.0\n";
    for two_rails in [false, true] {
        let track = dipped_joint_track(two_rails);
        let with_wheel = static_json(&format!("{track}\n{wheel}"));
        let with_load = static_json(&format!("{track}\n{load}"));
        let mut fields = vec![
            "rail_displacement_m",
            "sleeper_displacement_m",
            "pad_force_n",
            "ballast_force_n",
        ];
        if two_rails {
            fields.extend([
                "right_rail_displacement_m",
                "right_pad_force_n",
                "sleeper_roll_rad",
            ]);
        }
        for field in fields {
            let a: Vec<f64> = serde_json::from_value(with_wheel[field].clone()).unwrap();
            let b: Vec<f64> = serde_json::from_value(with_load[field].clone()).unwrap();
            assert_eq!(a.len(), b.len(), "{field}");
            let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = a
                .iter()
                .zip(&b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            println!(
                "rails = {}: {field}: |wheel - load| {worst:.2e} of {peak:.4e}",
                1 + two_rails as usize
            );
            assert!(peak > 0.0, "{field}: nothing loaded");
            assert!(worst <= 1e-12 * peak, "{field}: {worst:e} of {peak:e}");
        }
        let loads = with_wheel["loads"].as_array().unwrap();
        let rails: &[&str] = if two_rails { &["left", "right"] } else { &[""] };
        assert_eq!(loads.len(), rails.len(), "{loads:?}");
        for (l, rail) in loads.iter().zip(rails) {
            assert_eq!(l["x_m"], -6.0, "{l}");
            assert!(
                (l["force_n"].as_f64().unwrap() / 98.1e3 - 1.0).abs() < 1e-12,
                "{l}"
            );
            if two_rails {
                assert_eq!(l["rail"], *rail, "{l}");
                assert_eq!(l["label"], format!("vehicle[0] wheel 1 {rail}"), "{l}");
            } else {
                assert!(l["rail"].is_null(), "{l}");
                assert_eq!(l["label"], "vehicle[0] wheel 1", "{l}");
            }
        }
        let load = &with_load["loads"][0];
        assert_eq!(load["label"], "load[0]");
        assert_eq!(load["force_n"], 98.1e3);
    }
}

/// The table of `static` says which loads it used, one line per wheel (position, rail,
/// force in kN), and the total is that of the wheels: a two-axle car of
/// `scenarios/car_iso3095_roughness.toml` on two rails (sleepers without roll) stands on
/// eight wheels.
#[test]
fn static_lists_the_wheels_it_loads_the_track_with() {
    let text = common::replace(
        &format!(
            "[track]\nrails = 2\n{}",
            common::scenario_text("car_iso3095_roughness.toml")
        ),
        "[sleeper]\n",
        "[sleeper]\nroll = false\n",
    );
    let o = common::cli::run(&text, &["static"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let doc = o.out_json().unwrap();
    let loads = doc["loads"].as_array().unwrap();
    assert_eq!(loads.len(), 8, "{loads:?}");
    let total: f64 = loads.iter().map(|l| l["force_n"].as_f64().unwrap()).sum();
    let ballast: f64 = serde_json::from_value::<Vec<f64>>(doc["ballast_force_n"].clone())
        .unwrap()
        .iter()
        .sum();
    println!("{total} N on the wheels, {ballast} N on the ballast");
    assert!((ballast / total - 1.0).abs() < 1e-9, "{ballast} {total}");
    let table = &o.stdout;
    println!("{table}");
    assert!(table.starts_with("loads used (8, at t = 0):\n"), "{table}");
    for l in loads {
        let line = format!(
            "  {} at x = {} m on the {} rail: {:.3} kN\n",
            l["label"].as_str().unwrap(),
            l["x_m"].as_f64().unwrap(),
            l["rail"].as_str().unwrap(),
            l["force_n"].as_f64().unwrap() * 1e-3
        );
        assert!(table.contains(&line), "{line:?} not in {table}");
    }
    assert!(
        table.contains(&format!("total load {:.3} kN (both rails)", total * 1e-3)),
        "{table}"
    );
}
