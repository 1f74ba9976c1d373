//! Whole-loop checks of the tracking simulator: feed-forward with an exact model, convergence in
//! the integrator step, determinism of the seeded noise, errors instead of NaN, the mass-mismatch
//! study, and the generic engine against the scenario path.

use delta_pid::Error;
use delta_pid::control::{ComputedTorque, DiscretePid, FeedForward, JointPids, ParallelPid};
use delta_pid::controllers::ROBUST_PID_EQ32;
use delta_pid::dynamics::{DeltaDynamics, DeltaParameters};
use delta_pid::nalgebra::Vector3;
use delta_pid::simulation::{
    CSV_HEADER, Controller, DeltaPlant, FnDisturbance, ModelPlant, PlatformPosition, Scenario,
    ScenarioKind, SimError, Simulation, Timing, TrackingMetrics,
};

fn all(m: &TrackingMetrics) -> [f64; 12] {
    let mut v = [0.0; 12];
    v[..3].copy_from_slice(&m.rms_position_mm);
    v[3..6].copy_from_slice(&m.rms_joint_deg);
    v[6..9].copy_from_slice(&m.max_position_mm);
    v[9..].copy_from_slice(&m.max_joint_deg);
    v
}

/// PAPER-NOTES point 10: with θ̈d fed forward and an exact model the continuous loop tracks
/// exactly; what is left is the discretisation error of the 1 kHz zero-order hold, which is first
/// order in the controller period (halving the period halves it).
#[test]
fn feed_forward_with_exact_model_leaves_only_discretisation_error() {
    for controller in [Controller::RobustPid, Controller::AngelViola] {
        let without = Scenario::nominal().run(&controller).unwrap().metrics;
        let ff = Scenario::nominal().with_feed_forward(FeedForward::DesiredAcceleration);
        let at_1k = ff.run(&controller).unwrap().metrics;
        let at_2k = ff
            .with_timing(Timing::new(2000.0, 1).unwrap())
            .unwrap()
            .run(&controller)
            .unwrap()
            .metrics;
        for i in 0..3 {
            // Below 1 % of the error without feed-forward (measured: 0.4 %).
            assert!(at_1k.rms_joint_deg[i] < 0.01 * without.rms_joint_deg[i]);
            assert!(at_1k.rms_position_mm[i] < 0.01 * without.rms_position_mm[i]);
            // First order in the period: the ratio is 1/2 up to higher-order terms.
            let r = at_2k.rms_joint_deg[i] / at_1k.rms_joint_deg[i];
            assert!(
                (0.45..0.55).contains(&r),
                "{} joint {i}: ratio {r}",
                controller.name()
            );
        }
    }
}

/// Halving the RK4 step (two substeps per 1 ms controller period) changes no RMS or maximum by
/// 1 % (the criterion). Measured: ≈ 10⁻¹¹ relative in the nominal scenario, ≈ 10⁻⁵ in the
/// robustness one, where the disturbance switches on and off with a jump inside an RK4 step.
#[test]
fn rms_converges_in_the_integrator_step() {
    for (scenario, measured) in [(Scenario::nominal(), 1e-9), (Scenario::robustness(), 1e-4)] {
        let coarse = scenario.run(&Controller::RobustPid).unwrap().metrics;
        let fine = scenario
            .with_timing(Timing::new(1000.0, 2).unwrap())
            .unwrap()
            .run(&Controller::RobustPid)
            .unwrap()
            .metrics;
        for (a, b) in all(&coarse).iter().zip(all(&fine).iter()) {
            let change = ((a - b) / b).abs();
            assert!(change < 0.01, "{a} vs {b}");
            assert!(change < measured, "{a} vs {b}: larger than measured before");
        }
    }
}

