//! `scenarios/harmonic_fig2.toml` takes its Fig. 2 snapshots (t0, t0 + T/8, t0 + T/4,
//! t0 + 3T/8) once the response is steady: the rail and sleeper shapes one period later are
//! the same, and half a period later they are reversed.

mod common;

use std::path::Path;

use trackdyn::scenario::Scenario;

#[test]
fn harmonic_fig2_snapshots_are_steady_state() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/harmonic_fig2.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let original = common::scenario_file("harmonic_fig2.toml");
    let times = original.run.as_ref().unwrap().output.snapshot_times.clone();
    let period = 1.0 / 200.0;
    assert_eq!(times.len(), 4);
    for (k, t) in times.iter().enumerate() {
        assert!((t - (times[0] + k as f64 * period / 8.0)).abs() < 1e-12);
    }
    // Add t0 + T/2 and t0 + T (the run ends at t0 + T).
    let text = text.replace(
        "snapshots = [0.08, 0.080625, 0.08125, 0.081875]",
        "snapshots = [0.08, 0.080625, 0.08125, 0.081875, 0.0825, 0.085]",
    );
    let scenario = Scenario::from_str(&text, &path).unwrap();
    let rec = common::run(&scenario);
    assert_eq!(rec.snapshot_time.len(), 6);
    let amplitude = rec.snapshot_rail[0]
        .iter()
        .chain(&rec.snapshot_rail[2])
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = |a: &[f64], b: &[f64], sign: f64| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - sign * y).abs()))
    };
    let period_later = diff(&rec.snapshot_rail[0], &rec.snapshot_rail[5], 1.0) / amplitude;
    let half_later = diff(&rec.snapshot_rail[0], &rec.snapshot_rail[4], -1.0) / amplitude;
    let sleepers = diff(&rec.snapshot_sleeper[0], &rec.snapshot_sleeper[5], 1.0) / amplitude;
    println!("one period later {period_later:.1e}, half a period later (reversed) {half_later:.1e}, sleepers {sleepers:.1e}");
    assert!(period_later < 1e-6 && half_later < 1e-6 && sleepers < 1e-6);
    // A propagating wave (200 Hz is in the first passing band): the shape at T/4 is not
    // the shape at 0 scaled, i.e. the motion is not a standing vibration.
    let dot: f64 = rec.snapshot_rail[0]
        .iter()
        .zip(&rec.snapshot_rail[2])
        .map(|(a, b)| a * b)
        .sum();
    let n0: f64 = rec.snapshot_rail[0].iter().map(|a| a * a).sum();
    let n2: f64 = rec.snapshot_rail[2].iter().map(|a| a * a).sum();
    assert!(dot.abs() < 0.9 * (n0 * n2).sqrt());
}
