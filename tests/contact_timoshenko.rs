//! A wheel on a Timoshenko rail: the contact point's compliance includes the rail element's
//! particular (clamped-element) compliance `c_p(xi)` ([`particular_compliance`]), the
//! deflection under a point force inside an element that the element's shape functions do not
//! carry. Without it the point compliance of the mesh has a slope kink at every node (the
//! element's shear strain is constant), and a rolling wheel rings at every element boundary
//! (before this term: 230 / 250 / 330 N at 1 m/s with 4 / 10 / 20 elements per span, growing
//! under refinement; ±6 kN at 100 km/h, measured before the fix).
//!
//! - Static: a wheel standing between two nodes deflects the rail under it as the Floquet
//!   solver's static (0 Hz) point receptance of the infinite periodic track says (an
//!   independent method, no mesh), both beam theories.
//! - Moving on a smooth rail at 1 m/s and 100 km/h: the contact-force range over a sleeper bay
//!   converges under mesh refinement (4, 10, 20 elements per span); at 1 m/s on the
//!   Euler-Bernoulli rail it is the quasi-static `m v^2 p g''` of the Floquet point compliance.
//!   On the Timoshenko rail it stays at some 200 N at 1 m/s: the continuum's point compliance
//!   has a slope kink over every sleeper (point supports on a shear-deformable beam), which
//!   the FE track reproduces (tested against Floquet); the mesh no longer adds its own.

#[path = "common/contact.rs"]
mod contact_common;

use contact_common::*;
use trackdyn::contact::ContactLaw;
use trackdyn::fe::element::particular_compliance;
use trackdyn::fe::loads::consistent_load;
use trackdyn::floquet::Receptance;
use trackdyn::irregularity::RailProfile;
use trackdyn::timedomain::interaction::VehicleSetup;
use trackdyn::track::Track;

const HERTZ: ContactLaw = ContactLaw::Hertz { constant: 1.153e11 };

fn setup(speed: f64, start: f64) -> VehicleSetup {
    VehicleSetup {
        vehicle: wheel(speed, start),
        contact: HERTZ,
        defects: vec![],
    }
}

/// A wheel standing (1e-9 m/s) at `x` on 61 sleepers with `elements` per span, no absorbing
/// ends, in its static state (step 1e-4 s, smooth rail).
fn standing_wheel(track: &Track, elements: usize, x: f64) -> MechanismRun {
    let model = track_model(track, 61, elements, 0.0);
    MechanismRun::new(
        model,
        1e-4,
        &[setup(1e-9, x)],
        &[],
        RailProfile::default(),
        true,
    )
}

/// Relative errors of the FE static rail deflection under a wheel at `x` against the
/// Floquet static point receptance: (with the particular compliance, the mesh's `N^T u`
/// alone).
fn static_errors(track: &Track, elements: usize, x: f64) -> (f64, f64) {
    let run = standing_wheel(track, elements, x);
    let force = run.interaction.forces()[0];
    let rail = run.interaction.rail_displacements().next().unwrap();
    let (dofs, w) = consistent_load(&run.model.mesh, &run.model.section, x).unwrap();
    let u = run.track.displacement();
    let nodal: f64 = (0..4).map(|i| w[i] * u[dofs[i]]).sum();
    let floquet = Receptance::new(&track.periodic_rail().undamped())
        .point(0.0, x)
        .unwrap();
    let expected = floquet.re * force;
    println!(
        "{} rail, {elements} elements per span, x = {x} m: F = {force:.1} N, Floquet {:.6e} m, \
         FE {:.6e} m ({:+.2e}), N^T u alone {:.6e} m ({:+.2e}), Floquet imaginary part {:.1e}",
        beam_name(track),
        expected,
        rail,
        rail / expected - 1.0,
        nodal,
        nodal / expected - 1.0,
        floquet.im / floquet.re
    );
    (
        (rail / expected - 1.0).abs(),
        (nodal / expected - 1.0).abs(),
    )
}

#[test]
fn static_wheel_between_nodes_deflects_the_rail_as_the_floquet_static_solution() {
    // Mid-element of the second element of a span (4 elements of 0.15 m), and a point at a
    // third of an element (10 elements of 0.06 m).
    for track in [Track::paper_table1_timoshenko(), Track::paper_table1()] {
        for (elements, x) in [(4, 0.225), (10, 0.08)] {
            let (with, without) = static_errors(&track, elements, x);
            // Measured: 2e-15 .. 2e-13 (round-off); the mesh's N^T u alone is 2.9 % (4
            // elements) and 1.1 % (10) low on the Timoshenko rail, 5.9e-4 and 2.7e-5 on the
            // Euler-Bernoulli one.
            assert!(with < 1e-10, "with the particular compliance: {with:e}");
            assert!(
                without > 100.0 * with,
                "the term should matter: {without:e} vs {with:e}"
            );
        }
    }
}

