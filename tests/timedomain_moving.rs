//! A load moving slowly (1 m/s, far below the ~300 m/s critical speed of the track) is carried
//! quasi-statically: the rail deflection under it equals the static deflection for the load
//! standing at the same place (above a sleeper, at mid-span, anywhere between) within 1 %.
//! The run starts from the static solution, so there is no start-up transient.

mod common;

use trackdyn::fe::TrackModel;
use trackdyn::timedomain::simulation::static_deflection;
use trackdyn::timedomain::Simulation;

#[test]
fn load_moving_at_1_m_per_s_gives_the_static_deflection_under_it() {
    let scenario = common::parse(
        r#"
[mesh]
sleepers = 61
elements_per_span = 10
absorbing_length = 9.0
[time]
step = 1.0e-4
duration = 1.2
[[load]]
kind = "moving"
force = 1.0e5
speed = 1.0
start = -0.6
"#,
    )
    .unwrap();
    let spec = scenario.run.as_ref().unwrap();
    assert!(spec.time.start_from_static);
    let mut simulation = Simulation::new(&scenario.track, spec).unwrap();
    let model: TrackModel = simulation.model().clone();
    let load = spec.loads[0];
    let mut worst = 0.0f64;
    let mut checked = 0;
    for step in 1..=spec.step_count() {
        simulation.advance().unwrap();
        if step % 250 == 0 {
            let t = simulation.time();
            let x = load.position(t);
            let dynamic = simulation.rail_displacement_at(x).unwrap();
            let statics = static_deflection(&model, &[(x, load.force(t))], x).unwrap();
            worst = worst.max(((dynamic - statics) / statics).abs());
            checked += 1;
        }
    }
    println!("{checked} positions over two spans, max relative difference {worst:.2e}");
    assert!(checked >= 40);
    assert!(worst < 1e-2, "{worst:e}");
}

/// Several loads (a bogie: two axles 2.5 m apart) are superposed, and the run starts from the
/// static deflection under both: at t = 0 the rail deflection equals the sum of the static
/// deflections of each axle alone (linear superposition), and the first steps stay there.
#[test]
fn bogie_starts_from_the_superposed_static_deflection() {
    let scenario = common::parse(
        r#"
[mesh]
sleepers = 61
elements_per_span = 10
absorbing_length = 9.0
[time]
step = 5.0e-5
duration = 0.01
[[load]]
kind = "moving"
force = 1.0e5
speed = 50.0
start = -2.0
[[load]]
kind = "moving"
force = 0.8e5
speed = 50.0
start = 0.5
[output]
probes = [-2.0, -0.75, 0.5]
"#,
    )
    .unwrap();
    let spec = scenario.run.as_ref().unwrap();
    let simulation = Simulation::new(&scenario.track, spec).unwrap();
    for x in [-2.0, -0.75, 0.5] {
        let both = simulation.rail_displacement_at(x).unwrap();
        let first = simulation.static_deflection(&[(-2.0, 1.0e5)], x).unwrap();
        let second = simulation.static_deflection(&[(0.5, 0.8e5)], x).unwrap();
        assert!((both - first - second).abs() < 1e-9 * both.abs(), "x = {x}");
    }
    let rec = common::run(&scenario);
    assert_eq!(rec.load_force[0], vec![1.0e5, 0.8e5]);
    assert_eq!(rec.load_position[0], vec![-2.0, 0.5]);
    let end = rec.time.len() - 1;
    assert!((rec.load_position[end][0] - (-2.0 + 50.0 * 0.01)).abs() < 1e-12);
}
