//! Rail seats of a width in the time-domain model: the pad spread over its seat element as a
//! consistent foundation (`trackdyn::fe::TrackModel` on `Mesh::with_seat_width`). The static
//! deflection equals an independent dense solve of the same beam on its distributed pads,
//! sleepers and ballast written here from the textbook matrices; a shrinking width tends to the
//! point support; the chain solver, fused product and selected inverse with sleepers on seat
//! elements equal faer's sparse Cholesky and sparse products on the same matrices.

mod common;

use nalgebra::{DMatrix, DVector};
use trackdyn::fe::loads::consistent_load;
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::newmark::flexibility::{ChainInverse, Coupling};
use trackdyn::newmark::{
    effective_stiffness, ChainPairProduct, ChainSolver, FaerCholesky, NewmarkParameters,
    SystemMatrix,
};
use trackdyn::track::Track;

const SLEEPERS: usize = 21;
const ELEMENTS: usize = 4;
const WIDTH: f64 = 0.15;

/// The model of `track` on `SLEEPERS` sleepers, `ELEMENTS` elements per span, its pad of
/// width `width` (the model puts the seats into the mesh).
fn model(track: &Track, width: f64) -> TrackModel {
    let mut track = track.clone();
    track.pad = track.pad.with_width(width);
    let mesh = Mesh::new(SLEEPERS, ELEMENTS, track.sleeper_spacing()).unwrap();
    let zone = AbsorbingZone {
        length: 2.0,
        ..AbsorbingZone::default()
    };
    let model = TrackModel::new(&track, mesh, zone).unwrap();
    assert_eq!(model.mesh.seat_width(), width);
    model
}

/// The static deflection of the Euler-Bernoulli Table 1 track on seats of 0.15 m under a
/// force at x (rail nodes at the seat edges and 4 equal elements between them), assembled
/// here without `TrackModel`: the Hermite beam stiffness `EI / h^3 [12, 6h, -12, 6h; ...]`, the
/// consistent foundation `(k / b) b / 420 [156, 22b, 54, -13b; ...]` on each seat element and
/// its coupling `-(k / b) [b/2, b^2/12, b/2, -b^2/12]` to the sleeper, `k_pad + k_ballast` on
/// the sleeper (Przemieniecki), the force's consistent load from the Hermite cubics; one
/// dense LU solve. Returns the nodal deflections, rotations and sleeper displacements in the
/// numbering of the mesh (the nodes in order along the track, then the sleepers).
fn independent_static(track: &Track, force: f64, at: f64) -> Vec<f64> {
    let ei = track.rail.youngs_modulus * track.rail.second_moment;
    let model = model(track, WIDTH);
    let (k_pad, k_ballast) = (model.support.pad_stiffness, model.support.ballast_stiffness);
    let l = track.sleeper_spacing();
    let middle = (SLEEPERS - 1) / 2;
    let xs = |s: usize| (s as f64 - middle as f64) * l;
    let mut x = Vec::new();
    for s in 0..SLEEPERS {
        x.push(xs(s) - WIDTH / 2.0);
        x.push(xs(s) + WIDTH / 2.0);
        if s + 1 < SLEEPERS {
            for k in 1..ELEMENTS {
                x.push(xs(s) + WIDTH / 2.0 + (l - WIDTH) * k as f64 / ELEMENTS as f64);
            }
        }
    }
    let nodes = x.len();
    let n = 2 * nodes + SLEEPERS;
    let mut k = DMatrix::<f64>::zeros(n, n);
    for e in 0..nodes - 1 {
        let h = x[e + 1] - x[e];
        let f = ei / (h * h * h);
        let ke = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        for i in 0..4 {
            for j in 0..4 {
                k[(2 * e + i, 2 * e + j)] += f * ke[i][j];
            }
        }
    }
    let b = WIDTH;
    let foundation = [
        [156.0, 22.0 * b, 54.0, -13.0 * b],
        [22.0 * b, 4.0 * b * b, 13.0 * b, -3.0 * b * b],
        [54.0, 13.0 * b, 156.0, -22.0 * b],
        [-13.0 * b, -3.0 * b * b, -22.0 * b, 4.0 * b * b],
    ];
    let coupling = [b / 2.0, b * b / 12.0, b / 2.0, -b * b / 12.0];
    let per_length = k_pad / b;
    for s in 0..SLEEPERS {
        let e = s * (ELEMENTS + 1);
        assert!((x[e + 1] - x[e] - b).abs() < 1e-15, "seat element {e}");
        let z = 2 * nodes + s;
        for i in 0..4 {
            for j in 0..4 {
                k[(2 * e + i, 2 * e + j)] += per_length * b / 420.0 * foundation[i][j];
            }
            k[(2 * e + i, z)] -= per_length * coupling[i];
            k[(z, 2 * e + i)] -= per_length * coupling[i];
        }
        k[(z, z)] += k_pad + k_ballast;
    }
    // The force's consistent load (Hermite cubics at xi in its element).
    let e = (0..nodes - 1)
        .find(|&e| x[e] <= at && at <= x[e + 1])
        .unwrap();
    let h = x[e + 1] - x[e];
    let xi = (at - x[e]) / h;
    let hermite = [
        1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
        h * (xi - 2.0 * xi * xi + xi.powi(3)),
        3.0 * xi * xi - 2.0 * xi.powi(3),
        h * (xi.powi(3) - xi * xi),
    ];
    let mut f = DVector::<f64>::zeros(n);
    for i in 0..4 {
        f[2 * e + i] += force * hermite[i];
    }
    k.lu().solve(&f).unwrap().iter().copied().collect()
}

