//! The tracking objective for any joint law (issue 12): the FOPID and the ADRC as
//! [`JointController`]s through [`Tracking`], the PID path unchanged bit for bit, the surrogate
//! close to the full simulation for each law, and serial = parallel tuning.

use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand, ROBUST_PID_EQ32};
use delta_pid::freqspec::LoopSpec;
use delta_pid::simulation::{Controller, JointController};
use delta_pid::swarm_opt::{AnyAlgorithm, Parallel, PsoDe, Runner};
use delta_pid::tuning::{
    AdrcBandwidths, Aggregate, BEST_KNOWN, JointAdrc, JointFopid, NUM_CONSTRAINTS, Tracking,
    TrackingScenario, TuningObjective, TuningProblem,
};

fn nominal() -> Tracking {
    Tracking::new(
        LoopSpec::paper(),
        &[TrackingScenario::Nominal],
        Aggregate::Mean,
    )
    .unwrap()
}

fn fopid(kp: f64, ki: f64, kd: f64, lambda: f64, mu: f64, tf: f64) -> JointController {
    JointController::Fopid {
        gains: FractionalPid::new(kp, ki, kd, lambda, mu, tf).unwrap(),
        band: OustaloupBand::DELTA_1KHZ,
    }
}

fn adrc(wc: f64, wo: f64, reference: AdrcReference) -> JointController {
    JointController::Adrc {
        design: LinearAdrc::new(wc, wo, 1.0).unwrap(),
        reference,
    }
}

/// Laws of each family that meet specs (a)-(e) or not, all simulable.
fn laws() -> Vec<JointController> {
    vec![
        fopid(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004),
        fopid(76.4093, 0.09766, 970.787, 1.01505, 1.49403, 1.27051),
        adrc(178.332, 24.4074, AdrcReference::Position),
        adrc(178.332, 24.4074, AdrcReference::Derivatives),
        adrc(40.0, 200.0, AdrcReference::Position),
        adrc(40.0, 200.0, AdrcReference::Derivatives),
    ]
}

#[test]
fn the_pid_as_a_joint_controller_is_the_pid_path_bit_for_bit() {
    let sc = [
        TrackingScenario::Nominal,
        TrackingScenario::Load { kg: 0.3 },
    ];
    let t = Tracking::new(LoopSpec::paper(), &sc, Aggregate::Worst).unwrap();
    for c in [ROBUST_PID_EQ32, BEST_KNOWN] {
        let joint = JointController::Pid(Controller::Standard(c));
        let (mut g1, mut g2) = ([0.0; NUM_CONSTRAINTS], [0.0; NUM_CONSTRAINTS]);
        let a = t.evaluate(&c, &mut g1);
        let b = t.evaluate(&joint, &mut g2);
        assert_eq!(a.to_bits(), b.to_bits());
        assert_eq!(g1.map(f64::to_bits), g2.map(f64::to_bits));
        assert_eq!(t.report(&c).unwrap(), t.report(&joint).unwrap());
    }
}

#[test]
fn the_surrogate_is_close_to_the_full_simulation_for_fopid_and_adrc() {
    let t = nominal();
    let full = t.clone().with_surrogate(false);
    for c in laws() {
        let fast = t.joint_tracking_cost(&c);
        let slow = full.joint_tracking_cost(&c);
        let reported = t.report(&c).unwrap().cost;
        assert_eq!(slow.to_bits(), reported.to_bits(), "{c:?}");
        println!("{c:?}: surrogate {fast}, full {slow}");
        // Measured: at most 5.3e-4 relative where the errors are in mm, and 1.9e-3 mm absolute
        // for the ADRC with reference derivatives, whose µm errors are of the order of the
        // surrogate's own residual (M(θ) varying within a period, second-order kinematics).
        assert!(
            (fast - slow).abs() <= 1e-3 * slow + 2.5e-3,
            "{c:?}: surrogate {fast}, full {slow}"
        );
    }
}

#[test]
fn infeasible_laws_are_not_simulated_and_feasible_ones_are() {
    let t = nominal();
    let mut g = [0.0; NUM_CONSTRAINTS];
    // ADRC (40, 200) fails specs (a) and (d) (docs/beyond-pid.md).
    let bad = adrc(40.0, 200.0, AdrcReference::Derivatives);
    assert!(t.evaluate(&bad, &mut g).is_infinite());
    assert!(g.iter().any(|&v| v > 0.0));
    // The flat-phase optima meet them all, and are simulated.
    for c in [laws()[1], laws()[3]] {
        let cost = t.evaluate(&c, &mut g);
        assert!(g.iter().all(|&v| v <= 0.0), "{c:?}: {g:?}");
        assert_eq!(cost.to_bits(), t.joint_tracking_cost(&c).to_bits());
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn fopid_and_adrc_tracking_tunes_are_bit_identical_serial_and_parallel() {
    let algorithm = AnyAlgorithm::from(PsoDe::TABLE_II)
        .with_population(8)
        .unwrap();
    let fopid = TuningProblem::with(JointFopid::default(), nominal());
    let adrc = TuningProblem::with(
        JointAdrc::new(AdrcBandwidths::default(), AdrcReference::Derivatives),
        nominal(),
    );
    let run = |p: &dyn Fn(bool) -> (Vec<f64>, f64, usize)| {
        let (a, b) = (p(false), p(true));
        assert_eq!(bits(&a.0), bits(&b.0));
        assert_eq!(a.1.to_bits(), b.1.to_bits());
        assert_eq!(a.2, b.2);
    };
    run(&|parallel| {
        let r = if parallel {
            Runner::new(Parallel(&fopid), algorithm)
                .seed(5)
                .max_generations(2)
                .run()
        } else {
            Runner::new(&fopid, algorithm)
                .seed(5)
                .max_generations(2)
                .run()
        }
        .unwrap();
        (r.x, r.objective, r.evaluations)
    });
    run(&|parallel| {
        let r = if parallel {
            Runner::new(Parallel(&adrc), algorithm)
                .seed(5)
                .max_generations(3)
                .run()
        } else {
            Runner::new(&adrc, algorithm)
                .seed(5)
                .max_generations(3)
                .run()
        }
        .unwrap();
        (r.x, r.objective, r.evaluations)
    });
}
