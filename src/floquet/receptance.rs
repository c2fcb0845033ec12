//! Exact receptance of the **infinite** periodic track by the wave method
//! (`docs/models/physics.md`, "Methods", "Exact receptance of the infinite track"): to the right of
//! a unit force the rail's state is a combination of the two Floquet waves that decay towards `+x`,
//! to its left of the two that decay towards `-x`; continuity of `w, phi, M` and the jump of `V` by
//! the force give four equations for the four amplitudes. Sleeper `n` moves `T(w) w_rail(n l)` with
//! the support's transmissibility `T`.
//!
//! Positions are absolute along the track, with sleepers at `x = n l` (n any integer).

use nalgebra::Matrix4;
use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::beam::Vec4;
use super::cell::Cell;
pub use super::cell::CellPosition;
use super::waves::WaveBasis;
use crate::error::{Error, Result};
use crate::track::PeriodicRail;

/// The harmonic field of the infinite track under a unit force at one frequency.
///
/// With a pad of width `b` the sleeper of the cell that carries the force moves with the whole
/// seat, so the field there is not a sum of free waves: the waves are matched across that
/// whole cell instead (`docs/models/physics.md`, "Pads with a width"): the state at the start
/// of the next cell is `T y_0 + t_F` (`t_F`: the cell's response to the force from rest), the
/// waves decaying towards `-x` give `y_0`, those decaying towards `+x` the next cell's state.
#[derive(Debug, Clone)]
pub struct LoadedTrack {
    basis: WaveBasis,
    force: CellPosition,
    /// Amplitudes of the waves right (0, 1) and left (2, 3) of the force. With a seat of
    /// width: the waves' states at the start of the cell after the force's, `y = sum_j a_j
    /// z_j^(n-1) psi_j` in cell `n` (relative to the force's cell; the right waves for
    /// `n >= 1`, the left ones for `n <= 0`).
    amplitudes: [C64; 4],
}

impl LoadedTrack {
    /// Solves for a unit downward force at `force_x` [m] at `frequency_hz` [Hz].
    pub fn new(track: &PeriodicRail, frequency_hz: f64, force_x: f64) -> Result<Self> {
        check_frequency(frequency_hz)?;
        track.support.pad.check_frequency(frequency_hz)?;
        check_position("force position", force_x)?;
        let cell = Cell::new(track, frequency_hz);
        let force = cell.position(force_x);
        let basis = WaveBasis::new(cell)?;
        let (psi, jump): ([Vec4; 4], Vec4) = if basis.cell.seat.is_some() {
            // a0 psi0 + a1 psi1 - b0 psi2 - b1 psi3 = t_F, the states at the next cell's start
            (basis.states, basis.cell.forced_end(force.local))
        } else {
            // a0 psi0 + a1 psi1 - b0 psi2 - b1 psi3 = jump, the states at the force
            (
                std::array::from_fn(|j| basis.state_in_cell(j, force.local)),
                basis.cell.unit_force_jump(),
            )
        };
        let system = Matrix4::from_columns(&[psi[0], psi[1], -psi[2], -psi[3]]);
        let solution = system.lu().solve(&jump).ok_or_else(|| {
            Error::Numerical(format!(
                "at {frequency_hz} Hz the Floquet waves are not independent (an undamped band edge): the infinite track has no finite harmonic response there"
            ))
        })?;
        let amplitudes = [solution[0], solution[1], solution[2], solution[3]];
        if amplitudes.iter().any(|a| !a.is_finite()) {
            return Err(Error::Numerical(format!(
                "at {frequency_hz} Hz the wave amplitudes are not finite (an undamped band edge or the pole of Delta)"
            )));
        }
        Ok(LoadedTrack {
            basis,
            force,
            amplitudes,
        })
    }

    /// Scaled rail state at `x` [m] carried by each of the two waves present there (the least
    /// attenuated first).
    fn wave_states(&self, x: f64) -> [Vec4; 2] {
        if self.basis.cell.seat.is_some() {
            return self.seat_wave_states(x);
        }
        let spacing = self.basis.cell.spacing;
        let at = CellPosition::of(x, spacing);
        let n = at.cell - self.force.cell;
        let right = n > 0 || (n == 0 && at.local >= self.force.local);
        let waves = if right { [0, 1] } else { [2, 3] };
        waves.map(|j| {
            let factor = self.amplitudes[j] * self.basis.multipliers[j].powi(n as i32);
            self.basis.state_in_cell(j, at.local) * factor
        })
    }

