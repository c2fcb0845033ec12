//! The local-nonlinearity mechanism (condensed flexibility + Newton on the contact forces +
//! response added to the trial states) gives the same histories as a monolithic reference:
//! Newton on the whole track-plus-vehicle system with a faer Cholesky of its full tangent at
//! every iteration (`tests/common/contact.rs`). Cases: a wheel over a dipped joint and over
//! corrugation deep enough to lose contact (Hertz), a four-wheel car on a sinusoid, and a wheel
//! over two hanging sleepers (unilateral ballast with a gap).

#[path = "common/contact.rs"]
mod contact_common;

use contact_common::*;
use trackdyn::contact::ContactLaw;
use trackdyn::irregularity::{DipShape, DippedJoint, RailIrregularity, RailProfile, Sinusoid};
use trackdyn::timedomain::interaction::{SupportSetup, VehicleSetup};
use trackdyn::track::Track;

const HERTZ: ContactLaw = ContactLaw::Hertz { constant: 1.153e11 };

fn compare(
    mut run: MechanismRun,
    mut reference: Reference,
    steps: usize,
    label: &str,
) -> (f64, f64, usize) {
    let mut worst = 0.0f64;
    let mut peak = 0.0f64;
    let mut open_steps = 0;
    for k in 1..=steps {
        run.step(k);
        reference.step(k);
        let a = run.interaction.forces();
        for (j, (&f, &g)) in a.iter().zip(&reference.forces).enumerate() {
            assert!(f >= 0.0, "{label} step {k} contact {j}: negative force {f}");
            peak = peak.max(g.abs());
            worst = worst.max((f - g).abs());
            if j == 0 && f == 0.0 {
                open_steps += 1;
            }
        }
    }
    let (iterations, most) = run.interaction.iteration_counts();
    println!(
        "{label}: peak force {:.1} kN, largest difference from the monolithic reference {:.2e} N \
         ({:.1e} of the peak); Newton {:.2} iterations per step, at most {most}; contact open \
         {open_steps} steps",
        peak / 1e3,
        worst,
        worst / peak,
        iterations as f64 / steps as f64
    );
    (worst / peak, peak, open_steps)
}

/// One Hertz wheel ([`wheel`]) at 30 m/s from `start` over `profile` on the 41-sleeper
/// Timoshenko track, the mechanism against the monolithic reference for `steps` steps:
/// [`compare`]'s (largest difference / peak, peak force, steps open).
fn one_wheel(start: f64, profile: RailProfile, steps: usize, label: &str) -> (f64, f64, usize) {
    let model = track_model(&Track::paper_table1_timoshenko(), 41, 4, 6.0);
    let vehicle = wheel(30.0, start);
    let setup = VehicleSetup {
        vehicle,
        contact: HERTZ,
        defects: vec![],
    };
    let run = MechanismRun::new(model, 2e-5, &[setup], &[], profile.clone(), true);
    let reference = Reference::like(
        &run,
        Some(vehicle),
        vec![RefContact::Wheel {
            law: HERTZ,
            dof: 0,
            offset: 0.0,
        }],
        profile,
    );
    compare(run, reference, steps, label)
}

#[test]
fn wheel_over_a_dipped_joint_matches_the_monolithic_reference() {
    let joint = DippedJoint::with_angle(0.0, 0.5, 0.02, DipShape::Cosine, "j").unwrap();
    let profile = RailProfile {
        parts: vec![RailIrregularity::DippedJoint(joint)],
    };
    let (relative, peak, _) = one_wheel(-1.2, profile, 4000, "dipped joint, 108 km/h");
    assert!(
        peak > 150e3,
        "the joint raises the force well above the static 98 kN: {peak}"
    );
    assert!(relative < 1e-9, "{relative:e}");
}

