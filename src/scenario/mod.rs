//! Scenario files (TOML): the schema, its parsing and its checks.
//!
//! A scenario holds the track tables `[track]`, `[rail]`, `[pad]`, `[sleeper]`, `[ballast]`
//! and, for a time-domain run, `[mesh]`, `[time]`, `[[load]]`, `[output]`, the supports
//! (`[[zone]]`, `[variation]`, `[[hanging_sleeper]]`) and the vehicle tables; a file with
//! `[time]` gives [`Scenario::run`]. Every key is declared once in [`schema`] (unit, default,
//! allowed values, meaning; `trackdyn keys` prints them); unknown keys and keys of another
//! kind are errors, every value is checked and an error names the key, the value, what is
//! allowed and the file's line.

use std::path::{Path, PathBuf};

pub mod keypath;
pub mod pad;
pub mod plausible;
pub mod run;
pub mod schema;
pub mod supports;
pub mod syntax;
pub mod track;
pub mod vehicles;

use crate::error::{Error, Result};
use crate::timedomain::scenario::RunSpec;
use crate::track::Track;
use schema::Document;

/// A parsed and checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The file's text, kept for provenance (written into result files).
    pub text: String,
    /// The track.
    pub track: Track,
    /// The time-domain run, when the file has a `[time]` table.
    pub run: Option<RunSpec>,
    /// The implausible values of the file ([`plausible::check`]), in the order of its keys:
    /// printed by every command that reads the scenario (a run also records them).
    pub warnings: Vec<crate::warning::Warning>,
}

impl Scenario {
    /// Checks that the track is periodic, as the Floquet (frequency-domain) commands need: an
    /// uneven `[sleeper] spacing` (a list of spans) is an error naming the key.
    pub fn require_periodic(&self) -> Result<()> {
        match self.run.as_ref().and_then(|r| r.spans.as_ref()) {
            None => Ok(()),
            Some(spans) => Err(Error::invalid(
                "sleeper.spacing",
                format!("(a list of {})", spans.len()),
                "the Floquet (frequency-domain) commands need one periodic spacing [m]; a list \
                 of spans is for the finite track of trackdyn run, static and fe-receptance",
            )),
        }
    }

    /// Reads, parses and checks a scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: format!("cannot read the scenario file: {e}"),
        })?;
        // Binary content (a result file, an image) is named, never shown.
        if let Some(message) = syntax::binary_content(&bytes) {
            return Err(Error::Parse {
                path: path.to_path_buf(),
                message,
            });
        }
        let text = String::from_utf8(bytes).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: format!("not a TOML scenario: {e}"),
        })?;
        Self::from_str(&text, path)
    }

    /// Parses and checks scenario text; `path` is used in messages only. Every key is read
    /// against its declaration in [`schema`]; errors name the key path, the value, what is
    /// allowed and the key's line.
    pub fn from_str(text: &str, path: &Path) -> Result<Self> {
        let doc = Document::parse(text, path)?;
        let in_file = |e: Error| match e {
            Error::Parse { .. } | Error::MissingTable { .. } => e,
            other => Error::InFile {
                path: path.to_path_buf(),
                source: Box::new(doc.locate(other)),
            },
        };
        let root = doc.root();
        root.finish().map_err(in_file)?;
        let parts = track::read_track(&root).map_err(in_file)?;
        let run = run::read_run(&root, &parts.track, parts.spans.as_deref(), path, text)
            .map_err(in_file)?;
        Ok(Scenario {
            path: path.to_path_buf(),
            text: text.to_string(),
            track: parts.track,
            run,
            warnings: plausible::check(&doc),
        })
    }
}

/// Adds the line of the offending key (found in the scenario text) to an error.
///
/// The line comes from the TOML parser's spans ([`Document::line`]), else from a plain scan.
pub fn locate(error: Error, text: &str) -> Error {
    error.with_line(|key| {
        Document::parse(text, Path::new(""))
            .ok()
            .and_then(|doc| doc.line(key))
            .or_else(|| find_key_line(text, key))
    })
}

/// 1-based line of `table.key` (dotted path; the last part is the key, the rest the table
/// header) in TOML text, if it can be found by a plain scan of `[table]` headers and
/// `key = value` lines. Array-of-tables headers (`[[load]]`) match the first such table
/// unless the path carries an index (`load[1].force`).
pub fn find_key_line(text: &str, dotted: &str) -> Option<usize> {
    let (table, key) = match dotted.rsplit_once('.') {
        Some((t, k)) => (t, k),
        None => ("", dotted),
    };
    let (table_name, index) = match table.split_once('[') {
        Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
        None => (table, None),
    };
    let mut in_table = table_name.is_empty();
    let mut seen = 0usize;
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            let name = line
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            in_table = name == table_name;
            if in_table && line.starts_with("[[") {
                in_table = index.map_or(seen == 0, |i| i == seen);
                seen += 1;
            }
            continue;
        }
        if in_table {
            if let Some((k, _)) = line.split_once('=') {
                if k.trim() == key {
                    return Some(n + 1);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_lines_of_keys_in_tables() {
        let text = "[rail]\nbeam = \"x\"\n\n[pad]\nstiffness = 1\n[[load]]\nforce=1\n[[load]]\nforce = 2\n";
        assert_eq!(find_key_line(text, "pad.stiffness"), Some(5));
        assert_eq!(find_key_line(text, "rail.beam"), Some(2));
        assert_eq!(find_key_line(text, "load.force"), Some(7));
        assert_eq!(find_key_line(text, "load[1].force"), Some(9));
        assert_eq!(find_key_line(text, "pad.damping"), None);
    }
}
