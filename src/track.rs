//! The track model: rail, rail pad, sleeper and ballast, as plain data in SI units.
//!
//! The model is the paper's half-track: one rail on discrete supports, each support a pad in
//! series with **half** a sleeper resting on **half** the sleeper's ballast bed (the two rails
//! share each sleeper symmetrically; `../shared/notes/physics.md`, "The model"). The fields of
//! [`Sleeper`] and [`Ballast`] describe the **whole** sleeper, as a user measures it; the
//! per-rail values are derived by [`Track::support`].
//!
//! Every constructor checks its input and returns [`Error::InvalidParameter`] naming the key
//! (as in the scenario file: `rail.youngs_modulus`, `pad.stiffness`, ...), its value and what
//! is allowed.

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::support::Support;

/// Number of rails sharing one sleeper: the half-track model carries `1 / RAILS_PER_SLEEPER`
/// of the sleeper mass and of the ballast under it.
pub const RAILS_PER_SLEEPER: f64 = 2.0;

/// Beam theory of the rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BeamTheory {
    /// Euler-Bernoulli beam: no shear deformation, no rotary inertia.
    EulerBernoulli,
    /// Timoshenko beam: shear deformation and rotary inertia.
    Timoshenko {
        /// Shear modulus `G` [Pa].
        shear_modulus: f64,
        /// Shear coefficient `kappa` [-] (0.4 for vertical bending of UIC60 in the notes).
        shear_coefficient: f64,
        /// Cross-section area `A` [m^2]; the rail's density is `mass_per_length / area`.
        area: f64,
    },
}

/// The rail, a uniform beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rail {
    /// Beam theory and, for Timoshenko, its shear data.
    pub beam: BeamTheory,
    /// Young's modulus `E` [Pa].
    pub youngs_modulus: f64,
    /// Second moment of area `I` for vertical bending [m^4].
    pub second_moment: f64,
    /// Mass per unit length `mu = rho A` [kg/m].
    pub mass_per_length: f64,
    /// Viscous damping per unit length `eta` of eq. (2.1) [N s/m^2] (Table 1: 4e4).
    pub damping_per_length: f64,
    /// Hysteretic loss factor on `E` and `G` [-], frequency domain only.
    pub loss_factor: f64,
}

impl Rail {
    /// Checks every field; see the module docs for the error format.
    pub fn validate(&self) -> Result<()> {
        require_positive("rail.youngs_modulus", self.youngs_modulus, "[Pa]")?;
        require_positive("rail.second_moment", self.second_moment, "[m^4]")?;
        require_positive("rail.mass_per_length", self.mass_per_length, "[kg/m]")?;
        require_non_negative(
            "rail.damping_per_length",
            self.damping_per_length,
            "[N s/m^2]",
        )?;
        require_loss_factor("rail.loss_factor", self.loss_factor)?;
        if let BeamTheory::Timoshenko {
            shear_modulus,
            shear_coefficient,
            area,
        } = self.beam
        {
            require_positive("rail.shear_modulus", shear_modulus, "[Pa]")?;
            require_positive("rail.shear_coefficient", shear_coefficient, "[-]")?;
            if shear_coefficient > 1.0 {
                return Err(Error::invalid(
                    "rail.shear_coefficient",
                    shear_coefficient,
                    "must be in (0, 1]",
                ));
            }
            require_positive("rail.area", area, "[m^2]")?;
        }
        Ok(())
    }

    /// Bending stiffness `EI` [N m^2] (elastic part, without the loss factor).
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * self.second_moment
    }

    /// Shear stiffness `K = kappa G A` [N]; `None` for an Euler-Bernoulli rail.
    pub fn shear_stiffness(&self) -> Option<f64> {
        match self.beam {
            BeamTheory::EulerBernoulli => None,
            BeamTheory::Timoshenko {
                shear_modulus,
                shear_coefficient,
                area,
            } => Some(shear_coefficient * shear_modulus * area),
        }
    }

    /// Rotary inertia per unit length `rho I` [kg m]; zero for an Euler-Bernoulli rail.
    pub fn rotary_inertia(&self) -> f64 {
        match self.beam {
            BeamTheory::EulerBernoulli => 0.0,
            BeamTheory::Timoshenko { area, .. } => self.mass_per_length / area * self.second_moment,
        }
    }

    /// Frequency of the first pinned-pinned mode of an Euler-Bernoulli span of length
    /// `span` [m]: `(pi / l)^2 sqrt(EI / mu) / (2 pi)` [Hz] (physics notes, 1422.4 Hz).
    pub fn euler_pinned_pinned_hz(&self, span: f64) -> f64 {
        let pi = std::f64::consts::PI;
        (pi / span).powi(2) * (self.bending_stiffness() / self.mass_per_length).sqrt() / (2.0 * pi)
    }
}

/// The rail pad: a spring-dashpot between rail and sleeper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pad {
    /// Pad stiffness `q_P` [N/m].
    pub stiffness: f64,
    /// Pad viscous damping `eta_P` [N s/m].
    pub damping: f64,
    /// Hysteretic loss factor [-], frequency domain only.
    pub loss_factor: f64,
}

impl Pad {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        require_positive("pad.stiffness", self.stiffness, "[N/m]")?;
        require_non_negative("pad.damping", self.damping, "[N s/m]")?;
        require_loss_factor("pad.loss_factor", self.loss_factor)
    }
}

/// The sleeper (whole sleeper, both rails), a rigid mass moving vertically.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sleeper {
    /// Sleeper spacing `l` [m]: the period of the track.
    pub spacing: f64,
    /// Mass of the whole sleeper [kg] (`mu_S l_S` = 290.0 kg for Table 1).
    pub mass: f64,
    /// Sleeper length `l_S` [m], if known (needed for ballast given per length).
    pub length: Option<f64>,
}

