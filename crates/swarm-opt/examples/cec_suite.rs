//! Every algorithm of the crate on the shifted and rotated suite of [`swarm_opt::suite`]: nine
//! functions, D = 10 and 30, the CEC budget of 10 000·D evaluations, 15 seeds (0–14) per cell.
//!
//! ```text
//! cargo run --release -p swarm-opt --example cec_suite                       # the full study
//! cargo run --release -p swarm-opt --example cec_suite -- --quick            # D = 10, 3 seeds, 1/10 of the budget
//! cargo run --release -p swarm-opt --example cec_suite -- --dims 10 --seeds 15 --algorithms jde,lshade,cmaes
//! cargo run --release -p swarm-opt --example cec_suite -- --export suite.json --dims 10,30 --seeds 0
//! ```
//!
//! Options: `--dims 10,30`, `--seeds N`, `--algorithms a,b,...` (default: all seven),
//! `--instance S` (the seed of the shifts and rotations, default 1), `--budget-factor K`
//! (budget K·D, default 10 000), `--threads T` (runs in parallel, default 1; results do not
//! depend on it), `--export PATH` (write the instances — bounds, shift, matrix, optimum — as
//! JSON, for `scripts/compare_swarm_opt.py`), `--json PATH` (write every run's final error), and
//! `--quick`.
//!
//! A cell is `successes/seeds (median final error)`, a success being an error ≤ 1e-8. Runs go
//! to the budget (no target stop) or to the algorithm's own stop (CMA-ES after its last IPOP
//! restart, Nelder–Mead never within this budget). The budget is checked between generations,
//! so a run may overshoot it by less than one generation; L-SHADE gets it as its own
//! `max_evaluations`, so its population shrinks over exactly this budget.

use std::fmt::Write as _;
use swarm_opt::suite::{Function, SuiteProblem};
use swarm_opt::{AnyAlgorithm, Problem, Runner};

fn run(p: &SuiteProblem, a: AnyAlgorithm, seed: u64, budget: usize) -> f64 {
    let a = match a {
        AnyAlgorithm::Lshade(l) => l.with_max_evaluations(budget).expect("budget > 0").into(),
        other => other,
    };
    let r = Runner::new(p, a)
        .seed(seed)
        .unlimited_generations()
        .max_evaluations(budget)
        .run()
        .expect("valid problem and settings");
    p.error(r.objective)
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", items.join(","))
}

fn main() {
    let mut algorithms = "pso,de,pso-de,jde,lshade,cmaes,nelder-mead".to_owned();
    let mut dims = vec![10usize, 30];
    let mut seeds = 15u64;
    let mut instance = 1u64;
    let mut factor = swarm_opt::suite::budget(1);
    let mut threads = 1usize;
    let mut export: Option<String> = None;
    let mut json: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--quick" {
            dims = vec![10];
            seeds = 3;
            factor = 1_000;
            continue;
        }
        let value = args.next().unwrap_or_default();
        match a.as_str() {
            "--algorithms" => algorithms = value,
            "--dims" => {
                dims = value
                    .split(',')
                    .map(|d| d.parse().expect("--dims 10,30"))
                    .collect();
            }
            "--seeds" => seeds = value.parse().expect("--seeds N"),
            "--instance" => instance = value.parse().expect("--instance S"),
            "--budget-factor" => factor = value.parse().expect("--budget-factor K"),
            "--threads" => threads = value.parse().expect("--threads T"),
            "--export" => export = Some(value),
            "--json" => json = Some(value),
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
    }
    let algorithms: Vec<AnyAlgorithm> = algorithms
        .split(',')
        .map(|n| n.parse().expect("an algorithm name"))
        .collect();
    let problems: Vec<SuiteProblem> = dims
        .iter()
        .flat_map(|&d| {
            Function::ALL
                .into_iter()
                .map(move |f| SuiteProblem::new(f, d, instance).expect("2 <= D <= 128"))
        })
        .collect();

    if let Some(path) = export {
        let mut out = String::from("[\n");
        for (k, p) in problems.iter().enumerate() {
            let (lo, hi) = p.bounds()[0];
            // A check point (the box's 0.3/0.7 pattern) and its value, for the other side's test.
            let check: Vec<f64> = (0..p.dimension())
                .map(|j| lo + (hi - lo) * if j % 2 == 0 { 0.3 } else { 0.7 })
                .collect();
            let _ = write!(
                out,
                "{{\"function\":\"{}\",\"dimension\":{},\"instance\":{},\"lower\":{lo:e},\"upper\":{hi:e},\
                 \"offset\":{:e},\"optimum_value\":{:e},\"shift\":{},\"rotation\":{},\"optimum\":{},\"check_x\":{},\"check_f\":{:e}}}",
                p.function(),
                p.dimension(),
                p.seed(),
                p.function().offset(),
                p.optimum_value(),
                list(p.shift()),
                list(p.rotation()),
                list(p.optimum()),
                list(&check),
                p.objective(&check),
            );
            out.push_str(if k + 1 < problems.len() { ",\n" } else { "\n" });
        }
        out.push(']');
        std::fs::write(&path, out).expect("write the export file");
        eprintln!("wrote {} instances to {path}", problems.len());
        if seeds == 0 {
            return;
        }
    }

    // Every (problem, algorithm, seed) run, spread over `threads` workers; results by index.
    let jobs: Vec<(usize, usize, u64)> = (0..problems.len())
        .flat_map(|p| (0..algorithms.len()).flat_map(move |a| (0..seeds).map(move |s| (p, a, s))))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(vec![f64::NAN; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(p, a, s)) = jobs.get(k) else { break };
                    let problem = &problems[p];
                    let e = run(problem, algorithms[a], s, factor * problem.dimension());
                    results.lock().expect("no worker panicked")[k] = e;
                }
            });
        }
    });
    let results = results.into_inner().expect("no worker panicked");

    let mut json_out = String::from("[\n");
    print!("| function | D | budget |");
    for a in &algorithms {
        print!(" {} |", a.key());
    }
    println!();
    print!("|---|---:|---:|");
    for _ in &algorithms {
        print!("---|");
    }
    println!();
    for (pi, p) in problems.iter().enumerate() {
        print!(
            "| {} | {} | {} |",
            p.function(),
            p.dimension(),
            factor * p.dimension()
        );
        for (ai, a) in algorithms.iter().enumerate() {
            let start = (pi * algorithms.len() + ai) * seeds as usize;
            let errors = &results[start..start + seeds as usize];
            let mut sorted = errors.to_vec();
            sorted.sort_by(f64::total_cmp);
            let ok = sorted
                .iter()
                .filter(|&&e| e <= swarm_opt::suite::SUCCESS)
                .count();
            print!(" {ok}/{seeds} ({:.1e}) |", median(&sorted));
            let _ = writeln!(
                json_out,
                "{{\"function\":\"{}\",\"dimension\":{},\"algorithm\":\"{}\",\"errors\":{}}},",
                p.function(),
                p.dimension(),
                a.key(),
                list(errors)
            );
        }
        println!();
    }
    if let Some(path) = json {
        if json_out.ends_with(",\n") {
            json_out.truncate(json_out.len() - 2);
            json_out.push('\n');
        }
        json_out.push(']');
        std::fs::write(&path, json_out).expect("write the results file");
        eprintln!("wrote the runs to {path}");
    }
}
