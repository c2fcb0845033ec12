//! Frequency-domain commands: bands, dispersion, receptance, wave, pad-study.

use std::path::{Path, PathBuf};

use clap::Args;
use serde_json::Value;

use super::{CliResult, Failure};

mod summary;
use trackdyn::floquet::{self, PadVariable, RailLoad, TrackReceptance};
use trackdyn::output::{atomic, floquet_report as report, plot, track_report};
use trackdyn::scenario::Scenario;
use trackdyn::track::{Family, Motion, Rails};

/// Options shared by every frequency-domain command.
#[derive(Debug, Args)]
pub struct Common {
    /// Scenario file (TOML) with [rail], [pad], [sleeper], [ballast].
    pub scenario: PathBuf,
    #[command(flatten)]
    pub output: OutputOptions,
}

/// Where and how a result is written.
#[derive(Debug, Args)]
pub struct OutputOptions {
    /// Print the machine-readable result (JSON) to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also write the JSON result to this file (atomically).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write PNG and SVG plots into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Replace existing output and plot files.
    #[arg(long)]
    pub force: bool,
}

/// A frequency range.
#[derive(Debug, Args)]
pub struct Range {
    /// Lowest frequency [Hz].
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub from: f64,
    /// Highest frequency [Hz].
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub to: f64,
    /// Frequency step [Hz].
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub step: f64,
}

/// The pad's state on the command line.
#[derive(Debug, Args)]
pub struct PadOptions {
    /// Static force on each pad [N] (overrides `[pad.preload] value`; needs `[pad.preload]`).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub preload: Option<f64>,
}

#[derive(Debug, Args)]
pub struct BandsArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub pad: PadOptions,
    /// Lower end of the band search [Hz] (above 0 for a measured pad known from there up).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub from: f64,
    /// Upper end of the band search [Hz] (default above the paper's Table 2); the band that
    /// the range cuts is shown open.
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = floquet::bands::DEFAULT_BANDS_TO_HZ,
        allow_negative_numbers = true
    )]
    pub to: f64,
}

#[derive(Debug, Args)]
pub struct DispersionArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub pad: PadOptions,
    #[command(flatten)]
    pub range: Range,
}

#[derive(Debug, Args)]
pub struct ReceptanceArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub pad: PadOptions,
    #[command(flatten)]
    pub range: Range,
    #[command(flatten)]
    pub at: ForcePosition,
    /// Rail response position [m] (transfer receptance); default: the force position.
    #[arg(long, value_name = "METRES", allow_negative_numbers = true)]
    pub response: Option<f64>,
    /// Sleeper whose response is given, by index n (at x = n l); default: the one nearest the
    /// force.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub sleeper: Option<i64>,
    #[command(flatten)]
    pub rail: RailOption,
    /// Print the full table (every frequency) before the summary (static stiffness, peaks,
    /// anti-resonances).
    #[arg(long)]
    pub table: bool,
    #[command(flatten)]
    pub scale: ScaleOption,
}

/// How a receptance is plotted.
#[derive(Debug, Args)]
pub struct ScaleOption {
    /// Plot log10 |H| [m/N] against a linear frequency axis (the older view) instead of
    /// 20 log10 |H| [dB re 1 m/N] against a logarithmic one.
    #[arg(long)]
    pub linear: bool,
}

impl ScaleOption {
    /// The plot scale the option asks for.
    pub fn scale(&self) -> report::ReceptanceScale {
        report::ReceptanceScale::from_linear_flag(self.linear)
    }
}

/// Which rails the force acts on (two-rail tracks).
#[derive(Debug, Args)]
pub struct RailOption {
    /// Two-rail track: the force on the left rail (default) or the same force on both rails
    /// (= the one-rail model). A one-rail track carries the force on both rails only.
    #[arg(long = "rail", value_name = "left|both")]
    pub rail: Option<RailArg>,
}

/// `--rail` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RailArg {
    /// The left rail.
    Left,
    /// Both rails.
    Both,
}

impl RailOption {
    /// The load on `receptance`'s track: the option, or the track's default.
    pub fn load(&self, receptance: &TrackReceptance) -> Result<RailLoad, Failure> {
        let load = match self.rail {
            None => return Ok(receptance.default_load()),
            Some(RailArg::Left) => RailLoad::Left,
            Some(RailArg::Both) => RailLoad::Both,
        };
        if receptance.rails() == Rails::One && load == RailLoad::Left {
            return Err(Failure::input(
                "invalid value for `--rail`: left (a one-rail track, the half-track model, \
                 carries the same force on both rails; a force on one rail needs [track] rails = 2)",
            ));
        }
        Ok(load)
    }
}

