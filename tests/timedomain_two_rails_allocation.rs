//! Each two-rail time step allocates nothing: a counting global allocator sees no allocation
//! during 2,000 steps of a moving-load run on two rails (family solver and faer reference),
//! probe sampling included, nor with the Maxwell EVA pad (set A) whose branch forces the
//! family coordinates carry. (A file of its own: the counter is global, and a second test
//! running beside it would be counted.)

mod common;

use trackdyn::newmark::SolverKind;
use trackdyn::timedomain::Simulation;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

/// The two-rail step (family solver: two chain products, the loads through `T^-T`, two chain
/// solves, the update in family coordinates; probes and `rail_displacement_at` by DOF) and the
/// faer reference on the full two-rail model allocate nothing either, probes included.
#[test]
fn two_rail_time_steps_allocate_nothing() {
    let text = format!(
        "[track]\nrails = 2\n{}\n{}",
        common::track_tables(),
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
rail = "left"
[output]
probes = [0.0, 0.3]
"#
    );
    let eva = format!(
        "[track]\nrails = 2\n{}\n{}",
        include_str!("../scenarios/pads/paper_table1_eva_pad.toml"),
        &text[text.find("[mesh]").unwrap()..]
    );
    let parse = |t: &str| {
        trackdyn::scenario::Scenario::from_str(t, std::path::Path::new("test.toml")).unwrap()
    };
    let (scenario, eva) = (parse(&text), parse(&eva));
    for (scenario, solver) in [
        (&scenario, SolverKind::BlockChain),
        (&scenario, SolverKind::FaerCholesky),
        (&eva, SolverKind::BlockChain),
    ] {
        let spec = scenario.run.as_ref().unwrap();
        let mut simulation = Simulation::with_solver(&scenario.track, spec, solver).unwrap();
        let allocations = counting_alloc::step_allocations(&mut simulation, 2000, 0.3);
        assert_eq!(allocations, 0, "{solver:?}: allocations during the steps");
    }
}
