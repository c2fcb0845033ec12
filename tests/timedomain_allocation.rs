//! Each time step allocates nothing: a counting global allocator sees no allocation during
//! 2,000 steps of a moving-load run (block solver and faer reference), probe sampling included.

mod common;

use trackdyn::newmark::SolverKind;
use trackdyn::timedomain::Simulation;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn time_steps_allocate_nothing() {
    let scenario = common::parse(
        r#"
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
"#,
    )
    .unwrap();
    let spec = scenario.run.as_ref().unwrap();
    for solver in [SolverKind::BlockChain, SolverKind::FaerCholesky] {
        let mut simulation = Simulation::with_solver(&scenario.track, spec, solver).unwrap();
        let allocations = counting_alloc::step_allocations(&mut simulation, 2000, 0.3);
        assert_eq!(allocations, 0, "{solver:?}: {} allocations", allocations);
    }
}
