//! Static states with contacts: hanging sleepers (issue 11) against an independent static
//! solution of an Euler-Bernoulli rail on discrete supports, and the static start of vehicles
//! on the track (no drop transient).

#[path = "common/contact.rs"]
mod contact_common;

use contact_common::*;
use nalgebra::{DMatrix, DVector};
use trackdyn::contact::ContactLaw;
use trackdyn::fe::loads::consistent_load;
use trackdyn::irregularity::RailProfile;
use trackdyn::linalg::ChainLayout;
use trackdyn::timedomain::interaction::{static_with_supports, SupportSetup, VehicleSetup};
use trackdyn::timedomain::simulation::static_deflection;
use trackdyn::track::Track;

/// Independent static solution: an Euler-Bernoulli rail with one element per sleeper span
/// (the Hermite element is exact for a uniform beam under nodal loads), each support a spring
/// `k_p k_b / (k_p + k_b)` (pad and ballast in series, the sleeper carries no load statically),
/// the supports listed in `missing` left out, a force `load` at the middle sleeper; dense
/// solve. Returns the rail deflection at every sleeper.
fn rail_on_springs(track: &Track, sleepers: usize, load: f64, missing: &[usize]) -> Vec<f64> {
    let l = track.sleeper_spacing();
    let ei = track.rail.bending_stiffness();
    let support = track.support().elements().unwrap();
    let spring = support.pad_stiffness * support.ballast_stiffness
        / (support.pad_stiffness + support.ballast_stiffness);
    let n = 2 * sleepers;
    let mut k = DMatrix::<f64>::zeros(n, n);
    let c = ei / (l * l * l);
    let element = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ];
    for e in 0..sleepers - 1 {
        for a in 0..4 {
            for b in 0..4 {
                k[(2 * e + a, 2 * e + b)] += c * element[a][b];
            }
        }
    }
    for s in 0..sleepers {
        if !missing.contains(&s) {
            k[(2 * s, 2 * s)] += spring;
        }
    }
    let mut f = DVector::<f64>::zeros(n);
    f[2 * (sleepers / 2)] = load;
    let u = k.cholesky().unwrap().solve(&f);
    (0..sleepers).map(|s| u[2 * s]).collect()
}

struct HangingCase {
    rail: Vec<f64>,
    force: f64,
}