    /// The state at the start of cell `n` (relative to the force's cell) of each wave present
    /// there, for a pad with a width.
    fn seat_cell_starts(&self, n: i64) -> [Vec4; 2] {
        let waves = if n >= 1 { [0, 1] } else { [2, 3] };
        waves.map(|j| {
            self.basis.states[j]
                * (self.amplitudes[j] * self.basis.multipliers[j].powi((n - 1) as i32))
        })
    }

    /// [`LoadedTrack::wave_states`] for a pad with a width; in the force's cell the whole
    /// field comes first (it is not a sum of free waves there) and the second is zero.
    fn seat_wave_states(&self, x: f64) -> [Vec4; 2] {
        let cell = &self.basis.cell;
        let at = cell.position(x);
        let n = at.cell - self.force.cell;
        let starts = self.seat_cell_starts(n);
        if n == 0 {
            let start = starts[0] + starts[1];
            [
                cell.state_at(&start, at.local, Some(self.force.local)),
                Vec4::zeros(),
            ]
        } else {
            starts.map(|s| cell.state_at(&s, at.local, None))
        }
    }

    /// Scaled rail state at `x` [m].
    fn state(&self, x: f64) -> Vec4 {
        let [a, b] = self.wave_states(x);
        a + b
    }

    /// The rail receptance at `x` [m] split into the parts of the two Floquet waves that carry
    /// it there, the least attenuated first [m/N]; they add up to [`LoadedTrack::rail`]. With
    /// a pad of width, in the cell that carries the force (from the seat's left edge before it
    /// to the next one) the field is not a sum of free waves: the first part is all of it.
    pub fn rail_by_wave(&self, x: f64) -> [C64; 2] {
        self.wave_states(x).map(|s| s[0])
    }

    /// Rail receptance `w(x) / F` [m/N] at `x` [m].
    pub fn rail(&self, x: f64) -> C64 {
        self.state(x)[0]
    }

    /// Receptance of sleeper `n` (at `x = n l`), `u_n / F` [m/N].
    pub fn sleeper(&self, index: i64) -> C64 {
        let cell = &self.basis.cell;
        if cell.seat.is_some() {
            let n = cell.position(index as f64 * cell.spacing).cell - self.force.cell;
            let [a, b] = self.seat_cell_starts(n);
            let force = (n == 0).then_some(self.force.local);
            return cell.sleeper_at(&(a + b), force);
        }
        let x = index as f64 * self.basis.cell.spacing;
        self.rail(x) * self.basis.cell.transmissibility
    }

    /// Index of the sleeper nearest `x` [m] (the lower one at mid-span).
    pub fn nearest_sleeper(&self, x: f64) -> i64 {
        nearest_sleeper(x, self.basis.cell.spacing)
    }
}

/// Index of the sleeper nearest `x` [m] for spacing `spacing` [m]; at mid-span the one at
/// lower `x`.
pub fn nearest_sleeper(x: f64, spacing: f64) -> i64 {
    let r = x / spacing;
    let lower = r.floor();
    if r - lower <= 0.5 + 1e-12 {
        lower as i64
    } else {
        lower as i64 + 1
    }
}

/// Receptance calculator of the infinite periodic track.
#[derive(Debug, Clone)]
pub struct Receptance {
    track: PeriodicRail,
}

/// A receptance sweep: rail at the response point and the sleeper nearest the force.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceptanceSweep {
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// Rail receptance at the response point [m/N].
    pub rail: Vec<C64>,
    /// Receptance of the chosen sleeper (by default the one nearest the force) [m/N].
    pub sleeper: Vec<C64>,
}

impl Receptance {
    /// Receptance of the periodic rail `track` (a copy is kept).
    pub fn new(track: &PeriodicRail) -> Self {
        Receptance {
            track: track.clone(),
        }
    }

    /// Point receptance `w(x)/F(x)` [m/N] at `x` [m], `frequency_hz` >= 0 [Hz].
    pub fn point(&self, frequency_hz: f64, x: f64) -> Result<C64> {
        Ok(LoadedTrack::new(&self.track, frequency_hz, x)?.rail(x))
    }

