//! The TWINS-type track of issue 7, item 1 (`scenarios/twins_track.toml`: UIC60 Timoshenko
//! rail with loss factor 0.02, pad 3e8 N/m with loss factor 0.25, 324 kg sleeper, ballast
//! 1e8 N/m with loss factor 1.0, whole-sleeper values): a loss factor of 1 is accepted, the
//! receptance above a sleeper has the issue's values (7.67e-9 m/N at 20 Hz, peaks near 76 Hz,
//! 9.2e-9 m/N, and 493 Hz, 4.3e-9 m/N, pinned-pinned anti-resonance near 1100 Hz), and the
//! track runs through receptance, bands, pad-study and decay-rate.

mod common;

use std::path::{Path, PathBuf};

use trackdyn::floquet::{self, Receptance};
use trackdyn::scenario::Scenario;
use trackdyn::track::Track;

fn file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/twins_track.toml")
}

fn twins() -> Track {
    Scenario::from_file(&file()).unwrap().track
}

/// |H| above a sleeper over `from..=to` in steps of `step` [Hz].
fn magnitudes(track: &Track, from: f64, to: f64, step: f64) -> (Vec<f64>, Vec<f64>) {
    let grid = floquet::frequency_grid(from, to, step).unwrap();
    let sweep = Receptance::new(&track.periodic_rail())
        .sweep(&grid, 0.0, 0.0)
        .unwrap();
    (grid, sweep.rail.iter().map(|h| h.norm()).collect())
}

fn extreme(grid: &[f64], values: &[f64], largest: bool) -> (f64, f64) {
    let pick = |a: f64, b: f64| if largest { a > b } else { a < b };
    let mut best = 0;
    for i in 1..values.len() {
        if pick(values[i], values[best]) {
            best = i;
        }
    }
    (grid[best], values[best])
}

/// The issue's values (two or three digits as given): 20 Hz within 0.5 %, the peaks within
/// 2 Hz and 1 %, the anti-resonance within 25 Hz of "near 1100 Hz". Measured: 7.668e-9 m/N,
/// 76.1 Hz 9.161e-9 m/N, 492.3 Hz 4.293e-9 m/N, 1102 Hz.
#[test]
fn twins_track_receptance_above_a_sleeper_matches_issue_7() {
    let track = twins();
    let h20 = Receptance::new(&track.periodic_rail())
        .point(20.0, 0.0)
        .unwrap()
        .norm();
    println!("20 Hz: {h20:.4e} m/N");
    assert!((h20 / 7.67e-9 - 1.0).abs() < 5e-3, "{h20:e}");
    let (g, m) = magnitudes(&track, 50.0, 120.0, 0.1);
    let (f, h) = extreme(&g, &m, true);
    println!("first peak: {f:.1} Hz, {h:.4e} m/N");
    assert!(
        (f - 76.0).abs() <= 2.0 && (h / 9.2e-9 - 1.0).abs() < 1e-2,
        "{f} {h:e}"
    );
    let (g, m) = magnitudes(&track, 400.0, 600.0, 0.1);
    let (f, h) = extreme(&g, &m, true);
    println!("second peak: {f:.1} Hz, {h:.4e} m/N");
    assert!(
        (f - 493.0).abs() <= 2.0 && (h / 4.3e-9 - 1.0).abs() < 1e-2,
        "{f} {h:e}"
    );
    let (g, m) = magnitudes(&track, 900.0, 1300.0, 0.5);
    let (f, h) = extreme(&g, &m, false);
    println!("anti-resonance: {f:.1} Hz, {h:.4e} m/N");
    assert!((f - 1100.0).abs() <= 25.0, "{f}");
}

/// The issue's values are those of half the sleeper and half its ballast per rail (the
/// one-rail model of whole-sleeper data): with the whole sleeper and ballast under the one
/// rail the 20 Hz receptance and the first peak's height are far off (its frequency hardly
/// moves: mass and stiffness double together).
#[test]
fn twins_values_are_per_rail_halves_of_the_whole_sleeper() {
    let mut whole = twins();
    whole.sleeper.mass *= 2.0;
    whole.ballast.stiffness *= 2.0;
    let h20 = Receptance::new(&whole.periodic_rail())
        .point(20.0, 0.0)
        .unwrap()
        .norm();
    assert!((h20 / 7.67e-9 - 1.0).abs() > 0.1, "{h20:e}");
    let (g, m) = magnitudes(&whole, 50.0, 200.0, 0.5);
    let (_, peak) = extreme(&g, &m, true);
    println!("whole sleeper per rail: 20 Hz {h20:.3e} m/N, first peak {peak:.3e} m/N");
    assert!((peak / 9.2e-9 - 1.0).abs() > 0.1, "{peak:e}");
}

/// The track runs through receptance, bands, pad-study and decay-rate (exit code 0, JSON).
#[test]
fn twins_track_runs_through_the_frequency_domain_commands() {
    for args in [
        vec!["receptance", "--from", "10", "--to", "2000", "--step", "10"],
        vec!["bands"],
        vec!["pad-study", "--from", "10", "--to", "500", "--step", "10"],
        vec!["decay-rate", "--third-octave"],
    ] {
        let v = common::cli::json(&args, &file());
        assert!(v.is_object(), "{args:?}");
    }
}
