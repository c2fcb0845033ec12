//! Vehicles on a two-rail track: every wheel of the per-rail half vehicle becomes a wheelset
//! with a wheel on each rail (bounce and roll), the body and bogies carry both halves
//! (`VehicleModel::on_two_rails`), each wheel's contact on its own rail.
//!
//! - A symmetric car on equal rails with the same irregularity on both equals the one-rail
//!   half vehicle on the one-rail track (the symmetric family of the two-rail track is the
//!   one-rail model, `docs/models/two_rails.md`), to round-off: contact forces, wheel and body
//!   DOFs.
//! - An antisymmetric irregularity (`+r` on the left rail, `-r` on the right) with a linear
//!   contact (the system is then linear) excites only roll: the left and right force
//!   variations are opposite, the wheelsets' bounce and the body's and bogies' DOFs stay at
//!   their static values.
//! - An irregularity on the left rail only is the sum of the symmetric half (`r / 2` on both)
//!   and the antisymmetric half (`+-r / 2`), linear superposition of the three runs.

mod common;

use std::path::Path;

use trackdyn::scenario::Scenario;
use trackdyn::timedomain::MemoryRecorder;

fn run(track: &str, run_tables: &str) -> MemoryRecorder {
    let text = format!("{}\n{}", common::scenario_text(track), run_tables);
    let scenario = Scenario::from_str(&text, Path::new("two_rail_car.toml")).unwrap();
    common::run(&scenario)
}

const LINEAR: &str = "[contact]\nmodel = \"linear\"\nstiffness = 1.5e9\ntension = true";

/// 50 µm at 0.5 m (60 Hz at 30 m/s), Hertz contact: the contact is kept. Measured: 2.6e-9 of
/// the peak force, 3.0e-9 of the largest vehicle DOF (the body's 0.22 m static deflection).
/// That is the round-off floor of the vehicles' Newmark integration in total displacements:
/// each step solves for `z` of 0.22 m through `a0 M z` (`a0 = 4 / dt^2`), an error of order
/// `eps |z|` per step that the acceleration update turns into a drift growing like `t^2`
/// (`eps |z| (t / dt)^2 / 2` = 1.4e-10 m after the 2400 steps here); the two runs round
/// differently. It follows the static deflection: the antisymmetric case below leaves the body
/// 8.6e-10 m off the smooth run, and 2.4e-12 m with a 10 times stiffer suspension (0.022 m). (With 0.2 mm the wheels lose contact and land again, and every landing
/// amplifies it: 2.6e-8 of the peak force.)
#[test]
fn symmetric_car_on_two_rails_equals_the_half_car_on_one_rail() {
    let one = run(
        "paper_table1.toml",
        &common::short_car_run(common::HERTZ, &common::sinusoid(5e-5, "")),
    );
    let two = run(
        "paper_table1_two_rails.toml",
        &common::short_car_run(common::HERTZ, &common::sinusoid(5e-5, "")),
    );
    let layout = two.vehicle_layout.as_ref().unwrap();
    assert_eq!(layout.wheel_labels.len(), 8);
    assert_eq!(layout.wheel_labels[0], "vehicle[0] wheel 1 left");
    assert_eq!(layout.wheel_labels[1], "vehicle[0] wheel 1 right");
    common::assert_symmetric_car_equals_half_car(&one, &two, 1e-8);
}

/// Largest change from `base` over the run: (of the DOFs `dofs` of the vehicle, of the
/// wheelsets' bounce `(z_l + z_r) / 2`, of their `(z_l - z_r) / 2`, of a wheel force, of the
/// sum of a wheelset's two forces).
fn changes(run: &MemoryRecorder, base: &MemoryRecorder) -> [f64; 5] {
    let mut out = [0.0f64; 5];
    for i in 0..run.contact_force.len() {
        let (z, z0) = (&run.vehicle_displacement[i], &base.vehicle_displacement[i]);
        let (f, f0) = (&run.contact_force[i], &base.contact_force[i]);
        for j in 0..6 {
            out[0] = out[0].max((z[j] - z0[j]).abs());
        }
        for k in 0..4 {
            let (l, r) = (z[6 + k] - z0[6 + k], z[10 + k] - z0[10 + k]);
            out[1] = out[1].max((0.5 * (l + r)).abs());
            out[2] = out[2].max((0.5 * (l - r)).abs());
            let (dl, dr) = (f[2 * k] - f0[2 * k], f[2 * k + 1] - f0[2 * k + 1]);
            out[3] = out[3].max(dl.abs()).max(dr.abs());
            out[4] = out[4].max((dl + dr).abs());
        }
    }
    out
}

