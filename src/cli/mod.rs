//! Command-line interface (clap): parse, call the library, print, exit code.
//! Exit codes: 0 success, 1 failure (numerical, I/O, a failed validation), 2 bad input.

use clap::{Parser, Subcommand};

pub mod decay;
pub mod fe_receptance;
pub mod fft;
pub mod floquet;
pub mod keys;
pub mod memory;
pub mod moving;
pub mod run;
pub mod shell;
pub mod static_cmd;
pub mod sweep;
pub mod validate;

/// Railway track dynamics: Floquet solver of the infinite periodic track and time-domain
/// finite-element simulator of a finite track.
#[derive(Debug, Parser)]
#[command(name = "trackdyn", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Passing and stopping bands of the undamped track, band edges and their modes.
    Bands(floquet::BandsArgs),
    /// Propagation constants lambda of both Floquet waves over a frequency range.
    Dispersion(floquet::DispersionArgs),
    /// Point or transfer receptance and dynamic stiffness of the infinite track.
    Receptance(floquet::ReceptanceArgs),
    /// Floquet wave shape (rail and sleepers) at one frequency, at t = 0, T/8, T/4, 3T/8.
    Wave(floquet::WaveArgs),
    /// Steady state of a load moving on the infinite periodic track: the rail and sleeper at a
    /// fixed point while it passes, and the rail under it over one bay.
    Moving(moving::MovingArgs),
    /// Largest deflection under a constant moving load against speed, and the critical speed.
    CriticalSpeed(moving::CriticalArgs),
    /// Dynamic stiffness above a sleeper for a list of pad stiffnesses (paper Fig. 4).
    PadStudy(floquet::PadStudyArgs),
    /// Track decay rate (EN 15461) of the infinite track, or of a hammer run's result file,
    /// beside the Floquet wave decay and the ISO 3095 limits.
    DecayRate(decay::DecayArgs),
    /// Time-domain simulation of a run scenario (impulse, harmonic or moving loads).
    Run(run::RunArgs),
    /// Static deflection and load distribution over the sleepers of a run scenario's track
    /// under its loads at t = 0, hanging sleepers' contacts resolved.
    Static(static_cmd::StaticArgs),
    /// Receptance of a run scenario's meshed finite track (zones, variation) by a direct
    /// frequency-domain solve.
    FeReceptance(fe_receptance::FeReceptanceArgs),
    /// Receptance from a run's force and displacement histories (FFT).
    FftReceptance(fft::FftArgs),
    /// Parameter sweep of a scenario on every core (`sweep SWEEP.toml`), or as a Slurm job
    /// array (`sweep slurm`, `sweep merge`).
    Sweep(sweep::SweepArgs),
    /// Reproduce the paper's numbers and cross-check the solvers; writes a report.
    Validate(validate::ValidateArgs),
    /// Shell completion script (bash, zsh, fish, elvish, powershell) on stdout.
    Completions(shell::CompletionsArgs),
    /// Manual pages of trackdyn and every subcommand, written into a folder.
    Man(shell::ManArgs),
    /// Every key of scenario and sweep files: unit, default, allowed values, meaning.
    Keys(keys::KeysArgs),
}

/// An error of the command line: the message and the exit code.
#[derive(Debug)]
pub struct Failure {
    pub message: String,
    pub code: i32,
}

impl From<trackdyn::Error> for Failure {
    fn from(e: trackdyn::Error) -> Self {
        let code = if e.is_input_error() { 2 } else { 1 };
        Failure {
            message: e.to_string(),
            code,
        }
    }
}

impl Failure {
    /// A bad-input failure (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            message: message.into(),
            code: 2,
        }
    }
}

/// The options that carry the arguments of [`trackdyn::floquet::frequency_grid`].
pub const FREQUENCY_FLAGS: &[(&str, &str)] = &[
    ("from_hz", "--from"),
    ("to_hz", "--to"),
    ("step_hz", "--step"),
];

/// The options that carry the arguments of [`trackdyn::floquet::moving::speed_grid`].
pub const SPEED_FLAGS: &[(&str, &str)] = &[
    ("from_speed", "--from"),
    ("to_speed", "--to"),
    ("speed_step", "--step"),
];

/// Prints the scenario's implausible values on stderr (`warning: ...`), as every command that
/// reads a scenario does before its work (a run prints them with its other warnings).
pub fn print_scenario_warnings(scenario: &trackdyn::scenario::Scenario) {
    for w in &scenario.warnings {
        eprintln!("warning: {w}");
    }
}

/// Writes to stdout; a closed pipe (`trackdyn ... | head`) is not an error.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

pub type CliResult = std::result::Result<(), Failure>;

pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let args: Vec<String> = std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect();
            match moving::force_flag_hint(&args, &e.to_string()) {
                Some(hint) => eprint!("{}", moving::with_note(&e.to_string(), &hint)),
                None => {
                    let _ = e.print();
                }
            }
            return code;
        }
    };
    let result = match cli.command {
        Command::Bands(a) => floquet::bands(a),
        Command::Dispersion(a) => floquet::dispersion(a),
        Command::Receptance(a) => floquet::receptance(a),
        Command::Wave(a) => floquet::wave(a),
        Command::PadStudy(a) => floquet::pad_study(a),
        Command::Moving(a) => moving::execute(a),
        Command::CriticalSpeed(a) => moving::critical_speed(a),
        Command::DecayRate(a) => decay::execute(a),
        Command::Run(a) => run::execute(a),
        Command::Static(a) => static_cmd::execute(a),
        Command::FeReceptance(a) => fe_receptance::execute(a),
        Command::FftReceptance(a) => fft::execute(a),
        Command::Sweep(a) => sweep::execute(a),
        Command::Validate(a) => validate::execute(a),
        Command::Keys(a) => keys::execute(a),
        Command::Completions(a) => shell::completions(a),
        Command::Man(a) => shell::man(a),
    };
    match result {
        Ok(()) => 0,
        Err(f) => {
            eprintln!("error: {}", f.message);
            f.code
        }
    }
}