#[derive(Debug, Args)]
pub struct WaveArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub pad: PadOptions,
    /// Frequency of the wave [Hz].
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub frequency: f64,
    /// Which wave: 0 = the least attenuated, 1 = the other.
    #[arg(long, default_value_t = 0)]
    pub wave: usize,
    /// Number of cells (sleeper spacings) to draw.
    #[arg(long, default_value_t = 6)]
    pub cells: usize,
}

#[derive(Debug, Args)]
pub struct PadStudyArgs {
    #[command(flatten)]
    pub common: Common,
    /// Pad stiffnesses [N/m] of a Kelvin-Voigt pad, comma-separated (default, when neither
    /// --temperature nor --preload is given: the paper's Fig. 4, 2.6e8,5.2e8,1.04e9,2.08e9).
    #[arg(
        long,
        value_name = "N/m,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub pad_stiffness: Option<Vec<f64>>,
    /// Pad temperatures [°C], comma-separated (needs `[pad.temperature]`'s shift law).
    #[arg(
        long,
        value_name = "C,...",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub temperature: Option<Vec<f64>>,
    /// Static forces on each pad [N], comma-separated (needs `[pad.preload]`'s static curve).
    #[arg(
        long,
        value_name = "N,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub preload: Option<Vec<f64>>,
    /// Lowest frequency [Hz].
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub from: f64,
    /// Highest frequency [Hz].
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 2000.0,
        allow_negative_numbers = true
    )]
    pub to: f64,
    /// Frequency step [Hz].
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub step: f64,
    #[command(flatten)]
    pub at: ForcePosition,
    #[command(flatten)]
    pub rail: RailOption,
}

/// Reads the scenario and refuses an existing output file; puts the pad under `preload` [N]
/// (`--preload`) or its `[pad.preload] value`; gives the track's wave families (one for one
/// rail; symmetric and antisymmetric for two).
fn load(common: &Common, preload: Option<f64>) -> Result<(Scenario, Vec<Family>), Failure> {
    let mut scenario = Scenario::from_file(&common.scenario)?;
    super::print_scenario_warnings(&scenario);
    scenario.require_periodic()?;
    common.output.check_writable()?;
    scenario.track.pad = scenario
        .track
        .pad
        .at_preload(preload)
        .map_err(|e| rename_key(e, "pad.preload.value", "--preload"))?;
    let families = scenario.track.families();
    Ok((scenario, families))
}

/// Stem suffix of a family's plot files: none on one rail.
fn family_suffix(motion: Motion) -> String {
    match motion {
        Motion::Single => String::new(),
        other => format!("_{}", other.as_str()),
    }
}

impl OutputOptions {
    /// Refuses an existing output file before any work is done.
    pub fn check_writable(&self) -> Result<(), Failure> {
        if let Some(out) = &self.out {
            atomic::check_writable(out, self.force)?;
        }
        Ok(())
    }
}

/// Where the force acts: `--at sleeper|midspan|METRES`.
#[derive(Debug, Args)]
pub struct ForcePosition {
    /// Force position: `sleeper` (x = 0), `midspan` (x = l/2) or a position in metres.
    #[arg(
        long = "at",
        value_name = "sleeper|midspan|METRES",
        default_value = "sleeper",
        allow_negative_numbers = true
    )]
    pub text: String,
}

impl ForcePosition {
    /// The position [m] on a track with sleeper spacing `spacing` [m].
    pub fn metres(&self, spacing: f64) -> Result<f64, Failure> {
        floquet::receptance::ForceAt::parse(&self.text)
            .map(|at| at.metres(spacing))
            .ok_or_else(|| {
                Failure::input(format!(
                    "invalid value for `--at`: {} (allowed: {})",
                    self.text,
                    floquet::receptance::ForceAt::ALLOWED
                ))
            })
    }
}

