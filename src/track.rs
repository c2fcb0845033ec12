//! The track model: rail, rail pad, sleeper and ballast, as plain data in SI units.
//!
//! With one rail ([`Rails::One`]) the model is the paper's half-track: one rail on discrete
//! supports, each support a pad in series with **half** a sleeper resting on **half** the
//! sleeper's ballast bed (the two rails share each sleeper symmetrically;
//! `docs/models/physics.md`, "The model"). With two rails ([`Rails::Two`]) both rails rest on
//! whole sleepers that bounce and roll (`docs/models/two_rails.md`); for equal rails the track
//! splits into a symmetric and an antisymmetric motion, each a one-rail periodic problem
//! ([`Track::families`]). The fields of [`Sleeper`] and [`Ballast`] describe the **whole**
//! sleeper, as a user measures it; the per-rail values are derived by [`Track::support`] and
//! [`Track::antisymmetric_support`].
//!
//! Every constructor checks its input and returns [`Error::InvalidParameter`] naming the field
//! (`youngs_modulus` for [`Rail::validate`]; [`Track::validate`] adds the part it belongs to,
//! `rail.youngs_modulus`, which is also the scenario key), its value and what is allowed.

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::pad::require_loss_factor;
pub use crate::pad::Pad;
use crate::support::{Seat, Support};

/// Number of rails sharing one sleeper: the half-track model carries `1 / RAILS_PER_SLEEPER`
/// of the sleeper mass and of the ballast under it.
pub const RAILS_PER_SLEEPER: f64 = 2.0;

/// Default distance between the rail seats `l_P` [m]: the paper's Table 1 (standard gauge).
pub const DEFAULT_RAIL_SEAT_DISTANCE: f64 = 1.435;

/// Beam theory of the rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BeamTheory {
    /// Euler-Bernoulli beam: no shear deformation, no rotary inertia.
    EulerBernoulli,
    /// Timoshenko beam: shear deformation and rotary inertia.
    Timoshenko {
        /// Shear modulus `G` [Pa].
        shear_modulus: f64,
        /// Shear coefficient `kappa` [-] (0.4 for vertical bending of UIC60,
        /// `docs/models/physics.md`).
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
    /// Checks every field; errors name the field (`youngs_modulus`; [`Track::validate`] and
    /// the scenario prefix the table, `rail.youngs_modulus`).
    pub fn validate(&self) -> Result<()> {
        require_positive("youngs_modulus", self.youngs_modulus, "[Pa]")?;
        require_positive("second_moment", self.second_moment, "[m^4]")?;
        require_positive("mass_per_length", self.mass_per_length, "[kg/m]")?;
        require_non_negative("damping_per_length", self.damping_per_length, "[N s/m^2]")?;
        require_loss_factor("loss_factor", self.loss_factor)?;
        if let BeamTheory::Timoshenko {
            shear_modulus,
            shear_coefficient,
            area,
        } = self.beam
        {
            require_positive("shear_modulus", shear_modulus, "[Pa]")?;
            require_positive("shear_coefficient", shear_coefficient, "[-]")?;
            if shear_coefficient > 1.0 {
                return Err(Error::invalid(
                    "shear_coefficient",
                    shear_coefficient,
                    "must be in (0, 1]",
                ));
            }
            require_positive("area", area, "[m^2]")?;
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
    /// `span` [m]: `(pi / l)^2 sqrt(EI / mu) / (2 pi)` [Hz] (1422.4 Hz for Table 1,
    /// `docs/models/physics.md`).
    pub fn euler_pinned_pinned_hz(&self, span: f64) -> f64 {
        let pi = std::f64::consts::PI;
        (pi / span).powi(2) * (self.bending_stiffness() / self.mass_per_length).sqrt() / (2.0 * pi)
    }
}

/// How many rails the model carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rails {
    /// One rail on half of each sleeper (the paper's half-track; exact for symmetric loads).
    One,
    /// Both rails on whole sleepers that bounce and, unless `sleeper.roll` is false, roll.
    Two,
}

impl Rails {
    /// Number of rails: 1 or 2.
    pub fn count(self) -> usize {
        match self {
            Rails::One => 1,
            Rails::Two => 2,
        }
    }
}

/// The sleeper (whole sleeper, both rails), a rigid body: it bounces, and on a two-rail track
/// it may roll.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sleeper {
    /// Sleeper spacing `l` [m]: the period of the track.
    pub spacing: f64,
    /// Mass of the whole sleeper [kg] (`mu_S l_S` = 290.0 kg for Table 1).
    pub mass: f64,
    /// Sleeper length `l_S` [m], if known (needed for ballast given per length).
    pub length: Option<f64>,
    /// Distance between the two rail seats `l_P` [m] (Table 1: 1.435 m); two-rail track only.
    pub rail_seat_distance: f64,
    /// True when the sleeper rolls (two DOFs, bounce and roll); false: bounce only, the
    /// sleeper then couples the two rails rigidly. Two-rail track only.
    pub roll: bool,
    /// Roll inertia about the sleeper's centre [kg m^2] (default `m l_S^2 / 12`); `None` when
    /// neither given nor derivable (no `length`).
    pub rotational_inertia: Option<f64>,
}

