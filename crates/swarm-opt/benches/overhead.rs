//! Optimizer overhead: one full run of NP = 50 × 50 generations (Table II) of each algorithm on a
//! cheap 3-D function (sphere) and on g06, so the time is almost all the optimizer's own
//! bookkeeping; and the paper's tuning run (PSO-DE, NP 50, 50 generations) on a 3-D problem
//! whose evaluation costs about 1 µs.
//!
//! Group `overhead_d30`: every algorithm for 30 000 evaluations of sphere-30 (about 10 ns an
//! evaluation, timed alone as `sphere30_one_evaluation`), reported per evaluation (criterion's
//! throughput): the optimizer's own cost per evaluation at D = 30. This group is timed in the
//! benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`, through criterion's `iter_custom`),
//! not wall-clock time, so that a run on a loaded machine is not inflated by the time the thread
//! waits for a core; on an idle machine the two agree.
//!
//! `cargo bench -p swarm-opt --bench overhead -- --warm-up-time 1 --measurement-time 3`
//! `cargo bench -p swarm-opt --bench overhead -- overhead_d30`

use criterion::Criterion;
use std::hint::black_box;
use std::time::Duration;

use swarm_opt::benchmarks::{G06, Sphere};
use swarm_opt::{AnyAlgorithm, ConstraintHandling, De, Problem, Pso, PsoDe, Runner, UpdateOrder};

fn algorithms() -> [(&'static str, AnyAlgorithm); 4] {
    [
        ("pso", Pso::default().into()),
        ("de", De::default().into()),
        ("pso-de", PsoDe::default().into()),
        (
            "pso-de-sync",
            PsoDe::default()
                .with_update_order(UpdateOrder::Synchronous)
                .into(),
        ),
    ]
}

fn table_ii_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("np50_gen50_sphere3");
    let problem = Sphere::new(3);
    for (name, algorithm) in algorithms() {
        group.bench_function(name, |b| {
            b.iter(|| {
                Runner::new(black_box(&problem), algorithm)
                    .seed(black_box(7))
                    .max_generations(50)
                    .run()
                    .map(|r| r.objective)
            });
        });
    }
    group.finish();

    let mut group = c.benchmark_group("np50_gen50_g06");
    for (name, algorithm) in algorithms() {
        group.bench_function(name, |b| {
            b.iter(|| {
                Runner::new(black_box(G06), algorithm)
                    .seed(black_box(7))
                    .run()
                    .map(|r| r.objective)
            });
        });
    }
    let resample = PsoDe::default().with_constraint_handling(ConstraintHandling::resample());
    group.bench_function("pso-de-resample", |b| {
        b.iter(|| {
            Runner::new(black_box(G06), resample)
                .seed(black_box(7))
                .run()
                .map(|r| r.objective)
        });
    });
    group.finish();
}

/// A 3-D problem whose evaluation costs about a microsecond (a fixed chain of dependent
/// floating-point operations), to time the paper's tuning run at the cost per evaluation.
struct Microsecond {
    iterations: usize,
}

impl Problem for Microsecond {
    fn bounds(&self) -> &[(f64, f64)] {
        &[(1.0, 5000.0), (0.01, 5000.0), (0.001, 1.0)]
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let mut acc = x[0] * 1e-3 + x[1] * 1e-4 + x[2];
        for _ in 0..self.iterations {
            acc = (acc * 0.999_999 + 0.5).sqrt();
        }
        acc + x.iter().map(|v| v * v).sum::<f64>() * 1e-9
    }
    fn num_constraints(&self) -> usize {
        4
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        g[0] = x[0] - 4000.0;
        g[1] = 0.02 - x[1];
        g[2] = x[2] - 0.9;
        g[3] = -x[0] * x[2];
    }
}

fn microsecond_evaluations(c: &mut Criterion) {
    let problem = Microsecond { iterations: 120 };
    let mut group = c.benchmark_group("cost_1us");
    group.bench_function("one_evaluation", |b| {
        let mut g = [0.0; 4];
        b.iter(|| problem.evaluate(black_box(&[100.0, 1.0, 0.01]), &mut g));
    });
    group.bench_function("pso-de_np50_gen50", |b| {
        b.iter(|| {
            Runner::new(black_box(&problem), PsoDe::default())
                .seed(black_box(7))
                .run()
                .map(|r| r.evaluations)
        });
    });
    group.finish();
}

/// `iters` calls of `f`, timed in this thread's CPU time.
fn cpu_timed<T>(iters: u64, mut f: impl FnMut() -> T) -> Duration {
    let start = cpu_time::ThreadTime::now();
    for _ in 0..iters {
        black_box(f());
    }
    start.elapsed()
}

fn overhead_d30(c: &mut Criterion) {
    const EVALUATIONS: usize = 30_000;
    let problem = Sphere::new(30);
    let mut group = c.benchmark_group("overhead_d30");
    group.bench_function("sphere30_one_evaluation", |b| {
        b.iter_custom(|iters| cpu_timed(iters, || problem.objective(black_box(&[0.5; 30]))));
    });
    for name in [
        "pso",
        "de",
        "pso-de",
        "jde",
        "lshade",
        "cmaes",
        "nelder-mead",
    ] {
        let algorithm: AnyAlgorithm = match name.parse().expect("a name") {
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
        let run = || {
            Runner::new(black_box(&problem), algorithm)
                .seed(black_box(7))
                .unlimited_generations()
                .max_evaluations(EVALUATIONS)
                .run()
                .map(|r| r.evaluations)
        };
        // The throughput is the run's own count (a run overshoots by less than a generation).
        let used = run().expect("valid settings");
        group.throughput(criterion::Throughput::Elements(used as u64));
        group.bench_function(name, |b| b.iter_custom(|iters| cpu_timed(iters, run)));
    }
    group.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    overhead_d30(&mut c);
    table_ii_run(&mut c);
    microsecond_evaluations(&mut c);
    c.final_summary();
}
