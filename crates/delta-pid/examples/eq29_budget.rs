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
//! cargo run --release -p delta-pid --example eq29_budget -- --algorithms jso --lshade-p 0.5 --first-seed 50 --seeds 300
//! ```
//!
//! `--runs K` (default 1) splits each seed's budget into K independent runs of budget / K
//! evaluations (seeds `seed + 1000 r`, r = 0..K), the best feasible end point taken: restarts
//! within the same budget, every evaluation counted. `--polish N` (default 0) gives the last N
//! evaluations of each run to a Nelder–Mead polish from its best point (`Runner::polish`, the
//! global search gets budget / K − N; the polish's evaluations are counted).
//!
//! `--epsilon TC[,CP[,THETA]]` runs the population algorithms (not CMA-ES or Nelder–Mead, which
//! have no constraint-handling setting) under the ε-constrained method
//! (`ConstraintHandling::Epsilon`): ε reaches 0 after TC evaluations, exponent CP (default 5),
//! θ rate THETA (default 0.2).
//!
//! Compositions tried (every evaluation counted): `--cma-polish N,SIGMA` gives the last N
//! evaluations to one CMA-ES run (σ = SIGMA of the ranges, no restarts) from the global run's
//! best point; `--handoff N,ALGORITHM` runs the named algorithm for N evaluations, then
//! ALGORITHM from its final population (as start points, same population size) for the rest;
//! `--lshade-p P` sets L-SHADE's p (jSO's `p_max`).
//!
//! `--algorithms jso` is [`Lshade::JSO`] (the L-SHADE variant of Brest, Maučec & Bošković,
//! CEC 2017), with the same budget handling as `lshade`; `--algorithms jso --lshade-p 0.5` is
//! the setting the README's eq. 29 evidence chose on seeds 0–49. `--de-f F`, `--de-cr CR` and
//! `--de-strategy rand1|best1|current-to-best1` set DE's operator.
//!
//! Tried and not kept (kept here so that the runs can be repeated): `--lhs on` starts the
//! population algorithms from a Latin hypercube of their population size; `--opposition on`
//! from the best half of `N` uniform points and their opposites (Rahnamayan, Tizhoosh &
//! Salama 2008; the 2N evaluations are counted and taken from the run's budget); `--race K,B`
//! runs K independent runs to B evaluations each and continues the best (by violation, then
//! cost) with what is left (L-SHADE/jSO get that as their own budget).
//!
//! The last column counts the failures by basin: B (the end point's Kp > 1 000, family B's
//! Kp ≈ 1 536) and A (the others, family A's shelf or a run not converged).
//!
//! Every algorithm gets the same evaluation budget (checked between generations, so a run may
//! overshoot by less than one generation; L-SHADE gets it as its own `max_evaluations`, so its
//! population shrinks over exactly this budget; PSO-DE's extra DE steps count as evaluations).

