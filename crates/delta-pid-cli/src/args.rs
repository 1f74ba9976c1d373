//! Command-line grammar (clap derive) and the parsing of numeric lists.

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use delta_pid::controllers::{ParallelPid, StandardPid};

use crate::commands::freq::FreqArgs;
use crate::commands::kinematics::{DynamicsArgs, FkArgs, IkArgs};
use crate::commands::montecarlo::MonteCarloArgs;
use crate::commands::reproduce::{ConfigArgs, ReproduceArgs};
use crate::commands::simulate::SimulateArgs;
use crate::commands::step::StepArgs;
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
    /// Pareto front of (J of eq. 24, RMS tracking error) under specs (a)-(e) by NSGA-II
    /// (beyond the paper): JSON, pareto.csv and pareto.svg.
    Pareto(crate::commands::pareto::ParetoArgs),
    /// Closed-loop step responses of a PID on any rational plant (delay via Padé): rise time,
    /// overshoot, settling time, IAE, peak, final value, poles.
    Step(StepArgs),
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
    /// The file's configuration, or the paper's without `--config`: checked exactly as
    /// `config --check` checks it (values, the robot's model, the trial runs), so every
    /// command refuses a bad file before any work ([`crate::config::Config::load`]).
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

/// A library refusal of the value of `flag` (as the user wrote it): bad input naming the flag.
pub(crate) fn flag_error<E: Into<delta_pid::Error>>(flag: &str) -> impl FnOnce(E) -> CliError {
    let flag = flag.to_owned();
    move |e| CliError::Flag {
        flag,
        source: e.into(),
    }
}

/// Parses the command line. Every subcommand takes negative numbers as values (`--seeds -1` is
/// refused as a bad value of `--seeds`, not as an unknown flag `-1`), including those added later.
pub(crate) fn parse() -> Result<Cli, clap::Error> {
    use clap::{CommandFactory as _, FromArgMatches as _};
    let command = Cli::command().mut_subcommands(|c| c.allow_negative_numbers(true));
    let matches = command.try_get_matches()?;
    Cli::from_arg_matches(&matches)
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

/// The one parser of a rational plant flag `NUM/DEN` (shared by `freq` and `step`): two
/// comma-separated coefficient lists, highest power first, e.g. `1/1,3,3,1` for 1/(s + 1)³.
/// Syntax errors, non-finite coefficients, an empty or all-zero polynomial and an improper plant
/// are bad input naming `flag`.
pub(crate) fn parse_plant(
    flag: &str,
    s: &str,
) -> Result<delta_pid::freqspec::TransferFunction, CliError> {
    let usage = |why: String| CliError::Usage(format!("{flag}: {s:?}: {why}"));
    let (num, den) = s
        .split_once('/')
        .ok_or_else(|| usage("expected NUM/DEN, e.g. 1/1,3,3,1".into()))?;
    let num = parse_list(num).map_err(|e| usage(format!("numerator: {e}")))?;
    let den = parse_list(den).map_err(|e| usage(format!("denominator: {e}")))?;
    delta_pid::freqspec::TransferFunction::new(&num, &den).map_err(|e| CliError::Flag {
        flag: flag.into(),
        source: e.into(),
    })
}

/// Prints a clap error: help and version go to stdout with code 0; a usage error becomes one line
/// on stderr with code 2.
pub(crate) fn report_parse_error(err: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match err.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            // Help output is not an error; clap prints it to stdout.
            let _ = err.print();
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // `delta-pid` (or a group) without a subcommand: a short usage line, not the help.
            use clap::CommandFactory as _;
            let names: Vec<String> = Cli::command()
                .get_subcommands()
                .map(|c| c.get_name().to_owned())
                .filter(|n| n != "help")
                .collect();
            crate::error_line(&format!(
                "a subcommand is needed: delta-pid <{}> [OPTIONS] (see delta-pid --help)",
                names.join("|")
            ));
            ExitCode::from(2)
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
            crate::error_line(&format!("{line} (see --help)"));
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
    fn plants_parse_and_bad_ones_are_refused() {
        let g = parse_plant("--plant", "1/1,3,3,1").unwrap();
        assert_eq!(g.denominator(), &[1.0, 3.0, 3.0, 1.0]);
        assert!(parse_plant("--plant", "2,1/1,0,0").is_ok());
        for bad in [
            "1/",
            "1",
            "1/0,0",
            "/1,1",
            "1,0,0/1,1",
            "1/1,inf",
            "1/1,NaN",
            "x/1",
            "1/1,,2",
        ] {
            let e = parse_plant("--plant", bad).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}");
            assert!(e.to_string().contains("--plant"), "{bad}: {e}");
        }
    }

    #[test]
    fn cli_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
