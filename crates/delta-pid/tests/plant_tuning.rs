//! Tuning any plant (issue 11, "Tuning any plant"): the spec menu against published and
//! closed-form values, closed-loop stability (Routh, Nyquist, `Unknown` infeasible), validation
//! with structured errors, the SIMC tuning inside the search set (so the optimum is no worse),
//! and same seed → same bits through `swarm_opt::Parallel` (run with `--features rayon` for the
//! real pool).

mod plant_fixtures;

use delta_pid::Error;
use delta_pid::freqspec::{FrequencyGrid, TransferFunction};
use delta_pid::swarm_opt::{AnyAlgorithm, Parallel, Problem, PsoDe, Runner};
use delta_pid::tuning::{
    FilterRule, PidBox, PidForm, PlantObjective, PlantSpec, TuningPlant, plant_problem,
};

fn tf(n: &[f64], d: &[f64]) -> TransferFunction {
    TransferFunction::new(n, d).unwrap()
}

fn grid() -> FrequencyGrid {
    FrequencyGrid::new(1e-3, 1e3, 40).unwrap()
}

/// 1/(s + 1) e^{−0.5 s}, the FOPDT plant of the example.
fn fopdt() -> TuningPlant {
    TuningPlant::new(tf(&[1.0], &[1.0, 1.0]), 0.5).unwrap()
}

const WIDE: PidBox = PidBox {
    kp: (0.01, 100.0),
    ti: (0.01, 100.0),
    td: (0.001, 10.0),
};

#[test]
fn a_pi_that_cancels_the_lag_gives_the_integrator_with_delay_margins() {
    // SIMC's PI for the FOPDT (Kc = 1, τI = 1) cancels the pole: L = e^{−0.5 s}/s, so ωc = 1,
    // PM = 90° − 0.5 rad, GM = π at ω = π (20 log10 π dB), the load IAE ∫|y| ≥ ∫y = Ti/Kp = 1.
    let p = plant_problem(
        fopdt(),
        PidForm::Pi,
        WIDE,
        FilterRule::Eq23,
        &plant_fixtures::ALL_SPECS,
        PlantObjective::LoadIae,
        grid(),
    )
    .unwrap();
    let r = p.report(&[0.0, 0.0]).unwrap();
    let value = |n: &str| r.spec(n).unwrap().value.unwrap();
    assert!((value("pm") - (90.0 - 0.5f64.to_degrees())).abs() < 1e-9);
    assert!((value("gm") - 20.0 * std::f64::consts::PI.log10()).abs() < 1e-9);
    assert!((value("wc") - 1.0).abs() < 1e-9);
    assert!(r.stability.is_stable());
    let iae = r.load_iae.unwrap();
    assert!((1.0..1.01).contains(&iae), "{iae}");
    assert_eq!(r.cost.to_bits(), iae.to_bits());
    // The report's margins agree with the constraint values.
    assert!((r.margins.ms.magnitude - value("ms")).abs() < 1e-9);
    let gm_db = r
        .margins
        .gain_margins_db()
        .map(|(db, _)| db)
        .fold(f64::INFINITY, f64::min);
    assert!((gm_db - value("gm")).abs() < 1e-6, "{gm_db}");
    // Every g_k is the normalised margin, stability last.
    let mut g = vec![0.0; p.num_constraints()];
    let f = p.evaluate(&[0.0, 0.0], &mut g);
    assert_eq!(f.to_bits(), r.cost.to_bits());
    for (gk, s) in g.iter().zip(&r.specs) {
        assert_eq!(*gk <= 0.0, s.satisfied, "{s:?}");
    }
    assert!(g[plant_fixtures::ALL_SPECS.len()] < 0.0);
}

