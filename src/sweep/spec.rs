//! The sweep file: its `[sweep]` table parsed and checked, and the values of each varied key
//! path (lists, ranges, log ranges, lognormal samples).
//!
//! ```toml
//! [sweep]
//! base = "../moving_load_80kmh.toml"   # relative to the sweep file
//! command = "run"                      # or "receptance" with [sweep.options]
//! metrics = ["max_pad_force", "max_rail_displacement@0.3"]
//! combine = "product"                  # or "zip"; default "product"
//!
//! [sweep.set]                          # the same value in every run (optional)
//! "time.duration" = 0.55
//!
//! [sweep.parameters]                   # the varied key paths, in this order
//! "pad.stiffness" = [1.3e8, 2.6e8, 5.2e8, 1.04e9]
//! "load.0.speed" = { from = 20.0, to = 80.0, step = 20.0 }
//! "ballast.stiffness_per_length" = { from = 5e7, to = 5e8, count = 5, spacing = "log" }
//! "pad.damping" = { distribution = "lognormal", median = 6.3e4, cov = 0.2, samples = 50, seed = 1 }
//! ```

use std::path::Path;

use toml::{Table, Value};

use super::metrics::{Metric, MetricKind};
use crate::error::{Error, Result};
pub use crate::floquet::receptance::ForceAt;
use crate::floquet::RailLoad;
use crate::random;
use crate::scenario::keypath::KeyPath;

/// Most runs one sweep may have.
pub const MAX_RUNS: usize = 1_000_000;

/// How the parameters' values are combined into runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// Every combination; the first parameter varies slowest (nested loops in file order).
    Product,
    /// The i-th value of every parameter together; all lists have the same length.
    Zip,
}

impl Combine {
    /// `"product"` or `"zip"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Combine::Product => "product",
            Combine::Zip => "zip",
        }
    }
}

/// Options of a `receptance` sweep, as those of `trackdyn receptance`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceptanceOptions {
    /// The frequencies [Hz] (`from`, `to`, `step`).
    pub frequencies_hz: Vec<f64>,
    /// `from`, `to`, `step` as given [Hz].
    pub range: [f64; 3],
    /// Force position (`at`, default `"sleeper"`).
    pub at: ForceAt,
    /// Rail response position [m] (`response`; default the force position).
    pub response: Option<f64>,
    /// Index of the sleeper whose response is given (`sleeper`; default the nearest).
    pub sleeper: Option<i64>,
    /// Which rails carry the force (`rail = "left" | "both"`; default the track's: both on
    /// one rail, the left one on two rails).
    pub rail: Option<RailLoad>,
}

/// What each run of a sweep computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// A time-domain run (`trackdyn run`): one HDF5 result file per run.
    Run,
    /// The receptance of the infinite track (`trackdyn receptance`): one JSON file per run.
    Receptance(ReceptanceOptions),
}

impl Command {
    /// The command's name as written in the sweep file.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Run => "run",
            Command::Receptance(_) => "receptance",
        }
    }

    /// Which metrics apply.
    pub fn metric_kind(&self) -> MetricKind {
        match self {
            Command::Run => MetricKind::TimeDomain,
            Command::Receptance(_) => MetricKind::Receptance,
        }
    }

    /// Extension of the per-run result files.
    pub fn extension(&self) -> &'static str {
        match self {
            Command::Run => "h5",
            Command::Receptance(_) => "json",
        }
    }

    /// A canonical text of the command and its options (part of the sweep's identity).
    pub fn canonical(&self) -> String {
        match self {
            Command::Run => "run".into(),
            Command::Receptance(o) => format!(
                "receptance from={:?} to={:?} step={:?} at={:?} response={:?} sleeper={:?} rail={:?}",
                o.range[0], o.range[1], o.range[2], o.at, o.response, o.sleeper, o.rail
            ),
        }
    }
}

/// One varied key path and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The key path, named as in the sweep file (the summary's column name).
    pub key: KeyPath,
    /// Its values, in order.
    pub values: Vec<Value>,
}

/// A parsed and checked `[sweep]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// `base` as written (relative to the sweep file).
    pub base: String,
    /// The command.
    pub command: Command,
    /// The metrics, in order (the summary's columns).
    pub metrics: Vec<Metric>,
    /// `combine`.
    pub combine: Combine,
    /// `[sweep.set]`: key paths set to one value in every run.
    pub set: Vec<(KeyPath, Value)>,
    /// `[sweep.parameters]`, in file order.
    pub parameters: Vec<Parameter>,
}

