//! `trackdyn moving` and `trackdyn critical-speed`: the steady state of a load moving on the
//! infinite periodic track ([`trackdyn::floquet::moving`]).
//!
//! `--force N` is the load's force here (issue 9); replacing existing files is
//! `--overwrite` (the other commands' `--force`).

use std::path::PathBuf;

use clap::Args;

use super::floquet::{finish, OutputOptions, RailArg};
use super::{CliResult, Failure};
use trackdyn::floquet::moving::{self, MovingLoad, MovingSolver, Quadrature};
use trackdyn::floquet::RailLoad;
use trackdyn::output::{atomic, moving_report as report};
use trackdyn::scenario::Scenario;
use trackdyn::track::Rails;

/// What `trackdyn moving` and `critical-speed` add to a command-line error about `--force`
/// (`message`, clap's rendered error of the command line `args`, program name first): there
/// `--force N` is the load's force, and a user who passed it as the other commands'
/// overwrite flag (no number, or a word after it) is told that overwriting is `--overwrite`.
/// `None` for any other error or command.
pub fn force_flag_hint(args: &[String], message: &str) -> Option<String> {
    let command = args.get(1).map(String::as_str)?;
    if !matches!(command, "moving" | "critical-speed") || !message.contains("'--force <N>'") {
        return None;
    }
    Some(format!(
        "note: in `trackdyn {command}` the load is `--force N` (its force [N], down positive, \
         e.g. --force 1e5; default 1: results per newton); replacing existing output and plot \
         files is `--overwrite`"
    ))
}

/// clap's rendered error `message` with `note` on the line after the error's own (before
/// clap's closing "For more information" line).
pub fn with_note(message: &str, note: &str) -> String {
    match message.find("\n\nFor more information") {
        Some(i) => format!("{}\n{note}{}", &message[..i], &message[i..]),
        None => format!("{}\n{note}\n", message.trim_end()),
    }
}

/// Output options of the moving-load commands (`--overwrite` replaces files).
#[derive(Debug, Args)]
pub struct MovingOutput {
    /// Scenario file (TOML) with [rail], [pad], [sleeper], [ballast].
    pub scenario: PathBuf,
    /// Print the machine-readable result (JSON) to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also write the JSON result to this file (atomically).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write PNG and SVG plots into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Replace existing output and plot files (`--force` is the load's force here).
    #[arg(long)]
    pub overwrite: bool,
    /// Two-rail track: the force on the left rail (default) or on both rails (= the one-rail
    /// model). A one-rail track carries the force on both rails only.
    #[arg(long = "rail", value_name = "left|both")]
    pub rail: Option<RailArg>,
}

#[derive(Debug, Args)]
pub struct MovingArgs {
    #[command(flatten)]
    pub output: MovingOutput,
    /// Speed of the load [m/s] (> 0).
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    pub speed: f64,
    /// Force of the load [N] (down +).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub force: f64,
    /// Frequency of the load [Hz]: `force cos(2 pi f t)`; 0 is a constant force.
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub frequency: f64,
    /// Observation point of the rail: `sleeper` (x = 0), `midspan` (x = l/2) or a position in
    /// metres within the first bay, 0 <= x <= l.
    #[arg(
        long = "at",
        value_name = "sleeper|midspan|METRES",
        default_value = "sleeper",
        allow_negative_numbers = true
    )]
    pub at: String,
    /// First load position x_L [m] (default: 12 m before the observation point).
    #[arg(long, value_name = "XL", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Last load position x_L [m] (default: 12 m + 0.05 s x speed after it).
    #[arg(long, value_name = "XL", allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Step of the load positions [m] (default: l / 50).
    #[arg(long, value_name = "DX", allow_negative_numbers = true)]
    pub step: Option<f64>,
}