#[test]
fn published_margins_of_two_rational_loops() {
    // 1/(s³ + 2s² + s) with P = 1: GM 2 (6.0206 dB) at 1 rad/s, PM 21.386° at 0.68233 rad/s.
    let plant = TuningPlant::new(tf(&[1.0], &[1.0, 2.0, 1.0, 0.0]), 0.0).unwrap();
    let p = plant_problem(
        plant,
        PidForm::P,
        WIDE,
        FilterRule::Eq23,
        &[
            PlantSpec::PhaseMargin { min_deg: 30.0 },
            PlantSpec::GainMargin { min_db: 6.0 },
        ],
        PlantObjective::FlatPhase,
        grid(),
    )
    .unwrap();
    let r = p.report(&[0.0]).unwrap();
    let pm = r.spec("pm").unwrap();
    assert!((pm.value.unwrap() - 21.386).abs() < 1e-3 && !pm.satisfied);
    let gm = r.spec("gm").unwrap();
    assert!(
        (gm.value.unwrap() - 20.0 * 2f64.log10()).abs() < 1e-9 && gm.satisfied,
        "{gm:?}"
    );
    assert!(r.stability.is_stable()); // Routh
    // MATLAB's pidtune example: PI Kp = 1.14, Ki = 0.454 on 1/(s + 1)³, PM ≈ 60° at 0.52 rad/s.
    let plant = TuningPlant::new(tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]), 0.0).unwrap();
    let p = plant_problem(
        plant,
        PidForm::Pi,
        WIDE,
        FilterRule::Eq23,
        &[
            PlantSpec::PhaseMargin { min_deg: 60.0 },
            PlantSpec::Crossover {
                low: 0.5,
                high: 0.55,
            },
        ],
        PlantObjective::StepIae,
        grid(),
    )
    .unwrap();
    let r = p.report(&[1.14f64.ln(), (1.14f64 / 0.454).ln()]).unwrap();
    assert!((r.spec("pm").unwrap().value.unwrap() - 60.0).abs() < 0.5);
    assert!((r.spec("wc").unwrap().value.unwrap() - 0.52).abs() < 0.01);
}

#[test]
fn delayed_loop_stability_is_nyquist_and_unknown_is_infeasible() {
    // L = K e^{−0.5 s}/s (Ti = 1 cancels the lag) is stable iff 0.5 K < π/2, K < π.
    let p = plant_problem(
        fopdt(),
        PidForm::Pi,
        WIDE,
        FilterRule::Eq23,
        &[PlantSpec::PeakSensitivity { max: 2.0 }],
        PlantObjective::LoadIae,
        grid(),
    )
    .unwrap();
    let mut g = [0.0; 2];
    for (k, stable) in [(3.0, true), (3.3, false), (6.0, false)] {
        let c = p.decode(&[f64::ln(k), 0.0]).unwrap();
        let s = p.objective().stability(&c);
        assert_eq!(s.is_stable(), stable, "K = {k}: {s:?}");
        let f = p.evaluate(&[f64::ln(k), 0.0], &mut g);
        assert_eq!(g[1] <= 0.0, stable);
        if !stable {
            assert!(f.is_infinite(), "{f} {g:?}");
        }
    }
    // A grid that ends below the crossover cannot decide: Unknown, infeasible.
    let narrow = FrequencyGrid::new(1e-3, 0.5, 40).unwrap();
    let p = plant_problem(
        fopdt(),
        PidForm::Pi,
        WIDE,
        FilterRule::Eq23,
        &[PlantSpec::PeakSensitivity { max: 2.0 }],
        PlantObjective::LoadIae,
        narrow,
    )
    .unwrap();
    let c = p.decode(&[0.0, 0.0]).unwrap();
    assert_eq!(
        p.objective().stability(&c),
        delta_pid::freqspec::Stability::Unknown
    );
    p.evaluate(&[0.0, 0.0], &mut g);
    assert!(g[1] > 0.0, "{g:?}");
}

