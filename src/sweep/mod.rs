//! Parameter sweeps: a sweep file expanded into runs of one base scenario, run on every core
//! (or as shards of a Slurm job array) and collected into a summary of metrics.
//!
//! - [`spec`]: the sweep file (`[sweep]`: base, command, metrics, combine, `[sweep.set]`,
//!   `[sweep.parameters]` with lists, ranges, log ranges and lognormal samples);
//! - [`Sweep`]: the sweep file with its base scenario, every run's scenario text written by
//!   changing the base's TOML document at the key paths
//!   ([`crate::scenario::keypath`]) and each checked as a scenario before anything runs;
//! - [`folder`]: the output folder (manifest `sweep.json`, one result file per run under
//!   `runs/`, which runs are complete, failed or missing, resumption);
//! - [`execute`]: running runs in parallel (rayon, one run per worker; the numbers do not
//!   depend on the thread count) through the same library functions as `trackdyn run` and
//!   `trackdyn receptance`;
//! - [`metrics`] and [`summary`]: one row per run, one column per varied key path and metric;
//! - [`slurm`]: sbatch scripts of a job array and of the merge job that follows it.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use toml::{Table, Value};

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::warning::Warning;

pub mod execute;
pub mod folder;
pub mod metrics;
pub mod plots;
pub mod slurm;
pub mod spec;
pub mod summary;
pub mod summary_file;

pub use spec::{Combine, Command, SweepSpec};

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Its index, 0-based (the summary's `run` column).
    pub run: usize,
    /// The values of the varied key paths, in the order of [`SweepSpec::parameters`].
    pub values: Vec<Value>,
    /// The scenario text of this run (the base with `[sweep.set]` and the values applied).
    pub text: String,
    /// What is legal but unwise in this run (as `trackdyn run` would warn; the result file
    /// records them too).
    pub warnings: Vec<Warning>,
}

/// A sweep file with its base scenario, expanded into runs, every run checked.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// Its `[sweep]` table.
    pub spec: SweepSpec,
    /// The base scenario file (`base` relative to the sweep file).
    pub base_path: PathBuf,
    /// Its text.
    pub base_text: String,
    /// The runs, in order.
    pub runs: Vec<Variant>,
    /// Identity of the sweep: a hash of the command, its options and every run's scenario
    /// text (16 hex digits). Two sweeps with the same id run the same computations.
    pub id: String,
}

impl Sweep {
    /// Reads a sweep file and its base scenario, expands and checks every run.
    pub fn from_file(path: &Path) -> Result<Sweep> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: format!("cannot read the sweep file: {e}"),
        })?;
        let spec = SweepSpec::parse(&text, path)?;
        let base_path = path
            .parent()
            .unwrap_or_else(|| Path::new(""))
            .join(&spec.base);
        let base_text = std::fs::read_to_string(&base_path).map_err(|e| Error::InFile {
            path: path.to_path_buf(),
            source: Box::new(Error::invalid(
                "sweep.base",
                format!("\"{}\"", spec.base),
                &format!(
                    "cannot read the base scenario {} (the path is relative to the sweep \
                     file): {e}",
                    base_path.display()
                ),
            )),
        })?;
        Self::from_texts(path, &text, &base_path, &base_text)
    }

    /// As [`Sweep::from_file`], from the texts of the sweep file and its base (a sweep folder's
    /// manifest keeps both, so that a merge does not depend on the files).
    pub fn from_texts(path: &Path, text: &str, base_path: &Path, base_text: &str) -> Result<Sweep> {
        let spec = SweepSpec::parse(text, path)?;
        let base: Table = base_text
            .parse()
            .map_err(|e: toml::de::Error| Error::Parse {
                path: base_path.to_path_buf(),
                message: e.to_string().trim_end().to_string(),
            })?;
        let count = spec.run_count();
        let checked: Vec<Result<Variant>> = (0..count)
            .into_par_iter()
            .map(|run| variant(&spec, &base, base_path, run))
            .collect();
        // The first failing run in order, whatever the thread count.
        let runs = checked.into_iter().collect::<Result<Vec<_>>>()?;
        let id = identity(&spec.command, &runs);
        Ok(Sweep {
            path: path.to_path_buf(),
            text: text.to_string(),
            spec,
            base_path: base_path.to_path_buf(),
            base_text: base_text.to_string(),
            runs,
            id,
        })
    }

    /// The varied values of run `run` as `key = value, ...` (for messages).
    pub fn describe(&self, run: usize) -> String {
        describe(&self.spec, &self.runs[run].values)
    }

    /// The distinct warnings of `runs`, each with the runs it concerns, in order of first
    /// appearance.
    pub fn warnings(&self, runs: &[usize]) -> Vec<(String, Vec<usize>)> {
        let mut out: Vec<(String, Vec<usize>)> = Vec::new();
        for &run in runs {
            for w in &self.runs[run].warnings {
                let w = w.to_string();
                match out.iter_mut().find(|(text, _)| *text == w) {
                    Some((_, list)) => list.push(run),
                    None => out.push((w, vec![run])),
                }
            }
        }
        out
    }

    /// The scenario of run `run`, parsed (it was checked when the sweep was built).
    pub fn scenario(&self, run: usize) -> Result<Scenario> {
        Scenario::from_str(&self.runs[run].text, &self.base_path)
    }
}

