//! `trackdyn decay-rate SCENARIO | RESULT.h5`: the track decay rate (EN 15461) of the infinite
//! track from its Floquet transfer receptances, or of a simulated hammer test from a run whose
//! probes stand at the standard's positions, beside the least attenuated Floquet wave's decay
//! and the ISO 3095 lower limits.

use std::io::Read;
use std::path::{Path, PathBuf};

use clap::Args;

use super::floquet::{finish, OutputOptions, RailOption};
use super::{CliResult, Failure};
use trackdyn::decay_rate::{self, DecayRates};
use trackdyn::fe::loads::LoadRail;
use trackdyn::floquet::{self, decay::track_decay, RailLoad, TrackReceptance};
use trackdyn::output::{decay_report, hdf5};
use trackdyn::scenario::Scenario;
use trackdyn::track::Rails;

/// Default lowest frequency [Hz]: below the 63 Hz band, and above where a 0.5 s record resolves
/// a band with enough lines.
const DEFAULT_FROM_HZ: f64 = 50.0;
/// Default highest frequency of the Floquet rate [Hz]: above the 5 kHz band (4467-5623 Hz).
const DEFAULT_TO_HZ: f64 = 5700.0;

/// Fewest narrowband lines a one-third-octave band is formed from.
const MIN_LINES_PER_BAND: usize = 5;

#[derive(Debug, Args)]
pub struct DecayArgs {
    /// Scenario file (TOML) of the track, or the result file (HDF5) of a hammer run whose
    /// probes stand at the EN 15461 positions (e.g. scenarios/decay_rate_hammer.toml).
    pub input: PathBuf,
    /// Lowest frequency [Hz] (default 50).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Highest frequency [Hz] (default 5700, above the 5 kHz band; a result file: the top of
    /// the blow's usable band).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Frequency step [Hz] (default 1; a result file has the lines of its FFT).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// One-third-octave bands (energy of the accelerance over each band's lines) instead of
    /// narrowband lines.
    #[arg(long)]
    pub third_octave: bool,
    #[command(flatten)]
    pub rail: RailOption,
    #[command(flatten)]
    pub output: OutputOptions,
}

/// True when the file starts with the HDF5 signature.
fn is_hdf5(path: &Path) -> bool {
    let mut head = [0u8; 8];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map(|_| head == *b"\x89HDF\r\n\x1a\n")
        .unwrap_or(false)
}

pub fn execute(a: DecayArgs) -> CliResult {
    if is_hdf5(&a.input) {
        from_run(a)
    } else {
        from_scenario(a)
    }
}

/// Rates from `responses` at `frequency_hz`, narrowband or in bands; warns about bands left
/// out for want of lines.
fn rates(
    warn: bool,
    third_octave: bool,
    frequency_hz: &[f64],
    distances: &[f64],
    responses: &[Vec<trackdyn::C64>],
) -> Result<DecayRates, Failure> {
    if !third_octave {
        return Ok(decay_rate::narrowband(frequency_hz, distances, responses)?);
    }
    let r = decay_rate::third_octave(frequency_hz, distances, responses, MIN_LINES_PER_BAND)?;
    let (first, last) = (frequency_hz[0], frequency_hz[frequency_hz.len() - 1]);
    let formed = r.bands.as_ref().map_or(0, |b| b.len());
    let whole = decay_rate::third_octave_bands(first, last);
    if warn && formed < whole.len() {
        let left_out: Vec<String> = whole
            .iter()
            .filter(|b| {
                !r.frequency_hz
                    .iter()
                    .any(|f| (f / b.nominal_hz - 1.0).abs() < 1e-9)
            })
            .map(|b| format!("{}", b.nominal_hz))
            .collect();
        eprintln!(
            "warning: the bands {} Hz hold fewer than {MIN_LINES_PER_BAND} frequency lines and \
             are left out; refine the step to include them",
            left_out.join(", ")
        );
    }
    Ok(r)
}

fn wave_values(rates: &DecayRates, frequency_hz: &[f64], wave: &[f64]) -> Vec<f64> {
    match &rates.bands {
        Some(bands) => decay_rate::band_means(frequency_hz, wave, bands),
        None => wave.to_vec(),
    }
}

