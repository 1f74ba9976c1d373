//! A control law that is not a PID runs inside `ComputedTorque` through the `JointLaw` protocol:
//! a discrete PD law with a backward-difference derivative (state: the previous error), checked
//! against hand-computed torques, with saturation handed back as the realised acceleration, a
//! failed step leaving its state unchanged, and `reset` reaching it.
#![cfg(feature = "ctc")]

use approx::assert_relative_eq;
use ctc_control::delta_dynamics::{DynamicsError, DynamicsModel, DynamicsTerms};
use ctc_control::nalgebra::{Matrix2, SVector, Vector2};
use ctc_control::{
    ComputedTorque, CtcError, FeedForward, JointLaw, JointMeasurement, JointReference, TorqueLimit,
};

/// `u = kp e + kd (e − e_prev)/T`, clamped to `|u| ≤ u_max`; remembers the last realised `u`.
#[derive(Debug, Clone, PartialEq)]
struct DiscretePd<const N: usize> {
    kp: f64,
    kd: f64,
    period: f64,
    u_max: f64,
    previous_error: SVector<f64, N>,
    last_realised: SVector<f64, N>,
    commits: usize,
}

impl<const N: usize> DiscretePd<N> {
    fn new(kp: f64, kd: f64, period: f64, u_max: f64) -> Self {
        Self {
            kp,
            kd,
            period,
            u_max,
            previous_error: SVector::zeros(),
            last_realised: SVector::zeros(),
            commits: 0,
        }
    }
}

/// The pending step: the error to remember and the unlimited output.
#[derive(Debug, Clone, Copy)]
struct PdProposal<const N: usize> {
    error: SVector<f64, N>,
    output: SVector<f64, N>,
}

impl<const N: usize> JointLaw<N> for DiscretePd<N> {
    type Proposal = PdProposal<N>;

    fn propose(&self, m: &JointMeasurement<N>, r: &JointReference<N>) -> PdProposal<N> {
        let error = r.position - m.position;
        let output = error * self.kp + (error - self.previous_error) * (self.kd / self.period);
        PdProposal { error, output }
    }

    fn limit(&self, proposal: &PdProposal<N>) -> SVector<f64, N> {
        proposal.output.map(|u| u.clamp(-self.u_max, self.u_max))
    }

    fn commit(&mut self, proposal: PdProposal<N>, realised: &SVector<f64, N>) {
        self.previous_error = proposal.error;
        self.last_realised = *realised;
        self.commits += 1;
    }

    fn reset(&mut self) {
        self.previous_error = SVector::zeros();
        self.last_realised = SVector::zeros();
        self.commits = 0;
    }
}

/// `diag(2, 0.5) q̈ + (1, −1) = τ`, refusing `|q| > 1`.
#[derive(Debug, Clone, Copy)]
struct TwoInertias;

impl DynamicsModel<2> for TwoInertias {
    fn terms(
        &self,
        q: &Vector2<f64>,
        _dq: &Vector2<f64>,
    ) -> Result<DynamicsTerms<2>, DynamicsError> {
        if q.amax() > 1.0 {
            return Err(DynamicsError::InvalidParameter {
                name: "q",
                value: q.amax(),
                reason: "outside |q| <= 1",
            });
        }
        Ok(DynamicsTerms {
            mass: Matrix2::new(2.0, 0.0, 0.0, 0.5),
            coriolis: Matrix2::zeros(),
            gravity: Vector2::new(1.0, -1.0),
        })
    }
}

const T: f64 = 1e-3;

fn measured(q: [f64; 2]) -> JointMeasurement<2> {
    JointMeasurement {
        position: Vector2::from(q),
        velocity: Vector2::zeros(),
    }
}

fn reference(q: [f64; 2], acceleration: [f64; 2]) -> JointReference<2> {
    JointReference {
        position: Vector2::from(q),
        velocity: Vector2::zeros(),
        acceleration: Vector2::from(acceleration),
    }
}