#[derive(Debug, Args)]
pub struct CriticalArgs {
    #[command(flatten)]
    pub output: MovingOutput,
    /// Lowest speed [m/s].
    #[arg(
        long,
        value_name = "V",
        default_value_t = 20.0,
        allow_negative_numbers = true
    )]
    pub from: f64,
    /// Highest speed [m/s].
    #[arg(
        long,
        value_name = "V",
        default_value_t = 800.0,
        allow_negative_numbers = true
    )]
    pub to: f64,
    /// Speed step [m/s].
    #[arg(
        long,
        value_name = "V",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    pub step: f64,
    /// Force of the load [N] (default 1: results per unit force).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub force: f64,
}

impl MovingOutput {
    fn options(&self) -> OutputOptions {
        OutputOptions {
            json: self.json,
            out: self.out.clone(),
            plot: self.plot.clone(),
            force: self.overwrite,
        }
    }

    /// Reads the scenario, refuses an existing output file, builds the solver.
    fn solver(&self) -> Result<(Scenario, MovingSolver), Failure> {
        let scenario = Scenario::from_file(&self.scenario)?;
        super::print_scenario_warnings(&scenario);
        scenario.require_periodic()?;
        if let Some(out) = &self.out {
            atomic::check_writable(out, self.overwrite)?;
        }
        let load =
            match (self.rail, scenario.track.rails) {
                (None, Rails::One) | (Some(RailArg::Both), _) => RailLoad::Both,
                (None, Rails::Two) | (Some(RailArg::Left), Rails::Two) => RailLoad::Left,
                (Some(RailArg::Left), Rails::One) => return Err(Failure::input(
                    "invalid value for `--rail`: left (a one-rail track, the half-track model, \
                     carries the same force on both rails; a force on one rail needs [track] \
                     rails = 2)",
                )),
            };
        let solver = MovingSolver::with_load(&scenario.track, load)?;
        Ok((scenario, solver))
    }

    fn stem(&self) -> String {
        self.scenario
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into())
    }
}

/// Renames the library's keys to the options that carried them.
fn rename(e: trackdyn::Error, pairs: &[(&str, &str)]) -> trackdyn::Error {
    match e {
        trackdyn::Error::InvalidParameter {
            key,
            value,
            allowed,
            line,
        } => {
            let key = pairs
                .iter()
                .find(|(from, _)| *from == key)
                .map_or(key, |(_, to)| to.to_string());
            trackdyn::Error::InvalidParameter {
                key,
                value,
                allowed,
                line,
            }
        }
        other => other,
    }
}

/// The observation point [m]: `sleeper`, `midspan` or metres in `[0, l]`.
fn observation(text: &str, spacing: f64) -> Result<f64, Failure> {
    let x = match text {
        "sleeper" => 0.0,
        "midspan" => 0.5 * spacing,
        other => other.parse::<f64>().map_err(|_| {
            Failure::input(format!(
                "invalid value for `--at`: {other} (allowed: sleeper, midspan, or a position \
                 in metres within the first bay, 0 <= x <= {spacing} m)"
            ))
        })?,
    };
    if !(x.is_finite() && (0.0..=spacing).contains(&x)) {
        return Err(Failure::input(format!(
            "invalid value for `--at`: {text} (a position in metres must lie within the first \
             bay, 0 <= x <= l = {spacing} m; the steady state repeats one bay further on)"
        )));
    }
    Ok(x)
}

/// An existing output file of the moving-load commands is replaced with `--overwrite`: the
/// library's "pass --force to replace it" (the other commands' flag) is said so here.
fn overwrite_flag(f: Failure) -> Failure {
    Failure {
        message: f.message.replace(
            "pass --force to replace it",
            "pass --overwrite to replace it (here `--force N` is the load's force)",
        ),
        code: f.code,
    }
}

/// `trackdyn moving` (module docs).
pub fn execute(a: MovingArgs) -> CliResult {
    moving(a).map_err(overwrite_flag)
}