fn from_scenario(a: DecayArgs) -> CliResult {
    let scenario = Scenario::from_file(&a.input)?;
    super::print_scenario_warnings(&scenario);
    scenario.require_periodic()?;
    a.output.check_writable()?;
    let receptance = TrackReceptance::new(&scenario.track)?;
    let load = a.rail.load(&receptance)?;
    let grid = floquet::frequency_grid(
        a.from.unwrap_or(DEFAULT_FROM_HZ),
        a.to.unwrap_or(DEFAULT_TO_HZ),
        a.step.unwrap_or(1.0),
    )
    .map_err(|e| e.renamed(super::FREQUENCY_FLAGS))?;
    let decay = track_decay(&scenario.track, &grid, load)?;
    let r = rates(
        true,
        a.third_octave,
        &grid,
        &decay.distances,
        &decay.responses,
    )?;
    let wave = wave_values(&r, &grid, &decay.wave_decay_db_per_m);
    let stem = stem_of(&a.input);
    let rail_load = (scenario.track.rails == Rails::Two).then_some(load);
    let summary = decay_report::Summary {
        source: "floquet",
        excitation_x: decay.excitation_x,
        distances: &decay.distances,
        rail_load,
        rates: &r,
        wave_decay_db_per_m: &wave,
        floquet_decay_rate_db_per_m: None,
    };
    let title = match rail_load {
        Some(l) => format!("{stem}: track decay rate, force {}", l.phrase()),
        None => format!("{stem}: track decay rate"),
    };
    finish(
        &a.output,
        decay_report::json(&summary),
        decay_report::table(&summary),
        vec![(
            decay_report::figure(&summary, &title),
            format!(
                "{stem}_decay_rate{}",
                if a.third_octave { "_third_octave" } else { "" }
            ),
        )],
    )
}