#[test]
fn seeded_noise_is_deterministic() {
    let s = Scenario::robustness().with_series(true);
    let a = s.run(&Controller::AngelViola).unwrap();
    let b = s.run(&Controller::AngelViola).unwrap();
    let bits = |m: &TrackingMetrics| all(m).map(f64::to_bits);
    assert_eq!(bits(&a.metrics), bits(&b.metrics));
    let (sa, sb) = (a.series.unwrap(), b.series.unwrap());
    assert!(sa.rows().iter().zip(sb.rows()).all(|(x, y)| {
        x.theta
            .iter()
            .zip(y.theta.iter())
            .all(|(p, q)| p.to_bits() == q.to_bits())
            && x.torque
                .iter()
                .zip(y.torque.iter())
                .all(|(p, q)| p.to_bits() == q.to_bits())
    }));
    let other = s
        .with_seed(99)
        .run(&Controller::AngelViola)
        .unwrap()
        .metrics;
    assert_ne!(bits(&other), bits(&a.metrics));
    // The noise only perturbs: same order of magnitude with another seed.
    for i in 0..3 {
        let r = other.rms_position_mm[i] / a.metrics.rms_position_mm[i];
        assert!((0.9..1.1).contains(&r));
    }
}

/// Gains that make the sampled loop unstable end in an error naming the time, not NaN metrics.
#[test]
fn divergence_is_an_error_with_the_time() {
    // Kd/Tf = 1e11 1/s² of direct feed-through and a lag pole at z ≈ −0.996: far beyond what a
    // 1 kHz sampled loop can stand.
    let wild = ParallelPid::new(1e8, 0.0, 1e5, 1e-6).unwrap();
    match Scenario::nominal().run(&Controller::Parallel(wild)) {
        Err(Error::Simulation(
            SimError::Diverged { time, .. } | SimError::InvalidState { time, .. },
        )) => {
            assert!(
                time.is_finite() && time > 0.0 && time <= 12.0,
                "time {time}"
            );
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

/// A disturbance that throws the arms out of the workspace from t = 1 s: the error names a time
/// after 1 s (no earlier failure) and before the end.
#[test]
fn leaving_the_workspace_is_an_error_with_the_time() {
    let geometry = delta_pid::kinematics::DeltaGeometry::paper();
    let scenario = Scenario::nominal();
    let pid = DiscretePid::new(ROBUST_PID_EQ32, 1e-3).unwrap();
    let mut ctc = ComputedTorque::new(DeltaDynamics::paper(), JointPids::uniform(pid));
    let kick = FnDisturbance(|t: f64| {
        if t >= 1.0 {
            Vector3::new(-2e3, 0.0, 0.0)
        } else {
            Vector3::zeros()
        }
    });
    let plant = ModelPlant::new(DeltaDynamics::paper(), PlatformPosition(geometry));
    match Simulation::new(&plant, scenario.reference())
        .with_disturbance(kick)
        .run(&mut ctc)
    {
        Err(SimError::Diverged { time, .. } | SimError::InvalidState { time, .. }) => {
            assert!((1.0..2.0).contains(&time), "time {time}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
}

/// The generic engine with a generic plant gives what the scenario path gives; so do the
/// scenario's other entry points with the same law.
#[test]
fn generic_engine_matches_scenario() {
    let scenario = Scenario::nominal();
    let pid = DiscretePid::new(ROBUST_PID_EQ32, 1e-3).unwrap();
    let ctc = || ComputedTorque::new(DeltaDynamics::paper(), JointPids::uniform(pid));
    let plant = ModelPlant::new(
        DeltaDynamics::paper(),
        PlatformPosition(delta_pid::kinematics::DeltaGeometry::paper()),
    );
    let generic = Simulation::new(&plant, scenario.reference())
        .run(&mut ctc())
        .unwrap()
        .metrics;
    let direct = scenario.run(&Controller::RobustPid).unwrap().metrics;
    for (a, b) in all(&generic).iter().zip(all(&direct).iter()) {
        approx::assert_relative_eq!(a, b, max_relative = 1e-12);
    }
    // The Delta plant and the shared kinematics change no bit.
    let bits = |m: &TrackingMetrics| all(m).map(f64::to_bits);
    let lean = Simulation::new(DeltaPlant(DeltaDynamics::paper()), scenario.reference())
        .run(&mut ctc())
        .unwrap()
        .metrics;
    assert_eq!(bits(&lean), bits(&direct));
    assert_eq!(
        bits(&scenario.run_control(&mut ctc()).unwrap().metrics),
        bits(&direct)
    );
    assert_eq!(
        bits(&scenario.run_with(JointPids::uniform(pid)).unwrap().metrics),
        bits(&direct)
    );
}

/// A law that is not a PID runs in a scenario: a PD per joint on the computed-torque loop
/// (`u = kp e + kd ė`, `ė = θ̇d − θ̇` with the measured rate), tuned to the robust PID's
/// proportional and derivative action, tracks Table III to the same order of accuracy; with
/// noise, a different seed gives a different run.
#[test]
fn a_pd_law_runs_in_a_scenario() {
    use delta_pid::control::{JointLaw, JointMeasurement, JointReference};
    use delta_pid::nalgebra::SVector;

    #[derive(Debug, Clone, Copy)]
    struct Pd {
        kp: f64,
        kd: f64,
    }
    impl JointLaw<3> for Pd {
        type Proposal = SVector<f64, 3>;
        fn propose(&self, m: &JointMeasurement<3>, r: &JointReference<3>) -> SVector<f64, 3> {
            (r.position - m.position) * self.kp + (r.velocity - m.velocity) * self.kd
        }
        fn limit(&self, p: &SVector<f64, 3>) -> SVector<f64, 3> {
            *p
        }
        fn commit(&mut self, _: SVector<f64, 3>, _: &SVector<f64, 3>) {}
        fn reset(&mut self) {}
    }
    let eq32 = ROBUST_PID_EQ32;
    let pd = Pd {
        kp: eq32.kp(),
        kd: eq32.kp() * eq32.td(),
    };
    let nominal = Scenario::nominal();
    let pd_run = nominal.run_with(pd).unwrap().metrics;
    let pid_run = nominal.run(&Controller::RobustPid).unwrap().metrics;
    for i in 0..3 {
        let r = pd_run.rms_joint_deg[i] / pid_run.rms_joint_deg[i];
        assert!((0.5..2.0).contains(&r), "joint {i}: PD/PID RMS ratio {r}");
        assert!(pd_run.rms_position_mm[i] < 1.0);
    }
    let noisy = Scenario::robustness();
    let a = noisy.run_with(pd).unwrap().metrics;
    let b = noisy.with_seed(7).run_with(pd).unwrap().metrics;
    assert_ne!(a, b);
}

/// PAPER-NOTES point 18: a heavier real load than the model's shows as a static z offset (the
/// robust PID has almost no integral action), so the mass-mismatch study has a larger z error
/// than the robustness scenario, and is labelled as such.
#[test]
fn mass_mismatch_study_is_labelled_and_shows_the_z_offset() {
    let heavy = DeltaParameters::paper().with_load_mass(0.3).unwrap();
    let study = Scenario::mass_mismatch(heavy).with_series(true);
    assert_eq!(study.kind(), ScenarioKind::MassMismatch);
    assert!(study.has_mass_mismatch());
    assert_eq!(study.label(), "mass-mismatch");
    assert_eq!(
        Scenario::nominal().with_plant_parameters(heavy).label(),
        "nominal + mass mismatch"
    );
    let mismatch = study.run(&Controller::RobustPid).unwrap();
    let robustness = Scenario::robustness().run(&Controller::RobustPid).unwrap();
    assert!(mismatch.metrics.rms_position_mm[2] > robustness.metrics.rms_position_mm[2]);
    // The platform sags: the mean z error Xd − X is positive (X below Xd).
    let rows = mismatch.series.unwrap();
    let mean_z: f64 = rows
        .rows()
        .iter()
        .map(|r| r.position_error().z)
        .sum::<f64>()
        / 12_001.0;
    assert!(mean_z > 0.0, "mean z error {mean_z}");
}

#[test]
fn series_has_one_row_per_tick_and_exports_csv() {
    let run = Scenario::nominal()
        .with_series(true)
        .run(&Controller::RobustPid)
        .unwrap();
    let series = run.series.unwrap();
    assert_eq!(series.len(), run.metrics.samples);
    let first = series.rows()[0];
    // Starts at rest on the reference: zero error at t = 0 (PAPER-NOTES point 17).
    assert!(first.joint_error.norm() < 1e-15 && first.position_error().norm() < 1e-12);
    // The RMS recomputed from the series is the metric.
    let rms_x = (series
        .rows()
        .iter()
        .map(|r| r.position_error().x.powi(2))
        .sum::<f64>()
        / series.len() as f64)
        .sqrt()
        * 1e3;
    approx::assert_relative_eq!(rms_x, run.metrics.rms_position_mm[0], max_relative = 1e-12);
    let mut csv = Vec::new();
    series.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    assert_eq!(text.lines().count(), 12_002);
    assert_eq!(text.lines().next().unwrap(), CSV_HEADER);
}

#[test]
fn bad_settings_are_rejected() {
    assert!(Timing::new(f64::NAN, 1).is_err());
    assert!(Timing::new(-1.0, 1).is_err());
    assert!(Scenario::robustness().with_noise_amplitude(-0.1).is_err());
    // More than 1e8 controller ticks over the trajectory is refused before sampling it.
    let fast = Timing::new(1e9, 1).unwrap();
    assert!(matches!(
        Scenario::nominal().with_timing(fast),
        Err(Error::InvalidParameter {
            name: "control_rate",
            ..
        })
    ));
}

#[test]
fn streamed_runs_are_the_held_runs_bit_for_bit() {
    use delta_pid::control::AdrcReference;
    use delta_pid::controllers::LinearAdrc;
    use delta_pid::simulation::{GearedJoint, JointController, TimeSeries};
    use delta_pid::trajectory::TABLE_III;

    let short = |s: Scenario| s.with_waypoints(TABLE_III[..3].to_vec()).unwrap();
    let timing = Timing::new(2000.0, 2).unwrap();
    let cases = [
        ("nominal", short(Scenario::nominal())),
        (
            "robustness at 2 kHz, 2 substeps",
            short(Scenario::robustness()).with_timing(timing).unwrap(),
        ),
        (
            "backlash",
            short(Scenario::robustness()).with_backlash(Some(GearedJoint::ASSUMED)),
        ),
    ];
    let pid = JointController::Pid(Controller::RobustPid);
    for (name, scenario) in cases {
        let held = scenario
            .clone()
            .with_series(true)
            .run(&Controller::RobustPid)
            .unwrap();
        let mut rows = TimeSeries::default();
        let streamed = scenario
            .run_joint_controller_streaming(&pid, &mut rows)
            .unwrap();
        assert_eq!(streamed, held.metrics, "{name}");
        assert_eq!(Some(rows), held.series, "{name}");
    }
    // The timing set without sampling: the streamed run and a held run (which samples for
    // itself) are the run of the sampled timing.
    let sampled = short(Scenario::robustness()).with_timing(timing).unwrap();
    let unsampled = short(Scenario::robustness())
        .with_streamed_timing(timing)
        .unwrap();
    let expected = sampled.run(&Controller::RobustPid).unwrap().metrics;
    assert_eq!(
        unsampled.run(&Controller::RobustPid).unwrap().metrics,
        expected
    );
    assert_eq!(
        unsampled
            .run_joint_controller_streaming(&pid, &mut ())
            .unwrap(),
        expected
    );
    // The plain ADRC (no computed torque) streams too.
    let adrc = LinearAdrc::new(40.0, 200.0, 1.0).unwrap();
    let held = sampled
        .run_plain_adrc(adrc, AdrcReference::Derivatives, None)
        .unwrap();
    let streamed = unsampled
        .run_plain_adrc_streaming(adrc, AdrcReference::Derivatives, None, &mut ())
        .unwrap();
    assert_eq!(streamed, held.metrics);
}