impl Sleeper {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        require_positive("spacing", self.spacing, "[m]")?;
        require_positive("mass", self.mass, "[kg]")?;
        if let Some(length) = self.length {
            require_positive("length", length, "[m]")?;
        }
        require_positive("rail_seat_distance", self.rail_seat_distance, "[m]")?;
        if let Some(inertia) = self.rotational_inertia {
            require_positive("rotational_inertia", inertia, "[kg m^2]")?;
        }
        Ok(())
    }
}

/// The ballast bed under one whole sleeper: a spring-dashpot to rigid ground (and, under a
/// rolling sleeper, a rotational spring-dashpot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ballast {
    /// Stiffness under the whole sleeper [N/m] (`q_B l_S` = 3.599e8 N/m for Table 1).
    pub stiffness: f64,
    /// Viscous damping under the whole sleeper [N s/m] (`eta_B l_S` = 1.640e5 for Table 1).
    pub damping: f64,
    /// Hysteretic loss factor [-], frequency domain only.
    pub loss_factor: f64,
    /// Rotational stiffness against roll [N m/rad] (default: the Winkler bed along the
    /// sleeper, `q_B l_S^3 / 12`); `None` when neither given nor derivable.
    pub rotational_stiffness: Option<f64>,
    /// Rotational damping against roll [N m s/rad] (default `eta_B l_S^3 / 12`).
    pub rotational_damping: Option<f64>,
}

impl Ballast {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        require_positive("stiffness", self.stiffness, "[N/m]")?;
        require_non_negative("damping", self.damping, "[N s/m]")?;
        require_loss_factor("loss_factor", self.loss_factor)?;
        if let Some(k) = self.rotational_stiffness {
            require_positive("rotational_stiffness", k, "[N m/rad]")?;
        }
        if let Some(c) = self.rotational_damping {
            require_non_negative("rotational_damping", c, "[N m s/rad]")?;
        }
        Ok(())
    }
}

/// One rail on identical, equally spaced supports: the periodic problem that every Floquet
/// solver solves. A one-rail track is one of them; a two-rail track with equal rails is two
/// (its symmetric and antisymmetric motions, [`Track::families`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicRail {
    /// The rail.
    pub rail: Rail,
    /// Support spacing `l` [m].
    pub spacing: f64,
    /// The support under the rail at every sleeper.
    pub support: Support,
}

impl PeriodicRail {
    /// The same problem without any damping (viscous or hysteretic; a pad keeps its storage
    /// stiffness): the structure whose passing and stopping bands are sharply defined.
    pub fn undamped(&self) -> Self {
        let mut rail = self.rail;
        rail.damping_per_length = 0.0;
        rail.loss_factor = 0.0;
        PeriodicRail {
            rail,
            spacing: self.spacing,
            support: self.support.undamped(),
        }
    }
}

/// The motion of a wave family of a two-rail track with equal rails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// The one-rail track: there is only one family.
    Single,
    /// Both rails move alike; the sleepers bounce.
    Symmetric,
    /// The rails move opposite; the sleepers roll (or hold the seats, without roll).
    Antisymmetric,
}

impl Motion {
    /// `"single"`, `"symmetric"` or `"antisymmetric"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Single => "single",
            Motion::Symmetric => "symmetric",
            Motion::Antisymmetric => "antisymmetric",
        }
    }
}

/// One wave family of a track: its motion and the one-rail problem that describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// Which motion.
    pub motion: Motion,
    /// The one-rail periodic problem of that motion.
    pub problem: PeriodicRail,
}