use delta_pid::freqspec::LoopSpec;
use delta_pid::swarm_opt::{
    Algorithm, AnyAlgorithm, ChaCha8Rng, CmaEs, ConstraintHandling, DeStrategy, EpsilonLevel,
    Lshade, NelderMead, Problem, Report, Runner, State, Termination, rand::SeedableRng,
};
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
    let mut epsilon: Option<EpsilonLevel> = None;
    let mut cma_polish: Option<(usize, f64)> = None;
    let mut handoff: Option<(usize, String)> = None;
    let mut lshade_p: Option<f64> = None;
    let mut de_f: Option<f64> = None;
    let mut lhs = false;
    let mut opposition = false;
    let mut race: Option<(usize, usize)> = None;
    let mut de_cr: Option<f64> = None;
    let mut de_strategy: Option<DeStrategy> = None;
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
            "--lshade-p" => lshade_p = Some(value.parse().expect("--lshade-p P")),
            "--de-f" => de_f = Some(value.parse().expect("--de-f F")),
            "--lhs" => lhs = value == "on",
            "--opposition" => opposition = value == "on",
            "--race" => {
                let (k, b) = value.split_once(',').expect("--race K,B");
                race = Some((k.parse().expect("K"), b.parse().expect("B")));
            }
            "--de-cr" => de_cr = Some(value.parse().expect("--de-cr CR")),
            "--de-strategy" => {
                de_strategy = Some(match value.as_str() {
                    "rand1" => DeStrategy::Rand1Bin,
                    "best1" => DeStrategy::Best1Bin,
                    "current-to-best1" => DeStrategy::CurrentToBest1Bin,
                    _ => panic!("--de-strategy rand1|best1|current-to-best1"),
                })
            }
            "--handoff" => {
                let (n, a) = value.split_once(',').expect("--handoff N,ALGORITHM");
                handoff = Some((n.parse().expect("N"), a.to_owned()));
            }
            "--cma-polish" => {
                let (n, s) = value.split_once(',').expect("--cma-polish N,SIGMA");
                cma_polish = Some((n.parse().expect("N"), s.parse().expect("SIGMA")));
            }
            "--epsilon" => {
                let parts: Vec<&str> = value.split(',').collect();
                let tc = parts[0].parse().expect("--epsilon TC[,CP[,THETA]]");
                let mut level = EpsilonLevel::default()
                    .with_control_evaluations(tc)
                    .expect("TC >= 1");
                if let Some(cp) = parts.get(1) {
                    level = level.with_cp(cp.parse().expect("CP")).expect("CP > 0");
                }
                if let Some(theta) = parts.get(2) {
                    level = level
                        .with_theta(theta.parse().expect("THETA"))
                        .expect("THETA in (0, 1]");
                }
                epsilon = Some(level);
            }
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
    if let Some(level) = epsilon {
        println!(
            "population algorithms under the epsilon-constrained method: T_c = {} evaluations, cp = {}, theta = {}",
            level.control_evaluations(),
            level.cp(),
            level.theta()
        );
    }
    println!();
    println!(
        "| algorithm | success (cost ≤ 1.01 · best known, feasible) | median cost | worst cost | median evaluations | failures in B / in A |"
    );
    println!("|---|---|---|---|---|---|");
    for name in algorithms.split(',') {
        let a: AnyAlgorithm = match name {
            "jso" => Lshade::JSO.into(),
            _ => name.parse().expect("an algorithm name"),
        };
        let a = match population {
            Some(n) => a.with_population(n).expect("a valid population"),
            None => a,
        };
        let a = match (epsilon, a.constraint_handling()) {
            (Some(level), Some(_)) => {
                a.with_constraint_handling(ConstraintHandling::Epsilon(level))
            }
            _ => a,
        };
        let cma_n = cma_polish.map_or(0, |c| c.0);
        let mut part = budget / runs - polish - cma_n;
        let n_init = match a {
            AnyAlgorithm::Lshade(l) => l.initial_population(problem.dimension()),
            other => other.population().unwrap_or(0),
        };
        if opposition {
            // 2·N_init evaluations choose the start population (counted).
            part -= 2 * n_init;
        }
        if let Some((k, b)) = race {
            // K runs to B evaluations each; the best one continues to its own budget, which is
            // what is left: part − (K − 1)·B.
            part -= (k - 1) * b;
        }
        let a = match a {
            AnyAlgorithm::Lshade(l) => {
                let l = l.with_max_evaluations(part).expect("budget > 0");
                match lshade_p {
                    Some(p) => l.with_p(p).expect("p in (0, 1]").into(),
                    None => l.into(),
                }
            }
            AnyAlgorithm::De(mut de) => {
                if let Some(f) = de_f {
                    de = de.with_f(f).expect("F in (0, 2]");
                }
                if let Some(cr) = de_cr {
                    de = de.with_cr(cr).expect("CR in [0, 1]");
                }
                if let Some(strategy) = de_strategy {
                    de = de.with_strategy(strategy);
                }
                de.into()
            }
            other => other,
        };
        let (mut in_b, mut in_a) = (0, 0);
        let mut costs = Vec::new();
        let mut evaluations = Vec::new();
        let mut ok = 0;
        for seed in first_seed..first_seed + seeds {
            let (mut cost, mut used, mut kp) = (f64::INFINITY, 0, f64::NAN);
            for r in 0..runs as u64 {
                let mut runner = Runner::new(&problem, a)
                    .seed(seed + 1000 * r)
                    .unlimited_generations()
                    .max_evaluations(part);
                if lhs {
                    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000 * r + 300);
                    runner = runner.starts(&latin_hypercube(problem.bounds(), n_init, &mut rng));
                }
                if opposition {
                    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000 * r + 300);
                    runner = runner.starts(&opposition_start(&problem, n_init, &mut rng));
                    used += 2 * n_init;
                }
                if polish > 0 {
                    runner = runner.polish(
                        NelderMead::default()
                            .with_max_evaluations(polish)
                            .expect("polish > 0"),
                    );
                }
                let mut report = if let Some((k, b)) = race {
                    let mut states = Vec::new();
                    for q in 0..k as u64 {
                        let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000 * r + 100 * q);
                        let mut st = a.init(&problem, &mut rng).expect("valid settings");
                        while st.evaluations() < b && !st.is_converged() {
                            a.step(&problem, &mut st, &mut rng).expect("valid settings");
                        }
                        states.push((st, rng));
                    }
                    let spent: usize = states.iter().map(|(s, _)| s.evaluations()).sum();
                    let key = |s: &delta_pid::swarm_opt::AnyState| {
                        (s.best_violation(), s.best_objective())
                    };
                    let (mut st, mut rng) = states
                        .into_iter()
                        .min_by(|x, y| key(&x.0).partial_cmp(&key(&y.0)).expect("no NaN"))
                        .expect("K >= 1");
                    let others = spent - st.evaluations();
                    while st.evaluations() + others < part + (k - 1) * b && !st.is_converged() {
                        a.step(&problem, &mut st, &mut rng).expect("valid settings");
                    }
                    Report {
                        x: st.best_position().to_vec(),
                        objective: st.best_objective(),
                        constraints: st.best_constraints().to_vec(),
                        violation: st.best_violation(),
                        feasible: st.best_is_feasible(),
                        evaluations: st.evaluations() + others,
                        generations: st.generation(),
                        termination: Termination::Converged,
                        history: Vec::new(),
                        polish: None,
                    }
                } else if let Some((first, ref second)) = handoff {
                    let (r1, st) = Runner::new(&problem, a)
                        .seed(seed + 1000 * r)
                        .unlimited_generations()
                        .max_evaluations(first)
                        .run_with_state()
                        .expect("valid settings");
                    let starts = st.as_population().expect("a population").personal_bests();
                    let b: AnyAlgorithm = second.parse().expect("an algorithm name");
                    let rest = part - r1.evaluations;
                    let b = match b {
                        AnyAlgorithm::Lshade(l) => {
                            let n = l.with_max_evaluations(rest).expect("budget > 0");
                            let np = starts.len() / 3;
                            n.with_population(np).expect("population").into()
                        }
                        other => other.with_population(starts.len() / 3).expect("np"),
                    };
                    let mut r2 = Runner::new(&problem, b)
                        .seed(seed + 1000 * r + 500)
                        .starts(starts)
                        .unlimited_generations()
                        .max_evaluations(rest)
                        .run()
                        .expect("valid settings");
                    r2.evaluations += r1.evaluations;
                    r2
                } else {
                    runner.run().expect("valid settings")
                };
                if let Some((n, sigma)) = cma_polish {
                    let local = CmaEs::default()
                        .with_sigma(sigma)
                        .expect("sigma > 0")
                        .with_restarts(0);
                    let mut rng = ChaCha8Rng::seed_from_u64(seed + 7777);
                    let mut st = local
                        .init_at(&problem, &report.x)
                        .expect("a start in the box");
                    while st.evaluations() < n && !st.is_converged() {
                        local
                            .step(&problem, &mut st, &mut rng)
                            .expect("valid settings");
                    }
                    let r = (st.best_objective(), st.best_is_feasible(), st.evaluations());
                    report.evaluations += r.2;
                    if r.1 && (!report.feasible || r.0 < report.objective) {
                        report.objective = r.0;
                        report.feasible = true;
                        report.x = st.best_position().to_vec();
                    }
                }
                if report.feasible && report.objective < cost {
                    cost = report.objective;
                    kp = report.x[0].exp();
                }
                used += report.evaluations;
            }
            let success = cost <= 1.01 * best;
            ok += usize::from(success);
            // A failure's basin: family B has Kp ≈ 1 536, family A Kp ≈ 421–428 (see the
            // README's landscape).
            if !success && kp > 1000.0 {
                in_b += 1;
            } else if !success && kp.is_finite() {
                in_a += 1;
            }
            costs.push(cost);
            evaluations.push(used);
        }
        costs.sort_by(f64::total_cmp);
        evaluations.sort_unstable();
        println!(
            "| {name} | {ok}/{seeds} ({:.0} %) | {:.6} | {:.6} | {} | {in_b} / {in_a} |",
            100.0 * ok as f64 / seeds as f64,
            costs[costs.len() / 2],
            costs[costs.len() - 1],
            evaluations[evaluations.len() / 2],
        );
    }
}

