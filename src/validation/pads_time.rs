//! Pads in the time domain against the Floquet solver (issue 10, item 7): the FFT receptance of
//! a hammer blow on the meshed track with the EVA pad of set A (a Maxwell pad, integrated as
//! internal branch forces) and with the fractional-Zener EVA pad (a Prony series fitted over
//! the run's band) against the Floquet receptance of the infinite track with the same law, with
//! the tolerances of the issue-4 cross-checks ([`cross::Tolerances`]: 0.5 dB, 5 degrees over
//! 30-2500 Hz); a fitted pad is allowed its fit error on top (`20 log10(1 + e_|k|)` dB and its
//! phase error).
//!
//! The semi-discrete identity behind it (the run equals the frequency-domain receptance of the
//! same finite-element model at the warped frequency, to 1e-9) is `tests/pad_time_domain.rs`.

use rayon::prelude::*;

use super::cross::{self, impulse_comparison, ReceptanceComparison, RunSettings};
use super::pads::{EVA_FRACTIONAL_SCENARIO, EVA_SCENARIO};
use super::CheckRow;
use crate::error::Result;
use crate::fe::pad_branches::{run_band_hz, TimeDomainPad};
use crate::scenario::Scenario;

/// Duration of the hammer-blow runs of [`cross::impulse_comparison`] [s].
const IMPULSE_DURATION: f64 = 0.4;

/// Rows and overlay comparisons of the time-domain pad checks (rail under the load and sleeper
/// nearest it, for both pads), run in parallel.
pub fn time_domain_checks() -> Result<(Vec<CheckRow>, Vec<ReceptanceComparison>)> {
    let settings = RunSettings::default();
    let cases = [
        (EVA_SCENARIO, "EVA pad (set A, maxwell)"),
        (
            EVA_FRACTIONAL_SCENARIO,
            "EVA pad (fractional-zener, fitted)",
        ),
    ];
    let results: Vec<(Vec<CheckRow>, Vec<ReceptanceComparison>)> = cases
        .par_iter()
        .map(|&(text, label)| -> Result<_> {
            let track = Scenario::from_str(text, std::path::Path::new("pad.toml"))?.track;
            let pad = TimeDomainPad::of(
                &track.pad,
                Some(run_band_hz(settings.time_step, IMPULSE_DURATION)),
                Some(settings.time_step),
            )?;
            let comparisons = impulse_comparison(&track, label, 0.0, &settings)?;
            let (extra_db, extra_deg) = if pad.is_fitted() {
                (
                    20.0 * (1.0 + pad.fit.error.magnitude).log10(),
                    pad.fit.error.phase_deg,
                )
            } else {
                (0.0, 0.0)
            };
            let mut rows = Vec::new();
            for c in &comparisons {
                for mut row in cross::impulse_rows(c) {
                    let is_phase = row.name.contains("phase");
                    let (base, extra, unit) = if is_phase {
                        (cross::Tolerances::IMPULSE_DEG, extra_deg, "deg")
                    } else {
                        (cross::Tolerances::IMPULSE_DB, extra_db, "dB")
                    };
                    let worst = if is_phase {
                        c.worst_deg.0
                    } else {
                        c.worst_db.0
                    };
                    row.passed = worst.abs() <= base + extra;
                    row.name = format!("pad in the time domain: {}", row.name);
                    if pad.is_fitted() {
                        row.tolerance = format!("{base} + fit error {extra:.3} {unit}");
                        row.note = format!("{}; {}", row.note, pad.note);
                    }
                    rows.push(row);
                }
            }
            Ok((rows, comparisons.to_vec()))
        })
        .collect::<Result<_>>()?;
    let mut rows = Vec::new();
    let mut comparisons = Vec::new();
    for (r, c) in results {
        rows.extend(r);
        comparisons.extend(c);
    }
    Ok((rows, comparisons))
}
