//! Dynamic stiffness of one pad-sleeper-ballast support, `Delta(w)`: the single source of
//! this formula for every solver.
//!
//! The pad (complex stiffness `k_p*(w)` from its law, [`crate::pad`]) is in series with its
//! seat: the sleeper's share of mass `m_s` on the ballast's share (`k_b`, `c_b`, `eta_b`), or a
//! seat that does not move. With time dependence `exp(+i w t)` (paper eq. 2.7,
//! `docs/models/physics.md`, "Conventions"):
//!
//! ```text
//! Delta(w) = k_p*(w) (k_b* - w^2 m_s + i w c_b) / (k_p*(w) + k_b* - w^2 m_s + i w c_b)
//! k_p*(w) = k_p (1 + i eta_p) + i w c_p   (Kelvin-Voigt pad),   k_b* = k_b (1 + i eta_b)
//! ```
//!
//! A fixed seat gives `Delta = k_p*(w)`. The force that the support exerts on the rail is
//! `-Delta(w) w_rail`; the seat moves `u = T(w) w_rail` with the transmissibility
//! `T = k_p* / denominator` (0 for a fixed seat).

use num_complex::Complex64 as C64;

use crate::pad::Pad;

/// What the pad rests on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Seat {
    /// A rigid mass (this rail's share of the sleeper) on a spring-dashpot to rigid ground (its
    /// share of the ballast).
    Sprung {
        /// Mass carried by this rail `m_s` [kg] (half the sleeper in the one-rail model).
        mass: f64,
        /// Ballast stiffness under it `k_b` [N/m].
        ballast_stiffness: f64,
        /// Ballast viscous damping under it `c_b` [N s/m].
        ballast_damping: f64,
        /// Ballast loss factor `eta_b` [-] (frequency domain only).
        ballast_loss_factor: f64,
    },
    /// A seat that does not move: the antisymmetric motion of a sleeper that cannot roll.
    Fixed,
}

/// One support per rail: a pad on its seat, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// The rail pad.
    pub pad: Pad,
    /// What the pad rests on.
    pub seat: Seat,
}

impl Support {
    /// Complex pad stiffness `k_p*(w)` [N/m] at angular frequency `omega` [rad/s].
    pub fn pad_impedance(&self, omega: f64) -> C64 {
        self.pad.stiffness(omega)
    }

    /// The pad's length along the rail `b` [m] ([`Pad::width`]; 0: a point support).
    pub fn width(&self) -> f64 {
        self.pad.width
    }

    /// The pad of a width `b > 0` as a distributed foundation: its stiffness per length of
    /// seat, `k_p*(w) / b` [N/m^2] (every pad law spread uniformly over the seat).
    pub fn pad_per_length(&self, omega: f64) -> C64 {
        self.pad_impedance(omega) / self.pad.width
    }

    /// Complex dynamic stiffness of the seat, `k_b* - w^2 m_s + i w c_b` [N/m]; `None` for a
    /// fixed seat (infinitely stiff).
    pub fn sleeper_on_ballast(&self, omega: f64) -> Option<C64> {
        match self.seat {
            Seat::Sprung {
                mass,
                ballast_stiffness,
                ballast_damping,
                ballast_loss_factor,
            } => Some(C64::new(
                ballast_stiffness - omega * omega * mass,
                ballast_stiffness * ballast_loss_factor + omega * ballast_damping,
            )),
            Seat::Fixed => None,
        }
    }

    /// Numerator and denominator of `Delta(w) = numerator / denominator` [N^2/m^2, N/m]
    /// (`(k_p*, 1)` for a fixed seat). Band-edge root finding multiplies by the denominator
    /// to remove the pole of `Delta` at the sleeper's in-phase resonance.
    pub fn stiffness_fraction(&self, omega: f64) -> (C64, C64) {
        let pad = self.pad_impedance(omega);
        match self.sleeper_on_ballast(omega) {
            Some(seat) => (pad * seat, pad + seat),
            None => (pad, C64::new(1.0, 0.0)),
        }
    }

    /// Dynamic stiffness `Delta(w)` [N/m] of the support seen by the rail at angular
    /// frequency `omega` [rad/s].
    pub fn dynamic_stiffness(&self, omega: f64) -> C64 {
        let (numerator, denominator) = self.stiffness_fraction(omega);
        numerator / denominator
    }

    /// Seat displacement per unit rail displacement at the support, `u / w` [-] (0 for a
    /// fixed seat).
    pub fn transmissibility(&self, omega: f64) -> C64 {
        match self.sleeper_on_ballast(omega) {
            Some(seat) => {
                let pad = self.pad_impedance(omega);
                pad / (pad + seat)
            }
            None => C64::new(0.0, 0.0),
        }
    }

    /// Static stiffness [N/m]: pad and ballast springs in series, `k_p k_b / (k_p + k_b)` (the
    /// pad alone on a fixed seat).
    pub fn static_stiffness(&self) -> f64 {
        let k_p = self.pad.static_stiffness();
        match self.seat {
            Seat::Sprung {
                ballast_stiffness, ..
            } => k_p * ballast_stiffness / (k_p + ballast_stiffness),
            Seat::Fixed => k_p,
        }
    }

