//! `trackdyn static SCENARIO [--json] [--plot DIR]`: the static state of a run scenario's
//! track under its loads at t = 0 and its vehicles' static wheel loads at their start
//! positions (the library's [`static_state`], the start of a run from the static state), with
//! the hanging sleepers' contacts resolved; it lists the loads it used.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::{CliResult, Failure};
use trackdyn::output::plot::{Figure, Panel, Series};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::memory::Work;
use trackdyn::timedomain::static_state::{static_state, StaticLoad, StaticState};

#[derive(Debug, Args)]
pub struct StaticArgs {
    /// Run scenario (TOML with [mesh], [time], [[load]] or [[vehicle]]).
    pub scenario: PathBuf,
    #[command(flatten)]
    pub output: super::floquet::OutputOptions,
}

/// The part of the track where the rail deflects by more than 0.5 % of its largest deflection,
/// widened by two spans each side (the whole track when nothing deflects).
fn window(s: &StaticState) -> (f64, f64) {
    let peak = s
        .rail_displacement
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    let (first, last) = (s.x_rail[0], s.x_rail[s.x_rail.len() - 1]);
    if peak == 0.0 {
        return (first, last);
    }
    let inside: Vec<f64> = s
        .x_rail
        .iter()
        .zip(&s.rail_displacement)
        .filter(|(_, w)| w.abs() > 5e-3 * peak)
        .map(|(x, _)| *x)
        .collect();
    let span = if s.x_sleeper.len() > 1 {
        s.x_sleeper[1] - s.x_sleeper[0]
    } else {
        1.0
    };
    (
        (inside[0] - 2.0 * span).max(first),
        (inside[inside.len() - 1] + 2.0 * span).min(last),
    )
}

fn figure(s: &StaticState, title: &str) -> Figure {
    let (lo, hi) = window(s);
    let pick = |x: &[f64], y: &[f64], scale: f64| -> (Vec<f64>, Vec<f64>) {
        x.iter()
            .zip(y)
            .filter(|(x, _)| **x >= lo - 1e-9 && **x <= hi + 1e-9)
            .map(|(x, y)| (*x, y * scale))
            .unzip()
    };
    let (xr, wr) = pick(&s.x_rail, &s.rail_displacement, 1e3);
    let (xs, ws) = pick(&s.x_sleeper, &s.sleeper_displacement, 1e3);
    let (xp, fp) = pick(&s.x_sleeper, &s.pad_force, 1e-3);
    let two_rails = !s.right_rail_displacement.is_empty();
    let mut deflection = vec![
        Series::line(if two_rails { "left rail" } else { "rail" }, xr, wr),
        Series::line_markers(
            if two_rails {
                "sleeper bounce"
            } else {
                "sleeper"
            },
            xs,
            ws,
        ),
    ];
    let mut forces = vec![Series::line_markers(
        if two_rails {
            "left rail-seat (pad) load"
        } else {
            "rail-seat (pad) load = ballast force (static)"
        },
        xp,
        fp,
    )];
    if two_rails {
        let (x, w) = pick(&s.x_rail, &s.right_rail_displacement, 1e3);
        deflection.insert(1, Series::line("right rail", x, w));
        let (x, f) = pick(&s.x_sleeper, &s.right_pad_force, 1e-3);
        forces.push(Series::line_markers("right rail-seat (pad) load", x, f));
        let (x, f) = pick(&s.x_sleeper, &s.ballast_force, 1e-3);
        forces.push(Series::line_markers(
            "ballast force (whole sleeper) = sum of the pads (static)",
            x,
            f,
        ));
    }
    if !s.hanging.is_empty() {
        let x: Vec<f64> = s.hanging.iter().map(|h| s.x_sleeper[h.0]).collect();
        let u: Vec<f64> = s
            .hanging
            .iter()
            .map(|h| s.sleeper_displacement[h.0] * 1e3)
            .collect();
        let f: Vec<f64> = s.hanging.iter().map(|h| h.2 * 1e-3).collect();
        deflection.push(Series::markers("hanging sleeper", x.clone(), u).with_colour(3));
        forces.push(Series::markers("hanging sleeper's ballast contact", x, f).with_colour(3));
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

/// The two-rail table: the largest deflection of either rail, the sleepers around it with
/// both rails, bounce, roll, both pads and the whole sleeper's ballast force.
fn table_two_rails(s: &StaticState) -> String {
    let mut peak = (0, 0, f64::NEG_INFINITY);
    for (rail, w) in [&s.rail_displacement, &s.right_rail_displacement]
        .iter()
        .enumerate()
    {
        for (i, &v) in w.iter().enumerate() {
            if v > peak.2 {
                peak = (rail, i, v);
            }
        }
    }
    let (rail, node, value) = peak;
    let mut out = format!(
        "total load {:.3} kN (both rails); largest rail deflection {:.4} mm on the {} rail at \
         x = {} m\n",
        s.total_load * 1e-3,
        value * 1e3,
        ["left", "right"][rail],
        s.x_rail[node]
    );
    let carried: f64 = s.ballast_force.iter().sum();
    out += &format!(
        "ballast forces (whole sleepers) sum to {:.3} kN (the load is carried by the sleepers)\n",
        carried * 1e-3
    );
    let centre = s
        .x_sleeper
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - s.x_rail[node])
                .abs()
                .total_cmp(&(b.1 - s.x_rail[node]).abs())
        })
        .map_or(0, |(i, _)| i);
    let n = s.x_sleeper.len();
    let (first, last) = (centre.saturating_sub(3), (centre + 3).min(n - 1));
    out +=
        "sleepers around the largest deflection (roll positive when the left seat moves down):\n";
    out += "       x [m]   left [mm]  right [mm]  bounce [mm]  roll [mrad]  left pad [kN]  \
            right pad [kN]  ballast [kN]\n";
    for i in first..=last {
        let node = s
            .x_rail
            .iter()
            .position(|&x| (x - s.x_sleeper[i]).abs() < 1e-9)
            .unwrap_or(0);
        out += &format!(
            "{:>12.4} {:>11.4} {:>11.4} {:>12.4} {:>12.5} {:>14.3} {:>15.3} {:>13.3}\n",
            s.x_sleeper[i],
            s.rail_displacement[node] * 1e3,
            s.right_rail_displacement[node] * 1e3,
            s.sleeper_displacement[i] * 1e3,
            s.sleeper_roll[i] * 1e3,
            s.pad_force[i] * 1e-3,
            s.right_pad_force[i] * 1e-3,
            s.ballast_force[i] * 1e-3,
        );
    }
    out
}

