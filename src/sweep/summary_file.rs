//! The summary files of a sweep, `summary.csv` and `summary.h5`, written atomically.
//!
//! `summary.csv`: a header line `run,KEY,...,METRIC,...` (key paths and metrics named exactly
//! as in the sweep file), then one line per complete run. Numbers are written in the shortest
//! form that reads back to the same double, strings as quoted CSV fields.
//!
//! `summary.h5`:
//!
//! | path | type | meaning |
//! | --- | --- | --- |
//! | `/run` | u64, rows | run number of each row |
//! | `/parameters/KEY` | f64 (numbers) or UTF-8 strings, rows | value of each varied key path |
//! | `/metrics/METRIC` | f64, rows | value of each metric, attributes `units`, `description` |
//!
//! Root attributes: `program`, `program_version`, `sweep_id`, `sweep` (the sweep file's text),
//! `command`, `runs` (number of runs of the sweep), `columns` (the CSV header line).

use std::path::Path;
use std::str::FromStr;

use hdf5::types::VarLenUnicode;
use hdf5::File;
use toml::Value;

use crate::error::{Error, Result};
use crate::output::atomic;
use crate::output::hdf5::PROGRAM;
use crate::output::hdf5_attrs::{string_attr, write_scalar_attr};
use crate::sweep::summary::Summary;

/// A number in the shortest form that reads back to the same double (plain for moderate
/// magnitudes, else scientific).
pub fn format_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e16).contains(&a) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A parameter value in a CSV field.
fn value_field(v: &Value) -> String {
    match v {
        Value::Float(x) => format_number(*x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::String(s) => csv_field(s),
        other => csv_field(&other.to_string()),
    }
}

/// The header line (without newline).
pub fn header(summary: &Summary) -> String {
    std::iter::once("run".to_string())
        .chain(summary.parameters.iter().map(|p| csv_field(&p.key)))
        .chain(summary.metrics.iter().map(|m| csv_field(&m.name)))
        .collect::<Vec<_>>()
        .join(",")
}

/// The text of `summary.csv`.
pub fn csv_text(summary: &Summary) -> String {
    let mut s = header(summary);
    s.push('\n');
    for (row, run) in summary.runs.iter().enumerate() {
        s += &run.to_string();
        for p in &summary.parameters {
            s.push(',');
            s += &value_field(&p.values[row]);
        }
        for m in &summary.metrics {
            s.push(',');
            s += &format_number(m.values[row]);
        }
        s.push('\n');
    }
    s
}

/// Writes `summary.csv` (replacing the file of an earlier collection of the same folder).
pub fn write_csv(path: &Path, summary: &Summary) -> Result<()> {
    atomic::write_bytes(path, true, csv_text(summary).as_bytes())
}

fn h5(context: &str) -> impl Fn(hdf5::Error) -> Error + '_ {
    move |e| Error::Output(format!("HDF5: {context}: {e}"))
}

/// Writes `summary.h5` (layout in the module docs; replacing an earlier one).
pub fn write_hdf5(path: &Path, summary: &Summary) -> Result<()> {
    atomic::write_with(path, true, |tmp| {
        let file = File::create_excl(tmp).map_err(h5("create"))?;
        string_attr(&file, "program", PROGRAM)?;
        string_attr(&file, "program_version", env!("CARGO_PKG_VERSION"))?;
        string_attr(&file, "sweep_id", &summary.sweep_id)?;
        string_attr(&file, "sweep", &summary.sweep_text)?;
        string_attr(&file, "command", &summary.command)?;
        string_attr(&file, "columns", &header(summary))?;
        write_scalar_attr(&file, "runs", &(summary.run_count as u64))?;
        let runs: Vec<u64> = summary.runs.iter().map(|&r| r as u64).collect();
        let set = file
            .new_dataset_builder()
            .with_data(&runs)
            .create("run")
            .map_err(h5("run"))?;
        string_attr(&set, "description", "run number (0-based) of each row")?;
        let parameters = file.create_group("parameters").map_err(h5("parameters"))?;
        for p in &summary.parameters {
            let numbers: Option<Vec<f64>> = p
                .values
                .iter()
                .map(|v| match v {
                    Value::Float(x) => Some(*x),
                    Value::Integer(i) => Some(*i as f64),
                    _ => None,
                })
                .collect();
            let set = match numbers {
                Some(n) => parameters
                    .new_dataset_builder()
                    .with_data(&n)
                    .create(p.key.as_str())
                    .map_err(h5(&p.key))?,
                None => {
                    let texts = p
                        .values
                        .iter()
                        .map(|v| {
                            let t = match v {
                                Value::String(s) => s.clone(),
                                other => other.to_string(),
                            };
                            VarLenUnicode::from_str(&t)
                                .map_err(|e| Error::Output(format!("HDF5: {}: {e}", p.key)))
                        })
                        .collect::<Result<Vec<_>>>()?;
                    parameters
                        .new_dataset_builder()
                        .with_data(&texts)
                        .create(p.key.as_str())
                        .map_err(h5(&p.key))?
                }
            };
            string_attr(
                &set,
                "description",
                "value of this scenario key path in each run, in the unit of the scenario key",
            )?;
        }
        let metrics = file.create_group("metrics").map_err(h5("metrics"))?;
        for m in &summary.metrics {
            let set = metrics
                .new_dataset_builder()
                .with_data(&m.values)
                .create(m.name.as_str())
                .map_err(h5(&m.name))?;
            string_attr(&set, "units", &m.unit)?;
            string_attr(&set, "description", &m.description)?;
        }
        file.close().map_err(h5("close"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_to_the_same_double() {
        for v in [
            0.0,
            2.6e8,
            1.0 / 3.0,
            -4.2e-9,
            6.5e7 * 128f64.powf(3.0 / 7.0),
            22.2222222,
            1e16,
            123456789012345.67,
        ] {
            let s = format_number(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
        assert_eq!(format_number(2.6e8), "260000000");
        assert_eq!(format_number(4.2e-9), "4.2e-9");
    }
}
