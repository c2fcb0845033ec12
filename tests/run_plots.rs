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
    // The synthetic loads move (20 m/s): a deflection bowl too.
    let stems = plot_stems(
        "run",
        run.probes.len(),
        run.loads,
        true,
        run.snapshot_times.len(),
    );
    assert_eq!(
        stems,
        ["run_probes", "run_bowl", "run_loads", "run_snapshots"]
    );
    assert_eq!(written.len(), 2 * stems.len());
    for stem in &stems {
        let png = plots.join(format!("{stem}.png"));
        let image = image::open(&png).unwrap();
        assert_eq!(image.width(), 1000, "{stem}");
        let svg = std::fs::read_to_string(plots.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{stem}");
    }
    let svg = std::fs::read_to_string(plots.join("run_snapshots.svg")).unwrap();
    assert!(svg.contains("t = 2 ms") && svg.contains("t = 4.5 ms") && svg.contains("+ down"));
    let svg = std::fs::read_to_string(plots.join("run_probes.svg")).unwrap();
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
    assert!(names.contains(&"run_snapshots_01.png".to_string()));
    assert!(names.contains(&"run_snapshots_02.svg".to_string()));
    // probes, bowl, loads and two snapshot pages.
    assert_eq!(names.len(), 10);
    // The 60 m track is cropped to where the rail moves, and the label says so.
    let svg = std::fs::read_to_string(dir.path().join("run_snapshots_02.svg")).unwrap();
    assert!(
        svg.contains("track -30 to 30 m"),
        "x label names the cropping"
    );
}

/// Issue 7, item 4: the probe histories are drawn over the window where the response lives
/// (the title says so), a sleeper watched by two probes is one curve with one legend entry,
/// and a moving load gives the deflection bowl against the load's relative position.
#[test]
fn plots_show_the_response_window_one_entry_per_sleeper_and_the_bowl() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("run.h5");
    // 1 s of a response decaying as exp(-20 t) (tests/common/synthetic.rs): it falls below
    // 1 % of its peak (0.92 mm, near 4.6 ms) after about 0.23 s. Probes at 0 and 0.2 m watch
    // the same sleeper (x = 0).
    let run = SyntheticRun {
        steps: 10_000,
        probes: vec![0.0, 0.2, -1.2],
        snapshot_times: Vec::new(),
        ..SyntheticRun::default()
    };
    write_run(&result, &run);
    let plots = dir.path().join("plots");
    plot_result_file(&result, &plots, false).unwrap();
    let svg = std::fs::read_to_string(plots.join("run_probes.svg")).unwrap();
    let title = svg
        .split('>')
        .map(str::trim_start)
        .find(|t| t.starts_with("Rail displacement at the probes"))
        .unwrap_or_else(|| panic!("no probe title in the SVG"));
    println!("{title}");
    assert!(
        title.contains(", first 0.2") && title.contains(" s of 1 s"),
        "{title}"
    );
    assert!(title.contains("below 1 % of the peak after 0.2"), "{title}");
    // One legend entry per sleeper, in the sleeper and the pad panel.
    assert_eq!(
        svg.matches("sleeper x = 0 m (probes x = 0, 0.2 m)").count(),
        2
    );
    assert_eq!(
        svg.matches("sleeper x = -1.2 m (probe x = -1.2 m)").count(),
        2
    );
    assert!(svg.contains("rail displacement [mm]") && svg.contains("pad force [kN]"));
    // The loads move at 20 m/s: the bowl.
    let bowl = std::fs::read_to_string(plots.join("run_bowl.svg")).unwrap();
    assert!(bowl.contains("Deflection bowl"), "no bowl title");
    assert!(bowl.contains("(72 km/h towards +x)"));
    assert!(bowl.contains("x_load - x [m]"));
}

fn file_names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Issue 20, item 3: the plots carry the result file's name, so two runs of other names
/// plotted into one folder keep both runs' plots, and each run's are refused without force
/// only where they are its own.
#[test]
fn two_runs_into_one_plot_folder_keep_both_runs_plots() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("plots");
    let run = SyntheticRun::default();
    let (first, second) = (dir.path().join("first.h5"), dir.path().join("second.h5"));
    write_run(&first, &run);
    write_run(&second, &run);
    let a = plot_result_file(&first, &plots, false).unwrap();
    // The second run needs no force: none of its names exist.
    let b = plot_result_file(&second, &plots, false).unwrap();
    assert_eq!(a.len(), b.len());
    let names = file_names(&plots);
    assert_eq!(names.len(), a.len() + b.len(), "{names:?}");
    for stem in ["probes", "bowl", "loads", "snapshots"] {
        for ext in ["png", "svg"] {
            assert!(names.contains(&format!("first_{stem}.{ext}")), "{names:?}");
            assert!(names.contains(&format!("second_{stem}.{ext}")), "{names:?}");
        }
    }
    // A rerun of the first without force is refused, naming one of its files.
    match plot_result_file(&first, &plots, false) {
        Err(Error::OutputExists(p)) => {
            assert!(p
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("first_"))
        }
        other => panic!("expected OutputExists, got {other:?}"),
    }
}

/// Issue 20, item 3: a rerun of the same name with fewer snapshots (6 snapshots: two pages;
/// then 3: one figure) leaves none of its older pages, and another run's pages stay.
#[test]
fn a_rerun_with_fewer_snapshots_leaves_no_stale_pages() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("plots");
    let many = SyntheticRun {
        snapshot_times: (0..6).map(|k| 0.002 + 0.001 * k as f64).collect(),
        ..SyntheticRun::default()
    };
    let result = dir.path().join("a.h5");
    write_run(&result, &many);
    let other = dir.path().join("a_b.h5");
    write_run(&other, &many);
    plot_result_file(&result, &plots, false).unwrap();
    plot_result_file(&other, &plots, false).unwrap();
    // A file of the user's beside them that only looks alike is not touched either.
    std::fs::write(plots.join("a_snapshots_01.txt"), b"notes").unwrap();
    assert!(plots.join("a_snapshots_02.png").exists());

    std::fs::remove_file(&result).unwrap();
    write_run(&result, &SyntheticRun::default());
    let written = plot_result_file(&result, &plots, true).unwrap();
    let names = file_names(&plots);
    let own: Vec<&String> = names
        .iter()
        .filter(|n| n.starts_with("a_") && !n.starts_with("a_b_"))
        .collect();
    assert_eq!(own.len(), written.len() + 1, "{own:?}");
    assert!(names.contains(&"a_snapshots.png".to_string()), "{names:?}");
    assert!(
        !names
            .iter()
            .any(|n| n.starts_with("a_snapshots_0") && !n.ends_with(".txt")),
        "stale pages left: {names:?}"
    );
    assert!(names.contains(&"a_snapshots_01.txt".to_string()));
    for page in [
        "a_b_snapshots_01.png",
        "a_b_snapshots_02.svg",
        "a_b_probes.png",
    ] {
        assert!(names.contains(&page.to_string()), "{page}: {names:?}");
    }
}
