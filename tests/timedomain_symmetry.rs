//! The mesh is symmetric about the middle sleeper (x = 0), so the response to a load at x = 0
//! is symmetric: the rail and sleeper histories at -x and +x are equal (to round-off, the
//! solver sweeps are not mirror images of each other), and the snapshots are even in x.

mod common;

#[test]
fn response_to_a_load_at_x_0_is_symmetric() {
    let scenario = common::parse(
        r#"
[mesh]
sleepers = 61
elements_per_span = 6
absorbing_length = 9.0
[time]
step = 2.0e-5
duration = 0.02
[[load]]
kind = "impulse"
shape = "gaussian"
peak = 1.0e4
duration = 6.0e-4
at = 0.0
[output]
probes = [-0.3, 0.3, -1.25, 1.25, -5.1, 5.1, -12.0, 12.0]
snapshots = [0.001, 0.005]
"#,
    )
    .unwrap();
    let rec = common::run(&scenario);
    let peak = rec
        .rail_history(0)
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak > 1e-7);
    let mut worst = 0.0f64;
    for pair in 0..4 {
        for row in 0..rec.time.len() {
            let (l, r) = (2 * pair, 2 * pair + 1);
            worst =
                worst.max((rec.rail_displacement[row][l] - rec.rail_displacement[row][r]).abs());
            worst = worst
                .max((rec.sleeper_displacement[row][l] - rec.sleeper_displacement[row][r]).abs());
            worst = worst.max((rec.rail_velocity[row][l] - rec.rail_velocity[row][r]).abs() * 1e-3);
        }
    }
    for snapshot in &rec.snapshot_rail {
        let n = snapshot.len();
        for i in 0..n {
            worst = worst.max((snapshot[i] - snapshot[n - 1 - i]).abs());
        }
    }
    println!("max asymmetry {worst:.2e} for a peak of {peak:.2e} m");
    assert!(worst < 1e-10 * peak, "{worst:e}");
}
