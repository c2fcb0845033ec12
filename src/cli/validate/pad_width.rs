//! The pad's width in the frequency domain (issue 21): the seat's cell against the point
//! support and its determinant; plots and a table of what the width does to Table 1's track
//! (receptance above a sleeper and at mid-span, the pinned-pinned peak, the decay rate) for
//! widths 0, 0.1, 0.15, 0.2 m.

use super::{Context, Failure, Section};
use trackdyn::output::pad_width_plots::{decay_figure, receptance_figure};
use trackdyn::track::Track;
use trackdyn::validation::pad_width::{self, WidthCurves};

pub fn section(context: &Context) -> Result<Section, Failure> {
    let mut section = Section {
        intro: "Pad width checks (frequency domain): the pad spread over a seat of width b \
                as a distributed foundation between rail and sleeper, solved exactly in the \
                Floquet cell (`docs/models/physics.md`, \"Pads with a width\"); a 1e-6 m seat \
                against the point support and the determinant of the cell \
                (`src/validation/pad_width.rs`)."
            .into(),
        rows: pad_width::checks()?,
        ..Default::default()
    };
    if context.plot_dir.is_none() {
        return Ok(section);
    }
    let tracks = [
        ("Euler-Bernoulli", Track::paper_table1(), (1100.0, 2000.0)),
        (
            "Timoshenko",
            Track::paper_table1_timoshenko(),
            (800.0, 1500.0),
        ),
    ];
    let mut table = String::from(
        "| rail | width [m] | pinned-pinned peak [Hz] | mid-span at peak [m/N] | above the \
         sleeper there [m/N] | decay 1000 Hz [dB/m] | 1250 | 1600 | 2000 | 2500 | 3150 |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for (name, track, window) in tracks {
        let study = pad_width::width_study(&track, 3000.0, 2.0, window, (700.0, 3600.0))?;
        for c in &study {
            table += &format!(
                "| {name} | {} | {:.0} | {:.3e} | {:.3e} |",
                c.width, c.pinned_pinned.0, c.pinned_pinned.1, c.above_sleeper_at_peak
            );
            for nominal in [1000.0, 1250.0, 1600.0, 2000.0, 2500.0, 3150.0] {
                let rate = band_rate(c, nominal).map_or("-".into(), |r| format!("{r:.2}"));
                table += &format!(" {rate} |");
            }
            table += "\n";
        }
        let stem = format!(
            "pad_width_receptance_{}",
            name.to_lowercase().replace('-', "_")
        );
        context.figure(
            &mut section,
            &receptance_figure(&study, name),
            &stem,
            &format!(
                "Table 1 track, {name} rail, pads of width 0, 0.1, 0.15, 0.2 m: point \
                 receptance above a sleeper and at mid-span (the pinned-pinned peak)"
            ),
        )?;
        let stem = format!("pad_width_decay_{}", name.to_lowercase().replace('-', "_"));
        context.figure(
            &mut section,
            &decay_figure(&study, name),
            &stem,
            &format!(
                "Table 1 track, {name} rail: EN 15461 track decay rate (one-third octaves, force \
                 at mid-span) for pads of width 0, 0.1, 0.15, 0.2 m"
            ),
        )?;
    }
    section
        .markdown
        .push(("What the pad width does to the track".into(), table));
    Ok(section)
}

/// The decay rate of the band of nominal centre `nominal` [Hz], if computed.
fn band_rate(c: &WidthCurves, nominal: f64) -> Option<f64> {
    let bands = c.decay.bands.as_ref()?;
    bands
        .iter()
        .position(|b| b.nominal_hz == nominal)
        .map(|i| c.decay.decay_rate_db_per_m[i])
}