/// The model's static solve `K u = f` (its chain form: sleeper condensation on the seat
/// elements and the twisted block factorisation).
fn model_static(model: &TrackModel, force: f64, at: f64) -> Vec<f64> {
    let mut f = vec![0.0; model.dof_count()];
    let (dofs, weights) = consistent_load(&model.mesh, &model.section, at).unwrap();
    for k in 0..4 {
        f[dofs[k]] += force * weights[k];
    }
    assert!(
        model.stiffness.chain().is_some(),
        "the model is in chain form"
    );
    model.stiffness.solve_positive_definite(&mut f).unwrap();
    f
}

/// The static deflection on seats of 0.15 m equals the independent dense solve to its
/// round-off (1e-10 of the peak), for a force at mid-span (a node) and above the middle
/// sleeper (the middle of its seat element), every DOF compared.
#[test]
fn static_deflection_on_seats_equals_an_independent_dense_solve() {
    let track = Track::paper_table1();
    let model = model(&track, WIDTH);
    for at in [0.3, 0.0, -0.47] {
        let u = model_static(&model, 1e5, at);
        let reference = independent_static(&track, 1e5, at);
        assert_eq!(u.len(), reference.len());
        let peak = reference.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(peak > 1e-4, "{peak}");
        for (i, (a, b)) in u.iter().zip(&reference).enumerate() {
            assert!(
                (a - b).abs() <= 1e-10 * peak,
                "x = {at}: DOF {i}: {a:e} vs {b:e}"
            );
        }
    }
}

/// A shrinking seat tends to the point support: the static deflection under the wheel (at
/// mid-span and above the sleeper) and the sleeper's, for seats of 1e-2 and 1e-3 m, against
/// the point support's (width 0); the difference falls at least linearly with the width, to
/// below 1e-4 of the deflection at 1e-3 m (Euler-Bernoulli 2e-7, like `b^2`; Timoshenko 7e-5,
/// like `b`: the seat spreads the shear force's jump over `b`). Both beam theories. (Much shorter seats make the
/// seat element's bending stiffness `12 EI / b^3` swamp the rest: at 1e-4 m the round-off of
/// the solve is already 1e-4.)
#[test]
fn a_vanishing_width_tends_to_the_point_support() {
    for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
        let point = model(&track, 0.0);
        for at in [0.3, 0.0] {
            let reference = model_static(&point, 1e5, at);
            let w0 = trackdyn::fe::loads::interpolate_deflection(
                &point.mesh,
                &point.section,
                &reference,
                at,
            )
            .unwrap();
            let z0 = reference[point.mesh.sleeper_dof(SLEEPERS / 2)];
            let mut last = f64::INFINITY;
            for width in [1e-2, 1e-3] {
                let seats = model(&track, width);
                let u = model_static(&seats, 1e5, at);
                let w = trackdyn::fe::loads::interpolate_deflection(
                    &seats.mesh,
                    &seats.section,
                    &u,
                    at,
                )
                .unwrap();
                let z = u[seats.mesh.sleeper_dof(SLEEPERS / 2)];
                let error = ((w - w0) / w0).abs().max(((z - z0) / z0).abs());
                assert!(
                    error < last / 5.0,
                    "width {width}: {error:e} after {last:e}"
                );
                last = error;
            }
            assert!(last < 1e-4, "{last:e}");
        }
    }
}