/// `n` points of a Latin hypercube in `bounds`, row-major: in each variable every one of `n`
/// equal strata holds one point, uniformly placed in it (McKay, Beckman & Conover 1979).
fn latin_hypercube(bounds: &[(f64, f64)], n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    use delta_pid::swarm_opt::rand::{Rng, seq::SliceRandom};
    let d = bounds.len();
    let mut x = vec![0.0; n * d];
    let mut strata: Vec<usize> = (0..n).collect();
    for (j, &(lo, hi)) in bounds.iter().enumerate() {
        strata.shuffle(rng);
        for (i, &k) in strata.iter().enumerate() {
            let u = (k as f64 + rng.random::<f64>()) / n as f64;
            x[i * d + j] = (lo + u * (hi - lo)).clamp(lo, hi);
        }
    }
    x
}

/// Opposition-based initialisation (S. Rahnamayan, H. R. Tizhoosh, M. M. A. Salama, IEEE TEC
/// 12(1), 2008, Algorithm 1's initialisation): `n` uniform points and their opposites
/// `lo + hi − x`, the `n` best of the `2n` (Deb's rules: violation, then cost) kept.
fn opposition_start<P: Problem>(problem: &P, n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    use delta_pid::swarm_opt::rand::Rng;
    let bounds = problem.bounds();
    let d = bounds.len();
    let mut points = Vec::with_capacity(2 * n);
    for _ in 0..n {
        let x: Vec<f64> = bounds
            .iter()
            .map(|&(lo, hi)| lo + rng.random::<f64>() * (hi - lo))
            .collect();
        let o = x
            .iter()
            .zip(bounds)
            .map(|(&x, &(lo, hi))| lo + hi - x)
            .collect();
        points.push(x);
        points.push(o);
    }
    let mut g = vec![0.0; problem.num_constraints()];
    let mut scored: Vec<(f64, f64, Vec<f64>)> = points
        .into_iter()
        .map(|x| {
            let f = problem.evaluate(&x, &mut g);
            let v: f64 = g.iter().map(|&g| g.max(0.0)).sum();
            (v, f, x)
        })
        .collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut starts = Vec::with_capacity(n * d);
    for (_, _, x) in scored.into_iter().take(n) {
        starts.extend(x);
    }
    starts
}
