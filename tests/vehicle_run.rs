//! Vehicles in a run scenario: the `[[vehicle]]`, `[contact]`, `[[irregularity]]` and
//! `[[wheel_defect]]` tables drive the simulation through the contacts, the run starts from
//! the static equilibrium of vehicles and track, and the result file holds the `/vehicle`
//! datasets.

mod common;

use std::path::Path;

use trackdyn::output::hdf5_vehicle::read_vehicles;

/// A 900 kg wheel with a 98.1 kN static load (the worked examples of `docs/models/vehicle.md`) at
/// `speed` m/s.
fn wheel_run(speed: f64, duration: f64, extra: &str) -> String {
    format!(
        r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0

[time]
step = 5.0e-5
duration = {duration}

[[vehicle]]
kind = "wheel"
unsprung_mass = 900.0
static_load = 98.1e3
speed = {speed}
start = -3.0

[contact]
model = "hertz"
hertz_constant = 1.153e11

[output]
probes = [0.0]
{extra}"#
    )
}

/// A wheel rolling at 1 m/s on a smooth Euler-Bernoulli rail from the static start: its
/// contact force stays at the static load (the wheel follows the rail's deflection under it,
/// which varies by about 50 µm over half a bay: `m v^2 w''` is of order 1 N) and its
/// compression at the Hertz deflection `(P0 / C_H)^(2/3)` = 89.8 µm (docs/models/vehicle.md: 91 µm
/// at 100 kN). (On the Timoshenko rail the point compliance has a slope kink over every sleeper,
/// a property of a shear-deformable beam on point supports, which rings the wheel with some
/// 200 N at this speed: `tests/contact_timoshenko.rs`.)
#[test]
fn slow_wheel_keeps_its_static_load_and_the_hertz_deflection() {
    let text = format!(
        "{}\n{}",
        common::euler_track_tables(),
        wheel_run(1.0, 0.5, "")
    );
    let scenario =
        trackdyn::scenario::Scenario::from_str(&text, Path::new("slow_wheel.toml")).unwrap();
    let record = common::run(&scenario);
    let forces = record.contact_force_history(0);
    assert!(forces.len() > 100);
    let worst = forces
        .iter()
        .map(|f| (f / 98.1e3 - 1.0).abs())
        .fold(0.0, f64::max);
    println!("largest relative departure from the static load: {worst:.2e}");
    assert!(worst < 5e-5, "{worst:e}");
    let layout = record.vehicle_layout.as_ref().unwrap();
    assert_eq!(layout.static_wheel_load, vec![98.1e3]);
    // Compression from the recorded wheel and rail displacements: z - w + r.
    let hertz = (98.1e3f64 / 1.153e11).powf(2.0 / 3.0);
    for (z, w) in record
        .wheel_displacement
        .iter()
        .zip(&record.wheel_rail_displacement)
    {
        let delta = z[0] - w[0];
        assert!((delta / hertz - 1.0).abs() < 1e-4, "{delta:e} vs {hertz:e}");
    }
    // The wheel moved at its speed.
    let x = record.wheel_position_history(0);
    let t = &record.time;
    let last = x.len() - 1;
    assert!((x[last] - (-3.0 + t[last])).abs() < 1e-12);
}

/// With `start_from_static = false` the wheel starts at rest at zero displacement on an
/// undeflected rail: with no compression there is no force at t = 0, and it falls onto the
/// rail (the drop transient the static start avoids).
#[test]
fn without_the_static_start_the_wheel_drops_onto_the_rail() {
    let text = wheel_run(1.0, 0.02, "").replace(
        "duration = 0.02",
        "duration = 0.02\nstart_from_static = false",
    );
    let record = common::run(&common::parse(&text).unwrap());
    let forces = record.contact_force_history(0);
    assert_eq!(forces[0], 0.0);
    let peak = forces.iter().copied().fold(0.0, f64::max);
    // A mass dropped onto a spring with zero initial velocity overshoots to about twice
    // its static force.
    assert!(peak > 1.5 * 98.1e3, "{peak}");
}

/// `trackdyn run` of a wheel scenario writes the `/vehicle` datasets, one row per probe row,
/// with the static wheel load and the sleepers.
#[test]
fn run_writes_the_vehicle_datasets() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{}\n{}",
        common::track_tables(),
        wheel_run(10.0, 0.01, "every = 2\n")
    );
    let o = common::cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("wheel.h5"));
    assert_eq!(o.code, 0, "{}", o.stderr);
    let out = dir.path().join("wheel.h5");
    let run = trackdyn::output::hdf5::read_run(&out).unwrap();
    let v = read_vehicles(&out).unwrap().expect("a /vehicle group");
    assert_eq!(v.rows, run.time.len());
    assert_eq!(v.rows, 0.01f64.div_euclid(1e-4) as usize + 1);
    assert_eq!(v.wheels, vec!["vehicle[0] wheel 1".to_string()]);
    assert_eq!(v.static_wheel_load, vec![98.1e3]);
    assert_eq!(v.sleeper_x.len(), 41);
    assert!(v.in_contact.iter().all(|&c| c == 1));
    assert_eq!(v.dof_names, vec!["wheel 1".to_string()]);
    assert!(
        v.profile_x.is_empty(),
        "a smooth rail has no profile samples"
    );
    assert!(!Path::new(&dir.path().join("wheel.h5.tmp")).exists());
}
