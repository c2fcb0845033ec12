//! The sweep file: its `[sweep]` table parsed and checked, and the values of each varied key
//! path (lists, ranges, log ranges, lognormal samples).
//!
//! The file is read by serde into structs whose fields are the keys declared in
//! [`crate::scenario::schema::sweep`] (a test checks that they are the same), each value with
//! its span ([`toml::Spanned`]): every error names the key path, the value, what is allowed
//! and the line of the value.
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

use std::marker::PhantomData;
use std::ops::Range;
use std::path::Path;

use serde::de::{MapAccess, Visitor};
use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::{Spanned, Value};

use super::metrics::{Metric, MetricKind};
use crate::error::{Error, Result};
pub use crate::floquet::receptance::ForceAt;
use crate::floquet::RailLoad;
use crate::random;
use crate::scenario::keypath::KeyPath;
use crate::scenario::schema::sweep as schema;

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

    /// Parses the text of a sweep file (`path` for messages). Errors name the key path, the
    /// value and what is allowed, with the line of the value in the file.
    pub fn parse(text: &str, path: &Path) -> Result<SweepSpec> {
        let in_file = |e: Error| Error::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        };
        let parse_error = |e: toml::de::Error| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        };
        // A syntax error gives its line, column and that one line, never toml's whole snippet.
        let doc = DeTable::parse(text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: crate::scenario::syntax::syntax_error(text, &e, ""),
        })?;
        let lines = Lines(text);
        check_tables(doc.get_ref(), &lines).map_err(in_file)?;
        // The tables are known to hold only declared keys: the typed reading cannot fail on
        // the file's structure (a failure here would be a key declared but not read).
        let file = SweepFile::deserialize(toml::de::Deserializer::from(doc)).map_err(|mut e| {
            e.set_input(Some(text));
            parse_error(e)
        })?;
        file.sweep.into_inner().into_spec(&lines).map_err(in_file)
    }
}

/// A sweep file: only `[sweep]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    sweep: Spanned<SweepTable>,
}

/// `[sweep]` as written. Every value is read with its span (for the line of a message) and
/// as [`Given`]: of the type expected, or whatever else was written (for the message).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepTable {
    base: Option<Spanned<Given<String>>>,
    command: Option<Spanned<Given<String>>>,
    metrics: Option<Spanned<Given<Vec<Given<String>>>>>,
    combine: Option<Spanned<Given<String>>>,
    options: Option<Spanned<OptionsTable>>,
    set: Option<Spanned<Entries<Value>>>,
    parameters: Option<Spanned<Entries<Spanned<ParameterValues>>>>,
}

/// `[sweep.options]` of `command = "receptance"` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct OptionsTable {
    from: Option<Spanned<Given<Number>>>,
    to: Option<Spanned<Given<Number>>>,
    step: Option<Spanned<Given<Number>>>,
    at: Option<Spanned<Given<Position>>>,
    response: Option<Spanned<Given<Number>>>,
    sleeper: Option<Spanned<Given<i64>>>,
    rail: Option<Spanned<Given<String>>>,
}

/// The values of one varied key path, in one of its forms.
#[derive(Deserialize)]
#[serde(untagged)]
enum ParameterValues {
    /// `[v1, v2, ...]`.
    List(Vec<Value>),
    /// `{ distribution = "lognormal", median, cov, samples, seed }`.
    Samples(Samples),
    /// `{ from, to, step }`.
    Step(StepRange),
    /// `{ from, to, count, spacing }`.
    Count(CountRange),
    /// Anything else (a single value, a table of none of the forms): an error.
    Other(Value),
}

/// `{ from, to, step }`: from `from` upwards in steps of `step`, up to `to`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepRange {
    from: Option<Given<Number>>,
    to: Option<Given<Number>>,
    step: Given<Number>,
}

/// `{ from, to, count, spacing }`: `count` values from `from` to `to`, equally spaced or in
/// equal ratios.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CountRange {
    from: Option<Given<Number>>,
    to: Option<Given<Number>>,
    count: Given<i64>,
    spacing: Option<Given<String>>,
}

