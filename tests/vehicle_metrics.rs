//! Vehicle results as first-class results (issue 20, item 4): the run summary's wheel
//! extremes and loss of contact equal what the contact forces were at every step, `trackdyn
//! run` prints them per wheel (and says `static_load` is per wheel), and the sweep metrics
//! `max_contact_force`, `min_contact_force`, `max_contact_force_range`, `p1_force`,
//! `p2_force` and `max_sleeper_force` equal the extremes read back from each run's result file.
//!
//! The runs are `scenarios/dipped_joint_100kmh.toml` shortened: the wheel starts 1 m before the
//! joint (x = 0) and runs 0.08 s, past the joint, its loss of contact and landing.

mod common;

use std::path::{Path, PathBuf};

use common::replace;
use common::sweeps::{root, trackdyn_ok};
use trackdyn::output::envelope_plot::read_envelopes;
use trackdyn::output::hdf5::read_probes;
use trackdyn::output::hdf5_vehicle::read_vehicles;

/// The shipped dipped-joint scenario with the wheel at `start` [m], for 0.08 s, every step
/// recorded, written to `dir/NAME.toml` with its result file `dir/NAME.h5`.
fn dipped_joint(dir: &Path, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/dipped_joint_100kmh.toml")).unwrap();
    let t = replace(&text, "start = -6.0 ", "start = -1.0 ");
    let t = replace(&t, "duration = 0.3 ", "duration = 0.08 ");
    let t = replace(&t, "every = 2 ", "every = 1 ");
    let t = replace(
        &t,
        "file = \"dipped_joint_100kmh.h5\"",
        &format!("file = \"{name}.h5\""),
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, t).unwrap();
    path
}

/// Largest and smallest of `values`.
fn max_min(values: &[f64]) -> (f64, f64) {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    (max, min)
}

/// The run summary's wheel (every step recorded here) is the recorded contact force's
/// extremes, exactly, and its loss of contact the number of rows without contact.
#[test]
fn run_summary_wheel_extremes_are_the_contact_forces_of_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let path = dipped_joint(dir.path(), "joint");
    let scenario = trackdyn::scenario::Scenario::from_file(&path).unwrap();
    let record = common::run(&scenario);
    let summary = record.summary.as_ref().unwrap();
    assert_eq!(summary.wheels.len(), 1);
    let wheel = &summary.wheels[0];
    let force = record.contact_force_history(0);
    assert_eq!(force.len(), summary.steps + 1, "every step is recorded");
    let (max, min) = max_min(&force);
    assert_eq!(wheel.max_contact_force.to_bits(), max.to_bits());
    assert_eq!(wheel.min_contact_force.to_bits(), min.to_bits());
    let lost = force.iter().filter(|f| **f <= 0.0).count();
    println!(
        "{}: {:.1} to {:.1} kN, contact lost at {lost} steps",
        wheel.label,
        min * 1e-3,
        max * 1e-3
    );
    // The shipped scenario's docs: the wheel loses contact after the joint (12.6 ms at 100 km/h).
    assert!(lost > 100, "{lost}");
    assert_eq!(min, 0.0);
    assert_eq!(wheel.contact_lost_steps, lost);
    assert_eq!(wheel.contact_lost_time, lost as f64 * 2e-5);
    assert_eq!((wheel.rail, wheel.static_load), (None, 98.1e3));
    assert_eq!(wheel.label, "vehicle[0] wheel 1");
}

/// `trackdyn run` prints a line per wheel after its summary line: the contact force range of
/// the result file in kN and the steps without contact, and that static_load is per wheel.
#[test]
fn run_prints_each_wheels_contact_force_and_loss_of_contact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dipped_joint(dir.path(), "joint");
    let file = dir.path().join("joint.h5");
    let said = trackdyn_ok(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        file.to_str().unwrap(),
        "--quiet",
    ]);
    let v = read_vehicles(&file).unwrap().unwrap();
    let (max, min) = max_min(&v.contact_force);
    let lost = v.in_contact.iter().filter(|c| **c == 0).count();
    let expected = format!(
        "vehicle[0] wheel 1: contact force {:.1} to {:.1} kN (static 98.1 kN), contact lost at \
         {lost} step(s), {:.3} ms",
        min * 1e-3,
        max * 1e-3,
        lost as f64 * 2e-5 * 1e3
    );
    assert!(said.contains(&expected), "{said}\nexpected: {expected}");
    assert!(
        said.contains("static_load and unsprung_mass are per wheel"),
        "{said}"
    );
}