    /// Transfer receptance `w(response_x) / F(force_x)` [m/N].
    pub fn transfer(&self, frequency_hz: f64, force_x: f64, response_x: f64) -> Result<C64> {
        check_position("response position", response_x)?;
        Ok(LoadedTrack::new(&self.track, frequency_hz, force_x)?.rail(response_x))
    }

    /// Receptance of sleeper `index` (at `index * l`) to a force at `force_x` [m/N].
    pub fn sleeper(&self, frequency_hz: f64, force_x: f64, index: i64) -> Result<C64> {
        Ok(LoadedTrack::new(&self.track, frequency_hz, force_x)?.sleeper(index))
    }

    /// Sweep over `frequencies_hz` (in parallel; the result does not depend on the thread
    /// count): rail at `response_x`, and the sleeper nearest `force_x`.
    pub fn sweep(
        &self,
        frequencies_hz: &[f64],
        force_x: f64,
        response_x: f64,
    ) -> Result<ReceptanceSweep> {
        let sleeper = nearest_sleeper(force_x, self.track.spacing);
        self.sweep_with_sleeper(frequencies_hz, force_x, response_x, sleeper)
    }

    /// As [`Receptance::sweep`], with the response of sleeper `sleeper_index` (at
    /// `sleeper_index * l`).
    pub fn sweep_with_sleeper(
        &self,
        frequencies_hz: &[f64],
        force_x: f64,
        response_x: f64,
        sleeper_index: i64,
    ) -> Result<ReceptanceSweep> {
        check_position("response position", response_x)?;
        check_position(
            "sleeper position",
            sleeper_index as f64 * self.track.spacing,
        )?;
        let pairs: Result<Vec<(C64, C64)>> = frequencies_hz
            .par_iter()
            .with_min_len(64)
            .map(|&f| {
                let loaded = LoadedTrack::new(&self.track, f, force_x)?;
                Ok((loaded.rail(response_x), loaded.sleeper(sleeper_index)))
            })
            .collect();
        let (rail, sleeper) = pairs?.into_iter().unzip();
        Ok(ReceptanceSweep {
            frequency_hz: frequencies_hz.to_vec(),
            rail,
            sleeper,
        })
    }
}

/// Where a force acts on the rail (option `--at` of the receptance commands, `at` of a
/// receptance sweep): above a sleeper, at mid-span, or at a position.
#[derive(Debug, Clone, PartialEq)]
pub enum ForceAt {
    /// Above a sleeper, x = 0.
    Sleeper,
    /// At mid-span, x = l / 2.
    Midspan,
    /// At this position [m].
    Metres(f64),
}

impl ForceAt {
    /// What is allowed, for messages.
    pub const ALLOWED: &'static str = "sleeper, midspan, or a finite position in metres, |x| < 1e6";

    /// Parses `sleeper`, `midspan` or a position in metres; `None` for anything else.
    pub fn parse(text: &str) -> Option<ForceAt> {
        match text {
            "sleeper" => Some(ForceAt::Sleeper),
            "midspan" => Some(ForceAt::Midspan),
            other => match other.parse::<f64>() {
                Ok(x) if x.is_finite() && x.abs() < 1e6 => Some(ForceAt::Metres(x)),
                _ => None,
            },
        }
    }

    /// The position [m] on a track of sleeper spacing `spacing` [m].
    pub fn metres(&self, spacing: f64) -> f64 {
        match self {
            ForceAt::Sleeper => 0.0,
            ForceAt::Midspan => 0.5 * spacing,
            ForceAt::Metres(x) => *x,
        }
    }
}

/// Checks a frequency: finite and >= 0 Hz.
pub fn check_frequency(frequency_hz: f64) -> Result<()> {
    if frequency_hz.is_finite() && frequency_hz >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "frequency",
            frequency_hz,
            "must be a finite frequency >= 0 [Hz]",
        ))
    }
}

/// Checks a position along the infinite track: finite.
pub fn check_position(what: &str, x: f64) -> Result<()> {
    if x.is_finite() && x.abs() < 1e6 {
        Ok(())
    } else {
        Err(Error::invalid(
            what,
            x,
            "must be a finite position along the track, |x| < 1e6 [m]",
        ))
    }
}