impl SweepSpec {
    /// Number of runs.
    pub fn run_count(&self) -> usize {
        match self.combine {
            Combine::Product => self.parameters.iter().map(|p| p.values.len()).product(),
            Combine::Zip => self.parameters.first().map_or(0, |p| p.values.len()),
        }
    }

    /// The values of run `run` (one per parameter, in order).
    pub fn values_of(&self, run: usize) -> Vec<&Value> {
        match self.combine {
            Combine::Zip => self.parameters.iter().map(|p| &p.values[run]).collect(),
            Combine::Product => {
                let mut rest = run;
                let mut out = vec![&self.parameters[0].values[0]; self.parameters.len()];
                for (i, p) in self.parameters.iter().enumerate().rev() {
                    out[i] = &p.values[rest % p.values.len()];
                    rest /= p.values.len();
                }
                out
            }
        }
    }

    /// Parses the text of a sweep file (`path` for messages).
    pub fn parse(text: &str, path: &Path) -> Result<SweepSpec> {
        let in_file = |e: Error| Error::InFile {
            path: path.to_path_buf(),
            source: Box::new(crate::scenario::locate(e, text)),
        };
        let doc: Table = text.parse().map_err(|e: toml::de::Error| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Self::from_document(doc).map_err(in_file)
    }

    fn from_document(mut doc: Table) -> Result<SweepSpec> {
        let sweep = match doc.remove("sweep") {
            Some(Value::Table(t)) => t,
            Some(other) => return Err(Error::invalid("sweep", other, "must be a table [sweep]")),
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep".into(),
                    allowed: "a sweep file needs a [sweep] table with base, command, metrics \
                              and [sweep.parameters]"
                        .into(),
                })
            }
        };
        if let Some(key) = doc.keys().next() {
            return Err(Error::invalid(
                key,
                format!("[{key}]"),
                "unknown table: a sweep file has only the [sweep] table (with [sweep.set], \
                 [sweep.parameters] and, for frequency-domain commands, [sweep.options])",
            ));
        }
        let mut sweep = sweep;
        const KEYS: [&str; 7] = [
            "base",
            "command",
            "metrics",
            "combine",
            "options",
            "set",
            "parameters",
        ];
        if let Some(key) = sweep.keys().find(|k| !KEYS.contains(&k.as_str())) {
            return Err(Error::invalid(
                &format!("sweep.{key}"),
                format!("\"{key}\""),
                &format!("unknown key of [sweep]; allowed: {}", KEYS.join(", ")),
            ));
        }
        let base = match sweep.remove("base") {
            Some(Value::String(s)) if !s.is_empty() => s,
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.base",
                    other,
                    "must be the path of the base scenario file (relative to the sweep file)",
                ))
            }
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep.base".into(),
                    allowed: "the base scenario file, relative to the sweep file, e.g. base = \
                              \"../moving_load_80kmh.toml\""
                        .into(),
                })
            }
        };
        let options = match sweep.remove("options") {
            None => None,
            Some(Value::Table(t)) => Some(t),
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.options",
                    other,
                    "must be a table [sweep.options]",
                ))
            }
        };
        let command = match sweep.remove("command") {
            Some(Value::String(s)) if s == "run" => {
                if let Some(o) = options {
                    let key = o.keys().next().cloned().unwrap_or_default();
                    return Err(Error::invalid(
                        &format!("sweep.options.{key}"),
                        format!("\"{key}\""),
                        "command = \"run\" takes no options: its scenario says everything",
                    ));
                }
                Command::Run
            }
            Some(Value::String(s)) if s == "receptance" => {
                Command::Receptance(receptance_options(options.unwrap_or_default())?)
            }
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.command",
                    other,
                    "allowed: \"run\" (time domain, one HDF5 file per run) or \"receptance\" \
                     (frequency domain, with [sweep.options] from, to, step and optionally at, \
                     response, sleeper)",
                ))
            }
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep.command".into(),
                    allowed: "command = \"run\" or \"receptance\"".into(),
                })
            }
        };
        let metrics = match sweep.remove("metrics") {
            Some(Value::Array(a)) if !a.is_empty() => a
                .iter()
                .map(|v| match v {
                    Value::String(s) => Metric::parse(s, command.metric_kind()),
                    other => Err(Error::invalid(
                        "sweep.metrics",
                        other,
                        "every metric is a string, e.g. \"max_pad_force\"",
                    )),
                })
                .collect::<Result<Vec<_>>>()?,
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.metrics",
                    other,
                    &format!(
                        "must be a non-empty list of metric names; for command = \"{}\": {}",
                        command.name(),
                        command.metric_kind().names()
                    ),
                ))
            }
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep.metrics".into(),
                    allowed: format!(
                        "the metrics to collect; for command = \"{}\": {}",
                        command.name(),
                        command.metric_kind().names()
                    ),
                })
            }
        };
        for (i, m) in metrics.iter().enumerate() {
            if metrics[..i].iter().any(|o| o.name == m.name) {
                return Err(Error::invalid(
                    "sweep.metrics",
                    format!("\"{}\"", m.name),
                    "listed twice: every metric is one column of the summary",
                ));
            }
        }
        let combine = match sweep.remove("combine") {
            None => Combine::Product,
            Some(Value::String(s)) if s == "product" => Combine::Product,
            Some(Value::String(s)) if s == "zip" => Combine::Zip,
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.combine",
                    other,
                    "allowed: \"product\" (every combination) or \"zip\" (the i-th values \
                     together, lists of equal length)",
                ))
            }
        };
        let set = match sweep.remove("set") {
            None => Vec::new(),
            Some(Value::Table(t)) => t
                .into_iter()
                .map(|(k, v)| Ok((KeyPath::parse(&k)?, v)))
                .collect::<Result<Vec<_>>>()?,
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.set",
                    other,
                    "must be a table [sweep.set] of key paths and values",
                ))
            }
        };
        let parameters = match sweep.remove("parameters") {
            Some(Value::Table(t)) if !t.is_empty() => t
                .into_iter()
                .map(|(k, v)| {
                    let key = KeyPath::parse(&k)?;
                    let values = values(&k, v)?;
                    Ok(Parameter { key, values })
                })
                .collect::<Result<Vec<_>>>()?,
            Some(Value::Table(_)) => {
                return Err(Error::MissingParameter {
                    key: "sweep.parameters".into(),
                    allowed: "[sweep.parameters] is empty: give at least one key path to vary, \
                              e.g. \"pad.stiffness\" = [1.3e8, 2.6e8]"
                        .into(),
                })
            }
            Some(other) => {
                return Err(Error::invalid(
                    "sweep.parameters",
                    other,
                    "must be a table [sweep.parameters] of key paths and their values",
                ))
            }
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep.parameters".into(),
                    allowed: "a [sweep.parameters] table of key paths to vary, e.g. \
                              \"pad.stiffness\" = [1.3e8, 2.6e8]"
                        .into(),
                })
            }
        };
        let keys: Vec<&KeyPath> = set
            .iter()
            .map(|(k, _)| k)
            .chain(parameters.iter().map(|p| &p.key))
            .collect();
        for (i, k) in keys.iter().enumerate() {
            if let Some(other) = keys[..i].iter().find(|o| o.segments == k.segments) {
                return Err(Error::invalid(
                    &k.text,
                    format!("\"{}\"", k.text),
                    &format!(
                        "the same key as \"{}\": a key path is set once, in [sweep.set] or in \
                         [sweep.parameters]",
                        other.text
                    ),
                ));
            }
        }
        if combine == Combine::Zip {
            let first = &parameters[0];
            for p in &parameters[1..] {
                if p.values.len() != first.values.len() {
                    return Err(Error::invalid(
                        "sweep.combine",
                        "\"zip\"",
                        &format!(
                            "zip needs lists of equal length: \"{}\" has {} values, \"{}\" has {}",
                            first.key,
                            first.values.len(),
                            p.key,
                            p.values.len()
                        ),
                    ));
                }
            }
        }
        let spec = SweepSpec {
            base,
            command,
            metrics,
            combine,
            set,
            parameters,
        };
        let runs = spec
            .parameters
            .iter()
            .try_fold(1usize, |n, p| match spec.combine {
                Combine::Product => n.checked_mul(p.values.len()),
                Combine::Zip => Some(p.values.len()),
            })
            .unwrap_or(usize::MAX);
        if runs > MAX_RUNS {
            return Err(Error::invalid(
                "sweep.parameters",
                runs,
                &format!("runs: a sweep may have at most {MAX_RUNS}"),
            ));
        }
        Ok(spec)
    }
}

