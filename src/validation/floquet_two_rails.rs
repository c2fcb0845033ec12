//! Checks of the two-rail track in the frequency domain (`docs/models/two_rails.md`): the
//! band edges of the antisymmetric (roll) family against the paper's bracketed Table 3 values
//! (`validation/two_rails.toml`), the receptances of the loaded and the other rail against the
//! independent reference numbers of `docs/models/two_rails.md`, and the special cases that must
//! hold to round-off: the same force on both rails is the one-rail model, and a sleeper that cannot
//! roll gives the pad on a fixed seat as the antisymmetric support.

use super::{band_checks, CheckRow};
use crate::error::{Error, Result};
use crate::floquet::{self, RailLoad, Receptance, TrackReceptance};
use crate::support::{Seat, Support};
use crate::track::{Motion, PeriodicRail, Rails, Track};

/// The two-rail checks file, compiled in.
pub const TWO_RAIL_CHECKS_TOML: &str = include_str!("../../validation/two_rails.toml");

/// Relative difference allowed where two computations must agree to round-off.
pub const ROUND_OFF: f64 = 1e-12;

/// The reference receptances at 100 Hz, a unit force above a sleeper on the left rail, Table 1
/// damping (computed independently of trackdyn: `docs/models/two_rails.md`, "Numbers"): (beam,
/// |left| [m/N], |right| [m/N]).
pub const REFERENCE_100_HZ: [(&str, f64, f64); 2] = [
    ("Euler-Bernoulli", 5.67e-9, 1.63e-10),
    ("Timoshenko", 6.02e-9, 1.69e-10),
];

/// The reference is printed to three digits: half a unit of the last one is up to 0.3 %; 0.5 %
/// allowed.
pub const REFERENCE_RELATIVE_TOLERANCE: f64 = 5e-3;

/// The Table 1 track on two rails with an Euler-Bernoulli (`timoshenko = false`) or
/// Timoshenko rail.
pub fn table1_two_rails(timoshenko: bool) -> Track {
    let mut track = if timoshenko {
        Track::paper_table1_timoshenko()
    } else {
        Track::paper_table1()
    };
    track.rails = Rails::Two;
    track
}

/// The one-rail problem of the `motion` family of `track`.
pub fn family(track: &Track, motion: Motion) -> Result<PeriodicRail> {
    track
        .families()
        .into_iter()
        .find(|f| f.motion == motion)
        .map(|f| f.problem)
        .ok_or_else(|| Error::Numerical(format!("the track has no {} family", motion.as_str())))
}

/// The band edges of the antisymmetric family of `track` (a two-rail Table 1 track) against
/// `validation/two_rails.toml`.
pub fn antisymmetric_band_checks(track: &Track) -> Result<Vec<CheckRow>> {
    band_checks(
        TWO_RAIL_CHECKS_TOML,
        "validation/two_rails.toml",
        &family(track, Motion::Antisymmetric)?,
    )
}

fn relative(a: crate::C64, b: crate::C64) -> f64 {
    (a - b).norm() / b.norm()
}

fn round_off_row(name: &str, worst: f64, note: &str) -> CheckRow {
    CheckRow {
        name: name.into(),
        expected: "0 (identity)".into(),
        computed: format!("{worst:.1e} (largest relative difference)"),
        deviation: format!("{worst:.1e}"),
        tolerance: format!("{ROUND_OFF:.0e}"),
        passed: worst.is_finite() && worst <= ROUND_OFF,
        note: note.into(),
    }
}

