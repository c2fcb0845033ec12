//! The rail pad as a material: its complex dynamic stiffness `k*(w)` [N/m], the single place
//! where a pad law is evaluated. [`crate::support`] composes it into the support stiffness
//! `Delta(w)` unchanged, whatever the law.
//!
//! Conventions (`docs/models/physics.md`): time dependence `exp(+i w t)`, `k* = k' (1 + i eta)`
//! with the storage stiffness `k'` and the loss factor `eta`. Models, parameter sets and numbers:
//! `docs/models/pads.md`.
//!
//! Laws ([`PadLaw`], `[pad] model`):
//! - `"kelvin-voigt"`: a spring and a dashpot in parallel, with an optional hysteretic loss
//!   factor, `k*(w) = k (1 + i eta) + i w c` (the paper's pad: `q_P`, `eta_P`);
//! - `"maxwell"`: generalised Maxwell (Prony) series, `k*(w) = k_inf + sum k_i i w tau_i /
//!   (1 + i w tau_i) + i w c` ([`prony`]);
//! - `"fractional-zener"`: `k*(w) = (k0 + k_hf (i w tau)^alpha) / (1 + (i w tau)^alpha)`,
//!   `0 < alpha <= 1` (Bagley-Torvik, Pritz);
//! - `"table"`: measured storage stiffness and loss factor against frequency ([`table`]).
//!
//! On top of the law ([`Pad::stiffness`]):
//! - **temperature** ([`temperature`]): the law at the reduced frequency `a_T w`;
//! - **preload** ([`preload`]): the law scaled by `k_t(F) / k_t(F_ref)`, the ratio of tangent
//!   stiffnesses of the static curve at the pad's static force and at the reference;
//! - **storage only**: for band structures, `Re k*(w)` (loss removed) at each frequency.
//!
//! So `k*(w) = [k_t(F) / k_t(F_ref)] k*_law(a_T w)`. For the time domain every law has a Prony
//! form ([`Pad::prony_form`]): exact for Maxwell and Kelvin-Voigt pads, a non-negative
//! least-squares fit with its error for the others.

pub mod nnls;
pub mod preload;
pub mod prony;
pub mod table;
pub mod temperature;

use num_complex::Complex64 as C64;

use crate::error::{require_non_negative, require_positive, Error, Result};
pub use preload::{Preload, StaticCurve};
pub use prony::{FitError, FitOptions, MaxwellBranch, Prony, PronyFit};
pub use table::MeasuredTable;
pub use temperature::{ShiftLaw, Temperature};

/// A pad law: how the pad's complex stiffness depends on frequency (at the reference
/// temperature and preload).
#[derive(Debug, Clone, PartialEq)]
pub enum PadLaw {
    /// Spring and dashpot in parallel: `k*(w) = k (1 + i eta) + i w c`.
    KelvinVoigt {
        /// Stiffness `k` (`q_P`) [N/m].
        stiffness: f64,
        /// Viscous damping `c` (`eta_P`) [N s/m].
        damping: f64,
        /// Hysteretic loss factor `eta` [-] (frequency domain only).
        loss_factor: f64,
    },
    /// Generalised Maxwell (Prony) series.
    Maxwell(Prony),
    /// Fractional Zener: `k*(w) = (k0 + k_hf (i w tau)^alpha) / (1 + (i w tau)^alpha)`.
    FractionalZener {
        /// Static stiffness `k0` [N/m] (`pad.static_stiffness`).
        static_stiffness: f64,
        /// High-frequency (glassy) stiffness `k_hf` [N/m] (`pad.high_frequency_stiffness`),
        /// `>= k0`.
        high_frequency_stiffness: f64,
        /// Relaxation time `tau` [s] (`pad.relaxation_time`).
        relaxation_time: f64,
        /// Fractional order `alpha` [-] (`pad.order`), in (0, 1]; 1 is the standard linear
        /// solid.
        order: f64,
    },
    /// Measured storage stiffness and loss factor against frequency.
    Table(MeasuredTable),
}

