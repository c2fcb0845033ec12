//! Cost per Newmark time step of a two-rail track (issue 8, "Done when": 201 sleepers, 10
//! elements per span) against the one-rail step on the same mesh: the hammer blow of
//! `scenarios/impulse_one_rail.toml` (Table 1 Timoshenko rails, whole sleepers that bounce and
//! roll, step 2e-5 s) with the fast family solver, the same track with one rail
//! (`impulse_above_sleeper.toml`'s model), and the faer reference on the full two-rail model.
//! The ratio two-rail / one-rail is printed at the end (target <= 2.2).

use std::path::Path;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trackdyn::newmark::SolverKind;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;

fn scenario(rails: usize) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_one_rail.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if rails == 1 {
        text = text
            .replace("rails = 2", "rails = 1")
            .replace("rail = \"left\"", "");
    }
    Scenario::from_str(&text, &path).unwrap()
}

fn simulation(rails: usize, solver: SolverKind) -> Simulation {
    let s = scenario(rails);
    Simulation::with_solver(&s.track, s.run.as_ref().unwrap(), solver).unwrap()
}

fn advance(simulation: &mut Simulation) {
    if simulation.step_index() >= 10_000 {
        simulation.reset().unwrap();
    }
    simulation.advance().unwrap();
}

fn per_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("two_rails_step");
    group.throughput(Throughput::Elements(1));
    for (rails, solver) in [
        (1, SolverKind::BlockChain),
        (2, SolverKind::BlockChain),
        (2, SolverKind::FaerCholesky),
    ] {
        let mut sim = simulation(rails, solver);
        let dofs = sim.model().dof_count();
        group.bench_function(
            format!("{rails}_rails/{solver:?}/201_sleepers/{dofs}_dofs"),
            |b| b.iter(|| advance(&mut sim)),
        );
    }
    group.finish();
    // The ratio on the same mesh, interleaved so that both see the same machine load.
    let (mut one, mut two) = (
        simulation(1, SolverKind::BlockChain),
        simulation(2, SolverKind::BlockChain),
    );
    let (mut t1, mut t2) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..15 {
        let start = Instant::now();
        for _ in 0..2000 {
            advance(&mut one);
        }
        t1 = t1.min(start.elapsed().as_secs_f64() / 2000.0);
        let start = Instant::now();
        for _ in 0..2000 {
            advance(&mut two);
        }
        t2 = t2.min(start.elapsed().as_secs_f64() / 2000.0);
    }
    println!(
        "two-rail step {:.1} us, one-rail step {:.1} us (best of 15 x 2000 steps): ratio {:.2} \
         (target <= 2.2)",
        1e6 * t2,
        1e6 * t1,
        t2 / t1
    );
}

criterion_group!(benches, per_step);
criterion_main!(benches);