fn param_key(key: &str, field: &str) -> String {
    format!("sweep.parameters.\"{key}\".{field}")
}

fn number(key: &str, field: &str, table: &Table) -> Result<Option<f64>> {
    match table.get(field) {
        None => Ok(None),
        Some(Value::Float(v)) => Ok(Some(*v)),
        Some(Value::Integer(v)) => Ok(Some(*v as f64)),
        Some(other) => Err(Error::invalid(
            &param_key(key, field),
            other,
            "must be a number",
        )),
    }
}

fn required(key: &str, field: &str, table: &Table, what: &str) -> Result<f64> {
    let v = number(key, field, table)?.ok_or_else(|| Error::MissingParameter {
        key: param_key(key, field),
        allowed: what.to_string(),
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(
            &param_key(key, field),
            v,
            "must be a finite number",
        ))
    }
}

fn count(key: &str, field: &str, table: &Table) -> Result<usize> {
    match table.get(field) {
        Some(Value::Integer(n)) if *n >= 1 && (*n as u64) <= MAX_RUNS as u64 => Ok(*n as usize),
        Some(other) => Err(Error::invalid(
            &param_key(key, field),
            other,
            &format!("must be an integer from 1 to {MAX_RUNS}"),
        )),
        None => Err(Error::MissingParameter {
            key: param_key(key, field),
            allowed: "the number of values, an integer >= 1".into(),
        }),
    }
}

