//! Plots of a result file: probe histories, load history and Fig. 2-style snapshot panels, as
//! PNG and SVG, drawn from the file read back (synthetic driver, tests/common/synthetic.rs).

#[path = "common/synthetic.rs"]
mod synthetic;

use std::path::Path;
use std::sync::atomic::AtomicBool;

use synthetic::SyntheticRun;
use trackdyn::output::hdf5::Hdf5Recorder;
use trackdyn::output::run_plots::{plot_result_file, plot_stems};
use trackdyn::Error;

fn write_run(path: &Path, run: &SyntheticRun) {
    let mut recorder = Hdf5Recorder::create(path, false).unwrap();
    run.run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
}

#[test]
fn result_file_gives_probe_load_and_snapshot_figures_in_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("run.h5");
    let run = SyntheticRun::default();
    write_run(&result, &run);
    let plots = dir.path().join("plots");
    let written = plot_result_file(&result, &plots, false).unwrap();
    let stems = plot_stems(run.probes.len(), run.loads, run.snapshot_times.len());
    assert_eq!(stems, ["probes", "loads", "snapshots"]);
    assert_eq!(written.len(), 2 * stems.len());
    for stem in &stems {
        let png = plots.join(format!("{stem}.png"));
        let image = image::open(&png).unwrap();
        assert_eq!(image.width(), 1000, "{stem}");
        let svg = std::fs::read_to_string(plots.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{stem}");
    }
    let svg = std::fs::read_to_string(plots.join("snapshots.svg")).unwrap();
    assert!(svg.contains("t = 0.002 s") && svg.contains("t = 0.0045 s") && svg.contains("+ down"));
    let svg = std::fs::read_to_string(plots.join("probes.svg")).unwrap();
    assert!(svg.contains("probe x = 0.3 m") && svg.contains("pad force [kN]"));

    // Not replaced without force; replaced with it.
    match plot_result_file(&result, &plots, false) {
        Err(Error::OutputExists(_)) => {}
        other => panic!("expected OutputExists, got {other:?}"),
    }
    plot_result_file(&result, &plots, true).unwrap();
    if std::env::var_os("TRACKDYN_KEEP_PLOTS").is_some() {
        let keep = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_plots");
        std::fs::create_dir_all(&keep).unwrap();
        for f in std::fs::read_dir(&plots).unwrap() {
            let f = f.unwrap();
            std::fs::copy(f.path(), keep.join(f.file_name())).unwrap();
        }
    }
}

#[test]
fn many_snapshots_are_paged_with_one_y_range() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("run.h5");
    let run = SyntheticRun {
        steps: 300,
        sleepers: 101,
        snapshot_times: (0..6).map(|k| 0.002 + 0.004 * k as f64).collect(),
        ..SyntheticRun::default()
    };
    write_run(&result, &run);
    let written = plot_result_file(&result, dir.path(), false).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"snapshots_01.png".to_string()));
    assert!(names.contains(&"snapshots_02.svg".to_string()));
    assert_eq!(names.len(), 8);
    // The 60 m track is cropped to where the rail moves, and the label says so.
    let svg = std::fs::read_to_string(dir.path().join("snapshots_02.svg")).unwrap();
    assert!(
        svg.contains("track -30 to 30 m"),
        "x label names the cropping"
    );
}