/// The receptance checks: the reference numbers at 100 Hz and the two identities, over
/// `frequencies_hz`, above a sleeper and at mid-span, both beams.
pub fn receptance_checks(frequencies_hz: &[f64]) -> Result<Vec<CheckRow>> {
    let mut rows = Vec::new();
    for (timoshenko, (beam, left, right)) in [false, true].into_iter().zip(REFERENCE_100_HZ) {
        let track = table1_two_rails(timoshenko);
        let r = TrackReceptance::new(&track)?.at(100.0, 0.0, 0.0, 0, RailLoad::Left)?;
        let other = r.other_rail.unwrap_or_default();
        for (what, computed, expected) in [
            ("loaded rail", r.rail.norm(), left),
            ("other rail", other.norm(), right),
        ] {
            let deviation = computed / expected - 1.0;
            rows.push(CheckRow {
                name: format!(
                    "two rails, {beam}: |{what}| at 100 Hz, force on the left rail above a sleeper"
                ),
                expected: format!("{expected:.3e} m/N"),
                computed: format!("{computed:.4e} m/N"),
                deviation: format!("{:+.2} %", 100.0 * deviation),
                tolerance: format!("{:.1} %", 100.0 * REFERENCE_RELATIVE_TOLERANCE),
                passed: deviation.abs() <= REFERENCE_RELATIVE_TOLERANCE,
                note: "docs/models/two_rails.md (independent reference computation, three digits)"
                    .into(),
            });
        }
    }
    let mut worst_both = 0.0f64;
    let mut worst_fixed = 0.0f64;
    for timoshenko in [false, true] {
        let one = if timoshenko {
            Track::paper_table1_timoshenko()
        } else {
            Track::paper_table1()
        };
        let two = table1_two_rails(timoshenko);
        let mut no_roll = two.clone();
        no_roll.sleeper.roll = false;
        let fixed_seat = PeriodicRail {
            support: Support {
                pad: no_roll.pad.clone(),
                seat: Seat::Fixed,
            },
            ..no_roll.periodic_rail()
        };
        for x in [0.0, 0.5 * one.sleeper_spacing()] {
            let reference = Receptance::new(&one.periodic_rail()).sweep(frequencies_hz, x, x)?;
            let both =
                TrackReceptance::new(&two)?.sweep(frequencies_hz, x, x, None, RailLoad::Both)?;
            let left = TrackReceptance::new(&no_roll)?.sweep(
                frequencies_hz,
                x,
                x,
                None,
                RailLoad::Left,
            )?;
            let antisymmetric = Receptance::new(&fixed_seat).sweep(frequencies_hz, x, x)?;
            let other_both = both.other_rail.clone().unwrap_or_default();
            let other_left = left.other_rail.clone().unwrap_or_default();
            for i in 0..frequencies_hz.len() {
                worst_both = worst_both
                    .max(relative(both.rail[i], reference.rail[i]))
                    .max(relative(other_both[i], reference.rail[i]))
                    .max(relative(both.sleeper[i], reference.sleeper[i]));
                worst_fixed = worst_fixed.max(relative(
                    left.rail[i] - other_left[i],
                    antisymmetric.rail[i],
                ));
            }
        }
    }
    let range = match (frequencies_hz.first(), frequencies_hz.last()) {
        (Some(a), Some(b)) => format!("{a}-{b} Hz"),
        _ => String::from("no frequencies"),
    };
    rows.push(round_off_row(
        "two rails, --rail both equals the one-rail model",
        worst_both,
        &format!(
            "loaded rail, other rail and seat vs the one-rail (half-track) receptance, both beams, \
             above a sleeper and at mid-span, {range}: the same force on both rails excites the \
             symmetric family only, which is the one-rail model"
        ),
    ));
    rows.push(round_off_row(
        "two rails, roll = false: left - right is the rail on fixed seats",
        worst_fixed,
        &format!(
            "a sleeper that cannot roll holds its seats in the antisymmetric motion, whose support \
             is then the pad alone (docs/models/two_rails.md); both beams, above a sleeper and at mid-span, \
             {range}"
        ),
    ));
    Ok(rows)
}

/// Every two-rail frequency-domain check; `quick` uses a coarser frequency grid.
pub fn two_rail_checks(quick: bool) -> Result<Vec<CheckRow>> {
    let mut rows = antisymmetric_band_checks(&table1_two_rails(false))?;
    let step = if quick { 50.0 } else { 5.0 };
    rows.extend(receptance_checks(&floquet::frequency_grid(
        5.0, 2500.0, step,
    )?)?);
    Ok(rows)
}
