//! Generalised Maxwell (Prony) series and the Prony fit of any pad law.
//!
//! A Prony series is a spring `k_inf` in parallel with Maxwell branches (spring `k_i` in series
//! with a dashpot of relaxation time `tau_i`) and optionally a dashpot `c`:
//!
//! ```text
//! k*(w) = k_inf + sum_i k_i i w tau_i / (1 + i w tau_i) + i w c,
//! k(t)  = k_inf + sum_i k_i exp(-t / tau_i)          (relaxation function)
//! ```
//!
//! It is the form the time domain integrates (each branch an internal force). Any other law is
//! carried there by a **Prony fit** ([`fit`]): non-negative least squares on a log-spaced grid
//! of relaxation times that covers the band of interest half a decade beyond each end, the
//! residual of each sampled frequency weighted by `1 / |k*(w)|` (a relative fit). Non-negative
//! weights make the fitted pad passive (a positive loss factor at every frequency). The fit
//! error is the largest relative error of `|k*|` and the largest phase error over the band,
//! evaluated on a grid four times finer than the one fitted.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::nnls::nnls;
use crate::error::{require_non_negative, require_positive, Error, Result};

/// One Maxwell branch: a spring in series with a dashpot.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MaxwellBranch {
    /// Branch stiffness `k_i` [N/m] (`pad.branch[i].stiffness`), >= 0.
    pub stiffness: f64,
    /// Relaxation time `tau_i` [s] (`pad.branch[i].relaxation_time`), > 0: the branch's
    /// dashpot is `k_i tau_i` [N s/m].
    pub relaxation_time: f64,
}

/// A generalised Maxwell (Prony) pad.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Prony {
    /// Long-term (relaxed) stiffness `k_inf` [N/m] (`pad.stiffness`).
    pub long_term_stiffness: f64,
    /// Parallel dashpot `c` [N s/m] (`pad.damping`), >= 0.
    pub damping: f64,
    /// The Maxwell branches.
    pub branches: Vec<MaxwellBranch>,
}

impl Prony {
    /// Complex stiffness [N/m] at angular frequency `omega` [rad/s].
    pub fn stiffness(&self, omega: f64) -> C64 {
        let mut k = C64::new(self.long_term_stiffness, omega * self.damping);
        for b in &self.branches {
            let x = C64::new(0.0, omega * b.relaxation_time);
            k += b.stiffness * x / (1.0 + x);
        }
        k
    }

    /// Glassy (instantaneous) stiffness `k_inf + sum k_i` [N/m], without the dashpot.
    pub fn glassy_stiffness(&self) -> f64 {
        self.long_term_stiffness + self.branches.iter().map(|b| b.stiffness).sum::<f64>()
    }

    /// The band [Hz] the relaxation times reach, `[1 / (2 pi tau_max), 1 / (2 pi tau_min)]`:
    /// below it every branch is relaxed, above it every branch is glassy (the law is flat
    /// there). `None` without branches.
    pub fn relaxation_band_hz(&self) -> Option<(f64, f64)> {
        let two_pi = 2.0 * std::f64::consts::PI;
        let taus = self.branches.iter().map(|b| b.relaxation_time);
        let max = taus.clone().fold(f64::NAN, f64::max);
        let min = taus.fold(f64::NAN, f64::min);
        (!self.branches.is_empty()).then(|| (1.0 / (two_pi * max), 1.0 / (two_pi * min)))
    }

    /// The same series with every relaxation time (and the dashpot) multiplied by `factor`:
    /// the temperature shift `tau_i -> a_T tau_i`.
    pub fn with_time_scale(&self, factor: f64) -> Self {
        Prony {
            long_term_stiffness: self.long_term_stiffness,
            damping: self.damping * factor,
            branches: self
                .branches
                .iter()
                .map(|b| MaxwellBranch {
                    stiffness: b.stiffness,
                    relaxation_time: b.relaxation_time * factor,
                })
                .collect(),
        }
    }

    /// The same series with every stiffness and the dashpot multiplied by `factor` (the
    /// preload scaling).
    pub fn scaled(&self, factor: f64) -> Self {
        Prony {
            long_term_stiffness: self.long_term_stiffness * factor,
            damping: self.damping * factor,
            branches: self
                .branches
                .iter()
                .map(|b| MaxwellBranch {
                    stiffness: b.stiffness * factor,
                    relaxation_time: b.relaxation_time,
                })
                .collect(),
        }
    }

