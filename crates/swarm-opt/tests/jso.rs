//! jSO, the [`LshadeVariant::Jso`] variant of L-SHADE (Brest, Maučec & Bošković, CEC 2017): its
//! settings, its memories (the fixed slot, the averaged update), convergence on benchmark
//! functions, and that the default stays L-SHADE.

use rand::SeedableRng;
use swarm_opt::benchmarks::{G06, Rastrigin, Rosenbrock, Sphere};
use swarm_opt::{Algorithm, Lshade, LshadeVariant, Runner, State, Termination};

/// jSO's settings: N_init = round(25 · √D · ln D) (at least 4), H = 5, p_max = 0.25,
/// archive rate 1; a population setting still wins; the default is L-SHADE.
#[test]
fn jso_settings_are_the_papers() {
    let j = Lshade::JSO;
    assert_eq!(j.variant(), LshadeVariant::Jso);
    assert_eq!((j.name(), Lshade::default().name()), ("jSO", "L-SHADE"));
    assert_eq!((j.memory_size(), j.p(), j.archive_rate()), (5, 0.25, 1.0));
    assert_eq!(j.initial_population(3), 48);
    assert_eq!(j.initial_population(10), 182);
    assert_eq!(j.initial_population(30), 466);
    assert_eq!(j.initial_population(1), Lshade::MIN_POPULATION);
    assert_eq!(j.with_population(20).unwrap().initial_population(3), 20);
    assert_eq!(Lshade::default().variant(), LshadeVariant::Lshade);
    assert_eq!(Lshade::default().initial_population(3), 54);
    assert_eq!(
        Lshade::default().with_variant(LshadeVariant::Lshade),
        Lshade::default()
    );
    // The variant keeps the other settings.
    let mixed = Lshade::default().with_variant(LshadeVariant::Jso);
    assert_eq!((mixed.memory_size(), mixed.p()), (6, 0.11));
    assert!(Lshade::JSO.with_p(1.5).is_err());
}

/// The memories start at M_F = 0.3, M_CR = 0.8 with the last slot at 0.9, which no update
/// changes; the other slots adapt and stay in range; the population shrinks to 4 over the
/// budget as in L-SHADE.
#[test]
fn jso_memories_start_at_the_papers_values_and_keep_the_fixed_slot() {
    let problem = Sphere::new(5);
    let j = Lshade::JSO.with_max_evaluations(6000).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let mut s = j.init(&problem, &mut rng).unwrap();
    assert_eq!(s.population().population(), 90); // round(25 · √5 · ln 5) = round(89.97)
    assert_eq!(s.memory_f(), &[0.3, 0.3, 0.3, 0.3, 0.9]);
    let cr: Vec<_> = s.memory_cr().collect();
    assert_eq!(cr, [Some(0.8), Some(0.8), Some(0.8), Some(0.8), Some(0.9)]);
    while !s.is_converged() {
        j.step(&problem, &mut s, &mut rng).unwrap();
        assert_eq!(s.memory_f()[4].to_bits(), 0.9f64.to_bits());
        assert_eq!(s.memory_cr().nth(4), Some(Some(0.9)));
        assert!(s.archive_len() <= s.population().population());
    }
    assert_eq!(s.population().population(), 4);
    assert!(s.memory_f()[..4].iter().all(|&f| f > 0.0 && f <= 1.0));
    assert!(
        s.memory_f()[..4].iter().any(|&f| (f - 0.3).abs() > 1e-3),
        "M_F adapted"
    );
    assert!(s.best_objective() < 1e-8, "{}", s.best_objective());
}

fn jso_error<P: swarm_opt::Problem>(p: P, budget: usize, seed: u64) -> (f64, bool) {
    let r = Runner::new(p, Lshade::JSO.with_max_evaluations(budget).unwrap())
        .seed(seed)
        .unlimited_generations()
        .max_evaluations(2 * budget)
        .run()
        .unwrap();
    assert_eq!(r.termination, Termination::Converged);
    (r.objective, r.feasible)
}

/// jSO solves Rosenbrock-10 and Rastrigin-10 at the CEC budget, and g06 under Deb's rules.
#[test]
fn jso_solves_rosenbrock_rastrigin_and_g06() {
    for seed in 0..2 {
        let (e, _) = jso_error(Rosenbrock::new(10), 100_000, seed);
        assert!(e <= 1e-8, "rosenbrock, seed {seed}: {e}");
        let (e, _) = jso_error(Rastrigin::new(10), 100_000, seed);
        assert!(e.abs() <= 1e-8, "rastrigin, seed {seed}: {e}");
    }
    let (f, feasible) = jso_error(G06, 20_000, 3);
    let rel = (f - G06::OPTIMUM) / G06::OPTIMUM.abs();
    assert!(feasible && rel.abs() < 1e-6, "g06: {f}");
}

/// jSO's variant field reaches serde: `"variant": "jso"` with jSO's settings is
/// [`Lshade::JSO`]; it round-trips; an unknown variant is an error.
#[cfg(feature = "serde")]
#[test]
fn jso_deserialises() {
    use swarm_opt::AnyAlgorithm;
    let a: AnyAlgorithm = serde_json::from_str(
        r#"{"kind": "lshade", "variant": "jso", "memory_size": 5, "p": 0.25, "archive_rate": 1.0}"#,
    )
    .unwrap();
    assert_eq!(a, Lshade::JSO.into());
    let back: AnyAlgorithm = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
    assert_eq!(a, back);
    let l: AnyAlgorithm = serde_json::from_str(r#"{"kind": "lshade"}"#).unwrap();
    assert_eq!(l, Lshade::default().into());
    assert!(
        serde_json::from_str::<AnyAlgorithm>(r#"{"kind": "lshade", "variant": "shade"}"#).is_err()
    );
}
