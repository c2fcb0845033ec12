//! The two-rail finite-element model: its direct frequency-domain solve against the
//! decomposition into wave families, and the FFT receptance of a hammer blow on one rail (both
//! rails) against the Floquet two-rail receptance, with an overlay plot of both rails.

use super::{Context, Failure, Section};
use trackdyn::floquet;
use trackdyn::output::{floquet_report as report, plot};
use trackdyn::validation::cross::{self, ReceptanceComparison, RunSettings};
use trackdyn::validation::two_rails_fe as checks;

pub fn section(context: &Context) -> Result<Section, Failure> {
    let settings = RunSettings::default();
    let mut section = Section {
        intro: format!(
            "Two-rail checks (finite elements): the assembled two-rail Table 1 track solved \
             directly in the frequency domain (faer LU, both rails and the sleepers' bounce and \
             roll, no decomposition) against its symmetric and antisymmetric one-rail models \
             combined as in `docs/models/two_rails.md` ({} sleepers, {} elements per span; the same \
             discretisation, so round-off only); and a hammer blow on the left rail in the time \
             domain ({} sleepers, {} elements per span, time step {:.0e} s, as the one-rail \
             cross-checks; Euler-Bernoulli rails at {:.0e} s, whose sharp pinned-pinned \
             resonance makes the other rail sensitive to the time step's frequency warp), the FFT \
             receptance of the loaded and of the other rail against the Floquet two-rail \
             receptance with the one-rail tolerances; in the full set also with the Maxwell EVA \
             pad (set A) under both rails, its branch forces carried per pad. Source: \
             `src/validation/two_rails_fe.rs`.",
            checks::DIRECT_SLEEPERS,
            checks::DIRECT_ELEMENTS_PER_SPAN,
            settings.sleepers,
            settings.elements_per_span,
            settings.time_step,
            checks::EULER_BERNOULLI_HAMMER_STEP
        ),
        ..Default::default()
    };
    let frequencies: Vec<f64> = if context.quick {
        checks::DIRECT_QUICK_HZ.to_vec()
    } else {
        floquet::frequency_grid(5.0, 2500.0, 5.0)?
    };
    for timoshenko in [false, true] {
        let c = checks::direct_solve_comparison(timoshenko, &frequencies, &[0.0, 0.3])?;
        section.rows.push(checks::direct_row(&c));
    }
    let beams: &[bool] = if context.quick {
        &[true]
    } else {
        &[true, false]
    };
    for (i, &timoshenko) in beams.iter().enumerate() {
        let comparisons = checks::hammer_comparison(timoshenko)?;
        for c in &comparisons {
            section.rows.extend(cross::impulse_rows(c));
        }
        context.figure(
            &mut section,
            &overlay_figure(
                &comparisons,
                if timoshenko {
                    "Timoshenko rails"
                } else {
                    "Euler-Bernoulli rails"
                },
            ),
            &format!("two_rails_hammer_{i:02}"),
            &format!(
                "Hammer blow on the left rail of the two-rail track ({}): FFT receptance of the \
                 loaded and of the other rail (markers) over the Floquet two-rail receptance \
                 (lines), and the deviation",
                if timoshenko {
                    "Timoshenko rails"
                } else {
                    "Euler-Bernoulli rails"
                }
            ),
        )?;
    }
    if !context.quick {
        let comparisons = checks::eva_pad_hammer_comparison()?;
        for c in &comparisons {
            section.rows.extend(cross::impulse_rows(c));
        }
        context.figure(
            &mut section,
            &overlay_figure(&comparisons, "EVA pad (set A, Maxwell branches)"),
            "two_rails_hammer_eva_pad",
            "Hammer blow on the left rail of the two-rail track with the EVA pad (set A, \
             Maxwell branches) under both rails: FFT receptance of both rails over the Floquet \
             two-rail receptance with the same pad law",
        )?;
    }
    Ok(section)
}

/// Both rails of a two-rail hammer blow on one figure: magnitude and unwrapped phase (FFT as
/// markers, every 30th frequency, under the Floquet lines), and the magnitude deviation.
/// `case` names the track in the titles (no two figures of the report share a title).
fn overlay_figure(c: &[ReceptanceComparison; 2], case: &str) -> plot::Figure {
    let f = &c[0].frequency_hz;
    let mag = |v: &[trackdyn::C64]| {
        v.iter()
            .map(|h| 20.0 * h.norm().log10())
            .collect::<Vec<_>>()
    };
    let thin = |v: &[f64]| v.iter().copied().step_by(30).collect::<Vec<_>>();
    let names = ["loaded rail", "other rail"];
    let mut magnitude = Vec::new();
    let mut phase = Vec::new();
    let mut deviation = Vec::new();
    for (k, (comparison, name)) in c.iter().zip(names).enumerate() {
        let (marker_colour, line_colour) = (2 * k + 1, 2 * k);
        magnitude.push(
            plot::Series::markers(
                format!("{name}, time domain (FFT)"),
                thin(f),
                thin(&mag(&comparison.time_domain)),
            )
            .with_colour(marker_colour),
        );
        magnitude.push(
            plot::Series::line(
                format!("{name}, Floquet"),
                f.clone(),
                mag(&comparison.floquet),
            )
            .with_colour(line_colour),
        );
        phase.push(
            plot::Series::markers(
                format!("{name}, time domain (FFT)"),
                thin(f),
                thin(&report::unwrapped_phase_deg(&comparison.time_domain)),
            )
            .with_colour(marker_colour),
        );
        phase.push(
            plot::Series::line(
                format!("{name}, Floquet"),
                f.clone(),
                report::unwrapped_phase_deg(&comparison.floquet),
            )
            .with_colour(line_colour),
        );
        deviation.push(
            plot::Series::line(
                name,
                f.clone(),
                comparison
                    .time_domain
                    .iter()
                    .zip(&comparison.floquet)
                    .map(|(g, w)| 20.0 * (g.norm() / w.norm()).log10())
                    .collect(),
            )
            .with_colour(line_colour),
        );
    }
    let panel = |title: &str, y_label: &str, series: Vec<plot::Series>| plot::Panel {
        title: format!("two rails ({case}), hammer on the left rail: {title}"),
        x_label: "frequency [Hz]".into(),
        y_label: y_label.into(),
        series,
        y_range: None,
    };
    let mut fig = plot::Figure::new(vec![
        panel("magnitude", "20 log10 |H| [dB re 1 m/N]", magnitude),
        panel("phase", "phase (unwrapped) [deg]", phase),
        panel(
            "magnitude deviation (tolerance +-0.5 dB)",
            "time domain - Floquet [dB]",
            deviation,
        ),
    ]);
    fig.panel_height = 360;
    fig
}