fn moving(a: MovingArgs) -> CliResult {
    let load = MovingLoad {
        speed: a.speed,
        force: a.force,
        frequency_hz: a.frequency,
    };
    let keys = [
        ("speed", "--speed"),
        ("force", "--force"),
        ("frequency", "--frequency"),
        ("from", "--from"),
        ("to", "--to"),
        ("step", "--step"),
    ];
    load.validate().map_err(|e| rename(e, &keys))?;
    let (_, solver) = a.output.solver()?;
    let spacing = solver.spacing();
    let x = observation(&a.at, spacing)?;
    let from = a.from.unwrap_or(x - 12.0);
    let to = a.to.unwrap_or(x + 12.0 + 0.05 * a.speed);
    let step = a.step.unwrap_or(spacing / 50.0);
    for (key, value) in [("--from", from), ("--to", to)] {
        if !(value.is_finite() && value.abs() < 1e6) {
            return Err(Failure::input(format!(
                "invalid value for `{key}`: {value} (must be a finite load position, |x| < 1e6 [m])"
            )));
        }
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(Failure::input(format!(
            "invalid value for `--step`: {step} (must be a finite step > 0 [m])"
        )));
    }
    if to <= from {
        return Err(Failure::input(format!(
            "invalid value for `--to`: {to} (must be above --from = {from} m: the range is empty or reversed)"
        )));
    }
    let count = ((to - from) / step * (1.0 + 1e-12)).floor() + 1.0;
    if count > moving::MAX_POSITIONS as f64 {
        return Err(Failure::input(format!(
            "invalid value for `--step`: {step} (gives {count:.0} load positions; at most {} are allowed)",
            moving::MAX_POSITIONS
        )));
    }
    let count = (count as usize).max(2);
    let timoshenko = solver.is_timoshenko();
    let history = solver
        .history(
            &load,
            x,
            from,
            step,
            count,
            &Quadrature::history(timoshenko),
        )
        .map_err(|e| rename(e, &keys))?;
    let under = solver
        .under_load(&load, 61, &Quadrature::under_load(timoshenko).refined(2.0))
        .map_err(|e| rename(e, &keys))?;
    let stem = a.output.stem();
    let figures = report::moving_figures(&history, &under, &stem);
    let tag = format!("{}ms", a.speed);
    let [hist, bowl]: [_; 2] = figures.try_into().expect("two figures");
    finish(
        &a.output.options(),
        report::moving_json(&history, &under),
        report::moving_table(&history, &under),
        vec![
            (hist, format!("{stem}_moving_{tag}_history")),
            (bowl, format!("{stem}_moving_{tag}_bowl")),
        ],
    )
}

/// `trackdyn critical-speed` (module docs).
pub fn critical_speed(a: CriticalArgs) -> CliResult {
    critical(a).map_err(overwrite_flag)
}

fn critical(a: CriticalArgs) -> CliResult {
    let speeds =
        moving::speed_grid(a.from, a.to, a.step).map_err(|e| e.renamed(super::SPEED_FLAGS))?;
    if !(a.force.is_finite() && a.force != 0.0) {
        return Err(Failure::input(format!(
            "invalid value for `--force`: {} (must be a finite, non-zero force [N])",
            a.force
        )));
    }
    let (_, solver) = a.output.solver()?;
    let scan = solver
        .critical_speed(
            a.force,
            &speeds,
            &Quadrature::under_load(solver.is_timoshenko()),
        )
        .map_err(|e| rename(e, &[("force", "--force")]))?;
    if scan.peak_at_range_end {
        eprintln!(
            "warning: the largest deflection is at an end of the speed range ({} m/s); the \
             critical speed may lie outside it: widen --from/--to",
            scan.critical_speed
        );
    }
    let stem = a.output.stem();
    let figure = report::critical_figure(&[(&stem, &scan)], &stem);
    finish(
        &a.output.options(),
        report::critical_json(&scan),
        report::critical_table(&scan),
        vec![(figure, format!("{stem}_critical_speed"))],
    )
}