fn only_keys(key: &str, table: &Table, allowed: &[&str], form: &str) -> Result<()> {
    match table.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(Error::invalid(
            &param_key(key, k),
            format!("\"{k}\""),
            &format!("not a key of {form}; it takes {}", allowed.join(", ")),
        )),
        None => Ok(()),
    }
}

const FORMS: &str = "a list [v1, v2, ...], a range { from, to, step }, a range { from, to, \
                     count, spacing = \"linear\" | \"log\" } or samples { distribution = \
                     \"lognormal\", median, cov, samples, seed }";

/// The values of one parameter of `[sweep.parameters]`.
fn values(key: &str, spec: Value) -> Result<Vec<Value>> {
    let table = match spec {
        Value::Array(list) => {
            if list.is_empty() {
                return Err(Error::invalid(
                    &format!("sweep.parameters.\"{key}\""),
                    "[]",
                    "an empty list: give at least one value",
                ));
            }
            return Ok(list);
        }
        Value::Table(t) => t,
        other => {
            return Err(Error::invalid(
                &format!("sweep.parameters.\"{key}\""),
                other,
                &format!("must be {FORMS}; for one value in every run use [sweep.set]"),
            ))
        }
    };
    if table.contains_key("distribution") {
        return samples(key, &table);
    }
    let from = required(key, "from", &table, "the first value of the range")?;
    let to = required(key, "to", &table, "the last value of the range")?;
    if from > to {
        return Err(Error::invalid(
            &param_key(key, "from"),
            from,
            &format!("must not exceed to = {to} (a range runs upwards)"),
        ));
    }
    if table.contains_key("step") {
        only_keys(
            key,
            &table,
            &["from", "to", "step"],
            "a range { from, to, step }",
        )?;
        let step = required(key, "step", &table, "the step between values")?;
        if step <= 0.0 {
            return Err(Error::invalid(
                &param_key(key, "step"),
                step,
                "must be a number > 0",
            ));
        }
        let n = ((to - from) / step * (1.0 + 1e-12)).floor();
        if n + 1.0 > MAX_RUNS as f64 {
            return Err(Error::invalid(
                &param_key(key, "step"),
                step,
                &format!("gives {} values; at most {MAX_RUNS} are allowed", n + 1.0),
            ));
        }
        let integers = ["from", "to", "step"]
            .iter()
            .all(|f| matches!(table.get(*f), Some(Value::Integer(_))));
        let n = n as usize;
        return Ok((0..=n)
            .map(|i| {
                if integers {
                    Value::Integer((from + i as f64 * step).round() as i64)
                } else {
                    Value::Float(fifteen_digits(from + i as f64 * step))
                }
            })
            .collect());
    }
    if table.contains_key("count") {
        only_keys(
            key,
            &table,
            &["from", "to", "count", "spacing"],
            "a range { from, to, count, spacing }",
        )?;
        let n = count(key, "count", &table)?;
        let log = match table.get("spacing") {
            None => false,
            Some(Value::String(s)) if s == "linear" => false,
            Some(Value::String(s)) if s == "log" => true,
            Some(other) => {
                return Err(Error::invalid(
                    &param_key(key, "spacing"),
                    other,
                    "allowed: \"linear\" (the default) or \"log\" (equal ratios)",
                ))
            }
        };
        if n == 1 && from != to {
            return Err(Error::invalid(
                &param_key(key, "count"),
                1,
                &format!("one value needs from = to (here {from} and {to}); give count >= 2"),
            ));
        }
        if n >= 2 && from == to {
            return Err(Error::invalid(
                &param_key(key, "to"),
                to,
                &format!("equals from: {n} equal values; give to > from, or count = 1"),
            ));
        }
        if log && from <= 0.0 {
            return Err(Error::invalid(
                &param_key(key, "from"),
                from,
                "must be > 0 for spacing = \"log\"",
            ));
        }
        return Ok((0..n)
            .map(|i| {
                let v = if i == 0 {
                    from
                } else if i + 1 == n {
                    to
                } else {
                    let t = i as f64 / (n - 1) as f64;
                    fifteen_digits(if log {
                        from * (to / from).powf(t)
                    } else {
                        from + t * (to - from)
                    })
                };
                Value::Float(v)
            })
            .collect());
    }
    Err(Error::MissingParameter {
        key: param_key(key, "step"),
        allowed: format!("a range needs step or count: {FORMS}"),
    })
}