/// A sweep's vehicle and sleeper metrics equal the extremes computed here from each run's
/// result file (its `/vehicle` group, `/envelopes` and row times), bit for bit.
#[test]
fn sweep_vehicle_metrics_equal_the_extremes_of_the_result_files() {
    let dir = tempfile::tempdir().unwrap();
    let base = dipped_joint(dir.path(), "base");
    let metrics = [
        "max_contact_force",
        "min_contact_force",
        "max_contact_force_range",
        "p1_force",
        "p2_force",
        "max_sleeper_force",
        "max_contact_force@1",
        "max_sleeper_force@0.6",
    ];
    let sweep = format!(
        "[sweep]\nbase = {:?}\ncommand = \"run\"\nmetrics = {metrics:?}\n\n\
         [sweep.parameters]\n\"vehicle.0.speed\" = [20.0, 27.7777778]\n",
        base.display().to_string()
    );
    let sweep_file = dir.path().join("sweep.toml");
    std::fs::write(&sweep_file, sweep).unwrap();
    let out = dir.path().join("out");
    trackdyn_ok(&[
        "sweep",
        sweep_file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let summary = hdf5::File::open(out.join("summary.h5")).unwrap();
    let column = |name: &str| -> Vec<f64> {
        summary
            .dataset(&format!("metrics/{name}"))
            .unwrap()
            .read_raw()
            .unwrap()
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "h5"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 2);
    for (run, file) in files.iter().enumerate() {
        let v = read_vehicles(file).unwrap().unwrap();
        let time = read_probes(file).unwrap().time;
        let force = &v.contact_force;
        let position = &v.position;
        assert_eq!(v.wheels.len(), 1);
        assert_eq!((force.len(), time.len()), (v.rows, v.rows));
        let (max, min) = max_min(force);
        // The windows of the metrics' docs, from the joint at x = 0 of the scenario.
        let at = position.iter().position(|&x| x >= 0.0).unwrap();
        let window = |from: f64, to: f64| {
            let picked: Vec<f64> = (at..v.rows)
                .filter(|&i| {
                    let dt = time[i] - time[at];
                    dt <= to && (dt > from || (from == 0.0 && dt >= 0.0))
                })
                .map(|i| force[i])
                .collect();
            max_min(&picked).0
        };
        let (p1, p2) = (window(0.0, 1e-3), window(1e-3, 10e-3));
        let e = read_envelopes(file).unwrap().unwrap();
        let ballast: Vec<f64> = e
            .envelope("ballast_force_max")
            .iter()
            .chain(e.envelope("ballast_force_min"))
            .map(|f| f.abs())
            .collect();
        let sleeper = e.x.iter().position(|&x| (x - 0.6).abs() < 1e-9).unwrap();
        let at_sleeper = e.envelope("ballast_force_max")[sleeper]
            .abs()
            .max(e.envelope("ballast_force_min")[sleeper].abs());
        println!(
            "run {run}: contact force {:.1} to {:.1} kN, P1 {:.1} kN, P2 {:.1} kN, sleeper {:.1} kN",
            min * 1e-3,
            max * 1e-3,
            p1 * 1e-3,
            p2 * 1e-3,
            max_min(&ballast).0 * 1e-3
        );
        for (name, expected) in [
            ("max_contact_force", max),
            ("min_contact_force", min),
            ("max_contact_force_range", max - min),
            ("p1_force", p1),
            ("p2_force", p2),
            ("max_sleeper_force", max_min(&ballast).0),
            ("max_contact_force@1", max),
            ("max_sleeper_force@0.6", at_sleeper),
        ] {
            let got = column(name)[run];
            assert_eq!(
                got.to_bits(),
                expected.to_bits(),
                "run {run} {name}: {got} vs {expected}"
            );
        }
        // The dip loads the wheel above its static load in both windows.
        assert!(p1 > 98.1e3 && p2 > 98.1e3, "{p1} {p2}");
    }
}

/// A wheel metric of a run without vehicles, a wheel the run does not have, and P1 without a
/// dipped joint are refused naming the metric.
#[test]
fn vehicle_metrics_without_what_they_need_are_refused() {
    use trackdyn::sweep::metrics::{Metric, MetricKind};
    for bad in ["max_contact_force@0", "max_contact_force@1.5", "p1_force@x"] {
        let e = Metric::parse(bad, MetricKind::TimeDomain)
            .unwrap_err()
            .to_string();
        assert!(e.contains(bad), "{e}");
    }
    let m = Metric::parse("max_contact_force@2", MetricKind::TimeDomain).unwrap();
    let e = m
        .wheel_index(&["vehicle[0] wheel 1".to_string()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no wheel 2") && e.contains("1 = vehicle[0] wheel 1"),
        "{e}"
    );
}