#[test]
fn bad_plants_specs_and_bounds_are_structured_errors() {
    let problem = |plant: TuningPlant, form, bounds, specs: &[PlantSpec], objective| {
        plant_problem(
            plant,
            form,
            bounds,
            FilterRule::Eq23,
            specs,
            objective,
            grid(),
        )
    };
    let ms = [PlantSpec::PeakSensitivity { max: 1.4 }];
    // Plants.
    // Improper, empty, all-zero or non-finite plants are refused by freqspec already.
    assert!(TransferFunction::new(&[1.0, 0.0, 0.0], &[1.0, 1.0]).is_err());
    assert!(TransferFunction::new(&[1.0], &[]).is_err());
    assert!(TransferFunction::new(&[f64::NAN], &[1.0, 1.0]).is_err());
    assert!(matches!(
        TuningPlant::new(tf(&[1.0], &[1.0, 1.0]), -0.1),
        Err(Error::Spec(_))
    ));
    assert!(TransferFunction::new(&[1.0], &[0.0, 0.0]).is_err());
    // Specs no loop can meet.
    for (spec, name) in [
        (PlantSpec::PeakSensitivity { max: 0.9 }, "ms"),
        (PlantSpec::PhaseMargin { min_deg: 190.0 }, "pm"),
        (PlantSpec::GainMargin { min_db: -3.0 }, "gm"),
        (
            PlantSpec::Crossover {
                low: 2.0,
                high: 1.0,
            },
            "wc",
        ),
        (PlantSpec::PeakComplementary { max: 0.8 }, "mt"),
        (
            PlantSpec::NoiseAttenuation {
                omega_t: -1.0,
                max_db: -10.0,
            },
            "d",
        ),
        (
            PlantSpec::FlatPhase {
                decades: 0.0,
                max_deviation_deg: 5.0,
            },
            "flat",
        ),
    ] {
        let e = problem(fopdt(), PidForm::Pi, WIDE, &[spec], PlantObjective::LoadIae).unwrap_err();
        assert!(
            matches!(e, Error::InvalidSpec { spec, .. } if spec == name),
            "{name}: {e}"
        );
    }
    let twice = [ms[0], PlantSpec::PeakSensitivity { max: 1.6 }];
    assert!(matches!(
        problem(fopdt(), PidForm::Pi, WIDE, &twice, PlantObjective::LoadIae),
        Err(Error::InvalidSpec { spec: "ms", .. })
    ));
    // Unbounded problems.
    assert!(matches!(
        problem(fopdt(), PidForm::Pi, WIDE, &[], PlantObjective::LoadIae),
        Err(Error::UnboundedTuning {
            objective: "load-iae",
            ..
        })
    ));
    assert!(matches!(
        problem(fopdt(), PidForm::Pd, WIDE, &ms, PlantObjective::StepIae),
        Err(Error::UnboundedTuning {
            objective: "step-iae",
            ..
        })
    ));
    assert!(matches!(
        problem(fopdt(), PidForm::Pid, WIDE, &ms, PlantObjective::FlatPhase),
        Err(Error::MissingSpec {
            objective: "flat-phase",
            spec: "pm",
            ..
        })
    ));
    // Bounds.
    let mut bad = WIDE;
    bad.ti = (0.0, 1.0);
    assert!(matches!(
        problem(fopdt(), PidForm::Pi, bad, &ms, PlantObjective::LoadIae),
        Err(Error::InvalidParameter {
            name: "ti bounds",
            ..
        })
    ));
    // ... which a P controller does not use.
    assert!(problem(fopdt(), PidForm::P, bad, &ms, PlantObjective::FlatPhase).is_err());
    assert!(
        problem(
            fopdt(),
            PidForm::P,
            bad,
            &[PlantSpec::PhaseMargin { min_deg: 45.0 }],
            PlantObjective::FlatPhase
        )
        .is_ok()
    );
    bad = WIDE;
    bad.kp = (1.0, 1.0);
    assert!(matches!(
        problem(fopdt(), PidForm::P, bad, &ms, PlantObjective::LoadIae),
        Err(Error::InvalidParameter {
            name: "kp bounds",
            ..
        }) | Err(Error::UnboundedTuning { .. })
    ));
}

#[test]
fn the_load_iae_optimum_is_no_worse_than_simc_at_equal_ms() {
    // SIMC (Skogestad 2003), τc = θ: Kc = T/(K(τc + θ)) = 1, τI = min(T, 4(τc + θ)) = 1.
    let simc = [1.0f64, 1.0];
    let probe = plant_problem(
        fopdt(),
        PidForm::Pi,
        WIDE,
        FilterRule::Eq23,
        &[PlantSpec::PeakSensitivity { max: 10.0 }],
        PlantObjective::LoadIae,
        grid(),
    )
    .unwrap();
    let x0 = simc.map(f64::ln);
    let ms_simc = probe
        .report(&x0)
        .unwrap()
        .spec("ms")
        .unwrap()
        .value
        .unwrap();
    // The bound is SIMC's Ms, 1e-6 relative above it so that SIMC holds with the optimizer's
    // margin δ = 1e-9.
    let bound = ms_simc * (1.0 + 1e-6);
    let p = plant_problem(
        fopdt(),
        PidForm::Pi,
        WIDE,
        FilterRule::Eq23,
        &[PlantSpec::PeakSensitivity { max: bound }],
        PlantObjective::LoadIae,
        grid(),
    )
    .unwrap();
    let simc_report = p.report(&x0).unwrap();
    assert!(simc_report.feasible(), "SIMC is inside the feasible set");
    assert!(
        Problem::bounds(&p)
            .iter()
            .zip(&x0)
            .all(|((lo, hi), x)| lo <= x && x <= hi),
        "SIMC is inside the box"
    );
    let algorithm = AnyAlgorithm::from(PsoDe::TABLE_II)
        .with_population(12)
        .unwrap();
    let run = Runner::new(&p, algorithm)
        .seed(5)
        .max_generations(12)
        .starts(&x0)
        .run()
        .unwrap();
    assert!(run.feasible);
    let tuned = p.report(&run.x).unwrap();
    assert!(tuned.feasible());
    assert!(tuned.spec("ms").unwrap().value.unwrap() <= bound);
    let (iae_simc, iae_tuned) = (simc_report.load_iae.unwrap(), tuned.load_iae.unwrap());
    assert!(iae_tuned <= iae_simc, "{iae_tuned} > SIMC's {iae_simc}");
}

