//! Receptance from time records: `H(f) = FFT(w) / FFT(F)` (realfft), done as a careful
//! experimentalist would:
//!
//! - the record must be long enough for the response to die out: the largest displacement in
//!   the last 5 % of the record, relative to the largest overall, is reported
//!   ([`FftReceptance::tail_ratio`]) and a record whose tail exceeds
//!   [`FftOptions::max_tail_ratio`] is refused (its spectrum would leak);
//! - no division where the force spectrum is small: the usable band runs from 0 Hz up to the
//!   first frequency where `|F(f)|` drops below [`FftOptions::force_threshold`] times its
//!   largest value, and only that band is returned;
//! - zero padding (to a power of two, times [`FftOptions::padding`]) only interpolates the
//!   spectrum; the frequency resolution of the record itself is `1 / T` and both are reported.
//!
//! Sign: realfft's forward transform is `X_k = sum x_n exp(-2 pi i k n / N)`, which matches
//! the time dependence `exp(+i w t)` of the Floquet solver, so the two receptances compare
//! directly.

use num_complex::Complex64 as C64;
use realfft::RealFftPlanner;

use crate::error::{Error, Result};

/// Options of [`fft_receptance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FftOptions {
    /// Usable band: where `|F(f)| >= force_threshold * max |F|` [-] (default 1e-2, 40 dB).
    pub force_threshold: f64,
    /// Zero padding factor on top of the next power of two (1, 2, 4, ...; default 1).
    pub padding: usize,
    /// Largest allowed tail ratio (default 1e-3).
    pub max_tail_ratio: f64,
}

impl Default for FftOptions {
    fn default() -> Self {
        FftOptions {
            force_threshold: 1e-2,
            padding: 1,
            max_tail_ratio: 1e-3,
        }
    }
}

/// A receptance estimated from time records.
#[derive(Debug, Clone, PartialEq)]
pub struct FftReceptance {
    /// Frequencies of the usable band [Hz], ascending from 0.
    pub frequency_hz: Vec<f64>,
    /// Receptance of each response record at those frequencies [m/N]; one vector per record.
    pub receptance: Vec<Vec<C64>>,
    /// Usable band `[0, f_max]` [Hz].
    pub usable_band_hz: [f64; 2],
    /// Spacing of the returned frequencies (after zero padding) [Hz].
    pub frequency_step_hz: f64,
    /// Frequency resolution of the record itself, `1 / (N dt)` [Hz].
    pub record_resolution_hz: f64,
    /// Largest |response| in the last 5 % of the record over the largest overall [-].
    pub tail_ratio: f64,
}