/// On seats of 0.15 m (Timoshenko rail), the effective stiffness of a Newmark step solved by
/// the chain solver, the fused product `M p + C q` and the selected inverse of the contacts
/// equal faer's sparse Cholesky and the sparse column products on the same matrices to
/// round-off (1e-12).
#[test]
fn chain_solver_product_and_inverse_on_seats_equal_the_sparse_reference() {
    let track = Track::paper_table1_timoshenko();
    let model = model(&track, WIDTH);
    let [a0, a1, ..] = NewmarkParameters::average_acceleration(2e-5).coefficients();
    let (m, c, k) = (
        model.mass.chain().unwrap(),
        model.damping.chain().unwrap(),
        model.stiffness.chain().unwrap(),
    );
    assert!(k.has_seats());
    let effective_chain = trackdyn::newmark::ChainMatrix::combination(k, a1, c, a0, m);
    let effective = effective_stiffness(&model.mass, &model.damping, &model.stiffness, a0, a1);
    let n = model.dof_count();
    let x: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
        .collect();
    let (mut a, mut b) = (x.clone(), x.clone());
    ChainSolver::new(&effective_chain)
        .unwrap()
        .solve_in_place(&mut a);
    FaerCholesky::new(&effective)
        .unwrap()
        .solve_in_place(&mut b);
    let peak = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for i in 0..n {
        assert!((a[i] - b[i]).abs() <= 1e-12 * peak, "solve, DOF {i}");
    }
    let q: Vec<f64> = x.iter().rev().copied().collect();
    let mut fused = vec![0.0; n];
    ChainPairProduct::new(m, c).apply(&x, &q, &mut fused);
    let mut sparse = vec![0.0; n];
    trackdyn::newmark::csc_mul_add(&model.mass, &x, &mut sparse);
    trackdyn::newmark::csc_mul_add(&model.damping, &q, &mut sparse);
    let peak = sparse.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for i in 0..n {
        assert!(
            (fused[i] - sparse[i]).abs() <= 1e-12 * peak,
            "product, DOF {i}"
        );
    }
    // Selected inverse: a point inside a seat element, one between seats, a sleeper.
    let mut inverse = ChainInverse::new(&effective, &model.chain_layout(), 4).unwrap();
    let mut factor = FaerCholesky::new(&effective).unwrap();
    let couplings = [
        {
            let (d, w) = consistent_load(&model.mesh, &model.section, 0.03).unwrap();
            Coupling::new(&d, &w)
        },
        {
            let (d, w) = consistent_load(&model.mesh, &model.section, 0.31).unwrap();
            Coupling::new(&d, &w)
        },
        Coupling::single(model.mesh.sleeper_dof(SLEEPERS / 2 + 1), 1.0),
    ];
    for coupling in &couplings {
        let mut response = inverse.new_response();
        inverse.response(coupling, &mut response);
        let mut full = vec![0.0; n];
        coupling.scatter(1.0, &mut full);
        factor.solve_in_place(&mut full);
        let mut mine = vec![0.0; n];
        inverse.add_response(&response, 1.0, &mut mine);
        let peak = full.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for i in 0..n {
            assert!(
                (mine[i] - full[i]).abs() <= 1e-12 * peak,
                "inverse {coupling:?}, DOF {i}: {} vs {}",
                mine[i],
                full[i]
            );
        }
        for other in &couplings {
            let value = inverse.value(&response, other);
            let exact = other.dot(&full);
            assert!((value - exact).abs() <= 1e-12 * peak, "{value:e} {exact:e}");
        }
    }
}

/// The Euler-Bernoulli Table 1 track with `[pad] width = 0.15` and the run tables `run`.
fn seated_scenario(run: &str) -> trackdyn::scenario::Scenario {
    let track = common::replace(
        &common::euler_track_tables(),
        "[pad]\n",
        "[pad]\nwidth = 0.15\n",
    );
    trackdyn::scenario::Scenario::from_str(
        &format!("{track}\n{run}"),
        std::path::Path::new("t.toml"),
    )
    .unwrap()
}

/// On seats of 0.15 m the FFT receptance of a hammer run (101 sleepers, above the middle
/// sleeper and 1.5 m away) equals the direct frequency solve of the same meshed model at the
/// trapezoidal rule's warped frequency, 30-2500 Hz, to 1e-6 dB and 1e-5 degrees (the identity
/// is exact for the semi-discrete model; `tests/nonuniform_spacing.rs` does the same on an
/// uneven mesh); and the width matters: the point supports' receptance differs by more than
/// 0.1 dB somewhere in the band. (Against the Floquet receptance with a width: the frequency
/// domain's own check.)
#[test]
fn hammer_fft_on_seats_equals_the_fe_receptance() {
    let dt = 2.0e-5;
    let run = common::hammer_101_sleepers(dt);
    let scenario = seated_scenario(&run);
    let (simulation, rec) = common::simulate(&scenario);
    let model = simulation.model();
    assert!(model.mesh.has_seats());
    let probes = [(0usize, 0.0), (1, 1.5)];
    let check = common::fft_against_fe_receptance(model, &rec, dt, &probes);
    check.assert_exact(&probes, "seats of 0.15 m, ");
    let point = trackdyn::scenario::Scenario::from_str(
        &format!("{}\n{run}", common::euler_track_tables()),
        std::path::Path::new("t.toml"),
    )
    .unwrap();
    let point_model =
        trackdyn::timedomain::Simulation::new(&point.track, point.run.as_ref().unwrap()).unwrap();
    let most = common::largest_level_difference(model, point_model.model(), &check.warped_hz, 0.0);
    println!("seats of 0.15 m vs point supports above the sleeper: up to {most:.2} dB");
    assert!(most > 0.1, "{most} dB");
}