    /// Checks the series; errors name the scenario keys (`pad.stiffness`, `pad.damping`,
    /// `pad.branch[i].stiffness`, `pad.branch[i].relaxation_time`).
    pub fn validate(&self) -> Result<()> {
        require_positive("pad.stiffness", self.long_term_stiffness, "[N/m]")?;
        require_non_negative("pad.damping", self.damping, "[N s/m]")?;
        for (i, b) in self.branches.iter().enumerate() {
            require_non_negative(&format!("pad.branch[{i}].stiffness"), b.stiffness, "[N/m]")?;
            require_positive(
                &format!("pad.branch[{i}].relaxation_time"),
                b.relaxation_time,
                "[s]",
            )?;
        }
        Ok(())
    }
}

/// The fit error of a Prony series against a law over a band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FitError {
    /// Largest `| |k_fit| / |k| - 1 |` over the band [-].
    pub magnitude: f64,
    /// Largest `|arg k_fit - arg k|` over the band [degrees].
    pub phase_deg: f64,
}

/// A Prony series standing for a pad law over a band, with its error there.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PronyFit {
    /// The series.
    pub series: Prony,
    /// The band it was fitted over [Hz].
    pub band_hz: (f64, f64),
    /// Its error against the law over the band.
    pub error: FitError,
    /// True when the series is the law itself (a Maxwell or Kelvin-Voigt pad), not a fit.
    pub exact: bool,
}

/// Fit settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Relaxation times per decade of the grid [-].
    pub terms_per_decade: f64,
    /// Decades of the grid beyond each end of the band [-].
    pub margin_decades: f64,
    /// Sampled frequencies per decade of the band [-].
    pub samples_per_decade: usize,
}

impl Default for FitOptions {
    /// One relaxation time per decade (a flat loss factor needs about one term per decade,
    /// `docs/models/pads.md`), half a decade beyond each end, 20 samples per decade; the
    /// non-negative fit keeps only the terms it needs. The fractional-Zener EVA pad fits over
    /// 3 Hz-5 kHz within 0.44 % in `|k*|` and 0.28 degrees with 6 branches (2 per decade:
    /// 0.054 %, 10 branches).
    fn default() -> Self {
        FitOptions {
            terms_per_decade: 1.0,
            margin_decades: 0.5,
            samples_per_decade: 20,
        }
    }
}

/// Log-spaced frequencies [Hz] from `lo` to `hi`, `per_decade` per decade, ends included.
pub fn log_grid(lo: f64, hi: f64, per_decade: f64) -> Vec<f64> {
    let decades = (hi / lo).log10();
    let n = ((decades * per_decade).ceil() as usize).max(1);
    (0..=n)
        .map(|k| lo * 10f64.powf(decades * k as f64 / n as f64))
        .collect()
}

