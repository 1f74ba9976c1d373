//! The ε-constrained method (`ConstraintHandling::Epsilon`, Takahama & Sakai): the level
//! follows its schedule and reaches Deb's rules, bad parameters are structured errors, and on
//! the CEC 2006 problems whose optima sit on active constraints (g06: two active, a crescent of
//! 0.0066 % of the box; g04: two active) DE and L-SHADE under it reach the optimum.
//! (`PROPTEST_RNG_SEED` does not matter here: no proptests.)

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use swarm_opt::benchmarks::{G04, G06};
use swarm_opt::handling::{deb_better, epsilon_better};
use swarm_opt::{
    Algorithm, AnyAlgorithm, ConstraintHandling, De, EpsilonLevel, Error, Lshade, Problem, Pso,
    PsoDe, Runner,
};

fn epsilon(tc: usize) -> ConstraintHandling {
    ConstraintHandling::Epsilon(
        EpsilonLevel::default()
            .with_control_evaluations(tc)
            .unwrap(),
    )
}

#[test]
fn the_level_follows_the_schedule_and_ends_at_zero() {
    let level = EpsilonLevel::default()
        .with_control_evaluations(1500)
        .unwrap();
    let de = De::default().with_constraint_handling(ConstraintHandling::Epsilon(level));
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut pop = de.init(&G06, &mut rng).unwrap();
    // ε(0): the ⌈0.2 · 50⌉ = 10th smallest initial violation.
    let mut v = pop.violations().to_vec();
    v.sort_by(f64::total_cmp);
    let eps0 = v[9];
    assert!(eps0 > 0.0, "g06's initial population is infeasible");
    assert_eq!(pop.epsilon().to_bits(), eps0.to_bits());
    let mut last = eps0;
    for _ in 0..40 {
        let before = pop.evaluations();
        de.step(&G06, &mut pop, &mut rng).unwrap();
        let expected = level.level(eps0, before);
        assert_eq!(pop.epsilon().to_bits(), expected.to_bits());
        assert!(pop.epsilon() <= last);
        last = pop.epsilon();
    }
    assert!(pop.evaluations() > 1500);
    // From T_c on the level is 0: the comparisons are Deb's rules again.
    assert_eq!(pop.epsilon().to_bits(), 0.0f64.to_bits());
}

#[test]
fn deb_handling_keeps_the_level_at_zero() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let de = De::default();
    let mut pop = de.init(&G06, &mut rng).unwrap();
    for _ in 0..5 {
        de.step(&G06, &mut pop, &mut rng).unwrap();
        assert_eq!(pop.epsilon().to_bits(), 0.0f64.to_bits());
    }
}

#[test]
fn the_comparison_is_debs_at_level_zero_and_relaxes_above() {
    let cases = [
        (1.0, 0.0, 2.0, 0.0),
        (2.0, 0.0, 1.0, 0.0),
        (5.0, 0.0, -5.0, 1e-9),
        (-5.0, 1e-9, 5.0, 0.0),
        (1.0, 0.5, 0.0, 0.7),
        (1.0, 0.5, 0.0, 0.5),
    ];
    for (fa, va, fb, vb) in cases {
        assert_eq!(
            epsilon_better(fa, va, fb, vb, 0.0),
            deb_better(fa, va, fb, vb)
        );
    }
    // Within ε the objective decides, even against a feasible point.
    assert!(epsilon_better(-5.0, 1e-9, 5.0, 0.0, 1e-6));
    assert!(!epsilon_better(5.0, 0.0, -5.0, 1e-9, 1e-6));
    // Equal violations: the objective (Takahama & Sakai's second case).
    assert!(epsilon_better(0.0, 0.5, 1.0, 0.5, 1e-6));
    // Beyond ε: the violation.
    assert!(epsilon_better(1.0, 0.5, 0.0, 0.7, 0.1));
}

#[test]
fn bad_parameters_are_structured_errors() {
    let named = |r: Result<EpsilonLevel, Error>| match r {
        Err(Error::ParameterOutOfRange { name, .. }) => name,
        other => panic!("expected ParameterOutOfRange, got {other:?}"),
    };
    let e = EpsilonLevel::default();
    assert_eq!(named(e.with_theta(0.0)), "epsilon theta");
    assert_eq!(named(e.with_theta(1.5)), "epsilon theta");
    assert_eq!(named(e.with_theta(f64::NAN)), "epsilon theta");
    assert_eq!(named(e.with_cp(0.0)), "epsilon cp");
    assert_eq!(named(e.with_cp(f64::INFINITY)), "epsilon cp");
    assert_eq!(named(e.with_cp(f64::NAN)), "epsilon cp");
    assert_eq!(
        named(e.with_control_evaluations(0)),
        "epsilon control evaluations"
    );
    assert_eq!(named(EpsilonLevel::new(0.2, -1.0, 10)), "epsilon cp");
    let ok = EpsilonLevel::new(1.0, 2.0, 7).unwrap();
    assert_eq!(
        (ok.theta(), ok.cp(), ok.control_evaluations()),
        (1.0, 2.0, 7)
    );
    assert_eq!(ConstraintHandling::Epsilon(ok).max_retries(), 0);
}

