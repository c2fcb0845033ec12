//! Slurm job scripts for a sweep: a job array whose task K runs shard K of N
//! (`trackdyn sweep SWEEP --shard K/N`), a merge job (`trackdyn sweep merge DIR`) and a submit
//! script that queues the merge after the array with `--dependency=afterok`, so that the merge
//! starts only when every task succeeded. trackdyn brings no scheduler of its own.

use std::path::{Path, PathBuf};

use super::folder::Folder;
use super::Sweep;
use crate::error::{Error, Result};
use crate::output::atomic;
use crate::warning::Warning;

/// Options of the job array.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmOptions {
    /// Number of array tasks N (`--array=0-(N-1)`), >= 1.
    pub tasks: usize,
    /// Partition (`--partition`), if given.
    pub partition: Option<String>,
    /// Time limit per task in a Slurm time format (`--time`), if given.
    pub time: Option<String>,
    /// CPUs per task (`--cpus-per-task`), >= 1: the runs of a task go in parallel on them.
    pub cpus: usize,
}

/// The scripts written.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripts {
    /// The job array.
    pub array: PathBuf,
    /// The merge job.
    pub merge: PathBuf,
    /// The submit script (`sh submit.sh`).
    pub submit: PathBuf,
    /// Legal but unwise choices, each with what it costs.
    pub warnings: Vec<Warning>,
}

/// Whether `text` is a Slurm time limit: `minutes`, `minutes:seconds`,
/// `hours:minutes:seconds`, `days-hours`, `days-hours:minutes`, `days-hours:minutes:seconds`,
/// or `UNLIMITED` / `INFINITE`.
pub fn is_slurm_time(text: &str) -> bool {
    if matches!(text, "UNLIMITED" | "INFINITE") {
        return true;
    }
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let (days, rest) = match text.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, text),
    };
    if let Some(d) = days {
        if !digits(d) {
            return false;
        }
    }
    let parts: Vec<&str> = rest.split(':').collect();
    if !parts.iter().all(|p| digits(p)) {
        return false;
    }
    (1..=3).contains(&parts.len())
}

/// Quotes a path or word for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', "'\\''"))
}

fn absolute(path: &Path) -> Result<PathBuf> {
    std::path::absolute(path).map_err(|source| Error::Io {
        context: format!("cannot make {} absolute", path.display()),
        source,
    })
}

/// Checks `options` (errors name the command-line option).
pub fn check(options: &SlurmOptions) -> Result<()> {
    if options.tasks == 0 {
        return Err(Error::invalid(
            "--tasks",
            0,
            "must be >= 1 (the number of array tasks)",
        ));
    }
    if options.cpus == 0 {
        return Err(Error::invalid("--cpus", 0, "must be >= 1 (CPUs per task)"));
    }
    if let Some(p) = &options.partition {
        let ok = !p.is_empty()
            && p.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"_-.,".contains(&b));
        if !ok {
            return Err(Error::invalid(
                "--partition",
                format!("\"{p}\""),
                "must be a partition name (letters, digits, _ - . and commas between names)",
            ));
        }
    }
    if let Some(t) = &options.time {
        if !is_slurm_time(t) {
            return Err(Error::invalid(
                "--time",
                format!("\"{t}\""),
                "must be a Slurm time limit: minutes, minutes:seconds, hours:minutes:seconds, \
                 days-hours, days-hours:minutes or days-hours:minutes:seconds",
            ));
        }
    }
    Ok(())
}

