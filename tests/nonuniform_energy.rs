//! A moving load over a hanging sleeper (issue 11, "done when"): the sleeper's ballast contact
//! closes as the load comes and opens after it has passed, and the run keeps the energy
//! balance of the average-acceleration scheme with a contact that does not dissipate.
//!
//! For `M a + K u = f` Newmark's trapezoidal rule satisfies exactly
//! `E_{n+1} - E_n = (f_n + f_{n+1}) . (u_{n+1} - u_n) / 2` with `E = v^T M v / 2 + u^T K u / 2`
//! (Hughes 1987, sec. 9.3.2, with the external work of a trapezoidal force). With the
//! unilateral ballast `psi(delta) = k max(0, delta)^2 / 2` added to `E` the balance holds in
//! every step in which the contact does not switch; a switch inside a step is integrated as if
//! it happened at a step boundary, which gains or loses at most `k (v_s dt)^2 / 2` (`v_s` the
//! sleeper's velocity). The balance error must stay within the sum of these bounds plus
//! round-off (no growth, no dissipation).

use nalgebra_sparse::CscMatrix;
use trackdyn::fe::absorb::AbsorbingZone;
use trackdyn::fe::assemble::TrackModel;
use trackdyn::fe::loads::consistent_load;
use trackdyn::irregularity::RailProfile;
use trackdyn::mesh::Mesh;
use trackdyn::newmark::{csc_mul_add, Newmark, NewmarkParameters, SolverKind};
use trackdyn::timedomain::interaction::Interaction;
use trackdyn::timedomain::static_state::hanging_supports;
use trackdyn::track::Track;

fn quadratic(a: &CscMatrix<f64>, x: &[f64]) -> f64 {
    let mut y = vec![0.0; x.len()];
    csc_mul_add(a, x, &mut y);
    x.iter().zip(&y).map(|(a, b)| a * b).sum()
}

fn load_vector(model: &TrackModel, x: f64, force: f64) -> Vec<f64> {
    let mut f = vec![0.0; model.dof_count()];
    let (dofs, w) = consistent_load(&model.mesh, &model.section, x).unwrap();
    for k in 0..4 {
        f[dofs[k]] += force * w[k];
    }
    f
}

#[test]
fn moving_load_over_a_hanging_sleeper_closes_and_opens_its_contact_and_keeps_the_energy_balance() {
    let track = Track::paper_table1().undamped();
    let mesh = Mesh::new(41, 4, track.sleeper_spacing()).unwrap();
    let mut model = TrackModel::new(&track, mesh.clone(), AbsorbingZone::none()).unwrap();
    let s = 20;
    let gap = 0.1e-3;
    let supports = hanging_supports(&mut model, &[(s, gap)]).unwrap();
    let k = model.sleeper_supports[s].ballast_stiffness;
    let dof = model.mesh.sleeper_dof(s);
    let dt = 2.0e-5;
    let p = NewmarkParameters::average_acceleration(dt);
    let (force, speed, start) = (1.0e5, 30.0, -3.0);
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
    let f0 = load_vector(&model, start, force);
    let (u, f) = interaction.start(&model, &f0, true).unwrap();
    let n = model.dof_count();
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
    assert_eq!(interaction.forces()[0], 0.0, "open at the start, 3 m away");
    let energy = |nm: &Newmark| {
        let u = nm.displacement();
        let delta = (u[dof] - gap).max(0.0);
        0.5 * quadratic(&model.mass, nm.velocity())
            + 0.5 * quadratic(&model.stiffness, u)
            + 0.5 * k * delta * delta
    };
    let e0 = energy(&newmark);
    let (mut work, mut bound, mut worst) = (0.0f64, 0.0f64, 0.0f64);
    let (mut closings, mut openings, mut was_closed) = (0, 0, false);
    let mut f_prev = f0;
    let mut u_prev = newmark.displacement().to_vec();
    let steps = (6.0 / speed / dt) as usize;
    let mut peak_force = 0.0f64;
    for step in 1..=steps {
        let t = step as f64 * dt;
        let f_next = load_vector(&model, start + speed * t, force);
        interaction
            .step(&mut newmark, t, |f| f.add_vector(&f_next))
            .unwrap();
        let u = newmark.displacement();
        work += 0.5
            * f_prev
                .iter()
                .zip(&f_next)
                .zip(u.iter().zip(&u_prev))
                .map(|((a, b), (x, y))| (a + b) * (x - y))
                .sum::<f64>();
        let closed = interaction.forces()[0] > 0.0;
        peak_force = peak_force.max(interaction.forces()[0]);
        if closed != was_closed {
            bound += 0.5 * k * (newmark.velocity()[dof] * dt).powi(2);
            if closed {
                closings += 1;
            } else {
                openings += 1;
            }
        }
        was_closed = closed;
        let error = (energy(&newmark) - e0 - work).abs();
        // round-off: 1e-10 of the work done on the track
        let round_off = 1e-10 * work.abs().max(e0);
        assert!(
            error <= bound + round_off,
            "step {step}: balance error {error:e} J beyond the switching bound {bound:e} J"
        );
        worst = worst.max(error);
        f_prev = f_next;
        u_prev.copy_from_slice(u);
    }
    println!(
        "{closings} closings, {openings} openings, contact force up to {peak_force:.0} N; \
         balance error up to {worst:.3e} J (switching bound {bound:.3e} J, work {work:.3e} J, \
         E0 {e0:.3e} J)"
    );
    assert!(closings >= 1 && openings >= 1, "{closings} {openings}");
    assert!(!was_closed, "open again after the load has passed");
    assert!(peak_force > 1.0e4, "the contact carried load: {peak_force}");
}
