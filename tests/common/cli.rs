//! The trackdyn binary run from the command-line tests: a scenario text written to `s.toml` in
//! a directory, `trackdyn COMMAND s.toml OPTIONS... [--out FILE]`, and what came of it (exit
//! code, stdout, stderr, the output file, the files the run left beside the scenario).

use std::path::{Path, PathBuf};
use std::process::Command;

/// What one run of the binary gave.
pub struct Outcome {
    /// The exit code (-1 when the process was killed by a signal).
    pub code: i32,
    /// Standard output (lossy UTF-8).
    pub stdout: String,
    /// Standard error (lossy UTF-8).
    pub stderr: String,
    /// The bytes of the `--out` file, when the run left one.
    pub out: Option<Vec<u8>>,
    /// The files the run added to its directory (whatever their names).
    pub new_files: Vec<PathBuf>,
}

impl Outcome {
    /// Whether the run left its `--out` file.
    pub fn out_exists(&self) -> bool {
        self.out.is_some()
    }

    /// Requires a refusal: exit code 2 and each of `needles` in stderr (`what`, such as the
    /// arguments and ": ", leads the messages).
    #[track_caller]
    pub fn assert_refused(&self, what: &str, needles: &[&str]) {
        assert_eq!(self.code, 2, "{what}exit code; stderr: {}", self.stderr);
        for n in needles {
            assert!(
                self.stderr.contains(n),
                "{what}stderr lacks {n:?}: {}",
                self.stderr
            );
        }
    }

    /// The `--out` file parsed as JSON, when the run left one (panics when it is not JSON).
    pub fn out_json(&self) -> Option<serde_json::Value> {
        self.out
            .as_ref()
            .map(|bytes| serde_json::from_slice(bytes).unwrap())
    }
}

/// `trackdyn ARGS[0] s.toml ARGS[1..] --out result.json` on `text`, in a fresh temporary
/// directory.
pub fn run(text: &str, args: &[&str]) -> Outcome {
    run_out(text, args, "result.json")
}

/// [`run`] with the output file named `out`.
pub fn run_out(text: &str, args: &[&str], out: &str) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    run_in(dir.path(), text, args, Some(out))
}

/// `trackdyn ARGS[0] DIR/s.toml ARGS[1..]`, followed by `--out DIR/OUT` when `out` is given,
/// with `text` written to `DIR/s.toml` (files already in `dir` stay; they are not counted as
/// new).
pub fn run_in(dir: &Path, text: &str, args: &[&str], out: Option<&str>) -> Outcome {
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, text).unwrap();
    let before = files(dir);
    let mut command = Command::new(env!("CARGO_BIN_EXE_trackdyn"));
    command.arg(args[0]).arg(&scenario).args(&args[1..]);
    let out = out.map(|name| dir.join(name));
    if let Some(out) = &out {
        command.arg("--out").arg(out);
    }
    let o = command.output().unwrap();
    Outcome {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        out: out.and_then(|out| std::fs::read(out).ok()),
        new_files: files(dir)
            .into_iter()
            .filter(|f| !before.contains(f))
            .collect(),
    }
}

/// `trackdyn ARGS` with `dir` as the working directory (the arguments name their files; `out`
/// is `None` and `new_files` empty, the run having no `--out` of its own).
pub fn run_args_in(dir: &Path, args: &[&str]) -> Outcome {
    let o = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    Outcome {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        out: None,
        new_files: Vec::new(),
    }
}

/// `trackdyn ARGS[0] FILE ARGS[1..] --json`, required to succeed: the document it prints.
#[track_caller]
pub fn json(args: &[&str], file: &Path) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .arg(args[0])
        .arg(file)
        .args(&args[1..])
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The paths in `dir`, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paths.sort();
    paths
}

/// The arguments of a short `fe-receptance` (two frequencies above the middle sleeper), for
/// the checks that a command refuses a scenario.
pub const SHORT_FE_RECEPTANCE: [&str; 9] = [
    "fe-receptance",
    "--at",
    "0",
    "--from",
    "10",
    "--to",
    "20",
    "--step",
    "10",
];
