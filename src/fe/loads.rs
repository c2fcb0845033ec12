//! Loads on the rail: their time histories and positions, and their consistent nodal loads.
//!
//! A point force `F` at `x` inside element `e` (local coordinate `xi`) is applied as the
//! consistent nodal load `F N_w(xi)` on the element's four DOFs, with the same shape functions as
//! the element (work-equivalent; for the interdependent interpolation element, whose shape
//! functions are exact static solutions, this makes the nodal displacements under a point load
//! between nodes exact statically). Force and displacement are positive downward.

use crate::error::{Error, Result};
use crate::fe::element::{shape_values, BeamSection};
use crate::mesh::Mesh;

/// Shape of an impulse's time history.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PulseShape {
    /// `F(t) = peak sin(pi t / duration)` for `0 <= t <= duration`, 0 after.
    HalfSine,
    /// A Gaussian centred at `duration / 2` with standard deviation `duration / 6`, shifted
    /// down by its value at the ends and rescaled so that it starts and ends at exactly zero
    /// and peaks at `peak`: `F = peak (g(t) - g(0)) / (1 - g(0))` on `[0, duration]`, 0 after.
    Gaussian,
}

/// What a load does in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadKind {
    /// A stationary pulse at `at`.
    Impulse {
        /// Pulse shape.
        shape: PulseShape,
        /// Peak force [N].
        peak: f64,
        /// Pulse duration [s].
        duration: f64,
        /// Position [m].
        at: f64,
    },
    /// A stationary harmonic force `amplitude r(t) sin(2 pi frequency t)` at `at`, with the
    /// smooth ramp-in `r(t) = sin^2(pi t / (2 ramp))` for `t < ramp`, 1 after.
    Harmonic {
        /// Amplitude [N].
        amplitude: f64,
        /// Frequency [Hz].
        frequency: f64,
        /// Position [m].
        at: f64,
        /// Ramp-in time [s] (0: no ramp).
        ramp: f64,
    },
    /// A force moving at constant speed from `start`: `x(t) = start + speed t`, of constant
    /// magnitude `force`, or `force cos(2 pi frequency t)` for a moving harmonic load.
    Moving {
        /// Force [N] (amplitude for a moving harmonic load).
        force: f64,
        /// Speed [m/s] (negative: towards -x).
        speed: f64,
        /// Position at t = 0 [m].
        start: f64,
        /// Frequency of a moving harmonic load [Hz]; `None` for a constant force.
        frequency: Option<f64>,
    },
}

/// Which rail of a two-rail track a load acts on (`[[load]] rail`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LoadRail {
    /// The left rail only (`y = -l_P / 2`).
    Left,
    /// The right rail only.
    Right,
    /// The same force on each rail at the same `x` (the only load of the one-rail model).
    #[default]
    Both,
}

impl LoadRail {
    /// `"left"`, `"right"` or `"both"`.
    pub fn as_str(self) -> &'static str {
        match self {
            LoadRail::Left => "left",
            LoadRail::Right => "right",
            LoadRail::Both => "both",
        }
    }

    /// The factors of the load's force on the left and the right rail [-].
    pub fn factors(self) -> [f64; 2] {
        match self {
            LoadRail::Left => [1.0, 0.0],
            LoadRail::Right => [0.0, 1.0],
            LoadRail::Both => [1.0, 1.0],
        }
    }
}

/// One load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Its kind, history and position.
    pub kind: LoadKind,
    /// The rail it acts on ([`LoadRail::Both`] on a one-rail track).
    pub rail: LoadRail,
}

impl Load {
    /// Force at time `t` [s] [N], positive downward.
    pub fn force(&self, t: f64) -> f64 {
        use std::f64::consts::PI;
        match self.kind {
            LoadKind::Impulse {
                shape,
                peak,
                duration,
                ..
            } => {
                if !(0.0..=duration).contains(&t) {
                    return 0.0;
                }
                match shape {
                    PulseShape::HalfSine => peak * (PI * t / duration).sin(),
                    PulseShape::Gaussian => {
                        let sigma = duration / 6.0;
                        let g = |t: f64| (-0.5 * ((t - 0.5 * duration) / sigma).powi(2)).exp();
                        let g0 = g(0.0);
                        peak * (g(t) - g0) / (1.0 - g0)
                    }
                }
            }
            LoadKind::Harmonic {
                amplitude,
                frequency,
                ramp,
                ..
            } => {
                let r = if t < ramp {
                    (0.5 * PI * t / ramp).sin().powi(2)
                } else {
                    1.0
                };
                amplitude * r * (2.0 * PI * frequency * t).sin()
            }
            LoadKind::Moving {
                force, frequency, ..
            } => match frequency {
                Some(f) => force * (2.0 * PI * f * t).cos(),
                None => force,
            },
        }
    }

    /// Position at time `t` [s] [m].
    pub fn position(&self, t: f64) -> f64 {
        match self.kind {
            LoadKind::Impulse { at, .. } | LoadKind::Harmonic { at, .. } => at,
            LoadKind::Moving { speed, start, .. } => start + speed * t,
        }
    }

    /// True for a moving load.
    pub fn is_moving(&self) -> bool {
        matches!(self.kind, LoadKind::Moving { .. })
    }

    /// True when the load's position changes: a moving load of non-zero speed.
    pub fn travels(&self) -> bool {
        matches!(self.kind, LoadKind::Moving { speed, .. } if speed != 0.0)
    }

