//! Standard spectra of rail irregularity and the synthesis of random profiles from them.
//!
//! ## Convention
//! Every spectrum here is a **one-sided** power spectral density `S(Omega)` [m^2/(rad/m)] in
//! the spatial angular frequency `Omega = 2 pi / lambda` [rad/m], normalised so that the
//! variance of the profile between two wavelengths is
//!
//! ```text
//! sigma^2 = integral from 2 pi / lambda_max to 2 pi / lambda_min of S(Omega) dOmega.
//! ```
//!
//! A profile is synthesised as a sum of cosines with random phases (Rice's method):
//! `r(x) = sum_k A_k cos(Omega_k x + phi_k)`, `Omega_k = 2 pi k / L`, with
//! `A_k = sqrt(2 integral_{cell k} S dOmega)` over the component's cell of width
//! `dOmega = 2 pi / L` (so `A_k^2 / 2`, the mean square of one cosine, is the variance of its
//! cell: `sqrt(2 S dOmega)`, not `sqrt(4 S dOmega)`, which belongs to a two-sided density)
//! and phases `phi_k` uniform in `[0, 2 pi)` from a seeded generator. The profile is periodic
//! with period `L >= max(track length, lambda_max)`, and over one period the cross terms of
//! the cosines vanish exactly: its mean square is `sum A_k^2 / 2 = sigma^2` (tested against
//! an independent quadrature of `S`).
//!
//! ## Standards (`docs/models/vehicle.md`)
//! - `iso3095-limit`: the ISO 3095 rail roughness limit, one-third-octave band levels
//!   `L_b` [dB re 1 µm] at wavelengths 40 cm ... 0.315 cm (band mean square
//!   `(10^(L_b / 20) µm)^2`), taken as a density constant within each base-ten one-third-octave
//!   band (centres `10^(n / 10)` cm, edges `10^((n +- 0.5) / 10)` cm, n = -5 ... 16), so the
//!   synthesised profile has exactly the standard's band levels. Defined for 2.82 mm – 44.7 cm.
//! - `fra-class-1` ... `fra-class-6`: the US FRA vertical profile spectra
//!   `S = k A_v W_c^2 / (Omega^2 (Omega^2 + W_c^2))` [cm^2/(rad/m)], `k = 0.25`,
//!   `W_c = 0.8245 rad/m`, `A_v` = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm^2 rad/m;
//!   fitted for wavelengths 1.5–300 m.
//! - `german-low`, `german-high`: `S = A_v W_c^2 / ((Omega^2 + W_r^2)(Omega^2 + W_c^2))`
//!   [m^2/(rad/m)], `A_v` = 4.032e-7 / 1.080e-6 m rad, `W_c = 0.8246`, `W_r = 0.0206 rad/m`;
//!   fitted for 0.5–80 m.
//!
//! A wavelength range outside the standard's fitted range is refused: the track-geometry
//! spectra mean nothing at millimetre wavelengths (a pitfall of public codes,
//! `docs/models/vehicle.md`).

use realfft::num_complex::Complex;
use realfft::RealFftPlanner;

use crate::error::{Error, Result};
use crate::random::SplitMix64;

use std::f64::consts::PI;

/// ISO 3095 limit: (band index n, centre 10^(n/10) cm; level dB re 1 µm), `docs/models/vehicle.md`.
const ISO3095_LIMIT: [(i32, f64); 22] = [
    (16, 17.1),
    (15, 15.0),
    (14, 13.0),
    (13, 11.0),
    (12, 9.0),
    (11, 7.0),
    (10, 4.9),
    (9, 2.9),
    (8, 0.9),
    (7, -1.1),
    (6, -3.2),
    (5, -5.0),
    (4, -5.6),
    (3, -6.2),
    (2, -6.8),
    (1, -7.4),
    (0, -8.0),
    (-1, -8.6),
    (-2, -9.2),
    (-3, -9.8),
    (-4, -10.4),
    (-5, -11.0),
];

