//! Moving loads (issue 9): time-domain runs at 30, 80, 200 m/s (Euler-Bernoulli and
//! Timoshenko, rail above a sleeper and at mid-span, a moving harmonic load) against the exact
//! steady state of `trackdyn moving`; the quasi-static limit against the static influence line;
//! the cause of the remaining deviation; the critical speed of both beams.

use super::{Context, Failure, Section};
use trackdyn::floquet::moving::{speed_grid, MovingSolver, Quadrature};
use trackdyn::output::{moving_report, plot};
use trackdyn::track::Track;
use trackdyn::validation::moving::{self as checks, MovingComparison};

pub fn section(context: &Context) -> Result<Section, Failure> {
    let outcome = checks::moving_checks(context.quick)?;
    let mut section = Section {
        intro: format!(
            "Moving-load checks (issue 9): the time-domain simulator (Table 1 track, {} N, \
             default mesh: 201 sleepers, 10 elements per span, step 2e-5 s, absorbing ends, \
             start from the static deflection) against the exact steady state of the infinite \
             periodic track (`trackdyn moving`, Floquet-Bloch wavenumber superposition, \
             `src/floquet/moving.rs`), over load positions within {} m of the probe after the \
             start transient; the steady state's v -> 0 limit against the static influence \
             line. Tolerances and their reasons in `src/validation/moving.rs` (`Tolerances`).",
            checks::FORCE,
            checks::HALF_WINDOW
        ),
        rows: outcome.rows.clone(),
        ..Default::default()
    };
    if !outcome.causes.is_empty() {
        let mut md = String::from(
            "Time domain against the steady state, 80 kN at 80 m/s, Timoshenko rail, largest \
             deviation over the steady part as a fraction of the peak, one discretisation \
             parameter changed at a time:\n\n| run | above a sleeper | at mid-span |\n| --- | --- | --- |\n",
        );
        for (what, sleeper, mid) in &outcome.causes {
            md += &format!("| {what} | {sleeper:.2e} | {mid:.2e} |\n");
        }
        md += "\nThe deviation follows the parameter that changes it: see \
               docs/frequency-domain.md, \"Moving loads\", for the reading of this table.\n";
        section
            .markdown
            .push(("Moving load: cause of the deviation".into(), md));
    }
    for (i, comparisons) in outcome.comparisons.iter().enumerate() {
        context.figure(
            &mut section,
            &overlay_figure(comparisons),
            &format!("moving_{i:02}"),
            &format!(
                "Time domain against the steady state: {}",
                comparisons[0].label
            ),
        )?;
    }
    if context.plot_dir.is_some() && !context.quick {
        let speeds = speed_grid(20.0, 800.0, 5.0)?;
        let mut scans = Vec::new();
        for (track, name) in [
            (Track::paper_table1(), "Euler-Bernoulli"),
            (Track::paper_table1_timoshenko(), "Timoshenko"),
        ] {
            let solver = MovingSolver::new(&track)?;
            let q = Quadrature::under_load(solver.is_timoshenko());
            scans.push((name, solver.critical_speed(1.0, &speeds, &q)?));
        }
        let refs: Vec<(&str, &_)> = scans.iter().map(|(n, s)| (*n, s)).collect();
        context.figure(
            &mut section,
            &moving_report::critical_figure(&refs, "Table 1 track"),
            "moving_critical_speed",
            "Dynamic amplification of a constant moving load (largest deflection under the \
             load over a bay / static) against speed, both beams",
        )?;
    }
    Ok(section)
}

/// The time-domain record (markers) over the steady state (line) at both probes, and the
/// deviation as a fraction of the peak.
fn overlay_figure(comparisons: &[MovingComparison]) -> plot::Figure {
    let unit = plot::length_unit(plot::max_abs(comparisons.iter().map(|c| c.peak)));
    let scale = |v: &[f64]| v.iter().map(|x| x * unit.per_si).collect::<Vec<_>>();
    let thin = |v: Vec<f64>| v.into_iter().step_by(4).collect::<Vec<_>>();
    let mut panels = Vec::new();
    for c in comparisons {
        let where_ = if c.probe == 0.0 {
            "above a sleeper"
        } else {
            "at mid-span"
        };
        panels.push(plot::Panel {
            title: format!("{}: rail {where_} (x = {} m)", c.label, c.probe),
            x_label: "load position x_L [m]".into(),
            y_label: format!("rail (down +) [{}]", unit.symbol),
            series: vec![
                plot::Series::markers(
                    "time domain",
                    thin(c.load_position.clone()),
                    thin(scale(&c.time_domain)),
                )
                .with_colour(1),
                plot::Series::line(
                    "steady state (Floquet)",
                    c.load_position.clone(),
                    scale(&c.steady),
                )
                .with_colour(0),
            ],
            y_range: None,
        });
    }
    panels.push(plot::Panel {
        title: format!(
            "{}: deviation (tolerance 1e-3 of the peak)",
            comparisons.first().map_or("", |c| c.label.as_str())
        ),
        x_label: "load position x_L [m]".into(),
        y_label: "(time domain - steady) / peak [-]".into(),
        series: comparisons
            .iter()
            .enumerate()
            .map(|(i, c)| {
                plot::Series::line(
                    format!("x = {} m", c.probe),
                    c.load_position.clone(),
                    c.time_domain
                        .iter()
                        .zip(&c.steady)
                        .map(|(w, s)| (w - s) / c.peak)
                        .collect(),
                )
                .with_colour(i)
            })
            .collect(),
        y_range: None,
    });
    let mut fig = plot::Figure::new(panels);
    fig.panel_height = 340;
    fig
}