    /// Frequency [Hz] at which an undamped `Delta` has its pole: the sleeper's resonance
    /// between pad and ballast with the rail held, `sqrt((k_p + k_b) / m_s) / 2 pi`
    /// (277.2 Hz for Table 1; the paper prints 277.0), with the pad's static stiffness.
    /// `None` for a fixed seat.
    pub fn sleeper_resonance_hz(&self) -> Option<f64> {
        match self.seat {
            Seat::Sprung {
                mass,
                ballast_stiffness,
                ..
            } => Some(
                ((self.pad.static_stiffness() + ballast_stiffness) / mass).sqrt()
                    / (2.0 * std::f64::consts::PI),
            ),
            Seat::Fixed => None,
        }
    }

    /// The same support with every loss removed: the pad's storage stiffness only, no ballast
    /// damping or loss factor.
    pub fn undamped(&self) -> Self {
        Support {
            pad: self.pad.undamped(),
            seat: match self.seat {
                Seat::Sprung {
                    mass,
                    ballast_stiffness,
                    ..
                } => Seat::Sprung {
                    mass,
                    ballast_stiffness,
                    ballast_damping: 0.0,
                    ballast_loss_factor: 0.0,
                },
                Seat::Fixed => Seat::Fixed,
            },
        }
    }
}

/// A support as the time domain assembles it: a pad spring-dashpot from the rail to a seat
/// mass, and a ballast spring-dashpot from the seat to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportElements {
    /// Pad stiffness [N/m].
    pub pad_stiffness: f64,
    /// Pad viscous damping [N s/m].
    pub pad_damping: f64,
    /// Seat (sleeper share) mass [kg].
    pub sleeper_mass: f64,
    /// Ballast stiffness [N/m].
    pub ballast_stiffness: f64,
    /// Ballast viscous damping [N s/m].
    pub ballast_damping: f64,
}

impl Support {
    /// The springs, dashpots and mass of a Kelvin-Voigt pad on a sprung seat without loss
    /// factors; `None` for a support the time domain cannot assemble this way (a loss factor,
    /// another pad law, a fixed seat).
    pub fn elements(&self) -> Option<SupportElements> {
        let (pad_stiffness, pad_damping) = self.pad.spring_dashpot()?;
        self.elements_with_pad(pad_stiffness, pad_damping)
    }

    /// The springs, dashpots and mass of this support with the pad's spring `pad_stiffness`
    /// [N/m] and dashpot `pad_damping` [N s/m] given (a viscoelastic pad's long-term spring and
    /// parallel dashpot, its Maxwell branches apart); `None` for a seat the time domain cannot
    /// assemble (a ballast loss factor, a fixed seat).
    pub fn elements_with_pad(
        &self,
        pad_stiffness: f64,
        pad_damping: f64,
    ) -> Option<SupportElements> {
        match self.seat {
            Seat::Sprung {
                mass,
                ballast_stiffness,
                ballast_damping,
                ballast_loss_factor,
            } => (ballast_loss_factor == 0.0).then_some(SupportElements {
                pad_stiffness,
                pad_damping,
                sleeper_mass: mass,
                ballast_stiffness,
                ballast_damping,
            }),
            Seat::Fixed => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::Track;

    /// Per-rail values of `docs/models/physics.md` ("The model"): m_s = 144.998 kg,
    /// k_b = 1.7995e8 N/m, c_b = 8.201e4 N s/m.
    #[test]
    fn half_track_support_is_half_the_sleeper_on_half_its_ballast() {
        let Seat::Sprung {
            mass,
            ballast_stiffness,
            ballast_damping,
            ..
        } = Track::paper_table1().support().seat
        else {
            panic!("the one-rail support has a sprung seat")
        };
        assert!((mass - 144.9984).abs() < 1e-3);
        assert!((ballast_stiffness - 1.7995e8).abs() < 1e4);
        assert!((ballast_damping - 8.2010e4).abs() < 1.0);
    }

    /// At w = 0 the support is the pad and ballast springs in series.
    #[test]
    fn static_support_is_springs_in_series() {
        let s = Track::paper_table1().support();
        let d = s.dynamic_stiffness(0.0);
        assert!((d.re - s.static_stiffness()).abs() < 1e-6 * s.static_stiffness());
        assert_eq!(d.im, 0.0);
    }

    /// 277.2 Hz: sqrt((k_b + k_p)/m_s)/2pi (`docs/models/physics.md`; the paper prints 277.0).
    #[test]
    fn sleeper_resonance_is_277_2_hz() {
        let f = Track::paper_table1()
            .support()
            .sleeper_resonance_hz()
            .unwrap();
        assert!((f - 277.2).abs() < 0.05, "{f}");
    }

    /// A fixed seat: Delta is the pad, the seat does not move.
    #[test]
    fn fixed_seat_support_is_the_pad() {
        let s = Support {
            pad: Pad::kelvin_voigt(2.6e8, 6.3e4, 0.0),
            seat: Seat::Fixed,
        };
        let w = 700.0;
        assert_eq!(s.dynamic_stiffness(w), s.pad_impedance(w));
        assert_eq!(s.transmissibility(w), C64::new(0.0, 0.0));
    }
}
