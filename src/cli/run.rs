//! `trackdyn run SCENARIO [--out FILE] [--force] [--plot DIR] [--quiet] [--checkpoint-every N]
//! [--resume]`: time-domain simulation of a run scenario into an HDF5 result file, with a
//! progress bar on stderr, Ctrl-C handling, optional plots, checkpoints that let a killed run
//! continue ([`trackdyn::output::checkpoint`]) and a one-line summary on stdout.
//!
//! The flow does not depend on the simulator except through [`simulate`], which turns the
//! scenario file into a [`Prepared`] run; everything else (output file, plots, progress,
//! Ctrl-C, summary, exit codes) is in [`run_prepared`] and tested with a synthetic driver.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trackdyn::output::checkpoint::{self, CheckpointPlan, CheckpointRecorder, Identity};
use trackdyn::output::run_file::{self, Temporaries};
use trackdyn::output::run_plots;
use trackdyn::timedomain::{OutputSettings, Recorder, RunSummary, Simulation};

use super::{CliResult, Failure};

mod wheels;

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Run scenario file (TOML).
    pub scenario: PathBuf,
    /// Result file (HDF5); overrides `[output] file` of the scenario. Both are taken from the
    /// working directory when relative, as `--plot` is.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Replace an existing result file and existing plot files.
    #[arg(long)]
    pub force: bool,
    /// Also write plots (PNG and SVG) of the result into this folder, named after the result
    /// file (`NAME.h5` gives `NAME_probes.png`, ...): runs of other names share a folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// No progress bar (errors and the one-line summary are still printed).
    #[arg(long, short)]
    pub quiet: bool,
    /// Every N steps (N >= 1), write the whole state of the run beside the result file
    /// (FILE.checkpoint, with the rows recorded so far in FILE.rows), so that a run that is
    /// killed can be continued with --resume. Both are removed when the run is complete.
    #[arg(long, value_name = "N", value_parser = checkpoint_interval)]
    pub checkpoint_every: Option<usize>,
    /// Continue a run that was stopped (killed, Ctrl-C, a crash) from its last checkpoint
    /// beside the result file: the result file is the one the uninterrupted run would have
    /// written. Refused when there is no checkpoint or it is of another scenario. Checkpoints
    /// go on at the interrupted run's interval unless --checkpoint-every is given.
    #[arg(long)]
    pub resume: bool,
}

/// `--checkpoint-every N`: a number of steps, at least 1.
fn checkpoint_interval(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "`{text}` is not a number of steps of at least 1 (a checkpoint every N steps)"
        )),
    }
}

/// The simulation's run method: drives a recorder, reports progress (step, total steps) and
/// stops when the flag is set. On cancel or failure it returns an error without calling
/// `Recorder::finish`.
pub type RunFn = Box<
    dyn FnOnce(
        &mut dyn Recorder,
        &mut dyn FnMut(usize, usize),
        &AtomicBool,
    ) -> trackdyn::Result<RunSummary>,
>;

/// A run scenario parsed and checked, with its simulation built, ready to run.
pub struct Prepared {
    /// What the scenario asks to record (`[output]`); `file` may be overridden by `--out`.
    pub output: OutputSettings,
    /// The checkpoints of the run (`--checkpoint-every`, `--resume`); `None`: none.
    pub checkpoint: Option<CheckpointPlan>,
    /// What the summary line repeats of the run (speeds, loads, warnings before the run).
    pub facts: RunFacts,
    /// Runs the simulation.
    pub run: RunFn,
}

/// What the summary line repeats of a run: its speeds and loads (so that a unit slip shows)
/// and the number of warnings printed before it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunFacts {
    /// The distinct speeds of the moving loads and vehicles [m/s].
    pub speeds: Vec<f64>,
    /// The distinct loads [N]: forces of the loads (peak, amplitude) and static wheel loads of
    /// the vehicles (per wheel).
    pub loads: Vec<f64>,
    /// The warnings printed before the run.
    pub warnings: usize,
}

