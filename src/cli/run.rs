//! `trackdyn run`: time-domain simulation (to be written).
use super::CliResult;

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Run scenario file (TOML).
    pub scenario: std::path::PathBuf,
}

pub fn execute(_args: RunArgs) -> CliResult {
    Err(super::Failure::input("`run` is not implemented yet"))
}
