//! `simulate`: closed-loop tracking of the Table III trajectory (Tables IV and VI).

use clap::{Args, ValueEnum};
use delta_pid::control::FeedForward;
use std::io::{self, Write};

use delta_pid::simulation::{
    CSV_HEADER, Controller, JointController, Scenario, ScenarioKind, SeriesRow, SeriesSink, Timing,
    TrackingMetrics,
};
use serde_json::json;

use crate::Output;
use crate::args::{ConfigArg, parallel_pid, parse_list, standard_pid};
use crate::atomic::StagedFile;
use crate::commands::controller_choice::{self, BeyondPidArgs, SimulateChoice};
use crate::error::CliError;
use crate::limits::Name;

/// Which controller closes the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ControllerChoice {
    /// The robust PID of eq. 32 (standard form, Tf = 0.00413).
    RobustPid,
    /// The baseline of ref. [2] (parallel form Kp 583.42, Ki 3012.1, Kd 40.5073, Tf 0.0069).
    AngelViola,
    /// Your gains: --kp --ti --td [--tf] (standard form) or --parallel-gains KP,KI,KD,TF.
    #[value(alias = "pid")]
    Custom,
    /// A fractional-order PID: --kp --ki --kd --lambda --mu [--tf] [--oustaloup-band WB,WH].
    Fopid,
    /// A linear ADRC: --wc --wo [--b0] [--adrc-reference derivatives] [--no-ctc].
    Adrc,
}

/// Which set-up of the paper's section 4.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ScenarioChoice {
    /// Table IV: exact model, no noise, no disturbance.
    Nominal,
    /// Table VI: ±0.1° measurement noise and 0.5 sin(10t|15t|20t) N m on [4, 8] s.
    Robustness,
}

/// Arguments of `simulate`.
#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    /// The controller.
    #[arg(long, value_enum, default_value = "robust-pid")]
    pub(crate) controller: ControllerChoice,
    /// Custom standard-form gain Kp (with --ti and --td).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) kp: Option<f64>,
    /// Custom integral time Ti in s (> 0; `inf` for no integral action).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) ti: Option<f64>,
    /// Custom derivative time Td in s (>= 0; 0 for no derivative action).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) td: Option<f64>,
    /// Custom filter time constant Tf in s (>= 0, 0 only with --td 0); default min(Ti, Td)/10
    /// (eq. 23).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) tf: Option<f64>,
    /// Custom parallel-form gains Kp,Ki,Kd,Tf: C(s) = (Kp + Ki/s + Kd s)/(Tf s + 1).
    #[arg(long, value_name = "KP,KI,KD,TF", allow_hyphen_values = true, value_parser = parse_four)]
    pub(crate) parallel_gains: Option<[f64; 4]>,
    /// The scenario.
    #[arg(long, value_enum, default_value = "nominal")]
    pub(crate) scenario: ScenarioChoice,
    /// Mass-mismatch study: the plant's load mass m4 in kg (the controller keeps the config's,
    /// Table I: 0.1 kg).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub(crate) plant_load_mass: Option<f64>,
    /// Measurement noise half-width in DEGREES (default: 0.1 for robustness, 0 for nominal).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub(crate) noise_deg: Option<f64>,
    /// Switch off the Table VI torque disturbance (robustness scenario).
    #[arg(long)]
    pub(crate) no_disturbance: bool,
    /// Controller rate in Hz (the PID is discretised at it; default: the config's
    /// `simulation.control_rate_hz`, 1000).
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub(crate) control_rate: Option<f64>,
    /// RK4 steps per controller period (default: from the config's `simulation`, 1: one 1 ms
    /// step at 1 kHz).
    #[arg(long, value_name = "N")]
    pub(crate) substeps: Option<u32>,
    /// Feed the desired joint acceleration forward (eq. 21 as printed; off in the paper's tables).
    #[arg(long)]
    pub(crate) feedforward: bool,
    /// Seed of the measurement noise (robustness scenario).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Print one JSON object {"rms_position_mm", "rms_joint_deg", "max_position_mm",
    /// "max_joint_deg"} instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the time series (t, theta_d, theta, e, tau, X_d, X; SI units) as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) csv: Option<std::path::PathBuf>,
    /// Robot, simulation and robustness settings (`[robot]`, `[simulation]`, `[robustness]`).
    #[command(flatten)]
    pub(crate) config: ConfigArg,
    /// The FOPID's and the ADRC's parameters (`--controller fopid|adrc`).
    #[command(flatten)]
    pub(crate) beyond: BeyondPidArgs,
}

