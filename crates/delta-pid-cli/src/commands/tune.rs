//! `tune`: the paper's PSO/DE/PSO-DE tuning of the robust PID (eq. 29, specs (a)–(e)).

use clap::Args;
use delta_pid::swarm_opt::{AnyAlgorithm, ConstraintHandling};
use delta_pid::tuning::analyse;
use serde_json::json;

use crate::Output;
use crate::args::ConfigArg;
use crate::commands::freq::{report_json, report_table};
use crate::config::{ConstraintChoice, ScaleChoice};
use crate::error::CliError;

/// Arguments of `tune`.
#[derive(Debug, Args)]
pub(crate) struct TuneArgs {
    /// Optimizer: pso-de (the paper's hybrid), pso, de, nelder-mead, or beyond the paper jde,
    /// lshade or cmaes, with the config's settings for it (`[optimizer.pso_de]`,
    /// `[optimizer.jde]`, ...; default: the config's `optimizer.algorithm`, pso-de).
    #[arg(long, value_parser = parse_algorithm)]
    pub(crate) algorithm: Option<AnyAlgorithm>,
    /// Seed of the ChaCha8 generator (same seed, same result).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Population size NP (default: the config's, Table II: 50; DE and PSO-DE need >= 4).
    #[arg(long)]
    pub(crate) population: Option<usize>,
    /// Generations after initialisation (default: the config's, Table II: 50).
    #[arg(long)]
    pub(crate) generations: Option<usize>,
    /// Constraint handling: deb (feasibility rules) or resample (the paper's steps 2, 6, 13)
    /// (default: the config's, deb).
    #[arg(long, value_enum)]
    pub(crate) constraints: Option<ConstraintChoice>,
    /// Search scale: linear (the paper's Kp, Ti, Td) or log (ln Kp, ln Ti, ln Td; same box)
    /// (default: the config's, linear).
    #[arg(long, value_enum)]
    pub(crate) scale: Option<ScaleChoice>,
    /// Print one JSON object {"kp", "ti", "td", "tf", "cost", "feasible", "evaluations",
    /// "history": [{"generation", "best_cost", "evaluations"}], ...} instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Specs, bounds and optimizer settings (`[spec]`, `[bounds]`, `[optimizer]`).
    #[command(flatten)]
    pub(crate) config: ConfigArg,
}

fn parse_algorithm(s: &str) -> Result<AnyAlgorithm, String> {
    s.parse()
        .map_err(|e: delta_pid::swarm_opt::Error| e.to_string())
}

/// The name of a constraint rule in `--json` (`null` for Nelder–Mead, which has its barrier).
fn constraints_name(c: Option<ConstraintHandling>) -> Option<&'static str> {
    c.map(|c| match c {
        ConstraintHandling::Resample { .. } => "resample",
        _ => "deb",
    })
}

/// `delta-pid tune`.
pub(crate) fn run(args: &TuneArgs) -> Output {
    let mut file = args.config.load()?;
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
    let scale = o.scale;
    let config = file.tuning()?.algorithm(algorithm).seed(args.seed);
    let population = algorithm.population();
    let constraints = constraints_name(algorithm.constraint_handling());
    let outcome = config.tune().map_err(CliError::failed)?;
    // The specs of the returned gains, re-checked with the general analysis.
    let spec = file.spec;
    let report = analyse(&outcome.gains, &spec).map_err(CliError::failed)?;
    if args.json {
        // The values the optimizer saw (consistent with the history); feasibility also re-checked.
        let mut v = report_json(&outcome.gains, &outcome.report);
        let history: Vec<_> = outcome
            .history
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
            .collect();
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
        obj.insert("history".into(), json!(history));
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
