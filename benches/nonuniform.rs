//! Cost per time step of a track with 5 hanging sleepers (their ballast unilateral contacts
//! with gaps, solved in every step by the local-nonlinearity mechanism: trial step, selected
//! inverse of `K_eff` at the 5 sleeper DOFs, Newton on 5 forces, correction) against the
//! linear step of the same track (issue 11: at most 1.3 times). Table 1 Timoshenko track of
//! `scenarios/impulse_above_sleeper.toml` (201 sleepers, 10 elements per span, step 2e-5 s),
//! one thread, a 100 kN load moving at 80 km/h over the hanging sleepers (their contacts close
//! and open).

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trackdyn::fe::assemble::TrackModel;
use trackdyn::fe::loads::consistent_load;
use trackdyn::irregularity::RailProfile;
use trackdyn::newmark::{LoadVector, Newmark, SolverKind};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::interaction::Interaction;
use trackdyn::timedomain::static_state::hanging_supports;

const HANGING: [usize; 5] = [98, 99, 100, 101, 102];
const GAPS: [f64; 5] = [0.2e-3, 0.1e-3, 0.3e-3, 0.1e-3, 0.2e-3];
const SPEED: f64 = 22.222;
const RESET: usize = 5_000;

/// The track model, and with `hanging` the 5 sleepers' ballast taken out and returned as
/// unilateral contacts.
fn model(
    hanging: bool,
) -> (
    TrackModel,
    trackdyn::newmark::NewmarkParameters,
    Vec<trackdyn::timedomain::interaction::SupportSetup>,
) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_above_sleeper.toml");
    let s = Scenario::from_file(&path).unwrap();
    let spec = s.run.as_ref().unwrap();
    let mesh = spec.mesh(&s.track).unwrap();
    let mut model = TrackModel::new(&s.track, mesh.clone(), spec.mesh.absorbing).unwrap();
    let supports = if hanging {
        let list: Vec<(usize, f64)> = HANGING.iter().copied().zip(GAPS).collect();
        hanging_supports(&mut model, &list).unwrap()
    } else {
        Vec::new()
    };
    (model, spec.time.newmark(), supports)
}

fn add_load(model: &TrackModel, t: f64, f: &mut LoadVector<'_>) {
    let x = -1.5 + SPEED * (t % (RESET as f64 * 2e-5));
    let (dofs, w) = consistent_load(&model.mesh, &model.section, x).unwrap();
    for k in 0..4 {
        f.add(dofs[k], 1.0e5 * w[k]);
    }
}

fn per_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("nonuniform_step");
    group.throughput(Throughput::Elements(1));
    {
        let (model, p, _) = model(false);
        let mut newmark = Newmark::new(
            &model.mass,
            &model.damping,
            &model.stiffness,
            p,
            SolverKind::BlockChain,
            Some(&model.mesh),
        )
        .unwrap();
        let mut k = 0usize;
        group.bench_function("linear/201_sleepers", |b| {
            b.iter(|| {
                k += 1;
                let t = k as f64 * p.time_step;
                newmark.step(|f| add_load(&model, t, f));
            })
        });
    }
    {
        let (model, p, supports) = model(true);
        let mut newmark = Newmark::new(
            &model.mass,
            &model.damping,
            &model.stiffness,
            p,
            SolverKind::BlockChain,
            Some(&model.mesh),
        )
        .unwrap();
        let mut interaction =
            Interaction::new(&model, p, &[], &supports, RailProfile::default()).unwrap();
        let n = model.dof_count();
        let (u, f) = interaction.start(&model, &vec![0.0; n], false).unwrap();
        newmark
            .set_state(
                &model.mass,
                &model.damping,
                &model.stiffness,
                &u,
                &vec![0.0; n],
                &f,
            )
            .unwrap();
        let mut k = 0usize;
        group.bench_function("five_hanging_sleepers/201_sleepers", |b| {
            b.iter(|| {
                k += 1;
                let t = k as f64 * p.time_step;
                interaction
                    .step(&mut newmark, t, |f| add_load(&model, t, f))
                    .unwrap();
            })
        });
        let closed = interaction.forces().iter().filter(|&&f| f > 0.0).count();
        println!("contacts closed at the end: {closed} of 5");
    }
    group.finish();
}

/// The same track and load through the run path (`Simulation::advance`: a scenario with
/// `[[hanging_sleeper]]` tables, the ballast taken out of K and C by `run_supports`, the
/// Interaction inside the run's step), without and with the 5 hanging sleepers; the run is
/// reset (outside the timing) every `RESET` steps, before the load leaves the hanging sleepers.
fn run_path(hanging: bool) -> trackdyn::timedomain::Simulation {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_above_sleeper.toml");
    let base = std::fs::read_to_string(&path).unwrap();
    let track = &base[..base.find("[mesh]").unwrap()];
    let mut text = format!(
        "{track}\n[mesh]\nsleepers = 201\nelements_per_span = 10\n[time]\nstep = 2.0e-5\n\
         duration = 0.2\nstart_from_static = true\n[[load]]\nkind = \"moving\"\nforce = 1.0e5\n\
         speed = {SPEED:?}\nstart = -1.5\n[output]\nprobes = [0.0]\n"
    );
    if hanging {
        for (s, gap) in HANGING.iter().zip(GAPS) {
            text.push_str(&format!(
                "[[hanging_sleeper]]\nsleeper = {}\ngap = {gap:e}\n",
                *s as i64 - 100
            ));
        }
    }
    let s = Scenario::from_str(&text, &path).unwrap();
    let mut simulation =
        trackdyn::timedomain::Simulation::new(&s.track, s.run.as_ref().unwrap()).unwrap();
    simulation.reset().unwrap();
    simulation
}

fn per_run_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("nonuniform_run_step");
    group.throughput(Throughput::Elements(1));
    for (name, hanging) in [
        ("linear/201_sleepers", false),
        ("five_hanging_sleepers/201_sleepers", true),
    ] {
        let mut simulation = run_path(hanging);
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = std::time::Duration::ZERO;
                let mut done = 0;
                while done < iters {
                    if simulation.step_index() >= RESET {
                        simulation.reset().unwrap();
                    }
                    let chunk = (iters - done).min((RESET - simulation.step_index()) as u64);
                    let started = std::time::Instant::now();
                    for _ in 0..chunk {
                        simulation.advance().unwrap();
                    }
                    total += started.elapsed();
                    done += chunk;
                }
                total
            })
        });
        if let Some(i) = simulation.interaction() {
            let closed = i.compressions().iter().filter(|&&d| d > 0.0).count();
            println!("run path: contacts closed at the end: {closed} of 5");
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = per_step, per_run_step
}
criterion_main!(benches);
