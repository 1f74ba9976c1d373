//! Controllers beyond the PID (issue 12) for `freq`, `simulate` and `tune`: the fractional-order
//! PID (`--kp --ki --kd --lambda --mu [--tf]`) and the linear ADRC (`--wc --wo [--b0]`).
//!
//! Kept apart from the PID commands so that those stay as they were: each command asks
//! [`freq`], [`simulate_choice`] or [`tune`] first and falls back to its PID path on `None`.

use clap::{Args, ValueEnum};
use delta_pid::control::AdrcReference;
use delta_pid::controllers::{
    ControllerError, EQ23_FILTER_RATIO, FractionalPid, LinearAdrc, OustaloupBand, ROBUST_PID_EQ32,
};
use delta_pid::freqspec::{DoubleIntegrator, LoopSpec, Series, SpecReport};
use delta_pid::simulation::{JointController, Scenario, SeriesSink, TrackingMetrics};
use delta_pid::swarm_opt::AnyAlgorithm;
use delta_pid::tuning::{
    AdrcBandwidths, Budget, FopidGains, TuningProblem, adrc_flat_phase, fopid_flat_phase,
    tune_problem_within,
};
use serde_json::{Value, json};

use crate::Output;
use crate::args::parse_list;
use crate::commands::freq::{FreqArgs, report_json, report_table};
use crate::commands::simulate::{ControllerChoice, SimulateArgs};
use crate::error::CliError;

/// Which controller family `freq` and `tune` analyse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub(crate) enum Family {
    /// The filtered PID of eq. 22 (--kp --ti --td [--tf]).
    #[default]
    Pid,
    /// The fractional-order PID (Kp + Ki s^-lambda + Kd s^mu)/(Tf s + 1):
    /// --kp --ki --kd --lambda --mu [--tf].
    Fopid,
    /// The linear ADRC of Gao (2003): --wc --wo [--b0].
    Adrc,
}

/// Which reference terms the ADRC law uses (`--adrc-reference`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub(crate) enum ReferenceChoice {
    /// u = (kp (r - z1) - kd z2 - z3)/b0 (Gao 2003; lags a ramp by 2 r'/wc).
    #[default]
    Position,
    /// u = (kp (r - z1) + kd (r' - z2) + r'' - z3)/b0.
    Derivatives,
}

/// The parameters of the FOPID and the ADRC (`--kp` and `--tf` are the command's own).
#[derive(Debug, Args)]
pub(crate) struct BeyondPidArgs {
    /// FOPID integral gain Ki (>= 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) ki: Option<f64>,
    /// FOPID derivative gain Kd (>= 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) kd: Option<f64>,
    /// FOPID integral order lambda, in (0, 2).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) lambda: Option<f64>,
    /// FOPID derivative order mu, in (0, 2).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) mu: Option<f64>,
    /// ADRC controller bandwidth wc in rad/s (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) wc: Option<f64>,
    /// ADRC observer bandwidth wo in rad/s (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) wo: Option<f64>,
    /// ADRC input-gain estimate b0 (> 0; default 1, the exact computed-torque loop).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) b0: Option<f64>,
    /// ADRC reference terms (simulate).
    #[arg(long, value_enum)]
    pub(crate) adrc_reference: Option<ReferenceChoice>,
    /// FOPID realisation band WB,WH in rad/s for Oustaloup's approximation (simulate; default
    /// 0.01,10000, order 5). It must contain the loop's gain crossover.
    #[arg(long, value_name = "WB,WH", allow_hyphen_values = true)]
    pub(crate) oustaloup_band: Option<String>,
    /// ADRC without the computed-torque loop (simulate): torque from the observer alone,
    /// b0 = 1/M(theta_d(0))_ii.
    #[arg(long)]
    pub(crate) no_ctc: bool,
}

/// `freq`'s and `tune`'s `--controller`.
#[derive(Debug, Args)]
pub(crate) struct FamilyArg {
    /// Controller family.
    #[arg(long = "controller", value_enum, default_value = "pid")]
    pub(crate) family: Family,
}

