//! Closures as problems, integer variables, the stopping rules beyond the budgets (monitor,
//! tolerances on f and on the spread, wall clock) and the re-exported RNG types.

use core::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;
use swarm_opt::rand::SeedableRng;
use swarm_opt::{
    AnyAlgorithm, ChaCha8Rng, De, Error, Integral, Jde, Lshade, Problem, Pso, Runner, State,
    Termination, benchmarks::Sphere, problem_fn,
};

#[test]
fn a_closure_runs_like_the_same_problem_as_a_type() {
    let closure = problem_fn(vec![(-100.0, 100.0); 4], |x| x.iter().map(|v| v * v).sum()).unwrap();
    for a in ["pso", "de", "jde", "lshade", "cmaes"] {
        let a: AnyAlgorithm = a.parse().unwrap();
        let r1 = Runner::new(&closure, a)
            .seed(9)
            .max_generations(30)
            .run()
            .unwrap();
        let r2 = Runner::new(Sphere::new(4), a)
            .seed(9)
            .max_generations(30)
            .run()
            .unwrap();
        assert_eq!(r1, r2, "{}", a.key());
    }
}

#[test]
fn a_closure_with_constraints_is_constrained() {
    // min x² + y² with x + y ≥ 1: (0.5, 0.5), f = 0.5.
    let p = problem_fn(vec![(-2.0, 2.0); 2], |x| x[0] * x[0] + x[1] * x[1])
        .unwrap()
        .with_constraints(1, |x, g| g[0] = 1.0 - x[0] - x[1]);
    assert_eq!(p.num_constraints(), 1);
    let r = Runner::new(&p, De::default())
        .seed(3)
        .max_generations(300)
        .run()
        .unwrap();
    assert!(r.feasible);
    assert!((r.objective - 0.5).abs() < 1e-6, "{}", r.objective);
    assert!(matches!(
        problem_fn(vec![(0.0, f64::NAN)], |x| x[0]),
        Err(Error::NonFiniteBounds { .. })
    ));
    assert!(matches!(
        problem_fn(vec![], |_| 0.0),
        Err(Error::EmptyBounds)
    ));
}

#[test]
fn integer_variables_are_only_seen_as_integers() {
    static NON_INTEGER: AtomicUsize = AtomicUsize::new(0);
    // min Σ (x_i − 0.3 − i)² over integers for i = 0, 2 and reals for i = 1: (0, 1.3, 2).
    let p = problem_fn(vec![(-10.0, 10.0); 3], |x| {
        if x[0].fract() != 0.0 || x[2].fract() != 0.0 {
            NON_INTEGER.fetch_add(1, Ordering::Relaxed);
        }
        (0..3).map(|i| (x[i] - 0.3 - i as f64).powi(2)).sum()
    })
    .unwrap();
    let p = Integral::new(p, &[0, 2]).unwrap();
    assert_eq!(p.bounds()[0], (-10.5, 10.5));
    assert_eq!(p.bounds()[1], (-10.0, 10.0));
    for a in ["de", "jde", "lshade", "cmaes", "pso"] {
        let a: AnyAlgorithm = a.parse().unwrap();
        let r = Runner::new(&p, a)
            .seed(1)
            .max_generations(200)
            .run()
            .unwrap();
        let x = p.round(&r.x);
        assert_eq!((x[0], x[2]), (0.0, 2.0), "{}: {x:?}", a.key());
        assert!((x[1] - 1.3).abs() < 1e-3, "{}: {x:?}", a.key());
    }
    assert_eq!(NON_INTEGER.load(Ordering::Relaxed), 0);
}

#[test]
fn integer_bounds_round_inwards_and_errors_are_structured() {
    let p = problem_fn(vec![(0.2, 3.7), (1.5, 1.9), (2.0, 2.4)], |x| x[0]).unwrap();
    assert!(matches!(
        Integral::new(p.clone(), &[1]),
        Err(Error::ParameterOutOfRange {
            name: "integer variable bounds",
            ..
        })
    ));
    let q = Integral::new(p.clone(), &[0, 2]).unwrap();
    assert_eq!(q.bounds()[0], (0.5, 3.5));
    assert_eq!(q.bounds()[2], (2.0, 2.0)); // one integer: frozen
    assert_eq!(q.round(&[3.5, 1.6, 2.0]), vec![3.0, 1.6, 2.0]); // 3.5 would round to 4: clamped
    assert_eq!(q.round(&[0.5, 1.6, 2.0])[0].to_bits(), 1f64.to_bits());
    assert!(matches!(
        Integral::new(p, &[3]),
        Err(Error::ParameterOutOfRange {
            name: "integer variable index",
            ..
        })
    ));
}

