//! `tune`: the paper's PSO/DE/PSO-DE tuning of the robust PID (eq. 29, specs (a)–(e)), or, with
//! `--objective tracking`, the tuning for tracking of issue 9 under the same specs.

use clap::{Args, ValueEnum};
use delta_pid::simulation::{Scenario, ScenarioKind};
use delta_pid::swarm_opt::{AnyAlgorithm, ConstraintHandling, EpsilonLevel, GenerationRecord};
use delta_pid::tuning::{
    Aggregate, Budget, Eq23Pid, Tracking, TrackingReport, TrackingScenario, TuningProblem, analyse,
    tune_best_of_within, tune_problem_within,
};
use serde_json::json;

use crate::Output;
use crate::args::ConfigArg;
use crate::commands::controller_choice::{self, Family, FamilyArg};
use crate::commands::freq::{report_json, report_table};
use crate::config::{ConstraintChoice, ScaleChoice};
use crate::error::CliError;
use crate::limits::Name;

/// Arguments of `tune`.
#[derive(Debug, Args)]
pub(crate) struct TuneArgs {
    /// Optimizer: pso-de (the paper's hybrid), pso, de, nelder-mead, or beyond the paper jde,
    /// lshade or cmaes, with the config's settings for it (`[optimizer.pso_de]`,
    /// `[optimizer.jde]`, ...; default: the config's `optimizer.algorithm`, pso-de). jSO is
    /// lshade with `variant = "jso"`, `memory_size = 5`, `archive_rate = 1.0` and `p` in
    /// `[optimizer.lshade]`; with `p = 0.5` and --scale log it is the best at the paper's budget
    /// (eq. 29 within 1 % of the optimum: 287 of 300 held-out seeds, 1 232 of 1 300 with a
    /// further 1 000; L-SHADE 1 031; swarm-opt's README).
    #[arg(long, value_parser = parse_algorithm)]
    pub(crate) algorithm: Option<AnyAlgorithm>,
    /// Seed of the ChaCha8 generator (same seed, same result).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Population size NP (default: the config's, Table II: 50; DE and PSO-DE need >= 4).
    #[arg(long)]
    pub(crate) population: Option<usize>,
    /// Generations after initialisation (default: the config's, Table II: 50, for pso, de and
    /// pso-de; see --evaluations for the others).
    #[arg(long)]
    pub(crate) generations: Option<usize>,
    /// Budget of cost evaluations: the run stops before a generation that could take it past N,
    /// so every algorithm spends at most N, within one generation of it (with --generations too,
    /// the first reached; with --constraints resample a generation's retries can pass it; it is
    /// also L-SHADE's and Nelder-Mead's own budget). Default when neither flag is given: jde,
    /// lshade, cmaes and nelder-mead get NP x (G + 1) evaluations, NP the config's PSO-DE
    /// population and G its generations (Table II: 50 x 51 = 2 550, what PSO and DE spend in G
    /// generations); pso, de and pso-de run G generations as in the paper (PSO-DE spends NP +
    /// its improved personal bests per generation).
    #[arg(long, value_name = "N")]
    pub(crate) evaluations: Option<u64>,
    /// Constraint handling: deb (feasibility rules) or resample (the paper's steps 2, 6, 13)
    /// (default: the config's, deb).
    #[arg(long, value_enum)]
    pub(crate) constraints: Option<ConstraintChoice>,
    /// The ε-constrained method instead (Takahama & Sakai; population algorithms only):
    /// ε-level comparisons, ε falling to 0 (Deb's rules) after N evaluations, θ 0.2, cp 5. The
    /// papers' rule is N = 0.2 of the budget, e.g. 510 for NP 50 × 51 generations.
    #[arg(long, value_name = "N")]
    pub(crate) epsilon: Option<usize>,
    /// Search scale: linear (the paper's Kp, Ti, Td) or log (ln Kp, ln Ti, ln Td; same box)
    /// (default: the config's, linear).
    #[arg(long, value_enum)]
    pub(crate) scale: Option<ScaleChoice>,
    /// Print one JSON object {"kp", "ti", "td", "tf", "cost", "feasible", "evaluations",
    /// "history": [{"generation", "best_cost", "evaluations"}], "objective": {"name", "value"},
    /// ...} instead of a table ("cost" is J of eq. 24; with --objective tracking also
    /// "rms_position_mm": {scenario: [x, y, z]} from the full nonlinear simulation).
    #[arg(long)]
    pub(crate) json: bool,
    /// What to minimise under specs (a)-(e): flat-phase (eq. 24, the paper) or tracking (the RMS
    /// Cartesian error of the Table III trajectory through the nonlinear robot; not the paper's);
    /// with --plant also load-iae, step-iae, load-itae or step-itae (flat-phase there needs a
    /// pm>= spec).
    #[arg(long, value_enum, default_value = "flat-phase")]
    pub(crate) objective: ObjectiveChoice,
    /// Tracking objective: comma-separated scenarios, of nominal, robustness (Table VI) and
    /// load=KG (plant load mass m4, the controller keeps the config's) (default: nominal).
    #[arg(long, value_name = "LIST", value_parser = parse_scenarios)]
    pub(crate) scenarios: Option<TrackingScenarios>,
    /// Tracking objective: how the scenarios combine, mean or worst (default: mean).
    #[arg(long, value_parser = parse_aggregate)]
    pub(crate) aggregate: Option<Aggregate>,
    /// Tracking objective: independent runs from derived seeds, the best kept (default: 4; the
    /// objective is multimodal, see docs/tuning.md).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub(crate) restarts: Option<u64>,
    /// Specs, bounds and optimizer settings (`[spec]`, `[bounds]`, `[optimizer]`).
    #[command(flatten)]
    pub(crate) config: ConfigArg,
    /// `--controller pid|fopid|adrc` (fopid and adrc: the default boxes of the library's
    /// `FopidGains` and `AdrcBandwidths`, either objective under the config's specs).
    #[command(flatten)]
    pub(crate) family: FamilyArg,
    /// `--controller adrc --objective tracking`: the reference terms of the ADRC law, position
    /// (Gao 2003) or derivatives (adds kd r' + r'') (default: position).
    #[arg(long, value_enum)]
    pub(crate) adrc_reference: Option<controller_choice::ReferenceChoice>,
    /// Tune for any plant instead of the paper's joint: NUM/DEN as coefficient lists, highest
    /// power first (e.g. 1/1,3,3,1 for 1/(s+1)^3), with --delay, --form, --spec and
    /// --objective flat-phase|load-iae|step-iae|load-itae|step-itae. The box is searched on a log scale: Kp in
    /// [0.01, 100]/K, Ti in [0.01, 100]·tau, Td in [0.001, 10]·tau (K = |G(0)|, 1 if 0 or
    /// infinite; tau = L + the slowest pole's 1/|p|); the grid [1e-4, 1e4]/tau rad/s.
    #[arg(long, value_name = "NUM/DEN")]
    pub(crate) plant: Option<String>,
    /// With --plant: the dead time L in seconds (>= 0), exact e^(-sL) in the frequency domain,
    /// Padé(8) in the time domain (load-iae, step-iae) (default 0).
    #[arg(long, value_name = "SECONDS")]
    pub(crate) delay: Option<f64>,
    /// With --plant: the controller form (default pid; Tf = min(Ti, Td)/10, for pd Td/10).
    #[arg(long, value_enum)]
    pub(crate) form: Option<crate::commands::tune_plant::FormChoice>,
    /// With --plant: comma-separated specs, each at most once: pm>=DEG, gm>=DB, wc=LO..HI
    /// (every gain crossover, rad/s), ms<=M (peak sensitivity sup|S|), mt<=M (sup|T|), t@W<=DB
    /// (the paper's (d): sup of |T| over w >= W), s@W<=DB (the paper's (e): sup of |S| over
    /// w <= W), flat@DEC<=DEG (phase within DEG degrees of its value at the crossover over DEC
    /// decades). Closed-loop stability is always required. Example: --spec pm>=60,ms<=1.4.
    #[arg(long, value_name = "LIST")]
    pub(crate) spec: Option<String>,
}