impl RunFacts {
    /// The facts of `simulation`'s run.
    pub fn of(simulation: &Simulation) -> RunFacts {
        use trackdyn::fe::loads::LoadKind;
        let spec = simulation.spec();
        let mut facts = RunFacts {
            warnings: simulation.warnings().len(),
            ..RunFacts::default()
        };
        let push = |list: &mut Vec<f64>, v: f64| {
            if !list.iter().any(|&x| (x - v).abs() <= 1e-9 * v.abs()) {
                list.push(v);
            }
        };
        for load in &spec.loads {
            let force = match load.kind {
                LoadKind::Impulse { peak, .. } => peak,
                LoadKind::Harmonic { amplitude, .. } => amplitude,
                LoadKind::Moving { force, speed, .. } => {
                    push(&mut facts.speeds, speed.abs());
                    force
                }
            };
            push(&mut facts.loads, force.abs());
        }
        for setup in &spec.interaction.vehicles {
            push(&mut facts.speeds, setup.vehicle.speed);
            for f in setup
                .vehicle
                .model()
                .static_wheel_loads()
                .unwrap_or_default()
            {
                push(&mut facts.loads, f);
            }
        }
        facts
    }
}

/// Parses and checks the run scenario of `args` and builds the simulation (the library's
/// [`run_file::simulation`], which sweeps use too); with `--resume`, reads its checkpoint.
/// Input errors come back as `trackdyn::Error`s whose `is_input_error()` is true, so that they
/// exit with code 2 before any file is created.
fn simulate(args: &RunArgs) -> Result<Prepared, Failure> {
    let scenario = trackdyn::scenario::Scenario::from_file(&args.scenario)?;
    super::memory::refuse_beyond_available(&scenario, trackdyn::timedomain::memory::Work::Run)?;
    let mut simulation = run_file::simulation(&scenario)?;
    let spec = simulation.spec().clone();
    let file = args.out.clone().unwrap_or_else(|| spec.output.file.clone());
    let mut plan = checkpoint_plan(args, &file, &simulation)?;
    let every = plan.as_ref().map(|p| p.every);
    let resume = plan
        .as_mut()
        .and_then(|p| p.resume.as_mut())
        .map(|r| std::mem::take(&mut r.state));
    // What is legal but unwise: said before the run (the progress bar is not drawn yet), and
    // recorded in the result file by the simulation.
    for warning in simulation.warnings() {
        eprintln!("warning: {warning}");
    }
    let facts = RunFacts::of(&simulation);
    if simulation.model().pad.is_fitted() {
        eprintln!("{}", simulation.pad_note());
    }
    Ok(Prepared {
        output: spec.output.clone(),
        checkpoint: plan,
        facts,
        run: Box::new(move |recorder, progress, cancel| {
            simulation.run_resumable(resume.as_ref(), every, recorder, progress, cancel)
        }),
    })
}

/// The checkpoints `args` ask of the run of `simulation` into `file`: `None` without
/// `--checkpoint-every` and `--resume`. With `--resume`, the checkpoint read back and checked
/// against the run; without, an existing checkpoint of `file` is refused unless `--force` (it
/// would be replaced).
fn checkpoint_plan(
    args: &RunArgs,
    file: &Path,
    simulation: &Simulation,
) -> Result<Option<CheckpointPlan>, Failure> {
    if !args.resume && args.checkpoint_every.is_none() {
        return Ok(None);
    }
    let identity = Identity::of(simulation);
    let resume = if args.resume {
        Some(checkpoint::read_checkpoint(file, &identity)?)
    } else {
        let existing = checkpoint::checkpoint_path(file);
        if existing.exists() && !args.force {
            return Err(Failure::input(format!(
                "a checkpoint {} of an interrupted run exists: continue that run with --resume, \
                 or pass --force to start over (the checkpoint is replaced)",
                existing.display()
            )));
        }
        None
    };
    let every = args
        .checkpoint_every
        .or(resume.as_ref().map(|r| r.every))
        .unwrap_or(1);
    Ok(Some(CheckpointPlan {
        result: file.to_path_buf(),
        identity,
        every,
        resume,
    }))
}

/// State shared with the Ctrl-C handler.
#[derive(Debug, Default)]
pub struct Interrupt {
    /// Set by the first Ctrl-C: the simulation stops at its next step.
    pub cancel: AtomicBool,
    /// The temporary result files being written; a second Ctrl-C removes them and exits at
    /// once.
    pub temporaries: Temporaries,
}