/// `v` rounded to 15 significant digits: the values of a range are read as written (0.1 steps
/// give 0.3, not 0.30000000000000004; 65e6 times 2^2 on a log range gives 2.6e8), at a cost of
/// less than 1e-15 of their value.
fn fifteen_digits(v: f64) -> f64 {
    format!("{v:.14e}").parse().unwrap_or(v)
}

fn samples(key: &str, table: &Table) -> Result<Vec<Value>> {
    only_keys(
        key,
        table,
        &["distribution", "median", "cov", "samples", "seed"],
        "lognormal samples { distribution, median, cov, samples, seed }",
    )?;
    match table.get("distribution") {
        Some(Value::String(s)) if s == "lognormal" => {}
        Some(other) => {
            return Err(Error::invalid(
                &param_key(key, "distribution"),
                other,
                "allowed: \"lognormal\" (median, cov, samples, seed)",
            ))
        }
        None => unreachable!("checked by the caller"),
    }
    let median = required(key, "median", table, "the median of the distribution")?;
    if median <= 0.0 {
        return Err(Error::invalid(
            &param_key(key, "median"),
            median,
            "must be > 0",
        ));
    }
    let cov = required(
        key,
        "cov",
        table,
        "the coefficient of variation (standard deviation / mean), > 0",
    )?;
    if cov <= 0.0 {
        return Err(Error::invalid(
            &param_key(key, "cov"),
            cov,
            "must be > 0 (the coefficient of variation, standard deviation / mean)",
        ));
    }
    let n = match table.get("samples") {
        Some(Value::Integer(n)) if *n >= 1 && (*n as u64) <= MAX_RUNS as u64 => *n as usize,
        Some(other) => {
            return Err(Error::invalid(
                &param_key(key, "samples"),
                other,
                &format!("must be an integer from 1 to {MAX_RUNS} (the number of samples)"),
            ))
        }
        None => {
            return Err(Error::MissingParameter {
                key: param_key(key, "samples"),
                allowed: "the number of samples, an integer >= 1".into(),
            })
        }
    };
    let seed = match table.get("seed") {
        Some(Value::Integer(s)) if *s >= 0 => *s as u64,
        Some(other) => {
            return Err(Error::invalid(
                &param_key(key, "seed"),
                other,
                "must be an integer >= 0",
            ))
        }
        None => {
            return Err(Error::MissingParameter {
                key: param_key(key, "seed"),
                allowed: "the seed of the random generator, an integer >= 0 (the same seed \
                          gives the same samples everywhere)"
                    .into(),
            })
        }
    };
    Ok(random::lognormal(median, cov, n, seed)
        .into_iter()
        .map(Value::Float)
        .collect())
}

fn option_number(options: &Table, key: &str) -> Result<Option<f64>> {
    match options.get(key) {
        None => Ok(None),
        Some(Value::Float(v)) => Ok(Some(*v)),
        Some(Value::Integer(v)) => Ok(Some(*v as f64)),
        Some(other) => Err(Error::invalid(
            &format!("sweep.options.{key}"),
            other,
            "must be a number",
        )),
    }
}