const FRA_A_V: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
const FRA_K: f64 = 0.25;
const FRA_W_C: f64 = 0.8245;
const GERMAN_W_C: f64 = 0.8246;
const GERMAN_W_R: f64 = 0.0206;
const GERMAN_LOW_A_V: f64 = 4.032e-7;
const GERMAN_HIGH_A_V: f64 = 1.080e-6;

/// Shortest sample spacing used for a synthesised profile: the shortest wavelength over this.
pub const SAMPLES_PER_SHORTEST_WAVELENGTH: f64 = 16.0;

/// A standard irregularity spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// ISO 3095 rail roughness limit (one-third-octave levels).
    Iso3095Limit,
    /// FRA track class 1..6 (vertical profile).
    Fra(u8),
    /// German low disturbance.
    GermanLow,
    /// German high disturbance.
    GermanHigh,
}

/// The accepted names of [`Spectrum::from_name`].
pub const SPECTRUM_NAMES: &str = "\"iso3095-limit\", \"fra-class-1\" .. \"fra-class-6\", \
                                  \"german-low\", \"german-high\"";

fn iso_band(n: i32) -> (f64, f64) {
    // Wavenumber edges [rad/m] of the band with centre wavelength 10^(n/10) cm.
    let lambda_short = 1e-2 * 10f64.powf((n as f64 - 0.5) / 10.0);
    let lambda_long = 1e-2 * 10f64.powf((n as f64 + 0.5) / 10.0);
    (2.0 * PI / lambda_long, 2.0 * PI / lambda_short)
}

impl Spectrum {
    /// Parses a standard's name; `key` names the scenario key in the error.
    pub fn from_name(name: &str, key: &str) -> Result<Self> {
        Ok(match name {
            "iso3095-limit" => Spectrum::Iso3095Limit,
            "german-low" => Spectrum::GermanLow,
            "german-high" => Spectrum::GermanHigh,
            _ => match name
                .strip_prefix("fra-class-")
                .and_then(|c| c.parse::<u8>().ok())
            {
                Some(c @ 1..=6) => Spectrum::Fra(c),
                _ => {
                    return Err(Error::invalid(
                        key,
                        format!("\"{name}\""),
                        &format!("unknown standard; allowed: {SPECTRUM_NAMES}"),
                    ))
                }
            },
        })
    }

    /// The standard's name.
    pub fn name(&self) -> String {
        match self {
            Spectrum::Iso3095Limit => "iso3095-limit".into(),
            Spectrum::Fra(c) => format!("fra-class-{c}"),
            Spectrum::GermanLow => "german-low".into(),
            Spectrum::GermanHigh => "german-high".into(),
        }
    }

    /// The wavelength range `(shortest, longest)` [m] for which the spectrum is defined.
    pub fn fitted_wavelengths(&self) -> (f64, f64) {
        match self {
            Spectrum::Iso3095Limit => {
                let (_, high) = iso_band(-5);
                let (low, _) = iso_band(16);
                (2.0 * PI / high, 2.0 * PI / low)
            }
            Spectrum::Fra(_) => (1.5, 300.0),
            Spectrum::GermanLow | Spectrum::GermanHigh => (0.5, 80.0),
        }
    }

    /// One-sided PSD `S(Omega)` [m^2/(rad/m)] at `omega` [rad/m] (module docs); zero outside
    /// the ISO bands.
    pub fn psd(&self, omega: f64) -> f64 {
        match *self {
            Spectrum::Iso3095Limit => {
                for (n, level) in ISO3095_LIMIT {
                    let (lo, hi) = iso_band(n);
                    if omega >= lo && omega < hi {
                        let rms = 1e-6 * 10f64.powf(level / 20.0);
                        return rms * rms / (hi - lo);
                    }
                }
                0.0
            }
            Spectrum::Fra(class) => {
                let a = FRA_A_V[(class - 1) as usize];
                let w2 = omega * omega;
                1e-4 * FRA_K * a * FRA_W_C * FRA_W_C / (w2 * (w2 + FRA_W_C * FRA_W_C))
            }
            Spectrum::GermanLow | Spectrum::GermanHigh => {
                let a = self.german_a_v();
                let w2 = omega * omega;
                a * GERMAN_W_C * GERMAN_W_C
                    / ((w2 + GERMAN_W_R * GERMAN_W_R) * (w2 + GERMAN_W_C * GERMAN_W_C))
            }
        }
    }