/// Parses `a,b,c,d` into four finite numbers.
fn parse_four(s: &str) -> Result<[f64; 4], String> {
    let v = parse_list(s)?;
    <[f64; 4]>::try_from(v.as_slice())
        .map_err(|_| format!("expected four comma-separated numbers, got {}", v.len()))
}

fn controller(args: &SimulateArgs) -> Result<Controller, CliError> {
    let standard = args.kp.is_some() || args.ti.is_some() || args.td.is_some() || args.tf.is_some();
    let parallel = args.parallel_gains.is_some();
    match args.controller {
        ControllerChoice::RobustPid | ControllerChoice::AngelViola if standard || parallel => {
            Err(CliError::Usage(
                "gains (--kp/--ti/--td/--tf/--parallel-gains) need --controller custom".into(),
            ))
        }
        ControllerChoice::RobustPid => Ok(Controller::RobustPid),
        ControllerChoice::Fopid | ControllerChoice::Adrc => Err(CliError::Usage(
            "--controller fopid|adrc is not a PID".into(),
        )),
        ControllerChoice::AngelViola => Ok(Controller::AngelViola),
        ControllerChoice::Custom => match (standard, args.parallel_gains) {
            (true, Some(_)) => Err(CliError::Usage(
                "give either --kp/--ti/--td[/--tf] or --parallel-gains, not both".into(),
            )),
            (false, None) => Err(CliError::Usage(
                "--controller custom needs --kp, --ti and --td, or --parallel-gains KP,KI,KD,TF"
                    .into(),
            )),
            (false, Some(gains)) => parallel_pid(gains).map(Controller::Parallel),
            (true, None) => {
                let (Some(kp), Some(ti), Some(td)) = (args.kp, args.ti, args.td) else {
                    return Err(CliError::Usage(
                        "standard-form gains need all of --kp, --ti and --td".into(),
                    ));
                };
                standard_pid(kp, ti, td, args.tf).map(Controller::Standard)
            }
        },
    }
}

/// The config file's scenario with the flags' overrides.
fn scenario(args: &SimulateArgs) -> Result<Scenario, CliError> {
    let config = args.config.load()?;
    let kind = match (args.scenario, args.plant_load_mass) {
        (ScenarioChoice::Nominal, _) => ScenarioKind::Nominal,
        (ScenarioChoice::Robustness, None) => ScenarioKind::Robustness,
        (ScenarioChoice::Robustness, Some(_)) => ScenarioKind::MassMismatch,
    };
    // Streamed (issue #14, item 2): the file's rate costs time, never memory per tick.
    let mut s = config.streamed_scenario(kind)?;
    if let Some(kg) = args.plant_load_mass {
        let plant = config
            .robot
            .masses
            .with_load_mass(kg)
            .map_err(crate::args::flag_error("--plant-load-mass"))?;
        s = s.with_plant_parameters(plant);
    }
    if let Some(seed) = args.seed {
        s = s.with_seed(seed);
    }
    if let Some(deg) = args.noise_deg {
        s = s
            .with_noise_amplitude(deg.to_radians())
            .map_err(crate::args::flag_error("--noise-deg"))?;
    }
    if args.no_disturbance {
        s = s.with_disturbance(None);
    }
    let t = s.timing();
    let (rate, substeps) = (
        args.control_rate.unwrap_or(t.control_rate()),
        args.substeps.unwrap_or(t.substeps()),
    );
    // Limits (crate::limits), before the reference is resampled at the rate.
    crate::limits::check_simulation(
        &s,
        (
            Name::either(
                args.control_rate.is_some(),
                "--control-rate",
                "simulation.control_rate_hz",
            ),
            rate,
        ),
        (
            Name::either(
                args.substeps.is_some(),
                "--substeps",
                "simulation.integration_step_s",
            ),
            substeps,
        ),
        args.csv.is_some(),
    )?;
    if args.control_rate.is_some() || args.substeps.is_some() {
        // The run streams its reference: no sampling here, whatever the rate.
        let timing = Timing::new(rate, substeps).map_err(CliError::invalid)?;
        s = s.with_streamed_timing(timing).map_err(CliError::invalid)?;
    }
    if args.feedforward {
        s = s.with_feed_forward(FeedForward::DesiredAcceleration);
    }
    Ok(s)
}

