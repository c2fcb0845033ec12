//! Pad-law checks (`docs/models/pads.md`): the EVA pad anchored at Table 1 (set A) against its
//! reference numbers, the closed form of the standard linear solid, the Prony fit of a
//! fractional-Zener pad against the exact law, the temperature shift of a Prony pad against the pad
//! with scaled relaxation times, and the preload scaling at the reference preload.
//!
//! The shipped scenario files are the pads checked (compiled in), so a change to them that
//! breaks a reference number of `docs/models/pads.md` fails here.

use std::path::Path;

use num_complex::Complex64 as C64;

use super::CheckRow;
use crate::error::{Error, Result};
use crate::floquet;
use crate::pad::{prony, FitOptions, Pad, PadLaw, Preload, PronyFit, StaticCurve};
use crate::scenario::Scenario;
use crate::track::Track;

/// `scenarios/pads/paper_table1_eva_pad.toml` (set A), compiled in.
pub const EVA_SCENARIO: &str = include_str!("../../scenarios/pads/paper_table1_eva_pad.toml");
/// `scenarios/pads/paper_table1_eva_fractional_zener.toml`, compiled in.
pub const EVA_FRACTIONAL_SCENARIO: &str =
    include_str!("../../scenarios/pads/paper_table1_eva_fractional_zener.toml");
/// `scenarios/pads/eva_measured_table.toml`, compiled in.
pub const EVA_TABLE_SCENARIO: &str = include_str!("../../scenarios/pads/eva_measured_table.toml");
/// `scenarios/pads/paper_table1_studded_pad_preload.toml`, compiled in.
pub const STUDDED_SCENARIO: &str =
    include_str!("../../scenarios/pads/paper_table1_studded_pad_preload.toml");

/// Tolerances of the pad checks, with their reasons.
pub struct Tolerances;

impl Tolerances {
    /// The reference numbers of `docs/models/pads.md` are printed to 4 significant figures (storage
    /// stiffness): half a unit of the last digit, relative, rounded up.
    pub const REFERENCE_STIFFNESS_RELATIVE: f64 = 5e-4;
    /// Its loss factors are printed to 3 decimals, not always rounded to nearest
    /// (set A's 0.157502 at 10 Hz is printed 0.157): one unit of the last digit.
    pub const REFERENCE_LOSS_FACTOR: f64 = 1e-3;
    /// Its band edges are printed to 0.1 Hz: half a unit.
    pub const REFERENCE_EDGE_HZ: f64 = 0.05;
    /// Two evaluations of one formula in two algebraic forms: rounding only.
    pub const SAME_LAW_RELATIVE: f64 = 1e-12;
    /// `docs/models/pads.md`: a fractional law fits within 2.4 % in `k'` over 3 Hz-5 kHz with 4-5
    /// terms.
    pub const FIT_MAGNITUDE: f64 = 0.024;
    /// A phase error well below the 5-degree tolerance of the time-domain receptance checks.
    pub const FIT_PHASE_DEG: f64 = 1.0;
    /// The reported fit error against the error on a grid ten times finer than the one it
    /// was evaluated on (relative): the reported error must not hide a worse one in between.
    pub const FIT_ERROR_REPORTING: f64 = 0.02;
    /// Its secant and tangent ratios are printed to 3 significant figures.
    pub const REFERENCE_RATIO_RELATIVE: f64 = 5e-3;
}

/// Band of the Prony fit check [Hz] (`docs/models/pads.md`: 3 Hz-5 kHz).
pub const FIT_BAND_HZ: (f64, f64) = (3.0, 5000.0);

/// Frequencies [Hz] and temperatures [°C] of the temperature checks.
const SHIFT_FREQUENCIES_HZ: [f64; 6] = [1.0, 10.0, 100.0, 517.0, 1000.0, 2500.0];

fn scenario(text: &str, name: &str) -> Result<Scenario> {
    Scenario::from_str(text, Path::new(name))
}

/// The track of the shipped EVA scenario (set A) at `celsius` [°C].
pub fn eva_track(celsius: f64) -> Result<Track> {
    let mut track = scenario(EVA_SCENARIO, "scenarios/pads/paper_table1_eva_pad.toml")?.track;
    track.pad = track.pad.with_temperature(celsius)?;
    Ok(track)
}

