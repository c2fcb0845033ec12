//! The Floquet solver with a pad of width `b` (issue 21): the seat solved exactly (the rail on
//! the pad's distributed foundation, the sleeper eliminated; `docs/models/physics.md`, "Pads
//! with a width"). Width -> 0 gives the point support, the cell matrix stays unimodular and
//! palindromic, the static deflection equals an independent finite-element solve of a long
//! beam on distributed pads, and the pinned-pinned peak moves with the width.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;
use trackdyn::floquet::beam::BeamField;
use trackdyn::floquet::{Cell, Receptance};
use trackdyn::track::{PeriodicRail, Track};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// The one-rail periodic problem of `track` with the pad spread over `width` [m].
fn with_width(track: &Track, width: f64) -> PeriodicRail {
    let mut t = track.clone();
    t.pad.width = width;
    t.validate().unwrap();
    t.periodic_rail()
}

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

/// `G(x) = int_0^x exp(A s) ds` and `H(x) = int_0^x G` of the rail on a foundation satisfy
/// `A G = exp(A x) - I` and `A H = G - x I` (the defining identities, independent of the
/// series and divided differences that compute them), at low frequency (series path) and
/// high (direct path), with and without the foundation.
#[test]
fn field_integrals_satisfy_their_defining_identities() {
    for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
        for &f in &[0.0, 20.0, 700.0, 3000.0] {
            for foundation in [C64::new(0.0, 0.0), C64::new(1.6e9, 2.0e8)] {
                let field = BeamField::on_foundation(&track.rail, 0.6, TWO_PI * f, foundation);
                let a = field.system_matrix();
                for x in [0.01, 0.16, 0.6] {
                    let (g, h) = field.integrals(x);
                    let e = field.matrix(x);
                    let identity = nalgebra::Matrix4::<C64>::identity();
                    let err_g = (a * g - (e - identity)).norm() / e.norm();
                    let err_h = (a * h - (g - identity * C64::new(x, 0.0))).norm() / g.norm();
                    assert!(err_g < 1e-12, "f = {f}, x = {x}: A G vs E - I: {err_g:e}");
                    assert!(err_h < 1e-12, "f = {f}, x = {x}: A H vs G - x I: {err_h:e}");
                }
            }
        }
    }
}

/// det T = 1 and the characteristic polynomial is palindromic (the coefficient of z, `tr(T^-1)
/// det T`, equals that of z^3, `tr T`) for seats of 0.1-0.2 m, Euler-Bernoulli and
/// Timoshenko, damped: the cell with a distributed pad is still reciprocal.
#[test]
fn cell_with_a_width_is_unimodular_and_palindromic() {
    for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
        for width in [0.1, 0.15, 0.2] {
            let problem = with_width(&track, width);
            for &f in &[0.0, 10.0, 200.0, 277.0, 1000.0, 2500.0] {
                let cell = Cell::new(&problem, f);
                let det = cell.transfer.determinant();
                assert!((det - 1.0).norm() < 1e-9, "b = {width}, f = {f}: det {det}");
                let inv = cell.transfer.try_inverse().unwrap();
                let palindrome = (inv.trace() * det - cell.transfer.trace()).norm()
                    / cell.transfer.trace().norm().max(1.0);
                assert!(palindrome < 1e-9, "b = {width}, f = {f}: {palindrome:e}");
            }
        }
    }
}