fn describe(spec: &SweepSpec, values: &[Value]) -> String {
    spec.parameters
        .iter()
        .zip(values)
        .map(|(p, v)| format!("{} = {v}", p.key))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Writes and checks the scenario of run `run`.
fn variant(spec: &SweepSpec, base: &Table, base_path: &Path, run: usize) -> Result<Variant> {
    let values: Vec<Value> = spec.values_of(run).into_iter().cloned().collect();
    let wrap = |e: Error| Error::Variant {
        run,
        values: describe(spec, &values),
        source: Box::new(e),
    };
    let mut doc = base.clone();
    for (key, value) in &spec.set {
        key.set(&mut doc, value.clone()).map_err(wrap)?;
    }
    for (p, value) in spec.parameters.iter().zip(&values) {
        p.key.set(&mut doc, value.clone()).map_err(wrap)?;
    }
    let text = toml::to_string(&doc).map_err(|e| {
        wrap(Error::Output(format!(
            "cannot write the run's scenario: {e}"
        )))
    })?;
    let scenario = Scenario::from_str(&text, base_path).map_err(wrap)?;
    check_command(spec, &scenario).map_err(wrap)?;
    let warnings = scenario
        .run
        .as_ref()
        .map_or_else(|| scenario.warnings.clone(), |r| r.warnings.clone());
    Ok(Variant {
        run,
        values,
        text,
        warnings,
    })
}

/// Checks that the command and the metrics apply to the scenario of a run.
fn check_command(spec: &SweepSpec, scenario: &Scenario) -> Result<()> {
    match &spec.command {
        Command::Run => {
            let run = scenario
                .run
                .as_ref()
                .ok_or_else(|| Error::MissingParameter {
                    key: "time".into(),
                    allowed:
                        "command = \"run\" needs a run scenario (with [time], [mesh], [[load]] \
                          and [output]); the base has no [time] table"
                            .into(),
                })?;
            for m in &spec.metrics {
                m.check_run(run)?;
            }
        }
        Command::Receptance(options) => {
            // The options checked as the run will use them, at one frequency.
            scenario.require_periodic()?;
            execute::receptance(&scenario.track, options, &options.frequencies_hz[..1])?;
            for m in &spec.metrics {
                m.frequency_index(&options.frequencies_hz)?;
            }
        }
    }
    Ok(())
}

/// FNV-1a (64 bit) of the command and the runs' scenario texts: a stable identity, the same
/// on every machine and build.
fn identity(command: &Command, runs: &[Variant]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for b in bytes {
            hash ^= u64::from(*b);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(b"trackdyn sweep 1\n");
    eat(command.canonical().as_bytes());
    for r in runs {
        eat(b"\n\0");
        eat(r.text.as_bytes());
    }
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> String {
        std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/moving_load_80kmh.toml"),
        )
        .unwrap()
    }

    fn sweep(parameters: &str) -> Result<Sweep> {
        let text = format!(
            "[sweep]\nbase = \"moving_load_80kmh.toml\"\ncommand = \"run\"\nmetrics = [\"max_pad_force\"]\n[sweep.set]\n\"time.duration\" = 0.1\n[sweep.parameters]\n{parameters}\n"
        );
        Sweep::from_texts(
            Path::new("s.toml"),
            &text,
            Path::new("moving_load_80kmh.toml"),
            &base(),
        )
    }

    #[test]
    fn each_run_is_the_base_with_its_values() {
        let s =
            sweep("\"pad.stiffness\" = [1.3e8, 5.2e8]\n\"load.0.speed\" = [10.0, 20.0]").unwrap();
        assert_eq!(s.runs.len(), 4);
        let sc = s.scenario(2).unwrap();
        assert_eq!(sc.track.pad.stiffness(0.0).re, 5.2e8);
        let run = sc.run.unwrap();
        assert_eq!(run.time.duration, 0.1);
        assert!(
            matches!(run.loads[0].kind, crate::fe::loads::LoadKind::Moving { speed, .. } if speed == 10.0)
        );
        assert_eq!(
            s.describe(3),
            "pad.stiffness = 520000000.0, load.0.speed = 20.0"
        );
        // The id depends on the runs, not on how they were written.
        let again =
            sweep("\"pad.stiffness\" = [1.3e8, 5.2e8]\n\"load[0].speed\" = [10.0, 20.0]").unwrap();
        assert_eq!(s.id, again.id);
        let other =
            sweep("\"pad.stiffness\" = [1.3e8, 5.2e8]\n\"load.0.speed\" = [10.0, 30.0]").unwrap();
        assert_ne!(s.id, other.id);
    }

    #[test]
    fn a_bad_value_names_the_run_and_the_key() {
        let e = sweep("\"pad.stiffness\" = [2.6e8, -1.0]").unwrap_err();
        assert!(e.is_input_error());
        let e = e.to_string();
        assert!(
            e.starts_with("run 1 of the sweep (pad.stiffness = -1.0)"),
            "{e}"
        );
        assert!(e.contains("pad.stiffness"), "{e}");
        let e = sweep("\"pad.stifness\" = [2.6e8]").unwrap_err().to_string();
        assert!(e.contains("run 0") && e.contains("stifness"), "{e}");
        let e = sweep("\"load.1.speed\" = [2.0]").unwrap_err().to_string();
        assert!(
            e.contains("`load.1.speed`") && e.contains("indices 0 to 0"),
            "{e}"
        );
    }
}
