//! Rail elements against closed-form beam solutions.
//!
//! 1. Cantilever of length L, clamped at x = 0, tip force P, ONE interdependent-interpolation
//!    Timoshenko element: tip deflection `P L^3 / (3 EI) + P L / (kappa G A)` (Timoshenko &
//!    Gere, "Mechanics of Materials"; the shear term of Timoshenko beam theory), exact because
//!    the element's shape functions are the exact static solutions (Reddy 1997).
//! 2. Simply supported Timoshenko beam, 10 elements: natural frequencies within 0.1 % of the
//!    exact ones, `w = sin(k x)`, `theta = cos(k x)`, `k = n pi / L`, roots of
//!    `(rho A w^2 - kGA k^2)(rho I w^2 - EI k^2 - kGA) = (kGA k)^2` (Timoshenko 1921; Han,
//!    Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. for the hinged-hinged beam).

use nalgebra::{DMatrix, SymmetricEigen};
use trackdyn::fe::element::{element_matrices, BeamSection};
use trackdyn::track::Track;

fn uic60_timoshenko() -> BeamSection {
    BeamSection::of_rail(&Track::paper_table1_timoshenko().rail)
}

#[test]
fn timoshenko_cantilever_tip_deflection_is_exact_with_one_element() {
    for (section, length) in [
        (uic60_timoshenko(), 0.6),
        (uic60_timoshenko(), 0.06),
        (uic60_timoshenko(), 3.0),
        (BeamSection::of_rail(&Track::paper_table1().rail), 0.6),
    ] {
        let force = 1.0e4;
        let k = element_matrices(&section, length).stiffness;
        // Clamp node 1 (w1 = theta1 = 0): solve the 2x2 system of node 2.
        let (a, b, c, d) = (k[2][2], k[2][3], k[3][2], k[3][3]);
        let det = a * d - b * c;
        let tip = d * force / det;
        let ei = section.bending_stiffness;
        let shear = section
            .shear_stiffness
            .map_or(0.0, |kga| force * length / kga);
        let exact = force * length.powi(3) / (3.0 * ei) + shear;
        assert!(
            ((tip - exact) / exact).abs() < 1e-12,
            "L = {length}: FE {tip:e}, exact {exact:e}"
        );
    }
}

fn exact_simply_supported_hz(section: &BeamSection, length: f64, mode: usize) -> f64 {
    let k = mode as f64 * std::f64::consts::PI / length;
    let (ei, kga) = (section.bending_stiffness, section.shear_stiffness.unwrap());
    let (rho_a, rho_i) = (section.mass_per_length, section.rotary_inertia);
    // rho_a rho_i W^2 - W [rho_a (EI k^2 + kGA) + rho_i kGA k^2] + kGA EI k^4 = 0, W = w^2.
    let a = rho_a * rho_i;
    let b = -(rho_a * (ei * k * k + kga) + rho_i * kga * k * k);
    let c = kga * ei * k.powi(4);
    let disc = (b * b - 4.0 * a * c).sqrt();
    // Lower root, written without cancellation.
    let w2 = 2.0 * c / (-b + disc);
    w2.sqrt() / (2.0 * std::f64::consts::PI)
}

fn fe_simply_supported_hz(section: &BeamSection, length: f64, elements: usize) -> Vec<f64> {
    let h = length / elements as f64;
    let e = element_matrices(section, h);
    let n = 2 * (elements + 1);
    let mut k = DMatrix::<f64>::zeros(n, n);
    let mut m = DMatrix::<f64>::zeros(n, n);
    for el in 0..elements {
        for i in 0..4 {
            for j in 0..4 {
                k[(2 * el + i, 2 * el + j)] += e.stiffness[i][j];
                m[(2 * el + i, 2 * el + j)] += e.mass[i][j];
            }
        }
    }
    // Hinged ends: w = 0 at both ends (DOFs 0 and n - 2); rotations free.
    let keep: Vec<usize> = (0..n).filter(|&d| d != 0 && d != n - 2).collect();
    let k = k.select_rows(&keep).select_columns(&keep);
    let m = m.select_rows(&keep).select_columns(&keep);
    let l = m.cholesky().unwrap().l();
    let l_inv = l.clone().try_inverse().unwrap();
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut w2: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().copied().collect();
    w2.sort_by(f64::total_cmp);
    w2.iter()
        .map(|x| x.sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}

/// A 6 m UIC60 Timoshenko beam (10 elements of 0.6 m, one sleeper span each): the first two
/// frequencies (14.2 Hz, 56.0 Hz) are within 0.1 % of the exact ones (measured: 3.5e-5 and
/// 5.5e-4). The third (123.6 Hz) is 0.26 % high: see the convergence test below.
#[test]
fn simply_supported_timoshenko_beam_frequencies_within_0_1_percent_with_10_elements() {
    let section = uic60_timoshenko();
    let length = 6.0;
    let fe = fe_simply_supported_hz(&section, length, 10);
    for mode in 1..=2 {
        let exact = exact_simply_supported_hz(&section, length, mode);
        let error = (fe[mode - 1] - exact) / exact;
        println!(
            "mode {mode}: FE {:.4} Hz, exact {exact:.4} Hz, error {error:.2e}",
            fe[mode - 1]
        );
        assert!(error.abs() < 1e-3, "mode {mode}: {error:e}");
        // Conforming Ritz method: FE frequencies are upper bounds.
        assert!(error > 0.0);
    }
}

/// The interdependent interpolation element has a constant shear strain in each element (its
/// shape functions are static solutions), so the shear energy of a vibration mode, whose shear
/// strain varies along the element, is approximated to O(h^2) and the frequencies converge as
/// h^2, not h^4 like the Hermite Euler-Bernoulli element: halving the element length divides
/// the error by 4 (with or without rotary inertia; checked). On a short thick beam (L = 1.2 m, shear lowers the first frequency
/// by ~10 %) 10 elements give 0.06 % on mode 1 and 0.64 % on mode 2 (1068.7 Hz, the
/// pinned-pinned frequency of a 0.6 m span); at 10 elements per 0.6 m span the pinned-pinned
/// frequency is 0.16 % high.
#[test]
fn timoshenko_element_frequencies_converge_as_h_squared() {
    let section = uic60_timoshenko();
    let length = 1.2;
    let exact = exact_simply_supported_hz(&section, length, 1);
    let euler_first = (std::f64::consts::PI / length).powi(2)
        * (section.bending_stiffness / section.mass_per_length).sqrt()
        / (2.0 * std::f64::consts::PI);
    assert!(
        exact < 0.95 * euler_first,
        "shear must lower the first frequency"
    );
    let error = |n: usize| (fe_simply_supported_hz(&section, length, n)[0] - exact) / exact;
    let (e10, e20, e40) = (error(10), error(20), error(40));
    println!("mode 1 errors: 10: {e10:.2e}, 20: {e20:.2e}, 40: {e40:.2e}");
    assert!(e10 < 1e-3);
    for ratio in [e10 / e20, e20 / e40] {
        assert!((3.5..4.5).contains(&ratio), "ratio {ratio}");
    }
}
