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
