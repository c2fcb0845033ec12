//! Pad laws (`docs/models/pads.md`): set A against its reference numbers, the standard linear
//! solid, the Prony fit of a fractional-Zener pad, temperature shift and preload scaling; plots of
//! the EVA temperature study and of the Prony fit.

use super::{Context, Failure, Section};
use trackdyn::floquet::{self, PadVariable};
use trackdyn::output::{floquet_report as report, plot};
use trackdyn::validation::{pads, pads_time};

pub fn section(context: &Context) -> Result<Section, Failure> {
    let mut section = Section {
        intro: "Pad checks: the EVA pad anchored at Table 1 (set A of `docs/models/pads.md`, \
                `scenarios/pads/paper_table1_eva_pad.toml`) against its reference numbers, a \
                one-branch Maxwell pad against the closed-form standard linear solid, the Prony \
                fit of the fractional-Zener EVA pad against the exact law, the temperature shift \
                of a Prony pad against the pad with scaled relaxation times, and the preload \
                scaling; and in the time domain, the FFT receptance of a hammer blow on the \
                meshed track with the Maxwell (set A) and the fitted fractional-Zener EVA pad \
                against the Floquet receptance of the same law. Tolerances and their reasons in \
                `src/validation/pads.rs` and `src/validation/cross.rs` (`Tolerances`)."
            .into(),
        rows: pads::pad_checks()?,
        ..Default::default()
    };
    let (rows, comparisons) = pads_time::time_domain_checks()?;
    section.rows.extend(rows);
    for (i, c) in comparisons.iter().enumerate() {
        context.figure(
            &mut section,
            &super::cross::comparison_figure(c),
            &format!("pads_time_domain_impulse_{i:02}"),
            &format!(
                "Pad in the time domain, impulse FFT vs Floquet receptance: {}",
                c.label
            ),
        )?;
    }
    if context.plot_dir.is_some() {
        let track = pads::eva_track(20.0)?;
        let grid = floquet::frequency_grid(1.0, 2000.0, 2.0)?;
        let study = floquet::pad_study_of(
            &track,
            PadVariable::Temperature,
            &[-20.0, 0.0, 20.0, 40.0],
            &grid,
            0.0,
            floquet::RailLoad::Both,
        )?;
        context.figure(
            &mut section,
            &report::pad_study_figure_of(&study, "EVA pad (set A)"),
            "pads_eva_temperature_study",
            "EVA pad (set A) on the Table 1 track at -20, 0, 20, 40 °C: track dynamic stiffness \
             above a sleeper, pad storage stiffness and loss factor",
        )?;
        context.figure(
            &mut section,
            &report::pad_study_edges_figure(&study, "EVA pad (set A)"),
            "pads_eva_temperature_band_edges",
            "EVA pad (set A): band edges against temperature (the third: 439.7 / 517.4 / 621 Hz \
             at +40 / +20 / 0 °C, saturated below)",
        )?;
        let (pad, fit) = pads::fractional_fit()?;
        context.figure(
            &mut section,
            &fit_figure(&pad, &fit),
            "pads_fractional_zener_prony_fit",
            "Fractional-Zener EVA pad and its Prony fit over 3 Hz-5 kHz: storage stiffness and \
             loss factor",
        )?;
    }
    Ok(section)
}

/// Storage stiffness and loss factor of a law and its Prony fit against log10 frequency.
fn fit_figure(pad: &trackdyn::pad::Pad, fit: &trackdyn::pad::PronyFit) -> plot::Figure {
    let f = trackdyn::pad::prony::log_grid(fit.band_hz.0 / 3.0, fit.band_hz.1 * 3.0, 40.0);
    let x: Vec<f64> = f.iter().map(|v| v.log10()).collect();
    let two_pi = 2.0 * std::f64::consts::PI;
    let exact: Vec<trackdyn::C64> = f.iter().map(|v| pad.stiffness(two_pi * v)).collect();
    let fitted: Vec<trackdyn::C64> = f.iter().map(|v| fit.series.stiffness(two_pi * v)).collect();
    let storage = |v: &[trackdyn::C64]| v.iter().map(|c| c.re).collect::<Vec<_>>();
    let loss = |v: &[trackdyn::C64]| v.iter().map(|c| c.im / c.re).collect::<Vec<_>>();
    let label = format!(
        "Prony fit, {} branches (|k| error {:.2} %, phase {:.2} deg)",
        fit.series.branches.len(),
        100.0 * fit.error.magnitude,
        fit.error.phase_deg
    );
    plot::Figure::new(vec![
        plot::Panel {
            title: "Fractional-Zener EVA pad: storage stiffness".into(),
            x_label: "log10 frequency [Hz]".into(),
            y_label: "storage stiffness Re k* [N/m]".into(),
            series: vec![
                plot::Series::line("exact law", x.clone(), storage(&exact)),
                plot::Series::line(label.clone(), x.clone(), storage(&fitted)),
            ],
            y_range: None,
        },
        plot::Panel {
            title: "Fractional-Zener EVA pad: loss factor".into(),
            x_label: "log10 frequency [Hz]".into(),
            y_label: "loss factor [-]".into(),
            series: vec![
                plot::Series::line("exact law", x.clone(), loss(&exact)),
                plot::Series::line(label, x, loss(&fitted)),
            ],
            y_range: None,
        },
    ])
}
