//! Temperature of a viscoelastic pad: time-temperature superposition (`docs/models/pads.md`,
//! "Temperature").
//!
//! The law at temperature `T` is the reference law at the **reduced frequency** `a_T w`:
//! `k*(w; T) = k*_ref(a_T w)`; for a Prony (generalised Maxwell) set this is `tau_i -> a_T tau_i`
//! (and a parallel dashpot `c -> a_T c`). Cold pads (`T < T_ref`, `a_T > 1`) are stiffer.
//!
//! Shift laws:
//! - Williams-Landel-Ferry: `log10 a_T = -C1 (T - T_ref) / (C2 + T - T_ref)`; universal constants
//!   17.44 and 51.6 K at `T_ref = T_g`, i.e. 8.86 and 101.6 K at `T_g + 50 K`. It is singular at
//!   `T = T_ref - C2` and meaningless below: `C2 + T - T_ref <= 0` is an error.
//! - Arrhenius: `ln a_T = (E_a / R) (1 / T - 1 / T_ref)` with absolute temperatures [K] and the
//!   activation energy `E_a` [J/mol].

use crate::error::{require_positive, Error, Result};

/// Molar gas constant `R` [J/(mol K)].
pub const GAS_CONSTANT: f64 = 8.314_462_618;

/// 0 °C in kelvin [K].
pub const ZERO_CELSIUS: f64 = 273.15;

/// How the reduced frequency depends on temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShiftLaw {
    /// Williams-Landel-Ferry, `log10 a_T = -c1 (T - T_ref) / (c2 + T - T_ref)`.
    Wlf {
        /// `C1` [-] (`pad.temperature.wlf_c1`).
        c1: f64,
        /// `C2` [K] (`pad.temperature.wlf_c2`).
        c2: f64,
    },
    /// Arrhenius, `ln a_T = (E_a / R) (1 / T - 1 / T_ref)`, temperatures in kelvin.
    Arrhenius {
        /// Activation energy `E_a` [J/mol] (`pad.temperature.activation_energy`).
        activation_energy: f64,
    },
}

/// The pad's temperature and the shift law that carries the reference law there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Temperature {
    /// Temperature of the pad `T` [°C] (`pad.temperature.value`).
    pub value: f64,
    /// Temperature at which the pad law was given `T_ref` [°C] (`pad.temperature.reference`).
    pub reference: f64,
    /// The shift law.
    pub shift: ShiftLaw,
}

impl Temperature {
    /// Checks every field; errors name the `pad.temperature.*` keys.
    pub fn validate(&self) -> Result<()> {
        check_celsius("pad.temperature.reference", self.reference)?;
        check_celsius("pad.temperature.value", self.value)?;
        match self.shift {
            ShiftLaw::Wlf { c1, c2 } => {
                require_positive("pad.temperature.wlf_c1", c1, "[-]")?;
                require_positive("pad.temperature.wlf_c2", c2, "[K]")?;
            }
            ShiftLaw::Arrhenius { activation_energy } => {
                require_positive(
                    "pad.temperature.activation_energy",
                    activation_energy,
                    "[J/mol]",
                )?;
            }
        }
        self.shift_factor().map(|_| ())
    }

    /// The shift factor `a_T` [-] at [`Temperature::value`]: the law at `T` is the reference
    /// law at the reduced frequency `a_T w`. An error (naming `pad.temperature.value`) where the
    /// WLF law is singular (`C2 + T - T_ref <= 0`) or the factor is not a finite positive number.
    pub fn shift_factor(&self) -> Result<f64> {
        let dt = self.value - self.reference;
        let a = match self.shift {
            ShiftLaw::Wlf { c1, c2 } => {
                if c2 + dt <= 0.0 {
                    return Err(Error::invalid(
                        "pad.temperature.value",
                        self.value,
                        &format!(
                            "the WLF shift is singular at T = T_ref - C2 = {} °C and undefined \
                             below: wlf_c2 + T - T_ref = {:.3} K must be > 0 (WLF holds from \
                             about the glass transition up)",
                            self.reference - c2,
                            c2 + dt
                        ),
                    ));
                }
                10f64.powf(-c1 * dt / (c2 + dt))
            }
            ShiftLaw::Arrhenius { activation_energy } => {
                let t = self.value + ZERO_CELSIUS;
                let tr = self.reference + ZERO_CELSIUS;
                (activation_energy / GAS_CONSTANT * (1.0 / t - 1.0 / tr)).exp()
            }
        };
        if a.is_finite() && a > 0.0 {
            Ok(a)
        } else {
            Err(Error::invalid(
                "pad.temperature.value",
                self.value,
                &format!(
                    "the shift factor a_T = {a:e} is not a finite positive number: the \
                     temperature is too far from the reference {} °C for this shift law",
                    self.reference
                ),
            ))
        }
    }
}

fn check_celsius(key: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > -ZERO_CELSIUS {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            "must be a finite temperature above absolute zero (-273.15) [°C]",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eva(value: f64) -> Temperature {
        Temperature {
            value,
            reference: 20.0,
            shift: ShiftLaw::Wlf {
                c1: 8.86,
                c2: 101.6,
            },
        }
    }

    /// `docs/models/pads.md`: EVA (C1 = 8.86, C2 = 101.6 K at 20 °C) gives a_T = 3.49e-2 at +40 °C,
    /// 0.161 at +30, 9.27 at +10, 148 at 0 and 5.67e5 at -20 °C.
    #[test]
    fn wlf_shift_factors_of_eva_match_the_documented_values() {
        for (t, expected) in [
            (40.0, 3.49e-2),
            (30.0, 0.161),
            (20.0, 1.0),
            (10.0, 9.27),
            (0.0, 148.0),
            (-20.0, 5.67e5),
        ] {
            let a = eva(t).shift_factor().unwrap();
            assert!((a / expected - 1.0).abs() < 5e-3, "{t} °C: {a}");
        }
    }

    /// WLF is singular at T = T_ref - C2: at and below it the shift is an error naming the key.
    #[test]
    fn wlf_below_its_singularity_is_an_error() {
        let e = eva(20.0 - 101.6).validate().unwrap_err().to_string();
        assert!(e.contains("pad.temperature.value"), "{e}");
        assert!(eva(-60.0).validate().is_ok());
    }

    /// Arrhenius: ln a_T = E_a / R (1/T - 1/T_ref), closed form; colder is stiffer (a_T > 1).
    #[test]
    fn arrhenius_shift_is_the_closed_form() {
        let t = Temperature {
            value: 0.0,
            reference: 20.0,
            shift: ShiftLaw::Arrhenius {
                activation_energy: 2.0e5,
            },
        };
        let expected = (2.0e5 / GAS_CONSTANT * (1.0 / 273.15 - 1.0 / 293.15)).exp();
        let a = t.shift_factor().unwrap();
        assert!((a / expected - 1.0).abs() < 1e-14);
        assert!(a > 1.0);
    }
}