/// A library refusal of a controller parameter, naming the flag.
fn flag_error(e: ControllerError) -> CliError {
    let flag = match e.parameter() {
        "omega_c" => "--wc",
        "omega_o" => "--wo",
        other => return named(&format!("--{other}"), e),
    };
    named(flag, e)
}

fn named(flag: &str, e: ControllerError) -> CliError {
    CliError::Flag {
        flag: flag.to_owned(),
        source: e.into(),
    }
}

fn need(value: Option<f64>, flag: &str, family: &str) -> Result<f64, CliError> {
    value.ok_or_else(|| CliError::Usage(format!("--controller {family} needs {flag}")))
}

/// The FOPID of the flags; Tf default: 0.1 min(Kp/Ki, Kd/Kp) (eq. 23 in parallel form).
pub(crate) fn fopid(
    kp: Option<f64>,
    tf: Option<f64>,
    a: &BeyondPidArgs,
) -> Result<FractionalPid, CliError> {
    let kp = need(kp, "--kp", "fopid")?;
    let ki = need(a.ki, "--ki", "fopid")?;
    let kd = need(a.kd, "--kd", "fopid")?;
    let lambda = need(a.lambda, "--lambda", "fopid")?;
    let mu = need(a.mu, "--mu", "fopid")?;
    let tf = tf.unwrap_or_else(|| {
        let rule = EQ23_FILTER_RATIO * (kp / ki).min(kd / kp);
        if rule.is_finite() { rule } else { 0.0 }
    });
    FractionalPid::new(kp, ki, kd, lambda, mu, tf).map_err(flag_error)
}

pub(crate) fn adrc(a: &BeyondPidArgs) -> Result<LinearAdrc, CliError> {
    let wc = need(a.wc, "--wc", "adrc")?;
    let wo = need(a.wo, "--wo", "adrc")?;
    LinearAdrc::new(wc, wo, a.b0.unwrap_or(1.0)).map_err(flag_error)
}

/// Refuses the flags of the other families.
fn only(family: Family, a: &BeyondPidArgs, pid_flags: bool) -> Result<(), CliError> {
    let fopid_flags = a.ki.is_some() || a.kd.is_some() || a.lambda.is_some() || a.mu.is_some();
    let adrc_flags = a.wc.is_some() || a.wo.is_some() || a.b0.is_some();
    let bad = match family {
        Family::Pid => fopid_flags || adrc_flags || a.adrc_reference.is_some() || a.no_ctc,
        Family::Fopid => adrc_flags || pid_flags || a.adrc_reference.is_some() || a.no_ctc,
        Family::Adrc => fopid_flags || pid_flags || a.oustaloup_band.is_some(),
    };
    if bad && family == Family::Pid {
        return Err(CliError::Usage(
            "FOPID/ADRC flags (--ki --kd --lambda --mu --wc --wo --b0 --adrc-reference --no-ctc) \
             need --controller fopid or adrc"
                .into(),
        ));
    }
    if bad {
        return Err(CliError::Usage(format!(
            "these flags do not belong to --controller {}",
            family
                .to_possible_value()
                .map_or("?".into(), |v| v.get_name().to_owned())
        )));
    }
    Ok(())
}

/// The spec report as JSON with the controller's own parameter keys instead of the PID's.
fn json_with(r: &SpecReport, params: &[(&str, f64)], family: &str) -> Value {
    // `report_json` owns the spec keys; replace its PID keys.
    let mut v = report_json(&ROBUST_PID_EQ32, r);
    if let Some(obj) = v.as_object_mut() {
        for k in ["kp", "ti", "td", "tf"] {
            obj.remove(k);
        }
        obj.insert("controller".into(), json!(family));
        for (k, x) in params {
            obj.insert((*k).into(), json!(x));
        }
    }
    v
}

/// The spec table with the controller's own header instead of the PID's two lines.
fn table_with(r: &SpecReport, spec: &LoopSpec, header: &str) -> String {
    let pid = report_table(&ROBUST_PID_EQ32, r, spec);
    let rest: Vec<&str> = pid.lines().skip(2).collect();
    format!("{header}\n{}\n", rest.join("\n"))
}