/// Writes the job array, merge and submit scripts of `sweep` into `folder/slurm/` (existing
/// scripts are replaced only with `force`). `program` is the trackdyn executable the jobs run
/// and `sweep_file` the sweep file they read; both must be reachable from the compute nodes
/// (a shared file system, as clusters have).
pub fn write_scripts(
    sweep: &Sweep,
    folder: &Folder,
    program: &Path,
    options: &SlurmOptions,
    force: bool,
) -> Result<Scripts> {
    check(options)?;
    let dir = absolute(&folder.dir)?;
    let slurm = dir.join("slurm");
    let logs = slurm.join("logs");
    let scripts = Scripts {
        array: slurm.join("array.sbatch"),
        merge: slurm.join("merge.sbatch"),
        submit: slurm.join("submit.sh"),
        warnings: Vec::new(),
    };
    for path in [&scripts.array, &scripts.merge, &scripts.submit] {
        atomic::check_writable(path, force)?;
    }
    std::fs::create_dir_all(&logs).map_err(|source| Error::Io {
        context: format!("cannot create folder {}", logs.display()),
        source,
    })?;
    let program = quote(&absolute(program)?.display().to_string());
    let sweep_file = quote(&absolute(&sweep.path)?.display().to_string());
    let out = quote(&dir.display().to_string());
    let n = options.tasks;
    let stem = sweep
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let mut common = String::new();
    if let Some(p) = &options.partition {
        common += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = &options.time {
        common += &format!("#SBATCH --time={t}\n");
    }
    let array = format!(
        "#!/bin/bash\n\
         # trackdyn sweep {id}: {runs} runs of {file} in {n} array tasks; task K runs\n\
         # every {n}-th run from run K into {dir} (trackdyn sweep --shard K/{n}).\n\
         #SBATCH --job-name=trackdyn-{name}\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task={cpus}\n\
         {common}\
         #SBATCH --output={logs}/task_%A_%a.out\n\
         set -eu\n\
         exec {program} sweep {sweep_file} --out {out} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" \\\n    \
         --threads \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\" --quiet\n",
        id = sweep.id,
        runs = sweep.runs.len(),
        file = sweep.path.display(),
        dir = dir.display(),
        last = n - 1,
        cpus = options.cpus,
        logs = logs.display(),
    );
    let merge = format!(
        "#!/bin/bash\n\
         # trackdyn sweep {id}: builds summary.csv, summary.h5 and the plots of {dir}\n\
         # from the runs of the job array (submitted with --dependency=afterok on it).\n\
         #SBATCH --job-name=trackdyn-{name}-merge\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         {common}\
         #SBATCH --output={logs}/merge_%j.out\n\
         set -eu\n\
         exec {program} sweep merge {out} --plot {plots} --force\n",
        id = sweep.id,
        dir = dir.display(),
        logs = logs.display(),
        plots = quote(&dir.join("plots").display().to_string()),
    );
    let submit = format!(
        "#!/bin/sh\n\
         # Submits the job array of trackdyn sweep {id} ({n} tasks) and the merge job, which\n\
         # starts when every task has succeeded (--dependency=afterok).\n\
         set -eu\n\
         array=$(sbatch --parsable {array})\n\
         array=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" {merge})\n\
         merge=${{merge%%;*}}\n\
         echo \"array_job=$array\"\n\
         echo \"merge_job=$merge\"\n\
         echo \"submitted: job array $array ({n} tasks) and merge job $merge; the summary will be {summary}\"\n",
        id = sweep.id,
        array = quote(&scripts.array.display().to_string()),
        merge = quote(&scripts.merge.display().to_string()),
        summary = dir.join("summary.csv").display(),
    );
    atomic::write_bytes(&scripts.array, force, array.as_bytes())?;
    atomic::write_bytes(&scripts.merge, force, merge.as_bytes())?;
    atomic::write_bytes(&scripts.submit, force, submit.as_bytes())?;
    let mut scripts = scripts;
    if n > sweep.runs.len() {
        scripts.warnings.push(Warning::IdleArrayTasks(format!(
            "--tasks {n} is more than the {} runs of the sweep: {} array tasks will have nothing \
             to do (each still takes a slot and a scheduler cycle)",
            sweep.runs.len(),
            n - sweep.runs.len()
        )));
    }
    Ok(scripts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_time_formats() {
        for ok in [
            "30",
            "30:00",
            "2:30:00",
            "1-0",
            "1-12:00",
            "1-12:00:00",
            "UNLIMITED",
        ] {
            assert!(is_slurm_time(ok), "{ok}");
        }
        for bad in ["", "1h", "1:2:3:4", "-1", "1-", "a-1", "1--2", "1:"] {
            assert!(!is_slurm_time(bad), "{bad}");
        }
    }

    #[test]
    fn quoting_survives_quotes_and_spaces() {
        assert_eq!(quote("/a b/it's"), "'/a b/it'\\''s'");
    }
}
