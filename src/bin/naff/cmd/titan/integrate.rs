//! `naff titan integrate` (placeholder).
use crate::error::CliError;

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::usage("naff titan integrate is not implemented yet"))
}
