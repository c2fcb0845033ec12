//! `trackdyn static SCENARIO [--json] [--plot DIR]`: the static state of a run scenario's
//! track under its loads at t = 0, with the hanging sleepers' contacts resolved.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::{CliResult, Failure};
use trackdyn::output::plot::{Figure, Panel, Series};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::static_state::{static_state, StaticState};

#[derive(Debug, Args)]
pub struct StaticArgs {
    /// Run scenario (TOML with [mesh], [time], [[load]]).
    pub scenario: PathBuf,
    #[command(flatten)]
    pub output: super::floquet::OutputOptions,
}

fn figure(s: &StaticState, title: &str) -> Figure {
    let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let kn = |v: &[f64]| v.iter().map(|x| x * 1e-3).collect::<Vec<_>>();
    let mut deflection = vec![
        Series::line("rail", s.x_rail.clone(), mm(&s.rail_displacement)),
        Series::line_markers("sleeper", s.x_sleeper.clone(), mm(&s.sleeper_displacement)),
    ];
    let mut forces = vec![
        Series::line_markers("pad (rail seat)", s.x_sleeper.clone(), kn(&s.pad_force)),
        Series::line_markers("ballast", s.x_sleeper.clone(), kn(&s.ballast_force)),
    ];
    if !s.hanging.is_empty() {
        let x: Vec<f64> = s.hanging.iter().map(|h| s.x_sleeper[h.0]).collect();
        let u: Vec<f64> = s
            .hanging
            .iter()
            .map(|h| s.sleeper_displacement[h.0] * 1e3)
            .collect();
        let f: Vec<f64> = s.hanging.iter().map(|h| h.2 * 1e-3).collect();
        deflection.push(Series::markers("hanging sleeper", x.clone(), u).with_colour(3));
        forces.push(Series::markers("hanging sleeper's ballast", x, f).with_colour(3));
    }
    Figure::new(vec![
        Panel {
            title: format!("{title}: static deflection (down positive)"),
            x_label: "x [m]".into(),
            y_label: "deflection [mm]".into(),
            series: deflection,
            y_range: None,
        },
        Panel {
            title: format!("{title}: load distribution over the sleepers (compression positive)"),
            x_label: "x [m]".into(),
            y_label: "force [kN]".into(),
            series: forces,
            y_range: None,
        },
    ])
}

fn table(s: &StaticState) -> String {
    let mut out = String::new();
    let (peak_node, peak) =
        s.rail_displacement
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |a, (i, &v)| if v > a.1 { (i, v) } else { a },
            );
    out += &format!(
        "total load {:.3} kN; largest rail deflection {:.4} mm at x = {} m\n",
        s.total_load * 1e-3,
        peak * 1e3,
        s.x_rail[peak_node]
    );
    let carried: f64 = s.ballast_force.iter().sum();
    out += &format!(
        "ballast forces sum to {:.3} kN (the load is carried by the sleepers)\n",
        carried * 1e-3
    );
    for &(i, gap, f) in &s.hanging {
        out += &format!(
            "hanging sleeper at x = {} m: gap {:.4} mm, displacement {:.4} mm, contact {} \
             ({:.3} kN)\n",
            s.x_sleeper[i],
            gap * 1e3,
            s.sleeper_displacement[i] * 1e3,
            if f > 0.0 { "closed" } else { "open" },
            f * 1e-3
        );
    }
    out += "sleepers carrying the most (pad force):\n";
    out += "       x [m]   rail [mm]  sleeper [mm]    pad [kN]  ballast [kN]  share [%]\n";
    let mut order: Vec<usize> = (0..s.x_sleeper.len()).collect();
    order.sort_by(|&a, &b| s.pad_force[b].total_cmp(&s.pad_force[a]));
    let mut top: Vec<usize> = order.into_iter().take(7).collect();
    top.sort();
    for i in top {
        let rail = s.rail_displacement[s
            .x_rail
            .iter()
            .position(|&x| (x - s.x_sleeper[i]).abs() < 1e-9)
            .unwrap_or(0)];
        out += &format!(
            "{:>12.4} {:>11.4} {:>13.4} {:>11.3} {:>13.3} {:>10.2}\n",
            s.x_sleeper[i],
            rail * 1e3,
            s.sleeper_displacement[i] * 1e3,
            s.pad_force[i] * 1e-3,
            s.ballast_force[i] * 1e-3,
            if s.total_load != 0.0 {
                100.0 * s.pad_force[i] / s.total_load
            } else {
                0.0
            }
        );
    }
    out
}

pub fn execute(a: StaticArgs) -> CliResult {
    a.output.check_writable()?;
    let scenario = Scenario::from_file(&a.scenario)?;
    let Some(spec) = &scenario.run else {
        return Err(Failure::input(format!(
            "{}: `static` needs a run scenario ([mesh], [time], [[load]]): the loads at t = 0 \
             on the meshed track",
            a.scenario.display()
        )));
    };
    for w in &spec.warnings {
        eprintln!("warning: {w}");
    }
    let state = static_state(&scenario.track, spec)?;
    let stem = a
        .scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    let document = json!({
        "x_rail": state.x_rail,
        "rail_displacement_m": state.rail_displacement,
        "x_sleeper": state.x_sleeper,
        "sleeper_displacement_m": state.sleeper_displacement,
        "pad_force_n": state.pad_force,
        "ballast_force_n": state.ballast_force,
    });
    let fig = figure(&state, &stem);
    super::floquet::finish(
        &a.output,
        document,
        table(&state),
        vec![(fig, format!("{stem}_static"))],
    )
}
