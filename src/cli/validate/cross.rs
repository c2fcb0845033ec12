//! Time domain against Floquet: impulse FFT receptance, static deflection, harmonic steady
//! state, slow moving load; and the convergence study (full set only).

use super::{Context, Failure, Section};
use trackdyn::output::{floquet_report as report, plot, validation_report};
use trackdyn::validation::cross;

pub fn section(context: &Context) -> Result<Section, Failure> {
    let settings = cross::RunSettings::default();
    let set = if context.quick {
        cross::CheckSet::Quick
    } else {
        cross::CheckSet::Full
    };
    let outcome = cross::cross_checks(set, &settings)?;
    let mut section = Section {
        intro: format!(
            "Cross-checks: the time-domain finite-element simulator ({} sleepers, {} elements per \
             span, Newmark average acceleration with time step {:.0e} s, absorbing end zones) \
             against the Floquet solver of the infinite track, Table 1 damping, Euler-Bernoulli \
             and Timoshenko rail; tolerances and their reasons in `src/validation/cross.rs` \
             (`Tolerances`).",
            settings.sleepers, settings.elements_per_span, settings.time_step
        ),
        rows: outcome.rows.clone(),
        ..Default::default()
    };
    if !context.quick {
        let convergence = cross::convergence_study(&settings)?;
        section.markdown.push((
            "Convergence".to_string(),
            validation_report::convergence_markdown(&convergence),
        ));
    }
    for (i, c) in outcome.comparisons.iter().enumerate() {
        context.figure(
            &mut section,
            &comparison_figure(c),
            &format!("cross_impulse_{i:02}"),
            &format!("Impulse FFT vs Floquet receptance: {}", c.label),
        )?;
    }
    Ok(section)
}

/// Overlay of the FFT and Floquet receptances (magnitude, phase) of one comparison, with the
/// time-domain values as markers (every 30th frequency, about 20 px apart) under the Floquet
/// line so that both are visible, and the deviation in dB.
pub(super) fn comparison_figure(c: &cross::ReceptanceComparison) -> plot::Figure {
    let f = &c.frequency_hz;
    let mag = |v: &[trackdyn::C64]| {
        v.iter()
            .map(|h| 20.0 * h.norm().log10())
            .collect::<Vec<_>>()
    };
    let thin = |v: Vec<f64>| v.into_iter().step_by(30).collect::<Vec<_>>();
    let deviation: Vec<f64> = c
        .time_domain
        .iter()
        .zip(&c.floquet)
        .map(|(g, w)| 20.0 * (g.norm() / w.norm()).log10())
        .collect();
    let panel = |title: &str, y_label: &str, series: Vec<plot::Series>| plot::Panel {
        title: format!("{}: {title}", c.label),
        x_label: "frequency [Hz]".into(),
        y_label: y_label.into(),
        series,
        y_range: None,
    };
    let mut fig = plot::Figure::new(vec![
        panel(
            "magnitude",
            "20 log10 |H| [dB re 1 m/N]",
            vec![
                plot::Series::markers(
                    "time domain (FFT of impulse run)",
                    thin(f.clone()),
                    thin(mag(&c.time_domain)),
                )
                .with_colour(1),
                plot::Series::line("Floquet (infinite track)", f.clone(), mag(&c.floquet))
                    .with_colour(0),
            ],
        ),
        panel(
            "phase",
            "phase (unwrapped) [deg]",
            vec![
                plot::Series::markers(
                    "time domain (FFT of impulse run)",
                    thin(f.clone()),
                    thin(report::unwrapped_phase_deg(&c.time_domain)),
                )
                .with_colour(1),
                plot::Series::line(
                    "Floquet (infinite track)",
                    f.clone(),
                    report::unwrapped_phase_deg(&c.floquet),
                )
                .with_colour(0),
            ],
        ),
        panel(
            "magnitude deviation (tolerance +-0.5 dB)",
            "time domain - Floquet [dB]",
            vec![plot::Series::line("", f.clone(), deviation)],
        ),
    ]);
    fig.panel_height = 360;
    fig
}
