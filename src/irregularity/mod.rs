//! Irregularities of the rail surface and defects of the wheels: the profiles that excite the
//! vehicle–track system through its contacts.
//!
//! **Sign**: a rail irregularity `r(x)` [m] is positive where it **raises** the rail surface,
//! so it compresses the contact: the contact compression is
//! `delta = z_wheel - w_rail(x) + r(x) - e(s)` (`docs/models/vehicle.md`; displacements positive
//! downward), where `e(s) >= 0` is the drop of the wheel centre over a wheel defect at the rolled
//! distance `s` ([`wheel`]), which acts like a dip of the rail.
//!
//! Rail irregularities ([`RailIrregularity`], summed by [`RailProfile`]):
//! - a sinusoid between `from` and `to` (corrugation);
//! - a random profile synthesised from a standard spectrum ([`spectrum`]), reproducible from a
//!   seed;
//! - a measured profile from a CSV file ([`measured`]);
//! - a dipped joint, cosine (Kabo et al. 2006) or V ([`joint`]).

pub mod joint;
pub mod measured;
pub mod spectrum;
pub mod wheel;

pub use joint::{DipShape, DippedJoint};
pub use measured::MeasuredProfile;
pub use spectrum::{SampledProfile, Spectrum};
pub use wheel::{FlatShape, WheelFlat};

use crate::error::{require_positive, Error, Result};

/// A sinusoidal rail irregularity `r = amplitude sin(2 pi (x - from) / wavelength)` on
/// `[from, to]` (zero outside; unbounded when `from` / `to` are absent, with the phase taken
/// from x = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// Wavelength [m].
    pub wavelength: f64,
    /// Amplitude [m] (half the peak-to-peak height).
    pub amplitude: f64,
    /// Start [m], where the phase is zero.
    pub from: Option<f64>,
    /// End [m].
    pub to: Option<f64>,
}

impl Sinusoid {
    /// Checks wavelength > 0, a finite amplitude and `from < to`; `key` names the table.
    pub fn validate(&self, key: &str) -> Result<()> {
        require_positive(&format!("{key}.wavelength"), self.wavelength, "[m]")?;
        if !self.amplitude.is_finite() {
            return Err(Error::invalid(
                &format!("{key}.amplitude"),
                self.amplitude,
                "must be a finite number [m]",
            ));
        }
        for (name, v) in [("from", self.from), ("to", self.to)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return Err(Error::invalid(
                        &format!("{key}.{name}"),
                        v,
                        "must be a finite position [m]",
                    ));
                }
            }
        }
        if let (Some(a), Some(b)) = (self.from, self.to) {
            if a >= b {
                return Err(Error::invalid(
                    &format!("{key}.to"),
                    b,
                    &format!("must be greater than from = {a} m"),
                ));
            }
        }
        Ok(())
    }

    /// Elevation [m] at `x` [m].
    pub fn elevation(&self, x: f64) -> f64 {
        if self.from.is_some_and(|a| x < a) || self.to.is_some_and(|b| x > b) {
            return 0.0;
        }
        let phase = 2.0 * std::f64::consts::PI * (x - self.from.unwrap_or(0.0)) / self.wavelength;
        self.amplitude * phase.sin()
    }

    /// The step [m] the profile makes at its end `to` (zero when `to - from` is a whole number
    /// of half wavelengths): a sinusoid cut elsewhere ends with a jump, an impact.
    pub fn end_step(&self) -> f64 {
        match self.to {
            Some(b) => self.elevation(b),
            None => 0.0,
        }
    }
}

/// One irregularity of the rail surface.
#[derive(Debug, Clone, PartialEq)]
pub enum RailIrregularity {
    /// A sinusoid (corrugation).
    Sinusoid(Sinusoid),
    /// A random profile synthesised from a spectrum.
    Random(SampledProfile),
    /// A measured profile.
    Measured(MeasuredProfile),
    /// A dipped joint.
    DippedJoint(DippedJoint),
}

impl RailIrregularity {
    /// Elevation of the rail surface [m] at `x` [m] (positive up).
    pub fn elevation(&self, x: f64) -> f64 {
        match self {
            RailIrregularity::Sinusoid(s) => s.elevation(x),
            RailIrregularity::Random(p) => p.elevation(x),
            RailIrregularity::Measured(p) => p.elevation(x),
            RailIrregularity::DippedJoint(j) => j.elevation(x),
        }
    }

    /// Where the irregularity is not zero `(start, end)` [m]; `None` when it extends over the
    /// whole rail (a sinusoid without bounds, a random profile).
    pub fn extent(&self) -> Option<(f64, f64)> {
        match self {
            RailIrregularity::Sinusoid(s) => match (s.from, s.to) {
                (None, None) => None,
                (a, b) => Some((a.unwrap_or(f64::NEG_INFINITY), b.unwrap_or(f64::INFINITY))),
            },
            RailIrregularity::Random(_) => None,
            RailIrregularity::Measured(p) => Some(p.extent()),
            RailIrregularity::DippedJoint(j) => Some(j.extent()),
        }
    }
}

/// The rail's surface: the sum of its irregularities (none: a smooth rail).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RailProfile {
    /// The irregularities, summed.
    pub parts: Vec<RailIrregularity>,
}

impl RailProfile {
    /// Elevation of the rail surface [m] at `x` [m] (positive up).
    pub fn elevation(&self, x: f64) -> f64 {
        self.parts.iter().map(|p| p.elevation(x)).sum()
    }

    /// True for a smooth rail.
    pub fn is_smooth(&self) -> bool {
        self.parts.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinusoid_starts_at_zero_at_from_and_is_zero_outside() {
        let s = Sinusoid {
            wavelength: 0.05,
            amplitude: 30e-6,
            from: Some(-1.0),
            to: Some(1.0),
        };
        s.validate("irregularity[0]").unwrap();
        assert_eq!(s.elevation(-1.0), 0.0);
        assert!((s.elevation(-1.0 + 0.0125) - 30e-6).abs() < 1e-15);
        assert_eq!(s.elevation(1.1), 0.0);
        assert!(s.end_step().abs() < 1e-15, "2 m is 40 wavelengths");
        let bad = Sinusoid {
            to: Some(-2.0),
            ..s
        };
        assert!(bad.validate("irregularity[0]").is_err());
    }
}
