//! Frequency-domain solver of the **infinite periodic track** (Floquet theory).
//!
//! - [`cell`]: the cell transfer matrix and the propagation constants `lambda` of the two
//!   Floquet waves (any beam), with the branch choice documented there;
//! - [`seat`]: the seat of a pad with a width, the rail on the pad's distributed foundation
//!   with its sleeper eliminated (the cell, receptance, bands, decay and wave shapes take it;
//!   the moving load, the Brillouin-zone receptance and the closed form refuse a width);
//! - [`closed_form`]: the paper's dispersion relation (3.11) for Euler-Bernoulli rails;
//! - [`bands`]: passing and stopping bands, band edges by root finding, Table 3 modes;
//! - [`shapes`]: Floquet wave shapes of rail and sleepers (Fig. 2);
//! - [`receptance`]: exact point and transfer receptance by the wave method;
//! - [`bloch`]: the same receptance by Brillouin-zone integration (independent check);
//! - [`track_receptance`]: the receptance of the whole track, one rail or two (the two-rail
//!   track from its symmetric and antisymmetric families);
//! - [`decay`]: the track decay rate (EN 15461) of the infinite track and the Floquet wave
//!   decay;
//! - [`dispersion`] and [`pad_study`]: frequency sweeps, in parallel with rayon;
//! - [`study`]: pad studies against stiffness, temperature or preload (curves and band edges).

pub mod bands;
pub mod beam;
pub mod bloch;
pub mod cell;
pub mod closed_form;
pub mod decay;
pub mod moving;
pub mod receptance;
pub mod seat;
pub mod shapes;
pub mod study;
pub mod track_receptance;
pub mod waves;

use num_complex::Complex64 as C64;
use rayon::prelude::*;

pub use bands::{bands, bands_between, BandEdge, Bands, Phase};
pub use cell::{decay_db_per_m, Cell};
pub use receptance::{LoadedTrack, Receptance, ReceptanceSweep};
pub use shapes::{wave_shape, WaveShape};
pub use study::{dynamic_stiffness_curves, pad_study_of, PadStudy, PadVariable};
pub use track_receptance::{
    FamilyResponse, FamilyWeights, RailLoad, TrackReceptance, TrackReceptanceSweep, TrackResponse,
    TwoRailResponse,
};

use crate::error::{Error, Result};
use crate::track::{PeriodicRail, Track};

/// Propagation constants of both waves over a frequency sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersion {
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// `lambda` [1/m] of wave 0 (least attenuated) and wave 1 at each frequency.
    pub lambda: [Vec<C64>; 2],
}

/// Propagation constants at one frequency [Hz], least attenuated first (see [`cell`]).
pub fn propagation_constants(track: &PeriodicRail, frequency_hz: f64) -> Result<[C64; 2]> {
    receptance::check_frequency(frequency_hz)?;
    track.support.pad.check_frequency(frequency_hz)?;
    Ok(Cell::new(track, frequency_hz).propagation_constants())
}

/// Propagation constants over `frequencies_hz`, in parallel.
pub fn dispersion(track: &PeriodicRail, frequencies_hz: &[f64]) -> Result<Dispersion> {
    if let Some(&bad) = frequencies_hz
        .iter()
        .find(|f| !(f.is_finite() && **f >= 0.0))
    {
        return Err(Error::invalid(
            "frequency",
            bad,
            "must be a finite frequency >= 0 [Hz]",
        ));
    }
    track.support.pad.check_frequencies(frequencies_hz)?;
    let pairs: Vec<[C64; 2]> = frequencies_hz
        .par_iter()
        .with_min_len(256)
        .map(|&f| Cell::new(track, f).propagation_constants())
        .collect();
    Ok(Dispersion {
        frequency_hz: frequencies_hz.to_vec(),
        lambda: [
            pairs.iter().map(|p| p[0]).collect(),
            pairs.iter().map(|p| p[1]).collect(),
        ],
    })
}

/// Dynamic stiffness `1/H` [N/m] of the loaded rail at `force_x` over `frequencies_hz` for
/// each pad stiffness [N/m] (the paper's Fig. 4), with the track's default load (one rail: the
/// half-track; two rails: a force on the left rail, both families), computed in parallel over
/// all (pad, frequency) pairs. Row `i` belongs to `pad_stiffnesses[i]`.
pub fn pad_study(
    track: &Track,
    pad_stiffnesses: &[f64],
    frequencies_hz: &[f64],
    force_x: f64,
) -> Result<Vec<Vec<C64>>> {
    let load = TrackReceptance::new(track)?.default_load();
    pad_study_with_load(track, pad_stiffnesses, frequencies_hz, force_x, load)
}

/// As [`pad_study`], with the load given (`RailLoad::Both` on a two-rail track: the
/// symmetric family only).
pub fn pad_study_with_load(
    track: &Track,
    pad_stiffnesses: &[f64],
    frequencies_hz: &[f64],
    force_x: f64,
    load: RailLoad,
) -> Result<Vec<Vec<C64>>> {
    let tracks: Vec<TrackReceptance> = pad_stiffnesses
        .iter()
        .map(|&k| {
            track
                .with_pad_stiffness(k)
                .and_then(|t| TrackReceptance::new(&t))
        })
        .collect::<Result<_>>()?;
    dynamic_stiffness_curves(&tracks, frequencies_hz, force_x, load)
}

/// Most frequencies a sweep may have.
pub const MAX_SWEEP_POINTS: usize = 10_000_000;

/// The frequencies `from, from + step, ...` up to `to` inclusive [Hz]; checks that the range
/// is finite, `0 <= from < to` and `step > 0` (errors name the arguments `from_hz`, `to_hz`,
/// `step_hz`).
pub fn frequency_grid(from_hz: f64, to_hz: f64, step_hz: f64) -> Result<Vec<f64>> {
    if !(from_hz.is_finite() && from_hz >= 0.0) {
        return Err(Error::invalid(
            "from_hz",
            from_hz,
            "must be a finite frequency >= 0 [Hz]",
        ));
    }
    if !(to_hz.is_finite() && to_hz > from_hz) {
        return Err(Error::invalid(
            "to_hz",
            to_hz,
            &format!("must be a finite frequency above from_hz = {from_hz} Hz (the range is empty or reversed)"),
        ));
    }
    if !(step_hz.is_finite() && step_hz > 0.0) {
        return Err(Error::invalid(
            "step_hz",
            step_hz,
            "must be a finite step > 0 [Hz]",
        ));
    }
    let count = ((to_hz - from_hz) / step_hz * (1.0 + 1e-12)).floor() as usize + 1;
    if count > MAX_SWEEP_POINTS {
        return Err(Error::invalid(
            "step_hz",
            step_hz,
            &format!("gives {count} frequencies; at most {MAX_SWEEP_POINTS} are allowed"),
        ));
    }
    Ok((0..count).map(|k| from_hz + k as f64 * step_hz).collect())
}