/// A narrow seat reproduces the point support: propagation constants and the point, transfer
/// and sleeper receptances (above a sleeper and at mid-span, 0-2500 Hz) of seats of 1e-4,
/// 1e-5 and 1e-6 m against the point support. On the Euler-Bernoulli rail the difference is
/// `O(b^2)` (the seat's load is symmetric about the sleeper, so its first moment vanishes): it
/// falls 100-fold per decade, to 1e-10 at 1e-6 m (round-off of the cell is below that). On the
/// Timoshenko rail it is `O(b)`, falling 10-fold per decade: a point support puts a kink
/// `R / (kappa G A)` in the deflection (the shear force jumps), which the seat smooths over its
/// width, so the deflection near the seat differs by about `R b / (kappa G A)`, first order in
/// `b` (the effect issue 21 is about); the limit is still the point support.
#[test]
fn narrow_seat_reproduces_the_point_support() {
    for (track, rate) in [
        (Track::paper_table1(), 2.0),
        (Track::paper_table1_timoshenko(), 1.0),
    ] {
        let point = track.periodic_rail();
        let point_receptance = Receptance::new(&point);
        let mut worst = [0.0f64; 3];
        for (i, width) in [1e-4, 1e-5, 1e-6].into_iter().enumerate() {
            let seat = with_width(&track, width);
            let seat_receptance = Receptance::new(&seat);
            for &f in &[0.0, 50.0, 277.0, 600.0, 1100.0, 1500.0, 2500.0] {
                let lp = Cell::new(&point, f).propagation_constants();
                let ls = Cell::new(&seat, f).propagation_constants();
                // the pair as a set: at 0 Hz both waves decay alike and their order is a tie
                let direct = rel(ls[0], lp[0]).max(rel(ls[1], lp[1]));
                let swapped = rel(ls[0], lp[1]).max(rel(ls[1], lp[0]));
                worst[i] = worst[i].max(direct.min(swapped));
                for (force, response) in [(0.0, 0.0), (0.3, 0.3), (0.0, 0.3), (0.3, 1.5)] {
                    let p = point_receptance.transfer(f, force, response).unwrap();
                    let s = seat_receptance.transfer(f, force, response).unwrap();
                    worst[i] = worst[i].max(rel(s, p));
                }
                for (force, sleeper) in [(0.0, 0), (0.3, 0), (0.3, 2)] {
                    let p = point_receptance.sleeper(f, force, sleeper).unwrap();
                    let s = seat_receptance.sleeper(f, force, sleeper).unwrap();
                    worst[i] = worst[i].max(rel(s, p));
                }
            }
        }
        println!(
            "{:?}: seats of 1e-4, 1e-5, 1e-6 m vs the point: {worst:?}",
            track.rail.beam
        );
        let limit = if rate == 2.0 { 1e-10 } else { 1e-5 };
        assert!(worst[2] < limit, "{worst:?}");
        for i in 0..2 {
            let order = (worst[i] / worst[i + 1]).log10();
            assert!((order - rate).abs() < 0.1, "order {order} in b: {worst:?}");
        }
    }
}

