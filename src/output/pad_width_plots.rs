//! Figures of the pad-width study ([`crate::validation::pad_width`]): the receptance above a
//! sleeper and at mid-span, and the EN 15461 decay rate, one curve per width.

use num_complex::Complex64 as C64;

use crate::output::plot::{Figure, Panel, Series};
use crate::validation::pad_width::WidthCurves;

/// The legend of a width [m].
fn label(width: f64) -> String {
    if width == 0.0 {
        "point support".into()
    } else {
        format!("width {width} m")
    }
}

/// `|H|` above a sleeper and at mid-span, one series per width, log scale.
pub fn receptance_figure(study: &[WidthCurves], rail: &str) -> Figure {
    let panel = |title: &str, pick: fn(&WidthCurves) -> &Vec<C64>| Panel {
        title: format!("{rail} rail, {title}"),
        x_label: "frequency [Hz]".into(),
        y_label: "|receptance| [m/N]".into(),
        series: study
            .iter()
            .enumerate()
            .map(|(i, c)| {
                Series::line(
                    label(c.width),
                    c.frequency_hz.clone(),
                    pick(c).iter().map(|h| h.norm()).collect(),
                )
                .with_colour(i)
            })
            .collect(),
        y_range: None,
    };
    let mut figure = Figure::new(vec![
        panel("point receptance above a sleeper", |c| &c.above_sleeper),
        panel("point receptance at mid-span", |c| &c.mid_span),
    ]);
    figure.log_y = true;
    figure
}

/// The EN 15461 one-third-octave decay rate against frequency, one series per width.
pub fn decay_figure(study: &[WidthCurves], rail: &str) -> Figure {
    let mut figure = Figure::new(vec![Panel {
        title: format!("{rail} rail: track decay rate (EN 15461)"),
        x_label: "one-third-octave band [Hz]".into(),
        y_label: "decay rate [dB/m]".into(),
        series: study
            .iter()
            .enumerate()
            .map(|(i, c)| {
                Series::line_markers(
                    label(c.width),
                    c.decay.frequency_hz.clone(),
                    c.decay.decay_rate_db_per_m.clone(),
                )
                .with_colour(i)
            })
            .collect(),
        y_range: None,
    }]);
    figure.log_x = true;
    figure
}
