//! A wheel on sinusoidal roughness against the linear theory of wheel–rail interaction
//! (`docs/models/vehicle.md`, Thompson 2009): `dF = r / (alpha_W + alpha_C + alpha_R)` with the
//! wheel's receptance `-1 / (m w^2)`, the contact's `1 / k_H` and the rail's point receptance from
//! the Floquet solver (the infinite track), which varies over a sleeper bay.
//!
//! - With a linear contact, the amplitude of the force at the roughness frequency (least
//!   squares over whole sleeper bays, so that the sleeper-passing sidebands drop out) equals
//!   `r` times the bay average of `1 / |alpha_W + alpha_C + alpha_R(x)|` within a few per cent.
//!   The theory's receptances are those of a standing load; a moving one sees the rail's near
//!   field Doppler-shifted by about `k v` (`k` a few rad/m), a relative change of order
//!   `k v / w`. Measured at 400 Hz with 10 elements per span: +1.4, +2.6 and +9 % at 10, 20 and
//!   40 m/s (and +6 % at 200 Hz, 20 m/s). The check is at 10 m/s. A mesh of 4 elements per span
//!   is too coarse for it: between nodes its point receptance at 400 Hz is up to 15 % off the
//!   Floquet one in its real part (8 % low force at 20 m/s), while 10 and 20 agree.
//! - With Hertz contact, the contact is lost where the linear force variation exceeds the
//!   static load, and not where it stays well below; the Hertz force is never negative.

#[path = "common/contact.rs"]
mod contact_common;

use std::f64::consts::PI;

use contact_common::*;
use trackdyn::contact::ContactLaw;
use trackdyn::floquet::Receptance;
use trackdyn::irregularity::{RailIrregularity, RailProfile, Sinusoid};
use trackdyn::timedomain::interaction::VehicleSetup;
use trackdyn::track::Track;
use trackdyn::C64;

const WAVELENGTH: f64 = 0.025;
const MASS: f64 = 900.0;
const LOAD: f64 = 98.1e3;

/// `1 / |alpha_W + alpha_C + alpha_R(x)|` [N/m] at positions over one bay.
fn linear_theory(track: &Track, speed: f64, wavelength: f64, contact_stiffness: f64) -> Vec<f64> {
    let f = speed / wavelength;
    let w = 2.0 * PI * f;
    let receptance = Receptance::new(&track.periodic_rail());
    let l = track.sleeper_spacing();
    (0..24)
        .map(|i| {
            let x = l * i as f64 / 24.0;
            let rail = receptance.point(f, x).unwrap();
            let sum = C64::new(-1.0 / (MASS * w * w) + 1.0 / contact_stiffness, 0.0) + rail;
            1.0 / sum.norm()
        })
        .collect()
}

struct Outcome {
    amplitude: f64,
    min_force: f64,
    open_steps: usize,
}

/// Runs the wheel over the roughness `amplitude` [m] and fits the force at the roughness
/// frequency over the last three sleeper bays.
fn run(
    track: &Track,
    law: ContactLaw,
    amplitude: f64,
    speed: f64,
    wavelength: f64,
    elements: usize,
) -> Outcome {
    let model = track_model(track, 101, elements, 18.0);
    let dt = 2e-5;
    // The roughness starts at x = -3.0125 m, so the wheel starts at a crest (no vertical
    // velocity needed at t = 0).
    let from = -3.0 - wavelength / 4.0;
    let profile = RailProfile {
        parts: vec![RailIrregularity::Sinusoid(Sinusoid {
            wavelength,
            amplitude,
            from: Some(from),
            to: None,
        })],
    };
    let setup = VehicleSetup {
        vehicle: wheel(speed, -3.0),
        contact: law,
        defects: vec![],
    };
    let mut run = MechanismRun::new(model, dt, &[setup], &[], profile, true);
    let bay_time = track.sleeper_spacing() / speed;
    let steps = (6.0 * bay_time / dt).round() as usize;
    let fit_from = steps - (3.0 * bay_time / dt).round() as usize;
    let w = 2.0 * PI * speed / wavelength;
    // Normal equations of F = a cos + b sin + c.
    let mut normal = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    let mut min_force = f64::INFINITY;
    let mut open_steps = 0;
    for k in 1..=steps {
        run.step(k);
        let f = run.interaction.forces()[0];
        assert!(
            f >= 0.0 || law.has_tension(),
            "negative Hertz force {f} at step {k}"
        );
        if k > fit_from {
            let t = k as f64 * dt;
            let basis = nalgebra::Vector3::new((w * t).cos(), (w * t).sin(), 1.0);
            normal += basis * basis.transpose();
            rhs += basis * f;
        }
        if k * 6 > steps {
            min_force = min_force.min(f);
            if f == 0.0 {
                open_steps += 1;
            }
        }
    }
    let coefficients = normal.lu().solve(&rhs).unwrap();
    Outcome {
        amplitude: coefficients[0].hypot(coefficients[1]),
        min_force,
        open_steps,
    }
}

#[test]
fn force_amplitude_on_small_roughness_matches_the_linear_receptance_theory() {
    let track = Track::paper_table1_timoshenko();
    let hertz = ContactLaw::hertz_from_wheel_radius(0.46).unwrap();
    let k_h = hertz.linearised_stiffness(LOAD);
    let law = ContactLaw::Linear {
        stiffness: k_h,
        damping: 0.0,
        tension: true,
    };
    let speed = 10.0;
    let theory = linear_theory(&track, speed, WAVELENGTH, k_h);
    let mean = theory.iter().sum::<f64>() / theory.len() as f64;
    let (lo, hi) = theory
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let r = 5e-6;
    let outcome = run(&track, law, r, speed, WAVELENGTH, 10);
    let expected = r * mean;
    println!(
        "{} Hz: force amplitude {:.1} N; linear theory {:.1} N (bay average; {:.1} .. {:.1} N over \
         the bay); ratio {:.4}",
        speed / WAVELENGTH,
        outcome.amplitude,
        expected,
        r * lo,
        r * hi,
        outcome.amplitude / expected
    );
    assert!((outcome.amplitude / expected - 1.0).abs() < 0.03);
}

#[test]
fn contact_is_lost_where_the_linear_force_variation_exceeds_the_static_load() {
    let track = Track::paper_table1_timoshenko();
    let hertz = ContactLaw::hertz_from_wheel_radius(0.46).unwrap();
    // 20 m/s, 5 cm (400 Hz): the threshold with margins of 30 % either side does not need
    // the fine mesh.
    let (speed, wavelength) = (20.0, 0.05);
    let theory = linear_theory(&track, speed, wavelength, hertz.linearised_stiffness(LOAD));
    let (lo, hi) = theory
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    // Below: the largest linear variation over the bay is 0.7 P0.
    let below = run(&track, hertz, 0.7 * LOAD / hi, speed, wavelength, 4);
    // Above: the smallest linear variation over the bay is 1.3 P0.
    let above = run(&track, hertz, 1.3 * LOAD / lo, speed, wavelength, 4);
    println!(
        "0.7 P0 predicted: smallest force {:.1} kN, open {} steps; 1.3 P0 predicted: open {} steps",
        below.min_force / 1e3,
        below.open_steps,
        above.open_steps
    );
    assert_eq!(below.open_steps, 0);
    assert!(below.min_force > 0.0);
    assert!(above.open_steps > 0);
}