/// A moving load on seats of 0.15 m: the chain solver's Newmark history equals faer's
/// sparse Cholesky's to 1e-10 of the peak (every DOF, every step, from the static start).
#[test]
fn a_moving_load_on_seats_runs_the_same_on_the_chain_and_on_faer() {
    let run = r#"
[mesh]
sleepers = 41
elements_per_span = 3
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 0.1
[[load]]
kind = "moving"
force = 1.0e5
speed = 50.0
start = -2.0
"#;
    let (mut chain, mut faer) = common::chain_and_faer(&seated_scenario(run));
    assert!(chain.model().mesh.has_seats());
    let (worst, peak) = common::history_difference(&mut chain, &mut faer, 1500);
    assert!(peak > 1e-5, "{peak}");
    assert!(worst <= 1e-10 * peak, "{worst:e} of {peak:e}");
}

/// What the time domain does not carry on seats of a width yet is refused naming
/// `pad.width`: two rails.
#[test]
fn seats_on_two_rails_are_refused_naming_pad_width() {
    let mut two = Track::paper_table1_two_rails();
    two.pad = two.pad.with_width(0.15);
    let mesh = Mesh::new(11, 4, 0.6).unwrap();
    let e = TrackModel::new(&two, mesh, AbsorbingZone::none())
        .unwrap_err()
        .to_string();
    assert!(e.contains("pad.width") && e.contains("two-rail"), "{e}");
}

/// The EVA pad (a four-branch Maxwell law, `scenarios/pads/paper_table1_eva_pad.toml`) on
/// seats of 0.15 m: its branches act on each seat's average compression `(1/b) int (w - z)
/// dx`, in the run (the branch history on the seat element's DOFs, their instantaneous
/// stiffness in the chain form) as in the FE frequency response (`k_b(w) g g^T` with the
/// same weights). A hammer run's FFT receptance equals that frequency response at the warped
/// frequency to 1e-9 relative up to 1 kHz (the identity is exact for the semi-discrete model;
/// the branches' history is in it: a wrong weight breaks it). Above, the 1 ms pulse's
/// spectrum falls towards its zero at 2 kHz and the record's round-off shows (5.7e-8 at the
/// usable band's top, 1.48 kHz).
#[test]
fn a_maxwell_pad_on_seats_runs_as_its_frequency_response() {
    use trackdyn::signal::{fft_receptance, trapezoidal_warped_frequency, FftOptions};
    let pad = common::replace(
        &common::pad_scenario_text("paper_table1_eva_pad.toml"),
        "model = \"maxwell\"\n",
        "model = \"maxwell\"\nwidth = 0.15\n",
    );
    let run = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 1.0
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 1.0e-3
at = 0.0
[output]
probes = [0.0]
"#;
    let scenario = trackdyn::scenario::Scenario::from_str(
        &format!("{pad}\n{run}"),
        std::path::Path::new("t.toml"),
    )
    .unwrap();
    let (simulation, rec) = common::simulate(&scenario);
    assert!(simulation.model().mesh.has_seats());
    assert!(!simulation.model().pad.series().branches.is_empty());
    let dt = 5.0e-5;
    let fft = fft_receptance(
        dt,
        &rec.total_force_history(),
        &[&rec.rail_history(0)],
        &FftOptions::default(),
    )
    .unwrap();
    let mut frequency = trackdyn::fe::FrequencyResponse::new(simulation.model());
    let mut worst = 0.0f64;
    for (k, &f) in fft.frequency_hz.iter().enumerate().step_by(7) {
        if f == 0.0 || f > 1000.0 {
            continue;
        }
        let h = frequency
            .receptance(trapezoidal_warped_frequency(f, dt), 0.0, 0.0)
            .unwrap();
        worst = worst.max((fft.receptance[0][k] - h).norm() / h.norm());
    }
    println!("EVA set A on seats of 0.15 m: worst {worst:e} up to 1 kHz");
    assert!(fft.usable_band_hz[1] > 1000.0, "{:?}", fft.usable_band_hz);
    assert!(worst < 1e-9, "{worst:e}");
}