/// Writes the plots and the JSON file, and prints the table (or the JSON).
pub fn finish(
    common: &OutputOptions,
    json: Value,
    table: String,
    figures: Vec<(plot::Figure, String)>,
) -> CliResult {
    if let Some(dir) = &common.plot {
        for (fig, stem) in &figures {
            plot::write_figure(fig, dir, stem, common.force)?;
        }
    }
    let text = serde_json::to_string(&json).map_err(|e| Failure {
        message: e.to_string(),
        code: 1,
    })?;
    if let Some(out) = &common.out {
        atomic::write_bytes(out, common.force, format!("{text}\n").as_bytes())?;
    }
    if common.json {
        super::print_stdout(&format!("{text}\n"));
    } else {
        let mut all = table;
        if let Some(dir) = &common.plot {
            all += &format!("plots written to {}\n", dir.display());
        }
        if let Some(out) = &common.out {
            all += &format!("result written to {}\n", out.display());
        }
        super::print_stdout(&all);
    }
    Ok(())
}

fn stem_of(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into())
}

pub fn bands(a: BandsArgs) -> CliResult {
    let (scenario, families) = load(&a.common, a.pad.preload)?;
    let bands = families
        .iter()
        .map(|f| floquet::bands_between(&f.problem, a.from, a.to).map(|b| (f.motion, b)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| rename_key(e, "to", "--to"))
        .map_err(|e| rename_key(e, "from", "--from"))?;
    let pad = &scenario.track.pad;
    let edges = || {
        bands
            .iter()
            .flat_map(|(_, b)| b.band_edges.iter().map(|e| e.frequency_hz))
    };
    match (edges().reduce(f64::min), edges().reduce(f64::max)) {
        (Some(lo), Some(hi)) => warn_shift(pad, lo, hi),
        _ => warn_shift(pad, a.from.max(a.to / 100.0), a.to),
    }
    let mut figures = Vec::new();
    if a.common.output.plot.is_some() {
        let step = (a.to / 2000.0).max(0.05);
        let grid = floquet::frequency_grid(a.from, a.to, step)
            .map_err(|e| e.renamed(super::FREQUENCY_FLAGS))?;
        let d = families
            .iter()
            .map(|f| floquet::dispersion(&f.problem.undamped(), &grid).map(|d| (f.motion, d)))
            .collect::<Result<Vec<_>, _>>()?;
        figures.push((
            track_report::bands_figure(
                &d,
                &bands,
                &format!("{} (undamped)", stem_of(&a.common.scenario)),
            ),
            format!("{}_bands", stem_of(&a.common.scenario)),
        ));
    }
    let note = pad.bands_note();
    let mut json = track_report::bands_json(&bands);
    // How the pad enters, beside the band edges: in each family of a two-rail track.
    match json.get_mut("families").and_then(Value::as_array_mut) {
        Some(families) => families
            .iter_mut()
            .for_each(|f| f["pad"] = Value::String(note.clone())),
        None => json["pad"] = Value::String(note.clone()),
    }
    finish(
        &a.common.output,
        json,
        format!("{}({note})\n", track_report::bands_table(&bands)),
        figures,
    )
}

/// The lowest frequency of a sweep that matters for a temperature warning: `from`, or the
/// first step above 0.
fn lowest(from: f64, step: f64) -> f64 {
    if from > 0.0 {
        from
    } else {
        step
    }
}

/// Prints the warning of a temperature shift that carries `[lo, hi]` Hz outside the band
/// where the pad's law is known.
fn warn_shift(pad: &trackdyn::pad::Pad, lo_hz: f64, hi_hz: f64) {
    if let Some(w) = pad.shift_warning(lo_hz, hi_hz) {
        eprintln!("warning: {w}");
    }
}

pub fn dispersion(a: DispersionArgs) -> CliResult {
    let (scenario, families) = load(&a.common, a.pad.preload)?;
    let grid = floquet::frequency_grid(a.range.from, a.range.to, a.range.step)
        .map_err(|e| e.renamed(super::FREQUENCY_FLAGS))?;
    warn_shift(
        &scenario.track.pad,
        lowest(a.range.from, a.range.step),
        a.range.to,
    );
    let d = families
        .iter()
        .map(|f| floquet::dispersion(&f.problem, &grid).map(|d| (f.motion, d)))
        .collect::<Result<Vec<_>, _>>()?;
    let fig = track_report::dispersion_figure(&d, &stem_of(&a.common.scenario));
    let stem = format!("{}_dispersion", stem_of(&a.common.scenario));
    finish(
        &a.common.output,
        track_report::dispersion_json(&d),
        track_report::dispersion_table(&d),
        vec![(fig, stem)],
    )
}

pub fn receptance(a: ReceptanceArgs) -> CliResult {
    let (scenario, _) = load(&a.common, a.pad.preload)?;
    warn_shift(
        &scenario.track.pad,
        lowest(a.range.from, a.range.step),
        a.range.to,
    );
    let calculator = TrackReceptance::new(&scenario.track)?;
    let load = a.rail.load(&calculator)?;
    let force_x = a.at.metres(scenario.track.sleeper_spacing())?;
    let response_x = a.response.unwrap_or(force_x);
    let grid = floquet::frequency_grid(a.range.from, a.range.to, a.range.step)
        .map_err(|e| e.renamed(super::FREQUENCY_FLAGS))?;
    let spacing = scenario.track.sleeper_spacing();
    let sleeper = a
        .sleeper
        .unwrap_or_else(|| floquet::receptance::nearest_sleeper(force_x, spacing));
    let sweep = calculator
        .sweep(&grid, force_x, response_x, Some(sleeper), load)
        .map_err(|e| rename_key(e, "response position", "--response"))
        .map_err(|e| rename_key(e, "sleeper position", "--sleeper"))?;
    let loaded = match scenario.track.rails {
        Rails::One => String::new(),
        Rails::Two => format!(" {}", load.phrase()),
    };
    let title = format!(
        "{} force{loaded} at x = {force_x} m, rail at x = {response_x} m, sleeper {sleeper}",
        stem_of(&a.common.scenario)
    );
    let fig = track_report::receptance_figure(&sweep, &title, a.scale.scale());
    let stem = format!("{}_receptance", stem_of(&a.common.scenario));
    let positions = (force_x, response_x, sleeper);
    let terminal = receptance_terminal(&a, &calculator, &sweep, load, positions, &title);
    finish(
        &a.common.output,
        track_report::receptance_document(&sweep, force_x, response_x, sleeper as f64 * spacing),
        terminal,
        vec![(fig, stem)],
    )
}

/// What `receptance` prints on the terminal (without `--json`): the summary of
/// [`summary::receptance_summary`] (its static receptance solved at 0 Hz: the force at
/// `force_x` [m], the rail at `response_x` [m], the sleeper's index `sleeper`), after the
/// full table with `--table`.
fn receptance_terminal(
    a: &ReceptanceArgs,
    calculator: &TrackReceptance,
    sweep: &floquet::TrackReceptanceSweep,
    load: RailLoad,
    (force_x, response_x, sleeper): (f64, f64, i64),
    title: &str,
) -> String {
    let static_h = calculator
        .sweep(&[0.0], force_x, response_x, Some(sleeper), load)
        .map(|s| s.rail[0].norm())
        .map_err(|e| e.to_string());
    let summary = summary::receptance_summary(sweep, static_h, title);
    if a.table {
        format!(
            "{}
{summary}",
            track_report::receptance_table(sweep)
        )
    } else {
        summary
    }
}

pub fn wave(a: WaveArgs) -> CliResult {
    let (scenario, families) = load(&a.common, a.pad.preload)?;
    warn_shift(&scenario.track.pad, a.frequency, a.frequency);
    let mut table = String::new();
    let mut shapes = Vec::new();
    let mut figures = Vec::new();
    for family in &families {
        let shape = floquet::wave_shape(&family.problem, a.frequency, a.wave, a.cells, 40)
            .map_err(|e| rename_key(e, "frequency", "--frequency"))?;
        if family.motion != Motion::Single {
            table += &format!(
                "== {} family ({}) ==\n",
                family.motion.as_str(),
                track_report::motion_caption(family.motion)
            );
        }
        table += &format!(
            "Floquet wave {} at {} Hz: lambda = {:.5} {:+.5} i [1/m], decay {:.3} dB/m\n",
            a.wave,
            a.frequency,
            shape.re_lambda,
            shape.im_lambda,
            floquet::decay_db_per_m(trackdyn::C64::new(shape.re_lambda, shape.im_lambda))
        );
        let what = if family.motion == Motion::Antisymmetric {
            "seats a theta; left rail as shown, right rail opposite"
        } else {
            "sleepers"
        };
        table += &format!(
            "{:>8}  {:>9} {:>9} {:>9} {:>9}   ({what}; normalised, down +)\n",
            "x [m]", "t=0", "T/8", "T/4", "3T/8"
        );
        for (i, x) in shape.x_sleeper.iter().enumerate() {
            table += &format!(
                "{x:>8.3}  {:>9.4} {:>9.4} {:>9.4} {:>9.4}\n",
                shape.sleeper[0][i], shape.sleeper[1][i], shape.sleeper[2][i], shape.sleeper[3][i]
            );
        }
        let title = match family.motion {
            Motion::Single => stem_of(&a.common.scenario),
            motion => format!("{} {}", stem_of(&a.common.scenario), motion.as_str()),
        };
        figures.push((
            report::wave_figure(&shape, &title),
            format!(
                "{}_wave_{}hz{}",
                stem_of(&a.common.scenario),
                a.frequency,
                family_suffix(family.motion)
            ),
        ));
        shapes.push((family.motion, shape));
    }
    finish(
        &a.common.output,
        track_report::wave_json(&shapes),
        table,
        figures,
    )
}

pub fn pad_study(a: PadStudyArgs) -> CliResult {
    let (variable, values, option) = match (&a.pad_stiffness, &a.temperature, &a.preload) {
        (None, None, None) => (
            PadVariable::Stiffness,
            vec![2.6e8, 5.2e8, 1.04e9, 2.08e9],
            "--pad-stiffness",
        ),
        (Some(v), None, None) => (PadVariable::Stiffness, v.clone(), "--pad-stiffness"),
        (None, Some(v), None) => (PadVariable::Temperature, v.clone(), "--temperature"),
        (None, None, Some(v)) => (PadVariable::Preload, v.clone(), "--preload"),
        _ => {
            return Err(Failure::input(
                "give one of --pad-stiffness, --temperature and --preload: a pad study varies \
                 one pad property at a time",
            ))
        }
    };
    if values.is_empty() {
        return Err(Failure::input(format!(
            "`{option}` needs at least one value [{}]",
            variable.unit()
        )));
    }
    // The study's own preload list replaces the scenario's value; otherwise the pad needs one.
    let preload = (variable == PadVariable::Preload).then_some(values[0]);
    let (scenario, _) = load(&a.common, preload)?;
    let load = a.rail.load(&TrackReceptance::new(&scenario.track)?)?;
    let force_x = a.at.metres(scenario.track.sleeper_spacing())?;
    let grid = floquet::frequency_grid(a.from, a.to, a.step)
        .map_err(|e| e.renamed(super::FREQUENCY_FLAGS))?;
    let study = floquet::pad_study_of(&scenario.track, variable, &values, &grid, force_x, load)
        .map_err(|e| rename_key(e, variable.scenario_key(), option))?;
    for &v in &values {
        if let Ok(track) = variable.apply(&scenario.track, v) {
            warn_shift(&track.pad, lowest(a.from, a.step), a.to);
        }
    }
    let loaded = match scenario.track.rails {
        Rails::One => String::new(),
        Rails::Two => format!(", force {}", load.phrase()),
    };
    let name = format!("{}{loaded}", stem_of(&a.common.scenario));
    let stem = stem_of(&a.common.scenario);
    let mut figures = vec![(
        report::pad_study_figure_of(&study, &name),
        format!(
            "{stem}_pad_study{}",
            match variable {
                PadVariable::Stiffness => "",
                PadVariable::Temperature => "_temperature",
                PadVariable::Preload => "_preload",
            }
        ),
    )];
    if variable != PadVariable::Stiffness {
        figures.push((
            report::pad_study_edges_figure(&study, &name),
            format!("{stem}_pad_study_{}_band_edges", variable.key()),
        ));
    }
    let mut json = report::pad_study_json(&study);
    if scenario.track.rails == Rails::Two {
        json["rail_load"] = serde_json::json!(load.as_str());
    }
    finish(
        &a.common.output,
        json,
        report::pad_study_table(&study),
        figures,
    )
}

/// Renames the key of a library error to the command-line option that carried it.
fn rename_key(e: trackdyn::Error, from: &str, to: &str) -> trackdyn::Error {
    match e {
        trackdyn::Error::InvalidParameter {
            key,
            value,
            allowed,
            line,
        } if key == from => trackdyn::Error::InvalidParameter {
            key: to.to_string(),
            value,
            allowed,
            line,
        },
        other => other,
    }
}
