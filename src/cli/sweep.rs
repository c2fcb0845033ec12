//! `trackdyn sweep SWEEP.toml [--out DIR] [--shard K/N] [--threads N] [--plot DIR]`,
//! `trackdyn sweep merge DIR` and `trackdyn sweep slurm SWEEP.toml --tasks N`: parameter sweeps
//! on every core and as Slurm job arrays (the work is in `trackdyn::sweep`).

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::Arc;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trackdyn::output::atomic;
use trackdyn::sweep::execute::{self, Progress};
use trackdyn::sweep::folder::Folder;
use trackdyn::sweep::slurm::{self, SlurmOptions};
use trackdyn::sweep::summary::{self, Collected};
use trackdyn::sweep::Sweep;
use trackdyn::sweep::{plots as sweep_plots, summary_file as sweep_summary};

use super::run::{install_interrupt, Interrupt};
use super::{CliResult, Failure};

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// Sweep file (TOML) with a [sweep] table.
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Output folder: one result file per run under runs/, summary.csv and summary.h5
    /// (default: the sweep file's name, in the working directory). Started again on the same
    /// folder, the sweep skips the runs already complete.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run only the K-th of N shares of the runs (0 <= K < N; every N-th run from run K);
    /// `--shard N` takes K from SLURM_ARRAY_TASK_ID. No summary: `trackdyn sweep merge DIR`
    /// builds it when every shard is done.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Worker threads, one run each (default: one per core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Also plot the summary (PNG and SVG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Replace existing plot files.
    #[arg(long)]
    pub force: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Build summary.csv and summary.h5 of a sweep folder from its runs (e.g. written by the
    /// tasks of a job array); reports missing and failed runs.
    Merge(MergeArgs),
    /// Write sbatch scripts: a job array of N tasks running the sweep's shards, and a merge
    /// job that runs after all of them succeeded.
    Slurm(SlurmArgs),
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The sweep folder (the --out of the sweep).
    pub dir: PathBuf,
    /// Also plot the summary (PNG and SVG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Replace existing plot files.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Sweep file (TOML) with a [sweep] table.
    pub sweep: PathBuf,
    /// Number of array tasks N (--array=0-(N-1)); task K runs shard K/N.
    #[arg(long, value_name = "N")]
    pub tasks: usize,
    /// Output folder of the sweep (default: the sweep file's name, in the working directory);
    /// the scripts go to DIR/slurm/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Slurm partition of the jobs.
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each task (Slurm format, e.g. 30, 2:00:00, 1-00:00:00).
    #[arg(long, value_name = "T")]
    pub time: Option<String>,
    /// CPUs per task: a task runs its runs in parallel on them.
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus: usize,
    /// Replace existing scripts.
    #[arg(long)]
    pub force: bool,
}

pub fn execute(args: SweepArgs) -> CliResult {
    match args.action {
        Some(SweepAction::Merge(m)) => merge(m),
        Some(SweepAction::Slurm(s)) => write_slurm(s),
        None => run(args),
    }
}

fn default_out(sweep: &Path) -> PathBuf {
    PathBuf::from(
        sweep
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into()),
    )
}

/// `--shard K/N`, or `--shard N` with K from `SLURM_ARRAY_TASK_ID`.
pub fn parse_shard(text: &str, task_id: Option<&str>) -> Result<(usize, usize), Failure> {
    let bad = |why: &str| {
        Failure::input(format!(
            "invalid value for `--shard`: {text} ({why}; allowed: K/N with 0 <= K < N, or N \
             with K from SLURM_ARRAY_TASK_ID)"
        ))
    };
    let (k, n) = match text.split_once('/') {
        Some((k, n)) => (Some(k.trim()), n.trim()),
        None => (None, text.trim()),
    };
    let n: usize = n
        .parse()
        .map_err(|_| bad("N must be a whole number >= 1"))?;
    if n == 0 {
        return Err(bad("N must be >= 1"));
    }
    let k: usize = match k {
        Some(k) if !k.is_empty() => k.parse().map_err(|_| bad("K must be a whole number"))?,
        _ => {
            let id = task_id.ok_or_else(|| {
                bad("no K given and SLURM_ARRAY_TASK_ID is not set (it is in a task of a Slurm job array)")
            })?;
            id.trim().parse().map_err(|_| {
                Failure::input(format!(
                    "invalid value for SLURM_ARRAY_TASK_ID: {id} (the K of --shard {text}; a \
                     whole number)"
                ))
            })?
        }
    };
    if k >= n {
        return Err(bad(&format!("K = {k} must be below N = {n}")));
    }
    Ok((k, n))
}

/// Compact list of run numbers: `3, 7-12, 20`.
fn run_list(runs: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < runs.len() {
        let mut j = i;
        while j + 1 < runs.len() && runs[j + 1] == runs[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}-{}", runs[i], runs[j])
        } else {
            runs[i].to_string()
        });
        i = j + 1;
    }
    parts.join(", ")
}