/// Installs the Ctrl-C handler: the first Ctrl-C sets `interrupt.cancel`, a second one removes
/// the temporary files and exits at once.
pub fn install_interrupt(interrupt: &Arc<Interrupt>, what: &'static str) -> CliResult {
    let shared = Arc::clone(interrupt);
    ctrlc::set_handler(move || {
        if shared.cancel.swap(true, Ordering::SeqCst) {
            // Second Ctrl-C: the run did not stop in time; leave now, without a partial file.
            shared.temporaries.remove_files();
            eprintln!("\ninterrupted again: exiting without waiting for the {what} to stop");
            std::process::exit(1);
        }
    })
    .map_err(|e| Failure {
        message: format!("cannot install the Ctrl-C handler: {e}"),
        code: 1,
    })
}

/// `trackdyn run`: builds the simulation, installs the Ctrl-C handler, runs and prints the
/// summary line on stdout.
pub fn execute(args: RunArgs) -> CliResult {
    let prepared = simulate(&args)?;
    let interrupt = Arc::new(Interrupt::default());
    install_interrupt(&interrupt, "run")?;
    let summary = run_prepared(&args, prepared, &interrupt)?;
    println!("{summary}");
    Ok(())
}

/// Runs a prepared simulation as `trackdyn run` does: checks that the result file (and plot
/// files) may be written, streams the run into the HDF5 file with a progress bar, writes the
/// plots and returns the summary line (with vehicles, a line per wheel after it). On Ctrl-C
/// (`interrupt.cancel` set) or failure no result file is left under its final name.
pub fn run_prepared(
    args: &RunArgs,
    prepared: Prepared,
    interrupt: &Interrupt,
) -> Result<String, Failure> {
    let cancel = &interrupt.cancel;
    let Prepared {
        output,
        checkpoint,
        facts,
        run,
    } = prepared;
    let file = args.out.clone().unwrap_or_else(|| output.file.clone());
    if let Some(dir) = &args.plot {
        run_plots::check_plots_writable(dir, &file, args.force)?;
    }
    let bar = progress_bar(args.quiet);
    let mut length = 0;
    // Called every step: touch the bar only every 64th step (and at the end).
    let mut progress = |step: usize, total: usize| {
        if step % 64 == 0 || step == total {
            if total != length {
                length = total;
                bar.set_length(total as u64);
            }
            bar.set_position(step as u64);
        }
    };
    let temporaries = Some(&interrupt.temporaries);
    let result = run_file::stream_to_temporary(&file, args.force, temporaries, |r, temporary| {
        match &checkpoint {
            Some(plan) => {
                let mut recorder = CheckpointRecorder::new(r, plan, temporary)?;
                run(&mut recorder, &mut progress, cancel)
            }
            None => run(r, &mut progress, cancel),
        }
    });
    bar.finish_and_clear();

    // A stopped run that left a checkpoint can be continued.
    let resumable = checkpoint.is_some() && checkpoint::checkpoint_path(&file).exists();
    let summary = match result {
        Err(e) if cancel.load(Ordering::SeqCst) => {
            return Err(Failure {
                message: format!(
                    "interrupted (Ctrl-C): no result file written ({e}); {} was not created{}",
                    file.display(),
                    if resumable {
                        "; continue the run from its last checkpoint with --resume"
                    } else {
                        ""
                    }
                ),
                code: 1,
            })
        }
        Err(e) => {
            let mut f = Failure::from(e);
            if resumable {
                f.message
                    .push_str(" (the run's last checkpoint is kept: --resume continues from it)");
            }
            return Err(f);
        }
        Ok(summary) => summary,
    };
    // What the results say is absurd (recorded in the result file too).
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }

    let plots = match &args.plot {
        Some(dir) => run_plots::plot_result_file(&file, dir, args.force).map_err(|e| {
            let mut f = Failure::from(e);
            f.message = format!(
                "{} (the result file {} is complete)",
                f.message,
                file.display()
            );
            f
        })?,
        None => Vec::new(),
    };
    let line = summary_line(&summary, &facts, &file, args.plot.as_deref(), plots.len());
    Ok(line + &wheels::wheel_lines(&summary))
}

/// The progress bar on stderr: hidden with `--quiet` and (by indicatif) when stderr is not a
/// terminal.
fn progress_bar(quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    match ProgressStyle::with_template(
        "{elapsed_precise} [{wide_bar}] step {pos}/{len} ({eta} left)",
    ) {
        Ok(style) => bar.with_style(style.progress_chars("=> ")),
        Err(_) => bar,
    }
}