/// The shipped fractional-Zener EVA pad.
pub fn eva_fractional_pad() -> Result<Pad> {
    Ok(scenario(
        EVA_FRACTIONAL_SCENARIO,
        "scenarios/pads/paper_table1_eva_fractional_zener.toml",
    )?
    .track
    .pad)
}

/// The Prony fit of the shipped fractional-Zener pad over [`FIT_BAND_HZ`].
pub fn fractional_fit() -> Result<(Pad, PronyFit)> {
    let pad = eva_fractional_pad()?;
    let fit = pad.prony_form(FIT_BAND_HZ, FitOptions::default())?;
    Ok((pad, fit))
}

fn row(
    name: String,
    expected: String,
    computed: String,
    deviation: String,
    tolerance: String,
    passed: bool,
    note: &str,
) -> CheckRow {
    CheckRow {
        name,
        expected,
        computed,
        deviation,
        tolerance,
        passed,
        note: note.into(),
    }
}

/// Every pad check.
pub fn pad_checks() -> Result<Vec<CheckRow>> {
    let mut rows = set_a_checks()?;
    rows.extend(standard_linear_solid_checks());
    rows.extend(fit_checks()?);
    rows.extend(temperature_checks()?);
    rows.extend(preload_checks()?);
    Ok(rows)
}

/// Set A: storage stiffness and loss factor at four frequencies, band edges at the reference
/// temperature and the third edge at four temperatures (`docs/models/pads.md`).
pub fn set_a_checks() -> Result<Vec<CheckRow>> {
    let mut rows = Vec::new();
    let track = eva_track(20.0)?;
    for (f, storage, eta) in [
        (10.0, 2.066e8, 0.157),
        (100.0, 2.600e8, 0.152),
        (1000.0, 3.257e8, 0.155),
        (3000.0, 3.598e8, 0.158),
    ] {
        let k = track.pad.stiffness(2.0 * std::f64::consts::PI * f);
        let rel = k.re / storage - 1.0;
        rows.push(row(
            format!("EVA set A storage stiffness at {f} Hz"),
            format!("{storage:.4e} N/m"),
            format!("{:.4e} N/m", k.re),
            format!("{:+.2e}", rel),
            format!("{:.0e} relative", Tolerances::REFERENCE_STIFFNESS_RELATIVE),
            rel.abs() <= Tolerances::REFERENCE_STIFFNESS_RELATIVE,
            "docs/models/pads.md, set A (scenarios/pads/paper_table1_eva_pad.toml)",
        ));
        let loss = k.im / k.re;
        rows.push(row(
            format!("EVA set A loss factor at {f} Hz"),
            format!("{eta:.3}"),
            format!("{loss:.4}"),
            format!("{:+.1e}", loss - eta),
            format!("{:.0e}", Tolerances::REFERENCE_LOSS_FACTOR),
            (loss - eta).abs() <= Tolerances::REFERENCE_LOSS_FACTOR,
            "docs/models/pads.md, set A",
        ));
    }
    let edges = band_edges(&track)?;
    let expected = [156.3, 268.8, 517.4, 1422.4, 1583.6];
    for (i, e) in expected.iter().enumerate() {
        let found = edges.get(i).copied().unwrap_or(f64::NAN);
        rows.push(row(
            format!("EVA set A band edge {} at 20 °C", i + 1),
            format!("{e:.1} Hz"),
            format!("{found:.2} Hz"),
            format!("{:+.3} Hz", found - e),
            format!("{} Hz", Tolerances::REFERENCE_EDGE_HZ),
            (found - e).abs() <= Tolerances::REFERENCE_EDGE_HZ,
            "docs/models/pads.md: elastic Table 1 track (Euler-Bernoulli), pad storage stiffness Re k*(w) \
             at each frequency",
        ));
    }
    for (t, e) in [(40.0, 439.7), (30.0, 475.2), (20.0, 517.4), (10.0, 583.4)] {
        let found = band_edges(&eva_track(t)?)?
            .get(2)
            .copied()
            .unwrap_or(f64::NAN);
        rows.push(row(
            format!("EVA set A third band edge at {t} °C"),
            format!("{e:.1} Hz"),
            format!("{found:.2} Hz"),
            format!("{:+.3} Hz", found - e),
            format!("{} Hz", Tolerances::REFERENCE_EDGE_HZ),
            (found - e).abs() <= Tolerances::REFERENCE_EDGE_HZ,
            "docs/models/pads.md: WLF (8.86, 101.6 K at 20 °C), tau_i -> a_T tau_i; Table 2 without the \
             EVA pad: 481.4 Hz",
        ));
    }
    Ok(rows)
}

