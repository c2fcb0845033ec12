//! Frequency-domain commands (to be written).
use super::CliResult;
#[derive(Debug, clap::Args)]
pub struct BandsArgs {}
#[derive(Debug, clap::Args)]
pub struct DispersionArgs {}
#[derive(Debug, clap::Args)]
pub struct ReceptanceArgs {}
#[derive(Debug, clap::Args)]
pub struct WaveArgs {}
#[derive(Debug, clap::Args)]
pub struct PadStudyArgs {}
pub fn bands(_: BandsArgs) -> CliResult {
    Ok(())
}
pub fn dispersion(_: DispersionArgs) -> CliResult {
    Ok(())
}
pub fn receptance(_: ReceptanceArgs) -> CliResult {
    Ok(())
}
pub fn wave(_: WaveArgs) -> CliResult {
    Ok(())
}
pub fn pad_study(_: PadStudyArgs) -> CliResult {
    Ok(())
}