/// One line per load and wheel of the state: what, where, on which rail, how large.
fn loads_used(s: &StaticState) -> String {
    let two_rails = !s.right_rail_displacement.is_empty();
    let mut out = format!("loads used ({}, at t = 0):\n", s.loads.len());
    for l in &s.loads {
        out += &format!(
            "  {} at x = {} m on {}: {:.3} kN\n",
            l.label,
            l.position,
            rail_name(l, two_rails),
            l.force * 1e-3
        );
    }
    out
}

/// The rail a load acts on, as the table says it.
fn rail_name(l: &StaticLoad, two_rails: bool) -> &'static str {
    match (two_rails, l.rail.as_str()) {
        (false, _) => "the rail",
        (true, "left") => "the left rail",
        (true, "right") => "the right rail",
        (true, _) => "each rail",
    }
}

fn table(s: &StaticState) -> String {
    let used = loads_used(s);
    if !s.right_rail_displacement.is_empty() {
        return used + &table_two_rails(s);
    }
    let mut out = used;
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
    let n = s.x_sleeper.len();
    let centre = s
        .x_sleeper
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - s.x_rail[peak_node])
                .abs()
                .total_cmp(&(b.1 - s.x_rail[peak_node]).abs())
        })
        .map_or(0, |(i, _)| i);
    let (first, last) = (centre.saturating_sub(3), (centre + 3).min(n - 1));
    out += "sleepers around the largest deflection (share: pad force over the total load):\n";
    out += "       x [m]   rail [mm]  sleeper [mm]    pad [kN]  ballast [kN]  share [%]\n";
    let top: Vec<usize> = (first..=last).collect();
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

/// The loads of the state: `[{"label", "x_m", "rail", "force_n"}]`, `rail` `"left"`, `"right"`
/// or `"both"` on two rails and `null` on one.
fn loads_json(s: &StaticState) -> serde_json::Value {
    let two_rails = !s.right_rail_displacement.is_empty();
    s.loads
        .iter()
        .map(|l| {
            json!({
                "label": l.label,
                "x_m": l.position,
                "rail": two_rails.then(|| l.rail.as_str()),
                "force_n": l.force,
            })
        })
        .collect()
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
    if spec.loads.is_empty() && spec.interaction.vehicles.is_empty() {
        return Err(Failure::input(format!(
            "{}: nothing to load: the scenario has neither a [[load]] nor a [[vehicle]] table              (`static` gives the track's deflection under its loads at t = 0 and its vehicles'              static wheel loads)",
            a.scenario.display()
        )));
    }
    for w in &spec.warnings {
        eprintln!("warning: {w}");
    }
    super::memory::refuse_beyond_available(&scenario, Work::Static)?;
    let state = static_state(&scenario.track, spec)?;
    let stem = a
        .scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    let mut document = json!({
        "x_rail": state.x_rail,
        "rail_displacement_m": state.rail_displacement,
        "x_sleeper": state.x_sleeper,
        "sleeper_displacement_m": state.sleeper_displacement,
        "pad_force_n": state.pad_force,
        "ballast_force_n": state.ballast_force,
        "loads": loads_json(&state),
    });
    if !state.right_rail_displacement.is_empty() {
        document["rails"] = json!(2);
        document["right_rail_displacement_m"] = json!(state.right_rail_displacement);
        document["right_pad_force_n"] = json!(state.right_pad_force);
        document["sleeper_roll_rad"] = json!(state.sleeper_roll);
    }
    let fig = figure(&state, &stem);
    super::floquet::finish(
        &a.output,
        document,
        table(&state),
        vec![(fig, format!("{stem}_static"))],
    )
}