/// `{ distribution = "lognormal", median, cov, samples, seed }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Samples {
    distribution: Given<String>,
    median: Option<Given<Number>>,
    cov: Option<Given<Number>>,
    samples: Option<Given<i64>>,
    seed: Option<Given<i64>>,
}

/// A value of the type expected, or whatever else was written (kept for the message that
/// says what is allowed).
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum Given<T> {
    Valid(T),
    Other(Value),
}

impl<T: Into<Value>> Given<T> {
    /// The value as written, for messages.
    fn shown(self) -> Value {
        match self {
            Given::Valid(v) => v.into(),
            Given::Other(v) => v,
        }
    }
}

/// A TOML number: an integer or a float.
#[derive(Deserialize, Clone, Copy)]
#[serde(untagged)]
enum Number {
    Integer(i64),
    Float(f64),
}

impl Number {
    fn get(self) -> f64 {
        match self {
            Number::Integer(n) => n as f64,
            Number::Float(v) => v,
        }
    }
}

impl From<Number> for Value {
    fn from(n: Number) -> Value {
        match n {
            Number::Integer(n) => Value::Integer(n),
            Number::Float(v) => Value::Float(v),
        }
    }
}

/// `at` of `[sweep.options]`: a name (`"sleeper"`, `"midspan"`) or a position [m].
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum Position {
    Text(String),
    Integer(i64),
    Float(f64),
}

impl From<Position> for Value {
    fn from(p: Position) -> Value {
        match p {
            Position::Text(s) => Value::String(s),
            Position::Integer(n) => Value::Integer(n),
            Position::Float(v) => Value::Float(v),
        }
    }
}

/// The entries of a table in file order, keys with their spans.
struct Entries<V>(Vec<(Spanned<String>, V)>);

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Entries<V> {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        struct Entry<V>(PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for Entry<V> {
            type Value = Entries<V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<Entries<V>, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(Entries(entries))
            }
        }
        deserializer.deserialize_map(Entry(PhantomData))
    }
}

/// The 1-based lines of byte offsets into the sweep file's text.
struct Lines<'a>(&'a str);

impl Lines<'_> {
    /// `error` located at the line where `span` starts (if it has no line yet).
    fn at(&self, span: Range<usize>, error: Error) -> Error {
        match error {
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line: None,
            } => {
                let end = span.start.min(self.0.len());
                let line = self.0.as_bytes()[..end]
                    .iter()
                    .filter(|&&b| b == b'\n')
                    .count()
                    + 1;
                Error::InvalidParameter {
                    key,
                    value,
                    allowed,
                    line: Some(line),
                }
            }
            other => other,
        }
    }

    /// An [`Error::InvalidParameter`] at the line of `span`.
    fn invalid(
        &self,
        span: Range<usize>,
        key: &str,
        value: impl std::fmt::Display,
        allowed: &str,
    ) -> Error {
        self.at(span, Error::invalid(key, value, allowed))
    }
}

/// The value of a parsed document, as written (for messages).
fn shown(value: &Spanned<DeValue>) -> String {
    Value::deserialize(toml::de::ValueDeserializer::from(value.clone()))
        .map_or_else(|_| "(unreadable)".to_string(), |v| v.to_string())
}

