//! `pareto`: the front of (J of eq. 24, RMS tracking error) under specs (a)–(e) by NSGA-II
//! (issue 9; beyond the paper), with Eq. 32, the method of [2], the eq.-29 optimum and the
//! tracking-tuned controller placed on it.

use std::path::PathBuf;

use clap::Args;
use delta_pid::controllers::{ROBUST_PID_EQ32, StandardPid, angel_viola_2018};
use delta_pid::reproduction::tracking::{ParetoFront, pareto_front};
use delta_pid::swarm_opt::Nsga2;
use delta_pid::tuning::{
    Aggregate, BEST_KNOWN, Eq23Pid, SearchScale, TrackingScenario, TuningObjective, TuningProblem,
    analyse, tune_best_of,
};
use serde_json::json;

use crate::Output;
use crate::args::ConfigArg;
use crate::commands::tune::{
    DEFAULT_RESTARTS, TrackingScenarios, parse_aggregate, parse_scenarios, rms_by_scenario,
    tracking_objective,
};
use crate::error::CliError;
use crate::limits::{self, Estimate, Name};
use crate::report::tracking::{Mark, pareto_csv, pareto_figure};

/// Arguments of `pareto`.
#[derive(Debug, Args)]
pub(crate) struct ParetoArgs {
    /// Seed of the ChaCha8 generator (NSGA-II and the tracking-tuned run; same seed, same result).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// NSGA-II population (>= 4).
    #[arg(long, default_value_t = 100)]
    pub(crate) population: usize,
    /// NSGA-II generations after initialisation (>= 1).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub(crate) generations: u64,
    /// Output folder for pareto.csv and pareto.svg.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub(crate) out: PathBuf,
    /// Scenarios of the tracking objective, of nominal, robustness and load=KG (default: nominal).
    #[arg(long, value_name = "LIST", value_parser = parse_scenarios)]
    pub(crate) scenarios: Option<TrackingScenarios>,
    /// How the scenarios combine, mean or worst (default: mean).
    #[arg(long, value_parser = parse_aggregate)]
    pub(crate) aggregate: Option<Aggregate>,
    /// Print one JSON object {"front": [{"kp", "ti", "td", "tf", "cost", "rms_mm",
    /// "rms_position_mm", "feasible"}], "hypervolume", "evaluations", "marked", ...}.
    #[arg(long)]
    pub(crate) json: bool,
    /// Specs, bounds and robot (`[spec]`, `[bounds]`, `[robot]`, `[simulation]`, `[optimizer]`
    /// for the tracking-tuned run).
    #[command(flatten)]
    pub(crate) config: ConfigArg,
}

