//! Static deflection of the meshed track under a point load, above a sleeper and at mid-span.
//!
//! Reference (independent of the finite elements): flexibility method on a long simply
//! supported Timoshenko beam resting on the same discrete supports, each a spring of the static
//! support stiffness `k_p k_b / (k_p + k_b)`. The beam's Green's function is the bending part
//! `g_b(x, s) = (L - s) x (L^2 - (L - s)^2 - x^2) / (6 EI L)` for `x <= s` (symmetric) plus the
//! shear part `g_s = (L - s) x / (kGA L)` for `x <= s` (Timoshenko & Gere; the shear deflection
//! of a statically determinate beam is `V / kGA` integrated). Unknown support reactions follow
//! from `(I + G K_s) w = F g`. The supports at +-30 m make the ends irrelevant (the static
//! deflection decays by ~exp(-1.6 x) [x in m]).
//!
//! The interdependent interpolation element is exact statically, so the two agree to round-off;
//! the tolerance is 0.5 % against the Floquet static receptance (test at the end,
//! enabled when the Floquet receptance lands).

use nalgebra::{DMatrix, DVector};
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::timedomain::simulation::static_deflection;
use trackdyn::track::Track;

fn reference_static(track: &Track, sleepers: usize, load_x: f64, response_x: f64) -> f64 {
    let ei = track.rail.bending_stiffness();
    let shear = track.rail.shear_stiffness();
    let spacing = track.sleeper_spacing();
    let half = ((sleepers - 1) / 2) as f64 * spacing;
    // Simply supported beam from -half - spacing to half + spacing.
    let origin = -half - spacing;
    let length = 2.0 * (half + spacing);
    let green = |x: f64, s: f64| {
        let (x, s) = (x - origin, s - origin);
        let (a, b) = if x <= s { (x, s) } else { (s, x) };
        let bending = (length - b) * a * (length * length - (length - b).powi(2) - a * a)
            / (6.0 * ei * length);
        let shear_part = shear.map_or(0.0, |kga| (length - b) * a / (kga * length));
        bending + shear_part
    };
    let k_s = track.support().static_stiffness();
    let xs: Vec<f64> = (0..sleepers).map(|j| -half + j as f64 * spacing).collect();
    let n = sleepers;
    let mut a = DMatrix::<f64>::identity(n, n);
    let mut rhs = DVector::<f64>::zeros(n);
    for i in 0..n {
        rhs[i] = green(xs[i], load_x);
        for j in 0..n {
            a[(i, j)] += green(xs[i], xs[j]) * k_s;
        }
    }
    let w = a.lu().solve(&rhs).unwrap();
    green(response_x, load_x)
        - (0..n)
            .map(|j| k_s * w[j] * green(response_x, xs[j]))
            .sum::<f64>()
}

fn fe_static(track: &Track, load_x: f64, response_x: f64) -> f64 {
    let mesh = Mesh::new(101, 10, track.sleeper_spacing()).unwrap();
    let model = TrackModel::new(track, mesh.clone(), AbsorbingZone::default()).unwrap();
    static_deflection(&model, &[(load_x, 1.0)], response_x).unwrap()
}

#[test]
fn static_deflection_above_sleeper_and_mid_span_matches_discrete_support_beam() {
    for track in [Track::paper_table1_timoshenko(), Track::paper_table1()] {
        for x in [0.0, 0.3, 0.12] {
            let fe = fe_static(&track, x, x);
            let reference = reference_static(&track, 101, x, x);
            let error = (fe - reference) / reference;
            println!(
                "{:?} x = {x}: FE {fe:.6e} m/N, reference {reference:.6e} m/N, {error:.1e}",
                track.rail.beam
            );
            assert!(error.abs() < 1e-8, "x = {x}: {error:e}");
        }
        // Transfer: load above the sleeper, response 1.5 m away.
        let fe = fe_static(&track, 0.0, 1.5);
        let reference = reference_static(&track, 101, 0.0, 1.5);
        assert!(
            ((fe - reference) / reference).abs() < 1e-6,
            "{fe} {reference}"
        );
    }
}

/// The check against the Floquet solver's static receptance (frequency 0), to 0.5 %.
#[test]
fn static_deflection_matches_floquet_static_receptance() {
    use trackdyn::floquet::Receptance;
    for track in [Track::paper_table1_timoshenko(), Track::paper_table1()] {
        let receptance = Receptance::new(&track.periodic_rail());
        for x in [0.0, 0.3] {
            let floquet = receptance.transfer(0.0, x, x).unwrap();
            let fe = fe_static(&track, x, x);
            let error = (fe - floquet.re) / floquet.re;
            println!("x = {x}: FE {fe:e}, Floquet {floquet}, relative {error:e}");
            assert!(error.abs() < 5e-3, "x = {x}: FE {fe:e}, Floquet {floquet}");
            assert!(floquet.im.abs() < 1e-9 * floquet.re.abs());
        }
    }
}