/// The structure of the sweep file: a `[sweep]` table only, holding only its keys; its
/// `options`, `set` and `parameters` are tables; `[sweep.options]` holds only the options of
/// the command.
fn check_tables(doc: &DeTable, lines: &Lines) -> Result<()> {
    let sweep = match doc.get("sweep") {
        Some(v) => match v.get_ref() {
            DeValue::Table(t) => t,
            _ => return Err(lines.invalid(v.span(), "sweep", shown(v), "must be a table [sweep]")),
        },
        None => {
            return Err(Error::MissingParameter {
                key: "sweep".into(),
                allowed: "a sweep file needs a [sweep] table with base, command, metrics \
                          and [sweep.parameters]"
                    .into(),
            })
        }
    };
    if let Some((key, _)) = doc.iter().find(|(k, _)| k.get_ref() != "sweep") {
        let k = key.get_ref();
        return Err(lines.invalid(
            key.span(),
            k,
            format!("[{k}]"),
            "unknown table: a sweep file has only the [sweep] table (with [sweep.set], \
             [sweep.parameters] and, for frequency-domain commands, [sweep.options])",
        ));
    }
    let sweep_keys = schema::takes("sweep");
    if let Some((key, _)) = sweep
        .iter()
        .find(|(k, _)| !sweep_keys.contains(&k.get_ref().as_ref()))
    {
        let k = key.get_ref();
        return Err(lines.invalid(
            key.span(),
            &format!("sweep.{k}"),
            format!("\"{k}\""),
            &format!("unknown key of [sweep]; allowed: {}", sweep_keys.join(", ")),
        ));
    }
    for (name, allowed) in [
        ("options", "must be a table [sweep.options]"),
        ("set", "must be a table [sweep.set] of key paths and values"),
        (
            "parameters",
            "must be a table [sweep.parameters] of key paths and their values",
        ),
    ] {
        if let Some(v) = sweep.get(name) {
            if !v.get_ref().is_table() {
                return Err(lines.invalid(v.span(), &format!("sweep.{name}"), shown(v), allowed));
            }
        }
    }
    if let Some(options) = sweep.get("options") {
        let table = options
            .get_ref()
            .as_table()
            .into_iter()
            .flat_map(|t| t.iter());
        let command = sweep.get("command").and_then(|c| c.get_ref().as_str());
        if command == Some("run") {
            let (span, key) = table
                .map(|(k, _)| (k.span(), k.get_ref().to_string()))
                .next()
                .unwrap_or((options.span(), String::new()));
            return Err(lines.invalid(
                span,
                &format!("sweep.options.{key}"),
                format!("\"{key}\""),
                "command = \"run\" takes no options: its scenario says everything",
            ));
        }
        let options = schema::takes("sweep.options");
        let mut table = table;
        if let Some((key, _)) = table.find(|(k, _)| !options.contains(&k.get_ref().as_ref())) {
            let k = key.get_ref();
            return Err(lines.invalid(
                key.span(),
                &format!("sweep.options.{k}"),
                format!("\"{k}\""),
                &format!(
                    "not an option of receptance; allowed: {}",
                    options.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// `value` of the type expected, or the error `key`: what was written (`allowed`).
fn valid<T: Into<Value>>(
    value: Spanned<Given<T>>,
    key: &str,
    allowed: &str,
    lines: &Lines,
) -> Result<(T, Range<usize>)> {
    let span = value.span();
    match value.into_inner() {
        Given::Valid(v) => Ok((v, span)),
        Given::Other(v) => Err(lines.invalid(span, key, v, allowed)),
    }
}

impl SweepTable {
    fn into_spec(self, lines: &Lines) -> Result<SweepSpec> {
        let base =
            match self.base {
                Some(b) => {
                    let span = b.span();
                    match b.into_inner() {
                        Given::Valid(s) if !s.is_empty() => s,
                        other => return Err(lines.invalid(
                            span,
                            "sweep.base",
                            other.shown(),
                            "must be the path of the base scenario file (relative to the sweep \
                             file)",
                        )),
                    }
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
        let command = match self.command {
            Some(c) => {
                let span = c.span();
                match c.into_inner() {
                    Given::Valid(s) if s == "run" => Command::Run,
                    Given::Valid(s) if s == "receptance" => Command::Receptance(
                        self.options
                            .map(Spanned::into_inner)
                            .unwrap_or_default()
                            .into_receptance(lines)?,
                    ),
                    other => {
                        return Err(lines.invalid(
                            span,
                            "sweep.command",
                            other.shown(),
                            "allowed: \"run\" (time domain, one HDF5 file per run) or \
                             \"receptance\" (frequency domain, with [sweep.options] from, to, \
                             step and optionally at, response, sleeper)",
                        ))
                    }
                }
            }
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep.command".into(),
                    allowed: "command = \"run\" or \"receptance\"".into(),
                })
            }
        };
        let kind = command.metric_kind();
        let names_allowed = || {
            format!(
                "for command = \"{}\": {}",
                command.name(),
                command.metric_kind().names()
            )
        };
        let metrics_span = self.metrics.as_ref().map_or(0..0, Spanned::span);
        let metrics = match self.metrics {
            Some(m) => {
                let span = m.span();
                let at = |e: Error| lines.at(span.clone(), e);
                match m.into_inner() {
                    Given::Valid(list) if !list.is_empty() => list
                        .into_iter()
                        .map(|v| match v {
                            Given::Valid(s) => Metric::parse(&s, kind).map_err(at),
                            Given::Other(other) => Err(at(Error::invalid(
                                "sweep.metrics",
                                other,
                                "every metric is a string, e.g. \"max_pad_force\"",
                            ))),
                        })
                        .collect::<Result<Vec<_>>>()?,
                    other => {
                        let value = match other {
                            Given::Valid(_) => Value::Array(Vec::new()),
                            Given::Other(v) => v,
                        };
                        return Err(at(Error::invalid(
                            "sweep.metrics",
                            value,
                            &format!(
                                "must be a non-empty list of metric names; {}",
                                names_allowed()
                            ),
                        )));
                    }
                }
            }
            None => {
                return Err(Error::MissingParameter {
                    key: "sweep.metrics".into(),
                    allowed: format!("the metrics to collect; {}", names_allowed()),
                })
            }
        };
        for (i, m) in metrics.iter().enumerate() {
            if metrics[..i].iter().any(|o| o.name == m.name) {
                return Err(lines.invalid(
                    metrics_span.clone(),
                    "sweep.metrics",
                    format!("\"{}\"", m.name),
                    "listed twice: every metric is one column of the summary",
                ));
            }
        }
        let (combine, combine_span) = match self.combine {
            None => (Combine::Product, 0..0),
            Some(c) => {
                let span = c.span();
                let combine = match c.into_inner() {
                    Given::Valid(s) if s == "product" => Combine::Product,
                    Given::Valid(s) if s == "zip" => Combine::Zip,
                    other => {
                        return Err(lines.invalid(
                            span,
                            "sweep.combine",
                            other.shown(),
                            "allowed: \"product\" (every combination) or \"zip\" (the i-th \
                             values together, lists of equal length)",
                        ))
                    }
                };
                (combine, span)
            }
        };
        let mut key_spans = Vec::new();
        let mut key_path = |k: Spanned<String>| -> Result<KeyPath> {
            let key = KeyPath::parse(k.get_ref()).map_err(|e| lines.at(k.span(), e))?;
            key_spans.push(k.span());
            Ok(key)
        };
        let set = match self.set {
            None => Vec::new(),
            Some(t) => t
                .into_inner()
                .0
                .into_iter()
                .map(|(k, v)| Ok((key_path(k)?, v)))
                .collect::<Result<Vec<_>>>()?,
        };
        let (parameters, parameters_span) = match self.parameters {
            Some(t) if !t.get_ref().0.is_empty() => {
                let span = t.span();
                let parameters = t
                    .into_inner()
                    .0
                    .into_iter()
                    .map(|(k, v)| {
                        let text = k.get_ref().clone();
                        let key = key_path(k)?;
                        let span = v.span();
                        let values = v
                            .into_inner()
                            .values(&text)
                            .map_err(|e| lines.at(span, e))?;
                        Ok(Parameter { key, values })
                    })
                    .collect::<Result<Vec<_>>>()?;
                (parameters, span)
            }
            Some(_) => {
                return Err(Error::MissingParameter {
                    key: "sweep.parameters".into(),
                    allowed: "[sweep.parameters] is empty: give at least one key path to vary, \
                              e.g. \"pad.stiffness\" = [1.3e8, 2.6e8]"
                        .into(),
                })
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
                return Err(lines.invalid(
                    key_spans[i].clone(),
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
                    return Err(lines.invalid(
                        combine_span,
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
            return Err(lines.invalid(
                parameters_span,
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

/// A finite number `field` of the parameter `key`, or the error saying `what` it is.
fn required(key: &str, field: &str, value: Option<Given<Number>>, what: &str) -> Result<Number> {
    let n = match value {
        Some(Given::Valid(n)) => n,
        Some(Given::Other(other)) => {
            return Err(Error::invalid(
                &param_key(key, field),
                other,
                "must be a number",
            ))
        }
        None => {
            return Err(Error::MissingParameter {
                key: param_key(key, field),
                allowed: what.to_string(),
            })
        }
    };
    if n.get().is_finite() {
        Ok(n)
    } else {
        Err(Error::invalid(
            &param_key(key, field),
            n.get(),
            "must be a finite number",
        ))
    }
}

/// An integer `field` of the parameter `key` from 1 to [`MAX_RUNS`] (`what`: what it counts).
fn count(
    key: &str,
    field: &str,
    value: Option<Given<i64>>,
    what: &str,
    missing: &str,
) -> Result<usize> {
    match value {
        Some(Given::Valid(n)) if n >= 1 && (n as u64) <= MAX_RUNS as u64 => Ok(n as usize),
        Some(other) => Err(Error::invalid(
            &param_key(key, field),
            other.shown(),
            &format!("must be an integer from 1 to {MAX_RUNS}{what}"),
        )),
        None => Err(Error::MissingParameter {
            key: param_key(key, field),
            allowed: missing.into(),
        }),
    }
}

/// The forms of a table of `[sweep.parameters]`, each with its keys, in the order a table's
/// keys choose them: `distribution` makes samples, else `step` a stepped range, else `count`
/// a counted range.
const TABLE_FORMS: [(&str, &[&str], &str); 3] = [
    (
        "distribution",
        &["distribution", "median", "cov", "samples", "seed"],
        "lognormal samples { distribution, median, cov, samples, seed }",
    ),
    (
        "step",
        &["from", "to", "step"],
        "a range { from, to, step }",
    ),
    (
        "count",
        &["from", "to", "count", "spacing"],
        "a range { from, to, count, spacing }",
    ),
];

const FORMS: &str = "a list [v1, v2, ...], a range { from, to, step }, a range { from, to, \
                     count, spacing = \"linear\" | \"log\" } or samples { distribution = \
                     \"lognormal\", median, cov, samples, seed }";

/// Why a table of `[sweep.parameters]` is none of the forms: a key that its form (chosen by
/// its keys, [`TABLE_FORMS`]) does not take, or no key that chooses a form.
fn form_error(key: &str, table: &toml::Table) -> Error {
    for (chooser, keys, form) in TABLE_FORMS {
        if table.contains_key(chooser) {
            if let Some(k) = table.keys().find(|k| !keys.contains(&k.as_str())) {
                return Error::invalid(
                    &param_key(key, k),
                    format!("\"{k}\""),
                    &format!("not a key of {form}; it takes {}", keys.join(", ")),
                );
            }
        }
    }
    for (field, what) in [
        ("from", "the first value of the range"),
        ("to", "the last value of the range"),
    ] {
        if !table.contains_key(field) {
            return Error::MissingParameter {
                key: param_key(key, field),
                allowed: what.into(),
            };
        }
    }
    Error::MissingParameter {
        key: param_key(key, "step"),
        allowed: format!("a range needs step or count: {FORMS}"),
    }
}

/// `from` and `to` of a range, checked: finite, `from <= to`.
fn from_to(
    key: &str,
    from: Option<Given<Number>>,
    to: Option<Given<Number>>,
) -> Result<(Number, Number)> {
    let from = required(key, "from", from, "the first value of the range")?;
    let to = required(key, "to", to, "the last value of the range")?;
    if from.get() > to.get() {
        return Err(Error::invalid(
            &param_key(key, "from"),
            from.get(),
            &format!("must not exceed to = {} (a range runs upwards)", to.get()),
        ));
    }
    Ok((from, to))
}

impl ParameterValues {
    /// The values of the parameter `key`.
    fn values(self, key: &str) -> Result<Vec<Value>> {
        match self {
            ParameterValues::List(list) if list.is_empty() => Err(Error::invalid(
                &format!("sweep.parameters.\"{key}\""),
                "[]",
                "an empty list: give at least one value",
            )),
            ParameterValues::List(list) => Ok(list),
            ParameterValues::Step(range) => range.values(key),
            ParameterValues::Count(range) => range.values(key),
            ParameterValues::Samples(samples) => samples.values(key),
            ParameterValues::Other(Value::Table(table)) => Err(form_error(key, &table)),
            ParameterValues::Other(other) => Err(Error::invalid(
                &format!("sweep.parameters.\"{key}\""),
                other,
                &format!("must be {FORMS}; for one value in every run use [sweep.set]"),
            )),
        }
    }
}

impl StepRange {
    fn values(self, key: &str) -> Result<Vec<Value>> {
        let (from, to) = from_to(key, self.from, self.to)?;
        let step = required(key, "step", Some(self.step), "the step between values")?;
        let (from_v, to_v, step_v) = (from.get(), to.get(), step.get());
        if step_v <= 0.0 {
            return Err(Error::invalid(
                &param_key(key, "step"),
                step_v,
                "must be a number > 0",
            ));
        }
        let n = ((to_v - from_v) / step_v * (1.0 + 1e-12)).floor();
        if n + 1.0 > MAX_RUNS as f64 {
            return Err(Error::invalid(
                &param_key(key, "step"),
                step_v,
                &format!("gives {} values; at most {MAX_RUNS} are allowed", n + 1.0),
            ));
        }
        let integers = [from, to, step]
            .iter()
            .all(|v| matches!(v, Number::Integer(_)));
        Ok((0..=n as usize)
            .map(|i| {
                if integers {
                    Value::Integer((from_v + i as f64 * step_v).round() as i64)
                } else {
                    Value::Float(fifteen_digits(from_v + i as f64 * step_v))
                }
            })
            .collect())
    }
}

impl CountRange {
    fn values(self, key: &str) -> Result<Vec<Value>> {
        let (from, to) = from_to(key, self.from, self.to)?;
        let (from, to) = (from.get(), to.get());
        let n = count(
            key,
            "count",
            Some(self.count),
            "",
            "the number of values, an integer >= 1",
        )?;
        let log = match self.spacing {
            None => false,
            Some(Given::Valid(s)) if s == "linear" => false,
            Some(Given::Valid(s)) if s == "log" => true,
            Some(other) => {
                return Err(Error::invalid(
                    &param_key(key, "spacing"),
                    other.shown(),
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
        Ok((0..n)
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
            .collect())
    }
}

/// `v` rounded to 15 significant digits: the values of a range are read as written (0.1 steps
/// give 0.3, not 0.30000000000000004; 65e6 times 2^2 on a log range gives 2.6e8), at a cost of
/// less than 1e-15 of their value.
fn fifteen_digits(v: f64) -> f64 {
    format!("{v:.14e}").parse().unwrap_or(v)
}

impl Samples {
    fn values(self, key: &str) -> Result<Vec<Value>> {
        match self.distribution {
            Given::Valid(s) if s == "lognormal" => {}
            other => {
                return Err(Error::invalid(
                    &param_key(key, "distribution"),
                    other.shown(),
                    "allowed: \"lognormal\" (median, cov, samples, seed)",
                ))
            }
        }
        let median = required(key, "median", self.median, "the median of the distribution")?.get();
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
            self.cov,
            "the coefficient of variation (standard deviation / mean), > 0",
        )?
        .get();
        if cov <= 0.0 {
            return Err(Error::invalid(
                &param_key(key, "cov"),
                cov,
                "must be > 0 (the coefficient of variation, standard deviation / mean)",
            ));
        }
        let n = count(
            key,
            "samples",
            self.samples,
            " (the number of samples)",
            "the number of samples, an integer >= 1",
        )?;
        let seed = match self.seed {
            Some(Given::Valid(s)) if s >= 0 => s as u64,
            Some(other) => {
                return Err(Error::invalid(
                    &param_key(key, "seed"),
                    other.shown(),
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
}

/// A number option `sweep.options.KEY`.
fn option_number(
    value: Option<Spanned<Given<Number>>>,
    key: &str,
    lines: &Lines,
) -> Result<Option<(f64, Range<usize>)>> {
    value
        .map(|v| {
            valid(
                v,
                &format!("sweep.options.{key}"),
                "must be a number",
                lines,
            )
            .map(|(n, span)| (n.get(), span))
        })
        .transpose()
}

/// `from`, `to` or `step` of `[sweep.options]` for an argument of
/// [`crate::floquet::frequency_grid`] as its error names it (`from_hz`, `to_hz`, `step_hz`).
fn range_option(argument: &str) -> &str {
    let name = argument.trim_start_matches("--");
    name.strip_suffix("_hz").unwrap_or(name)
}

impl OptionsTable {
    /// `[sweep.options]` of `command = "receptance"`, checked as `trackdyn receptance` checks
    /// its options (errors name `sweep.options.KEY`).
    fn into_receptance(self, lines: &Lines) -> Result<ReceptanceOptions> {
        let need = |v: Option<Spanned<Given<Number>>>, key: &str| -> Result<(f64, Range<usize>)> {
            option_number(v, key, lines)?.ok_or_else(|| Error::MissingParameter {
                key: format!("sweep.options.{key}"),
                allowed: "receptance needs from, to and step [Hz] in [sweep.options]".into(),
            })
        };
        let spans = [
            need(self.from, "from")?,
            need(self.to, "to")?,
            need(self.step, "step")?,
        ];
        let range = [spans[0].0, spans[1].0, spans[2].0];
        let frequencies_hz =
            crate::floquet::frequency_grid(range[0], range[1], range[2]).map_err(|e| match e {
                Error::InvalidParameter {
                    key,
                    value,
                    allowed,
                    line,
                } => {
                    let name = range_option(&key).to_string();
                    let span = ["from", "to", "step"]
                        .iter()
                        .position(|k| *k == name)
                        .map_or(0..0, |i| spans[i].1.clone());
                    lines.at(
                        span,
                        Error::InvalidParameter {
                            key: format!("sweep.options.{name}"),
                            value,
                            allowed: allowed.replace("--", "").replace("from_hz", "from"),
                            line,
                        },
                    )
                }
                other => other,
            })?;
        let at = match self.at {
            None => ForceAt::Sleeper,
            Some(v) => {
                let span = v.span();
                let value = v.into_inner();
                let parsed = match &value {
                    Given::Valid(Position::Text(s)) => ForceAt::parse(s),
                    Given::Valid(Position::Float(x)) => ForceAt::parse(&x.to_string()),
                    Given::Valid(Position::Integer(x)) => ForceAt::parse(&x.to_string()),
                    Given::Other(_) => None,
                };
                parsed.ok_or_else(|| {
                    lines.invalid(
                        span,
                        "sweep.options.at",
                        value.shown(),
                        &format!("allowed: {}", ForceAt::ALLOWED),
                    )
                })?
            }
        };
        let response = match option_number(self.response, "response", lines)? {
            Some((x, span)) => {
                crate::floquet::receptance::check_position("sweep.options.response", x)
                    .map_err(|e| lines.at(span, e))?;
                Some(x)
            }
            None => None,
        };
        let sleeper = self
            .sleeper
            .map(|v| {
                valid(
                    v,
                    "sweep.options.sleeper",
                    "must be an integer (the sleeper at x = n l)",
                    lines,
                )
                .map(|(n, _)| n)
            })
            .transpose()?;
        let rail =
            match self.rail {
                None => None,
                Some(v) => {
                    let span = v.span();
                    match v.into_inner() {
                        Given::Valid(s) if s == "left" => Some(RailLoad::Left),
                        Given::Valid(s) if s == "both" => Some(RailLoad::Both),
                        other => return Err(lines.invalid(
                            span,
                            "sweep.options.rail",
                            other.shown(),
                            "allowed: \"left\" (two-rail track: the force on the left rail) or \
                             \"both\" (the same force on both rails)",
                        )),
                    }
                }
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

    /// The field names serde derives for `T`: a deserializer that records the fields of the
    /// struct asked for and stops.
    fn fields_of<T: serde::de::DeserializeOwned>() -> Vec<String> {
        struct Names;
        impl<'de> serde::Deserializer<'de> for Names {
            type Error = serde::de::value::Error;
            fn deserialize_any<V: Visitor<'de>>(
                self,
                _: V,
            ) -> std::result::Result<V::Value, Self::Error> {
                Err(serde::de::Error::custom("not a struct"))
            }
            fn deserialize_struct<V: Visitor<'de>>(
                self,
                _: &'static str,
                fields: &'static [&'static str],
                _: V,
            ) -> std::result::Result<V::Value, Self::Error> {
                Err(serde::de::Error::custom(fields.join(",")))
            }
            serde::forward_to_deserialize_any! {
                bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
                byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
                identifier ignored_any
            }
        }
        match T::deserialize(Names) {
            Ok(_) => Vec::new(),
            Err(e) => e.to_string().split(',').map(String::from).collect(),
        }
    }

    #[test]
    fn the_fields_read_are_the_keys_declared() {
        let sorted = |mut v: Vec<String>| {
            v.sort();
            v.dedup();
            v
        };
        let declared =
            |table: &str| sorted(schema::takes(table).into_iter().map(String::from).collect());
        assert_eq!(fields_of::<SweepFile>(), ["sweep"]);
        assert_eq!(sorted(fields_of::<SweepTable>()), declared("sweep"));
        assert_eq!(
            sorted(fields_of::<OptionsTable>()),
            declared("sweep.options")
        );
        let mut forms = fields_of::<StepRange>();
        forms.extend(fields_of::<CountRange>());
        forms.extend(fields_of::<Samples>());
        assert_eq!(sorted(forms), declared(schema::PARAMETER_TABLE));
        // The forms' key lists of the messages are those of the structs.
        for (i, fields) in [
            fields_of::<Samples>(),
            fields_of::<StepRange>(),
            fields_of::<CountRange>(),
        ]
        .into_iter()
        .enumerate()
        {
            assert_eq!(fields, TABLE_FORMS[i].1);
        }
    }

    #[test]
    fn a_file_with_every_declared_key_parses() {
        let text = "[sweep]\nbase = \"b.toml\"\ncommand = \"receptance\"\nmetrics = [\"max_receptance\"]\ncombine = \"zip\"\n\
                    [sweep.options]\nfrom = 50.0\nto = 150.0\nstep = 10.0\nat = \"midspan\"\nresponse = 0.3\nsleeper = 1\nrail = \"both\"\n\
                    [sweep.set]\n\"time.duration\" = 0.1\n\
                    [sweep.parameters]\n\"a.b\" = [1.0, 2.0]\n\"a.c\" = { from = 1.0, to = 2.0, step = 1.0 }\n\"a.d\" = { from = 1.0, to = 2.0, count = 2, spacing = \"log\" }\n\
                    \"a.e\" = { distribution = \"lognormal\", median = 1.0, cov = 0.1, samples = 2, seed = 3 }\n";
        let s = SweepSpec::parse(text, Path::new("s.toml")).unwrap();
        assert_eq!(s.run_count(), 2);
        assert_eq!(s.set.len(), 1);
        match &s.command {
            Command::Receptance(o) => {
                assert_eq!(o.range, [50.0, 150.0, 10.0]);
                assert_eq!(o.frequencies_hz.len(), 11);
                assert_eq!(
                    (o.response, o.sleeper, o.rail),
                    (Some(0.3), Some(1), Some(RailLoad::Both))
                );
            }
            other => panic!("{other:?}"),
        }
        let declared: Vec<String> = crate::scenario::schema::sweep::FAMILY
            .keys
            .iter()
            .map(|k| k.key.to_string())
            .filter(|k| k != "<key>")
            .collect();
        for k in declared {
            assert!(
                text.contains(&format!("{k} = ")),
                "{k} is not set by the test file"
            );
        }
    }

    #[test]
    fn errors_carry_the_line_of_their_value() {
        // parse() writes the parameters from line 7 on: the bad range stands on line 8.
        let e = parse("\"a.b\" = [1.0]\n\"a.c\" = { from = 1.0, to = 2.0, step = 0.0 }")
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("(must be a number > 0) at line 8"), "{e}");
        let e = parse("\"a b\" = [1.0]").unwrap_err().to_string();
        assert!(e.ends_with("at line 7"), "{e}");
        let text = "[sweep]\nbase = \"b.toml\"\ncommand = \"receptance\"\nmetrics = [\"max_receptance\"]\n\
                    [sweep.options]\nfrom = 50.0\nto = 150.0\nstep = -1.0\n[sweep.parameters]\n\"a.b\" = [1.0]\n";
        let e = SweepSpec::parse(text, Path::new("s.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`sweep.options.step`: -1") && e.ends_with("at line 8"),
            "{e}"
        );
    }
}