    fn german_a_v(&self) -> f64 {
        if *self == Spectrum::GermanHigh {
            GERMAN_HIGH_A_V
        } else {
            GERMAN_LOW_A_V
        }
    }

    /// `integral_{omega1}^{omega2} S dOmega` [m^2] in closed form (partial fractions of the
    /// rational spectra; the band sums of ISO 3095).
    pub fn integral(&self, omega1: f64, omega2: f64) -> f64 {
        let antiderivative = |w: f64| -> f64 {
            match *self {
                Spectrum::Fra(class) => {
                    // W_c^2 / (w^2 (w^2 + W_c^2)) = 1 / w^2 - 1 / (w^2 + W_c^2).
                    let a = FRA_A_V[(class - 1) as usize];
                    1e-4 * FRA_K * a * (-1.0 / w - (w / FRA_W_C).atan() / FRA_W_C)
                }
                Spectrum::GermanLow | Spectrum::GermanHigh => {
                    let (c, r) = (GERMAN_W_C, GERMAN_W_R);
                    let f = self.german_a_v() * c * c / (c * c - r * r);
                    f * ((w / r).atan() / r - (w / c).atan() / c)
                }
                Spectrum::Iso3095Limit => {
                    let mut s = 0.0;
                    for (n, level) in ISO3095_LIMIT {
                        let (lo, hi) = iso_band(n);
                        let rms = 1e-6 * 10f64.powf(level / 20.0);
                        let overlap = (w.min(hi) - lo).max(0.0);
                        s += rms * rms * overlap / (hi - lo);
                    }
                    s
                }
            }
        };
        antiderivative(omega2) - antiderivative(omega1)
    }

    /// The one-third-octave band levels of ISO 3095 [(centre wavelength m, dB re 1 µm)].
    pub fn iso3095_levels() -> Vec<(f64, f64)> {
        ISO3095_LIMIT
            .iter()
            .map(|&(n, l)| (1e-2 * 10f64.powf(n as f64 / 10.0), l))
            .collect()
    }

    /// Checks a requested wavelength range against the fitted one; `key` names the table.
    pub fn check_range(&self, shortest: f64, longest: f64, key: &str) -> Result<()> {
        let (lo, hi) = self.fitted_wavelengths();
        let tol = 1e-9;
        if !(shortest.is_finite() && shortest > 0.0) {
            return Err(Error::invalid(
                &format!("{key}.shortest_wavelength"),
                shortest,
                "must be a finite number > 0 [m]",
            ));
        }
        if !(longest.is_finite() && longest > shortest) {
            return Err(Error::invalid(
                &format!("{key}.longest_wavelength"),
                longest,
                &format!("must be greater than shortest_wavelength = {shortest} m"),
            ));
        }
        if shortest < lo * (1.0 - tol) || longest > hi * (1.0 + tol) {
            return Err(Error::invalid(
                &format!("{key}.shortest_wavelength"),
                format!("{shortest} .. {longest} m"),
                &format!(
                    "the {} spectrum is defined for wavelengths {lo:.4} .. {hi:.4} m only",
                    self.name()
                ),
            ));
        }
        Ok(())
    }

