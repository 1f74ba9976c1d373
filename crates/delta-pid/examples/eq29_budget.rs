//! Eq. 29 at the paper's budget: every swarm-opt algorithm on the paper's (Kp, Ti, Td) box,
//! searched on the generic logarithmic scale, with 2 550 evaluations (NP 50 × 51 generations of
//! Table II), over 50 seeds. A run succeeds when it ends feasible (every spec with the facade's
//! margin) with a cost within 1 % of [`BEST_KNOWN`]'s.
//!
//! ```text
//! cargo run --release -p delta-pid --example eq29_budget
//! cargo run --release -p delta-pid --example eq29_budget -- --seeds 20 --budget 2550 --algorithms de,jde
//! cargo run --release -p delta-pid --example eq29_budget -- --algorithms lshade,cmaes --population 20
//! cargo run --release -p delta-pid --example eq29_budget -- --algorithms lshade,jde --runs 2
//! ```
//!
//! `--runs K` (default 1) splits each seed's budget into K independent runs of budget / K
//! evaluations (seeds `seed + 1000 r`, r = 0..K), the best feasible end point taken: restarts
//! within the same budget, every evaluation counted. `--polish N` (default 0) gives the last N
//! evaluations of each run to a Nelder–Mead polish from its best point (`Runner::polish`, the
//! global search gets budget / K − N; the polish's evaluations are counted).
//!
//! Every algorithm gets the same evaluation budget (checked between generations, so a run may
//! overshoot by less than one generation; L-SHADE gets it as its own `max_evaluations`, so its
//! population shrinks over exactly this budget; PSO-DE's extra DE steps count as evaluations).

use delta_pid::freqspec::LoopSpec;
use delta_pid::swarm_opt::{AnyAlgorithm, NelderMead, Problem, Runner};
use delta_pid::tuning::{
    BEST_KNOWN, Eq23Pid, FlatPhase, GainBounds, NUM_CONSTRAINTS, SearchScale, TuningProblem,
};

fn main() {
    let mut seeds = 50u64;
    let mut budget = 2_550usize;
    let mut algorithms = "pso-de,pso,de,jde,lshade,cmaes,nelder-mead".to_owned();
    let mut population: Option<usize> = None;
    let mut runs = 1usize;
    let mut polish = 0usize;
    let mut first_seed = 0u64;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let value = args.next().unwrap_or_default();
        match a.as_str() {
            "--seeds" => seeds = value.parse().expect("--seeds N"),
            "--budget" => budget = value.parse().expect("--budget N"),
            "--algorithms" => algorithms = value,
            "--population" => population = Some(value.parse().expect("--population N")),
            "--runs" => runs = value.parse().expect("--runs K"),
            "--polish" => polish = value.parse().expect("--polish N"),
            "--first-seed" => first_seed = value.parse().expect("--first-seed S"),
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
    }
    let problem = TuningProblem::with(
        Eq23Pid::new(GainBounds::paper(), SearchScale::Logarithmic),
        FlatPhase::new(LoopSpec::paper()),
    );
    let mut g = [0.0; NUM_CONSTRAINTS];
    let best = problem.evaluate(&BEST_KNOWN.as_array().map(f64::ln), &mut g);
    assert!(
        runs >= 1 && budget / runs > polish,
        "--runs K and --polish N with budget / K > N"
    );
    println!(
        "eq. 29, log scale, budget {budget} evaluations ({runs} run(s) of {} each, the last {polish} a polish), {seeds} seeds from {first_seed}; BEST_KNOWN cost {best:.6}",
        budget / runs
    );
    println!();
    println!(
        "| algorithm | success (cost ≤ 1.01 · best known, feasible) | median cost | worst cost | median evaluations |"
    );
    println!("|---|---|---|---|---|");
    for name in algorithms.split(',') {
        let a: AnyAlgorithm = name.parse().expect("an algorithm name");
        let a = match population {
            Some(n) => a.with_population(n).expect("a valid population"),
            None => a,
        };
        let part = budget / runs - polish;
        let a = match a {
            AnyAlgorithm::Lshade(l) => l.with_max_evaluations(part).expect("budget > 0").into(),
            other => other,
        };
        let mut costs = Vec::new();
        let mut evaluations = Vec::new();
        let mut ok = 0;
        for seed in first_seed..first_seed + seeds {
            let (mut cost, mut used) = (f64::INFINITY, 0);
            for r in 0..runs as u64 {
                let mut runner = Runner::new(&problem, a)
                    .seed(seed + 1000 * r)
                    .unlimited_generations()
                    .max_evaluations(part);
                if polish > 0 {
                    runner = runner.polish(
                        NelderMead::default()
                            .with_max_evaluations(polish)
                            .expect("polish > 0"),
                    );
                }
                let report = runner.run().expect("valid settings");
                if report.feasible {
                    cost = cost.min(report.objective);
                }
                used += report.evaluations;
            }
            ok += usize::from(cost <= 1.01 * best);
            costs.push(cost);
            evaluations.push(used);
        }
        costs.sort_by(f64::total_cmp);
        evaluations.sort_unstable();
        println!(
            "| {} | {ok}/{seeds} ({:.0} %) | {:.6} | {:.6} | {} |",
            a.key(),
            100.0 * ok as f64 / seeds as f64,
            costs[costs.len() / 2],
            costs[costs.len() - 1],
            evaluations[evaluations.len() / 2]
        );
    }
}