#[test]
fn wheel_losing_contact_on_deep_corrugation_matches_the_monolithic_reference() {
    let profile = RailProfile {
        parts: vec![RailIrregularity::Sinusoid(Sinusoid {
            wavelength: 0.06,
            amplitude: 300e-6,
            from: Some(-0.6),
            to: Some(1.8),
        })],
    };
    let (relative, _, open) = one_wheel(-1.0, profile, 4000, "deep corrugation, 108 km/h");
    assert!(
        open > 50,
        "the contact must open on this corrugation: {open} steps"
    );
    assert!(relative < 1e-8, "{relative:e}");
}

#[test]
fn four_wheel_car_matches_the_monolithic_reference() {
    let model = track_model(&Track::paper_table1_timoshenko(), 41, 4, 6.0);
    let profile = RailProfile {
        parts: vec![RailIrregularity::Sinusoid(Sinusoid {
            wavelength: 0.3,
            amplitude: 50e-6,
            from: None,
            to: None,
        })],
    };
    let vehicle = short_car(25.0, 1.0);
    let setup = VehicleSetup {
        vehicle,
        contact: HERTZ,
        defects: vec![],
    };
    let run = MechanismRun::new(model, 2e-5, &[setup], &[], profile.clone(), true);
    let vm = vehicle.model();
    let contacts = vm
        .wheel_dofs
        .iter()
        .zip(&vm.wheel_offsets)
        .map(|(&dof, &offset)| RefContact::Wheel {
            law: HERTZ,
            dof,
            offset,
        })
        .collect();
    let reference = Reference::like(&run, Some(vehicle), contacts, profile);
    let (relative, _, _) = compare(run, reference, 3000, "four-wheel car, 90 km/h");
    assert!(relative < 1e-9, "{relative:e}");
}

#[test]
fn wheel_over_hanging_sleepers_matches_the_monolithic_reference() {
    let mut model = track_model(&Track::paper_table1_timoshenko(), 41, 4, 6.0);
    let sleepers = [20usize, 22];
    let gaps = [0.5e-3, 0.0];
    let mut supports = Vec::new();
    let mut contacts = vec![RefContact::Wheel {
        law: HERTZ,
        dof: 0,
        offset: 0.0,
    }];
    for (&s, &gap) in sleepers.iter().zip(&gaps) {
        let (k, _) = remove_ballast(&mut model, s);
        let law = ContactLaw::Linear {
            stiffness: k,
            damping: 0.0,
            tension: false,
        };
        supports.push(SupportSetup {
            dof: model.mesh.sleeper_dof(s),
            gap,
            law,
            label: "hanging sleeper".into(),
        });
        contacts.push(RefContact::Support {
            law,
            dof: model.mesh.sleeper_dof(s),
            gap,
        });
    }
    let vehicle = wheel(30.0, -2.0);
    let setup = VehicleSetup {
        vehicle,
        contact: HERTZ,
        defects: vec![],
    };
    let profile = RailProfile::default();
    let run = MechanismRun::new(model, 2e-5, &[setup], &supports, profile.clone(), true);
    let reference = Reference::like(&run, Some(vehicle), contacts, profile);
    let mut run = run;
    let mut reference = reference;
    let mut worst = 0.0f64;
    let mut peak = 0.0f64;
    let mut closed = [0usize; 2];
    let mut opened_after_closing = [false; 2];
    for k in 1..=6000 {
        run.step(k);
        reference.step(k);
        for (j, (&f, &g)) in run
            .interaction
            .forces()
            .iter()
            .zip(&reference.forces)
            .enumerate()
        {
            assert!(f >= 0.0);
            peak = peak.max(g);
            worst = worst.max((f - g).abs());
            if j >= 1 {
                if f > 0.0 {
                    closed[j - 1] += 1;
                } else if closed[j - 1] > 0 {
                    opened_after_closing[j - 1] = true;
                }
            }
        }
    }
    println!(
        "hanging sleepers: largest difference {worst:.2e} N of peak {:.1} kN; sleeper contacts \
         closed {closed:?} steps, reopened {opened_after_closing:?}",
        peak / 1e3
    );
    assert!(worst < 1e-9 * peak, "{worst:e}");
    // The gapped sleeper closes under the wheel and opens again behind it.
    assert!(closed[0] > 0 && opened_after_closing[0], "{closed:?}");
}