/// Fits a Prony series (`k_inf` and branches, no dashpot) to `law(omega)` [N/m] over
/// `band_hz` [Hz] by non-negative least squares (module docs). `law` must be finite on the band.
pub fn fit(law: impl Fn(f64) -> C64, band_hz: (f64, f64), options: FitOptions) -> Result<PronyFit> {
    let (lo, hi) = band_hz;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(Error::invalid(
            "prony fit band",
            format!("[{lo}, {hi}] Hz"),
            "must be a band 0 < lo < hi [Hz]",
        ));
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    let margin = 10f64.powf(options.margin_decades);
    let rates = log_grid(lo / margin, hi * margin, options.terms_per_decade);
    let taus: Vec<f64> = rates.iter().rev().map(|f| 1.0 / (two_pi * f)).collect();
    let samples = log_grid(lo, hi, options.samples_per_decade as f64);
    let targets: Vec<C64> = samples.iter().map(|&f| law(two_pi * f)).collect();
    if let Some((f, k)) = samples
        .iter()
        .zip(&targets)
        .find(|(_, k)| !(k.is_finite() && k.norm() > 0.0))
    {
        return Err(Error::Numerical(format!(
            "prony fit: the law is {k} at {f} Hz, not a finite non-zero stiffness"
        )));
    }
    let m = samples.len();
    let n = taus.len() + 1;
    let mut a = DMatrix::<f64>::zeros(2 * m, n);
    let mut b = DVector::<f64>::zeros(2 * m);
    for (r, (&f, k)) in samples.iter().zip(&targets).enumerate() {
        let w = 1.0 / k.norm();
        let omega = two_pi * f;
        a[(r, 0)] = w;
        for (j, &tau) in taus.iter().enumerate() {
            let x = C64::new(0.0, omega * tau);
            let branch = x / (1.0 + x);
            a[(r, j + 1)] = branch.re * w;
            a[(m + r, j + 1)] = branch.im * w;
        }
        b[r] = k.re * w;
        b[m + r] = k.im * w;
    }
    let x = nnls(&a, &b)?;
    let series = Prony {
        long_term_stiffness: x[0],
        damping: 0.0,
        branches: taus
            .iter()
            .enumerate()
            .filter(|(j, _)| x[j + 1] > 0.0)
            .map(|(j, &tau)| MaxwellBranch {
                stiffness: x[j + 1],
                relaxation_time: tau,
            })
            .collect(),
    };
    if series.long_term_stiffness.is_nan() || series.long_term_stiffness <= 0.0 {
        return Err(Error::Numerical(format!(
            "prony fit over [{lo}, {hi}] Hz: the fitted long-term stiffness is {}: the law \
             cannot be carried by a Prony series with a positive relaxed stiffness over this band",
            series.long_term_stiffness
        )));
    }
    let error = fit_error(&series, &law, band_hz, 4 * options.samples_per_decade);
    Ok(PronyFit {
        series,
        band_hz,
        error,
        exact: false,
    })
}

/// Error of `series` against `law` over `band_hz`, sampled `per_decade` per decade.
pub fn fit_error(
    series: &Prony,
    law: &impl Fn(f64) -> C64,
    band_hz: (f64, f64),
    per_decade: usize,
) -> FitError {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut error = FitError {
        magnitude: 0.0,
        phase_deg: 0.0,
    };
    for f in log_grid(band_hz.0, band_hz.1, per_decade as f64) {
        let omega = two_pi * f;
        let (exact, fitted) = (law(omega), series.stiffness(omega));
        error.magnitude = error
            .magnitude
            .max((fitted.norm() / exact.norm() - 1.0).abs());
        error.phase_deg = error
            .phase_deg
            .max((fitted / exact).arg().abs().to_degrees());
    }
    error
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Prony law is fitted back to itself (to the precision of the grid it lies on).
    #[test]
    fn fit_of_a_prony_series_on_the_grid_is_exact() {
        let band = (10.0, 1000.0);
        let options = FitOptions::default();
        let margin = 10f64.powf(options.margin_decades);
        let rates = log_grid(band.0 / margin, band.1 * margin, options.terms_per_decade);
        let tau = |f: f64| 1.0 / (2.0 * std::f64::consts::PI * f);
        let law = Prony {
            long_term_stiffness: 1.0e8,
            damping: 0.0,
            branches: vec![
                MaxwellBranch {
                    stiffness: 5.0e7,
                    relaxation_time: tau(rates[1]),
                },
                MaxwellBranch {
                    stiffness: 2.0e7,
                    relaxation_time: tau(rates[3]),
                },
            ],
        };
        let fitted = fit(|w| law.stiffness(w), band, options).unwrap();
        assert!(fitted.error.magnitude < 1e-10, "{:?}", fitted.error);
        assert!(fitted.error.phase_deg < 1e-8, "{:?}", fitted.error);
    }

    /// Relaxation band of a branch set: 1 / (2 pi tau) at both ends.
    #[test]
    fn relaxation_band_spans_the_relaxation_times() {
        let p = Prony {
            long_term_stiffness: 1.0,
            damping: 0.0,
            branches: vec![
                MaxwellBranch {
                    stiffness: 1.0,
                    relaxation_time: 1e-2,
                },
                MaxwellBranch {
                    stiffness: 1.0,
                    relaxation_time: 1e-4,
                },
            ],
        };
        let (lo, hi) = p.relaxation_band_hz().unwrap();
        let two_pi = 2.0 * std::f64::consts::PI;
        assert!((lo - 1.0 / (two_pi * 1e-2)).abs() < 1e-12);
        assert!((hi - 1.0 / (two_pi * 1e-4)).abs() < 1e-9);
    }
}