/// Receptances `FFT(response) / FFT(force)` of uniformly sampled records (time step
/// `time_step` [s]); each response record must have the force record's length.
pub fn fft_receptance(
    time_step: f64,
    force: &[f64],
    responses: &[&[f64]],
    options: &FftOptions,
) -> Result<FftReceptance> {
    if !(time_step.is_finite() && time_step > 0.0) {
        return Err(Error::invalid("time step", time_step, "must be > 0 [s]"));
    }
    let n = force.len();
    if n < 16 {
        return Err(Error::invalid(
            "record length",
            n,
            "need at least 16 samples",
        ));
    }
    if let Some(bad) = responses.iter().find(|r| r.len() != n) {
        return Err(Error::invalid(
            "record length",
            bad.len(),
            &format!("every response record must have the force record's {n} samples"),
        ));
    }
    if !(options.padding >= 1 && options.padding.is_power_of_two()) {
        return Err(Error::invalid(
            "padding",
            options.padding,
            "must be 1, 2, 4, ...",
        ));
    }
    let tail_start = n - (n / 20).max(1);
    let mut tail_ratio = 0.0f64;
    for r in responses {
        let peak = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tail = r[tail_start..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if peak > 0.0 {
            tail_ratio = tail_ratio.max(tail / peak);
        }
    }
    if tail_ratio > options.max_tail_ratio {
        return Err(Error::invalid(
            "record length",
            format!("{:.3} s", n as f64 * time_step),
            &format!(
                "the response has not died out: its last 5 % still reaches {tail_ratio:.2e} of its peak (at most {:.0e} allowed); run longer",
                options.max_tail_ratio
            ),
        ));
    }
    let padded = n.next_power_of_two() * options.padding;
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(padded);
    let mut input = fft.make_input_vec();
    let mut spectrum = fft.make_output_vec();
    let mut transform = |record: &[f64]| -> Result<Vec<C64>> {
        input.iter_mut().for_each(|v| *v = 0.0);
        input[..n].copy_from_slice(record);
        fft.process(&mut input, &mut spectrum)
            .map_err(|e| Error::Numerical(format!("FFT: {e}")))?;
        Ok(spectrum.clone())
    };
    let force_spectrum = transform(force)?;
    let peak = force_spectrum.iter().fold(0.0f64, |m, c| m.max(c.norm()));
    if peak == 0.0 {
        return Err(Error::invalid(
            "force record",
            "all zero",
            "need a load in the record",
        ));
    }
    let usable = force_spectrum
        .iter()
        .position(|c| c.norm() < options.force_threshold * peak)
        .unwrap_or(force_spectrum.len());
    let step = 1.0 / (padded as f64 * time_step);
    let frequency_hz: Vec<f64> = (0..usable).map(|k| k as f64 * step).collect();
    let receptance = responses
        .iter()
        .map(|r| {
            let s = transform(r)?;
            Ok((0..usable).map(|k| s[k] / force_spectrum[k]).collect())
        })
        .collect::<Result<Vec<Vec<C64>>>>()?;
    Ok(FftReceptance {
        usable_band_hz: [0.0, frequency_hz.last().copied().unwrap_or(0.0)],
        frequency_hz,
        receptance,
        frequency_step_hz: step,
        record_resolution_hz: 1.0 / (n as f64 * time_step),
        tail_ratio,
    })
}

/// Frequency `(2 / dt) tan(w dt / 2) / 2 pi` [Hz] at which the semi-discrete model responds in a
/// Newmark average-acceleration (trapezoidal) run with time step `dt` [s] at `frequency_hz`
/// (`docs/models/physics.md`, "Time domain: facts worth knowing").
pub fn trapezoidal_warped_frequency(frequency_hz: f64, time_step: f64) -> f64 {
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    (2.0 / time_step) * (omega * time_step / 2.0).tan() / (2.0 * std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator m x'' + c x' + k x = F driven by a half-sine pulse and integrated
    /// with the trapezoidal rule: the FFT receptance equals 1/(k - m w_d^2 + i w_d c) at the
    /// warped frequency w_d (closed form), to 1e-9 relative.
    #[test]
    fn oscillator_fft_receptance_equals_closed_form_at_warped_frequency() {
        let (m, c, k) = (2.0, 40.0, 8.0e5);
        let dt = 1e-4;
        let n = 40_000; // 4 s: the free decay (1/(zeta w_n) = 0.1 s) leaves e^-40 at the end
        let tau = 2e-3;
        let force: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                if t <= tau {
                    (std::f64::consts::PI * t / tau).sin()
                } else {
                    0.0
                }
            })
            .collect();
        // Newmark beta = 1/4, gamma = 1/2.
        let (mut x, mut v, mut a) = (0.0, 0.0, force[0] / m);
        let keff = k + 2.0 * c / dt + 4.0 * m / (dt * dt);
        let mut w = vec![0.0; n];
        for i in 1..n {
            let rhs =
                force[i] + m * (4.0 * x / (dt * dt) + 4.0 * v / dt + a) + c * (2.0 * x / dt + v);
            let xn = rhs / keff;
            let vn = 2.0 * (xn - x) / dt - v;
            let an = 4.0 * (xn - x) / (dt * dt) - 4.0 * v / dt - a;
            x = xn;
            v = vn;
            a = an;
            w[i] = x;
        }
        let r = fft_receptance(dt, &force, &[&w], &FftOptions::default()).unwrap();
        assert!(r.usable_band_hz[1] > 500.0);
        let mut worst = 0.0f64;
        for (f, h) in r.frequency_hz.iter().zip(&r.receptance[0]) {
            let wd = 2.0 * std::f64::consts::PI * trapezoidal_warped_frequency(*f, dt);
            let exact = 1.0 / C64::new(k - m * wd * wd, wd * c);
            worst = worst.max((h - exact).norm() / exact.norm());
        }
        assert!(worst < 1e-9, "{worst:e}");
    }

    /// A record that has not died out is refused with a message saying so.
    #[test]
    fn truncated_record_is_refused() {
        let force: Vec<f64> = (0..1000).map(|i| if i < 5 { 1.0 } else { 0.0 }).collect();
        let w: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.05).sin()).collect();
        let e = fft_receptance(1e-4, &force, &[&w], &FftOptions::default()).unwrap_err();
        assert!(e.to_string().contains("not died out"), "{e}");
    }
}