fn from_run(a: DecayArgs) -> CliResult {
    if a.rail.rail.is_some() {
        return Err(Failure::input(
            "invalid option `--rail` with a result file: the run's load is on the rail its \
             scenario put it on",
        ));
    }
    if let Some(step) = a.step {
        return Err(Failure::input(format!(
            "invalid value for `--step`: {step} (a result file has the frequency lines of its \
             FFT; give --from and --to only)"
        )));
    }
    a.output.check_writable()?;
    let data = hdf5::read_probes(&a.input)?;
    if data.load.force.columns != 1 {
        return Err(Failure::input(format!(
            "{}: the run has {} loads; a decay rate needs exactly one (the hammer)",
            a.input.display(),
            data.load.force.columns
        )));
    }
    let position = data.load.position.column(0);
    if position.iter().any(|p| (p - position[0]).abs() > 1e-9) {
        return Err(Failure::input(format!(
            "{}: the load moves; a decay rate needs a stationary blow (an impulse)",
            a.input.display()
        )));
    }
    if data.time.len() < 2 {
        return Err(Failure::input(
            "the result file has fewer than two time rows",
        ));
    }
    let dt = data.time[1] - data.time[0];
    if data
        .time
        .windows(2)
        .any(|w| ((w[1] - w[0]) - dt).abs() > 1e-9 * dt)
    {
        return Err(Failure::input(
            "the result file's time rows are not uniformly spaced",
        ));
    }
    let scenario = Scenario::from_str(&data.scenario, &a.input)?;
    // On two rails the rate is the loaded rail's: the rail the blow is on (`[[load]] rail`;
    // "both": the same force on each rail, whose rails move alike, the left one is read).
    let loaded_rail = (scenario.track.rails == Rails::Two).then(|| {
        scenario
            .run
            .as_ref()
            .and_then(|run| run.loads.first().map(|l| l.rail))
            .unwrap_or_default()
    });
    let (rail_table, floquet_load) = match loaded_rail {
        Some(LoadRail::Right) => match &data.probes.right {
            Some(right) => (&right.rail_displacement, RailLoad::Left),
            None => {
                return Err(Failure::input(format!(
                    "{}: a two-rail run without the right rail's histories",
                    a.input.display()
                )))
            }
        },
        // The right rail's response to a force on it is the left rail's to a force on the
        // left (the track is symmetric): the Floquet reference is RailLoad::Left.
        Some(LoadRail::Left) => (&data.probes.rail_displacement, RailLoad::Left),
        Some(LoadRail::Both) | None => (&data.probes.rail_displacement, RailLoad::Both),
    };
    let spacing = scenario.track.sleeper_spacing();
    let load_x = position[0];
    if !decay_rate::is_mid_span(load_x, spacing) {
        eprintln!(
            "warning: the blow at x = {load_x} m is not at mid-span, where EN 15461 puts the \
             accelerometer: the rate is that of this point"
        );
    }
    let rail: Vec<Vec<f64>> = (0..data.probes.x.len())
        .map(|i| rail_table.column(i))
        .collect();
    let hammer = decay_rate::hammer_responses(
        dt,
        &data.load.force.column(0),
        load_x,
        &data.probes.x,
        &rail,
        spacing,
    )?;
    let from = a.from.unwrap_or(DEFAULT_FROM_HZ);
    let to = a.to.unwrap_or(hammer.usable_band_hz[1]);
    if !(from.is_finite() && from >= 0.0) {
        return Err(Failure::input(format!(
            "invalid value for `--from`: {from} (must be a finite frequency >= 0 [Hz])"
        )));
    }
    if !(to.is_finite() && to > from) {
        return Err(Failure::input(format!(
            "invalid value for `--to`: {to} (must be a finite frequency above --from)"
        )));
    }
    if to > hammer.usable_band_hz[1] {
        return Err(Failure::input(format!(
            "invalid value for `--to`: {to} (above the blow's usable band, which ends at {:.1} Hz)",
            hammer.usable_band_hz[1]
        )));
    }
    let keep: Vec<usize> = (0..hammer.frequency_hz.len())
        .filter(|&k| (from..=to).contains(&hammer.frequency_hz[k]) && hammer.frequency_hz[k] > 0.0)
        .collect();
    if keep.is_empty() {
        return Err(Failure::input(format!(
            "no frequency line of the run lies in {from}-{to} Hz"
        )));
    }
    let lines: Vec<f64> = keep.iter().map(|&k| hammer.frequency_hz[k]).collect();
    let responses: Vec<Vec<trackdyn::C64>> = hammer
        .responses
        .iter()
        .map(|r| keep.iter().map(|&k| r[k]).collect())
        .collect();
    let r = rates(true, a.third_octave, &lines, &hammer.distances, &responses)?;
    // The same processing of the infinite track's receptances at the same lines.
    let floquet = track_decay(&scenario.track, &lines, floquet_load)?;
    let floquet_rates = rates(
        false,
        a.third_octave,
        &lines,
        &floquet.distances,
        &floquet.responses,
    )?;
    let wave = wave_values(&r, &lines, &floquet.wave_decay_db_per_m);
    let summary = decay_report::Summary {
        source: "time-domain",
        excitation_x: load_x,
        distances: &hammer.distances,
        rail_load: None,
        rates: &r,
        wave_decay_db_per_m: &wave,
        floquet_decay_rate_db_per_m: Some(&floquet_rates.decay_rate_db_per_m),
    };
    let mut json = decay_report::json(&summary);
    json["usable_band_hz"] = serde_json::json!(hammer.usable_band_hz);
    json["tail_ratio"] = serde_json::json!(hammer.tail_ratio);
    json["probes_mirrored"] = serde_json::json!(hammer.mirrored);
    let mut table = decay_report::table(&summary);
    let mut title = String::from("track decay rate of the hammer run");
    if let Some(rail) = loaded_rail {
        json["loaded_rail"] = serde_json::json!(rail.as_str());
        let what = match rail {
            LoadRail::Both => "the same blow on both rails; the left rail's response (both \
                               rails move alike)"
                .to_string(),
            r => format!(
                "the blow on the {} rail; the {} (loaded) rail's response",
                r.as_str(),
                r.as_str()
            ),
        };
        table += &format!("(two rails: {what})\n");
        title += &format!(", {} rail", rail.as_str());
        if rail == LoadRail::Both {
            title += "s";
        }
    }
    let stem = stem_of(&a.input);
    finish(
        &a.output,
        json,
        table,
        vec![(
            decay_report::figure(&summary, &format!("{stem}: {title}")),
            format!(
                "{stem}_decay_rate{}",
                if a.third_octave { "_third_octave" } else { "" }
            ),
        )],
    )
}

fn stem_of(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "track".into())
}
