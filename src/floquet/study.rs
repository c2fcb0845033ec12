//! Pad studies: the track's dynamic stiffness and band edges as one pad property is varied —
//! its stiffness (a Kelvin-Voigt pad, the paper's Fig. 4), its temperature or its preload
//! (`docs/models/pads.md`). Every variant is the scenario's track with one pad value changed.

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::{bands_between, RailLoad, TrackReceptance};
use crate::error::Result;
use crate::pad::PadLaw;
use crate::track::{Motion, Track};

/// The pad property a study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PadVariable {
    /// The stiffness of a Kelvin-Voigt pad [N/m].
    Stiffness,
    /// The pad temperature [°C].
    Temperature,
    /// The pad's static force [N].
    Preload,
}

impl PadVariable {
    /// Name of the varied value in results (JSON keys): `pad_stiffness`, `temperature`,
    /// `preload`.
    pub fn key(self) -> &'static str {
        match self {
            PadVariable::Stiffness => "pad_stiffness",
            PadVariable::Temperature => "temperature",
            PadVariable::Preload => "preload",
        }
    }

    /// Unit of the varied value.
    pub fn unit(self) -> &'static str {
        match self {
            PadVariable::Stiffness => "N/m",
            PadVariable::Temperature => "°C",
            PadVariable::Preload => "N",
        }
    }

    /// The scenario key that carries it (for errors): `pad.stiffness`,
    /// `pad.temperature.value`, `pad.preload.value`.
    pub fn scenario_key(self) -> &'static str {
        match self {
            PadVariable::Stiffness => "pad.stiffness",
            PadVariable::Temperature => "pad.temperature.value",
            PadVariable::Preload => "pad.preload.value",
        }
    }

    /// The track with the pad at `value`.
    pub fn apply(self, track: &Track, value: f64) -> Result<Track> {
        let mut t = track.clone();
        t.pad = match self {
            PadVariable::Stiffness => t.pad.with_stiffness(value)?,
            PadVariable::Temperature => t.pad.with_temperature(value)?,
            PadVariable::Preload => t.pad.with_preload(value)?,
        };
        t.validate()?;
        Ok(t)
    }
}

/// The result of a pad study.
#[derive(Debug, Clone, PartialEq)]
pub struct PadStudy {
    /// What was varied.
    pub variable: PadVariable,
    /// Its values, in [`PadVariable::unit`].
    pub values: Vec<f64>,
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// Force (and response) position [m].
    pub force_x: f64,
    /// The rails the force acts on (one rail: both, the half-track's symmetric load).
    pub load: RailLoad,
    /// Dynamic stiffness `1/H` [N/m] of the loaded rail at `force_x`, one row per value.
    pub dynamic_stiffness: Vec<Vec<C64>>,
    /// Pad stiffness `k*(w)` [N/m] (law, temperature, preload), one row per value.
    pub pad_stiffness: Vec<Vec<C64>>,
    /// Band edges [Hz] of the undamped track (pad storage stiffness at each frequency) up to
    /// the last frequency, one row per value, one entry per wave family (one for one rail;
    /// symmetric and antisymmetric for two).
    pub band_edges_hz: Vec<Vec<(Motion, Vec<f64>)>>,
}

/// Dynamic stiffness `1/H` [N/m] of the loaded rail at `force_x` [m] over `frequencies_hz`
/// for each track and the load `load`, in parallel over all (track, frequency) pairs (the
/// result does not depend on the thread count). Row `i` belongs to `tracks[i]`.
pub fn dynamic_stiffness_curves(
    tracks: &[TrackReceptance],
    frequencies_hz: &[f64],
    force_x: f64,
    load: RailLoad,
) -> Result<Vec<Vec<C64>>> {
    let n = frequencies_hz.len();
    let flat: Vec<C64> = (0..tracks.len() * n)
        .into_par_iter()
        .map(|i| {
            tracks[i / n]
                .loaded(frequencies_hz[i % n], force_x, load)
                .map(|loaded| 1.0 / loaded.rail(force_x))
        })
        .collect::<Result<_>>()?;
    Ok(flat.chunks(n.max(1)).map(|c| c.to_vec()).collect())
}

/// The study of `track` with the pad property `variable` at each of `values`: dynamic
/// stiffness of the loaded rail at `force_x` [m] under `load` over `frequencies_hz`, the pad's
/// own stiffness, and the band edges of every wave family up to the last frequency (from the
/// lowest frequency a measured pad is known at).
pub fn pad_study_of(
    track: &Track,
    variable: PadVariable,
    values: &[f64],
    frequencies_hz: &[f64],
    force_x: f64,
    load: RailLoad,
) -> Result<PadStudy> {
    let tracks: Vec<Track> = values
        .iter()
        .map(|&v| variable.apply(track, v))
        .collect::<Result<_>>()?;
    let receptances: Vec<TrackReceptance> = tracks
        .iter()
        .map(TrackReceptance::new)
        .collect::<Result<_>>()?;
    let dynamic_stiffness = dynamic_stiffness_curves(&receptances, frequencies_hz, force_x, load)?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let pad_stiffness = tracks
        .iter()
        .map(|t| {
            frequencies_hz
                .iter()
                .map(|&f| t.pad.stiffness(two_pi * f))
                .collect()
        })
        .collect();
    let to = frequencies_hz.iter().copied().fold(0.0, f64::max);
    let band_edges_hz = tracks
        .par_iter()
        .map(|t| {
            t.families()
                .iter()
                .map(|family| {
                    let pad = &family.problem.support.pad;
                    let from = match pad.law {
                        PadLaw::Table(_) => pad.known_band_hz().map_or(0.0, |b| b.0),
                        _ => 0.0,
                    };
                    bands_between(&family.problem, from, to).map(|b| {
                        (
                            family.motion,
                            b.band_edges.iter().map(|e| e.frequency_hz).collect(),
                        )
                    })
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<_>>()?;
    Ok(PadStudy {
        variable,
        values: values.to_vec(),
        frequency_hz: frequencies_hz.to_vec(),
        force_x,
        load,
        dynamic_stiffness,
        pad_stiffness,
        band_edges_hz,
    })
}
