//! A wheel rolling on a smooth Timoshenko rail whose pads have a width (issue: the wheel rang
//! at every sleeper on point supports). On point supports the Timoshenko beam's point
//! compliance has a slope kink over each sleeper (the shear force jumps there), and the wheel
//! gets a velocity kick there: a contact-force range of some 214 N at 1 m/s against 1.3 N on
//! the Euler-Bernoulli rail (`tests/contact_timoshenko.rs`). A seat of 0.15 m spreads the pad
//! force, the kink becomes a smooth bend over the seat, and the ringing goes.

#[path = "common/contact.rs"]
mod contact_common;

use contact_common::*;
use trackdyn::contact::ContactLaw;
use trackdyn::irregularity::RailProfile;
use trackdyn::timedomain::interaction::VehicleSetup;
use trackdyn::track::Track;

const HERTZ: ContactLaw = ContactLaw::Hertz { constant: 1.153e11 };

/// The range (max - min) [N] of the contact force of a 900 kg, 98.1 kN wheel rolling on a
/// smooth rail at `speed` [m/s] from `start` [m] (static start), over the bay [0, 0.6) m.
fn smooth_rail_force_range(track: &Track, elements: usize, speed: f64, dt: f64, start: f64) -> f64 {
    let model = track_model(track, 41, elements, 6.0);
    let setup = VehicleSetup {
        vehicle: wheel(speed, start),
        contact: HERTZ,
        defects: vec![],
    };
    let mut run = MechanismRun::new(model, dt, &[setup], &[], RailProfile::default(), true);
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
                "pad width {} m, {:?} rail, {speed:.3} m/s, {e} elements per span: contact \
                 force range {r:.3} N",
                track.pad.width, track.rail.beam
            );
            r
        })
        .collect()
}

fn with_width(track: Track, width: f64) -> Track {
    let mut track = track;
    track.pad = track.pad.with_width(width);
    track
}

/// At 1 m/s on the Timoshenko rail with seats of 0.15 m the contact-force range converges
/// under mesh refinement (4, 10, 20 elements per span, within 5 %) and is half the point
/// supports' (measured: seats 111.3 / 109.7 / 110.0 N, point supports 217.6 / 213.4 / 214.0
/// N; Euler-Bernoulli on the same seats 1.058 N, on point supports 1.332 N). It does not fall
/// to the Euler-Bernoulli level: each seat is one rail element, whose shear strain is
/// constant while the pad under it makes the continuum's shear force vary across the seat, so
/// the compliance keeps a kink at the seat's edges of about half the point support's (the
/// seat element is not refined with the spans; docs/time-domain.md).
#[test]
fn a_wheel_at_1_m_per_s_rings_half_as_much_on_seats_of_a_width() {
    let timoshenko = Track::paper_table1_timoshenko();
    let seats = ranges(&with_width(timoshenko.clone(), 0.15), 1.0, 2e-4, -0.9);
    let point = ranges(&timoshenko, 1.0, 2e-4, -0.9);
    let eb = ranges(&with_width(Track::paper_table1(), 0.15), 1.0, 2e-4, -0.9);
    for r in [&seats, &point, &eb] {
        assert!((r[1] - r[2]).abs() < 0.05 * r[2], "{r:?}");
        assert!((r[0] - r[2]).abs() < 0.05 * r[2], "{r:?}");
    }
    assert!(
        seats[2] < 0.6 * point[2],
        "seats {seats:?}, point {point:?}"
    );
    assert!(eb[2] < 1.5, "{eb:?}");
}

/// At 120 km/h on the Table 1 Timoshenko track (10 elements per span), the contact-force
/// swing over a sleeper bay on seats of 0.15 m against the point supports' (printed; the
/// numbers are in docs/time-domain.md): the seats' swing is smaller.
#[test]
fn the_sleeper_passing_swing_at_120_km_h_on_seats_and_on_point_supports() {
    let speed = 120.0 / 3.6;
    let timoshenko = Track::paper_table1_timoshenko();
    let mut out = Vec::new();
    for track in [
        timoshenko.clone(),
        with_width(timoshenko, 0.15),
        Track::paper_table1(),
        with_width(Track::paper_table1(), 0.15),
    ] {
        let r = smooth_rail_force_range(&track, 10, speed, 2e-5, -2.1);
        println!(
            "120 km/h, pad width {} m, {:?}: contact force range {r:.1} N",
            track.pad.width, track.rail.beam
        );
        out.push(r);
    }
    assert!(out[1] < out[0], "{out:?}");
}
