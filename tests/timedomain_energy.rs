//! Newmark average acceleration conserves the energy `E = v^T M v / 2 + u^T K u / 2` of an
//! undamped linear system exactly (the trapezoidal rule is symplectic on linear systems;
//! Hughes, "The Finite Element Method", 1987, sec. 9.3.2), and with viscous damping and no load
//! `E_{n+1} - E_n = -dt/4 (v_n + v_{n+1})^T C (v_n + v_{n+1}) <= 0`. Any mismatch between the
//! matrices of the right-hand side and those in the factored effective stiffness breaks this
//! after hundreds of steps, hence the million-step runs.

use nalgebra_sparse::CscMatrix;
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::newmark::{csc_mul_add, Newmark, NewmarkParameters, SolverKind};
use trackdyn::timedomain::simulation::static_deflection;
use trackdyn::track::Track;

fn quadratic(a: &CscMatrix<f64>, x: &[f64]) -> f64 {
    let mut y = vec![0.0; x.len()];
    csc_mul_add(a, x, &mut y);
    x.iter().zip(&y).map(|(a, b)| a * b).sum()
}

fn energy(model: &TrackModel, newmark: &Newmark) -> f64 {
    0.5 * quadratic(&model.mass, newmark.velocity())
        + 0.5 * quadratic(&model.stiffness, newmark.displacement())
}

/// Released from the static deflection under 10 kN at x = 0.
fn released(
    track: &Track,
    sleepers: usize,
    elements: usize,
    solver: SolverKind,
) -> (TrackModel, Newmark) {
    let mesh = Mesh::new(sleepers, elements, track.sleeper_spacing()).unwrap();
    let model = TrackModel::new(track, mesh.clone(), AbsorbingZone::none()).unwrap();
    let mut newmark = Newmark::new(
        &model.mass,
        &model.damping,
        &model.stiffness,
        NewmarkParameters::average_acceleration(2.0e-5),
        solver,
        Some(&mesh),
    )
    .unwrap();
    let n = model.dof_count();
    let mut u0 = vec![0.0; n];
    let mut f = vec![0.0; n];
    f[mesh.deflection_dof(mesh.node_count() / 2)] = 1.0e4;
    // Static solution with faer on K.
    let mut k_solver = trackdyn::newmark::FaerCholesky::new(&model.stiffness).unwrap();
    u0.copy_from_slice(&f);
    k_solver.solve_in_place(&mut u0);
    let check = static_deflection(&model, &[(0.0, 1.0e4)], 0.0).unwrap();
    assert!((u0[mesh.deflection_dof(mesh.node_count() / 2)] - check).abs() < 1e-12 * check);
    let zero = vec![0.0; n];
    newmark
        .set_state(
            &model.mass,
            &model.damping,
            &model.stiffness,
            &u0,
            &zero,
            &zero,
        )
        .unwrap();
    (model, newmark)
}

#[test]
fn undamped_free_vibration_keeps_its_energy_to_1e_8_over_10000_steps() {
    let track = Track::paper_table1_timoshenko().undamped();
    for solver in [SolverKind::BlockChain, SolverKind::FaerCholesky] {
        let (model, mut newmark) = released(&track, 21, 10, solver);
        let e0 = energy(&model, &newmark);
        let mut worst = 0.0f64;
        for step in 1..=10_000 {
            newmark.step(|_| {});
            if step % 10 == 0 {
                worst = worst.max(((energy(&model, &newmark) - e0) / e0).abs());
            }
        }
        println!("{solver:?}: max relative energy change {worst:.2e}");
        assert!(worst < 1e-8, "{solver:?}: {worst:e}");
    }
}

#[test]
fn undamped_energy_does_not_grow_over_1000000_steps() {
    let track = Track::paper_table1_timoshenko().undamped();
    let (model, mut newmark) = released(&track, 5, 2, SolverKind::BlockChain);
    let e0 = energy(&model, &newmark);
    let mut worst = 0.0f64;
    for step in 1..=1_000_000 {
        newmark.step(|_| {});
        if step % 1000 == 0 {
            worst = worst.max(((energy(&model, &newmark) - e0) / e0).abs());
        }
    }
    println!("max relative energy change over 1e6 steps {worst:.2e}");
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn damped_energy_never_increases_over_1000000_steps() {
    // Table 1 damping (rail, pads, ballast) plus absorbing-zone-free ends.
    let track = Track::paper_table1_timoshenko();
    let (model, mut newmark) = released(&track, 5, 2, SolverKind::BlockChain);
    let e0 = energy(&model, &newmark);
    let mut previous = e0;
    for step in 1..=1_000_000 {
        newmark.step(|_| {});
        if step % 10 == 0 || step < 1000 {
            let e = energy(&model, &newmark);
            assert!(
                e <= previous * (1.0 + 1e-12) + 1e-30 * e0,
                "step {step}: {e:e} > {previous:e}"
            );
            previous = e;
        }
    }
    assert!(newmark.displacement().iter().all(|x| x.is_finite()));
}