/// Band edges [Hz] of the undamped track up to 2 kHz.
pub fn band_edges(track: &Track) -> Result<Vec<f64>> {
    Ok(floquet::bands(&track.periodic_rail(), 2000.0)?
        .band_edges
        .iter()
        .map(|e| e.frequency_hz)
        .collect())
}

/// One-branch Maxwell pad against the closed-form standard linear solid.
pub fn standard_linear_solid_checks() -> Vec<CheckRow> {
    let (k_inf, k1, tau) = (1.660e8, 1.042e8, 283.0e-6);
    let pad = Pad::maxwell(k_inf, 0.0, &[(k1, tau)]);
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut worst: f64 = 0.0;
    for f in prony::log_grid(0.01, 1e6, 50.0) {
        let x = C64::new(0.0, two_pi * f * tau);
        let zener = (k_inf + (k_inf + k1) * x) / (1.0 + x);
        worst = worst.max((pad.stiffness(two_pi * f) - zener).norm() / zener.norm());
    }
    let w_peak = (k_inf / (k_inf + k1)).sqrt() / tau;
    let eta_max = k1 / (2.0 * (k_inf * (k_inf + k1)).sqrt());
    let k = pad.stiffness(w_peak);
    let eta = k.im / k.re;
    // The loss peak by golden-section search on the law (independent of the closed form).
    let loss = |w: f64| {
        let k = pad.stiffness(w);
        k.im / k.re
    };
    let (mut a, mut b) = ((w_peak / 10.0).ln(), (w_peak * 10.0).ln());
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if loss(c.exp()) > loss(d.exp()) {
            b = d;
        } else {
            a = c;
        }
    }
    let found_peak_hz = (0.5 * (a + b)).exp() / two_pi;
    let peak_hz = w_peak / two_pi;
    vec![
        row(
            "one-branch Maxwell = standard linear solid".into(),
            "(k_inf + (k_inf + k_1) i w tau) / (1 + i w tau)".into(),
            "k_inf + k_1 i w tau / (1 + i w tau)".into(),
            format!("{worst:.1e} relative, worst over 0.01 Hz-1 MHz"),
            format!("{:.0e}", Tolerances::SAME_LAW_RELATIVE),
            worst <= Tolerances::SAME_LAW_RELATIVE,
            "closed form (docs/models/pads.md); k_inf, k_1, tau of set A's third branch",
        ),
        row(
            "standard linear solid: peak loss factor".into(),
            format!("{eta_max:.6} (k_1 / (2 sqrt(k_inf (k_inf + k_1))))"),
            format!("{eta:.6}"),
            format!("{:+.1e}", eta - eta_max),
            format!("{:.0e} relative", Tolerances::SAME_LAW_RELATIVE),
            ((eta - eta_max) / eta_max).abs() <= Tolerances::SAME_LAW_RELATIVE,
            "closed form (docs/models/pads.md)",
        ),
        row(
            "standard linear solid: frequency of the loss peak".into(),
            format!("{peak_hz:.4} Hz (sqrt(k_inf / (k_inf + k_1)) / tau)"),
            format!("{found_peak_hz:.4} Hz (golden-section search)"),
            format!("{:+.1e}", found_peak_hz / peak_hz - 1.0),
            "1e-6 relative (search precision)".into(),
            (found_peak_hz / peak_hz - 1.0).abs() <= 1e-6,
            "closed form (docs/models/pads.md)",
        ),
    ]
}

