//! A generation allocates nothing: every buffer is allocated once by `init`. (Its own test
//! binary, with a counting global allocator and no libtest harness (`harness = false`), so no
//! other thread's allocations are counted; it fails by panicking.)

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;
use swarm_opt::benchmarks::{G06, Rastrigin};
use swarm_opt::multi_benchmarks::{Tnk, Zdt1};
use swarm_opt::{
    Algorithm, AnyAlgorithm, BoundaryHandling, CmaEs, ConstraintHandling, De, DeStrategy,
    InitialStep, Jde, Lshade, MultiProblem, NelderMead, Nsga2, Problem, Pso, PsoDe, State,
    UpdateOrder,
};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn steps_allocate_nothing<P: Problem>(problem: &P, a: AnyAlgorithm) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut state = a.init(problem, &mut rng).unwrap();
    let region = Region::new(GLOBAL);
    for _ in 0..30 {
        a.step(problem, &mut state, &mut rng).unwrap();
    }
    let change = region.change();
    assert_eq!(
        (change.allocations, change.reallocations),
        (0, 0),
        "{a:?} allocated during steps"
    );
    // Nelder–Mead stops counting once converged (the small budget above): at most 30.
    assert!(state.generation() <= 30 && state.generation() > 0);
    if state.as_cma().is_some() {
        assert_eq!(state.generation(), 30);
    }
    if let Some(p) = state.as_population() {
        assert_eq!(state.generation(), 30);
        if matches!(a, AnyAlgorithm::Lshade(l) if l.max_evaluations() == Some(300)) {
            assert_eq!(p.population(), 4, "L-SHADE reduced to N_min");
        }
    }
}

/// CMA-ES allocates only at an IPOP restart to a larger λ than any before (its sample buffers
/// grow once, by `Vec::resize`: at most 8 allocations — weights, z, y, samples, objectives,
/// constraints, violations, order); every other generation, the eigendecompositions (tridiagonal QL, in
/// place) included, allocates nothing.
fn cma_allocates_only_at_restarts<P: Problem>(problem: &P) {
    let a = CmaEs::default()
        .with_population(4)
        .unwrap()
        .with_sigma(0.01)
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut state = a.init(problem, &mut rng).unwrap();
    let (mut quiet, mut restarts) = (0, 0);
    while state.restarts() < 3 {
        let before = state.restarts();
        let region = Region::new(GLOBAL);
        a.step(problem, &mut state, &mut rng).unwrap();
        let change = region.change();
        let allocated = change.allocations + change.reallocations;
        if state.restarts() > before {
            restarts += 1;
            assert!(allocated <= 8, "a restart allocated {allocated} times");
        } else {
            quiet += 1;
            assert_eq!(allocated, 0, "generation {} allocated", state.generation());
        }
        assert!(state.generation() < 100_000, "no restart happened");
    }
    assert!(restarts == 3 && quiet > 30, "{restarts} {quiet}");
}

fn main() {
    generations_do_not_allocate();
    cma_allocates_only_at_restarts(&Rastrigin::new(5));
    cma_allocates_only_at_restarts(&G06);
    println!(
        "no_alloc: 0 allocations in 30 steps of each of 20 algorithm settings on 2 problems; CMA-ES only at restarts"
    );
    nsga2_generations_do_not_allocate();
    println!("no_alloc: 0 allocations in 30 NSGA-II generations on ZDT1 and TNK");
}

fn nsga2_generations_do_not_allocate() {
    fn check<P: MultiProblem>(problem: &P, nsga2: Nsga2) {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut state = nsga2.init(problem, &mut rng).unwrap();
        let region = Region::new(GLOBAL);
        for _ in 0..30 {
            nsga2.step(problem, &mut state, &mut rng).unwrap();
        }
        let change = region.change();
        assert_eq!(
            (change.allocations, change.reallocations),
            (0, 0),
            "NSGA-II allocated during generations"
        );
        assert_eq!(state.generation(), 30);
    }
    check(&Zdt1::new(), Nsga2::default());
    check(&Tnk, Nsga2::default().with_population(30).unwrap());
    // Without `rayon`, `Parallel` is the serial fallback and must not allocate either. With it,
    // rayon's own pool bookkeeping (job injection, worker thread-locals) sometimes allocates on the
    // worker threads, which this process-wide counter sees (2 allocations in 1 of 2 CI runs): that
    // is not the algorithm's, whose claim the serial checks above make.
    #[cfg(not(feature = "rayon"))]
    check(
        &swarm_opt::Parallel(Tnk),
        Nsga2::default().with_population(30).unwrap(),
    );
}

fn generations_do_not_allocate() {
    // The counter sees allocations at all (so the zero below means something).
    let probe = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(probe.change().allocations >= 1 && v.len() == 16);

    let resample = ConstraintHandling::resample();
    let epsilon = ConstraintHandling::Epsilon(
        swarm_opt::EpsilonLevel::default()
            .with_control_evaluations(1000)
            .unwrap(),
    );
    let algorithms: [AnyAlgorithm; 20] = [
        Pso::default().into(),
        Pso::default()
            .with_boundary(BoundaryHandling::Reflect)
            .with_constraint_handling(resample)
            .into(),
        De::default().into(),
        De::default()
            .with_strategy(DeStrategy::CurrentToBest1Bin)
            .with_boundary(BoundaryHandling::Resample)
            .into(),
        De::default().with_constraint_handling(resample).into(),
        PsoDe::default().into(),
        PsoDe::default().with_constraint_handling(resample).into(),
        PsoDe::default()
            .with_update_order(UpdateOrder::Synchronous)
            .with_constraint_handling(resample)
            .into(),
        // Budgets large enough that 30 steps stay within the first runs and restarts.
        NelderMead::default().into(),
        NelderMead::default()
            .with_initial_step(InitialStep::Absolute(0.5))
            .unwrap()
            .with_max_evaluations(40)
            .unwrap()
            .into(),
        CmaEs::default().into(),
        CmaEs::default().with_active(false).into(),
        Jde::default().into(),
        Jde::default()
            .with_boundary(BoundaryHandling::Reflect)
            .with_constraint_handling(resample)
            .into(),
        Lshade::default().into(),
        // A budget spent within the 30 steps: the population shrinks every step, to 4.
        Lshade::default().with_max_evaluations(300).unwrap().into(),
        Lshade::default()
            .with_max_evaluations(3000)
            .unwrap()
            .with_constraint_handling(resample)
            .into(),
        // jSO: its phases change within the 30 steps at this budget.
        Lshade::JSO.with_max_evaluations(1500).unwrap().into(),
        De::default().with_constraint_handling(epsilon).into(),
        Lshade::default()
            .with_max_evaluations(3000)
            .unwrap()
            .with_constraint_handling(epsilon)
            .into(),
    ];
    for a in algorithms {
        steps_allocate_nothing(&Rastrigin::new(5), a);
        steps_allocate_nothing(&G06, a);
    }
}