fn fopid_params(c: &FractionalPid) -> [(&'static str, f64); 6] {
    [
        ("kp", c.kp()),
        ("ki", c.ki()),
        ("kd", c.kd()),
        ("lambda", c.lambda()),
        ("mu", c.mu()),
        ("tf", c.tf()),
    ]
}

fn adrc_params(a: &LinearAdrc) -> [(&'static str, f64); 3] {
    [("wc", a.omega_c()), ("wo", a.omega_o()), ("b0", a.b0())]
}

fn fopid_header(c: &FractionalPid) -> String {
    format!(
        "controller C(s) = (Kp + Ki s^-lambda + Kd s^mu)/(Tf s + 1), plant 1/s^2\n  \
         Kp = {}, Ki = {}, Kd = {}, lambda = {}, mu = {}, Tf = {} s\n  \
         (closed-loop stability of the fractional loop by the Nyquist criterion)",
        c.kp(),
        c.ki(),
        c.kd(),
        c.lambda(),
        c.mu(),
        c.tf()
    )
}

fn adrc_header(a: &LinearAdrc) -> String {
    format!(
        "controller: linear ADRC (Gao 2003), equivalent C(s) = (n2 s^2 + n1 s + n0)/(b0 s (s^2 + d1 s + d0)), plant 1/s^2\n  \
         wc = {} rad/s, wo = {} rad/s, b0 = {} (kp = {}, kd = {})",
        a.omega_c(),
        a.omega_o(),
        a.b0(),
        a.kp(),
        a.kd()
    )
}

/// `freq --controller fopid|adrc`; `None` for the PID (the command's own path).
pub(crate) fn freq(args: &FreqArgs) -> Result<Option<String>, CliError> {
    let (family, a, kp, tf, as_json) = (
        args.family.family,
        &args.beyond,
        args.kp,
        args.tf,
        args.json,
    );
    only(family, a, args.ti.is_some() || args.td.is_some())?;
    if a.oustaloup_band.is_some() || a.adrc_reference.is_some() || a.no_ctc {
        return Err(CliError::Usage(
            "--oustaloup-band, --adrc-reference and --no-ctc belong to simulate".into(),
        ));
    }
    if family == Family::Pid {
        return Ok(None);
    }
    let spec = &args.config.load()?.spec;
    let out = match family {
        Family::Pid => return Ok(None),
        Family::Fopid => {
            let c = fopid(kp, tf, a)?;
            let r = spec
                .evaluate(&Series::new(c, DoubleIntegrator))
                .map_err(CliError::invalid)?;
            if as_json {
                format!("{}\n", json_with(&r, &fopid_params(&c), "fopid"))
            } else {
                table_with(&r, spec, &fopid_header(&c))
            }
        }
        Family::Adrc => {
            if kp.is_some() || tf.is_some() {
                return Err(CliError::Usage(
                    "--controller adrc takes --wc --wo [--b0], not --kp/--tf".into(),
                ));
            }
            let c = adrc(a)?;
            let r = spec
                .evaluate(&Series::new(c, DoubleIntegrator))
                .map_err(CliError::invalid)?;
            if as_json {
                format!("{}\n", json_with(&r, &adrc_params(&c), "adrc"))
            } else {
                table_with(&r, spec, &adrc_header(&c))
            }
        }
    };
    Ok(Some(out))
}

/// A FOPID or ADRC run for `simulate`, ready to go on a scenario.
#[derive(Debug)]
pub(crate) enum SimulateChoice {
    /// In the computed-torque loop.
    Joint(JointController),
    /// The ADRC without computed torque.
    PlainAdrc(LinearAdrc, AdrcReference),
}

impl SimulateChoice {
    /// Runs it on `scenario`, streamed: the rows go to `sink` as they are produced.
    pub(crate) fn run_streaming<S: SeriesSink<3, 3>>(
        &self,
        scenario: &Scenario,
        sink: &mut S,
    ) -> Result<TrackingMetrics, delta_pid::Error> {
        match self {
            Self::Joint(c) => scenario.run_joint_controller_streaming(c, sink),
            Self::PlainAdrc(a, r) => scenario.run_plain_adrc_streaming(*a, *r, None, sink),
        }
    }

    /// The first line of the table.
    pub(crate) fn describe(&self) -> String {
        match self {
            Self::Joint(JointController::Fopid { gains: c, band }) => format!(
                "FOPID Kp = {}, Ki = {}, Kd = {}, lambda = {}, mu = {}, Tf = {} (Oustaloup N = {} on [{}, {}] rad/s)",
                c.kp(),
                c.ki(),
                c.kd(),
                c.lambda(),
                c.mu(),
                c.tf(),
                band.order(),
                band.omega_b(),
                band.omega_h()
            ),
            Self::Joint(JointController::Adrc {
                design: a,
                reference,
            }) => format!(
                "ADRC wc = {}, wo = {}, b0 = {}, reference {reference:?}, in the CTC loop",
                a.omega_c(),
                a.omega_o(),
                a.b0()
            ),
            Self::PlainAdrc(a, reference) => format!(
                "ADRC wc = {}, wo = {}, reference {reference:?}, without CTC (b0 = 1/M_ii)",
                a.omega_c(),
                a.omega_o()
            ),
            Self::Joint(other) => other.name().to_owned(),
        }
    }
}

pub(crate) fn band(a: &BeyondPidArgs) -> Result<OustaloupBand, CliError> {
    let Some(text) = &a.oustaloup_band else {
        return Ok(OustaloupBand::DELTA_1KHZ);
    };
    let usage = |m: String| CliError::Usage(format!("--oustaloup-band: {m}"));
    let v = parse_list(text).map_err(usage)?;
    let [wb, wh] = <[f64; 2]>::try_from(v.as_slice())
        .map_err(|_| usage(format!("expected WB,WH, got {} numbers", v.len())))?;
    OustaloupBand::new(OustaloupBand::DELTA_1KHZ.order(), wb, wh)
        .map_err(|e| named("--oustaloup-band", e))
}

/// The FOPID's realisation is accurate inside the band only: the loop's gain crossover (under
/// `spec`) must be in it.
pub(crate) fn check_band(
    spec: &LoopSpec,
    c: &FractionalPid,
    band: &OustaloupBand,
) -> Result<(), CliError> {
    let r = spec
        .evaluate(&Series::new(*c, DoubleIntegrator))
        .map_err(CliError::invalid)?;
    let wcg = r.gain_crossover;
    if !(band.omega_b() < wcg && wcg < band.omega_h()) {
        return Err(CliError::Usage(format!(
            "--oustaloup-band: [{}, {}] rad/s does not contain the loop's gain crossover {wcg} rad/s",
            band.omega_b(),
            band.omega_h()
        )));
    }
    Ok(())
}

/// `simulate --controller fopid|adrc`: the run to make (`fopid` and `adrc` are the families;
/// `None` for the PID choices).
pub(crate) fn simulate_choice(args: &SimulateArgs) -> Result<Option<SimulateChoice>, CliError> {
    let family = match args.controller {
        ControllerChoice::Fopid => Family::Fopid,
        ControllerChoice::Adrc => Family::Adrc,
        _ => Family::Pid,
    };
    let (a, kp, tf) = (&args.beyond, args.kp, args.tf);
    only(
        family,
        a,
        args.ti.is_some() || args.td.is_some() || args.parallel_gains.is_some(),
    )?;
    if family == Family::Pid {
        return Ok(None);
    }
    let spec = &args.config.load()?.spec;
    Ok(match family {
        Family::Pid => None,
        Family::Fopid => {
            let c = fopid(kp, tf, a)?;
            let band = band(a)?;
            check_band(spec, &c, &band)?;
            Some(SimulateChoice::Joint(JointController::Fopid {
                gains: c,
                band,
            }))
        }
        Family::Adrc => {
            if kp.is_some() || tf.is_some() {
                return Err(CliError::Usage(
                    "--controller adrc takes --wc --wo [--b0], not --kp/--tf".into(),
                ));
            }
            let design = adrc(a)?;
            let reference = match a.adrc_reference.unwrap_or_default() {
                ReferenceChoice::Position => AdrcReference::Position,
                ReferenceChoice::Derivatives => AdrcReference::Derivatives,
            };
            Some(if a.no_ctc {
                SimulateChoice::PlainAdrc(design, reference)
            } else {
                SimulateChoice::Joint(JointController::Adrc { design, reference })
            })
        }
    })
}

/// A tuning outcome as `tune` prints it: report, parameters, header, evaluations, generations,
/// feasibility.
type Tuned = (
    SpecReport,
    Vec<(&'static str, f64)>,
    String,
    usize,
    usize,
    bool,
);

/// `tune --controller fopid|adrc` with `algorithm`, `seed` and `budget`, on the default box
/// of [`FopidGains`] / [`AdrcBandwidths`]; `None` for the PID.
pub(crate) fn tune(
    family: Family,
    spec: &LoopSpec,
    algorithm: AnyAlgorithm,
    seed: u64,
    budget: Budget,
    as_json: bool,
) -> Output {
    let tuned: Result<Tuned, CliError> = match family {
        Family::Pid => unreachable_family(),
        Family::Adrc => {
            let p = TuningProblem::with(AdrcBandwidths::default(), adrc_flat_phase(*spec));
            let o = tune_problem_within(&p, algorithm, seed, budget)
                .map_err(crate::commands::tune::budget_error)?;
            let header = adrc_header(&o.gains);
            Ok((
                o.report,
                adrc_params(&o.gains).to_vec(),
                header,
                o.evaluations,
                o.generations,
                o.feasible,
            ))
        }
        Family::Fopid => {
            let p = TuningProblem::with(FopidGains::default(), fopid_flat_phase(*spec));
            let o = tune_problem_within(&p, algorithm, seed, budget)
                .map_err(crate::commands::tune::budget_error)?;
            let header = fopid_header(&o.gains);
            Ok((
                o.report,
                fopid_params(&o.gains).to_vec(),
                header,
                o.evaluations,
                o.generations,
                o.feasible,
            ))
        }
    };
    let (r, params, header, evaluations, generations, feasible) = tuned?;
    let name = if family == Family::Adrc {
        "adrc"
    } else {
        "fopid"
    };
    if as_json {
        let mut v = json_with(&r, &params, name);
        if let Some(obj) = v.as_object_mut() {
            obj.insert("algorithm".into(), json!(algorithm.key()));
            obj.insert("seed".into(), json!(seed));
            obj.insert("generations".into(), json!(generations));
            obj.insert("evaluations".into(), json!(evaluations));
            obj.insert("feasible".into(), json!(feasible && r.feasible()));
        }
        return Ok(format!("{v}\n"));
    }
    Ok(format!(
        "{} with {generations} generations, seed {seed}: {evaluations} evaluations\n{}",
        algorithm.key(),
        table_with(&r, spec, &header)
    ))
}

/// `tune` handles the PID itself and never calls [`tune`] with it.
fn unreachable_family<T>() -> Result<T, CliError> {
    Err(CliError::Usage(
        "--controller pid is tuned by the PID path".into(),
    ))
}

/// `tune --controller fopid|adrc --objective tracking`: the tracking objective of the PID
/// (`--scenarios`, `--aggregate`, `--restarts`) over the default box of `JointFopid` (FOPID,
/// Oustaloup band [`OustaloupBand::DELTA_1KHZ`]) or `JointAdrc` (ADRC, `--adrc-reference`),
/// under the config's specs (a)–(e); every reported RMS from the full nonlinear simulation.
pub(crate) fn tune_tracking(
    args: &crate::commands::tune::TuneArgs,
    file: &crate::config::Config,
    algorithm: AnyAlgorithm,
) -> Output {
    use crate::commands::tune::{
        DEFAULT_RESTARTS, history_json, rms_by_scenario, tracking_objective,
    };
    use delta_pid::tuning::{JointAdrc, JointFopid, TrackingScenario, tune_best_of_within};

    let scenarios = args
        .scenarios
        .clone()
        .map_or_else(|| vec![TrackingScenario::Nominal], |s| s.0);
    let aggregate = args.aggregate.unwrap_or_default();
    let objective = tracking_objective(file, &scenarios, aggregate)?;
    let budget = crate::commands::tune::budget(args, file, &algorithm);
    let restarts = args.restarts.unwrap_or(DEFAULT_RESTARTS) as usize;
    let reference = match args.adrc_reference.unwrap_or_default() {
        ReferenceChoice::Position => AdrcReference::Position,
        ReferenceChoice::Derivatives => AdrcReference::Derivatives,
    };
    let outcome = match args.family.family {
        Family::Pid => return unreachable_family(),
        Family::Fopid => tune_best_of_within(
            &TuningProblem::with(JointFopid::default(), objective),
            algorithm,
            args.seed,
            budget,
            restarts,
        ),
        Family::Adrc => tune_best_of_within(
            &TuningProblem::with(
                JointAdrc::new(AdrcBandwidths::default(), reference),
                objective,
            ),
            algorithm,
            args.seed,
            budget,
            restarts,
        ),
    }
    .map_err(crate::commands::tune::budget_error)?;
    let (params, header, name) = match outcome.gains {
        JointController::Fopid { gains, .. } => {
            (fopid_params(&gains).to_vec(), fopid_header(&gains), "fopid")
        }
        JointController::Adrc { design, .. } => {
            (adrc_params(&design).to_vec(), adrc_header(&design), "adrc")
        }
        _ => return unreachable_family(),
    };
    let tracking = &outcome.report;
    let r = &tracking.spec;
    let feasible = outcome.feasible && r.feasible();
    if args.json {
        let mut v = json_with(r, &params, name);
        if let Some(obj) = v.as_object_mut() {
            obj.insert("algorithm".into(), json!(outcome.algorithm.key()));
            obj.insert("seed".into(), json!(outcome.seed));
            obj.insert("population".into(), json!(algorithm.population()));
            obj.insert("generations".into(), json!(outcome.generations));
            obj.insert("feasible".into(), json!(feasible));
            obj.insert("evaluations".into(), json!(outcome.evaluations));
            obj.insert("history".into(), json!(history_json(&outcome.history)));
            obj.insert(
                "objective".into(),
                json!({"name": "tracking", "value": tracking.cost, "aggregate": aggregate.name()}),
            );
            obj.insert("rms_position_mm".into(), rms_by_scenario(tracking));
            let failures: serde_json::Map<String, Value> = tracking
                .scenarios
                .iter()
                .filter_map(|s| s.failure.as_ref().map(|f| (s.label.clone(), json!(f))))
                .collect();
            if !failures.is_empty() {
                obj.insert("failures".into(), Value::Object(failures));
            }
            obj.insert("restarts".into(), json!(restarts));
            if name == "adrc" {
                let key = match reference {
                    AdrcReference::Derivatives => "derivatives",
                    _ => "position",
                };
                obj.insert("adrc_reference".into(), json!(key));
            }
        }
        return Ok(format!("{v}\n"));
    }
    let mut out = format!(
        "{} with {} generations, seed {}, best of {restarts} runs: {} evaluations\n\
         objective: tracking, {} RMS Cartesian error over {} = {:.4} mm\n",
        outcome.algorithm.key(),
        outcome.generations,
        outcome.seed,
        outcome.evaluations,
        aggregate.name(),
        scenarios
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        tracking.cost,
    );
    out.push_str(&table_with(r, &file.spec, &header));
    out.push_str("scenario                 RMS x (mm)  RMS y (mm)  RMS z (mm)   RMS (mm)\n");
    for s in &tracking.scenarios {
        let [x, y, z] = s.rms_position_mm;
        out.push_str(&format!(
            "{:<22} {x:>11.4} {y:>11.4} {z:>11.4} {:>10.4}\n",
            s.label, s.rms_mm
        ));
    }
    Ok(out)
}