#[test]
fn a_monitor_stops_the_run_where_it_says() {
    let mut seen = 0;
    let r = Runner::new(Sphere::new(3), Jde::default())
        .seed(4)
        .max_generations(100)
        .observer(|_, _| seen += 1)
        .monitor(|rec, s: &swarm_opt::JdeState| {
            if rec.generation == 12 {
                assert_eq!(s.generation(), 12);
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .run()
        .unwrap();
    assert_eq!(r.termination, Termination::Stopped);
    assert_eq!(r.generations, 12);
    assert_eq!(r.history.len(), 13);
    assert_eq!(seen, 13);
    // The report is the state at the stop: the same as a 12-generation run.
    let r12 = Runner::new(Sphere::new(3), Jde::default())
        .seed(4)
        .max_generations(12)
        .run()
        .unwrap();
    assert_eq!(r.x, r12.x);
}

#[test]
fn tolerance_on_f_stops_when_the_objectives_collapse() {
    let run = |tol: Option<f64>| {
        let r = Runner::new(Sphere::new(3), De::default())
            .seed(2)
            .max_generations(2_000);
        let r = match tol {
            Some(t) => r.tolerance_f(t, 0.0).unwrap(),
            None => r,
        };
        r.run_with_state().unwrap()
    };
    let (free, _) = run(None);
    assert_eq!(free.termination, Termination::MaxGenerations);
    let (r, state) = run(Some(1e-6));
    assert_eq!(r.termination, Termination::FunctionTolerance);
    assert!(r.generations < 2_000);
    assert!(state.mean_objective() - state.best_objective() <= 1e-6);
    // One generation earlier the spread was still above the tolerance.
    let (_, before) = Runner::new(Sphere::new(3), De::default())
        .seed(2)
        .max_generations(r.generations - 1)
        .run_with_state()
        .unwrap();
    assert!(before.mean_objective() - before.best_objective() > 1e-6);
    assert!(matches!(
        Runner::new(Sphere::new(3), De::default()).tolerance_f(-1.0, 0.0),
        Err(Error::ParameterOutOfRange { name: "atol", .. })
    ));
    assert!(
        Runner::new(Sphere::new(3), De::default())
            .tolerance_f(0.0, f64::NAN)
            .is_err()
    );
}

#[test]
fn tolerance_on_the_spread_stops_when_the_members_gather() {
    for a in [
        AnyAlgorithm::from(De::default()),
        Pso::default().into(),
        Lshade::default().into(),
    ] {
        let (r, state) = Runner::new(Sphere::new(3), a)
            .seed(5)
            .unlimited_generations()
            .max_evaluations(200_000)
            .tolerance_x(1e-3)
            .unwrap()
            .run_with_state()
            .unwrap();
        assert_eq!(r.termination, Termination::SpreadTolerance, "{}", a.key());
        let spread = state.spread().unwrap();
        assert!(spread <= 1e-3, "{spread}");
        // Against the positions: the widest max − min over the variables.
        assert!(spread > 0.0);
    }
    // Nelder–Mead has no population: the rule never fires.
    let r = Runner::new(
        Sphere::new(3),
        "nelder-mead".parse::<AnyAlgorithm>().unwrap(),
    )
    .max_generations(50)
    .tolerance_x(1e9)
    .unwrap()
    .run()
    .unwrap();
    assert_ne!(r.termination, Termination::SpreadTolerance);
    assert!(
        Runner::new(Sphere::new(3), De::default())
            .tolerance_x(-1e-3)
            .is_err()
    );
}

#[test]
fn the_wall_clock_limit_stops_the_run() {
    let r = Runner::new(Sphere::new(3), De::default())
        .max_generations(1_000_000)
        .time_limit(Duration::ZERO)
        .run()
        .unwrap();
    assert_eq!(r.termination, Termination::TimeLimit);
    assert_eq!(r.generations, 0);
    let r = Runner::new(Sphere::new(3), De::default())
        .max_generations(10)
        .time_limit(Duration::from_secs(3600))
        .run()
        .unwrap();
    assert_eq!(r.termination, Termination::MaxGenerations);
}

#[test]
fn the_re_exported_rng_is_the_runners() {
    let a = Runner::new(Sphere::new(2), De::default())
        .seed(77)
        .run()
        .unwrap();
    let b = Runner::new(Sphere::new(2), De::default())
        .with_rng(ChaCha8Rng::seed_from_u64(77))
        .run()
        .unwrap();
    let c = Runner::new(Sphere::new(2), De::default())
        .with_rng(swarm_opt::rand_chacha::ChaCha8Rng::seed_from_u64(78))
        .run()
        .unwrap();
    assert_eq!(a, b);
    assert_ne!(a.x, c.x);
}
