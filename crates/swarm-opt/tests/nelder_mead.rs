//! Nelder–Mead: converges from a chosen start, stays feasible under its barrier, respects its
//! budget, reports convergence to the runner, polishes another algorithm's result, and refuses
//! bad input with structured errors.

use rand::SeedableRng;
use swarm_opt::benchmarks::{G06, Rosenbrock, Sphere};
use swarm_opt::{
    Algorithm, AnyAlgorithm, De, Error, InitialStep, NelderMead, Problem, Pso, Runner, State,
    Termination,
};

fn run_to_convergence<P: Problem>(nm: &NelderMead, p: &P, start: &[f64]) -> swarm_opt::Simplex {
    let mut s = nm.init_at(p, start).unwrap();
    while !s.is_converged() {
        nm.step_simplex(p, &mut s).unwrap();
    }
    s
}

#[test]
fn converges_on_rosenbrock_from_the_classic_start() {
    let nm = NelderMead::default().with_max_evaluations(5000).unwrap();
    let s = run_to_convergence(&nm, &Rosenbrock::new(2), &[-1.2, 1.0]);
    let x = s.best_position();
    assert!(
        (x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6,
        "{x:?}"
    );
    assert!(s.best_objective() < 1e-12);
    // The budget is checked between iterations: at most one iteration (d + 1) over it.
    assert!(s.evaluations() <= 5000 + 3);
}

#[test]
fn the_barrier_keeps_every_best_feasible() {
    // g06 from a feasible point of its thin crescent (f = -3250; the optimum is -6961.81388).
    let start = [15.0, 5.0];
    let mut g = [0.0; 2];
    assert!(G06.evaluate(&start, &mut g).is_finite() && g.iter().all(|&v| v <= 0.0));
    let nm = NelderMead::default()
        .with_initial_step(InitialStep::Relative(0.01))
        .unwrap();
    let mut s = nm.init_at(&G06, &start).unwrap();
    let mut last = s.best_objective();
    while !s.is_converged() {
        nm.step_simplex(&G06, &mut s).unwrap();
        assert!(s.best_is_feasible());
        assert!(s.best_objective() <= last);
        last = s.best_objective();
    }
    let mut g = [0.0; 2];
    let f = G06.evaluate(s.best_position(), &mut g);
    assert_eq!(f.to_bits(), s.best_objective().to_bits());
    assert!(g.iter().all(|&v| v <= 0.0));
    // It walks the crescent to the optimum.
    assert!((f + 6961.81388).abs() < 1e-3, "{f}");
}

#[test]
fn the_runner_stops_on_convergence_and_polishes_other_runs() {
    let nm = NelderMead::default().with_max_evaluations(300).unwrap();
    let r = Runner::new(Sphere::new(3), nm)
        .max_generations(10_000)
        .run()
        .unwrap();
    assert_eq!(r.termination, Termination::Converged);
    assert!(r.evaluations <= 300 + 4);
    // Through AnyAlgorithm, parsed by name, same bits.
    let any: AnyAlgorithm = "nelder-mead".parse().unwrap();
    let a = Runner::new(Sphere::new(3), any)
        .max_generations(50)
        .run()
        .unwrap();
    let b = Runner::new(Sphere::new(3), NelderMead::default())
        .max_generations(50)
        .run()
        .unwrap();
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    assert_eq!(a.evaluations, b.evaluations);

    // Polish: never worse than the run, evaluations added, history unchanged.
    let plain = Runner::new(Rosenbrock::new(3), De::default())
        .seed(4)
        .max_generations(30)
        .run()
        .unwrap();
    let polished = Runner::new(Rosenbrock::new(3), De::default())
        .seed(4)
        .max_generations(30)
        .polish(NelderMead::default().with_max_evaluations(3000).unwrap())
        .run()
        .unwrap();
    let p = polished.polish.unwrap();
    assert!(p.improved && polished.objective < plain.objective);
    assert_eq!(polished.evaluations, plain.evaluations + p.evaluations);
    assert_eq!(polished.history, plain.history);
    assert!(plain.polish.is_none());
}

#[test]
fn a_run_stopped_mid_run_reports_its_best_vertex_not_the_start() {
    // Rosenbrock-10 with the method's own budget at 5 000: the first run has not ended after
    // 500–2 000 evaluations, so the anchor is still the start. The report must be the best point
    // evaluated so far: better than the start, consistent with its objective, and never worse
    // with a larger runner budget (the same trajectory, stopped later).
    let p = Rosenbrock::new(10);
    let nm = NelderMead::default().with_max_evaluations(5000).unwrap();
    let start_cost = p.objective(&[0.0; 10]);
    let mut last = f64::INFINITY;
    for budget in [500, 1000, 2000] {
        let mut s = nm.init_at(&p, &[0.0; 10]).unwrap();
        while s.evaluations() < budget && !s.is_converged() {
            nm.step_simplex(&p, &mut s).unwrap();
            assert!(
                s.best_objective()
                    <= s.vertex_values()
                        .iter()
                        .copied()
                        .fold(f64::INFINITY, f64::min)
            );
        }
        let f = s.best_objective();
        assert_eq!(p.objective(s.best_position()).to_bits(), f.to_bits());
        assert!(
            f < start_cost,
            "budget {budget}: {f} against the start's {start_cost}"
        );
        assert!(f <= last, "budget {budget}: {f} after {last}");
        last = f;
    }
    // Through the runner (a seeded start drawn in the box), stopped by its evaluation budget:
    // the reports improve with the budget (all three were the start's cost while the anchor
    // was reported).
    let reports = [500, 1000, 2000].map(|budget| {
        Runner::new(Rosenbrock::new(10), nm)
            .seed(3)
            .unlimited_generations()
            .max_evaluations(budget)
            .run()
            .unwrap()
            .objective
    });
    assert!(reports.windows(2).all(|w| w[1] < w[0]), "{reports:?}");
}

#[test]
fn bad_input_is_a_structured_error() {
    let nm = NelderMead::default();
    assert!(matches!(
        nm.init_at(&Sphere::new(3), &[0.0, 1.0]),
        Err(Error::StartMismatch { dimension: 3, .. })
    ));
    assert!(matches!(
        nm.init_at(&Sphere::new(2), &[0.0, f64::NAN]),
        Err(Error::StartMismatch { .. })
    ));
    for step in [
        InitialStep::Absolute(0.0),
        InitialStep::Relative(f64::INFINITY),
    ] {
        assert!(matches!(
            nm.with_initial_step(step),
            Err(Error::ParameterOutOfRange {
                name: "initial_step",
                ..
            })
        ));
    }
    assert!(nm.with_max_evaluations(0).is_err());
    assert!(nm.with_min_step(-1.0).is_err());
    let mut s = nm.init_at(&Sphere::new(2), &[1.0, 1.0]).unwrap();
    assert!(matches!(
        nm.step_simplex(&Sphere::new(3), &mut s),
        Err(Error::StateMismatch { .. })
    ));
    // An AnyAlgorithm refuses another kind's state.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let pso: AnyAlgorithm = Pso::default().into();
    let mut state = AnyAlgorithm::from(nm)
        .init(&Sphere::new(2), &mut rng)
        .unwrap();
    assert!(matches!(
        pso.step(&Sphere::new(2), &mut state, &mut rng),
        Err(Error::WrongState { algorithm: "PSO" })
    ));
}
