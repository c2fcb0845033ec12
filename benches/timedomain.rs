//! Cost per Newmark time step of the impulse scenario (Table 1 Timoshenko track, 10 elements
//! per span, step 2e-5 s) at 101, 201, 401, 801 and 1601 sleepers, one thread, with the block
//! solver (and at 201 sleepers its portable scalar kernels and the faer reference); and the whole 25,000-step run at 201 sleepers
//! with probes recorded into a recorder that keeps nothing.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use trackdyn::newmark::SolverKind;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::{ProbeRow, RecordLayout, Recorder, RunSummary, Simulation, Snapshot};

fn scenario(sleepers: usize) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_above_sleeper.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("sleepers = 201", &format!("sleepers = {sleepers}"));
    Scenario::from_str(&text, &path).unwrap()
}

struct NullRecorder;

impl Recorder for NullRecorder {
    fn begin(&mut self, _: &RecordLayout) -> trackdyn::Result<()> {
        Ok(())
    }
    fn probe_row(&mut self, row: &ProbeRow<'_>) -> trackdyn::Result<()> {
        std::hint::black_box(row.rail_displacement);
        Ok(())
    }
    fn snapshot(&mut self, s: &Snapshot<'_>) -> trackdyn::Result<()> {
        std::hint::black_box(s.rail_displacement);
        Ok(())
    }
    fn finish(&mut self, _: &RunSummary) -> trackdyn::Result<()> {
        Ok(())
    }
}

fn per_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("newmark_step");
    group.throughput(Throughput::Elements(1));
    for (sleepers, solver, fma) in [
        (101, SolverKind::BlockChain, true),
        (201, SolverKind::BlockChain, true),
        (401, SolverKind::BlockChain, true),
        (801, SolverKind::BlockChain, true),
        (1601, SolverKind::BlockChain, true),
        (201, SolverKind::BlockChain, false),
        (201, SolverKind::FaerCholesky, true),
    ] {
        let s = scenario(sleepers);
        let mut simulation =
            Simulation::with_solver(&s.track, s.run.as_ref().unwrap(), solver).unwrap();
        simulation.set_fma(fma);
        let dofs = simulation.model().dof_count();
        let kernels = if fma { "" } else { "-scalar" };
        group.bench_function(
            format!("{solver:?}{kernels}/{sleepers}_sleepers/{dofs}_dofs"),
            |b| {
                b.iter(|| {
                    if simulation.step_index() >= 20_000 {
                        simulation.reset().unwrap();
                    }
                    simulation.advance().unwrap();
                })
            },
        );
    }
    group.finish();
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("impulse_run");
    group.sample_size(10);
    let s = scenario(201);
    let spec = s.run.as_ref().unwrap();
    group.bench_function("201_sleepers_25000_steps", |b| {
        b.iter_batched(
            || Simulation::new(&s.track, spec).unwrap(),
            |mut simulation| {
                simulation
                    .run(&mut NullRecorder, &mut |_, _| {}, &AtomicBool::new(false))
                    .unwrap()
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

criterion_group!(benches, per_step, whole_run);
criterion_main!(benches);
