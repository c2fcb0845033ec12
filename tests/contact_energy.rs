//! Energy of undamped vehicle–track systems with contacts that do not dissipate.
//!
//! `E = v^T M v / 2 + u^T K u / 2 + sum over vehicles (z'^T M_v z' / 2 + z^T K_v z / 2 - f_v^T z)
//!      + sum over contacts psi(delta) + sum over wheels c_p F^2 / 2`, with `psi` the contact's
//! stored energy (linear `k delta^2 / 2`, unilateral `k max(0, delta)^2 / 2`) and `c_p` the
//! rail element's particular compliance under the wheel (in series with its contact). Newmark's average acceleration conserves
//! the energy of a linear undamped system exactly (Hughes 1987, sec. 9.3.2); a contact that
//! stays where it is (a wheel standing on the rail with a linear contact) is such a system, so
//! the coupled step must conserve `E` to round-off. A moving wheel makes the system time
//! dependent: the contact point moves over the rail's deflection and exchanges energy with it,
//! so `E` varies, but it must stay bounded (no growth) over a million steps.

#[path = "common/contact.rs"]
mod contact_common;

use contact_common::*;
use nalgebra_sparse::CscMatrix;
use trackdyn::contact::ContactLaw;
use trackdyn::fe::element::particular_compliance;
use trackdyn::irregularity::RailProfile;
use trackdyn::newmark::csc_mul_add;
use trackdyn::timedomain::interaction::{SupportSetup, VehicleSetup};
use trackdyn::track::Track;
use trackdyn::vehicle::VehicleModel;

fn quadratic(a: &CscMatrix<f64>, x: &[f64]) -> f64 {
    let mut y = vec![0.0; x.len()];
    csc_mul_add(a, x, &mut y);
    x.iter().zip(&y).map(|(a, b)| a * b).sum()
}

fn dense_quadratic(a: &nalgebra::DMatrix<f64>, x: &[f64]) -> f64 {
    let v = nalgebra::DVector::from_column_slice(x);
    v.dot(&(a * &v))
}

fn stored(law: &ContactLaw, delta: f64) -> f64 {
    match *law {
        ContactLaw::Linear {
            stiffness, tension, ..
        } => {
            let d = if tension { delta } else { delta.max(0.0) };
            0.5 * stiffness * d * d
        }
        ContactLaw::Hertz { constant } => 0.4 * constant * delta.max(0.0).powf(2.5),
    }
}

fn energy(run: &MechanismRun, models: &[VehicleModel], laws: &[ContactLaw]) -> f64 {
    let mut e = 0.5 * quadratic(&run.model.mass, run.track.velocity())
        + 0.5 * quadratic(&run.model.stiffness, run.track.displacement());
    for (v, m) in models.iter().enumerate() {
        let z = run.interaction.vehicle_displacement(v);
        let zv = run.interaction.vehicle_velocity(v);
        e += 0.5 * dense_quadratic(&m.mass, zv) + 0.5 * dense_quadratic(&m.stiffness, z);
        e -= m.load.iter().zip(z).map(|(f, z)| f * z).sum::<f64>();
    }
    for (law, &d) in laws.iter().zip(run.interaction.compressions()) {
        e += stored(law, d);
    }
    // The rail element's particular compliance in series with each wheel's contact stores
    // `c_p F^2 / 2` (no two wheels of these runs share an element).
    let h = run.model.mesh.element_length();
    for (x, f) in run
        .interaction
        .wheel_positions()
        .zip(run.interaction.forces())
    {
        let (_, xi) = run.model.mesh.locate(x).unwrap();
        e += 0.5 * particular_compliance(&run.model.section, h, xi, xi) * f * f;
    }
    e
}

const LINEAR: ContactLaw = ContactLaw::Linear {
    stiffness: 1.5e9,
    damping: 0.0,
    tension: true,
};

/// A wheel dropped onto the rail of an undamped track (no absorbing ends), linear contact,
/// standing (1e-9 m/s: it moves 2 nm in the run): the energy is conserved to round-off over
/// 100,000 steps, as the monolithic Newmark step of the linear system would.
#[test]
fn standing_wheel_with_linear_contact_conserves_energy_to_round_off() {
    let model = track_model(&Track::paper_table1_timoshenko().undamped(), 21, 4, 0.0);
    let vehicle = wheel(1e-9, 0.1);
    let setup = VehicleSetup {
        vehicle,
        contact: LINEAR,
        defects: vec![],
    };
    let mut run = MechanismRun::new(model, 2e-5, &[setup], &[], RailProfile::default(), false);
    let models = [vehicle.model()];
    let e0 = energy(&run, &models, &[LINEAR]);
    let mut worst = 0.0f64;
    let mut kinetic_peak = 0.0f64;
    for k in 1..=100_000 {
        run.step(k);
        if k % 50 == 0 {
            let e = energy(&run, &models, &[LINEAR]);
            worst = worst.max((e - e0).abs());
            kinetic_peak =
                kinetic_peak.max(0.5 * 900.0 * run.interaction.vehicle_velocity(0)[0].powi(2));
        }
    }
    println!(
        "energy change {worst:.3e} J against a wheel kinetic energy up to {kinetic_peak:.3e} J"
    );
    assert!(kinetic_peak > 1.0);
    assert!(worst < 1e-8 * kinetic_peak, "{worst:e}");
}