/// `delta-pid pareto`.
pub(crate) fn run(args: &ParetoArgs) -> Output {
    let file = args.config.load()?;
    // Limits (crate::limits), before anything grows with the numbers: every individual of
    // every generation is a tracking run per scenario, then the tracking-tuned PID.
    let population = Name::flag("--population");
    limits::count(
        population.clone(),
        args.population as u64,
        1,
        limits::MAX_POPULATION,
    )?;
    let n_scenarios = args.scenarios.as_ref().map_or(1, |s| s.0.len()) as f64;
    let (ticks, substeps) = file.tracking_size()?;
    let mut drivers = vec![population, Name::flag("--generations")];
    if args.scenarios.is_some() {
        drivers.push(Name::flag("--scenarios"));
    }
    let restarts = DEFAULT_RESTARTS as f64;
    Estimate::study_runs(
        args.population as f64 * (args.generations as f64 + 1.0) * n_scenarios,
        ticks,
        substeps,
    )
    .driven_by(drivers.clone())
    .plus(file.tracking_tune_estimate(
        file.optimizer.chosen()?,
        (None, None),
        restarts * n_scenarios,
        drivers,
    )?)
    .check()?;
    let nsga2 = Nsga2::default()
        .with_population(args.population)
        .map_err(|e| CliError::Flag {
            flag: "--population".into(),
            source: e.into(),
        })?;
    let scenarios = args
        .scenarios
        .clone()
        .map_or_else(|| vec![TrackingScenario::Nominal], |s| s.0);
    let aggregate = args.aggregate.unwrap_or_default();
    let objective = tracking_objective(&file, &scenarios, aggregate)?;
    let algorithm = file.optimizer.chosen()?;
    let tuning_generations = file.tuning()?.generation_budget();
    // Refuse a bad or unwritable output before any work; written whole or not at all.
    let staged = crate::atomic::StagedDir::begin("--out", &args.out, &["pareto.csv"])?;

    let front = pareto_front(
        &objective,
        file.bounds,
        nsga2,
        args.seed,
        args.generations as usize,
    )
    .map_err(CliError::failed)?;
    let problem = TuningProblem::with(
        Eq23Pid::new(file.bounds, SearchScale::Logarithmic),
        objective.clone(),
    );
    let tuned = tune_best_of(
        &problem,
        algorithm,
        args.seed,
        tuning_generations,
        DEFAULT_RESTARTS as usize,
    )
    .map_err(CliError::failed)?;

    let contenders: [(&str, &str, StandardPid); 4] = [
        ("robust_pid", "Eq. 32", ROBUST_PID_EQ32),
        (
            "angel_viola",
            "method of [2]",
            angel_viola_2018().to_standard(),
        ),
        ("best_known", "eq.-29 optimum", BEST_KNOWN),
        ("tracking_tuned", "tuned for tracking", tuned.gains),
    ];
    let mut marks = Vec::with_capacity(contenders.len());
    for (key, label, gains) in contenders {
        let spec = analyse(&gains, &file.spec).map_err(CliError::failed)?;
        let report = objective.report(&gains).map_err(CliError::failed)?;
        marks.push(Mark {
            key,
            label,
            gains,
            cost: spec.cost,
            rms_mm: report.cost,
            feasible: spec.feasible(),
            rms_position_mm: rms_by_scenario(&report),
        });
    }
    let written = (|| {
        let csv = staged.path().join("pareto.csv");
        std::fs::write(&csv, pareto_csv(&front)).map_err(CliError::io(&csv))?;
        pareto_figure(&front, &marks).write_svg(&staged.path().join("pareto.svg"))
    })();
    written.map_err(|e| staged.in_target(e))?;
    staged.commit()?;

    let eq32 = &marks[0];
    let dominating = front.dominating(eq32.cost, eq32.rms_mm).count();
    if args.json {
        return Ok(format!(
            "{}\n",
            front_json(&front, &marks, dominating, args)
        ));
    }
    let mut out = format!(
        "NSGA-II, population {}, {} generations, seed {}: {} evaluations; front of {} points, \
         hypervolume {:.4} w.r.t. (J, RMS) = ({}, {} mm); {} dominate Eq. 32\n",
        args.population,
        front.generations,
        args.seed,
        front.evaluations,
        front.points.len(),
        front.hypervolume,
        front.reference_point[0],
        front.reference_point[1],
        dominating,
    );
    out.push_str(&format!(
        "{:>12} {:>11} {:>11} {:>11} {:>11} {:>9}\n",
        "Kp", "Ti (s)", "Td (s)", "J", "RMS (mm)", "feasible"
    ));
    for p in &front.points {
        out.push_str(&format!(
            "{:>12.4} {:>11.5} {:>11.5} {:>11.5} {:>11.4} {:>9}\n",
            p.gains.kp(),
            p.gains.ti(),
            p.gains.td(),
            p.cost,
            p.rms_mm,
            if p.feasible { "yes" } else { "no" }
        ));
    }
    out.push_str("marked:\n");
    for m in &marks {
        out.push_str(&format!(
            "  {:<20} J = {:>9.5}, RMS = {:.4} mm, specs {}\n",
            m.label,
            m.cost,
            m.rms_mm,
            if m.feasible { "hold" } else { "VIOLATED" }
        ));
    }
    out.push_str(&format!(
        "wrote {} and {}\n",
        args.out.join("pareto.csv").display(),
        args.out.join("pareto.svg").display()
    ));
    Ok(out)
}

fn front_json(
    front: &ParetoFront,
    marks: &[Mark],
    dominating: usize,
    args: &ParetoArgs,
) -> serde_json::Value {
    let labels = &front.scenarios;
    let points: Vec<_> = front
        .points
        .iter()
        .map(|p| {
            let per: serde_json::Map<_, _> = labels
                .iter()
                .zip(&p.rms_position_mm)
                .map(|(l, v)| (l.clone(), json!(v)))
                .collect();
            json!({
                "kp": p.gains.kp(),
                "ti": p.gains.ti(),
                "td": p.gains.td(),
                "tf": p.gains.tf(),
                "cost": p.cost,
                "rms_mm": finite_or_null(p.rms_mm),
                "rms_position_mm": per,
                "feasible": p.feasible,
            })
        })
        .collect();
    let marked: serde_json::Map<_, _> = marks
        .iter()
        .map(|m| {
            (
                m.key.to_owned(),
                json!({
                    "label": m.label,
                    "kp": m.gains.kp(),
                    "ti": m.gains.ti(),
                    "td": m.gains.td(),
                    "tf": m.gains.tf(),
                    "cost": m.cost,
                    "rms_mm": m.rms_mm,
                    "rms_position_mm": m.rms_position_mm,
                    "feasible": m.feasible,
                }),
            )
        })
        .collect();
    let history: Vec<_> = front
        .history
        .iter()
        .map(|h| {
            json!({
                "generation": h.generation,
                "evaluations": h.evaluations,
                "front_size": h.front_size,
                "feasible_fraction": h.feasible_fraction,
                "hypervolume": h.hypervolume,
            })
        })
        .collect();
    json!({
        "front": points,
        "hypervolume": front.hypervolume,
        "reference_point": front.reference_point,
        "evaluations": front.evaluations,
        "generations": front.generations,
        "population": args.population,
        "seed": args.seed,
        "scenarios": labels,
        "marked": marked,
        "dominating_eq32": dominating,
        "history": history,
        "files": ["pareto.csv", "pareto.svg"],
    })
}

/// JSON has no infinity: an unsimulated (infeasible) point's RMS is null.
fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() { json!(x) } else { json!(null) }
}