impl PadLaw {
    /// The law's name as written in `[pad] model`.
    pub fn name(&self) -> &'static str {
        match self {
            PadLaw::KelvinVoigt { .. } => "kelvin-voigt",
            PadLaw::Maxwell(_) => "maxwell",
            PadLaw::FractionalZener { .. } => "fractional-zener",
            PadLaw::Table(_) => "table",
        }
    }

    /// Complex stiffness `k*(w)` [N/m] of the law at angular frequency `omega` [rad/s] (NaN
    /// outside a table's band).
    pub fn stiffness(&self, omega: f64) -> C64 {
        match self {
            PadLaw::KelvinVoigt {
                stiffness,
                damping,
                loss_factor,
            } => C64::new(*stiffness, stiffness * loss_factor + omega * damping),
            PadLaw::Maxwell(prony) => prony.stiffness(omega),
            PadLaw::FractionalZener {
                static_stiffness,
                high_frequency_stiffness,
                relaxation_time,
                order,
            } => {
                // (i w tau)^alpha = (w tau)^alpha exp(i alpha pi / 2) for w >= 0.
                let x = C64::from_polar(
                    (omega * relaxation_time).powf(*order),
                    order * std::f64::consts::FRAC_PI_2,
                );
                (static_stiffness + high_frequency_stiffness * x) / (1.0 + x)
            }
            PadLaw::Table(table) => table.stiffness(omega / (2.0 * std::f64::consts::PI)),
        }
    }

    /// Checks the law's parameters; errors name the scenario keys.
    pub fn validate(&self) -> Result<()> {
        match self {
            PadLaw::KelvinVoigt {
                stiffness,
                damping,
                loss_factor,
            } => {
                require_positive("pad.stiffness", *stiffness, "[N/m]")?;
                require_non_negative("pad.damping", *damping, "[N s/m]")?;
                require_loss_factor("pad.loss_factor", *loss_factor)
            }
            PadLaw::Maxwell(prony) => prony.validate(),
            PadLaw::FractionalZener {
                static_stiffness,
                high_frequency_stiffness,
                relaxation_time,
                order,
            } => {
                require_positive("pad.static_stiffness", *static_stiffness, "[N/m]")?;
                require_positive(
                    "pad.high_frequency_stiffness",
                    *high_frequency_stiffness,
                    "[N/m]",
                )?;
                if high_frequency_stiffness < static_stiffness {
                    return Err(Error::invalid(
                        "pad.high_frequency_stiffness",
                        high_frequency_stiffness,
                        &format!(
                            "must be >= pad.static_stiffness = {static_stiffness} N/m (with \
                             k_hf < k0 the loss factor is negative: the pad would create energy)"
                        ),
                    ));
                }
                require_positive("pad.relaxation_time", *relaxation_time, "[s]")?;
                if !(order.is_finite() && *order > 0.0 && *order <= 1.0) {
                    return Err(Error::invalid(
                        "pad.order",
                        order,
                        "the fractional order must be in (0, 1] (1: the standard linear solid)",
                    ));
                }
                Ok(())
            }
            PadLaw::Table(table) => table.validate(),
        }
    }
}

/// A rail pad: its law, its temperature and preload, and how it is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Pad {
    /// The law `k*(w)` at the reference temperature and preload.
    pub law: PadLaw,
    /// The band [Hz] (at the reference temperature) where a law fitted to measurements is
    /// known (`pad.fitted_band`); only for the temperature warning. `None`: a Maxwell law is
    /// known over the band its relaxation times reach, a table over its frequencies, a
    /// fractional-Zener law everywhere.
    pub fitted_band_hz: Option<(f64, f64)>,
    /// Temperature and its shift law (`[pad.temperature]`); `None`: the reference.
    pub temperature: Option<Temperature>,
    /// Static curve and preload (`[pad.preload]`); `None`: the law as given.
    pub preload: Option<Preload>,
    /// When true only the storage stiffness `Re k*(w)` is used (loss removed): the undamped
    /// pad of a band-structure calculation.
    pub storage_only: bool,
    /// The pad's length along the rail, `b` [m] (`pad.width`): its stiffness and damping (the
    /// whole law) spread uniformly over `[x_s - b/2, x_s + b/2]` around the sleeper at `x_s`,
    /// a distributed foundation `k*(w) / b` per length between rail and sleeper. 0 (the
    /// default): a point support.
    pub width: f64,
}

impl Pad {
    /// A pad of law `law` at its reference temperature and preload.
    pub fn new(law: PadLaw) -> Self {
        Pad {
            law,
            fitted_band_hz: None,
            temperature: None,
            preload: None,
            storage_only: false,
            width: 0.0,
        }
    }

    /// The same pad spread over the length `width` [m] along the rail ([`Pad::width`]).
    pub fn with_width(&self, width: f64) -> Self {
        Pad {
            width,
            ..self.clone()
        }
    }

    /// True for a pad of zero width (a point support).
    pub fn is_point(&self) -> bool {
        self.width == 0.0
    }

