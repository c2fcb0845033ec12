//! A time step with viscoelastic pads allocates nothing: a counting global allocator sees no
//! allocation during 2,000 steps of a moving-load run on the EVA pad of set A (4 Maxwell
//! branches per pad, `scenarios/pads/paper_table1_eva_pad.toml`) and on the fitted
//! fractional-Zener EVA pad, block solver and faer reference (allocations counted on the
//! stepping thread only).

use std::path::Path;

use trackdyn::newmark::SolverKind;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

const RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 2.0e-5
duration = 0.04
[[load]]
kind = "moving"
force = 1.0e5
speed = 80.0
start = -2.0
frequency = 100.0
[output]
probes = [0.0, 0.3]
"#;

#[test]
fn time_steps_with_maxwell_branches_allocate_nothing() {
    for file in [
        "paper_table1_eva_pad.toml",
        "paper_table1_eva_fractional_zener.toml",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/pads")
            .join(file);
        let text = std::fs::read_to_string(&path).unwrap() + RUN;
        let scenario = Scenario::from_str(&text, &path).unwrap();
        let spec = scenario.run.as_ref().unwrap();
        for solver in [SolverKind::BlockChain, SolverKind::FaerCholesky] {
            let mut simulation = Simulation::with_solver(&scenario.track, spec, solver).unwrap();
            assert!(!simulation.model().pad.series().branches.is_empty());
            let allocations = counting_alloc::step_allocations(&mut simulation, 2000, 0.3);
            assert_eq!(allocations, 0, "{file}, {solver:?}");
        }
    }
}

/// The EVA pad of set A with the studded pad's static curve (every pad linearised about its
/// static force under the moving load at t = 0: scaled branches and static offsets), and a
/// Hertz wheel on the set A pad (the contact step with the branches' history): no allocation
/// in 2,000 steps either.
#[test]
fn linearised_pads_and_a_wheel_on_maxwell_pads_allocate_nothing() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/pads/paper_table1_eva_pad.toml");
    let eva = std::fs::read_to_string(&path).unwrap();
    let curve = "\n[pad.preload]\nlaw = \"exponential\"\ntangent_stiffness = 2.667e7\n\
                 force_scale = 1.0e4\nreference = 2.0e4\nvalue = 2.0e4\n";
    let wheel = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 2.0e-5
duration = 0.04
[[vehicle]]
kind = "wheel"
unsprung_mass = 900.0
static_load = 98.1e3
speed = 30.0
start = -1.5
[contact]
model = "hertz"
hertz_constant = 1.153e11
[output]
probes = [0.0, 0.3]
"#;
    for (label, text) in [
        ("linearised EVA pads", format!("{eva}{curve}{RUN}")),
        ("wheel on EVA pads", format!("{eva}{wheel}")),
    ] {
        let scenario = Scenario::from_str(&text, &path).unwrap();
        let spec = scenario.run.as_ref().unwrap();
        let mut simulation = Simulation::new(&scenario.track, spec).unwrap();
        assert!(!simulation.model().pad.series().branches.is_empty());
        if label.starts_with("linearised") {
            assert!(simulation.pad_preload().is_some(), "{label}");
        } else {
            assert!(simulation.interaction().is_some(), "{label}");
        }
        let allocations = counting_alloc::step_allocations(&mut simulation, 2000, 0.3);
        assert_eq!(allocations, 0, "{label}");
    }
}