#[test]
fn a_plant_tune_is_bit_identical_serial_and_parallel() {
    let p = plant_problem(
        TuningPlant::new(tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]), 0.2).unwrap(),
        PidForm::Pid,
        WIDE,
        FilterRule::TdOver { n: 10.0 },
        &[
            PlantSpec::PhaseMargin { min_deg: 50.0 },
            PlantSpec::GainMargin { min_db: 6.0 },
            PlantSpec::PeakSensitivity { max: 1.6 },
        ],
        PlantObjective::FlatPhase,
        grid(),
    )
    .unwrap();
    assert_serial_equals_parallel(&p, 10, 3, 5);
}

#[test]
fn time_domain_objectives_match_the_closed_forms_of_a_first_order_loop() {
    // PI Kp = 1, Ti = 1 on 1/(s + 1): L = 1/s. Setpoint: e = e^{−t}, IAE 1, ITAE 1; load:
    // y = t e^{−t}, IAE 1, ITAE 2.
    let plant = || TuningPlant::new(tf(&[1.0], &[1.0, 1.0]), 0.0).unwrap();
    for (objective, expected) in [
        (PlantObjective::StepIae, 1.0),
        (PlantObjective::StepItae, 1.0),
        (PlantObjective::LoadIae, 1.0),
        (PlantObjective::LoadItae, 2.0),
    ] {
        let p = plant_problem(
            plant(),
            PidForm::Pi,
            WIDE,
            FilterRule::Eq23,
            &[PlantSpec::PeakSensitivity { max: 2.0 }],
            objective,
            grid(),
        )
        .unwrap();
        let mut g = [0.0; 2];
        let f = p.evaluate(&[0.0, 0.0], &mut g);
        assert!(
            (f - expected).abs() < 1e-6 * expected,
            "{objective:?}: {f} against {expected}"
        );
        assert!(g.iter().all(|&v| v < 0.0), "{g:?}");
    }
}

/// The objective values as the convenience API computes them: `TransferFunction::from_pid`,
/// freqspec's `load_disturbance_step` / `reference_step` and `StepResponse::metrics`, the ITAE by
/// composite Simpson over the stored samples (the facade's rule before it streamed them).
fn objective_by_the_convenience_api(
    objective: PlantObjective,
    c: delta_pid::controllers::StandardPid,
    plant: &TransferFunction,
) -> f64 {
    use delta_pid::freqspec::{StepOptions, load_disturbance_step, reference_step};
    let ctf = TransferFunction::from_pid(c).unwrap();
    let opts = StepOptions::new();
    let load = matches!(
        objective,
        PlantObjective::LoadIae | PlantObjective::LoadItae
    );
    let r = if load {
        load_disturbance_step(&ctf, plant, &opts)
    } else {
        reference_step(&ctf, plant, &opts)
    }
    .unwrap();
    let m = r.metrics().unwrap();
    if matches!(objective, PlantObjective::LoadIae | PlantObjective::StepIae) {
        return m.iae;
    }
    let (t, y) = (r.time(), r.output());
    let f = |k: usize| t[k] * (y[k] - m.final_value).abs();
    let (mut sum, mut k) = (0.0, 0);
    while k + 1 < t.len() {
        let h = t[k + 1] - t[k];
        if k + 2 < t.len() && ((t[k + 2] - t[k + 1]) - h).abs() <= 1e-9 * h {
            sum += h / 3.0 * (f(k) + 4.0 * f(k + 1) + f(k + 2));
            k += 2;
        } else {
            sum += 0.5 * h * (f(k) + f(k + 1));
            k += 1;
        }
    }
    sum
}

