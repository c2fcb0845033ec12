//! Resumption of an interrupted sweep, through the library (the same folder and execution
//! functions as `trackdyn sweep`). In a test binary of its own: the runs are written by this
//! process, and a child process forked meanwhile by another test would inherit the HDF5 file
//! locks of the files being written.

mod common;

use std::sync::atomic::{AtomicBool, Ordering};

use common::sweeps::{copy_of_shipped, REDUCED};
use trackdyn::output::run_file::Temporaries;
use trackdyn::sweep::execute::{execute, Progress};
use trackdyn::sweep::folder::Folder;
use trackdyn::sweep::summary::collect;
use trackdyn::sweep::Sweep;

/// A sweep cancelled after a few runs (as by Ctrl-C) keeps its complete runs; started again it
/// runs only the others and gives the summary of an uninterrupted sweep, byte for byte.
#[test]
fn an_interrupted_sweep_resumes_and_gives_the_same_summary() {
    let dir = tempfile::tempdir().unwrap();
    let parameters =
        "\"pad.stiffness\" = [1.3e8, 2.6e8, 5.2e8]\n\"load.0.speed\" = [20.0, 40.0, 60.0, 80.0]\n";
    let file = copy_of_shipped(
        dir.path(),
        "pad_stiffness_speed.toml",
        &REDUCED,
        Some(parameters),
    );
    let sweep = Sweep::from_file(&file).unwrap();
    assert_eq!(sweep.runs.len(), 12);
    let all: Vec<usize> = (0..12).collect();
    let temporaries = Temporaries::default();

    let whole = Folder::create(&dir.path().join("whole"), &sweep).unwrap();
    let never = AtomicBool::new(false);
    let outcome = execute(&sweep, &whole, &all, Some(2), &|_| {}, &never, &temporaries).unwrap();
    assert_eq!(outcome.ran, all);
    let expected = collect(&sweep, &whole).unwrap();
    assert!(expected.is_complete());

    let folder = Folder::create(&dir.path().join("interrupted"), &sweep).unwrap();
    let cancel = AtomicBool::new(false);
    let stop_after_four = |p: Progress| {
        if p.finished >= 4 {
            cancel.store(true, Ordering::SeqCst);
        }
    };
    let first = execute(
        &sweep,
        &folder,
        &all,
        Some(2),
        &stop_after_four,
        &cancel,
        &temporaries,
    )
    .unwrap();
    assert!(first.cancelled);
    assert!(first.ran.len() >= 4 && first.ran.len() < 12, "{first:?}");
    assert!(first.failed.is_empty());
    assert!(temporaries.is_empty());
    // No temporary file is left beside the complete runs.
    let names: Vec<String> = std::fs::read_dir(folder.runs_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), first.ran.len(), "{names:?}");
    let partial = collect(&sweep, &folder).unwrap();
    assert_eq!(partial.summary.runs, first.ran);
    assert_eq!(partial.missing.len(), 12 - first.ran.len());
    let stamp = |run: usize| {
        std::fs::metadata(folder.result_file(run))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before: Vec<_> = first.ran.iter().map(|&r| stamp(r)).collect();

    // Started again (a new process would open the folder the same way).
    let folder = Folder::create(&dir.path().join("interrupted"), &sweep).unwrap();
    let second = execute(
        &sweep,
        &folder,
        &all,
        Some(1),
        &|_| {},
        &never,
        &temporaries,
    )
    .unwrap();
    assert_eq!(second.skipped, first.ran);
    assert_eq!(second.ran.len() + first.ran.len(), 12);
    assert!(!second.cancelled);
    let after: Vec<_> = first.ran.iter().map(|&r| stamp(r)).collect();
    assert_eq!(before, after, "complete runs were run again");
    let resumed = collect(&sweep, &folder).unwrap();
    assert_eq!(resumed.summary, expected.summary);
    assert_eq!(
        trackdyn::sweep::summary_file::csv_text(&resumed.summary),
        trackdyn::sweep::summary_file::csv_text(&expected.summary)
    );
}