#[test]
fn a_pd_law_runs_through_computed_torque() {
    let mut ctc = ComputedTorque::new(TwoInertias, DiscretePd::<2>::new(50.0, 0.2, T, 1e6));
    // Step 1: e = (0.1, −0.2), previous error 0: u = kp e + kd e / T.
    let e1 = Vector2::new(0.1, -0.2);
    let tau = ctc
        .update(&measured([0.0, 0.0]), &reference([0.1, -0.2], [0.0, 0.0]))
        .unwrap();
    let u1 = e1 * 50.0 + e1 * (0.2 / T);
    assert_relative_eq!(tau[0], 2.0 * u1[0] + 1.0, max_relative = 1e-14);
    assert_relative_eq!(tau[1], 0.5 * u1[1] - 1.0, max_relative = 1e-14);
    assert_eq!(ctc.law().previous_error, e1);
    assert_eq!(ctc.law().last_realised, u1);
    // Step 2, with feed-forward: u = θ̈d + kp e + kd (e − e1)/T.
    let mut ctc = ctc.with_feed_forward(FeedForward::DesiredAcceleration);
    let tau = ctc
        .update(&measured([0.05, -0.1]), &reference([0.1, -0.2], [3.0, 4.0]))
        .unwrap();
    let e2 = Vector2::new(0.05, -0.1);
    let u2 = e2 * 50.0 + (e2 - e1) * (0.2 / T);
    assert_relative_eq!(tau[0], 2.0 * (u2[0] + 3.0) + 1.0, max_relative = 1e-14);
    assert_relative_eq!(tau[1], 0.5 * (u2[1] + 4.0) - 1.0, max_relative = 1e-14);
    // The law is told its own output (without the feed-forward), as a PID would be.
    assert_eq!(ctc.law().last_realised, u2);
    assert_eq!(ctc.law().commits, 2);
    ctc.reset();
    assert_eq!(ctc.law(), &DiscretePd::new(50.0, 0.2, T, 1e6));
}

#[test]
fn the_law_limit_and_the_torque_limit_reach_the_law() {
    // The law's own limit: |u| ≤ 10.
    let mut ctc = ComputedTorque::new(TwoInertias, DiscretePd::<2>::new(1e4, 0.0, T, 10.0));
    let tau = ctc
        .update(&measured([0.0, 0.0]), &reference([0.1, -0.1], [0.0, 0.0]))
        .unwrap();
    assert_relative_eq!(tau[0], 2.0 * 10.0 + 1.0, max_relative = 1e-14);
    assert_relative_eq!(tau[1], 0.5 * -10.0 - 1.0, max_relative = 1e-14);
    assert_eq!(ctc.law().last_realised, Vector2::new(10.0, -10.0));
    // The torque limit |τ| ≤ 5: the realised acceleration is M̂⁻¹(τ_sat − N̂) per joint.
    let mut ctc = ComputedTorque::new(TwoInertias, DiscretePd::<2>::new(1e4, 0.0, T, 1e6))
        .with_torque_limit(TorqueLimit::uniform(5.0).unwrap());
    let tau = ctc
        .update(&measured([0.0, 0.0]), &reference([0.1, -0.1], [0.0, 0.0]))
        .unwrap();
    assert_eq!(tau, Vector2::new(5.0, -5.0));
    // u ± 1e3 minus an excess of the same size: a few ulps of 1e3 remain.
    let realised = ctc.law().last_realised;
    assert_relative_eq!(realised[0], (5.0 - 1.0) / 2.0, epsilon = 1e3 * 1e-15);
    assert_relative_eq!(realised[1], (-5.0 + 1.0) / 0.5, epsilon = 1e3 * 1e-15);
}

#[test]
fn a_failed_step_leaves_the_law_unchanged() {
    let mut ctc = ComputedTorque::new(TwoInertias, DiscretePd::<2>::new(50.0, 0.2, T, 1e6));
    ctc.update(&measured([0.0, 0.0]), &reference([0.1, -0.2], [0.0, 0.0]))
        .unwrap();
    let before = ctc.law().clone();
    // The model refuses the state.
    assert!(matches!(
        ctc.update(&measured([2.0, 0.0]), &reference([0.1, -0.2], [0.0, 0.0])),
        Err(CtcError::Dynamics(_))
    ));
    // A non-finite reference.
    assert!(matches!(
        ctc.update(
            &measured([0.0, 0.0]),
            &reference([f64::NAN, 0.0], [0.0, 0.0])
        ),
        Err(CtcError::NonFiniteInput { .. })
    ));
    // A law output that overflows the torque.
    let mut wild = ComputedTorque::new(
        TwoInertias,
        DiscretePd::<2>::new(f64::MAX, 0.0, T, f64::INFINITY),
    );
    assert!(matches!(
        wild.update(&measured([0.0, 0.0]), &reference([0.9, 0.0], [0.0, 0.0])),
        Err(CtcError::NonFiniteTorque { joint: 1, .. })
    ));
    assert_eq!(wild.law().commits, 0);
    assert_eq!(ctc.law(), &before);
}
