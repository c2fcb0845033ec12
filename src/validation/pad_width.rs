//! What the pad's width does to the track in the frequency domain (issue 21,
//! `docs/models/physics.md`, "Pads with a width"): the receptance above a sleeper and at
//! mid-span, the pinned-pinned peak and the EN 15461 decay rate for widths 0, 0.1, 0.15 and
//! 0.2 m on Table 1's track (Euler-Bernoulli, the paper's, and Timoshenko), and two checks of
//! the seat's cell (the point support as its limit, determinant 1).

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::CheckRow;
use crate::decay_rate::{self, DecayRates};
use crate::error::Result;
use crate::floquet::{self, Cell, RailLoad, Receptance};
use crate::track::Track;

/// The widths of the study [m].
pub const WIDTHS: [f64; 4] = [0.0, 0.1, 0.15, 0.2];

/// One width's curves on one track.
#[derive(Debug, Clone)]
pub struct WidthCurves {
    /// The pad's width [m].
    pub width: f64,
    /// Frequencies of the receptances [Hz].
    pub frequency_hz: Vec<f64>,
    /// Point receptance above a sleeper (`x = 0`) [m/N].
    pub above_sleeper: Vec<C64>,
    /// Point receptance at mid-span (`x = l/2`) [m/N].
    pub mid_span: Vec<C64>,
    /// The pinned-pinned peak of `|mid_span|` in the study's window: frequency [Hz] and height
    /// [m/N].
    pub pinned_pinned: (f64, f64),
    /// `|above_sleeper|` at that frequency [m/N].
    pub above_sleeper_at_peak: f64,
    /// One-third-octave EN 15461 decay rates (force at mid-span) [dB/m].
    pub decay: DecayRates,
}

/// The width study of `track` (its pad spread over each of [`WIDTHS`]): receptances from
/// `step_hz` to `to_hz` [Hz] on a grid of `step_hz`, the pinned-pinned peak searched in
/// `window_hz` [Hz], decay rates in the one-third-octave bands inside `decay_band_hz` [Hz]
/// (2 Hz lines).
pub fn width_study(
    track: &Track,
    to_hz: f64,
    step_hz: f64,
    window_hz: (f64, f64),
    decay_band_hz: (f64, f64),
) -> Result<Vec<WidthCurves>> {
    let grid = floquet::frequency_grid(step_hz, to_hz, step_hz)?;
    let decay_grid = floquet::frequency_grid(decay_band_hz.0, decay_band_hz.1, 2.0)?;
    WIDTHS
        .iter()
        .map(|&width| {
            let mut t = track.clone();
            t.pad.width = width;
            t.validate()?;
            let receptance = Receptance::new(&t.periodic_rail());
            let spacing = t.sleeper_spacing();
            let pairs = grid
                .par_iter()
                .map(|&f| {
                    Ok((
                        receptance.point(f, 0.0)?,
                        receptance.point(f, 0.5 * spacing)?,
                    ))
                })
                .collect::<Result<Vec<_>>>()?;
            let (above_sleeper, mid_span): (Vec<C64>, Vec<C64>) = pairs.into_iter().unzip();
            let (peak_f, peak_h) = grid
                .iter()
                .zip(&mid_span)
                .filter(|(f, _)| (window_hz.0..=window_hz.1).contains(*f))
                .map(|(&f, h)| (f, h.norm()))
                .fold((0.0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
            let above_sleeper_at_peak = receptance.point(peak_f, 0.0)?.norm();
            let decay = floquet::decay::track_decay(&t, &decay_grid, RailLoad::Both)?;
            let decay = decay_rate::third_octave(
                &decay.frequency_hz,
                &decay.distances,
                &decay.responses,
                5,
            )?;
            Ok(WidthCurves {
                width,
                frequency_hz: grid.clone(),
                above_sleeper,
                mid_span,
                pinned_pinned: (peak_f, peak_h),
                above_sleeper_at_peak,
                decay,
            })
        })
        .collect()
}

/// The checks of the seat's cell on Table 1's Euler-Bernoulli track: a seat of 1e-6 m gives
/// the point support's propagation constants and receptances (the difference is `O(b^2)`,
/// 6e-12 measured; tolerance 1e-10), and the cell of a 0.15 m seat has determinant 1
/// (reciprocity; tolerance 1e-9, round-off of the 4x4 products).
pub fn checks() -> Result<Vec<CheckRow>> {
    let track = Track::paper_table1();
    let point = track.periodic_rail();
    let mut narrow = track.clone();
    narrow.pad.width = 1e-6;
    let seat = narrow.periodic_rail();
    let (rp, rs) = (Receptance::new(&point), Receptance::new(&seat));
    let mut worst: f64 = 0.0;
    for f in [0.0, 100.0, 500.0, 1000.0, 1500.0, 2500.0] {
        for (force, response) in [(0.0, 0.0), (0.3, 0.3), (0.0, 1.5)] {
            let p = rp.transfer(f, force, response)?;
            worst = worst.max((rs.transfer(f, force, response)? - p).norm() / p.norm());
        }
    }
    let mut wide = track.clone();
    wide.pad.width = 0.15;
    let wide = wide.periodic_rail();
    let det_error = [10.0, 277.0, 1000.0, 2500.0]
        .iter()
        .map(|&f| (Cell::new(&wide, f).transfer.determinant() - 1.0).norm())
        .fold(0.0, f64::max);
    Ok(vec![
        CheckRow {
            name: "pad width: a 1e-6 m seat vs the point support (receptance, 0-2500 Hz)".into(),
            expected: "0".into(),
            computed: format!("{worst:.2e}"),
            deviation: format!("{worst:.2e}"),
            tolerance: "1e-10".into(),
            passed: worst < 1e-10,
            note: "the seat's load is symmetric about the sleeper: O(b^2) on an \
                   Euler-Bernoulli rail (docs/models/physics.md, Pads with a width)"
                .into(),
        },
        CheckRow {
            name: "pad width: det T of the cell with 0.15 m seats".into(),
            expected: "1".into(),
            computed: format!("1 + {det_error:.2e}"),
            deviation: format!("{det_error:.2e}"),
            tolerance: "1e-9".into(),
            passed: det_error < 1e-9,
            note: "the cell with a distributed pad is reciprocal; round-off of the 4x4 \
                   products"
                .into(),
        },
    ])
}
