//! The landscape of eq. 29 on the generic logarithmic scale (x = ln Kp, ln Ti, ln Td over the
//! paper's box): where the optimum is and which constraints are active there, where the
//! second local optimum (cost ≈ 0.0977) lies, how much of the box is feasible, and how much of
//! the feasible box drains into each optimum under a local search.
//!
//! ```text
//! cargo run --release -p delta-pid --example eq29_landscape
//! cargo run --release -p delta-pid --example eq29_landscape -- --grid 64 --starts 400
//! ```
//!
//! 1. An `N³` grid of cell centres over the log box: the feasible fraction, each constraint's
//!    violated fraction, the unanalysable fraction, the best feasible grid point.
//! 2. `--starts K` feasible grid points (evenly strided through the feasible ones) each polished
//!    by Nelder–Mead (extreme barrier, 3 000 evaluations): the end costs clustered, with the
//!    share of starts per cluster (the basins' share of the feasible box, as a local search sees
//!    them), one end point per cluster and its active constraints.

use delta_pid::freqspec::{ConstraintKind, LoopSpec};
use delta_pid::swarm_opt::{NelderMead, Problem, Runner};
use delta_pid::tuning::{
    BEST_KNOWN, Eq23Pid, FlatPhase, GainBounds, NUM_CONSTRAINTS, SearchScale, TuningProblem,
    UNANALYSABLE_VIOLATION,
};

fn main() {
    let mut n = 48usize;
    let mut starts = 300usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let value = args.next().unwrap_or_default();
        match a.as_str() {
            "--grid" => n = value.parse().expect("--grid N"),
            "--starts" => starts = value.parse().expect("--starts K"),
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
    let names: Vec<String> = ConstraintKind::ALL
        .iter()
        .map(|k| format!("{k:?}"))
        .collect();
    let mut g = [0.0; NUM_CONSTRAINTS];
    let xb = BEST_KNOWN.as_array().map(f64::ln);
    let fb = problem.evaluate(&xb, &mut g);
    println!("BEST_KNOWN x = {xb:.5?} cost {fb:.6}");
    for (k, name) in names.iter().enumerate() {
        println!("  g[{k}] {name:<28} {:+.3e}", g[k]);
    }
    let bounds = problem.bounds().to_vec();
    println!("log box {bounds:.4?}");

    // 1. the grid
    let mut feasible = Vec::new();
    let mut violated = [0usize; NUM_CONSTRAINTS];
    let mut unanalysable = 0usize;
    let mut best = (f64::INFINITY, [0.0; 3]);
    let total = n * n * n;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let x: [f64; 3] = [i, j, k].map(|c| c as f64).map(|c| c + 0.5);
                let x = [0, 1, 2].map(|d| {
                    let (lo, hi) = bounds[d];
                    lo + x[d] / n as f64 * (hi - lo)
                });
                let f = problem.evaluate(&x, &mut g);
                if g.iter().any(|&v| v >= UNANALYSABLE_VIOLATION) {
                    unanalysable += 1;
                    continue;
                }
                for (c, &v) in g.iter().enumerate() {
                    violated[c] += usize::from(v > 0.0);
                }
                if g.iter().all(|&v| v <= 0.0) {
                    feasible.push((x, f));
                    if f < best.0 {
                        best = (f, x);
                    }
                }
            }
        }
    }
    let pct = |c: usize| 100.0 * c as f64 / total as f64;
    println!(
        "grid {n}^3 = {total}: feasible {} ({:.2} %), unanalysable {unanalysable} ({:.2} %)",
        feasible.len(),
        pct(feasible.len()),
        pct(unanalysable)
    );
    for (c, name) in names.iter().enumerate() {
        println!(
            "  {name:<28} violated at {:.2} % of the grid",
            pct(violated[c])
        );
    }
    println!(
        "best feasible grid point x = {:.4?} cost {:.6} ({:.2} % above BEST_KNOWN)",
        best.1,
        best.0,
        100.0 * (best.0 / fb - 1.0)
    );
    let mut costs: Vec<f64> = feasible.iter().map(|p| p.1).collect();
    costs.sort_by(f64::total_cmp);
    for q in [0.001, 0.01, 0.1, 0.5] {
        println!(
            "  feasible grid cost quantile {q}: {:.5}",
            costs[(q * costs.len() as f64) as usize]
        );
    }

    // 2. local searches from feasible grid points
    let stride = (feasible.len() / starts.max(1)).max(1);
    let mut ends: Vec<(f64, [f64; 3], [f64; 3])> = Vec::new();
    for p in feasible.iter().step_by(stride).take(starts) {
        let nm = NelderMead::default()
            .with_max_evaluations(3_000)
            .expect("budget > 0");
        let report = Runner::new(&problem, nm)
            .starts(&p.0)
            .unlimited_generations()
            .max_evaluations(3_000)
            .run()
            .expect("valid settings");
        let x = [report.x[0], report.x[1], report.x[2]];
        ends.push((report.objective, p.0, x));
    }
    ends.sort_by(|a, b| a.0.total_cmp(&b.0));
    // clusters: end costs within 0.2 % of the cluster's first
    let mut clusters: Vec<Vec<usize>> = Vec::new();
    for (i, e) in ends.iter().enumerate() {
        match clusters.last_mut() {
            Some(c) if e.0 <= ends[c[0]].0 * 1.002 => c.push(i),
            _ => clusters.push(vec![i]),
        }
    }
    println!(
        "Nelder-Mead from {} feasible grid points (stride {stride}), end-cost clusters:",
        ends.len()
    );
    for c in &clusters {
        let e = &ends[c[0]];
        let f = problem.evaluate(&e.2, &mut g);
        let active: Vec<String> = g
            .iter()
            .enumerate()
            .filter(|(_, v)| **v > -1e-4)
            .map(|(k, v)| format!("{} ({v:+.1e})", names[k]))
            .collect();
        let starts_lo: [f64; 3] = c.iter().fold([f64::INFINITY; 3], |m, &i| {
            [0, 1, 2].map(|d| m[d].min(ends[i].1[d]))
        });
        let starts_hi: [f64; 3] = c.iter().fold([f64::NEG_INFINITY; 3], |m, &i| {
            [0, 1, 2].map(|d| m[d].max(ends[i].1[d]))
        });
        println!(
            "  cost {f:.6} .. {:.6}: {} starts ({:.1} %), end x = {:.4?}, gains {:.4?}, active: {}; starts span {:.2?} .. {:.2?}",
            ends[*c.last().expect("non-empty")].0,
            c.len(),
            100.0 * c.len() as f64 / ends.len() as f64,
            e.2,
            e.2.map(f64::exp),
            active.join(", "),
            starts_lo,
            starts_hi
        );
    }
}