/// The range (max - min) [N] of the contact force of a 900 kg, 98.1 kN wheel rolling on a
/// smooth rail at `speed` [m/s] from `start` [m] (static start), over the bay [0, 0.6) m.
fn smooth_rail_force_range(track: &Track, elements: usize, speed: f64, dt: f64, start: f64) -> f64 {
    let model = track_model(track, 41, elements, 6.0);
    let mut run = MechanismRun::new(
        model,
        dt,
        &[setup(speed, start)],
        &[],
        RailProfile::default(),
        true,
    );
    let l = track.sleeper_spacing();
    let steps = ((l - start) / speed / dt).floor() as usize;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 1..=steps {
        run.step(k);
        let x = run.interaction.wheel_positions().next().unwrap();
        if x >= 0.0 {
            let f = run.interaction.forces()[0];
            lo = lo.min(f);
            hi = hi.max(f);
        }
    }
    hi - lo
}

fn ranges(track: &Track, speed: f64, dt: f64, start: f64) -> Vec<f64> {
    [4, 10, 20]
        .iter()
        .map(|&e| {
            let r = smooth_rail_force_range(track, e, speed, dt, start);
            println!(
                "{} rail, {speed} m/s, {e} elements per span: contact force range {r:.3} N",
                beam_name(track)
            );
            r
        })
        .collect()
}

/// The static point compliance `g(x) = w(x) / F(x)` [m/N] of the FE track (a wheel standing
/// at `x`, the rail displacement under it with the particular compliance).
fn fe_point_compliance(track: &Track, elements: usize, x: f64) -> f64 {
    let run = standing_wheel(track, elements, x);
    let w = run.interaction.rail_displacements().next().unwrap();
    w / run.interaction.forces()[0]
}

/// The jump of the slope `g'(x+) - g'(x-)` [m/N per m] of a point compliance at `x`, from
/// one-sided differences over `e` and `2 e` (second order).
fn slope_jump(g: impl Fn(f64) -> f64, x: f64, e: f64) -> f64 {
    let right = (-3.0 * g(x) + 4.0 * g(x + e) - g(x + 2.0 * e)) / (2.0 * e);
    let left = (3.0 * g(x) - 4.0 * g(x - e) + g(x - 2.0 * e)) / (2.0 * e);
    right - left
}

/// Why a wheel still sees a force variation of some 200 N at 1 m/s on the Timoshenko rail:
/// the point compliance of a Timoshenko beam on point supports has a slope kink over every
/// sleeper (the support force makes a shear kink of the deflection line under it), a property
/// of the continuum model (the Floquet solution has it) which the FE track with the particular
/// compliance reproduces; between sleepers, at the element nodes, it has none (without the
/// particular compliance it had one of `2 / (kappa G A)` at every node). On the
/// Euler-Bernoulli rail the point compliance is smooth at sleepers too.
#[test]
fn timoshenko_point_compliance_kinks_over_sleepers_as_the_continuum_and_not_at_nodes() {
    let track = Track::paper_table1_timoshenko();
    let shear = trackdyn::fe::element::BeamSection::of_rail(&track.rail)
        .shear_stiffness
        .unwrap();
    let floquet = Receptance::new(&track.periodic_rail().undamped());
    let g = |x: f64| floquet.point(0.0, x).unwrap().re;
    let e = 0.015;
    let continuum = slope_jump(g, 0.0, 1e-3);
    let fe_sleeper = slope_jump(|x| fe_point_compliance(&track, 4, x), 0.0, e);
    let fe_node = slope_jump(|x| fe_point_compliance(&track, 4, x), 0.15, e);
    let continuum_node = slope_jump(g, 0.15, 1e-3);
    let euler = Track::paper_table1();
    let eb = Receptance::new(&euler.periodic_rail().undamped());
    let eb_sleeper = slope_jump(|x| eb.point(0.0, x).unwrap().re, 0.0, 1e-3);
    println!(
        "slope jump of the static point compliance [m/N/m]: over a sleeper: Floquet \
         {continuum:.4e}, FE {fe_sleeper:.4e}; at a node between sleepers: Floquet \
         {continuum_node:.2e}, FE {fe_node:.2e}; 2 / (kappa G A) = {:.4e}; Euler-Bernoulli over \
         a sleeper {eb_sleeper:.2e}",
        2.0 / shear
    );
    assert!((fe_sleeper - continuum).abs() < 0.02 * continuum.abs());
    assert!(fe_node.abs() < 0.01 * continuum.abs());
    assert!(continuum_node.abs() < 0.01 * continuum.abs());
    assert!(eb_sleeper.abs() < 0.01 * continuum.abs());
}

