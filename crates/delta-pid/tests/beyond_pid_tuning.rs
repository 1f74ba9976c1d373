//! Tuning beyond the PID (issue 12): the ADRC's (ωc, ωo) and the FOPID's (Kp, Ki, Kd, λ, μ)
//! under eq. 24 and specs (a)–(e), through the generic tuning problem.

use delta_pid::Error;
use delta_pid::controllers::{FractionalPid, LinearAdrc};
use delta_pid::freqspec::{LoopSpec, Stability, TransferFunction};
use delta_pid::swarm_opt::{AnyAlgorithm, Problem, PsoDe};
use delta_pid::tuning::{
    AdrcBandwidths, BEST_KNOWN, FopidGains, Parameterisation, SearchScale, TuningObjective,
    TuningProblem, adrc_flat_phase, analyse, fopid_flat_phase, tune_problem,
};

#[test]
fn adrc_tuning_finds_a_verified_feasible_design() {
    let problem = TuningProblem::with(
        AdrcBandwidths::default(),
        adrc_flat_phase(LoopSpec::paper()),
    );
    let algorithm: AnyAlgorithm = PsoDe::default().into();
    let out = tune_problem(&problem, algorithm, 1, 50).unwrap();
    let a = out.gains;
    eprintln!(
        "ADRC: wc = {} wo = {} J = {} feasible {} PM {} wcg {} T {} S {}",
        a.omega_c(),
        a.omega_o(),
        out.cost,
        out.feasible,
        out.report.phase_margin_deg,
        out.report.gain_crossover,
        out.report.t_max_db,
        out.report.s_max_db
    );
    assert!(out.feasible);
    assert!(out.report.stability.is_stable());
    // Measured (seed 1, PSO-DE, 50 generations): ωc = 178.3, ωo = 24.4 (a slow observer), J =
    // 0.00493, below the best PID's 0.0906 under the same specs.
    assert!(out.cost < 0.0906, "{}", out.cost);
    // Re-checked from the design alone with the general analysis.
    let r = LoopSpec::paper()
        .evaluate(&delta_pid::freqspec::Series::new(
            LinearAdrc::new(a.omega_c(), a.omega_o(), 1.0).unwrap(),
            delta_pid::freqspec::DoubleIntegrator,
        ))
        .unwrap();
    assert!(r.feasible());
    assert_eq!(r.cost.to_bits(), out.cost.to_bits());
    // And through the general rational path (roots for phase and stability), independent of
    // the closed-form phase and the Routh test.
    let den = a.feedback_denominator();
    let c = TransferFunction::new(&a.feedback_numerator(), &den).unwrap();
    let l = c
        .series(&TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap())
        .unwrap();
    let t = LoopSpec::paper().evaluate(&l).unwrap();
    assert!(t.feasible());
    assert!(
        (t.cost - out.cost).abs() < 1e-6 * out.cost,
        "{} {}",
        t.cost,
        out.cost
    );
    assert!((t.phase_margin_deg - out.report.phase_margin_deg).abs() < 1e-6);
}

#[test]
fn fopid_parameterisation_at_integer_orders_is_the_eq23_pid() {
    let p = FopidGains::default();
    let [kp, ti, td] = BEST_KNOWN.as_array();
    let c = p
        .decode(&[kp.ln(), (kp / ti).ln(), (kp * td).ln(), 1.0, 1.0])
        .unwrap();
    let pid = analyse(&BEST_KNOWN, &LoopSpec::paper()).unwrap();
    let r = fopid_flat_phase(LoopSpec::paper()).report(&c).unwrap();
    assert!((c.tf() - BEST_KNOWN.tf()).abs() < 1e-12 * BEST_KNOWN.tf());
    assert!(
        (r.cost - pid.cost).abs() < 1e-6 * pid.cost,
        "{} {}",
        r.cost,
        pid.cost
    );
    // The Nyquist criterion decides the FOPID's stability; at integer orders it is the PID's
    // Routh verdict, and the point is feasible exactly when the PID is.
    assert_eq!(
        matches!(r.stability, Stability::Stable { .. }),
        matches!(pid.stability, Stability::Stable { .. })
    );
    assert_eq!(r.feasible(), pid.feasible());
    // Every constraint is the PID's.
    assert!(r.constraints.iter().all(|c| c.satisfied()));
}

#[test]
fn bad_boxes_and_vectors_are_refused() {
    assert!(matches!(
        AdrcBandwidths::new((0.0, 10.0), (1.0, 10.0), 1.0, SearchScale::Logarithmic),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        AdrcBandwidths::new((1.0, 10.0), (1.0, 10.0), -1.0, SearchScale::Linear),
        Err(Error::InvalidParameter { name: "b0", .. })
    ));
    assert!(matches!(
        FopidGains::new([(1.0, 2.0); 3], [(0.0, 1.5), (0.5, 1.5)]),
        Err(Error::InvalidParameter { name: "orders", .. })
    ));
    let p = AdrcBandwidths::default();
    assert!(matches!(
        p.decode(&[1.0]),
        Err(Error::InvalidParameter { .. })
    ));
    // A linear box that reaches a non-positive bandwidth decodes to the controller's error,
    // which the problem ranks last.
    let lin = AdrcBandwidths::new((1.0, 10.0), (1.0, 10.0), 1.0, SearchScale::Linear).unwrap();
    assert!(lin.decode(&[-1.0, 5.0]).is_err());
    let problem = TuningProblem::with(lin, adrc_flat_phase(LoopSpec::paper()));
    let mut g = [0.0; 6];
    assert!(problem.evaluate(&[-1.0, 5.0], &mut g).is_infinite());
    let _ = FractionalPid::new(1.0, 1.0, 0.0, 0.5, 0.5, 0.0).unwrap();
}
