//! `trackdyn completions SHELL` (a shell's completion script, clap_complete) and
//! `trackdyn man DIR` (the manual pages of the command and of every subcommand, clap_mangen):
//! both generated from the same clap description as `--help`, so they cannot drift from it.

use std::path::PathBuf;

use clap::{Args, CommandFactory};
use clap_complete::Shell;
use trackdyn::output::atomic;

use super::{print_stdout, Cli, CliResult, Failure};

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell. Install, e.g. for bash:
    /// `trackdyn completions bash > ~/.local/share/bash-completion/completions/trackdyn`.
    pub shell: Shell,
}

#[derive(Debug, Args)]
pub struct ManArgs {
    /// Folder for the pages: `trackdyn.1` and `trackdyn-SUBCOMMAND.1` for every subcommand
    /// (read one with `man -l DIR/trackdyn-run.1`).
    pub dir: PathBuf,
    /// Overwrite pages that exist.
    #[arg(long)]
    pub force: bool,
}

/// Prints the completion script of `args.shell` on stdout.
pub fn completions(args: CompletionsArgs) -> CliResult {
    let mut command = Cli::command();
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut command, "trackdyn", &mut script);
    print_stdout(&String::from_utf8_lossy(&script));
    Ok(())
}

/// The manual pages, as (file name, roff text): the command's and, for every subcommand at
/// any depth, `trackdyn-SUB[-SUBSUB].1`.
pub fn man_pages() -> Result<Vec<(String, Vec<u8>)>, std::io::Error> {
    fn add(
        command: clap::Command,
        name: String,
        out: &mut Vec<(String, Vec<u8>)>,
    ) -> Result<(), std::io::Error> {
        let mut page = Vec::new();
        let subcommands: Vec<clap::Command> = command
            .get_subcommands()
            .filter(|s| s.get_name() != "help")
            .cloned()
            .collect();
        clap_mangen::Man::new(command.name(name.clone())).render(&mut page)?;
        out.push((format!("{name}.1"), page));
        for sub in subcommands {
            let sub_name = format!("{name}-{}", sub.get_name());
            add(sub, sub_name, out)?;
        }
        Ok(())
    }
    let mut command = Cli::command();
    command.build();
    let mut out = Vec::new();
    add(command, "trackdyn".into(), &mut out)?;
    Ok(out)
}

/// Writes the manual pages into `args.dir` (each atomically; an existing page is refused
/// without `--force`, before any is written).
pub fn man(args: ManArgs) -> CliResult {
    let pages = man_pages().map_err(|e| Failure {
        message: format!("cannot render the manual pages: {e}"),
        code: 1,
    })?;
    for (name, _) in &pages {
        atomic::check_writable(&args.dir.join(name), args.force)?;
    }
    for (name, page) in &pages {
        atomic::write_bytes(&args.dir.join(name), args.force, page)?;
    }
    eprintln!(
        "{} manual pages in {} (read one with `man -l {}`)",
        pages.len(),
        args.dir.display(),
        args.dir.join("trackdyn-run.1").display()
    );
    Ok(())
}
