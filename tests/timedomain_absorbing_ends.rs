//! The absorbing end zones make the finite track behave like the infinite one near the load:
//! the impulse response at the load on the default mesh (scenarios/impulse_above_sleeper.toml,
//! 201 sleepers = 120 m, 18 m zones) differs from that of a track twice as long (401 sleepers)
//! by less than 1 % of its peak over the whole record (0.5 s, 25,000 steps) — the issue's
//! acceptance criterion. Whatever comes back from the ends of the short track arrives at the
//! load up to 60 m earlier than on the long one, so the difference measures the reflection.

mod common;

use std::path::Path;

use trackdyn::scenario::Scenario;

fn response_at_load(text: &str) -> Vec<f64> {
    let scenario = Scenario::from_str(text, Path::new("absorbing.toml")).unwrap();
    common::run(&scenario).rail_history(0)
}

/// Largest difference of the response at the load between the track of `text` and the same
/// track twice as long, relative to the peak; and the peak [m] and the time of that largest
/// difference [s] (the record is sampled every step of 2e-5 s).
fn reflection(text: &str) -> (f64, f64, f64) {
    let short = response_at_load(text);
    let long = response_at_load(&text.replace("sleepers = 201", "sleepers = 401"));
    assert_eq!(short.len(), long.len());
    let peak = long.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (at, worst) = short
        .iter()
        .zip(&long)
        .map(|(a, b)| (a - b).abs())
        .enumerate()
        .fold((0, 0.0f64), |m, (i, d)| if d > m.1 { (i, d) } else { m });
    (worst / peak, peak, at as f64 * 2.0e-5)
}

fn impulse_scenario() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_above_sleeper.toml");
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn impulse_response_at_the_load_differs_from_a_twice_longer_track_by_less_than_1_percent() {
    let (relative, peak, at) = reflection(&impulse_scenario());
    println!("Table 1 track: max difference {relative:.2e} of the peak {peak:.3e} m at t = {at} s");
    assert!(relative < 1e-2, "{relative:e}");
}

/// Measurement (not an acceptance criterion of the issue): the same comparison on the track
/// with every damper removed (rail, pads, ballast), so that only the absorbing zones stop the
/// waves; with plain free ends the reflections are total. Figures in benches/README.md.
#[test]
#[ignore = "measurement for benches/README.md"]
fn reflection_of_the_undamped_track() {
    for zone in [
        "absorbing_length = 0.0",
        "absorbing_length = 18.0",
        "absorbing_length = 30.0",
        "absorbing_length = 18.0\nabsorbing_mass_damping = 1000.0",
        "absorbing_length = 18.0\nabsorbing_mass_damping = 4000.0",
        "absorbing_length = 18.0\nabsorbing_stiffness_damping = 0.0",
    ] {
        let text = impulse_scenario()
            .replace("damping_per_length = 4.0e4", "damping_per_length = 0.0")
            .replace("damping = 6.3e4", "damping = 0.0")
            .replace("damping_per_length = 6.95e4", "damping_per_length = 0.0")
            .replace(
                "elements_per_span = 10 ",
                &format!("elements_per_span = 10\n{zone}\n#"),
            );
        let (relative, peak, at) = reflection(&text);
        println!(
            "undamped track, {zone:?}: max difference {relative:.2e} of the peak {peak:.3e} m at t = {at} s"
        );
    }
}