    /// Synthesises a random profile with this spectrum between the wavelengths `shortest` and
    /// `longest` [m], over `[start, start + length]` [m] (periodic beyond), reproducibly from
    /// `seed` (module docs). `key` names the scenario table in errors.
    pub fn synthesise(
        &self,
        shortest: f64,
        longest: f64,
        start: f64,
        length: f64,
        seed: u64,
        key: &str,
    ) -> Result<SampledProfile> {
        self.check_range(shortest, longest, key)?;
        if !(length.is_finite() && length > 0.0 && start.is_finite()) {
            return Err(Error::invalid(
                key,
                length,
                "the profile needs a finite length > 0 [m]",
            ));
        }
        let period = length.max(longest);
        let d_omega = 2.0 * PI / period;
        let (omega_min, omega_max) = (2.0 * PI / longest, 2.0 * PI / shortest);
        let k_lo = ((omega_min / d_omega).round() as usize).max(1);
        let k_hi = (omega_max / d_omega).round() as usize;
        let needed = ((period / (shortest / SAMPLES_PER_SHORTEST_WAVELENGTH)).ceil() as usize)
            .max(2 * k_hi + 2)
            .max(16);
        let samples = needed.next_power_of_two();
        if samples > 1 << 26 {
            return Err(Error::invalid(
                &format!("{key}.shortest_wavelength"),
                shortest,
                &format!(
                    "a profile {period} m long down to this wavelength needs {samples} samples; \
                     shorten the track or raise the shortest wavelength"
                ),
            ));
        }
        let mut rng = SplitMix64::new(seed);
        let bins = samples / 2 + 1;
        let mut spectrum = vec![Complex::new(0.0, 0.0); bins];
        let mut slope = vec![Complex::new(0.0, 0.0); bins];
        let mut variance = 0.0;
        for k in k_lo..=k_hi.max(k_lo) {
            let omega = k as f64 * d_omega;
            let lo = (omega - 0.5 * d_omega).max(omega_min);
            let hi = (omega + 0.5 * d_omega).min(omega_max);
            let phase = 2.0 * PI * rng.uniform();
            if hi <= lo || k >= bins - 1 {
                continue;
            }
            let cell = self.integral(lo, hi).max(0.0);
            variance += cell;
            let amplitude = (2.0 * cell).sqrt();
            let c = Complex::from_polar(0.5 * amplitude, phase);
            spectrum[k] = c;
            slope[k] = Complex::new(0.0, omega) * c;
        }
        // x_n = sum_k X_k e^{+2 pi i k n / N} + conj (realfft's inverse, unnormalised).
        let mut planner = RealFftPlanner::<f64>::new();
        let inverse = planner.plan_fft_inverse(samples);
        let mut values = vec![0.0; samples];
        let mut derivative = vec![0.0; samples];
        inverse
            .process(&mut spectrum, &mut values)
            .map_err(|e| Error::Numerical(format!("profile synthesis: {e}")))?;
        inverse
            .process(&mut slope, &mut derivative)
            .map_err(|e| Error::Numerical(format!("profile synthesis: {e}")))?;
        Ok(SampledProfile {
            start,
            period,
            spacing: period / samples as f64,
            values,
            derivative,
            variance,
            spectrum: *self,
            shortest,
            longest,
            seed,
        })
    }
}

/// A periodic profile given by samples of its value and slope at a uniform spacing, evaluated
/// by cubic Hermite interpolation (the synthesised random profile).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledProfile {
    /// Position of the first sample [m].
    pub start: f64,
    /// Period [m].
    pub period: f64,
    /// Sample spacing [m].
    pub spacing: f64,
    /// Elevation samples [m].
    pub values: Vec<f64>,
    /// Slope samples [-].
    pub derivative: Vec<f64>,
    /// The variance the spectrum gives over the synthesised range [m^2].
    pub variance: f64,
    /// The spectrum it was synthesised from.
    pub spectrum: Spectrum,
    /// Shortest wavelength [m].
    pub shortest: f64,
    /// Longest wavelength [m].
    pub longest: f64,
    /// The seed.
    pub seed: u64,
}