    /// An error naming `pad.width` when the pad has a width and `what` (a solver or feature,
    /// e.g. "the time-domain model") supports only point supports: the one place where a
    /// feature that does not take the width yet refuses it, rather than ignoring it.
    pub fn require_point(&self, what: &str) -> Result<()> {
        if self.is_point() {
            Ok(())
        } else {
            Err(Error::invalid(
                "pad.width",
                self.width,
                &format!(
                    "{what} does not support a pad width yet (a pad spread along the rail); \
                     give pad.width = 0 (a point support) for it"
                ),
            ))
        }
    }

    /// A Kelvin-Voigt pad: stiffness [N/m], viscous damping [N s/m], loss factor [-].
    pub fn kelvin_voigt(stiffness: f64, damping: f64, loss_factor: f64) -> Self {
        Pad::new(PadLaw::KelvinVoigt {
            stiffness,
            damping,
            loss_factor,
        })
    }

    /// A generalised Maxwell pad: long-term stiffness [N/m], parallel dashpot [N s/m] and
    /// branches (stiffness [N/m], relaxation time [s]).
    pub fn maxwell(long_term_stiffness: f64, damping: f64, branches: &[(f64, f64)]) -> Self {
        Pad::new(PadLaw::Maxwell(Prony {
            long_term_stiffness,
            damping,
            branches: branches
                .iter()
                .map(|&(stiffness, relaxation_time)| MaxwellBranch {
                    stiffness,
                    relaxation_time,
                })
                .collect(),
        }))
    }

    /// Set A of `docs/models/pads.md`: the EVA shape (storage modulus ~ f^0.0988, loss factor
    /// 0.15-0.16) as a four-branch Prony series anchored at Table 1's 2.6e8 N/m at 100 Hz.
    pub fn eva_set_a() -> Self {
        Pad::maxwell(
            1.660e8,
            0.0,
            &[
                (5.120e7, 28.30e-3),
                (5.374e7, 2.830e-3),
                (6.813e7, 283.0e-6),
                (1.042e8, 28.30e-6),
            ],
        )
    }