fn progress_bar(quiet: bool, total: usize) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    match ProgressStyle::with_template(
        "{elapsed_precise} [{wide_bar}] run {pos}/{len} ({eta} left){msg}",
    ) {
        Ok(style) => bar.with_style(style.progress_chars("=> ")),
        Err(_) => bar,
    }
}

/// Refuses existing plot files of the sweep folder `folder` (without `--force`) before any
/// work.
fn check_plot(sweep: &Sweep, folder: &Path, plot: Option<&Path>, force: bool) -> CliResult {
    if let Some(dir) = plot {
        let stem = sweep_plots::plot_stem(sweep, &sweep_plots::plot_name(folder));
        for ext in ["png", "svg"] {
            atomic::check_writable(&dir.join(format!("{stem}.{ext}")), force)?;
        }
    }
    Ok(())
}

/// Writes the summary files (and plots) of `collected` into the sweep folder; returns what
/// was written, for the report line.
fn write_summary(
    sweep: &Sweep,
    folder: &Folder,
    collected: &Collected,
    plot: Option<&Path>,
    force: bool,
) -> Result<String, Failure> {
    let csv = folder.dir.join("summary.csv");
    let h5 = folder.dir.join("summary.h5");
    sweep_summary::write_csv(&csv, &collected.summary)?;
    sweep_summary::write_hdf5(&h5, &collected.summary)?;
    let mut written = format!("{} and {}", csv.display(), h5.display());
    if let Some(dir) = plot {
        let name = sweep_plots::plot_name(&folder.dir);
        let files =
            sweep_plots::plot_summary(&collected.summary, sweep.spec.combine, dir, &name, force)?;
        written += &format!(", {} plot files in {}", files.len(), dir.display());
    }
    Ok(written)
}

/// The lines on what the summary lacks (empty when complete).
fn gaps(collected: &Collected) -> String {
    let mut s = String::new();
    if !collected.missing.is_empty() {
        s += &format!(
            "missing (not run, still running or interrupted): run {}\n",
            run_list(&collected.missing)
        );
    }
    for (run, message) in &collected.failed {
        s += &format!("failed: run {run}: {message}\n");
    }
    s
}

/// Says, before anything runs, what is legal but unwise in `runs` (each distinct warning once,
/// with its runs; at most a few).
fn warn(sweep: &Sweep, runs: &[usize]) {
    const SHOWN: usize = 5;
    let warnings = sweep.warnings(runs);
    for (text, list) in warnings.iter().take(SHOWN) {
        eprintln!("warning: run {}: {text}", run_list(list));
    }
    if warnings.len() > SHOWN {
        eprintln!(
            "warning: and {} more distinct warnings (each run's result file records its own)",
            warnings.len() - SHOWN
        );
    }
}

fn run(args: SweepArgs) -> CliResult {
    let file = args.sweep.clone().unwrap_or_default();
    let sweep = Sweep::from_file(&file)?;
    let shard = match &args.shard {
        Some(text) => Some(parse_shard(
            text,
            std::env::var("SLURM_ARRAY_TASK_ID").ok().as_deref(),
        )?),
        None => None,
    };
    if args.threads == Some(0) {
        return Err(Failure::input(
            "invalid value for `--threads`: 0 (allowed: a whole number >= 1)",
        ));
    }
    if shard.is_some() && args.plot.is_some() {
        return Err(Failure::input(
            "`--plot` and `--shard` do not go together: a shard writes no summary; plot with \
             trackdyn sweep merge DIR --plot PLOTS",
        ));
    }
    let out = args.out.clone().unwrap_or_else(|| default_out(&file));
    check_plot(&sweep, &out, args.plot.as_deref(), args.force)?;
    let folder = Folder::create(&out, &sweep)?;
    let runs: Vec<usize> = match shard {
        Some((k, n)) => execute::shard_runs(sweep.runs.len(), k, n),
        None => (0..sweep.runs.len()).collect(),
    };

    warn(&sweep, &runs);
    let interrupt = Arc::new(Interrupt::default());
    install_interrupt(&interrupt, "sweep")?;
    let bar = progress_bar(args.quiet, runs.len());
    let first = std::sync::atomic::AtomicBool::new(true);
    let on_progress = |p: Progress| {
        bar.set_position(p.finished as u64);
        if first.swap(false, Ordering::SeqCst) {
            // The runs already complete are no progress of this start: the ETA counts from here.
            bar.reset_eta();
        }
        if p.failed > 0 {
            bar.set_message(format!(", {} failed", p.failed));
        }
    };
    let outcome = execute::execute(
        &sweep,
        &folder,
        &runs,
        args.threads,
        &on_progress,
        &interrupt.cancel,
        &interrupt.temporaries,
    );
    bar.finish_and_clear();
    let outcome = outcome?;
    let complete = outcome.ran.len() + outcome.skipped.len();
    if outcome.cancelled || interrupt.cancel.load(Ordering::SeqCst) {
        return Err(Failure {
            message: format!(
                "interrupted (Ctrl-C): {complete} of {} runs complete in {}; run the same \
                 command again to do the others",
                runs.len(),
                out.display()
            ),
            code: 1,
        });
    }
    let did = format!(
        "{} ran, {} already complete, {} failed",
        outcome.ran.len(),
        outcome.skipped.len(),
        outcome.failed.len()
    );
    if let Some((k, n)) = shard {
        let mut text = format!(
            "sweep {}: shard {k}/{n}: {} runs ({did}) in {}; when every shard is done: \
             trackdyn sweep merge {}\n",
            sweep.id,
            runs.len(),
            out.display(),
            out.display()
        );
        for (run, message) in &outcome.failed {
            text += &format!("failed: run {run}: {message}\n");
        }
        super::print_stdout(&text);
        return if outcome.failed.is_empty() {
            Ok(())
        } else {
            Err(Failure {
                message: format!("{} runs of shard {k}/{n} failed", outcome.failed.len()),
                code: 1,
            })
        };
    }
    let collected = summary::collect(&sweep, &folder)?;
    let written = write_summary(
        &sweep,
        &folder,
        &collected,
        args.plot.as_deref(),
        args.force,
    )?;
    super::print_stdout(&format!(
        "sweep {}: {} runs ({did}); summary of {} runs: {written}\n{}",
        sweep.id,
        sweep.runs.len(),
        collected.summary.runs.len(),
        gaps(&collected)
    ));
    if collected.is_complete() {
        Ok(())
    } else {
        Err(Failure {
            message: format!(
                "{} of {} runs are not in the summary (see above)",
                collected.missing.len() + collected.failed.len(),
                sweep.runs.len()
            ),
            code: 1,
        })
    }
}

