//! `naff titan analytic` (placeholder).
use crate::error::CliError;

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::usage("naff titan analytic is not implemented yet"))
}
