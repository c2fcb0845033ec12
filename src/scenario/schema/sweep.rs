//! Declarations of the sweep file: `[sweep]`, `[sweep.options]`, `[sweep.set]` and
//! `[sweep.parameters]` with the forms of a varied key path (read by
//! [`crate::sweep::SweepSpec::parse`]). A key path of a scenario, varied or set, is written
//! `<key>` here (`sweep.parameters.<key>.from` is the `from` of one varied key path); its unit
//! is that of the scenario key it names.

use super::{Allowed, DefaultValue, Family, KeyDecl, TableDecl, ValueKind};

/// The commands of `[sweep] command`.
pub const COMMANDS: &[&str] = &["run", "receptance"];
/// The ways of `[sweep] combine`.
pub const COMBINES: &[&str] = &["product", "zip"];
/// The rails of `[sweep.options] rail`.
pub const OPTION_RAILS: &[&str] = &["left", "both"];
/// The spacings of a counted range.
pub const SPACINGS: &[&str] = &["linear", "log"];
/// The distributions of random samples.
pub const DISTRIBUTIONS: &[&str] = &["lognormal"];

/// The schema name of the table of one varied key path (`sweep.parameters."pad.stiffness"`).
pub const PARAMETER_TABLE: &str = "sweep.parameters.<key>";
/// The unit of a value of a varied or set key path.
const OF_THE_KEY: &str = "unit of <key>";

const fn table(name: &'static str, meaning: &'static str) -> TableDecl {
    TableDecl {
        name,
        selector: None,
        noun: "",
        array: false,
        kinds: &[],
        meaning,
    }
}

const fn key(
    table: &'static str,
    key: &'static str,
    unit: &'static str,
    value: ValueKind,
    default: DefaultValue,
    meaning: &'static str,
) -> KeyDecl {
    KeyDecl {
        table,
        key,
        unit,
        value,
        default,
        allowed: Allowed::Any,
        plausible: None,
        kinds: &[],
        meaning,
    }
}

static TABLES: &[TableDecl] = &[
    TableDecl {
        selector: Some("command"),
        ..table(
            "sweep",
            "a parameter sweep: runs of one base scenario with key paths varied",
        )
    },
    TableDecl {
        kinds: &["receptance"],
        ..table(
            "sweep.options",
            "the options of a frequency-domain command, as those of trackdyn receptance",
        )
    },
    table(
        "sweep.set",
        "key paths of the base scenario set to one value in every run",
    ),
    table(
        "sweep.parameters",
        "the varied key paths of the base scenario and their values, in this order",
    ),
    table(
        PARAMETER_TABLE,
        "the values of one varied key path as a range or random samples (a list is written \
         directly)",
    ),
];