/// The static deflection (0 Hz) of Table 1's Euler-Bernoulli rail on pads 0.16 m wide under a
/// force above a sleeper, at the sleeper, at mid-span and at the next sleeper, and of the
/// sleeper itself, against an independent solve: a finite beam of 61 sleepers in cubic
/// Hermite elements (exact for the free spans), 16 elements over each seat carrying the
/// consistent Winkler matrix `kappa int N^T N` of the pad towards its sleeper (coupling `-kappa
/// int N`), each sleeper on its ballast spring, dense LU. The FE's own error (elements on the
/// seat, `O(h^4)`) is measured by halving the seat elements: the agreement is within twice
/// that.
#[test]
fn static_deflection_with_a_width_equals_a_finite_beam_on_distributed_pads() {
    let track = Track::paper_table1();
    let width = 0.16;
    let problem = with_width(&track, width);
    let receptance = Receptance::new(&problem);
    let floquet = [
        receptance.transfer(0.0, 0.0, 0.0).unwrap().re,
        receptance.transfer(0.0, 0.0, 0.3).unwrap().re,
        receptance.transfer(0.0, 0.0, 0.6).unwrap().re,
        receptance.sleeper(0.0, 0.0, 0).unwrap().re,
    ];
    let coarse = finite_beam_static(&track, width, 8);
    let fine = finite_beam_static(&track, width, 16);
    let fe_error = (0..4)
        .map(|i| ((coarse[i] - fine[i]) / fine[0]).abs())
        .fold(0.0, f64::max);
    let error = (0..4)
        .map(|i| ((floquet[i] - fine[i]) / fine[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "static, b = {width} m: Floquet {floquet:?}, FE {fine:?}: {error:e} of the peak (FE \
         seat-element error {fe_error:e})"
    );
    assert!(
        error < 2.0 * fe_error.max(1e-12),
        "{error:e} vs {fe_error:e}"
    );
    assert!(error < 1e-6, "{error:e}");
    // and the width matters: the point support deflects differently
    let point = Receptance::new(&track.periodic_rail())
        .transfer(0.0, 0.0, 0.0)
        .unwrap()
        .re;
    println!(
        "static deflection under 1 N above a sleeper: point {point:e}, seat {width} m {:e}",
        floquet[0]
    );
    assert!(((point - floquet[0]) / point).abs() > 1e3 * error);
}

/// The independent static solve of the test above: returns the rail deflection under a unit
/// force above the middle sleeper at that sleeper, 0.3 m and 0.6 m from it, and the middle
/// sleeper's deflection [m/N].
fn finite_beam_static(track: &Track, width: f64, seat_elements: usize) -> [f64; 4] {
    let ei = track.rail.youngs_modulus * track.rail.second_moment;
    let l = track.sleeper.spacing;
    let support = track.support();
    let k_pad = support.pad.static_stiffness();
    let trackdyn::support::Seat::Sprung {
        ballast_stiffness, ..
    } = support.seat
    else {
        panic!("a sprung seat")
    };
    let kappa = k_pad / width;
    let sleepers = 61;
    let middle = sleepers / 2;
    let free_elements = 8;
    // Nodes: through each seat, then the free rail to the next seat.
    let mut x = Vec::new();
    let mut on_seat = Vec::new(); // element -> Some(sleeper)
    for s in 0..sleepers {
        let centre = (s as f64 - middle as f64) * l;
        let left = centre - 0.5 * width;
        for k in 0..seat_elements {
            x.push(left + width * k as f64 / seat_elements as f64);
            on_seat.push(Some(s));
        }
        if s + 1 < sleepers {
            let start = centre + 0.5 * width;
            let free = l - width;
            for k in 0..free_elements {
                x.push(start + free * k as f64 / free_elements as f64);
                on_seat.push(None);
            }
        } else {
            x.push(left + width);
        }
    }
    on_seat.truncate(x.len() - 1);
    let nodes = x.len();
    let n = 2 * nodes + sleepers;
    let sleeper_dof = |s: usize| 2 * nodes + s;
    let mut k = DMatrix::<f64>::zeros(n, n);
    for (e, seat) in on_seat.iter().enumerate() {
        let h = x[e + 1] - x[e];
        let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
        let b = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        for i in 0..4 {
            for j in 0..4 {
                k[(dofs[i], dofs[j])] += ei / (h * h * h) * b[i][j];
            }
        }
        if let Some(s) = seat {
            let m = [
                [156.0, 22.0 * h, 54.0, -13.0 * h],
                [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
                [54.0, 13.0 * h, 156.0, -22.0 * h],
                [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
            ];
            let integral = [h / 2.0, h * h / 12.0, h / 2.0, -h * h / 12.0];
            let u = sleeper_dof(*s);
            for i in 0..4 {
                for j in 0..4 {
                    k[(dofs[i], dofs[j])] += kappa * h / 420.0 * m[i][j];
                }
                k[(dofs[i], u)] -= kappa * integral[i];
                k[(u, dofs[i])] -= kappa * integral[i];
            }
            k[(u, u)] += kappa * h;
        }
    }
    for s in 0..sleepers {
        k[(sleeper_dof(s), sleeper_dof(s))] += ballast_stiffness;
    }
    let node_at = |position: f64| {
        x.iter()
            .position(|&xi| (xi - position).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no node at {position}"))
    };
    let mut f = DVector::<f64>::zeros(n);
    f[2 * node_at(0.0)] = 1.0;
    let w = k.lu().solve(&f).unwrap();
    [
        w[2 * node_at(0.0)],
        w[2 * node_at(0.3)],
        w[2 * node_at(0.6)],
        w[sleeper_dof(middle)],
    ]
}

/// The pinned-pinned peak of the mid-span point receptance (the rail's bending wave of
/// wavelength `2 l` with nodes above the sleepers) for widths 0, 0.1, 0.15 and 0.2 m on
/// Table 1's track, searched on a 1 Hz grid (Euler-Bernoulli: 1100-2000 Hz around the 1422 Hz
/// of a point support; Timoshenko: 800-1500 Hz). Measured (docs/pads.md): the wider seat
/// lowers the peak (Euler-Bernoulli 8.31e-10 -> 6.78e-10 m/N at 0.2 m, Timoshenko 1.77e-9 ->
/// 1.43e-9 m/N) and raises its frequency a little (1427 -> 1436 Hz, 1064 -> 1071 Hz: the free
/// span between seats is shorter).
#[test]
fn wider_seat_lowers_and_raises_the_pinned_pinned_peak() {
    for (track, band) in [
        (Track::paper_table1(), 1100..2000),
        (Track::paper_table1_timoshenko(), 800..1500),
    ] {
        let mut peaks: Vec<(f64, f64)> = Vec::new();
        for width in [0.0, 0.1, 0.15, 0.2] {
            let receptance = Receptance::new(&with_width(&track, width));
            let (f, h) = band
                .clone()
                .map(|f| {
                    let f = f as f64;
                    (f, receptance.point(f, 0.3).unwrap().norm())
                })
                .fold((0.0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
            println!(
                "{:?}, b = {width} m: pinned-pinned peak {f} Hz, |H| at mid-span {h:e} m/N",
                track.rail.beam
            );
            assert!(
                f > band.start as f64 && f < band.end as f64 - 1.0,
                "an edge: {f}"
            );
            peaks.push((f, h));
        }
        for p in peaks.windows(2) {
            assert!(p[1].1 < p[0].1, "the peak is not lower: {peaks:?}");
            assert!(p[1].0 > p[0].0, "the peak does not move up: {peaks:?}");
        }
    }
}
