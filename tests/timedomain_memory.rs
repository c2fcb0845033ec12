//! A linear run on the block solver holds the model's matrices only in their compact chain
//! form (32 bytes per DOF each): building the model, factoring, the static start, the initial
//! acceleration, stepping, resetting and static deflections never build the general sparse
//! form (about 104 bytes per DOF each, plus assembly triplets). The memory this saves on long
//! tracks is measured by `scripts/memory-per-dof.sh` (docs/performance.md).

mod common;

use std::sync::atomic::AtomicBool;

use trackdyn::newmark::SolverKind;
use trackdyn::timedomain::{MemoryRecorder, Simulation};

const RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 6
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 0.005
start_from_static = true
[[load]]
kind = "moving"
force = 1.0e5
speed = 20.0
start = -1.0
[output]
probes = [0.0, 0.3]
snapshots = [1.0e-3]
"#;

#[test]
fn a_linear_block_solver_run_never_builds_the_sparse_column_matrices() {
    let scenario = common::parse(RUN).unwrap();
    let spec = scenario.run.as_ref().unwrap();
    let mut simulation =
        Simulation::with_solver(&scenario.track, spec, SolverKind::BlockChain).unwrap();
    simulation
        .run(
            &mut MemoryRecorder::default(),
            &mut |_, _| {},
            &AtomicBool::new(false),
        )
        .unwrap();
    simulation.reset().unwrap();
    let statics = simulation.static_deflection(&[(0.0, 1.0e5)], 0.0).unwrap();
    assert!(statics > 0.0);
    let model = simulation.model();
    for (name, matrix) in [
        ("mass", &model.mass),
        ("damping", &model.damping),
        ("stiffness", &model.stiffness),
    ] {
        assert!(matrix.chain_form().is_some(), "{name}: no chain form");
        assert!(
            !matrix.has_csc(),
            "{name}: the sparse column form was built"
        );
    }
}

/// The sparse column form, built on demand from the chain form, is what the faer reference
/// solver factors: the reference run builds it (and the block run above does not).
#[test]
fn the_faer_reference_run_builds_the_sparse_column_form_on_demand() {
    let scenario = common::parse(RUN).unwrap();
    let spec = scenario.run.as_ref().unwrap();
    let simulation =
        Simulation::with_solver(&scenario.track, spec, SolverKind::FaerCholesky).unwrap();
    let model = simulation.model();
    assert!(model.mass.has_csc() && model.damping.has_csc() && model.stiffness.has_csc());
    assert_eq!(model.stiffness.nrows(), model.dof_count());
}