    /// Checks the law, the width (finite, `>= 0`; that it fits between the sleepers is
    /// [`crate::track::Track::validate`]'s check), the fitted band, the temperature and the
    /// preload; errors name the scenario keys (`pad.width`, `pad.stiffness`, `pad.branch[1].relaxation_time`,
    /// `pad.temperature.wlf_c2`, `pad.preload.force_scale`, ...).
    pub fn validate(&self) -> Result<()> {
        self.law.validate()?;
        if !(self.width.is_finite() && self.width >= 0.0) {
            return Err(Error::invalid(
                "pad.width",
                self.width,
                "must be a finite length >= 0 [m] (the pad's length along the rail; 0: a point \
                 support; typical 0.15-0.20 m)",
            ));
        }
        if let Some((lo, hi)) = self.fitted_band_hz {
            if matches!(self.law, PadLaw::KelvinVoigt { .. } | PadLaw::Table(_)) {
                return Err(Error::invalid(
                    "pad.fitted_band",
                    format!("[{lo}, {hi}]"),
                    &format!(
                        "a {} pad takes no fitted band (a table is known over its \
                         frequencies; a Kelvin-Voigt pad is not a fit)",
                        self.law.name()
                    ),
                ));
            }
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
                return Err(Error::invalid(
                    "pad.fitted_band",
                    format!("[{lo}, {hi}]"),
                    "must be two frequencies 0 < lo < hi [Hz]",
                ));
            }
        }
        if let Some(t) = &self.temperature {
            t.validate()?;
        }
        if let Some(p) = &self.preload {
            p.validate()?;
        }
        Ok(())
    }

    /// The temperature shift factor `a_T` [-] (1 without a temperature; NaN if the
    /// temperature does not validate).
    pub fn shift_factor(&self) -> f64 {
        self.temperature
            .as_ref()
            .map_or(1.0, |t| t.shift_factor().unwrap_or(f64::NAN))
    }

    /// The preload factor `k_t(F) / k_t(F_ref)` [-] (1 without a preload or without a value;
    /// NaN if the preload does not validate).
    pub fn preload_scale(&self) -> f64 {
        self.preload
            .as_ref()
            .map_or(1.0, |p| p.scale().unwrap_or(f64::NAN))
    }

    /// Complex dynamic stiffness `k*(w)` [N/m] at angular frequency `omega` [rad/s]:
    /// `[k_t(F) / k_t(F_ref)] k*_law(a_T w)`, its real part only when [`Pad::storage_only`].
    /// NaN where a table law is not known ([`Pad::check_frequency`] gives the error).
    pub fn stiffness(&self, omega: f64) -> C64 {
        let k = self.preload_scale() * self.law.stiffness(self.shift_factor() * omega);
        if self.storage_only {
            C64::new(k.re, 0.0)
        } else {
            k
        }
    }

    /// Static stiffness `k*(0)` [N/m] (with the preload scaling).
    pub fn static_stiffness(&self) -> f64 {
        self.stiffness(0.0).re
    }

    /// The same pad with its loss removed (storage stiffness only).
    pub fn undamped(&self) -> Self {
        Pad {
            storage_only: true,
            ..self.clone()
        }
    }

    /// True for a pad whose stiffness does not depend on frequency once its loss is removed
    /// (a Kelvin-Voigt pad).
    pub fn has_constant_storage_stiffness(&self) -> bool {
        matches!(self.law, PadLaw::KelvinVoigt { .. })
    }

    /// The band [Hz], at the reference temperature, where the law is known from measurements
    /// or a fit: a table's frequencies, else [`Pad::fitted_band_hz`], else the band a Maxwell
    /// law's relaxation times reach; `None` for a law known everywhere.
    pub fn reference_band_hz(&self) -> Option<(f64, f64)> {
        match &self.law {
            PadLaw::Table(t) => Some(t.band_hz()),
            PadLaw::Maxwell(p) => self.fitted_band_hz.or_else(|| p.relaxation_band_hz()),
            PadLaw::FractionalZener { .. } => self.fitted_band_hz,
            PadLaw::KelvinVoigt { .. } => None,
        }
    }

    /// That band at the pad's temperature [Hz]: the reference band divided by `a_T`.
    pub fn known_band_hz(&self) -> Option<(f64, f64)> {
        let a = self.shift_factor();
        self.reference_band_hz().map(|(lo, hi)| (lo / a, hi / a))
    }

    /// An error (naming `pad.frequency`) when the law cannot be evaluated at `frequency_hz`
    /// [Hz]: a table outside its measured band (after the temperature shift).
    pub fn check_frequency(&self, frequency_hz: f64) -> Result<()> {
        if let PadLaw::Table(t) = &self.law {
            let a = self.shift_factor();
            let context = match &self.temperature {
                Some(temp) if a != 1.0 => {
                    format!(" at {} °C (a_T = {a:.3e})", temp.value)
                }
                _ => String::new(),
            };
            t.check_frequency(frequency_hz, a, &context)?;
        }
        Ok(())
    }

    /// Checks every frequency of `frequencies_hz` with [`Pad::check_frequency`].
    pub fn check_frequencies(&self, frequencies_hz: &[f64]) -> Result<()> {
        if let PadLaw::Table(_) = self.law {
            for &f in frequencies_hz {
                self.check_frequency(f)?;
            }
        }
        Ok(())
    }

    /// A warning (text for stderr) when the temperature shift carries the frequencies that
    /// matter, `[lo_hz, hi_hz]` (`lo_hz > 0`), outside the band where a fitted or tabulated law
    /// is known, further than they lie outside it unshifted; `None` otherwise.
    pub fn shift_warning(&self, lo_hz: f64, hi_hz: f64) -> Option<String> {
        let temperature = self.temperature.as_ref()?;
        let a = self.shift_factor();
        let (band_lo, band_hi) = self.reference_band_hz()?;
        if a == 1.0 || !a.is_finite() || lo_hz <= 0.0 {
            return None;
        }
        let (reduced_lo, reduced_hi) = (a * lo_hz, a * hi_hz);
        let above = reduced_hi > band_hi.max(hi_hz) * (1.0 + 1e-9);
        let below = reduced_lo < band_lo.min(lo_hz) * (1.0 - 1e-9);
        if !(above || below) {
            return None;
        }
        let beyond = if above {
            format!(
                "above {} Hz: {} there",
                hz(band_hi),
                match self.law {
                    PadLaw::Maxwell(_) => "every Maxwell branch is glassy (the stiffness is flat)",
                    PadLaw::Table(_) => "the table is not known (a solver needing it stops)",
                    _ => "the law is extrapolated beyond its fit",
                }
            )
        } else {
            format!(
                "below {} Hz: {} there",
                hz(band_lo),
                match self.law {
                    PadLaw::Maxwell(_) =>
                        "every Maxwell branch is relaxed (the stiffness is flat at k_inf, a \
                         fitting artefact)",
                    PadLaw::Table(_) => "the table is not known (a solver needing it stops)",
                    _ => "the law is extrapolated beyond its fit",
                }
            )
        };
        Some(format!(
            "pad at {} °C (reference {} °C): the shift a_T = {a:.3e} carries {}-{} Hz to the \
             reference law's {}-{} Hz, outside the band {}-{} Hz where this {} law is known, \
             {beyond}; a law known over a wider band (a power or fractional law, or \
             measurements at that temperature) is needed for a reliable result",
            temperature.value,
            temperature.reference,
            hz(lo_hz),
            hz(hi_hz),
            hz(reduced_lo),
            hz(reduced_hi),
            hz(band_lo),
            hz(band_hi),
            self.law.name(),
        ))
    }

    /// One line describing the pad: law, temperature, preload.
    pub fn describe(&self) -> String {
        let mut s = match &self.law {
            PadLaw::KelvinVoigt {
                stiffness,
                damping,
                loss_factor,
            } => format!(
                "kelvin-voigt pad (k = {stiffness:e} N/m, c = {damping:e} N s/m, eta = \
                 {loss_factor})"
            ),
            PadLaw::Maxwell(p) => format!(
                "maxwell pad (k_inf = {:e} N/m, {} branches)",
                p.long_term_stiffness,
                p.branches.len()
            ),
            PadLaw::FractionalZener { order, .. } => {
                format!("fractional-zener pad (order {order})")
            }
            PadLaw::Table(t) => format!(
                "measured pad ({} frequencies, {}-{} Hz)",
                t.frequency_hz.len(),
                t.band_hz().0,
                t.band_hz().1
            ),
        };
        if let Some(t) = &self.temperature {
            s += &format!(
                ", at {} °C (reference {} °C, a_T = {:.4e})",
                t.value,
                t.reference,
                self.shift_factor()
            );
        }
        if let Some(p) = &self.preload {
            match p.value {
                Some(v) => {
                    s += &format!(
                        ", preload {v} N (reference {} N, k_t ratio {:.4})",
                        p.reference,
                        self.preload_scale()
                    )
                }
                None => s += &format!(", at its reference preload {} N", p.reference),
            }
        }
        s
    }

    /// How the bands see this pad (for the `bands` output).
    pub fn bands_note(&self) -> String {
        if self.has_constant_storage_stiffness() {
            format!(
                "pad: its stiffness {:e} N/m, damping removed",
                self.undamped().static_stiffness()
            )
        } else {
            format!(
                "pad: storage stiffness Re k*(w) of the {} law at each frequency (loss \
                 removed): {}",
                self.law.name(),
                self.describe()
            )
        }
    }

    /// The hysteretic loss factor of a Kelvin-Voigt pad [-] (a frequency-domain model only);
    /// 0 for the other laws, whose loss comes from the law itself.
    pub fn hysteretic_loss_factor(&self) -> f64 {
        match &self.law {
            PadLaw::KelvinVoigt { loss_factor, .. } => *loss_factor,
            _ => 0.0,
        }
    }

    /// Spring stiffness [N/m] and viscous damping [N s/m] of a Kelvin-Voigt pad without loss
    /// factor, at its temperature (`c -> a_T c`) and preload (both scaled): the pad as the
    /// time domain assembles it. `None` for any other law.
    pub fn spring_dashpot(&self) -> Option<(f64, f64)> {
        match &self.law {
            PadLaw::KelvinVoigt {
                stiffness,
                damping,
                loss_factor,
            } if *loss_factor == 0.0 => {
                let s = self.preload_scale();
                let c = if self.storage_only {
                    0.0
                } else {
                    s * self.shift_factor() * damping
                };
                Some((s * stiffness, c))
            }
            _ => None,
        }
    }

    /// The pad's Prony form over `band_hz` [Hz], for the time domain: the law itself (at its
    /// temperature and preload: `tau_i -> a_T tau_i`, stiffnesses scaled) for a Maxwell pad
    /// and a Kelvin-Voigt pad without loss factor (exact, error 0), else a non-negative
    /// least-squares fit ([`prony::fit`]) with its error over the band.
    pub fn prony_form(&self, band_hz: (f64, f64), options: FitOptions) -> Result<PronyFit> {
        let (a, s) = (self.shift_factor(), self.preload_scale());
        let exact = match &self.law {
            PadLaw::Maxwell(p) => Some(p.with_time_scale(a).scaled(s)),
            PadLaw::KelvinVoigt {
                stiffness,
                damping,
                loss_factor,
            } if *loss_factor == 0.0 => Some(Prony {
                long_term_stiffness: s * stiffness,
                damping: if self.storage_only {
                    0.0
                } else {
                    s * a * damping
                },
                branches: Vec::new(),
            }),
            _ => None,
        };
        let pad = Pad {
            storage_only: false,
            ..self.clone()
        };
        if let Some(series) = exact {
            let error = prony::fit_error(&series, &|w| self.stiffness(w), band_hz, 20);
            return Ok(PronyFit {
                series,
                band_hz,
                error,
                exact: true,
            });
        }
        for f in [band_hz.0, band_hz.1] {
            self.check_frequency(f)?;
        }
        prony::fit(|w| pad.stiffness(w), band_hz, options)
    }

    /// The same pad at another temperature [°C] (a temperature study); errors name
    /// `pad.temperature` (no shift law given) or `pad.temperature.value`.
    pub fn with_temperature(&self, celsius: f64) -> Result<Self> {
        let mut pad = self.clone();
        match &mut pad.temperature {
            Some(t) => t.value = celsius,
            None => {
                return Err(Error::MissingParameter {
                    key: "pad.temperature".into(),
                    allowed: "a pad at another temperature needs its shift law: give \
                              [pad.temperature] with reference [°C] and wlf_c1 [-], wlf_c2 [K] \
                              or activation_energy [J/mol]"
                        .into(),
                })
            }
        }
        pad.validate()?;
        Ok(pad)
    }

    /// The same pad under another static force [N] (a preload study); errors name
    /// `pad.preload` (no static curve given) or `pad.preload.value`.
    pub fn with_preload(&self, force: f64) -> Result<Self> {
        let mut pad = self.clone();
        match &mut pad.preload {
            Some(p) => p.value = Some(force),
            None => {
                return Err(Error::MissingParameter {
                    key: "pad.preload".into(),
                    allowed: "a pad under another preload needs its static curve: give \
                              [pad.preload] with law = \"exponential\", \"power\" or \"table\", \
                              its parameters, and reference [N]"
                        .into(),
                })
            }
        }
        pad.validate()?;
        Ok(pad)
    }

    /// The pad as the frequency domain evaluates it: under `preload` [N] when given (a
    /// command-line value, needing `[pad.preload]`), else under `[pad.preload] value`. A pad
    /// with a static curve but neither is an error naming `pad.preload.value`: its dynamic
    /// law depends on the preload, which is then unknown.
    pub fn at_preload(&self, preload: Option<f64>) -> Result<Self> {
        match (preload, &self.preload) {
            (Some(force), _) => self.with_preload(force),
            (None, Some(p)) if p.value.is_none() => Err(Error::MissingParameter {
                key: "pad.preload.value".into(),
                allowed: format!(
                    "the pad's law depends on its preload ([pad.preload], reference {} N): the \
                     frequency-domain commands need the static force on the pad [N]: give \
                     [pad.preload] value or --preload N",
                    p.reference
                ),
            }),
            _ => Ok(self.clone()),
        }
    }

    /// The same pad with another stiffness [N/m] (the varied value of a pad study): the
    /// Kelvin-Voigt stiffness. An error (naming `pad.stiffness`) for the other laws.
    pub fn with_stiffness(&self, stiffness: f64) -> Result<Self> {
        let mut pad = self.clone();
        match &mut pad.law {
            PadLaw::KelvinVoigt { stiffness: k, .. } => *k = stiffness,
            other => {
                return Err(Error::invalid(
                    "pad.stiffness",
                    stiffness,
                    &format!(
                        "only a kelvin-voigt pad is varied by its stiffness; this pad is {}: \
                         vary its temperature or preload instead",
                        other.name()
                    ),
                ))
            }
        }
        pad.validate()?;
        Ok(pad)
    }
}

/// A frequency [Hz] with four significant digits, plain where that reads well.
fn hz(f: f64) -> String {
    if (0.01..1e5).contains(&f.abs()) {
        let digits = (3 - f.abs().log10().floor() as i32).max(0) as usize;
        format!("{f:.digits$}")
    } else {
        format!("{f:.3e}")
    }
}

/// Checks a hysteretic loss factor: any finite value >= 0 (1.0 is the usual ballast value of
/// TWINS-type track models).
pub fn require_loss_factor(key: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            "a loss factor must be a finite number >= 0 [-]",
        ))
    }
}

#[cfg(test)]
mod tests;