fn merge(args: MergeArgs) -> CliResult {
    let (sweep, folder) = Folder::open(&args.dir)?;
    check_plot(&sweep, &folder.dir, args.plot.as_deref(), args.force)?;
    let collected = summary::collect(&sweep, &folder)?;
    let written = write_summary(
        &sweep,
        &folder,
        &collected,
        args.plot.as_deref(),
        args.force,
    )?;
    super::print_stdout(&format!(
        "merge of sweep {}: {} of {} runs in the summary: {written}\n{}",
        sweep.id,
        collected.summary.runs.len(),
        sweep.runs.len(),
        gaps(&collected)
    ));
    if collected.is_complete() {
        Ok(())
    } else {
        Err(Failure {
            message: format!(
                "{} of {} runs of {} are not in the summary (see above)",
                collected.missing.len() + collected.failed.len(),
                sweep.runs.len(),
                args.dir.display()
            ),
            code: 1,
        })
    }
}

fn write_slurm(args: SlurmArgs) -> CliResult {
    let options = SlurmOptions {
        tasks: args.tasks,
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus: args.cpus,
    };
    slurm::check(&options)?;
    let sweep = Sweep::from_file(&args.sweep)?;
    let out = args.out.clone().unwrap_or_else(|| default_out(&args.sweep));
    let folder = Folder::create(&out, &sweep)?;
    warn(&sweep, &(0..sweep.runs.len()).collect::<Vec<_>>());
    let program = std::env::current_exe().map_err(|e| Failure {
        message: format!("cannot find the trackdyn executable for the job scripts: {e}"),
        code: 1,
    })?;
    let scripts = slurm::write_scripts(&sweep, &folder, &program, &options, args.force)?;
    for w in &scripts.warnings {
        eprintln!("warning: {w}");
    }
    super::print_stdout(&format!(
        "sweep {}: {} runs in {} tasks; wrote {}, {} and {}\nsubmit with: sh {}\n",
        sweep.id,
        sweep.runs.len(),
        options.tasks,
        scripts.array.display(),
        scripts.merge.display(),
        scripts.submit.display(),
        scripts.submit.display()
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_from_the_option_or_the_array_task_id() {
        assert_eq!(parse_shard("1/4", None).unwrap(), (1, 4));
        assert_eq!(parse_shard("4", Some("3")).unwrap(), (3, 4));
        assert_eq!(parse_shard("/4", Some("0")).unwrap(), (0, 4));
        for (text, id, words) in [
            ("4/4", None, "K = 4 must be below N = 4"),
            ("0/0", None, "N must be >= 1"),
            ("4", None, "SLURM_ARRAY_TASK_ID is not set"),
            ("4", Some("x"), "SLURM_ARRAY_TASK_ID: x"),
            ("4", Some("5"), "K = 5"),
            ("a/b", None, "whole number"),
        ] {
            let f = parse_shard(text, id).unwrap_err();
            assert_eq!(f.code, 2);
            assert!(f.message.contains(words), "{text}: {}", f.message);
        }
    }

    #[test]
    fn run_lists_are_compact() {
        assert_eq!(run_list(&[3, 7, 8, 9, 12]), "3, 7-9, 12");
        assert_eq!(run_list(&[]), "");
    }
}
