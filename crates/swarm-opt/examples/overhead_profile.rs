//! A driver for instruction counts of the optimizers' own work: one run of an algorithm on
//! sphere-30 for 30 000 evaluations (the `overhead_d30` group of `benches/overhead.rs`), seed 7,
//! inside the function `profiled_run`, so that callgrind can count that function alone.
//!
//! ```text
//! cargo build --release -p swarm-opt --example overhead_profile
//! valgrind --tool=callgrind --toggle-collect='*profiled_run*' \
//!     target/release/examples/overhead_profile pso
//! callgrind_annotate callgrind.out.<pid>
//! ```
//!
//! Instructions per evaluation = the collected total / the evaluations printed (they include
//! the sphere-30 evaluations themselves: `sphere` as the algorithm name counts 30 000 of those
//! alone). It also prints the final objective's and point's bits, and those of a second run on
//! Rosenbrock-10 (5 000 evaluations, not profiled; its optimum is not the box centre, where
//! CMA-ES starts), so that two builds can be checked to run the same trajectories.

use std::hint::black_box;
use swarm_opt::benchmarks::{Rosenbrock, Sphere};
use swarm_opt::{AnyAlgorithm, Problem, Runner};

const EVALUATIONS: usize = 30_000;

#[inline(never)]
fn profiled_run(problem: &Sphere, algorithm: AnyAlgorithm) -> swarm_opt::Report {
    Runner::new(black_box(problem), algorithm)
        .seed(black_box(7))
        .unlimited_generations()
        .max_evaluations(EVALUATIONS)
        .run()
        .expect("valid settings")
}

#[inline(never)]
fn profiled_run_sphere(problem: &Sphere) -> f64 {
    let x = [0.5; 30];
    let mut acc = 0.0;
    for _ in 0..EVALUATIONS {
        acc += problem.objective(black_box(&x));
    }
    acc
}

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "pso".into());
    let problem = Sphere::new(30);
    if name == "sphere" {
        println!(
            "sphere evaluations {EVALUATIONS} sum {}",
            profiled_run_sphere(&problem)
        );
        return;
    }
    let algorithm: AnyAlgorithm = match name.parse().expect("an algorithm name") {
        AnyAlgorithm::Lshade(l) => l
            .with_max_evaluations(EVALUATIONS)
            .expect("budget > 0")
            .into(),
        // Its own budget (1 000 by default, a polish's) would stop it after 1 002.
        AnyAlgorithm::NelderMead(n) => n
            .with_max_evaluations(EVALUATIONS)
            .expect("budget > 0")
            .into(),
        other => other,
    };
    let report = profiled_run(&problem, algorithm);
    let check = Runner::new(Rosenbrock::new(10), algorithm)
        .seed(3)
        .unlimited_generations()
        .max_evaluations(5_000)
        .run()
        .expect("valid settings");
    println!(
        "{name} evaluations {} generations {} objective {:e} bits {:016x}; rosenbrock-10 {:e} bits {:016x}",
        report.evaluations,
        report.generations,
        report.objective,
        bits(&report),
        check.objective,
        bits(&check)
    );
}

fn bits(report: &swarm_opt::Report) -> u64 {
    let mut hash = report.objective.to_bits();
    for x in &report.x {
        hash = hash.rotate_left(7) ^ x.to_bits();
    }
    hash
}