/// The Prony fit of the fractional-Zener EVA pad against the exact law.
pub fn fit_checks() -> Result<Vec<CheckRow>> {
    let (pad, fit) = fractional_fit()?;
    let fine = prony::fit_error(&fit.series, &|w| pad.stiffness(w), FIT_BAND_HZ, 800);
    let note = format!(
        "scenarios/pads/paper_table1_eva_fractional_zener.toml; non-negative least squares, {} \
         of {} relaxation times kept (1 per decade over {}-{} Hz and half a decade beyond); \
         docs/models/pads.md: a fractional law fits within 2.4 % with 4-5 terms",
        fit.series.branches.len(),
        prony::log_grid(
            FIT_BAND_HZ.0 / 10f64.sqrt(),
            FIT_BAND_HZ.1 * 10f64.sqrt(),
            FitOptions::default().terms_per_decade
        )
        .len(),
        FIT_BAND_HZ.0,
        FIT_BAND_HZ.1
    );
    Ok(vec![
        row(
            "Prony fit of the fractional-Zener pad: |k*| error".into(),
            format!("<= {} %", 100.0 * Tolerances::FIT_MAGNITUDE),
            format!("{:.3} %", 100.0 * fit.error.magnitude),
            format!("{:.3} %", 100.0 * fit.error.magnitude),
            format!("{} %", 100.0 * Tolerances::FIT_MAGNITUDE),
            fit.error.magnitude <= Tolerances::FIT_MAGNITUDE,
            &note,
        ),
        row(
            "Prony fit of the fractional-Zener pad: phase error".into(),
            format!("<= {} deg", Tolerances::FIT_PHASE_DEG),
            format!("{:.3} deg", fit.error.phase_deg),
            format!("{:.3} deg", fit.error.phase_deg),
            format!("{} deg", Tolerances::FIT_PHASE_DEG),
            fit.error.phase_deg <= Tolerances::FIT_PHASE_DEG,
            &note,
        ),
        row(
            "Prony fit error as reported vs on a 10x finer grid".into(),
            format!(
                "{:.4} %, {:.4} deg (reported)",
                100.0 * fit.error.magnitude,
                fit.error.phase_deg
            ),
            format!(
                "{:.4} %, {:.4} deg (800 per decade)",
                100.0 * fine.magnitude,
                fine.phase_deg
            ),
            format!(
                "{:+.1e}, {:+.1e} relative",
                fine.magnitude / fit.error.magnitude - 1.0,
                fine.phase_deg / fit.error.phase_deg - 1.0
            ),
            format!("{:.0e} relative", Tolerances::FIT_ERROR_REPORTING),
            fine.magnitude <= fit.error.magnitude * (1.0 + Tolerances::FIT_ERROR_REPORTING)
                && fine.phase_deg <= fit.error.phase_deg * (1.0 + Tolerances::FIT_ERROR_REPORTING),
            "the fit error printed and stored by a run is the error over the band",
        ),
    ])
}

/// A temperature shift of a Prony pad equals the pad with scaled relaxation times.
pub fn temperature_checks() -> Result<Vec<CheckRow>> {
    let mut worst: f64 = 0.0;
    let mut edge_worst: f64 = 0.0;
    for t in [-20.0, 0.0, 20.0, 40.0] {
        let shifted = eva_track(t)?;
        let a = shifted.pad.shift_factor();
        let PadLaw::Maxwell(p) = &shifted.pad.law else {
            unreachable!("set A is a Maxwell pad")
        };
        let mut scaled = shifted.clone();
        scaled.pad = Pad::new(PadLaw::Maxwell(p.with_time_scale(a)));
        for f in SHIFT_FREQUENCIES_HZ {
            let w = 2.0 * std::f64::consts::PI * f;
            let (x, y) = (shifted.pad.stiffness(w), scaled.pad.stiffness(w));
            worst = worst.max((x - y).norm() / y.norm());
        }
        for (x, y) in band_edges(&shifted)?.iter().zip(band_edges(&scaled)?) {
            edge_worst = edge_worst.max((x - y).abs());
        }
    }
    Ok(vec![
        row(
            "temperature shift of a Prony pad = relaxation times a_T tau_i".into(),
            "k*(a_T w) of set A".into(),
            "set A with tau_i -> a_T tau_i".into(),
            format!("{worst:.1e} relative"),
            format!("{:.0e}", Tolerances::SAME_LAW_RELATIVE),
            worst <= Tolerances::SAME_LAW_RELATIVE,
            "-20, 0, 20, 40 °C; 1 Hz-2.5 kHz (time-temperature superposition, docs/models/pads.md)",
        ),
        row(
            "temperature shift of a Prony pad: band edges".into(),
            "edges with tau_i -> a_T tau_i".into(),
            "edges at the shifted temperature".into(),
            format!("{edge_worst:.1e} Hz"),
            "1e-6 Hz (band-edge bisection: 1e-7 Hz)".into(),
            edge_worst <= 1e-6,
            "-20, 0, 20, 40 °C",
        ),
    ])
}