/// `steps, wall time, max rail displacement, output file` in one line.
/// Then the speeds in m/s and km/h, the loads in kN and the number of warnings (before and
/// after the run).
pub fn summary_line(
    summary: &RunSummary,
    facts: &RunFacts,
    file: &Path,
    plot_dir: Option<&Path>,
    plot_files: usize,
) -> String {
    let mut line = format!(
        "run: {} steps in {:.3} s, max rail displacement {:.4} mm, result {}",
        summary.steps,
        summary.wall_time,
        summary.max_rail_displacement * 1e3,
        file.display()
    );
    if let Some(dir) = plot_dir {
        line.push_str(&format!(", {plot_files} plot files in {}", dir.display()));
    }
    line.push_str(&facts_text(facts, summary.warnings.len()));
    line
}

/// `, speed 33.33 m/s (120 km/h), load 100 kN, 1 warning` (the speeds and loads when the
/// run has any; `no warnings` else).
fn facts_text(facts: &RunFacts, warnings_after: usize) -> String {
    use trackdyn::warning::number;
    let plural = |n: usize, one: &str| {
        if n == 1 {
            one.to_string()
        } else {
            format!("{one}s")
        }
    };
    let mut text = String::new();
    if !facts.speeds.is_empty() {
        let speeds: Vec<String> = facts
            .speeds
            .iter()
            .map(|v| format!("{} m/s ({} km/h)", number(*v), number(v * 3.6)))
            .collect();
        text += &format!(", {} {}", plural(speeds.len(), "speed"), speeds.join(", "));
    }
    if !facts.loads.is_empty() {
        let loads: Vec<String> = facts.loads.iter().map(|f| number(f * 1e-3)).collect();
        text += &format!(", {} {} kN", plural(loads.len(), "load"), loads.join(", "));
    }
    match facts.warnings + warnings_after {
        0 => text += ", no warnings",
        n => text += &format!(", {n} {} (on stderr)", plural(n, "warning")),
    }
    text
}

#[cfg(test)]
#[path = "../../tests/common/synthetic.rs"]
mod synthetic;

#[cfg(test)]
mod tests {
    //! The `run` flow driven by the synthetic recorder driver of the integration tests
    //! (tests/common/synthetic.rs), which stands in for the simulator.

    use std::cell::Cell;
    use std::rc::Rc;

    use super::synthetic::SyntheticRun;
    use super::*;

    fn settings(file: &Path, run: &SyntheticRun) -> OutputSettings {
        OutputSettings {
            file: file.to_path_buf(),
            probes: run.probes.clone(),
            every: run.every,
            snapshot_times: run.snapshot_times.clone(),
        }
    }

    /// A prepared synthetic run; the returned flag tells whether it was started.
    fn prepared(file: &Path, run: SyntheticRun) -> (Prepared, Rc<Cell<bool>>) {
        let started = Rc::new(Cell::new(false));
        let flag = Rc::clone(&started);
        let p = Prepared {
            output: settings(file, &run),
            checkpoint: None,
            facts: RunFacts::default(),
            run: Box::new(move |recorder, progress, cancel| {
                flag.set(true);
                run.run(recorder, progress, cancel)
            }),
        };
        (p, started)
    }

    fn args(dir: &Path) -> RunArgs {
        RunArgs {
            scenario: dir.join("scenario.toml"),
            out: None,
            force: false,
            plot: None,
            quiet: true,
            checkpoint_every: None,
            resume: false,
        }
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn run_writes_result_and_plots_and_a_summary_line() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("out/run.h5");
        let mut a = args(dir.path());
        a.plot = Some(dir.path().join("plots"));
        let (p, _) = prepared(&file, SyntheticRun::default());
        let line = run_prepared(&a, p, &Interrupt::default()).unwrap();
        assert!(line.starts_with("run: 2548 steps in "), "{line}");
        assert!(line.contains("max rail displacement 0.90"), "{line}");
        assert!(
            line.contains("run.h5") && line.contains("8 plot files"),
            "{line}"
        );
        assert!(!line.contains('\n'));
        assert_eq!(names(&dir.path().join("out")), ["run.h5"]);
        assert_eq!(names(&dir.path().join("plots")).len(), 8);
    }

