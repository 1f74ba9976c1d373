//! `delta-pid`: the command-line face of the delta-pid workspace.
//!
//! Every subcommand takes SI units and radians, prints a readable table by default and one JSON
//! object on stdout with `--json`. Bad input exits with code 2 and one line on stderr, with nothing
//! on stdout; a failure while running (an I/O error, a diverging simulation) exits with code 1.

mod args;
mod commands;
mod config;
mod error;
mod report;

use std::process::ExitCode;

use clap::Parser;

use crate::args::{Cli, Command};
use crate::error::CliError;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => return args::report_parse_error(&err),
    };
    let result = match cli.command {
        Command::Ik(a) => commands::kinematics::ik(&a),
        Command::Fk(a) => commands::kinematics::fk(&a),
        Command::Dynamics(a) => commands::kinematics::dynamics(&a),
        Command::Simulate(a) => commands::simulate::run(&a),
        Command::Freq(a) => commands::freq::run(&a),
        Command::Tune(a) => commands::tune::run(&a),
        Command::Reproduce(a) => commands::reproduce::run(&a),
        Command::Config(a) => commands::reproduce::config(&a),
        Command::Montecarlo(a) => commands::montecarlo::run(&a),
    };
    match result {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}

/// Output of a command: text to print on stdout.
type Output = Result<String, CliError>;