/// Preload: the scaling at the reference preload is the identity (every law), and the
/// exponential static curve of `docs/models/pads.md`.
pub fn preload_checks() -> Result<Vec<CheckRow>> {
    let studded = scenario(
        STUDDED_SCENARIO,
        "scenarios/pads/paper_table1_studded_pad_preload.toml",
    )?
    .track
    .pad;
    let curve: StaticCurve = studded.preload.clone().map(|p| p.curve).ok_or_else(|| {
        Error::Numerical("the studded-pad scenario has lost its [pad.preload] table".into())
    })?;
    let laws = [
        studded.clone(),
        Pad::eva_set_a(),
        eva_fractional_pad()?,
        scenario(EVA_TABLE_SCENARIO, "scenarios/pads/eva_measured_table.toml")?
            .track
            .pad,
    ];
    let mut worst: f64 = 0.0;
    for pad in &laws {
        let plain = Pad {
            preload: None,
            ..pad.clone()
        };
        let mut loaded = plain.clone();
        loaded.preload = Some(Preload {
            curve: curve.clone(),
            reference: 2.0e4,
            value: Some(2.0e4),
        });
        for f in [0.0, 10.0, 100.0, 1000.0, 2500.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            worst = worst.max((loaded.stiffness(w) - plain.stiffness(w)).norm());
        }
    }
    let u = |f: f64| curve.deflection(f, "force");
    let secant = (68e3 - 18e3) / (u(68e3)? - u(18e3)?);
    let k20 = curve.tangent_stiffness(20e3, "force")?;
    let mut rows = vec![
        row(
            "preload scaling at the reference preload".into(),
            "k*(w) unchanged".into(),
            "k*(w) with [pad.preload] value = reference".into(),
            format!("{worst:e} N/m"),
            "0 (exact: the ratio k_t(F_ref) / k_t(F_ref) is 1)".into(),
            worst == 0.0,
            "kelvin-voigt, maxwell, fractional-zener and table pads; 0-2.5 kHz",
        ),
        row(
            "exponential static curve: secant 18-68 kN".into(),
            "1.30e8 N/m (130 kN/mm)".into(),
            format!("{secant:.4e} N/m"),
            format!("{:+.2e} relative", secant / 1.30e8 - 1.0),
            format!("{:.0e} relative", Tolerances::REFERENCE_RATIO_RELATIVE),
            (secant / 1.30e8 - 1.0).abs() <= Tolerances::REFERENCE_RATIO_RELATIVE,
            "docs/models/pads.md: k0 = 2.667e7 N/m, F* = 10 kN (scenarios/pads/paper_table1_studded_pad_preload.toml)",
        ),
    ];
    for (force, ratio) in [(40e3, 1.67), (60e3, 2.33), (80e3, 3.0)] {
        let r = curve.tangent_stiffness(force, "force")? / k20;
        rows.push(row(
            format!(
                "exponential static curve: tangent ratio {} kN / 20 kN",
                force / 1e3
            ),
            format!("{ratio}"),
            format!("{r:.4}"),
            format!("{:+.2e} relative", r / ratio - 1.0),
            format!("{:.0e} relative", Tolerances::REFERENCE_RATIO_RELATIVE),
            (r / ratio - 1.0).abs() <= Tolerances::REFERENCE_RATIO_RELATIVE,
            "docs/models/pads.md",
        ));
    }
    Ok(rows)
}
