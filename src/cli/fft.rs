//! `trackdyn fft-receptance RESULT.h5 --probe X`: receptance from a time-domain run's force and
//! displacement histories (FFT), JSON as in `trackdyn receptance`.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::{CliResult, Failure};
use trackdyn::floquet::ReceptanceSweep;
use trackdyn::output::{floquet_report as report, hdf5};
use trackdyn::signal::{fft_receptance, FftOptions};

#[derive(Debug, Args)]
pub struct FftArgs {
    /// Result file (HDF5) of a run with one stationary load (an impulse).
    pub result: PathBuf,
    /// Probe position [m]: must be one of the run's probes.
    #[arg(long, value_name = "METRES", allow_negative_numbers = true)]
    pub probe: f64,
    /// Highest frequency to report [Hz] (default: the top of the usable band).
    #[arg(long, value_name = "HZ")]
    pub to: Option<f64>,
    /// Zero padding factor (interpolation only): 1, 2, 4, ...
    #[arg(long, default_value_t = 1)]
    pub padding: usize,
    #[command(flatten)]
    pub scale: super::floquet::ScaleOption,
    #[command(flatten)]
    pub output: super::floquet::OutputOptions,
}

pub fn execute(a: FftArgs) -> CliResult {
    a.output.check_writable()?;
    let data = hdf5::read_probes(&a.result)?;
    if data.load.force.columns != 1 {
        return Err(Failure::input(format!(
            "{}: the run has {} loads; a receptance needs exactly one",
            a.result.display(),
            data.load.force.columns
        )));
    }
    let position = data.load.position.column(0);
    if position.iter().any(|p| (p - position[0]).abs() > 1e-9) {
        return Err(Failure::input(format!(
            "{}: the load moves; a receptance needs a stationary load (an impulse)",
            a.result.display()
        )));
    }
    let Some(index) = data
        .probes
        .x
        .iter()
        .position(|x| (x - a.probe).abs() < 1e-9)
    else {
        return Err(Failure::input(format!(
            "invalid value for `--probe`: {} (the run's probes are at {:?} m)",
            a.probe, data.probes.x
        )));
    };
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
    let force = data.load.force.column(0);
    let rail = data.probes.rail_displacement.column(index);
    let sleeper = data.probes.sleeper_displacement.column(index);
    let options = FftOptions {
        padding: a.padding,
        ..FftOptions::default()
    };
    let r = fft_receptance(dt, &force, &[&rail, &sleeper], &options)?;
    let keep = r
        .frequency_hz
        .iter()
        .take_while(|f| a.to.map_or(true, |to| **f <= to))
        .count();
    let sweep = ReceptanceSweep {
        frequency_hz: r.frequency_hz[..keep].to_vec(),
        rail: r.receptance[0][..keep].to_vec(),
        sleeper: r.receptance[1][..keep].to_vec(),
    };
    let mut value = report::receptance_json(&sweep, position[0], a.probe);
    value["usable_band_hz"] = json!(r.usable_band_hz);
    value["frequency_step_hz"] = json!(r.frequency_step_hz);
    value["record_resolution_hz"] = json!(r.record_resolution_hz);
    value["tail_ratio"] = json!(r.tail_ratio);
    value["sleeper_x_m"] = json!(data.probes.sleeper_x[index]);
    let title = format!(
        "FFT receptance, load at x = {} m, probe at x = {} m",
        position[0], a.probe
    );
    let table = format!(
        "usable band 0-{:.1} Hz (force spectrum within 40 dB of its peak); frequency step {:.3} Hz, record resolution {:.3} Hz; tail {:.1e} of peak\n{}",
        r.usable_band_hz[1],
        r.frequency_step_hz,
        r.record_resolution_hz,
        r.tail_ratio,
        report::receptance_table(&sweep)
    );
    let figure = report::receptance_figure(&sweep, &title, a.scale.scale());
    // Named after the result file, as the run's own plots are.
    let stem = format!(
        "{}_fft_receptance",
        trackdyn::output::run_plots::plot_name(&a.result)
    );
    super::floquet::finish(&a.output, value, table, vec![(figure, stem)])
}