/// A ballasted track: one or two rails on periodically spaced pad-sleeper-ballast supports.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// One rail (on half sleepers) or two (on whole sleepers).
    pub rails: Rails,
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
    pub fn new(
        rails: Rails,
        rail: Rail,
        pad: Pad,
        sleeper: Sleeper,
        ballast: Ballast,
    ) -> Result<Self> {
        let track = Track {
            rails,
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
        self.rail.validate().map_err(|e| e.within("rail"))?;
        self.pad.validate()?;
        self.sleeper.validate().map_err(|e| e.within("sleeper"))?;
        self.ballast.validate().map_err(|e| e.within("ballast"))?;
        require_width_fits(self.pad.width, &[self.sleeper.spacing], "sleeper.spacing")?;
        if self.rails == Rails::Two && self.sleeper.roll {
            let from_length = "a rolling sleeper (sleeper.roll = true, the default on two \
                               rails) needs it: give it, or give sleeper.length so that the \
                               default (a uniform bar on a Winkler bed) can be formed, or set \
                               sleeper.roll = false";
            if self.sleeper.rotational_inertia.is_none() {
                return Err(Error::MissingParameter {
                    key: "sleeper.rotational_inertia".into(),
                    allowed: format!("[kg m^2]: {from_length} (m l_S^2 / 12)"),
                });
            }
            if self.ballast.rotational_stiffness.is_none() {
                return Err(Error::MissingParameter {
                    key: "ballast.rotational_stiffness".into(),
                    allowed: format!("[N m/rad]: {from_length} (k l_S^2 / 12)"),
                });
            }
            if self.ballast.rotational_damping.is_none() {
                return Err(Error::MissingParameter {
                    key: "ballast.rotational_damping".into(),
                    allowed: format!("[N m s/rad]: {from_length} (c l_S^2 / 12)"),
                });
            }
        }
        Ok(())
    }

    /// The paper's Table 1 track with an Euler-Bernoulli rail (UIC60 on 0.6 m spacing).
    pub fn paper_table1() -> Self {
        let sleeper_length = 2.36;
        let mass = 122.88 * sleeper_length;
        let ballast_stiffness = 1.525e8 * sleeper_length;
        let ballast_damping = 6.95e4 * sleeper_length;
        let bar = sleeper_length * sleeper_length / 12.0;
        Track {
            rails: Rails::One,
            rail: Rail {
                beam: BeamTheory::EulerBernoulli,
                youngs_modulus: 2.1e11,
                second_moment: 3.052e-5,
                mass_per_length: 60.31,
                damping_per_length: 4.0e4,
                loss_factor: 0.0,
            },
            pad: Pad::kelvin_voigt(2.6e8, 6.3e4, 0.0),
            sleeper: Sleeper {
                spacing: 0.6,
                mass,
                length: Some(sleeper_length),
                rail_seat_distance: DEFAULT_RAIL_SEAT_DISTANCE,
                roll: true,
                rotational_inertia: Some(mass * bar),
            },
            ballast: Ballast {
                stiffness: ballast_stiffness,
                damping: ballast_damping,
                loss_factor: 0.0,
                rotational_stiffness: Some(ballast_stiffness * bar),
                rotational_damping: Some(ballast_damping * bar),
            },
        }
    }

    /// Table 1 with both rails on whole sleepers that bounce and roll (`l_P = 1.435 m`, roll
    /// inertia `m l_S^2 / 12`, ballast a Winkler bed along the sleeper;
    /// `docs/models/two_rails.md`).
    pub fn paper_table1_two_rails() -> Self {
        let mut track = Self::paper_table1();
        track.rails = Rails::Two;
        track
    }

    /// Table 1 with the rail as a Timoshenko beam: UIC60 steel, density 7850 kg/m^3,
    /// `G = 8.1e10 Pa`, `kappa = 0.4` (`docs/models/physics.md`, "The model").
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
        let mut track = self.clone();
        track.rail.damping_per_length = 0.0;
        track.rail.loss_factor = 0.0;
        track.pad = track.pad.undamped();
        track.ballast.damping = 0.0;
        track.ballast.loss_factor = 0.0;
        track.ballast.rotational_damping = track.ballast.rotational_damping.map(|_| 0.0);
        track
    }

    /// The same track with another pad stiffness [N/m], checked.
    pub fn with_pad_stiffness(&self, pad_stiffness: f64) -> Result<Self> {
        let mut track = self.clone();
        track.pad = track.pad.with_stiffness(pad_stiffness)?;
        track.validate()?;
        Ok(track)
    }

    /// Sleeper spacing `l` [m].
    pub fn sleeper_spacing(&self) -> f64 {
        self.sleeper.spacing
    }

    /// The per-rail support of the one-rail model (and of the symmetric motion of a two-rail
    /// track): the pad in series with half the sleeper on half its ballast.
    pub fn support(&self) -> Support {
        Support {
            pad: self.pad.clone(),
            seat: Seat::Sprung {
                mass: self.sleeper.mass / RAILS_PER_SLEEPER,
                ballast_stiffness: self.ballast.stiffness / RAILS_PER_SLEEPER,
                ballast_damping: self.ballast.damping / RAILS_PER_SLEEPER,
                ballast_loss_factor: self.ballast.loss_factor,
            },
        }
    }

    /// The per-rail support of the antisymmetric motion of a two-rail track
    /// (`docs/models/two_rails.md`): the seat moves `a theta` (`a = l_P / 2`), so per rail it
    /// carries the mass `J / (2 a^2)` on `k_theta / (2 a^2)`, `c_theta / (2 a^2)`; a sleeper that
    /// cannot roll holds the seats (a fixed seat). `None` when the roll data are missing (see
    /// [`Track::validate`]).
    pub fn antisymmetric_support(&self) -> Option<Support> {
        let seat = if self.sleeper.roll {
            let a = 0.5 * self.sleeper.rail_seat_distance;
            let per_rail = 1.0 / (2.0 * a * a);
            Seat::Sprung {
                mass: self.sleeper.rotational_inertia? * per_rail,
                ballast_stiffness: self.ballast.rotational_stiffness? * per_rail,
                ballast_damping: self.ballast.rotational_damping? * per_rail,
                ballast_loss_factor: self.ballast.loss_factor,
            }
        } else {
            Seat::Fixed
        };
        Some(Support {
            pad: self.pad.clone(),
            seat,
        })
    }

    /// The one-rail periodic problem of the one-rail model (for a two-rail track: of its
    /// symmetric motion, which is the same problem).
    pub fn periodic_rail(&self) -> PeriodicRail {
        PeriodicRail {
            rail: self.rail,
            spacing: self.sleeper.spacing,
            support: self.support(),
        }
    }

    /// The wave families of the track: one ([`Motion::Single`]) for one rail; for two equal
    /// rails the symmetric and the antisymmetric motion, each a one-rail problem with its own
    /// support (`docs/models/two_rails.md`, "Decomposition").
    pub fn families(&self) -> Vec<Family> {
        match self.rails {
            Rails::One => vec![Family {
                motion: Motion::Single,
                problem: self.periodic_rail(),
            }],
            Rails::Two => {
                let mut families = vec![Family {
                    motion: Motion::Symmetric,
                    problem: self.periodic_rail(),
                }];
                if let Some(support) = self.antisymmetric_support() {
                    families.push(Family {
                        motion: Motion::Antisymmetric,
                        problem: PeriodicRail {
                            rail: self.rail,
                            spacing: self.sleeper.spacing,
                            support,
                        },
                    });
                }
                families
            }
        }
    }

    /// True when any hysteretic loss factor is non-zero (such a track has no time-domain model).
    pub fn has_loss_factors(&self) -> bool {
        self.rail.loss_factor != 0.0
            || self.pad.hysteretic_loss_factor() != 0.0
            || self.ballast.loss_factor != 0.0
    }
}

/// An error naming `pad.width` unless the pad's length along the rail `width` [m] is smaller
/// than every span of `spans` [m] (given as `key`): a seat must leave rail free between two
/// sleepers.
pub fn require_width_fits(width: f64, spans: &[f64], key: &str) -> Result<()> {
    match spans
        .iter()
        .position(|&span| width >= span || width.is_nan())
    {
        None => Ok(()),
        Some(i) => {
            let which = if spans.len() == 1 {
                format!("{key} = {} m", spans[0])
            } else {
                format!("span {} of {key} ({} m)", i + 1, spans[i])
            };
            Err(Error::invalid(
                "pad.width",
                width,
                &format!(
                    "must be smaller than every sleeper span [m]: the pad does not fit in \
                     {which}"
                ),
            ))
        }
    }
}