/// Runs of `a` on `problem` from seeds `0..seeds` with `budget` evaluations; how many end
/// feasible within `rel` (relative) of `optimum`.
fn successes<P: Problem>(
    problem: &P,
    a: AnyAlgorithm,
    budget: usize,
    seeds: u64,
    optimum: f64,
    rel: f64,
) -> usize {
    (0..seeds)
        .filter(|&seed| {
            let r = Runner::new(problem, a)
                .seed(seed)
                .unlimited_generations()
                .max_evaluations(budget)
                .run()
                .unwrap();
            r.feasible && r.objective <= optimum + rel * optimum.abs()
        })
        .count()
}

/// Measured (seeds 0–9, 20 000 evaluations, within 1e-6): L-SHADE 10/10 on both for every
/// T_c of 500–4000 and θ of 0.05 or 0.2; DE 9/10 on g06 and 10/10 on g04 with T_c = 500 (with
/// T_c ≥ 2000 DE collapses onto g06's infeasible corner minimum: 0/10, see the module docs).
#[test]
fn de_and_lshade_under_epsilon_solve_g06_and_g04() {
    for (a, name) in [
        (
            AnyAlgorithm::from(De::default().with_constraint_handling(epsilon(500))),
            "DE",
        ),
        (
            Lshade::default()
                .with_max_evaluations(20_000)
                .unwrap()
                .with_constraint_handling(epsilon(4_000))
                .into(),
            "L-SHADE",
        ),
    ] {
        let g06 = successes(&G06, a, 20_000, 10, G06::OPTIMUM, 1e-6);
        let g04 = successes(&G04, a, 20_000, 10, G04::OPTIMUM, 1e-6);
        assert!(g06 >= 9 && g04 >= 9, "{name}: g06 {g06}/10, g04 {g04}/10");
    }
}

/// PSO, PSO-DE and jDE take the handling too (every comparison is the population's); their level
/// reaches 0 at T_c. (No success claim: on g06 PSO gathers at the infeasible corner minimum
/// while ε is large, like DE with a long ε phase.)
#[test]
fn every_population_algorithm_accepts_it() {
    let h = epsilon(500);
    for a in [
        AnyAlgorithm::from(Pso::default().with_constraint_handling(h)),
        PsoDe::default().with_constraint_handling(h).into(),
        swarm_opt::Jde::default().with_constraint_handling(h).into(),
    ] {
        assert_eq!(a.constraint_handling(), Some(h));
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut state = a.init(&G06, &mut rng).unwrap();
        let eps0 = state.as_population().unwrap().epsilon();
        assert!(eps0 > 0.0, "{}", a.key());
        for _ in 0..15 {
            a.step(&G06, &mut state, &mut rng).unwrap();
        }
        let pop = state.as_population().unwrap();
        assert!(pop.evaluations() > 500);
        assert_eq!(pop.epsilon().to_bits(), 0.0f64.to_bits(), "{}", a.key());
    }
}

/// The handling deserialises through the same checks (feature `serde`), the other fields
/// defaulted.
#[cfg(feature = "serde")]
#[test]
fn serde_reads_the_schedule_and_refuses_bad_values() {
    let h: ConstraintHandling =
        serde_json::from_str(r#"{"epsilon": {"control_evaluations": 510}}"#).unwrap();
    assert_eq!(h, epsilon(510));
    let back: ConstraintHandling =
        serde_json::from_str(&serde_json::to_string(&h).unwrap()).unwrap();
    assert_eq!(back, h);
    for bad in [
        r#"{"epsilon": {"cp": -1.0}}"#,
        r#"{"epsilon": {"theta": 0.0}}"#,
        r#"{"epsilon": {"control_evaluations": 0}}"#,
        r#"{"epsilon": {"tc": 5}}"#,
    ] {
        assert!(
            serde_json::from_str::<ConstraintHandling>(bad).is_err(),
            "{bad}"
        );
    }
}
