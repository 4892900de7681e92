//! `naff titan …`: the reproduction of Noyelles, Lemaître & Vienne (2008).

mod analytic;
mod integrate;
mod run;

use crate::error::CliError;
use clap::Subcommand;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: TitanCommand,
}

#[derive(Subcommand, Debug)]
enum TitanCommand {
    /// The analytical Cassini state and free librations (paper Sect. 3).
    Analytic(analytic::Args),
    /// Integrate the rotation over 9000 years (paper Sect. 4.1).
    Integrate(integrate::Args),
    /// The whole paper: integrate, decompose, recover, identify, tables, figures, report.
    Run(run::Args),
}

pub fn run(args: Args) -> Result<(), CliError> {
    match args.command {
        TitanCommand::Analytic(a) => analytic::run(a),
        TitanCommand::Integrate(a) => integrate::run(a),
        TitanCommand::Run(a) => run::run(a),
    }
}
