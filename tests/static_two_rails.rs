//! Issue 8, item 4: `trackdyn static` on a two-rail track (`scenarios/moving_load_one_rail_80kmh.toml`,
//! the 100 kN wheel load of the left rail placed at x = 0, above the middle sleeper).
//!
//! - The loaded and the other rail's static deflection, the bounce and the roll equal the
//!   Floquet two-rail receptance at 0 Hz (the decomposition of `docs/models/two_rails.md`, infinite
//!   track) to 1e-9: the Hermite elements are the exact static solution between the supports, and
//!   the static deflection of the 120 m track has died out long before its ends, so only
//!   round-off remains (6e-15 to 3e-14 measured; the one-rail cross-check allows 0.5 %,
//!   `Tolerances::STATIC_RELATIVE`, for its shorter meshes).
//! - Equilibrium: the pads of both rails and the ballast each carry the whole load.
//! - The same load on both rails is the one-rail model (rails = 1 of the same track), to
//!   round-off, with no roll.

mod common;

use std::path::Path;

use trackdyn::floquet::{RailLoad, TrackReceptance};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::static_state::{static_state, StaticState};
use trackdyn::track::Rails;

const SCENARIO: &str = include_str!("../scenarios/moving_load_one_rail_80kmh.toml");
const FORCE: f64 = 1.0e5;

/// The scenario with the load starting at x = 0 (and a run short enough for it to stay on
/// the track).
fn at_the_middle() -> String {
    SCENARIO
        .replace("start = -30.0 ", "start = 0.0 ")
        .replace("duration = 2.5 ", "duration = 0.5 ")
}

fn scenario(rail: &str) -> Scenario {
    let text = at_the_middle().replace("rail = \"left\" ", &format!("rail = \"{rail}\" "));
    assert_ne!(text, SCENARIO);
    Scenario::from_str(&text, Path::new("static_two_rails.toml")).unwrap()
}

fn state(s: &Scenario) -> StaticState {
    static_state(&s.track, s.run.as_ref().unwrap()).unwrap()
}

fn at_zero(s: &StaticState, w: &[f64]) -> f64 {
    w[s.x_rail.iter().position(|x| x.abs() < 1e-9).unwrap()]
}

#[test]
fn static_two_rails_matches_the_floquet_two_rail_receptance_at_zero_hertz() {
    let s = scenario("left");
    let st = state(&s);
    let r = TrackReceptance::new(&s.track)
        .unwrap()
        .at(0.0, 0.0, 0.0, 0, RailLoad::Left)
        .unwrap();
    for (name, fe, floquet) in [
        (
            "loaded rail",
            at_zero(&st, &st.rail_displacement),
            FORCE * r.rail.re,
        ),
        (
            "other rail",
            at_zero(&st, &st.right_rail_displacement),
            FORCE * r.other_rail.unwrap().re,
        ),
        (
            "bounce",
            st.sleeper_displacement[100],
            FORCE * r.sleeper_bounce.unwrap().re,
        ),
        (
            "roll",
            st.sleeper_roll[100],
            FORCE * r.sleeper_roll.unwrap().re,
        ),
    ] {
        let rel = fe / floquet - 1.0;
        println!("{name}: FE {fe:.6e}, Floquet {floquet:.6e} ({rel:+.2e})");
        assert!(rel.abs() <= 1e-9, "{name}: {rel}");
    }
    assert_eq!(st.total_load, FORCE);
    let pads: f64 = st.pad_force.iter().chain(&st.right_pad_force).sum();
    let ballast: f64 = st.ballast_force.iter().sum();
    assert!((pads / FORCE - 1.0).abs() < 1e-9, "{pads}");
    assert!((ballast / FORCE - 1.0).abs() < 1e-9, "{ballast}");
}

#[test]
fn static_same_load_on_both_rails_equals_the_one_rail_model() {
    let s = scenario("both");
    let st = state(&s);
    let mut one = scenario("both");
    one.track.rails = Rails::One;
    for load in &mut one.run.as_mut().unwrap().loads {
        load.rail = trackdyn::fe::loads::LoadRail::Both;
    }
    let reference = state(&one);
    let peak = reference
        .rail_displacement
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    let worst = |a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            / peak
    };
    let diffs = [
        worst(&st.rail_displacement, &reference.rail_displacement),
        worst(&st.right_rail_displacement, &reference.rail_displacement),
        worst(&st.sleeper_displacement, &reference.sleeper_displacement),
    ];
    println!("relative to the peak: {diffs:?}");
    assert!(diffs.iter().all(|d| *d <= 1e-12), "{diffs:?}");
    assert!(st.sleeper_roll.iter().all(|t| t.abs() <= 1e-12 * peak));
    // The whole sleeper carries both rails' load: twice the one-rail (per-rail) ballast force.
    let ballast = worst(
        &st.ballast_force.iter().map(|f| 0.5 * f).collect::<Vec<_>>(),
        &reference.ballast_force,
    ) * peak
        / reference
            .ballast_force
            .iter()
            .fold(0.0f64, |m, f| m.max(f.abs()));
    assert!(ballast <= 1e-12, "{ballast}");
    assert_eq!(st.total_load, 2.0 * FORCE);
}

#[test]
fn static_command_writes_both_rails_of_a_two_rail_track() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("static_two_rails.toml");
    std::fs::write(&path, at_the_middle()).unwrap();
    let out = common::cli::run_args_in(
        dir.path(),
        &[
            "static",
            path.to_str().unwrap(),
            "--json",
            "--plot",
            "plots",
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(v["rails"], 2);
    let n = v["x_rail"].as_array().unwrap().len();
    assert_eq!(v["right_rail_displacement_m"].as_array().unwrap().len(), n);
    let s = v["x_sleeper"].as_array().unwrap().len();
    assert_eq!(v["right_pad_force_n"].as_array().unwrap().len(), s);
    assert_eq!(v["sleeper_roll_rad"].as_array().unwrap().len(), s);
    assert!(dir
        .path()
        .join("plots/static_two_rails_static.png")
        .exists());
}