#[test]
fn time_domain_objectives_are_freqspecs_step_metrics_bit_for_bit() {
    // The facade evaluates them in a per-thread StepWorkspace (no allocation); the values are
    // the convenience API's, bit for bit, for delayed (Padé(8)) and rational plants, PI and PID.
    let third = tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
    let first = tf(&[1.0], &[1.0, 1.0]);
    let mut compared = 0;
    for (rational, delay) in [(first, 0.5), (third, 0.0), (tf(&[2.0], &[4.0, 1.0]), 1.0)] {
        let tuning = TuningPlant::new(rational.clone(), delay).unwrap();
        let pade = if delay > 0.0 {
            rational.with_pade_delay(delay, 8).unwrap()
        } else {
            rational
        };
        for objective in [
            PlantObjective::LoadIae,
            PlantObjective::StepIae,
            PlantObjective::LoadItae,
            PlantObjective::StepItae,
        ] {
            for (form, points) in [
                (PidForm::Pi, &[[0.0, 0.0, 0.0], [-0.5, 0.3, 0.0]][..]),
                (PidForm::Pid, &[[0.0, 0.0, -2.0], [0.4, 0.5, -1.2]][..]),
            ] {
                let p = plant_problem(
                    tuning.clone(),
                    form,
                    WIDE,
                    FilterRule::Eq23,
                    &[PlantSpec::PeakSensitivity { max: 2.5 }],
                    objective,
                    grid(),
                )
                .unwrap();
                for x in points {
                    let x = &x[..form.dimension()];
                    let mut g = [0.0; 2];
                    let cost = p.evaluate(x, &mut g);
                    let r = p.report(x).unwrap();
                    assert!(r.stability.is_stable(), "{x:?}");
                    let expected = objective_by_the_convenience_api(objective, r.controller, &pade);
                    assert_eq!(cost.to_bits(), expected.to_bits(), "{objective:?} {x:?}");
                    assert_eq!(r.cost.to_bits(), expected.to_bits());
                    compared += 1;
                }
            }
        }
    }
    assert_eq!(compared, 48);
}

#[test]
fn the_gain_margin_spec_is_freqspecs_all_margins() {
    // The GM constraint comes from freqspec's MarginWorkspace (per-thread scratch): the smallest
    // gain margin in dB of `all_margins` on the problem's grid, bit for bit.
    use delta_pid::freqspec::{MarginOptions, Series, all_margins};
    let p = plant_problem(
        fopdt(),
        PidForm::Pid,
        WIDE,
        FilterRule::Eq23,
        &[PlantSpec::GainMargin { min_db: 6.0 }],
        PlantObjective::LoadIae,
        grid(),
    )
    .unwrap();
    for x in [[0.0, 0.0, -2.0], [0.5, 0.7, -1.5], [-1.0, 0.2, -3.0]] {
        let r = p.report(&x).unwrap();
        let l = Series::new(r.controller, fopdt().as_delayed().clone());
        let m = all_margins(
            &delta_pid::freqspec::Unchecked(l),
            &grid(),
            MarginOptions::default(),
        )
        .unwrap();
        let worst = m
            .gain_margins_db()
            .map(|(db, _)| db)
            .reduce(f64::min)
            .unwrap();
        assert_eq!(
            r.spec("gm").unwrap().value.unwrap().to_bits(),
            worst.to_bits()
        );
    }
}

#[test]
fn a_time_domain_tune_with_a_gain_margin_is_bit_identical_serial_and_parallel() {
    // The per-thread scratch (MarginWorkspace, StepWorkspace) carries no state into results.
    let p = plant_problem(
        fopdt(),
        PidForm::Pid,
        WIDE,
        FilterRule::Eq23,
        &[
            PlantSpec::GainMargin { min_db: 6.0 },
            PlantSpec::PeakSensitivity { max: 1.6 },
        ],
        PlantObjective::LoadItae,
        grid(),
    )
    .unwrap();
    assert_serial_equals_parallel(&p, 8, 5, 3);
}

/// PSO-DE (Table II at population `np`) from `seed` for `generations`, serial and `Parallel`:
/// the same bits (point, cost, history).
fn assert_serial_equals_parallel<P: Problem + Sync>(
    p: &P,
    np: usize,
    seed: u64,
    generations: usize,
) {
    let algorithm = AnyAlgorithm::from(PsoDe::TABLE_II)
        .with_population(np)
        .unwrap();
    let serial = Runner::new(p, algorithm)
        .seed(seed)
        .max_generations(generations)
        .run()
        .unwrap();
    let parallel = Runner::new(Parallel(p), algorithm)
        .seed(seed)
        .max_generations(generations)
        .run()
        .unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&serial.x), bits(&parallel.x));
    assert_eq!(serial.objective.to_bits(), parallel.objective.to_bits());
    assert_eq!(serial.history, parallel.history);
}
