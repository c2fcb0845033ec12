//! `trackdyn validate` (to be written).
use super::CliResult;

#[derive(Debug, clap::Args)]
pub struct ValidateArgs {}

pub fn execute(_args: ValidateArgs) -> CliResult {
    Err(super::Failure::input("`validate` is not implemented yet"))
}