impl Sleeper {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        require_positive("sleeper.spacing", self.spacing, "[m]")?;
        require_positive("sleeper.mass", self.mass, "[kg]")?;
        if let Some(length) = self.length {
            require_positive("sleeper.length", length, "[m]")?;
        }
        Ok(())
    }
}

/// The ballast bed under one whole sleeper: a spring-dashpot to rigid ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ballast {
    /// Stiffness under the whole sleeper [N/m] (`q_B l_S` = 3.599e8 N/m for Table 1).
    pub stiffness: f64,
    /// Viscous damping under the whole sleeper [N s/m] (`eta_B l_S` = 1.640e5 for Table 1).
    pub damping: f64,
    /// Hysteretic loss factor [-], frequency domain only.
    pub loss_factor: f64,
}

impl Ballast {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        require_positive("ballast.stiffness", self.stiffness, "[N/m]")?;
        require_non_negative("ballast.damping", self.damping, "[N s/m]")?;
        require_loss_factor("ballast.loss_factor", self.loss_factor)
    }
}

/// A ballasted track: one rail on periodically spaced pad-sleeper-ballast supports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    /// The rail.
    pub rail: Rail,
    /// The rail pad.
    pub pad: Pad,
    /// The sleeper (whole).
    pub sleeper: Sleeper,
    /// The ballast under one whole sleeper.
    pub ballast: Ballast,
}

impl Track {
    /// Builds a track and checks every parameter.
    pub fn new(rail: Rail, pad: Pad, sleeper: Sleeper, ballast: Ballast) -> Result<Self> {
        let track = Track {
            rail,
            pad,
            sleeper,
            ballast,
        };
        track.validate()?;
        Ok(track)
    }

    /// Checks every parameter of the track.
    pub fn validate(&self) -> Result<()> {
        self.rail.validate()?;
        self.pad.validate()?;
        self.sleeper.validate()?;
        self.ballast.validate()
    }

    /// The paper's Table 1 track with an Euler-Bernoulli rail (UIC60 on 0.6 m spacing).
    pub fn paper_table1() -> Self {
        let sleeper_length = 2.36;
        Track {
            rail: Rail {
                beam: BeamTheory::EulerBernoulli,
                youngs_modulus: 2.1e11,
                second_moment: 3.052e-5,
                mass_per_length: 60.31,
                damping_per_length: 4.0e4,
                loss_factor: 0.0,
            },
            pad: Pad {
                stiffness: 2.6e8,
                damping: 6.3e4,
                loss_factor: 0.0,
            },
            sleeper: Sleeper {
                spacing: 0.6,
                mass: 122.88 * sleeper_length,
                length: Some(sleeper_length),
            },
            ballast: Ballast {
                stiffness: 1.525e8 * sleeper_length,
                damping: 6.95e4 * sleeper_length,
                loss_factor: 0.0,
            },
        }
    }

    /// Table 1 with the rail as a Timoshenko beam: UIC60 steel, density 7850 kg/m^3,
    /// `G = 8.1e10 Pa`, `kappa = 0.4` (physics notes).
    pub fn paper_table1_timoshenko() -> Self {
        let mut track = Self::paper_table1();
        track.rail.beam = BeamTheory::Timoshenko {
            shear_modulus: 8.1e10,
            shear_coefficient: 0.4,
            area: track.rail.mass_per_length / 7850.0,
        };
        track
    }

    /// The same track without any damping (viscous or hysteretic): the structure whose
    /// passing and stopping bands are sharply defined.
    pub fn undamped(&self) -> Self {
        let mut track = *self;
        track.rail.damping_per_length = 0.0;
        track.rail.loss_factor = 0.0;
        track.pad.damping = 0.0;
        track.pad.loss_factor = 0.0;
        track.ballast.damping = 0.0;
        track.ballast.loss_factor = 0.0;
        track
    }

    /// The same track with another pad stiffness [N/m], checked.
    pub fn with_pad_stiffness(&self, pad_stiffness: f64) -> Result<Self> {
        let mut track = *self;
        track.pad.stiffness = pad_stiffness;
        track.validate()?;
        Ok(track)
    }

    /// Sleeper spacing `l` [m].
    pub fn sleeper_spacing(&self) -> f64 {
        self.sleeper.spacing
    }

    /// The per-rail support seen by the rail at each sleeper: the pad in series with half the
    /// sleeper on half its ballast.
    pub fn support(&self) -> Support {
        Support {
            pad_stiffness: self.pad.stiffness,
            pad_damping: self.pad.damping,
            pad_loss_factor: self.pad.loss_factor,
            sleeper_mass: self.sleeper.mass / RAILS_PER_SLEEPER,
            ballast_stiffness: self.ballast.stiffness / RAILS_PER_SLEEPER,
            ballast_damping: self.ballast.damping / RAILS_PER_SLEEPER,
            ballast_loss_factor: self.ballast.loss_factor,
        }
    }

    /// True when any hysteretic loss factor is non-zero (such a track has no time-domain model).
    pub fn has_loss_factors(&self) -> bool {
        self.rail.loss_factor != 0.0
            || self.pad.loss_factor != 0.0
            || self.ballast.loss_factor != 0.0
    }
}

fn require_loss_factor(key: &str, value: f64) -> Result<()> {
    if value.is_finite() && (0.0..1.0).contains(&value) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            "must be a finite number in [0, 1) [-]",
        ))
    }
}