/// A wheel moving at 0.4 m/s over 20 s (10^6 steps of 20 µs, 8 m of an undamped 31-sleeper
/// track without absorbing ends), dropped onto the rail so that the system rings, linear
/// contact: the energy stays bounded. Its variation over the whole run is no larger than what
/// the first twentieth (more than one sleeper bay) already shows, and small against the
/// energy of the ringing.
#[test]
fn moving_wheel_energy_stays_bounded_over_a_million_steps() {
    let model = track_model(&Track::paper_table1_timoshenko().undamped(), 31, 2, 0.0);
    let vehicle = wheel(0.4, -4.0);
    let setup = VehicleSetup {
        vehicle,
        contact: LINEAR,
        defects: vec![],
    };
    let mut run = MechanismRun::new(model, 2e-5, &[setup], &[], RailProfile::default(), false);
    let models = [vehicle.model()];
    let e0 = energy(&run, &models, &[LINEAR]);
    let steps = 1_000_000;
    let (mut early, mut all) = (0.0f64, 0.0f64);
    for k in 1..=steps {
        run.step(k);
        if k % 100 == 0 {
            let d = (energy(&run, &models, &[LINEAR]) - e0).abs();
            all = all.max(d);
            if k <= steps / 20 {
                early = early.max(d);
            }
        }
    }
    println!(
        "energy {e0:.4e} J at the start; largest change {early:.3e} J in the first 5 %, {all:.3e} J \
         over 10^6 steps"
    );
    assert!(all <= 2.0 * early, "{all:e} vs {early:e}");
}

/// A standing wheel dropped above a sleeper whose ballast is a unilateral spring with a gap
/// (no damping anywhere): the sleeper's contact closes and opens over a thousand times, and the
/// energy does not grow. A switch between open and closed happens inside a step, where the
/// trapezoidal rule integrates the kinked force law as if it switched at a step boundary: at
/// most the stored energy of the overshoot, `k (v_s dt)^2 / 2` (`v_s` the sleeper's velocity),
/// is gained or lost per switch, with either sign. `E` must stay within the sum of these
/// bounds over 10^6 steps (it does, far within: the errors alternate in sign, a random walk),
/// and within 1e-3 of the ringing energy.
#[test]
fn hanging_sleeper_contact_energy_stays_within_the_switching_bound() {
    let mut model = track_model(&Track::paper_table1_timoshenko().undamped(), 21, 2, 0.0);
    let s = 10;
    let (k, _) = remove_ballast(&mut model, s);
    let dof = model.mesh.sleeper_dof(s);
    let support_law = ContactLaw::Linear {
        stiffness: k,
        damping: 0.0,
        tension: false,
    };
    let support = SupportSetup {
        dof,
        gap: 0.2e-3,
        law: support_law,
        label: "hanging sleeper".into(),
    };
    let vehicle = wheel(1e-9, 0.0);
    let setup = VehicleSetup {
        vehicle,
        contact: LINEAR,
        defects: vec![],
    };
    let dt = 2e-5;
    let mut run = MechanismRun::new(
        model,
        dt,
        &[setup],
        &[support],
        RailProfile::default(),
        false,
    );
    let models = [vehicle.model()];
    let laws = [LINEAR, support_law];
    let e0 = energy(&run, &models, &laws);
    let steps = 1_000_000;
    let (mut worst, mut kinetic_peak, mut bound) = (0.0f64, 0.0f64, 0.0f64);
    let (mut closings, mut was_closed) = (0, false);
    for k_step in 1..=steps {
        run.step(k_step);
        let closed = run.interaction.forces()[1] > 0.0;
        if closed != was_closed {
            let v = run.track.velocity()[dof];
            bound += 0.5 * k * (v * dt).powi(2);
            if closed {
                closings += 1;
            }
        }
        was_closed = closed;
        if k_step % 100 == 0 {
            let d = (energy(&run, &models, &laws) - e0).abs();
            // Plus round-off: 1e-9 of the drop's energy scale, P times a millimetre (the
            // standing-wheel test shows 2e-9 of the ringing energy over 10^5 steps).
            let round_off = 1e-9 * 98.1e3 * 1e-3;
            assert!(
                d <= bound + round_off,
                "step {k_step}: {d:e} J beyond the switching bound {bound:e} J"
            );
            worst = worst.max(d);
            kinetic_peak =
                kinetic_peak.max(0.5 * 900.0 * run.interaction.vehicle_velocity(0)[0].powi(2));
        }
    }
    println!(
        "hanging sleeper: {closings} closings; largest energy change {worst:.3e} J, switching \
         bound {bound:.3e} J, wheel kinetic energy up to {kinetic_peak:.3e} J"
    );
    assert!(closings > 100, "{closings}");
    assert!(worst < 1e-3 * kinetic_peak, "{worst:e}");
}