static KEYS: &[KeyDecl] = &[
    // [sweep]
    key(
        "sweep",
        "base",
        "path",
        ValueKind::Path,
        DefaultValue::Required,
        "the base scenario file, relative to the sweep file",
    ),
    key(
        "sweep",
        "command",
        "name",
        ValueKind::Choice(COMMANDS),
        DefaultValue::Required,
        "what each run computes: a time-domain run (one HDF5 file) or the receptance (one JSON file)",
    ),
    key(
        "sweep",
        "metrics",
        "name",
        ValueKind::TextList,
        DefaultValue::Required,
        "the metrics collected from each run, the summary's columns (NAME, or NAME@VALUE: a probe \
         or sleeper position [m], a wheel number or a frequency [Hz]; docs/sweeps.md lists them)",
    ),
    key(
        "sweep",
        "combine",
        "name",
        ValueKind::Choice(COMBINES),
        DefaultValue::Value("\"product\""),
        "every combination of the values (product) or the i-th values together (zip)",
    ),
    // [sweep.options]
    key(
        "sweep.options",
        "from",
        "Hz",
        ValueKind::Float,
        DefaultValue::Required,
        "lowest frequency",
    ),
    key(
        "sweep.options",
        "to",
        "Hz",
        ValueKind::Float,
        DefaultValue::Required,
        "highest frequency",
    ),
    key(
        "sweep.options",
        "step",
        "Hz",
        ValueKind::Float,
        DefaultValue::Required,
        "frequency step",
    ),
    key(
        "sweep.options",
        "at",
        "m",
        ValueKind::Any("\"sleeper\", \"midspan\" or a position [m]"),
        DefaultValue::Value("\"sleeper\""),
        "force position",
    ),
    key(
        "sweep.options",
        "response",
        "m",
        ValueKind::Float,
        DefaultValue::Derived("the force position"),
        "rail response position",
    ),
    key(
        "sweep.options",
        "sleeper",
        "-",
        ValueKind::Int,
        DefaultValue::Derived("the sleeper nearest the force"),
        "index n of the sleeper (at x = n l) whose response is given",
    ),
    key(
        "sweep.options",
        "rail",
        "name",
        ValueKind::Choice(OPTION_RAILS),
        DefaultValue::Derived("both on one rail, left on two rails"),
        "which rails carry the force",
    ),
    // [sweep.set], [sweep.parameters]
    key(
        "sweep.set",
        "<key>",
        OF_THE_KEY,
        ValueKind::Any("a value of the key path"),
        DefaultValue::None,
        "a key path of the base scenario (pad.stiffness, load.0.speed) and its value in every run",
    ),
    key(
        "sweep.parameters",
        "<key>",
        OF_THE_KEY,
        ValueKind::Any(
            "a list [v1, v2, ...], a range { from, to, step } or { from, to, count, spacing }, or \
             samples { distribution, median, cov, samples, seed }",
        ),
        DefaultValue::Required,
        "a varied key path of the base scenario and its values",
    ),
    // The forms of one varied key path.
    key(
        PARAMETER_TABLE,
        "from",
        OF_THE_KEY,
        ValueKind::Float,
        DefaultValue::Required,
        "range: the first value",
    ),
    key(
        PARAMETER_TABLE,
        "to",
        OF_THE_KEY,
        ValueKind::Float,
        DefaultValue::Required,
        "range: the last value (a step that does not divide the range stops below it)",
    ),
    KeyDecl {
        allowed: Allowed::Positive,
        ..key(
            PARAMETER_TABLE,
            "step",
            OF_THE_KEY,
            ValueKind::Float,
            DefaultValue::None,
            "range { from, to, step }: the step between values (integers give integers)",
        )
    },
    KeyDecl {
        allowed: Allowed::IntAtLeast(1),
        ..key(
            PARAMETER_TABLE,
            "count",
            "count",
            ValueKind::Int,
            DefaultValue::None,
            "range { from, to, count }: the number of values",
        )
    },
    key(
        PARAMETER_TABLE,
        "spacing",
        "name",
        ValueKind::Choice(SPACINGS),
        DefaultValue::Value("\"linear\""),
        "range { from, to, count }: equal differences (linear) or equal ratios (log)",
    ),
    key(
        PARAMETER_TABLE,
        "distribution",
        "name",
        ValueKind::Choice(DISTRIBUTIONS),
        DefaultValue::None,
        "random samples of this distribution",
    ),
    KeyDecl {
        allowed: Allowed::Positive,
        ..key(
            PARAMETER_TABLE,
            "median",
            OF_THE_KEY,
            ValueKind::Float,
            DefaultValue::Required,
            "samples: the median of the distribution",
        )
    },
    KeyDecl {
        allowed: Allowed::Positive,
        ..key(
            PARAMETER_TABLE,
            "cov",
            "-",
            ValueKind::Float,
            DefaultValue::Required,
            "samples: the coefficient of variation (standard deviation / mean)",
        )
    },
    KeyDecl {
        allowed: Allowed::IntAtLeast(1),
        ..key(
            PARAMETER_TABLE,
            "samples",
            "count",
            ValueKind::Int,
            DefaultValue::Required,
            "samples: the number of samples",
        )
    },
    KeyDecl {
        allowed: Allowed::IntAtLeast(0),
        ..key(
            PARAMETER_TABLE,
            "seed",
            "-",
            ValueKind::Int,
            DefaultValue::Required,
            "samples: the seed of the random generator (the same seed gives the same samples everywhere)",
        )
    },
];

/// The sweep file's tables and keys.
pub static FAMILY: Family = Family {
    name: "sweep",
    tables: TABLES,
    keys: KEYS,
};

/// What the sweep table `table` takes: its keys in declaration order, then its sub-tables
/// (`[sweep]` takes base, command, metrics, combine, options, set, parameters).
pub fn takes(table: &str) -> Vec<&'static str> {
    let prefix = format!("{table}.");
    let keys = KEYS.iter().filter(|k| k.table == table).map(|k| k.key);
    let tables = TABLES.iter().filter_map(|t| {
        t.name
            .strip_prefix(prefix.as_str())
            .filter(|rest| !rest.contains('.'))
    });
    keys.chain(tables).collect()
}
