//! `delta-pid`: the command-line face of the delta-pid workspace.
//!
//! Every subcommand takes SI units and radians, prints a readable table by default and one JSON
//! object on stdout with `--json`. Bad input exits with code 2 and one line on stderr, with nothing
//! on stdout; a failure while running (an I/O error, a diverging simulation) exits with code 1.
//!
//! Writing the result to stdout: a closed pipe (`delta-pid ... | head -c0`) is the reader's
//! choice and ends the program quietly with code 0, as `cat` and `grep` behave when SIGPIPE is
//! ignored; any other write error (`>/dev/full`: no space left) is a failure while running: one
//! line on stderr, code 1. A closed stdout (`>&-`) counts as a closed pipe (Rust's standard
//! library drops writes to a closed standard stream). Nothing ever panics on a write.

mod args;
mod atomic;
mod commands;
mod config;
mod error;
mod limits;
mod report;

use std::process::ExitCode;

use crate::args::Command;
use crate::error::CliError;

fn main() -> ExitCode {
    let cli = match args::parse() {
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
        Command::Pareto(a) => commands::pareto::run(&a),
        Command::Step(a) => commands::step::run(&a),
        Command::Montecarlo(a) => commands::montecarlo::run(&a),
    };
    match result.and_then(|out| print_stdout(&out)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            error_line(&err);
            ExitCode::from(err.exit_code())
        }
    }
}

/// Writes the command's output to stdout (see the crate docs for a closed pipe and a full disk).
fn print_stdout(out: &str) -> Result<(), CliError> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(out.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::Stdout(e)),
        _ => Ok(()),
    }
}

/// `error: …` on stderr, one line; a closed stderr is ignored (never a panic).
pub(crate) fn error_line(message: &dyn std::fmt::Display) {
    use std::io::Write as _;
    let line = message.to_string().replace('\n', " ");
    let _ = writeln!(std::io::stderr(), "error: {line}");
}

/// Output of a command: text to print on stdout.
type Output = Result<String, CliError>;
