//! Simulating beyond the PID (issue 12): FOPID and ADRC in the Table IV / VI scenarios, and the
//! ADRC without the computed-torque loop. Numbers measured with these runs are in the comments.

use delta_pid::control::{AdrcReference, TorqueLimit};
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand, ROBUST_PID_EQ32};
use delta_pid::simulation::{Controller, JointController, Scenario};

fn rms(s: &Scenario, c: &JointController) -> [f64; 3] {
    s.run_joint_controller(c).unwrap().metrics.rms_position_mm
}

fn adrc(wc: f64, wo: f64, reference: AdrcReference) -> JointController {
    JointController::Adrc {
        design: LinearAdrc::new(wc, wo, 1.0).unwrap(),
        reference,
    }
}

#[test]
fn fopid_at_integer_orders_runs_as_the_pid() {
    let f = JointController::Fopid {
        gains: FractionalPid::from(ROBUST_PID_EQ32.to_parallel()),
        band: OustaloupBand::DELTA_1KHZ,
    };
    let s = Scenario::robustness();
    let (a, b) = (rms(&s, &f), rms(&s, &Controller::RobustPid.into()));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-9 * y, "{a:?} {b:?}");
    }
}

#[test]
fn adrc_with_reference_derivatives_beats_the_pid_under_noise_and_disturbance() {
    // Table VI inputs. Measured RMS (mm): PID eq. 32 [0.920, 0.764, 0.719]; ADRC (40, 200)
    // with reference derivatives [0.176, 0.186, 0.134]. (The PID runs without feed-forward, as
    // in the paper; the ADRC variant feeds θ̇d and θ̈d — see the report's caveat.)
    let s = Scenario::robustness();
    let pid = rms(&s, &Controller::RobustPid.into());
    let a = rms(&s, &adrc(40.0, 200.0, AdrcReference::Derivatives));
    for (x, y) in a.iter().zip(&pid) {
        assert!(*x < 0.5 * y, "{a:?} vs {pid:?}");
    }
    // Nominal: the derivative variant tracks to micrometres (measured ≤ 0.0043 mm); the
    // position-only variant lags the ramp by 2θ̇d/ωc (measured 16.8 mm RMS in x).
    let n = Scenario::nominal();
    assert!(
        rms(&n, &adrc(40.0, 200.0, AdrcReference::Derivatives))
            .iter()
            .all(|e| *e < 0.01)
    );
    assert!(rms(&n, &adrc(40.0, 200.0, AdrcReference::Position))[0] > 10.0);
}

#[test]
fn plain_adrc_without_computed_torque_tracks_with_the_observer_alone() {
    // No model in the loop but b₀ = 1/M̂ᵢᵢ at the start; measured [0.293, 0.285, 0.177] mm.
    let run = Scenario::robustness()
        .run_plain_adrc(
            LinearAdrc::new(40.0, 200.0, 1.0).unwrap(),
            AdrcReference::Derivatives,
            Some(TorqueLimit::uniform(50.0).unwrap()),
        )
        .unwrap();
    assert!(
        run.metrics.rms_position_mm.iter().all(|e| *e < 0.5),
        "{:?}",
        run.metrics
    );
}

#[test]
fn runs_are_deterministic() {
    let s = Scenario::robustness().with_seed(7);
    let c = adrc(30.0, 150.0, AdrcReference::Derivatives);
    let (a, b) = (
        s.run_joint_controller(&c).unwrap(),
        s.run_joint_controller(&c).unwrap(),
    );
    assert_eq!(a.metrics, b.metrics);
}
