//! `trackdyn validate`: the paper's numbers and the cross-checks between the solvers, one
//! table, a Markdown report with plots, exit code 1 if any check fails.
//!
//! The checks come in sections, one file each; a section returns its rows, writes its plots
//! and may add Markdown. A new check is a new section file and one line in [`SECTIONS`].

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use super::{CliResult, Failure};
use trackdyn::output::{atomic, plot, validation_report};
use trackdyn::validation::CheckRow;

mod cross;
mod floquet_two_rails;
mod moving;
mod pad_width;
mod pads;
mod paper;
mod two_rails_time;
mod vehicle;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Folder of the report: `report.md` and `plots/` are (re)written there; this is what the
    /// command is for, so the report's own files are replaced.
    #[arg(long, value_name = "DIR", default_value = "validation")]
    pub report: PathBuf,
    /// Do not write the report, only print the table.
    #[arg(long)]
    pub no_report: bool,
    /// Run the reduced set of checks that fits in CI (no convergence study).
    #[arg(long)]
    pub quick: bool,
}

/// What a section is given.
pub struct Context {
    /// The reduced set of checks (`--quick`).
    pub quick: bool,
    /// Where plots go (`REPORT/plots`), or `None` with `--no-report`.
    pub plot_dir: Option<PathBuf>,
}

impl Context {
    /// Writes `figure` as `stem` (PNG and SVG) into the plot folder, if there is one, and
    /// records it with `caption` for the report.
    pub fn figure(
        &self,
        section: &mut Section,
        figure: &plot::Figure,
        stem: &str,
        caption: &str,
    ) -> Result<(), Failure> {
        if let Some(dir) = &self.plot_dir {
            plot::write_figure(figure, dir, stem, true)?;
            section
                .plots
                .push((caption.to_string(), format!("plots/{stem}.png")));
        }
        Ok(())
    }
}

/// What a section returns.
#[derive(Default)]
pub struct Section {
    /// A paragraph for the report's introduction: what the section checks and where its
    /// expected values and tolerances come from.
    pub intro: String,
    /// Its checks.
    pub rows: Vec<CheckRow>,
    /// Extra Markdown sections (heading, body).
    pub markdown: Vec<(String, String)>,
    /// Its plots (caption, path relative to the report).
    pub plots: Vec<(String, String)>,
}

/// A section of the checks.
type SectionFn = fn(&Context) -> Result<Section, Failure>;

/// Every section, in report order.
const SECTIONS: &[SectionFn] = &[
    paper::section,
    floquet_two_rails::section,
    cross::section,
    two_rails_time::section,
    pads::section,
    pad_width::section,
    moving::section,
    vehicle::section,
];

pub fn execute(a: ValidateArgs) -> CliResult {
    let start = Instant::now();
    // A spinner on stderr while the runs go (indicatif hides it when stderr is no terminal).
    let spinner = indicatif::ProgressBar::new_spinner();
    spinner.set_message(if a.quick {
        "running the quick checks"
    } else {
        "running every check and the convergence study"
    });
    spinner.enable_steady_tick(std::time::Duration::from_millis(120));
    let context = Context {
        quick: a.quick,
        plot_dir: (!a.no_report).then(|| a.report.join("plots")),
    };
    let sections = SECTIONS
        .iter()
        .map(|section| section(&context))
        .collect::<Result<Vec<_>, _>>()?;
    spinner.finish_and_clear();
    let rows: Vec<CheckRow> = sections.iter().flat_map(|s| s.rows.clone()).collect();
    super::print_stdout(&validation_report::table_wrapped(&rows, terminal_width()));
    let elapsed = start.elapsed().as_secs_f64();
    super::print_stdout(&format!("checks took {elapsed:.1} s\n"));
    if !a.no_report {
        write_report(&a.report, a.quick, elapsed, &sections, &rows)?;
    }
    if rows.iter().all(|r| r.passed) {
        Ok(())
    } else {
        Err(Failure {
            message: "some validation checks failed".into(),
            code: 1,
        })
    }
}

/// Width of the terminal the table is printed on [characters]: the `COLUMNS` environment
/// variable when it is a number, else the width of the terminal on stdout, else
/// [`DEFAULT_WIDTH`] (stdout is a file or a pipe). The report keeps the table whole.
fn terminal_width() -> usize {
    if let Some(n) = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
    {
        return n;
    }
    console::Term::stdout()
        .size_checked()
        .map_or(DEFAULT_WIDTH, |(_, columns)| usize::from(columns))
}

/// Width [characters] of the table when neither `COLUMNS` nor the terminal says.
const DEFAULT_WIDTH: usize = 100;

fn write_report(
    dir: &Path,
    quick: bool,
    elapsed: f64,
    sections: &[Section],
    rows: &[CheckRow],
) -> CliResult {
    let mut intro = format!(
        "Generated by `trackdyn validate{}` (trackdyn {}); the checks took {elapsed:.1} s on this \
         machine. Do not edit by hand.",
        if quick { " --quick" } else { "" },
        env!("CARGO_PKG_VERSION"),
    );
    for s in sections {
        if !s.intro.is_empty() {
            intro += "\n\n";
            intro += &s.intro;
        }
    }
    let markdown: Vec<(String, String)> =
        sections.iter().flat_map(|s| s.markdown.clone()).collect();
    let plots: Vec<(String, String)> = sections.iter().flat_map(|s| s.plots.clone()).collect();
    let md = validation_report::markdown(
        "trackdyn validation report",
        &intro,
        rows,
        &markdown,
        &plots,
    );
    let path = dir.join("report.md");
    atomic::write_bytes(&path, true, md.as_bytes())?;
    super::print_stdout(&format!("report written to {}\n", path.display()));
    Ok(())
}
