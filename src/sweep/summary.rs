//! The summary of a sweep: one row per complete run, a column per varied key path and per
//! metric, built from the result files in the sweep folder (the same way for a local sweep and
//! for the merge of a job array's shards).

use toml::Value;

use super::folder::{read_result_json, Folder, RunState};
use super::metrics::RunResults;
use super::{Command, Sweep};
use crate::error::{Error, Result};
use crate::C64;

/// One metric column.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricColumn {
    /// The metric's name, as in the sweep file.
    pub name: String,
    /// Unit of the values.
    pub unit: String,
    /// What it is.
    pub description: String,
    /// One value per row.
    pub values: Vec<f64>,
}

/// One varied key path's column.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterColumn {
    /// The key path, as in the sweep file.
    pub key: String,
    /// One value per row (as in the run's scenario).
    pub values: Vec<Value>,
}

/// The summary table of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The sweep's id.
    pub sweep_id: String,
    /// The sweep file's text.
    pub sweep_text: String,
    /// The command of its runs.
    pub command: String,
    /// Number of runs of the sweep (rows are the complete ones).
    pub run_count: usize,
    /// The run number of each row, ascending.
    pub runs: Vec<usize>,
    /// The varied key paths, in the sweep file's order.
    pub parameters: Vec<ParameterColumn>,
    /// The metrics, in the sweep file's order.
    pub metrics: Vec<MetricColumn>,
}

/// A summary with what it lacks.
#[derive(Debug, Clone, PartialEq)]
pub struct Collected {
    /// The complete runs.
    pub summary: Summary,
    /// Runs with no result and no failure note.
    pub missing: Vec<usize>,
    /// Runs that failed, with their message.
    pub failed: Vec<(usize, String)>,
}

impl Collected {
    /// True when every run of the sweep is in the summary.
    pub fn is_complete(&self) -> bool {
        self.missing.is_empty() && self.failed.is_empty()
    }
}

/// Reads every result file of `folder` and computes the metrics of each complete run.
pub fn collect(sweep: &Sweep, folder: &Folder) -> Result<Collected> {
    folder.check_foreign_runs(sweep)?;
    let spec = &sweep.spec;
    let mut summary = Summary {
        sweep_id: sweep.id.clone(),
        sweep_text: sweep.text.clone(),
        command: spec.command.name().to_string(),
        run_count: sweep.runs.len(),
        runs: Vec::new(),
        parameters: spec
            .parameters
            .iter()
            .map(|p| ParameterColumn {
                key: p.key.text.clone(),
                values: Vec::new(),
            })
            .collect(),
        metrics: spec
            .metrics
            .iter()
            .map(|m| MetricColumn {
                name: m.name.clone(),
                unit: m.unit.to_string(),
                description: m.description.clone(),
                values: Vec::new(),
            })
            .collect(),
    };
    let mut missing = Vec::new();
    let mut failed = Vec::new();
    for variant in &sweep.runs {
        let run = variant.run;
        match folder.state(sweep, run)? {
            RunState::Missing => missing.push(run),
            RunState::Failed(m) => failed.push((run, m)),
            RunState::Complete => {
                let values = metric_values(sweep, folder, run)?;
                summary.runs.push(run);
                for (column, v) in summary.parameters.iter_mut().zip(&variant.values) {
                    column.values.push(v.clone());
                }
                for (column, v) in summary.metrics.iter_mut().zip(values) {
                    column.values.push(v);
                }
            }
        }
    }
    Ok(Collected {
        summary,
        missing,
        failed,
    })
}

/// The metrics of complete run `run`, from its result file.
fn metric_values(sweep: &Sweep, folder: &Folder, run: usize) -> Result<Vec<f64>> {
    let file = folder.result_file(run);
    let in_file = |e: Error| Error::InFile {
        path: file.clone(),
        source: Box::new(e),
    };
    match &sweep.spec.command {
        Command::Run => {
            let results = RunResults::read(&file, &sweep.spec.metrics)?;
            sweep
                .spec
                .metrics
                .iter()
                .map(|m| m.of_run(&results).map_err(in_file))
                .collect()
        }
        Command::Receptance(_) => {
            let json = read_result_json(&file)?;
            let r = &json["result"];
            let numbers = |v: &serde_json::Value, what: &str| -> Result<Vec<f64>> {
                v.as_array()
                    .and_then(|a| a.iter().map(|x| x.as_f64()).collect::<Option<Vec<f64>>>())
                    .ok_or_else(|| {
                        in_file(Error::Output(format!(
                            "not a receptance result: `{what}` is not a list of numbers"
                        )))
                    })
            };
            let complex = |name: &str| -> Result<Vec<C64>> {
                let re = numbers(&r[name]["re"], &format!("result.{name}.re"))?;
                let im = numbers(&r[name]["im"], &format!("result.{name}.im"))?;
                Ok(re
                    .into_iter()
                    .zip(im)
                    .map(|(a, b)| C64::new(a, b))
                    .collect())
            };
            let frequencies = numbers(&r["frequency_hz"], "result.frequency_hz")?;
            let rail = complex("rail")?;
            let sleeper = complex("sleeper")?;
            if rail.len() != frequencies.len() || sleeper.len() != frequencies.len() {
                return Err(in_file(Error::Output(
                    "not a receptance result: lists of different lengths".into(),
                )));
            }
            sweep
                .spec
                .metrics
                .iter()
                .map(|m| {
                    m.of_receptance(&frequencies, &rail, &sleeper)
                        .map_err(in_file)
                })
                .collect()
        }
    }
}