/// `[sweep.options]` of `command = "receptance"`, checked as `trackdyn receptance` checks its
/// options (errors name `sweep.options.KEY`).
fn receptance_options(options: Table) -> Result<ReceptanceOptions> {
    const KEYS: [&str; 7] = ["from", "to", "step", "at", "response", "sleeper", "rail"];
    if let Some(k) = options.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(Error::invalid(
            &format!("sweep.options.{k}"),
            format!("\"{k}\""),
            &format!("not an option of receptance; allowed: {}", KEYS.join(", ")),
        ));
    }
    let need = |key: &str| -> Result<f64> {
        option_number(&options, key)?.ok_or_else(|| Error::MissingParameter {
            key: format!("sweep.options.{key}"),
            allowed: "receptance needs from, to and step [Hz] in [sweep.options]".into(),
        })
    };
    let range = [need("from")?, need("to")?, need("step")?];
    let frequencies_hz =
        crate::floquet::frequency_grid(range[0], range[1], range[2]).map_err(|e| match e {
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line,
            } => Error::InvalidParameter {
                key: format!("sweep.options.{}", key.trim_end_matches("_hz")),
                value,
                allowed: allowed.replace("from_hz", "from"),
                line,
            },
            other => other,
        })?;
    let at = match options.get("at") {
        None => Some(ForceAt::Sleeper),
        Some(Value::String(s)) => ForceAt::parse(s),
        Some(Value::Float(x)) => ForceAt::parse(&x.to_string()),
        Some(Value::Integer(x)) => ForceAt::parse(&x.to_string()),
        Some(_) => None,
    }
    .ok_or_else(|| {
        Error::invalid(
            "sweep.options.at",
            options.get("at").map(|v| v.to_string()).unwrap_or_default(),
            &format!("allowed: {}", ForceAt::ALLOWED),
        )
    })?;
    let response = option_number(&options, "response")?;
    if let Some(x) = response {
        crate::floquet::receptance::check_position("sweep.options.response", x)?;
    }
    let sleeper = match options.get("sleeper") {
        None => None,
        Some(Value::Integer(n)) => Some(*n),
        Some(other) => {
            return Err(Error::invalid(
                "sweep.options.sleeper",
                other,
                "must be an integer (the sleeper at x = n l)",
            ))
        }
    };
    let rail =
        match options.get("rail") {
            None => None,
            Some(Value::String(s)) if s == "left" => Some(RailLoad::Left),
            Some(Value::String(s)) if s == "both" => Some(RailLoad::Both),
            Some(other) => return Err(Error::invalid(
                "sweep.options.rail",
                other,
                "allowed: \"left\" (two-rail track: the force on the left rail) or \"both\" (the \
                 same force on both rails)",
            )),
        };
    Ok(ReceptanceOptions {
        frequencies_hz,
        range,
        at,
        response,
        sleeper,
        rail,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(parameters: &str) -> Result<SweepSpec> {
        let text = format!(
            "[sweep]\nbase = \"b.toml\"\ncommand = \"run\"\nmetrics = [\"max_pad_force\"]\n\n[sweep.parameters]\n{parameters}\n"
        );
        SweepSpec::parse(&text, Path::new("s.toml"))
    }

    fn floats(p: &Parameter) -> Vec<f64> {
        p.values.iter().map(|v| v.as_float().unwrap()).collect()
    }

    #[test]
    fn lists_ranges_and_log_ranges_give_the_values_written() {
        let s = parse(
            "\"pad.stiffness\" = [1.3e8, 2.6e8]\n\"load.0.speed\" = { from = 20.0, to = 80.0, step = 20.0 }\n\"ballast.stiffness\" = { from = 5e7, to = 5e9, count = 3, spacing = \"log\" }\n\"mesh.sleepers\" = { from = 101, to = 201, step = 50 }\n",
        )
        .unwrap();
        assert_eq!(floats(&s.parameters[0]), [1.3e8, 2.6e8]);
        assert_eq!(floats(&s.parameters[1]), [20.0, 40.0, 60.0, 80.0]);
        let log = floats(&s.parameters[2]);
        assert_eq!(log[0], 5e7);
        assert_eq!(log[1], 5e8);
        assert_eq!(log[2], 5e9);
        assert_eq!(
            s.parameters[3].values,
            [
                Value::Integer(101),
                Value::Integer(151),
                Value::Integer(201)
            ]
        );
        assert_eq!(s.run_count(), 2 * 4 * 3 * 3);
        // Product: the first parameter varies slowest, the last fastest.
        let v = s.values_of(1);
        assert_eq!(v[0].as_float(), Some(1.3e8));
        assert_eq!(v[3].as_integer(), Some(151));
        let v = s.values_of(s.run_count() - 1);
        assert_eq!(v[0].as_float(), Some(2.6e8));
        assert_eq!(v[1].as_float(), Some(80.0));
        // A step that does not divide the range stops below `to`; values read as written.
        let s = parse("\"x.y\" = { from = 0.0, to = 1.0, step = 0.3 }").unwrap();
        assert_eq!(floats(&s.parameters[0]), [0.0, 0.3, 0.6, 0.9]);
        let s = parse("\"x.y\" = { from = 0.0, to = 1.0, count = 11 }").unwrap();
        assert_eq!(floats(&s.parameters[0])[3], 0.3);
        let s =
            parse("\"x.y\" = { from = 6.5e7, to = 8.32e9, count = 8, spacing = \"log\" }").unwrap();
        assert_eq!(floats(&s.parameters[0])[2], 2.6e8);
    }

    #[test]
    fn bad_parameters_are_errors_naming_the_key() {
        for (parameters, words) in [
            ("\"pad.stiffness\" = []", "empty list"),
            ("\"pad.stiffness\" = { from = 1.0, to = 2.0, step = 0.0 }", "step`: 0"),
            ("\"pad.stiffness\" = { from = 1.0, to = 2.0, step = -1.0 }", "> 0"),
            ("\"pad.stiffness\" = { from = 3.0, to = 2.0, step = 1.0 }", "must not exceed"),
            ("\"pad.stiffness\" = { from = 3.0, to = 2.0, count = 4 }", "must not exceed"),
            ("\"pad.stiffness\" = { from = 0.0, to = 2.0, count = 4, spacing = \"log\" }", "> 0 for spacing"),
            ("\"pad.stiffness\" = { from = 1.0, to = 2.0, count = 0 }", "count`: 0"),
            ("\"pad.stiffness\" = { from = 1.0, to = 2.0 }", "step or count"),
            ("\"pad.stiffness\" = { from = 1.0, to = 2.0, step = 1.0, count = 2 }", "not a key"),
            ("\"pad.damping\" = { distribution = \"lognormal\", median = 6.3e4, cov = 0.2, samples = 0, seed = 1 }", "samples`: 0"),
            ("\"pad.damping\" = { distribution = \"lognormal\", median = 6.3e4, cov = 0.2, samples = 5 }", "seed"),
            ("\"pad.damping\" = { distribution = \"normal\", median = 6.3e4, cov = 0.2, samples = 5, seed = 1 }", "lognormal"),
            ("\"pad.damping\" = { distribution = \"lognormal\", median = -1.0, cov = 0.2, samples = 5, seed = 1 }", "median"),
            ("\"pad.stiffness\" = 2.6e8", "[sweep.set]"),
            ("\"pad stiffness\" = [1.0]", "key path"),
        ] {
            let e = parse(parameters).unwrap_err().to_string();
            assert!(e.contains(words), "{parameters}: {e}");
            assert!(e.starts_with("s.toml: "), "{e}");
        }
        let e = parse("").unwrap_err().to_string();
        assert!(e.contains("[sweep.parameters] is empty"), "{e}");
        let e = parse("\"load.0.speed\" = [1.0]\n\"load[0].speed\" = [2.0]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("the same key"), "{e}");
    }

    #[test]
    fn zip_needs_lists_of_equal_length() {
        let text = |b: &str| {
            format!(
                "[sweep]\nbase = \"b.toml\"\ncommand = \"run\"\nmetrics = [\"max_pad_force\"]\ncombine = \"zip\"\n[sweep.parameters]\n\"a.b\" = [1.0, 2.0]\n\"a.c\" = {b}\n"
            )
        };
        let s = SweepSpec::parse(&text("[3.0, 4.0]"), Path::new("s.toml")).unwrap();
        assert_eq!(s.run_count(), 2);
        assert_eq!(s.values_of(1)[1].as_float(), Some(4.0));
        let e = SweepSpec::parse(&text("[3.0]"), Path::new("s.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("equal length") && e.contains("\"a.c\" has 1"),
            "{e}"
        );
    }
}
