//! `trackdyn fe-receptance SCENARIO --at X --from F --to F --step F [--response X]`: the
//! receptance of a run scenario's meshed track (finite, with its absorbing ends, its zones and
//! variation) by a direct frequency-domain solve, JSON as `trackdyn receptance`. Hanging
//! sleepers are a nonlinearity: this linear solve takes their ballast as absent (gap open).

use std::path::PathBuf;

use clap::Args;

use super::{CliResult, Failure};
use trackdyn::fe::{fe_receptance_sweep, TrackModel};
use trackdyn::floquet::{self, ReceptanceSweep};
use trackdyn::output::floquet_report as report;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::static_state::hanging_supports;

#[derive(Debug, Args)]
pub struct FeReceptanceArgs {
    /// Run scenario (TOML with [mesh]; its [time] and [[load]] are not used).
    pub scenario: PathBuf,
    /// Force position [m] (x = 0 is the middle sleeper).
    #[arg(long, value_name = "METRES", allow_negative_numbers = true)]
    pub at: f64,
    /// Response position on the rail [m]; default: the force position.
    #[arg(long, value_name = "METRES", allow_negative_numbers = true)]
    pub response: Option<f64>,
    #[command(flatten)]
    pub range: super::floquet::Range,
    #[command(flatten)]
    pub scale: super::floquet::ScaleOption,
    #[command(flatten)]
    pub output: super::floquet::OutputOptions,
}

pub fn execute(a: FeReceptanceArgs) -> CliResult {
    a.output.check_writable()?;
    let scenario = Scenario::from_file(&a.scenario)?;
    super::print_scenario_warnings(&scenario);
    let Some(spec) = &scenario.run else {
        return Err(Failure::input(format!(
            "{}: `fe-receptance` needs a run scenario ([mesh], [time], [[load]]): the meshed \
             finite track",
            a.scenario.display()
        )));
    };
    let grid = floquet::frequency_grid(a.range.from, a.range.to, a.range.step)
        .map_err(|e| e.renamed(super::FREQUENCY_FLAGS))?;
    let track = &scenario.track;
    let mesh = spec.mesh(track)?;
    let line = spec.support_line(track, &mesh)?;
    let mut model = TrackModel::with_support_line(track, mesh.clone(), spec.mesh.absorbing, &line)?;
    let hanging: Vec<(usize, f64)> = spec
        .hanging_sleeper_indices(&mesh)?
        .into_iter()
        .zip(spec.hanging_sleepers.iter().map(|h| h.gap))
        .collect();
    if !hanging.is_empty() {
        eprintln!(
            "warning: {} hanging sleeper(s): the linear frequency-domain solve takes their \
             ballast as absent (gap open); a closing contact is a time-domain effect",
            hanging.len()
        );
    }
    hanging_supports(&mut model, &hanging)?;
    let response = a.response.unwrap_or(a.at);
    let rename = |e: trackdyn::Error, from: &str, to: &str| match e {
        trackdyn::Error::InvalidParameter {
            key,
            value,
            allowed,
            line,
        } if key == from => trackdyn::Error::InvalidParameter {
            key: to.into(),
            value,
            allowed,
            line,
        },
        other => other,
    };
    let sleeper = mesh.nearest_sleeper(a.at);
    let sweep = fe_receptance_sweep(&model, &grid, a.at, response, sleeper)
        .map_err(|e| rename(e, "force position", "--at"))
        .map_err(|e| rename(e, "response position", "--response"))?;
    let sweep = ReceptanceSweep {
        frequency_hz: sweep.frequency_hz,
        rail: sweep.rail,
        sleeper: sweep.sleeper,
    };
    let stem = a
        .scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    let title = format!(
        "{stem} (finite element): force at x = {} m, rail at x = {response} m, sleeper at x = {} m",
        a.at,
        mesh.sleeper_x(sleeper)
    );
    let mut json = report::receptance_json(&sweep, a.at, response);
    json["sleeper_x_m"] = serde_json::json!(mesh.sleeper_x(sleeper));
    json["solver"] = serde_json::json!("finite element, direct frequency-domain solve");
    super::floquet::finish(
        &a.output,
        json,
        report::receptance_table(&sweep),
        vec![(
            report::receptance_figure(&sweep, &title, a.scale.scale()),
            format!("{stem}_fe_receptance"),
        )],
    )
}