/// The quasi-static contact-force range of a wheel of mass `m` [kg] and load `p` [N] rolling at
/// `v` [m/s] on the smooth Euler-Bernoulli track: the wheel follows the static deflection under
/// itself, `z(x) = g(x) p + const`, so `F = p - m v^2 p g''(x)`; `g` from the Floquet static
/// point receptance sampled over a bay (second differences at 60 points).
fn quasi_static_range(track: &Track, m: f64, p: f64, v: f64) -> f64 {
    let floquet = Receptance::new(&track.periodic_rail().undamped());
    let l = track.sleeper_spacing();
    let n = 60;
    let e = l / n as f64;
    let g: Vec<f64> = (0..=n + 2)
        .map(|i| floquet.point(0.0, (i as f64 - 1.0) * e).unwrap().re)
        .collect();
    let curvature: Vec<f64> = (1..=n + 1)
        .map(|i| (g[i + 1] - 2.0 * g[i] + g[i - 1]) / (e * e))
        .collect();
    let (lo, hi) = curvature
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
            (a.min(c), b.max(c))
        });
    m * v * v * p * (hi - lo)
}

/// Measured (force range over the bay [0, 0.6) m): Euler-Bernoulli 1.332 / 1.331 / 1.331 N,
/// Timoshenko 217.6 / 213.4 / 214.0 N with 4 / 10 / 20 elements per span (before the
/// particular compliance: 230 / 250 / 330 N, growing under refinement). The Timoshenko level is
/// the continuum's: the wheel's velocity jumps by `v p dg'` over every sleeper (`dg'` the
/// point compliance's slope kink there, 4.14e-9 m/N/m: 4.1e-4 m/s) and rings on the track.
#[test]
fn wheel_at_1_m_per_s_on_a_smooth_rail_force_variation_converges_under_mesh_refinement() {
    let euler = Track::paper_table1();
    let eb = ranges(&euler, 1.0, 2e-4, -0.9);
    let ti = ranges(&Track::paper_table1_timoshenko(), 1.0, 2e-4, -0.9);
    for r in [&eb, &ti] {
        assert!((r[1] - r[2]).abs() < 0.02 * r[2], "{r:?}");
        assert!((r[0] - r[2]).abs() < 0.05 * r[2], "{r:?}");
    }
    let theory = quasi_static_range(&euler, 900.0, 98.1e3, 1.0);
    println!("Euler-Bernoulli quasi-static range m v^2 p (g''_max - g''_min): {theory:.3} N");
    assert!((eb[2] - theory).abs() < 0.05 * theory, "{eb:?} vs {theory}");
}

#[test]
fn wheel_at_100_km_h_on_a_smooth_timoshenko_rail_converges_under_mesh_refinement() {
    let speed = 100.0 / 3.6;
    let ti = ranges(&Track::paper_table1_timoshenko(), speed, 2e-5, -2.1);
    let eb = ranges(&Track::paper_table1(), speed, 2e-5, -2.1);
    // Measured: Timoshenko 6689 / 6635 / 6723 N, Euler-Bernoulli 1461.9 / 1462.1 / 1462.3 N
    // (4 / 10 / 20 elements per span); the start from the standing wheel's static state
    // rings too, the same on every mesh.
    for r in [&eb, &ti] {
        assert!((r[1] - r[2]).abs() < 0.03 * r[2], "{r:?}");
        assert!((r[0] - r[2]).abs() < 0.03 * r[2], "{r:?}");
    }
}

/// The particular compliance of the element under a wheel is what the interaction adds:
/// `rail displacement - N^T u = c_p(xi) F` (to round-off) at a static start.
#[test]
fn rail_displacement_under_the_wheel_includes_the_particular_deflection() {
    let track = Track::paper_table1_timoshenko();
    let x = 0.225;
    let model = track_model(&track, 21, 4, 0.0);
    let h = model.mesh.element_length(0);
    let (_, xi) = model.mesh.locate(x).unwrap();
    let section = model.section;
    let run = MechanismRun::new(
        model,
        1e-4,
        &[setup(1e-9, x)],
        &[],
        RailProfile::default(),
        true,
    );
    let (dofs, w) = consistent_load(&run.model.mesh, &run.model.section, x).unwrap();
    let u = run.track.displacement();
    let nodal: f64 = (0..4).map(|i| w[i] * u[dofs[i]]).sum();
    let rail = run.interaction.rail_displacements().next().unwrap();
    let expected = particular_compliance(&section, h, xi, xi) * run.interaction.forces()[0];
    assert!(
        ((rail - nodal) - expected).abs() < 1e-9 * expected,
        "{rail} {nodal} {expected}"
    );
}

fn beam_name(track: &Track) -> &'static str {
    if track.rail.shear_stiffness().is_some() {
        "Timoshenko"
    } else {
        "Euler-Bernoulli"
    }
}
