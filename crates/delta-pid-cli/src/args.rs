//! Command-line grammar (clap derive) and the parsing of numeric lists.

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use delta_pid::controllers::{ParallelPid, StandardPid};

use crate::commands::freq::FreqArgs;
use crate::commands::kinematics::{DynamicsArgs, FkArgs, IkArgs};
use crate::commands::montecarlo::MonteCarloArgs;
use crate::commands::reproduce::{ConfigArgs, ReproduceArgs};
use crate::commands::simulate::SimulateArgs;
use crate::commands::tune::TuneArgs;
use crate::error::CliError;

const CONVENTIONS: &str = "\
Units and conventions (see docs/conventions in the repository):
  * SI units throughout: metres, seconds, kilograms, newton-metres; angles in RADIANS.
  * Base frame: origin at the centre of the fixed platform, z up (gravity along -z), x towards arm 1;
    arm i is rotated by 0, 120, 240 degrees about z. The platform works below the base (z < 0).
  * Joint angle theta_i is measured from the base plane, POSITIVE DOWNWARD (PAPER-NOTES point 2).
  * Geometry and masses default to Table I of Pak, Kong & Ri (Robotica 41, 2023).
  * Lists are comma-separated without spaces: --xyz 0,0,-0.6 or --xyz=0,0,-0.6.
  * --json prints exactly one JSON object on stdout.
  * Exit codes: 0 success, 1 failure while running, 2 bad input (one line on stderr, nothing on stdout).";

/// Model-based robust PID tuning and trajectory tracking of Delta parallel robots.
#[derive(Debug, Parser)]
#[command(name = "delta-pid", version, about, long_about = None, after_long_help = CONVENTIONS)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Inverse kinematics: platform position (m) to joint angles (rad).
    Ik(IkArgs),
    /// Forward kinematics: joint angles (rad) to platform position (m).
    Fk(FkArgs),
    /// Dynamics terms M(theta), C(theta, dtheta), N(theta) of eqs. 14-17.
    Dynamics(DynamicsArgs),
    /// Closed-loop tracking of the Table III trajectory (Tables IV and VI): RMS and max errors.
    Simulate(SimulateArgs),
    /// Specs (a)-(e) of a PID (Kp, Ti, Td[, Tf]) on the joint 1/s^2: margins, |T|, |S|, cost.
    Freq(FreqArgs),
    /// Tune the robust PID by PSO-DE, PSO or DE (eq. 29, Table II).
    Tune(TuneArgs),
    /// Run the whole paper and write report.md, results.json, SVG figures and CSV (default results/).
    Reproduce(ReproduceArgs),
    /// The configuration file: print the default (the paper's values) or check one.
    Config(ConfigArgs),
    /// Monte-Carlo robustness: tracking errors over an uncertainty set of plants, per controller.
    Montecarlo(MonteCarloArgs),
}

/// `--config FILE`, shared by every command that has settings.
#[derive(Debug, Args)]
pub(crate) struct ConfigArg {
    /// TOML configuration (robot, specs, bounds, optimizer, scenarios); absent fields take the
    /// paper's values, flags given on the command line override the file.
    /// `delta-pid config --print-default` writes the default file.
    #[arg(long, value_name = "FILE")]
    pub(crate) config: Option<std::path::PathBuf>,
}

impl ConfigArg {
    /// The file's configuration, or the paper's without `--config`.
    pub(crate) fn load(&self) -> Result<crate::config::Config, crate::error::CliError> {
        Ok(crate::config::Config::load(self.config.as_deref())?)
    }
}

/// The one parser of standard-form controller flags, shared by `freq` and `simulate`: Kp, Ti, Td
/// and Tf (default: eq. 23), checked by the rule of the `controllers` crate (Ti = inf: no integral
/// action; Td = 0: no derivative action; Tf = 0 only without derivative action). A refusal is bad
/// input naming the flag.
pub(crate) fn standard_pid(
    kp: f64,
    ti: f64,
    td: f64,
    tf: Option<f64>,
) -> Result<StandardPid, CliError> {
    match tf {
        Some(tf) => StandardPid::new(kp, ti, td, tf),
        None => StandardPid::with_eq23_filter(kp, ti, td),
    }
    .map_err(|e| CliError::Flag {
        flag: format!("--{}", e.parameter()),
        source: e.into(),
    })
}

/// Parallel-form gains `--parallel-gains KP,KI,KD,TF`, by the same rule as [`standard_pid`].
pub(crate) fn parallel_pid([kp, ki, kd, tf]: [f64; 4]) -> Result<ParallelPid, CliError> {
    ParallelPid::new(kp, ki, kd, tf).map_err(|e| CliError::Flag {
        flag: "--parallel-gains".into(),
        source: e.into(),
    })
}

/// Parses `a,b,c` into three finite numbers.
pub(crate) fn parse_triple(s: &str) -> Result<[f64; 3], String> {
    let v = parse_list(s)?;
    <[f64; 3]>::try_from(v.as_slice())
        .map_err(|_| format!("expected three comma-separated numbers, got {}", v.len()))
}

/// Parses `a,b,...` into finite numbers.
pub(crate) fn parse_list(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .map(|part| {
            let part = part.trim();
            let x: f64 = part
                .parse()
                .map_err(|_| format!("'{part}' is not a number"))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!("'{part}' is not finite"))
            }
        })
        .collect()
}

/// Prints a clap error: help and version go to stdout with code 0; a usage error becomes one line
/// on stderr with code 2.
pub(crate) fn report_parse_error(err: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match err.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // Help output is not an error; clap prints it to stdout.
            let _ = err.print();
            if err.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            }
        }
        _ => {
            // clap renders "error: <message>\n  <details>\n\nUsage: ..."; keep the message and its
            // details, joined on one line.
            let rendered = err.render().to_string();
            let message: Vec<&str> = rendered
                .lines()
                .map(str::trim)
                .skip_while(|l| l.is_empty())
                .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
                .collect();
            let line = message.join(" ");
            let line = line.strip_prefix("error: ").unwrap_or(&line);
            let line = if line.is_empty() {
                "invalid arguments"
            } else {
                line
            };
            eprintln!("error: {line} (see --help)");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triples_parse_negative_and_reject_garbage() {
        assert_eq!(parse_triple("-0.1,0.2,0.3").unwrap().len(), 3);
        assert!(parse_triple("1,2").is_err());
        assert!(parse_triple("1,2,x").is_err());
        assert!(parse_triple("1,2,NaN").is_err());
        assert!(parse_triple("1,2,inf").is_err());
    }

    #[test]
    fn cli_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
