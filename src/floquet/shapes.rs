//! Floquet wave shapes along several cells (the paper's Fig. 2): rail displacement and sleeper
//! displacements of one free wave, at times 0, T/8, T/4 and 3T/8 of its period.

use num_complex::Complex64 as C64;

use super::cell::Cell;
use super::waves::WaveBasis;
use crate::error::{Error, Result};
use crate::track::PeriodicRail;

/// Fractions of the period at which the paper's Fig. 2 shows the wave.
pub const FIG2_TIME_FRACTIONS: [f64; 4] = [0.0, 0.125, 0.25, 0.375];

/// One Floquet wave drawn along the track.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WaveShape {
    /// Frequency [Hz].
    pub frequency_hz: f64,
    /// Which wave: 0 = least attenuated, 1 = the other.
    pub wave: usize,
    /// Real part of the propagation constant [rad/m].
    pub re_lambda: f64,
    /// Imaginary part of the propagation constant [1/m] (> 0: decays towards +x).
    pub im_lambda: f64,
    /// Times of the snapshots as fractions of the period `T = 1/f`.
    pub time_fractions: Vec<f64>,
    /// Rail positions [m].
    pub x_rail: Vec<f64>,
    /// Sleeper positions [m].
    pub x_sleeper: Vec<f64>,
    /// Rail displacement at each time (rows) and position (columns), normalised so that the
    /// largest rail amplitude shown is 1 [-], positive downward.
    pub rail: Vec<Vec<f64>>,
    /// Sleeper displacement at each time and sleeper, same normalisation [-].
    pub sleeper: Vec<Vec<f64>>,
}

/// The wave `wave` (0 or 1) at `frequency_hz` over `cells` cells from `x = 0`, sampled at
/// `points_per_cell` points per cell.
pub fn wave_shape(
    track: &PeriodicRail,
    frequency_hz: f64,
    wave: usize,
    cells: usize,
    points_per_cell: usize,
) -> Result<WaveShape> {
    super::receptance::check_frequency(frequency_hz)?;
    track.support.pad.check_frequency(frequency_hz)?;
    track.support.pad.require_point("the Floquet wave shapes")?;
    if wave > 1 {
        return Err(Error::invalid(
            "wave",
            wave,
            "must be 0 (least attenuated) or 1",
        ));
    }
    if !(1..=1000).contains(&cells) || !(2..=1000).contains(&points_per_cell) {
        return Err(Error::invalid(
            "cells",
            format!("{cells} cells x {points_per_cell} points"),
            "need 1..=1000 cells and 2..=1000 points per cell",
        ));
    }
    let cell = Cell::new(track, frequency_hz);
    let spacing = cell.spacing;
    let transmissibility = cell.transmissibility;
    let basis = WaveBasis::new(cell)?;
    let z = basis.multipliers[wave];
    let lambda = super::cell::lambda_from_multiplier(z, spacing);
    let mut x_rail = Vec::new();
    let mut complex_rail = Vec::new();
    let local: Vec<C64> = (0..points_per_cell)
        .map(|k| basis.state_in_cell(wave, spacing * k as f64 / points_per_cell as f64)[0])
        .collect();
    for n in 0..=cells {
        let factor = z.powi(n as i32);
        let count = if n == cells { 1 } else { points_per_cell };
        for (k, w) in local.iter().take(count).enumerate() {
            x_rail.push(spacing * (n as f64 + k as f64 / points_per_cell as f64));
            complex_rail.push(w * factor);
        }
    }
    let x_sleeper: Vec<f64> = (0..=cells).map(|n| n as f64 * spacing).collect();
    let complex_sleeper: Vec<C64> = (0..=cells)
        .map(|n| local[0] * z.powi(n as i32) * transmissibility)
        .collect();
    // Normalise: largest rail amplitude 1, and the rail above the first sleeper real positive
    // (or the largest point, if that one is a node).
    let (peak_index, peak) = complex_rail
        .iter()
        .enumerate()
        .map(|(i, w)| (i, w.norm()))
        .fold((0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
    if !(peak > 0.0 && peak.is_finite()) {
        return Err(Error::Numerical(format!(
            "the wave shape at {frequency_hz} Hz has no finite amplitude"
        )));
    }
    let reference = if complex_rail[0].norm() > 1e-3 * peak {
        complex_rail[0]
    } else {
        complex_rail[peak_index]
    };
    let scale = reference.conj() / (reference.norm() * peak);
    let snapshot = |values: &[C64], fraction: f64| -> Vec<f64> {
        let phase = C64::from_polar(1.0, 2.0 * std::f64::consts::PI * fraction);
        values.iter().map(|w| (w * scale * phase).re).collect()
    };
    Ok(WaveShape {
        frequency_hz,
        wave,
        re_lambda: lambda.re,
        im_lambda: lambda.im,
        time_fractions: FIG2_TIME_FRACTIONS.to_vec(),
        x_rail,
        x_sleeper,
        rail: FIG2_TIME_FRACTIONS
            .iter()
            .map(|&t| snapshot(&complex_rail, t))
            .collect(),
        sleeper: FIG2_TIME_FRACTIONS
            .iter()
            .map(|&t| snapshot(&complex_sleeper, t))
            .collect(),
    })
}
