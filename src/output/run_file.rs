//! A time-domain scenario run into its HDF5 result file: what `trackdyn run` does and what a
//! sweep does for each of its runs, in one place.
//!
//! [`simulation`] builds the run of a checked scenario; [`stream_to_file`] streams any run
//! (the simulator, or a synthetic driver in tests) into an [`Hdf5Recorder`], so that the file
//! appears under its final name only when the run is complete.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};
use crate::output::hdf5::Hdf5Recorder;
use crate::scenario::Scenario;
use crate::timedomain::{Recorder, RunSummary, Simulation};

/// The simulation of a run scenario: an input error (naming the scenario file) when it has no
/// `[time]` table, or when the run does not check out against its track.
pub fn simulation(scenario: &Scenario) -> Result<Simulation> {
    let in_file = |e: Error| Error::InFile {
        path: scenario.path.clone(),
        source: Box::new(crate::scenario::locate(e, &scenario.text)),
    };
    let spec = scenario.run.as_ref().ok_or_else(|| {
        in_file(Error::MissingParameter {
            key: "time".into(),
            allowed: "not a run scenario: it has no [time] table (see \
                      scenarios/impulse_above_sleeper.toml); frequency-domain commands take \
                      it as it is"
                .into(),
        })
    })?;
    Simulation::new(&scenario.track, spec).map_err(in_file)
}

/// Temporary files being written, for a Ctrl-C handler that must leave at once without
/// leaving them behind.
#[derive(Debug, Default)]
pub struct Temporaries(Mutex<Vec<PathBuf>>);

impl Temporaries {
    fn add(&self, path: &Path) {
        if let Ok(mut v) = self.0.lock() {
            v.push(path.to_path_buf());
        }
    }

    fn remove(&self, path: &Path) {
        if let Ok(mut v) = self.0.lock() {
            v.retain(|p| p != path);
        }
    }

    /// True when no temporary file is registered.
    pub fn is_empty(&self) -> bool {
        self.0.lock().map(|v| v.is_empty()).unwrap_or(true)
    }

    /// Removes every registered temporary file (for a handler that exits at once; it does not
    /// wait for a lock held elsewhere).
    pub fn remove_files(&self) {
        if let Ok(v) = self.0.try_lock() {
            for p in v.iter() {
                let _ = std::fs::remove_file(p);
            }
        }
    }
}

/// Streams a run into the HDF5 file `file` (an existing file is replaced only with `force`):
/// `run` drives the recorder it is given and must call `finish`. On error, or when `run`
/// returns without finishing the file, nothing stands under `file` and the temporary file is
/// removed. While the run goes on its temporary file is listed in `temporaries`.
pub fn stream_to_file<F>(
    file: &Path,
    force: bool,
    temporaries: Option<&Temporaries>,
    run: F,
) -> Result<RunSummary>
where
    F: FnOnce(&mut dyn Recorder) -> Result<RunSummary>,
{
    stream_to_temporary(file, force, temporaries, |recorder, _| run(recorder))
}

/// As [`stream_to_file`], `run` also given the path of the temporary file being written (a
/// checkpoint records it, [`crate::output::checkpoint`]).
pub fn stream_to_temporary<F>(
    file: &Path,
    force: bool,
    temporaries: Option<&Temporaries>,
    run: F,
) -> Result<RunSummary>
where
    F: FnOnce(&mut dyn Recorder, &Path) -> Result<RunSummary>,
{
    let mut recorder = Hdf5Recorder::create(file, force)?;
    let temporary = recorder.temporary_path().to_path_buf();
    if let Some(t) = temporaries {
        t.add(&temporary);
    }
    let result = run(&mut recorder, &temporary);
    let finished = recorder.is_finished();
    // Dropping an unfinished recorder removes its temporary file.
    drop(recorder);
    if let Some(t) = temporaries {
        t.remove(&temporary);
    }
    match result {
        Ok(_) if !finished => Err(Error::Output(format!(
            "the simulation ended without completing its output: {} was not written",
            file.display()
        ))),
        other => other,
    }
}