    /// The time scales of the load's history that the time step must resolve, each with the
    /// highest frequency it brings: the pulse duration of an impulse, the period of a harmonic
    /// or moving harmonic load, and for a moving load the time it takes to pass one sleeper
    /// (`sleeper_spacing` [m] / speed), at whose frequency the discrete supports excite the rail
    /// under the load. Empty for a constant force that does not move (speed 0).
    pub fn time_scales(&self, sleeper_spacing: f64) -> Vec<LoadTimeScale> {
        let mut scales = Vec::new();
        match self.kind {
            LoadKind::Impulse {
                shape, duration, ..
            } => {
                let (factor, meaning) = match shape {
                    PulseShape::HalfSine => (
                        HALF_SINE_HIGHEST_FREQUENCY,
                        "the first zero of a half-sine pulse's spectrum, 1.5 / duration",
                    ),
                    PulseShape::Gaussian => (
                        GAUSSIAN_HIGHEST_FREQUENCY,
                        "where a Gaussian pulse's spectrum is 40 dB below its peak, 2.9 / duration",
                    ),
                };
                scales.push(LoadTimeScale {
                    duration,
                    what: "pulse duration",
                    highest_frequency: factor / duration,
                    highest_frequency_is: meaning,
                });
            }
            LoadKind::Harmonic { frequency, .. } => scales.push(LoadTimeScale {
                duration: 1.0 / frequency,
                what: "harmonic period",
                highest_frequency: frequency,
                highest_frequency_is: "the frequency of the harmonic",
            }),
            LoadKind::Moving {
                speed, frequency, ..
            } => {
                if let Some(f) = frequency {
                    scales.push(LoadTimeScale {
                        duration: 1.0 / f,
                        what: "period of the moving harmonic load",
                        highest_frequency: f,
                        highest_frequency_is: "the frequency of the harmonic",
                    });
                }
                if speed != 0.0 {
                    scales.push(LoadTimeScale {
                        duration: sleeper_spacing / speed.abs(),
                        what: "sleeper passing",
                        highest_frequency: speed.abs() / sleeper_spacing,
                        highest_frequency_is:
                            "the sleeper-passing frequency speed / spacing, at which the discrete \
                             supports excite the rail under the load",
                    });
                }
            }
        }
        scales
    }
}

/// Highest frequency of a half-sine pulse of duration `tau`, times `tau` [-]: the first zero
/// of its spectrum `|F(f)| ~ |cos(pi f tau) / (1 - (2 f tau)^2)|` is at `f tau = 1.5` (the
/// main lobe ends there; the side lobes beyond are 23 dB down and less).
pub const HALF_SINE_HIGHEST_FREQUENCY: f64 = 1.5;

/// Highest frequency of the Gaussian pulse of duration `tau` (standard deviation `tau / 6`),
/// times `tau` [-]: its spectrum `exp(-2 pi^2 (tau / 6)^2 f^2)` falls 40 dB below its peak
/// (the usable band of the FFT receptance, `crate::signal`) at
/// `f tau = 6 sqrt(ln 100 / (2 pi^2)) = 2.90`.
pub const GAUSSIAN_HIGHEST_FREQUENCY: f64 = 2.898;

/// A time scale of a load's history and the highest frequency it brings (see
/// [`Load::time_scales`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadTimeScale {
    /// The time scale [s].
    pub duration: f64,
    /// What it is ("pulse duration", "harmonic period", ...).
    pub what: &'static str,
    /// The highest frequency of the load's history on this scale [Hz].
    pub highest_frequency: f64,
    /// How that frequency is defined (for messages).
    pub highest_frequency_is: &'static str,
}

/// Consistent nodal loads of a point force: the four DOFs of the element holding `x` and the
/// values per unit force `N_w(xi)` [-, m, -, m]. Errors when `x` [m] is off the mesh.
pub fn consistent_load(
    mesh: &Mesh,
    section: &BeamSection,
    x: f64,
) -> Result<([usize; 4], [f64; 4])> {
    let (element, xi) = mesh.locate(x).ok_or_else(|| {
        Error::Numerical(format!(
            "point x = {x} m is off the meshed track [{}, {}] m",
            mesh.start(),
            mesh.end()
        ))
    })?;
    let h = mesh.element_length(element);
    let shape = shape_values(h, section.shear_parameter(h), xi);
    let dofs = [
        mesh.deflection_dof(element),
        mesh.rotation_dof(element),
        mesh.deflection_dof(element + 1),
        mesh.rotation_dof(element + 1),
    ];
    Ok((dofs, shape.deflection))
}

/// Rail deflection field value at `x` [m] interpolated with the element shape functions from the
/// DOF vector `dofs` (displacement [m] or velocity [m/s]).
pub fn interpolate_deflection(
    mesh: &Mesh,
    section: &BeamSection,
    dofs_values: &[f64],
    x: f64,
) -> Result<f64> {
    let (dofs, weights) = consistent_load(mesh, section, x)?;
    Ok((0..4).map(|i| weights[i] * dofs_values[dofs[i]]).sum())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulses_start_and_end_at_zero_and_peak_at_the_middle() {
        for shape in [PulseShape::HalfSine, PulseShape::Gaussian] {
            let load = Load {
                kind: LoadKind::Impulse {
                    shape,
                    peak: 1e4,
                    duration: 1e-3,
                    at: 0.0,
                },
                rail: LoadRail::Both,
            };
            assert!(load.force(0.0).abs() < 1e-9);
            assert!(load.force(1e-3).abs() < 1e-9);
            assert!((load.force(0.5e-3) - 1e4).abs() < 1e-6);
            assert_eq!(load.force(2e-3), 0.0);
        }
    }
}