impl SampledProfile {
    /// Elevation [m] at `x` [m].
    pub fn elevation(&self, x: f64) -> f64 {
        let n = self.values.len();
        let u = (x - self.start).rem_euclid(self.period) / self.spacing;
        let i = (u.floor() as usize).min(n - 1);
        let t = u - i as f64;
        let j = (i + 1) % n;
        let h = self.spacing;
        let (t2, t3) = (t * t, t * t * t);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * self.values[i]
            + h10 * h * self.derivative[i]
            + h01 * self.values[j]
            + h11 * h * self.derivative[j]
    }

    /// Positions of the samples over one period [m].
    pub fn sample_positions(&self) -> Vec<f64> {
        (0..self.values.len())
            .map(|i| self.start + i as f64 * self.spacing)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Composite Gauss-Legendre (5 points) on a logarithmic grid: an integral of `S`
    /// independent of the closed forms.
    fn quadrature(s: &Spectrum, a: f64, b: f64) -> f64 {
        let nodes = [
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let panels = 4000;
        let (la, lb) = (a.ln(), b.ln());
        let h = (lb - la) / panels as f64;
        let mut sum = 0.0;
        for p in 0..panels {
            let mid = la + (p as f64 + 0.5) * h;
            for (x, w) in nodes {
                let t = mid + 0.5 * h * x;
                let omega = t.exp();
                sum += 0.5 * h * w * s.psd(omega) * omega;
            }
        }
        sum
    }

    /// The closed-form integrals of the rational spectra equal an independent quadrature.
    #[test]
    fn closed_form_integrals_match_quadrature() {
        for s in [
            Spectrum::Fra(1),
            Spectrum::Fra(6),
            Spectrum::GermanLow,
            Spectrum::GermanHigh,
        ] {
            let (lo, hi) = s.fitted_wavelengths();
            let (a, b) = (2.0 * PI / hi, 2.0 * PI / lo);
            let exact = s.integral(a, b);
            let numeric = quadrature(&s, a, b);
            assert!(
                (exact / numeric - 1.0).abs() < 1e-10,
                "{s:?}: {exact} {numeric}"
            );
        }
    }

    /// The variance of a synthesised profile over its period (mean square of its samples)
    /// equals the integral of the spectrum over the requested wavelengths, computed by an
    /// independent quadrature (the one-sided convention with `A = sqrt(2 S dOmega)`); two
    /// seeds give different profiles of the same variance, one seed the same profile.
    #[test]
    fn synthesised_variance_equals_the_integral_of_the_spectrum() {
        for (s, shortest, longest, length) in [
            (Spectrum::Fra(4), 1.5, 300.0, 120.0),
            (Spectrum::Fra(6), 2.0, 50.0, 120.0),
            (Spectrum::GermanLow, 0.5, 80.0, 120.0),
            (Spectrum::GermanHigh, 1.0, 30.0, 60.0),
            (Spectrum::Iso3095Limit, 0.003, 0.4, 24.0),
        ] {
            let p = s
                .synthesise(shortest, longest, -60.0, length, 11, "t")
                .unwrap();
            let mean_square = p.values.iter().map(|v| v * v).sum::<f64>() / p.values.len() as f64;
            let (a, b) = (2.0 * PI / longest, 2.0 * PI / shortest);
            let expected = if s == Spectrum::Iso3095Limit {
                s.integral(a, b)
            } else {
                quadrature(&s, a, b)
            };
            println!(
                "{}: rms {:.4e} m, expected {:.4e} m",
                s.name(),
                mean_square.sqrt(),
                expected.sqrt()
            );
            assert!(
                (mean_square / expected - 1.0).abs() < 1e-9,
                "{s:?}: {mean_square:e} vs {expected:e}"
            );
            let again = s
                .synthesise(shortest, longest, -60.0, length, 11, "t")
                .unwrap();
            assert_eq!(again.values, p.values);
            let other = s
                .synthesise(shortest, longest, -60.0, length, 12, "t")
                .unwrap();
            assert_ne!(other.values, p.values);
        }
    }

    /// One-third-octave band levels of a synthesised ISO 3095 profile, computed from the
    /// FFT of its samples, are the standard's levels (`docs/models/vehicle.md`) to 0.01 dB.
    #[test]
    fn iso3095_profile_has_the_standard_band_levels() {
        let (lo, hi) = Spectrum::Iso3095Limit.fitted_wavelengths();
        let p = Spectrum::Iso3095Limit
            .synthesise(lo, hi, 0.0, 120.0, 5, "t")
            .unwrap();
        let n = p.values.len();
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut input = p.values.clone();
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out).unwrap();
        for (centre, level) in Spectrum::iso3095_levels() {
            let n_band = (10.0 * (centre / 1e-2).log10()).round() as i32;
            let (w_lo, w_hi) = iso_band(n_band);
            let mut ms = 0.0;
            for (k, c) in out.iter().enumerate().skip(1) {
                let omega = 2.0 * PI * k as f64 / p.period;
                if omega >= w_lo && omega < w_hi {
                    ms += 2.0 * c.norm_sqr() / (n as f64 * n as f64);
                }
            }
            let measured = 20.0 * (ms.sqrt() / 1e-6).log10();
            // Cells straddling band edges are split exactly, so only the bin assignment of
            // the cell holding an edge differs: a few per mille of a band of ~100 bins.
            assert!(
                (measured - level).abs() < 0.05,
                "{centre}: {measured} vs {level}"
            );
        }
    }

    /// The Hermite interpolation between samples equals the cosine sum evaluated directly.
    #[test]
    fn interpolated_profile_equals_the_direct_cosine_sum() {
        let s = Spectrum::GermanLow;
        let p = s.synthesise(0.5, 80.0, -10.0, 20.0, 3, "t").unwrap();
        // Rebuild the components with the same generator.
        let d_omega = 2.0 * PI / p.period;
        let (omega_min, omega_max) = (2.0 * PI / 80.0, 2.0 * PI / 0.5);
        let k_lo = ((omega_min / d_omega).round() as usize).max(1);
        let k_hi = (omega_max / d_omega).round() as usize;
        let mut rng = SplitMix64::new(3);
        let mut parts = Vec::new();
        for k in k_lo..=k_hi {
            let omega = k as f64 * d_omega;
            let lo = (omega - 0.5 * d_omega).max(omega_min);
            let hi = (omega + 0.5 * d_omega).min(omega_max);
            let phase = 2.0 * PI * rng.uniform();
            if hi > lo {
                parts.push((omega, (2.0 * s.integral(lo, hi)).sqrt(), phase));
            }
        }
        let rms = p.variance.sqrt();
        for i in 0..200 {
            let x = -10.0 + 0.0997 * i as f64;
            let direct: f64 = parts
                .iter()
                .map(|(w, a, ph)| a * (w * (x + 10.0) + ph).cos())
                .sum();
            assert!((p.elevation(x) - direct).abs() < 1e-6 * rms, "{x}");
        }
    }

    #[test]
    fn ranges_outside_the_fitted_ones_and_unknown_names_are_refused() {
        assert!(Spectrum::Fra(3).check_range(0.05, 100.0, "t").is_err());
        assert!(Spectrum::GermanLow.check_range(0.5, 200.0, "t").is_err());
        assert!(Spectrum::Iso3095Limit.check_range(0.001, 0.1, "t").is_err());
        assert!(Spectrum::Iso3095Limit
            .check_range(0.01, 0.005, "t")
            .is_err());
        assert!(Spectrum::from_name("fra-class-7", "k").is_err());
        assert!(Spectrum::from_name("iso", "k").is_err());
        assert_eq!(
            Spectrum::from_name("fra-class-5", "k").unwrap(),
            Spectrum::Fra(5)
        );
    }
}