    #[test]
    fn out_overrides_the_scenario_file() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = args(dir.path());
        a.out = Some(dir.path().join("chosen.h5"));
        let (p, _) = prepared(
            &dir.path().join("scenario_said.h5"),
            SyntheticRun::default(),
        );
        run_prepared(&a, p, &Interrupt::default()).unwrap();
        assert_eq!(names(dir.path()), ["chosen.h5"]);
    }

    #[test]
    fn existing_result_or_plot_is_an_input_error_before_the_run() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("run.h5");
        std::fs::write(&file, b"keep").unwrap();
        let (p, started) = prepared(&file, SyntheticRun::default());
        let f = run_prepared(&args(dir.path()), p, &Interrupt::default()).unwrap_err();
        assert_eq!(f.code, 2, "{}", f.message);
        assert!(f.message.contains("--force"), "{}", f.message);
        assert!(!started.get(), "the run must not start");
        assert_eq!(std::fs::read(&file).unwrap(), b"keep");

        let plots = dir.path().join("plots");
        std::fs::create_dir(&plots).unwrap();
        std::fs::write(plots.join("new_probes.svg"), b"old").unwrap();
        let mut a = args(dir.path());
        a.out = Some(dir.path().join("new.h5"));
        a.plot = Some(plots.clone());
        let (p, started) = prepared(&file, SyntheticRun::default());
        let f = run_prepared(&a, p, &Interrupt::default()).unwrap_err();
        assert_eq!(f.code, 2, "{}", f.message);
        assert!(!started.get());
        assert!(!dir.path().join("new.h5").exists());

        a.force = true;
        let (p, _) = prepared(&file, SyntheticRun::default());
        run_prepared(&a, p, &Interrupt::default()).unwrap();
        assert_ne!(std::fs::read(plots.join("new_probes.svg")).unwrap(), b"old");
    }

    #[test]
    fn ctrl_c_stops_the_run_and_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("run.h5");
        let run = SyntheticRun {
            cancel_at_step: Some(1800),
            ..SyntheticRun::default()
        };
        let (p, _) = prepared(&file, run);
        let mut a = args(dir.path());
        a.plot = Some(dir.path().join("plots"));
        let interrupt = Interrupt::default();
        let f = run_prepared(&a, p, &interrupt).unwrap_err();
        assert!(interrupt.cancel.load(Ordering::SeqCst));
        assert!(interrupt.temporaries.is_empty());
        assert_eq!(f.code, 1);
        assert!(
            f.message.starts_with("interrupted (Ctrl-C)"),
            "{}",
            f.message
        );
        assert!(
            names(dir.path()).is_empty(),
            "left: {:?}",
            names(dir.path())
        );
    }

    #[test]
    fn a_failing_simulation_leaves_no_file_and_keeps_its_exit_code() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("run.h5");
        let run = SyntheticRun::default();
        for (error, code) in [
            (trackdyn::Error::Numerical("blow-up at step 7".into()), 1),
            (trackdyn::Error::invalid("time.step", 0.5, "too coarse"), 2),
        ] {
            let layout = run.layout();
            let p = Prepared {
                output: settings(&file, &run),
                checkpoint: None,
                facts: RunFacts::default(),
                run: Box::new(move |recorder, _, _| {
                    recorder.begin(&layout)?;
                    Err(error)
                }),
            };
            let f = run_prepared(&args(dir.path()), p, &Interrupt::default()).unwrap_err();
            assert_eq!(f.code, code, "{}", f.message);
            assert!(names(dir.path()).is_empty());
        }
        // A run that returns without calling `finish` is a failure, not a silent success.
        let p = Prepared {
            output: settings(&file, &run),
            checkpoint: None,
            facts: RunFacts::default(),
            run: Box::new(|_, _, _| {
                Ok(RunSummary {
                    steps: 0,
                    wall_time: 0.0,
                    max_rail_displacement: 0.0,
                    wheels: Vec::new(),
                    warnings: Vec::new(),
                })
            }),
        };
        let f = run_prepared(&args(dir.path()), p, &Interrupt::default()).unwrap_err();
        assert_eq!(f.code, 1);
        assert!(names(dir.path()).is_empty());
    }
}