/// `delta-pid simulate`.
pub(crate) fn run(args: &SimulateArgs) -> Output {
    let (choice, description) = match controller_choice::simulate_choice(args)? {
        Some(choice) => {
            let description = choice.describe();
            (choice, description)
        }
        None => {
            let pid = controller(args)?;
            let description = describe(&pid);
            (
                SimulateChoice::Joint(JointController::Pid(pid)),
                description,
            )
        }
    };
    let scenario = scenario(args)?;
    // A bad --csv is refused before the run; the file appears whole or not at all. The run is
    // streamed (issue #14, item 2): the reference is sampled tick by tick, the metrics are
    // accumulated on the fly and each CSV row is written as it is produced, so memory does not
    // grow with the ticks.
    let metrics = match args.csv.as_deref() {
        None => choice
            .run_streaming(&scenario, &mut ())
            .map_err(CliError::failed)?,
        Some(path) => {
            let csv = StagedFile::begin("--csv", path)?;
            let mut outcome = None;
            let written = csv.commit(|w| {
                writeln!(w, "{CSV_HEADER}")?;
                let mut sink = CsvRows {
                    out: w,
                    failed: None,
                };
                let run = choice.run_streaming(&scenario, &mut sink);
                match (run, sink.failed) {
                    (_, Some(e)) => Err(e),
                    (Ok(m), None) => {
                        outcome = Some(Ok(m));
                        Ok(())
                    }
                    (Err(e), None) => {
                        outcome = Some(Err(e));
                        Err(io::Error::other("the run failed"))
                    }
                }
            });
            match (outcome, written) {
                (Some(Err(e)), _) => return Err(CliError::failed(e)),
                (_, Err(e)) => return Err(e),
                (Some(Ok(m)), Ok(())) => m,
                (None, Ok(())) => unreachable!("the run's outcome is kept whenever it commits"),
            }
        }
    };
    let m = &metrics;
    if args.json {
        return Ok(format!(
            "{}\n",
            json!({
                "rms_position_mm": m.rms_position_mm,
                "rms_joint_deg": m.rms_joint_deg,
                "max_position_mm": m.max_position_mm,
                "max_joint_deg": m.max_joint_deg,
            })
        ));
    }
    Ok(table(&scenario, &description, m))
}

/// The CSV sink of a streamed run: each row written as it is produced; the first write error is
/// kept (for the message naming the file) and stops the run.
struct CsvRows<'w> {
    out: &'w mut dyn Write,
    failed: Option<io::Error>,
}

/// A row that could not be written (the error itself is kept in [`CsvRows::failed`]).
#[derive(Debug, thiserror::Error)]
#[error("the CSV row could not be written")]
struct RowNotWritten;

impl SeriesSink<3, 3> for CsvRows<'_> {
    type Error = RowNotWritten;
    fn push(&mut self, row: &SeriesRow) -> Result<(), RowNotWritten> {
        row.write_csv(&mut *self.out).map_err(|e| {
            self.failed = Some(e);
            RowNotWritten
        })
    }
}

/// The PID's name and gains, as the table's header shows them.
fn describe(controller: &Controller) -> String {
    let g = controller.gains();
    format!(
        "{} (parallel Kp = {}, Ki = {}, Kd = {}, Tf = {})",
        controller.name(),
        g.kp(),
        g.ki(),
        g.kd(),
        g.tf()
    )
}

fn table(scenario: &Scenario, controller: &str, m: &TrackingMetrics) -> String {
    let mut out = format!(
        "scenario {}, controller {controller}, {} samples\n",
        scenario.label(),
        m.samples
    );
    out.push_str("            RMS (mm)    max (mm)\n");
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        out.push_str(&format!(
            "{axis:>9} {:>11.4} {:>11.4}\n",
            m.rms_position_mm[i], m.max_position_mm[i]
        ));
    }
    out.push_str("           RMS (deg)   max (deg)\n");
    for i in 0..3 {
        out.push_str(&format!(
            "  theta{} {:>11.4} {:>11.4}\n",
            i + 1,
            m.rms_joint_deg[i],
            m.max_joint_deg[i]
        ));
    }
    out
}
