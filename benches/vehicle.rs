//! Cost per time step of vehicles on the 201-sleeper track (Table 1 Timoshenko track, 10
//! elements per span, step 2e-5 s, the track of `scenarios/wheel_corrugation.toml`) against the
//! plain step of a moving constant force at the same speed: one wheel with Hertz contact on
//! corrugation, and a four-wheel car (the Manchester benchmark vehicle per rail) on the smooth
//! rail. Issue 12: at most 1.3 x and 1.6 x the plain step.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;

fn corrugation() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/wheel_corrugation.toml"),
    )
    .unwrap()
}

/// The track and run tables of the corrugation scenario, with the vehicle tables replaced by
/// `vehicles` (the text from `[[vehicle]]` on).
fn scenario(vehicles: &str) -> Scenario {
    let text = corrugation();
    let head = text.split("[[vehicle]]").next().unwrap();
    let text = format!("{head}\n{vehicles}\n[output]\nprobes = [0.0]\n");
    Scenario::from_str(&text, Path::new("bench.toml")).unwrap()
}

const SPEED: &str = "27.7777778";

fn plain() -> Scenario {
    scenario(&format!(
        "[[load]]\nkind = \"moving\"\nforce = 98.1e3\nspeed = {SPEED}\nstart = -26.0\n"
    ))
}

fn wheel() -> Scenario {
    scenario(&format!(
        "[[vehicle]]\nkind = \"wheel\"\nunsprung_mass = 900.0\nstatic_load = 98.1e3\n\
         speed = {SPEED}\nstart = -26.0\n[contact]\nmodel = \"hertz\"\nwheel_radius = 0.46\n\
         [[irregularity]]\nkind = \"sinusoid\"\nwavelength = 0.05\namplitude = 30e-6\n\
         from = -20.0\nto = 0.0\n"
    ))
}

fn car() -> Scenario {
    scenario(&format!(
        "[[vehicle]]\nkind = \"car\"\nbody_mass = 16000.0\nbody_pitch_inertia = 0.985e6\n\
         bogie_mass = 1307.5\nbogie_pitch_inertia = 738.0\nunsprung_mass = 906.5\n\
         primary_stiffness = 1.2e6\nprimary_damping = 4.0e3\nsecondary_stiffness = 4.3e5\n\
         secondary_damping = 2.0e4\nbogie_spacing = 19.0\nwheelbase = 2.5\n\
         speed = {SPEED}\nstart = -5.0\n[contact]\nmodel = \"hertz\"\nwheel_radius = 0.46\n"
    ))
}

fn per_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("vehicle_step");
    group.throughput(Throughput::Elements(1));
    for (name, s) in [
        ("plain_moving_load", plain()),
        ("hertz_wheel_on_corrugation", wheel()),
        ("four_wheel_car", car()),
    ] {
        let mut simulation = Simulation::new(&s.track, s.run.as_ref().unwrap()).unwrap();
        group.bench_function(format!("201_sleepers/{name}"), |b| {
            b.iter(|| {
                // 0.4 s of travel (11 m) before starting again.
                if simulation.step_index() >= 20_000 {
                    simulation.reset().unwrap();
                }
                simulation.advance().unwrap();
            })
        });
    }
    group.finish();
}

criterion_group!(benches, per_step);
criterion_main!(benches);
