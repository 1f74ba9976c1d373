//! Same seed, same bits: for every algorithm, with and without constraints, and (feature `rayon`)
//! with batches evaluated in parallel (the `Parallel` tests are real parallelism only with
//! `--features rayon`; without it `Parallel` is the serial fallback).

use swarm_opt::benchmarks::{G06, Rastrigin};
use swarm_opt::{
    AnyAlgorithm, BoundaryHandling, CmaEs, ConstraintHandling, De, DeStrategy, EpsilonLevel, Jde,
    Lshade, Problem, Pso, PsoDe, Report, Runner, UpdateOrder,
};

fn algorithms() -> Vec<AnyAlgorithm> {
    vec![
        Pso::default().into(),
        Pso::default()
            .with_boundary(BoundaryHandling::Reflect)
            .with_constraint_handling(ConstraintHandling::resample())
            .into(),
        De::default().into(),
        De::default()
            .with_strategy(DeStrategy::CurrentToBest1Bin)
            .with_boundary(BoundaryHandling::Resample)
            .into(),
        PsoDe::default().into(),
        PsoDe::default()
            .with_update_order(UpdateOrder::Synchronous)
            .into(),
        PsoDe::default()
            .with_update_order(UpdateOrder::Synchronous)
            .with_constraint_handling(ConstraintHandling::resample())
            .with_boundary(BoundaryHandling::Resample)
            .into(),
        CmaEs::default().into(),
        // Small λ and σ: restarts within the 20 generations (λ doubles, the mean is redrawn).
        CmaEs::default()
            .with_population(4)
            .unwrap()
            .with_sigma(0.01)
            .unwrap()
            .with_active(false)
            .into(),
        Jde::default().into(),
        Jde::default()
            .with_constraint_handling(ConstraintHandling::resample())
            .into(),
        // A small budget, so that the population shrinks within the 20 generations.
        Lshade::default().with_max_evaluations(2000).unwrap().into(),
        Lshade::JSO.with_max_evaluations(2000).unwrap().into(),
        Lshade::default()
            .with_max_evaluations(2000)
            .unwrap()
            .with_constraint_handling(ConstraintHandling::resample())
            .into(),
        // The ε-constrained method, its level still above 0 for most of the 20 generations.
        De::default()
            .with_constraint_handling(ConstraintHandling::Epsilon(
                EpsilonLevel::default()
                    .with_control_evaluations(800)
                    .unwrap(),
            ))
            .into(),
        Lshade::default()
            .with_max_evaluations(2000)
            .unwrap()
            .with_constraint_handling(ConstraintHandling::Epsilon(
                EpsilonLevel::default()
                    .with_control_evaluations(800)
                    .unwrap(),
            ))
            .into(),
    ]
}

fn run<P: Problem>(p: P, a: AnyAlgorithm, seed: u64) -> Report {
    Runner::new(p, a)
        .seed(seed)
        .max_generations(if a.key() == "cmaes" { 300 } else { 20 })
        .run()
        .unwrap()
}

/// Bitwise equality of two reports (f64 compared by bits, so NaN or -0.0 would show).
fn assert_same_bits(a: &Report, b: &Report) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.x), bits(&b.x));
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    assert_eq!(bits(&a.constraints), bits(&b.constraints));
    assert_eq!(a.evaluations, b.evaluations);
    assert_eq!(a.history.len(), b.history.len());
    for (ra, rb) in a.history.iter().zip(&b.history) {
        assert_eq!(ra.best_objective.to_bits(), rb.best_objective.to_bits());
        assert_eq!(ra.mean_objective.to_bits(), rb.mean_objective.to_bits());
        assert_eq!(ra.evaluations, rb.evaluations);
    }
}

#[test]
fn same_seed_same_bits() {
    for a in algorithms() {
        assert_same_bits(
            &run(Rastrigin::new(4), a, 11),
            &run(Rastrigin::new(4), a, 11),
        );
        assert_same_bits(&run(G06, a, 5), &run(G06, a, 5));
    }
}

#[test]
fn different_seeds_differ() {
    for a in algorithms() {
        let (r1, r2) = (run(Rastrigin::new(4), a, 1), run(Rastrigin::new(4), a, 2));
        if a.key() == "cmaes" {
            // CMA-ES starts at the box centre, Rastrigin's optimum: the best point is the same,
            // the sampled populations are not.
            let means = |r: &Report| {
                r.history
                    .iter()
                    .map(|h| h.mean_objective.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_ne!(means(&r1), means(&r2), "{a:?}");
        } else {
            assert_ne!(r1.x, r2.x, "{a:?}");
        }
    }
}

#[test]
fn parallel_batches_give_the_serial_bits() {
    use swarm_opt::Parallel;
    for a in algorithms() {
        for seed in [0, 7] {
            assert_same_bits(
                &run(Rastrigin::new(6), a, seed),
                &run(Parallel(Rastrigin::new(6)), a, seed),
            );
            assert_same_bits(&run(G06, a, seed), &run(Parallel(G06), a, seed));
        }
    }
}

/// The default `evaluate_batch` and the `Parallel` one agree row by row with `evaluate`.
#[test]
fn parallel_evaluate_batch_matches_rows() {
    use swarm_opt::Parallel;
    let points: Vec<f64> = (0..40).map(|k| 13.0 + 0.37 * k as f64).collect();
    let (mut f1, mut g1) = (vec![0.0; 20], vec![0.0; 40]);
    let (mut f2, mut g2) = (vec![0.0; 20], vec![0.0; 40]);
    G06.evaluate_batch(&points, &mut f1, &mut g1);
    Parallel(G06).evaluate_batch(&points, &mut f2, &mut g2);
    for k in 0..20 {
        let mut g = [0.0; 2];
        let f = G06.evaluate(&points[2 * k..2 * k + 2], &mut g);
        assert_eq!(f.to_bits(), f1[k].to_bits());
        assert_eq!(f.to_bits(), f2[k].to_bits());
        assert_eq!(g[0].to_bits(), g2[2 * k].to_bits());
        assert_eq!(g[1].to_bits(), g1[2 * k + 1].to_bits());
    }
}

/// With feature `rayon`, `Parallel` really evaluates on the rayon pool (not the serial
/// fallback): the batches of a DE run are evaluated on pool threads, and still give the serial
/// bits (the test above).
#[cfg(feature = "rayon")]
#[test]
fn parallel_batches_run_on_the_rayon_pool() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use swarm_opt::Parallel;
    struct Where {
        on_pool: AtomicUsize,
        off_pool: AtomicUsize,
    }
    impl Problem for Where {
        fn bounds(&self) -> &[(f64, f64)] {
            &[(-1.0, 1.0); 3]
        }
        fn objective(&self, x: &[f64]) -> f64 {
            let counter = if rayon::current_thread_index().is_some() {
                &self.on_pool
            } else {
                &self.off_pool
            };
            counter.fetch_add(1, Ordering::Relaxed);
            x.iter().map(|v| v * v).sum()
        }
    }
    let p = Where {
        on_pool: AtomicUsize::new(0),
        off_pool: AtomicUsize::new(0),
    };
    let r = Runner::new(Parallel(&p), De::default())
        .max_generations(3)
        .run()
        .unwrap();
    assert_eq!(p.on_pool.load(Ordering::Relaxed), r.evaluations);
    assert_eq!(p.off_pool.load(Ordering::Relaxed), 0);
    let serial = Runner::new(&p, De::default())
        .max_generations(3)
        .run()
        .unwrap();
    assert_same_bits(&r, &serial);
}