/// Linear contact (with tension, so that the system is linear), 0.2 mm at 0.5 m. Changes
/// from the smooth-rail run (which has the symmetric sleeper-passing response and the start
/// from the standing car's static state). Measured: the antisymmetric run's wheelset bounce
/// 1.8e-9 of the symmetric run's, the sum of a wheelset's two forces 2.6e-9 of the symmetric
/// run's, the body's and bogies' change 8.6e-10 m, 3.9e-9 of the body's static deflection
/// (the round-off floor of the vehicle's integration, see the symmetric test); the symmetric
/// run's roll 8e-13 of its bounce; the superposition 2.1e-9 of the peak force.
#[test]
fn antisymmetric_irregularity_excites_only_roll_and_one_rail_is_the_sum_of_both_halves() {
    let a = 2e-4;
    let track = "paper_table1_two_rails.toml";
    let pair = |left: f64, right: f64| {
        format!(
            "{}{}",
            common::sinusoid(left, "rail = \"left\""),
            common::sinusoid(right, "rail = \"right\"")
        )
    };
    let smooth = run(track, &common::short_car_run(LINEAR, ""));
    let antisymmetric = run(track, &common::short_car_run(LINEAR, &pair(a, -a)));
    let symmetric = run(
        track,
        &common::short_car_run(LINEAR, &common::sinusoid(a, "")),
    );
    let [body, bounce, roll, variation, sum] = changes(&antisymmetric, &smooth);
    let [body_s, bounce_s, roll_s, _, sum_s] = changes(&symmetric, &smooth);
    println!(
        "antisymmetric {a} m: wheels' (z_l - z_r) / 2 up to {roll:.3e} m, wheelsets' bounce \
         {bounce:.2e} m, body and bogies {body:.2e} m; force change {variation:.1} N, left + \
         right {sum:.2e} N; symmetric: bounce {bounce_s:.3e} m, body {body_s:.3e} m, roll \
         {roll_s:.2e} m, left + right {sum_s:.1} N"
    );
    assert!(roll > 1e-5 && variation > 1e3, "{roll:e} {variation}");
    assert!(bounce < 1e-8 * bounce_s, "{bounce:e}");
    assert!(sum < 1e-8 * sum_s, "{sum:e}");
    let static_body = smooth.vehicle_displacement[0][0].abs();
    assert!(body < 1e-8 * static_body, "{body:e} vs {static_body:e}");
    assert!(roll_s < 1e-8 * bounce_s, "{roll_s:e}");
    // The left rail only = (a/2 both) + (+-a/2) - smooth (each of those a linear run).
    let left = run(
        track,
        &common::short_car_run(LINEAR, &common::sinusoid(a, "rail = \"left\"")),
    );
    let half_s = run(
        track,
        &common::short_car_run(LINEAR, &common::sinusoid(0.5 * a, "")),
    );
    let half_a = run(
        track,
        &common::short_car_run(LINEAR, &pair(0.5 * a, -0.5 * a)),
    );
    let (mut worst, mut left_right) = (0.0f64, 0.0f64);
    for i in 0..left.contact_force.len() {
        for j in 0..8 {
            let sum = half_s.contact_force[i][j] + half_a.contact_force[i][j]
                - smooth.contact_force[i][j];
            worst = worst.max((left.contact_force[i][j] - sum).abs());
        }
        for k in 0..4 {
            let f = &left.contact_force[i];
            left_right = left_right.max((f[2 * k] - f[2 * k + 1]).abs());
        }
    }
    let scale = common::peak(&left.contact_force);
    println!(
        "left rail only: superposition error {worst:.2e} N ({:.1e} of {:.1} kN); left - right \
         up to {left_right:.1} N",
        worst / scale,
        scale / 1e3
    );
    assert!(left_right > 1e3);
    assert!(worst < 1e-8 * scale);
}

/// On two rails the result holds each rail's surface: an irregularity on the right rail only
/// leaves the left rail's profile (`/vehicle/profile`) smooth and samples the right rail's
/// (`/vehicle/profile_right`) as the irregularity gives it (`r = a sin(2 pi x / wavelength)`
/// over its range, the closed form of the sinusoid), through the HDF5 file and back; one rail
/// has no right profile.
#[test]
fn two_rail_results_hold_the_profile_of_each_rail() {
    use std::sync::atomic::AtomicBool;
    use trackdyn::output::hdf5::Hdf5Recorder;
    use trackdyn::output::hdf5_vehicle::read_vehicles;
    use trackdyn::timedomain::Simulation;

    let a = 5e-5;
    let text = format!(
        "{}\n{}",
        common::scenario_text("paper_table1_two_rails.toml"),
        common::short_car_run(common::HERTZ, &common::sinusoid(a, "rail = \"right\""))
    )
    .replace("duration = 0.12", "duration = 0.002");
    let scenario = Scenario::from_str(&text, Path::new("right_rail.toml")).unwrap();
    let mut simulation = Simulation::new(&scenario.track, scenario.run.as_ref().unwrap()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("right.h5");
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    simulation
        .run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
    let data = read_vehicles(&path).unwrap().unwrap();
    assert!(data.profile_r.is_empty(), "the left rail is smooth");
    let (x, r) = data
        .right_profile
        .expect("a two-rail file has the right rail's profile");
    assert!(x.len() > 100 && x.len() == r.len());
    let mut worst = 0.0f64;
    for (x, r) in x.iter().zip(&r) {
        let expected = if (-6.0..=12.0).contains(x) {
            a * (2.0 * std::f64::consts::PI * x / 0.5).sin()
        } else {
            0.0
        };
        worst = worst.max((r - expected).abs());
    }
    println!(
        "{} samples of the right rail, largest deviation {worst:.1e} m",
        x.len()
    );
    assert!(worst < 1e-12 * a, "{worst:e}");
    let one = common::scenario_text("paper_table1.toml");
    let text = format!(
        "{one}\n{}",
        common::short_car_run(common::HERTZ, &common::sinusoid(a, ""))
    )
    .replace("duration = 0.12", "duration = 0.002");
    let scenario = Scenario::from_str(&text, Path::new("one_rail.toml")).unwrap();
    let simulation = Simulation::new(&scenario.track, scenario.run.as_ref().unwrap()).unwrap();
    assert!(simulation.vehicle_layout().unwrap().right_profile.is_none());
}
