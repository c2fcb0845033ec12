//! Error types of the library. The library never prints and never exits: every failure is
//! returned as an [`Error`] that names what was wrong, the offending value and what is allowed.

use std::path::PathBuf;

/// Everything that can go wrong in trackdyn.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A model or scenario parameter is outside its allowed range.
    #[error("invalid value for `{key}`: {value} ({allowed}){}", line_suffix(*.line))]
    InvalidParameter {
        /// Dotted key path, e.g. `pad.stiffness`.
        key: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        allowed: String,
        /// 1-based line of the scenario file where the key stands, if known.
        line: Option<usize>,
    },
    /// A required parameter is missing.
    #[error("missing key `{key}`: {allowed}")]
    MissingParameter {
        /// Dotted key path.
        key: String,
        /// What must be given.
        allowed: String,
    },
    /// A table the scenario must have is absent (it has no line to point at).
    #[error("no [{table}] table in {}: a scenario needs one ({meaning})", path.display())]
    MissingTable {
        /// The scenario file.
        path: PathBuf,
        /// The table's name, e.g. `sleeper`.
        table: String,
        /// What the table holds.
        meaning: String,
    },
    /// The scenario file is not valid TOML or does not follow the schema
    /// (unknown key, wrong type); the message carries line and column.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A scenario error located in a file.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: Box<Error>,
    },
    /// An output file exists and `--force` was not given.
    #[error("output file {0} exists: pass --force to replace it")]
    OutputExists(PathBuf),
    /// Input/output failure.
    #[error("{context}: {source}")]
    Io {
        /// What was being done.
        context: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A numerical failure (singular system, blow-up).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A run was cancelled by its caller (cancel flag, e.g. Ctrl-C).
    #[error("run cancelled at step {step} (t = {time} s)")]
    Cancelled {
        /// The last completed step.
        step: usize,
        /// Its time [s].
        time: f64,
    },
    /// Output writing failed (HDF5, plot, JSON).
    #[error("output: {0}")]
    Output(String),
    /// An error of one run of a sweep: which run, its varied values, and the error.
    #[error("run {run} of the sweep ({values}): {source}")]
    Variant {
        /// Index of the run (0-based, the `run` column of the summary).
        run: usize,
        /// The varied key paths and their values, e.g. `pad.stiffness = 2.6e8`.
        values: String,
        /// The error.
        #[source]
        source: Box<Error>,
    },
    /// A sweep folder that holds another sweep (its manifest or a run file does not belong to
    /// the sweep at hand).
    #[error("{path}: {message}")]
    OtherSweep {
        /// The folder or file.
        path: PathBuf,
        /// What does not match.
        message: String,
    },
}

fn line_suffix(line: Option<usize>) -> String {
    match line {
        Some(l) => format!(" at line {l}"),
        None => String::new(),
    }
}

impl Error {
    /// An [`Error::InvalidParameter`] without a line gets the line `line_of(key)` finds; any
    /// other error is returned as it is.
    pub fn with_line(self, line_of: impl FnOnce(&str) -> Option<usize>) -> Error {
        match self {
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line: None,
            } => {
                let line = line_of(&key);
                Error::InvalidParameter {
                    key,
                    value,
                    allowed,
                    line,
                }
            }
            other => other,
        }
    }

    /// Shorthand for an [`Error::InvalidParameter`] without a line.
    pub fn invalid(key: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        Error::InvalidParameter {
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
            line: None,
        }
    }

    /// The error with its key (a field name such as `youngs_modulus`) inside `prefix`
    /// (`rail.youngs_modulus`): how a caller that owns the field names it. Other errors are
    /// returned unchanged.
    pub fn within(self, prefix: &str) -> Error {
        let join = |key: String| {
            if key.is_empty() {
                prefix.to_string()
            } else {
                format!("{prefix}.{key}")
            }
        };
        match self {
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line,
            } => Error::InvalidParameter {
                key: join(key),
                value,
                allowed,
                line,
            },
            Error::MissingParameter { key, allowed } => Error::MissingParameter {
                key: join(key),
                allowed,
            },
            other => other,
        }
    }

    /// The error with its key renamed by `pairs` (`(name, new name)`, e.g. a library argument
    /// `from_hz` and the option `--from` that carried it): an exact key is renamed, and each
    /// name is replaced in the allowed text. Other errors are returned unchanged.
    pub fn renamed(self, pairs: &[(&str, &str)]) -> Error {
        let key_of = |key: String| {
            pairs
                .iter()
                .find(|(from, _)| *from == key)
                .map_or(key, |(_, to)| to.to_string())
        };
        let text_of = |mut text: String| {
            for (from, to) in pairs {
                text = text.replace(from, to);
            }
            text
        };
        match self {
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line,
            } => Error::InvalidParameter {
                key: key_of(key),
                value,
                allowed: text_of(allowed),
                line,
            },
            Error::MissingParameter { key, allowed } => Error::MissingParameter {
                key: key_of(key),
                allowed: text_of(allowed),
            },
            other => other,
        }
    }

    /// True when the error is the user's input (exit code 2) rather than a failure of the
    /// program or of the machine.
    pub fn is_input_error(&self) -> bool {
        match self {
            Error::InvalidParameter { .. }
            | Error::MissingParameter { .. }
            | Error::MissingTable { .. }
            | Error::Parse { .. }
            | Error::OutputExists(_)
            | Error::OtherSweep { .. } => true,
            Error::InFile { source, .. } | Error::Variant { source, .. } => source.is_input_error(),
            _ => false,
        }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(key: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            &format!("must be a finite number > 0 {unit}"),
        ))
    }
}

/// Checks that `value` is finite and not negative.
pub fn require_non_negative(key: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            &format!("must be a finite number >= 0 {unit}"),
        ))
    }
}