/// The default `--restarts` of the tracking objective.
pub(crate) const DEFAULT_RESTARTS: u64 = 4;

/// `tune --objective`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ObjectiveChoice {
    /// The flat-phase cost J of eq. 24 (the paper).
    FlatPhase,
    /// The RMS Cartesian tracking error (mm) through the nonlinear robot model.
    Tracking,
    /// With --plant: the IAE of a unit load step at the plant input (pi, pid).
    LoadIae,
    /// With --plant: the IAE of a unit setpoint step (pi, pid).
    StepIae,
    /// With --plant: the ITAE of a unit load step at the plant input (pi, pid).
    LoadItae,
    /// With --plant: the ITAE of a unit setpoint step (pi, pid).
    StepItae,
}

/// The scenarios of `--scenarios` (a newtype: clap treats a bare `Vec` as a repeated flag).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TrackingScenarios(pub(crate) Vec<TrackingScenario>);

/// Parses `nominal,robustness,load=0.3`.
pub(crate) fn parse_scenarios(s: &str) -> Result<TrackingScenarios, String> {
    let list = s
        .split(',')
        .map(|item| item.parse::<TrackingScenario>().map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(TrackingScenarios(list))
}

/// Parses `mean` or `worst`.
pub(crate) fn parse_aggregate(s: &str) -> Result<Aggregate, String> {
    s.parse().map_err(|e: delta_pid::Error| e.to_string())
}

/// The tracking objective over `scenarios` with the config file's robot, timing and robustness
/// inputs (`load=KG` is the nominal scenario with the plant's load mass set to KG).
pub(crate) fn tracking_objective(
    file: &crate::config::Config,
    scenarios: &[TrackingScenario],
    aggregate: Aggregate,
) -> Result<Tracking, CliError> {
    let cases = scenarios
        .iter()
        .map(|s| {
            let scenario: Scenario = match *s {
                TrackingScenario::Nominal => file.scenario(ScenarioKind::Nominal)?,
                TrackingScenario::Robustness => file.scenario(ScenarioKind::Robustness)?,
                TrackingScenario::Load { kg } => {
                    let plant =
                        file.robot
                            .masses
                            .with_load_mass(kg)
                            .map_err(|e| CliError::Flag {
                                flag: "--scenarios".into(),
                                source: e.into(),
                            })?;
                    file.scenario(ScenarioKind::Nominal)?
                        .with_plant_parameters(plant)
                }
            };
            Ok((s.to_string(), scenario))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    Tracking::with_scenarios(file.spec, cases, aggregate).map_err(|e| CliError::Flag {
        flag: "--scenarios".into(),
        source: e,
    })
}

/// The per-scenario RMS of a tracking report, `{label: [x, y, z]}` (mm).
pub(crate) fn rms_by_scenario(report: &TrackingReport) -> serde_json::Value {
    let map: serde_json::Map<String, serde_json::Value> = report
        .scenarios
        .iter()
        .map(|s| (s.label.clone(), json!(s.rms_position_mm)))
        .collect();
    serde_json::Value::Object(map)
}

/// The `history` of `tune --json`: one object per generation.
pub(crate) fn history_json(history: &[GenerationRecord]) -> Vec<serde_json::Value> {
    history
        .iter()
        .map(|h| {
            json!({
                "generation": h.generation,
                "best_cost": h.best_objective,
                "best_violation": h.best_violation,
                "feasible_fraction": h.feasible_fraction,
                "evaluations": h.evaluations,
            })
        })
        .collect()
}

/// A tuning run's error: an evaluation budget below what the algorithm's initialisation spends
/// is the user's `--evaluations` (exit 2); anything else a failure while running.
pub(crate) fn budget_error(e: delta_pid::Error) -> CliError {
    match e {
        delta_pid::Error::InvalidParameter {
            name: "evaluations",
            ..
        } => CliError::Flag {
            flag: "--evaluations".into(),
            source: e,
        },
        other => CliError::failed(other),
    }
}

/// `"budget": {"evaluations": N or null, "generations": G or null}` of `tune --json` (per run).
pub(crate) fn budget_json(budget: Budget) -> serde_json::Value {
    json!({
        "evaluations": budget.evaluation_limit(),
        "generations": budget.generation_limit(),
    })
}

fn parse_algorithm(s: &str) -> Result<AnyAlgorithm, String> {
    s.parse()
        .map_err(|e: delta_pid::swarm_opt::Error| e.to_string())
}

/// The name of a constraint rule in `--json` (`null` for Nelder–Mead, which has its barrier).
fn constraints_name(c: Option<ConstraintHandling>) -> Option<&'static str> {
    c.map(|c| match c {
        ConstraintHandling::Resample { .. } => "resample",
        ConstraintHandling::Epsilon(_) => "epsilon",
        _ => "deb",
    })
}

/// The budget of one run of `algorithm` (see `--evaluations`): `--evaluations` and
/// `--generations` as given; neither given, the paper's three algorithms run the config's
/// generations and the others the evaluations PSO and DE spend in them, NP × (G + 1).
pub(crate) fn budget(
    args: &TuneArgs,
    file: &crate::config::Config,
    algorithm: &AnyAlgorithm,
) -> Budget {
    let o = &file.optimizer;
    match (args.evaluations, args.generations) {
        (Some(n), None) => Budget::evaluations(usize::try_from(n).unwrap_or(usize::MAX)),
        (Some(n), Some(g)) => {
            Budget::evaluations(usize::try_from(n).unwrap_or(usize::MAX)).with_generations(g)
        }
        (None, Some(g)) => Budget::generations(g),
        (None, None) => match algorithm {
            AnyAlgorithm::Pso(_) | AnyAlgorithm::De(_) | AnyAlgorithm::PsoDe(_) => {
                Budget::generations(o.generations)
            }
            _ => Budget::evaluations(
                o.pso_de
                    .population()
                    .saturating_mul(o.generations.saturating_add(1)),
            ),
        },
    }
}

/// An evaluation budget is also the own budget of L-SHADE (its `MAX_NFE`, over which the
/// population shrinks) and of Nelder–Mead (whose restarts stop at it), replacing the config's.
fn with_own_budget(algorithm: AnyAlgorithm, budget: Budget) -> Result<AnyAlgorithm, CliError> {
    let Some(n) = budget.evaluation_limit() else {
        return Ok(algorithm);
    };
    let flag = |e: delta_pid::swarm_opt::Error| CliError::Flag {
        flag: "--evaluations".into(),
        source: e.into(),
    };
    Ok(match algorithm {
        AnyAlgorithm::Lshade(l) => l.with_max_evaluations(n.max(1)).map_err(flag)?.into(),
        AnyAlgorithm::NelderMead(nm) => nm.with_max_evaluations(n.max(1)).map_err(flag)?.into(),
        other => other,
    })
}

/// `delta-pid tune`.
pub(crate) fn run(args: &TuneArgs) -> Output {
    if let Some(n) = args.evaluations {
        crate::limits::count(
            crate::limits::Name::flag("--evaluations"),
            n,
            1,
            crate::limits::MAX_EVALUATIONS as u64,
        )?;
    }
    let mut file = args.config.load()?;
    // Limits (crate::limits), before anything grows with the numbers.
    let named = args.algorithm.map(|a| file.optimizer.settings_of(a));
    let estimated = named.map_or_else(|| file.optimizer.chosen(), Ok)?;
    file.tune_estimate(estimated, args.population, args.generations)?
        .check()?;
    if args.objective == ObjectiveChoice::Tracking && args.plant.is_none() {
        // Every evaluation is a tracking run per scenario, and the best of --restarts is kept.
        let restarts = args.restarts.unwrap_or(DEFAULT_RESTARTS) as f64;
        let scenarios = args.scenarios.as_ref().map_or(1, |s| s.0.len()) as f64;
        let mut extra = Vec::new();
        if args.restarts.is_some() {
            extra.push(Name::flag("--restarts"));
        }
        if args.scenarios.is_some() {
            extra.push(Name::flag("--scenarios"));
        }
        file.tracking_tune_estimate(
            estimated,
            (args.population, args.generations),
            restarts * scenarios,
            extra,
        )?
        .check()?;
    }
    let o = &mut file.optimizer;
    o.generations = args.generations.unwrap_or(o.generations);
    o.scale = args.scale.unwrap_or(o.scale);
    let mut algorithm = match args.algorithm {
        // The named algorithm with the file's settings for it.
        Some(named) => o.settings_of(named),
        None => o.chosen()?,
    };
    if let Some(p) = args.population {
        algorithm = algorithm.with_population(p).map_err(|e| CliError::Flag {
            flag: "--population".into(),
            source: e.into(),
        })?;
    }
    if let Some(c) = args.constraints {
        algorithm = algorithm.with_constraint_handling(c.handling());
    }
    if let Some(n) = args.epsilon {
        let level = EpsilonLevel::default()
            .with_control_evaluations(n)
            .map_err(|e| CliError::Flag {
                flag: "--epsilon".into(),
                source: e.into(),
            })?;
        let epsilon = ConstraintHandling::Epsilon(level);
        algorithm = algorithm.with_constraint_handling(epsilon);
        // CMA-ES and Nelder–Mead keep their own rules.
        if args.constraints.is_some() || algorithm.constraint_handling() != Some(epsilon) {
            return Err(CliError::Usage(
                "--epsilon replaces --constraints and needs pso, de, pso-de, jde or lshade".into(),
            ));
        }
    }
    let budget = budget(args, &file, &algorithm);
    let algorithm = with_own_budget(algorithm, budget)?;
    if args.adrc_reference.is_some()
        && !(args.family.family == Family::Adrc && args.objective == ObjectiveChoice::Tracking)
    {
        return Err(CliError::Usage(
            "--adrc-reference needs --controller adrc --objective tracking".into(),
        ));
    }
    crate::commands::tune_plant::check_flags(args)?;
    if args.plant.is_some() {
        return crate::commands::tune_plant::run(args, algorithm, budget);
    }
    if args.family.family != Family::Pid {
        if args.scale.is_some() {
            return Err(CliError::Usage(
                "--scale applies to the PID; the FOPID and ADRC boxes have their own scales".into(),
            ));
        }
        if args.objective == ObjectiveChoice::Tracking {
            return controller_choice::tune_tracking(args, &file, algorithm);
        }
        if args.scenarios.is_some() || args.aggregate.is_some() || args.restarts.is_some() {
            return Err(CliError::Usage(
                "--scenarios, --aggregate and --restarts need --objective tracking".into(),
            ));
        }
        return controller_choice::tune(
            args.family.family,
            &file.spec,
            algorithm,
            args.seed,
            budget,
            args.json,
        );
    }
    if args.objective == ObjectiveChoice::Tracking {
        return run_tracking(args, &file, algorithm);
    }
    if args.scenarios.is_some() || args.aggregate.is_some() || args.restarts.is_some() {
        return Err(CliError::Usage(
            "--scenarios, --aggregate and --restarts need --objective tracking".into(),
        ));
    }
    let scale = file.optimizer.scale;
    let problem = file.tuning()?.problem();
    let population = algorithm.population();
    let constraints = constraints_name(algorithm.constraint_handling());
    let outcome =
        tune_problem_within(&problem, algorithm, args.seed, budget).map_err(budget_error)?;
    // The specs of the returned gains, re-checked with the general analysis.
    let spec = file.spec;
    let report = analyse(&outcome.gains, &spec).map_err(CliError::failed)?;
    if args.json {
        // The values the optimizer saw (consistent with the history); feasibility also re-checked.
        let mut v = report_json(&outcome.gains, &outcome.report);
        let history = history_json(&outcome.history);
        let obj = v.as_object_mut().expect("report_json builds an object");
        obj.insert("algorithm".into(), json!(outcome.algorithm.key()));
        obj.insert("seed".into(), json!(outcome.seed));
        obj.insert("scale".into(), json!(scale.name()));
        obj.insert("constraints".into(), json!(constraints));
        obj.insert("population".into(), json!(population));
        obj.insert("generations".into(), json!(outcome.generations));
        obj.insert(
            "feasible".into(),
            json!(outcome.feasible && report.feasible()),
        );
        obj.insert("evaluations".into(), json!(outcome.evaluations));
        obj.insert("budget".into(), budget_json(budget));
        obj.insert("history".into(), json!(history));
        obj.insert(
            "objective".into(),
            json!({"name": "flat-phase", "value": outcome.cost}),
        );
        return Ok(format!("{v}\n"));
    }
    let mut out = format!(
        "{} with NP = {}, {} generations, seed {}: {} evaluations\n",
        outcome.algorithm.key(),
        population.map_or_else(|| "-".to_owned(), |p| p.to_string()),
        outcome.generations,
        outcome.seed,
        outcome.evaluations
    );
    out.push_str(&report_table(&outcome.gains, &report, &spec));
    out.push_str("generation   best cost    evaluations\n");
    for h in &outcome.history {
        let cost = if h.best_violation > 0.0 {
            "infeasible".to_owned()
        } else {
            format!("{:.6}", h.best_objective)
        };
        out.push_str(&format!(
            "{:>10} {:>11} {:>14}\n",
            h.generation, cost, h.evaluations
        ));
    }
    Ok(out)
}

/// `delta-pid tune --objective tracking`: the tracking objective under specs (a)–(e), searched
/// on the logarithms of the gains unless `--scale` says otherwise (the paper's linear variables
/// almost never visit the small Ti that tracking wants); every reported RMS from the full
/// nonlinear simulation.
fn run_tracking(args: &TuneArgs, file: &crate::config::Config, algorithm: AnyAlgorithm) -> Output {
    let scenarios = args
        .scenarios
        .clone()
        .map_or_else(|| vec![TrackingScenario::Nominal], |s| s.0);
    let aggregate = args.aggregate.unwrap_or_default();
    let objective = tracking_objective(file, &scenarios, aggregate)?;
    let scale = args.scale.unwrap_or(ScaleChoice::Log);
    let problem = TuningProblem::with(Eq23Pid::new(file.bounds, scale.scale()), objective);
    let budget = budget(args, file, &algorithm);
    let restarts = args.restarts.unwrap_or(DEFAULT_RESTARTS) as usize;
    let outcome = tune_best_of_within(&problem, algorithm, args.seed, budget, restarts)
        .map_err(budget_error)?;
    let spec_report = analyse(&outcome.gains, &file.spec).map_err(CliError::failed)?;
    let tracking = &outcome.report;
    let feasible = outcome.feasible && spec_report.feasible();
    if args.json {
        let mut v = report_json(&outcome.gains, &tracking.spec);
        let history = history_json(&outcome.history);
        let obj = v.as_object_mut().expect("report_json builds an object");
        obj.insert("algorithm".into(), json!(outcome.algorithm.key()));
        obj.insert("seed".into(), json!(outcome.seed));
        obj.insert("scale".into(), json!(scale.name()));
        obj.insert(
            "constraints".into(),
            json!(constraints_name(algorithm.constraint_handling())),
        );
        obj.insert("population".into(), json!(algorithm.population()));
        obj.insert("generations".into(), json!(outcome.generations));
        obj.insert("feasible".into(), json!(feasible));
        obj.insert("evaluations".into(), json!(outcome.evaluations));
        obj.insert("budget".into(), budget_json(budget));
        obj.insert("history".into(), json!(history));
        obj.insert(
            "objective".into(),
            json!({"name": "tracking", "value": tracking.cost, "aggregate": aggregate.name()}),
        );
        obj.insert("rms_position_mm".into(), rms_by_scenario(tracking));
        // A scenario whose run stopped early (its errors are null): why, by label.
        let failures: serde_json::Map<String, serde_json::Value> = tracking
            .scenarios
            .iter()
            .filter_map(|s| s.failure.as_ref().map(|f| (s.label.clone(), json!(f))))
            .collect();
        if !failures.is_empty() {
            obj.insert("failures".into(), serde_json::Value::Object(failures));
        }
        obj.insert("restarts".into(), json!(restarts));
        return Ok(format!("{v}\n"));
    }
    let mut out = format!(
        "{} with NP = {}, {} generations, seed {}, best of {restarts} runs: {} evaluations\n\
         objective: tracking, {} RMS Cartesian error over {} = {:.4} mm\n",
        outcome.algorithm.key(),
        algorithm
            .population()
            .map_or_else(|| "-".to_owned(), |p| p.to_string()),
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
    out.push_str(&report_table(&outcome.gains, &spec_report, &file.spec));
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