/// The FE track (Euler-Bernoulli, 4 elements per span) with the middle sleeper's ballast a
/// unilateral contact with `gap`, 100 kN on the rail above it, solved by the contact mechanism.
fn hanging(track: &Track, sleepers: usize, gap: f64) -> HangingCase {
    let mut model = track_model(track, sleepers, 4, 0.0);
    let s = sleepers / 2;
    let (k, c) = remove_ballast(&mut model, s);
    let support = SupportSetup {
        dof: model.mesh.sleeper_dof(s),
        gap,
        law: ContactLaw::Linear {
            stiffness: k,
            damping: c,
            tension: false,
        },
        label: "hanging_sleeper[0]".into(),
    };
    let mut load = vec![0.0; model.dof_count()];
    let (dofs, w) = consistent_load(&model.mesh, &model.section, 0.0).unwrap();
    for i in 0..4 {
        load[dofs[i]] += 1.0e5 * w[i];
    }
    let (u, forces) = static_with_supports(
        &model.stiffness,
        &ChainLayout::of_mesh(&model.mesh),
        &load,
        &[support],
    )
    .unwrap();
    let mesh = model.mesh;
    HangingCase {
        rail: (0..sleepers)
            .map(|s| u[mesh.deflection_dof(mesh.sleeper_node(s))])
            .collect(),
        force: forces[0],
    }
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Issue 11: with the middle sleeper hanging by more than it would deflect, the static rail
/// deflection is that of the rail on the remaining supports (independent solution, exact for
/// Euler-Bernoulli); with `gap = 0` (tensionless, pressed down) it is the uniform track's;
/// with a gap smaller than the deflection the contact closes and the deflection lies between.
#[test]
fn hanging_sleeper_static_deflection_matches_the_rail_on_the_remaining_supports() {
    let track = Track::paper_table1();
    let sleepers = 41;
    let uniform = rail_on_springs(&track, sleepers, 1.0e5, &[]);
    let without = rail_on_springs(&track, sleepers, 1.0e5, &[sleepers / 2]);
    let peak_uniform = uniform[sleepers / 2];
    let peak_without = without[sleepers / 2];
    println!(
        "rail under 100 kN: {:.4} mm on the uniform track, {:.4} mm with the sleeper hanging",
        peak_uniform * 1e3,
        peak_without * 1e3
    );
    // Gap larger than the deflection: the support never closes.
    let open = hanging(&track, sleepers, 5e-3);
    assert_eq!(open.force, 0.0);
    let d = max_difference(&open.rail, &without);
    assert!(d < 1e-10 * peak_without, "hanging: {d:e}");
    // gap = 0: the sleeper is pressed onto its ballast: the uniform track.
    let closed = hanging(&track, sleepers, 0.0);
    assert!(closed.force > 0.0);
    let d = max_difference(&closed.rail, &uniform);
    assert!(d < 1e-10 * peak_uniform, "gap 0: {d:e}");
    // A gap smaller than the deflection of the hanging sleeper: the contact closes.
    let gap = 0.4 * peak_without;
    let partly = hanging(&track, sleepers, gap);
    let mid = partly.rail[sleepers / 2];
    println!(
        "gap {:.4} mm: rail {:.4} mm, ballast force {:.2} kN",
        gap * 1e3,
        mid * 1e3,
        partly.force / 1e3
    );
    assert!(partly.force > 0.0 && partly.force < closed.force);
    assert!(mid > peak_uniform && mid < peak_without, "{mid}");
}

/// A wheel started from the static state sits in equilibrium: its compression is the Hertz
/// deflection `(P0 / C_H)^(2/3)` on the rail's static deflection under P0 (computed
/// independently by a static solve of the track), the accelerations are zero, and at low speed
/// on a smooth rail the contact force stays at the static load: no drop transient (a wheel
/// dropped onto the rail swings by about P0). What remains is the start of the motion: a
/// moving load's quasi-static deflection moves with it, so the rail under and around it has
/// a velocity `v w'(x)` (about 1e-4 m/s at 0.5 m/s) that a state at rest lacks; the wheel on
/// the track rings at their 53 Hz bounce with a few tens of newtons (3e-4 of P0), which the
/// bound 1e-3 P0 covers with margin.
#[test]
fn wheel_starts_in_static_equilibrium_and_keeps_its_static_load_at_low_speed() {
    let track = Track::paper_table1_timoshenko();
    let model = track_model(&track, 41, 4, 6.0);
    let hertz = ContactLaw::hertz_from_wheel_radius(0.46).unwrap();
    // Above a sleeper, where the static rail slope is zero: the wheel starting at rest then
    // needs no vertical velocity to follow the rail.
    let x0 = 0.0;
    let setup = VehicleSetup {
        vehicle: wheel(0.5, x0),
        contact: hertz,
        defects: vec![],
    };
    let rail = static_deflection(&model, &[(x0, 98.1e3)], x0).unwrap();
    let mut run = MechanismRun::new(model, 2e-5, &[setup], &[], RailProfile::default(), true);
    let hertz_deflection = hertz.static_compression(98.1e3);
    let z = run.interaction.vehicle_displacement(0)[0];
    assert!(
        (z - (rail + hertz_deflection)).abs() < 1e-12,
        "{z} vs {}",
        rail + hertz_deflection
    );
    let a = run
        .track
        .acceleration()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(a < 1e-6, "track acceleration {a} m/s^2 at the static start");
    let mut worst = 0.0f64;
    for k in 1..=2000 {
        run.step(k);
        worst = worst.max((run.interaction.forces()[0] - 98.1e3).abs());
    }
    println!(
        "static start: Hertz deflection {:.2} µm on a rail deflection {:.3} mm; force within \
         {worst:.3} N of 98.1 kN over 2000 steps at 0.5 m/s",
        hertz_deflection * 1e6,
        rail * 1e3
    );
    assert!(worst < 1e-3 * 98.1e3, "{worst}");
}

/// A car started from the static state: every wheel carries `(m_c / 4 + m_b / 2 + m_w) g`
/// and, at low speed, keeps it to within the start-of-motion ripple of the test above; the
/// bodies do not move (no drop).
#[test]
fn car_starts_in_static_equilibrium() {
    let model = track_model(&Track::paper_table1_timoshenko(), 41, 4, 6.0);
    // Every wheel above a sleeper (offsets 0, 1.8, 4.2, 6.0 m).
    let vehicle = short_car(0.5, 3.6);
    let setup = VehicleSetup {
        vehicle,
        contact: ContactLaw::hertz_from_wheel_radius(0.46).unwrap(),
        defects: vec![],
    };
    let mut run = MechanismRun::new(model, 2e-5, &[setup], &[], RailProfile::default(), true);
    let p = (16_000.0 / 4.0 + 1_307.5 / 2.0 + 906.5) * 9.81;
    let z0 = run.interaction.vehicle_displacement(0).to_vec();
    for k in 1..=200 {
        run.step(k);
    }
    for f in run.interaction.forces() {
        assert!((f - p).abs() < 1e-3 * p, "{f} vs {p}");
    }
    let z = run.interaction.vehicle_displacement(0);
    let moved = z
        .iter()
        .zip(&z0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved < 1e-6, "the car moved {moved} m");
}
