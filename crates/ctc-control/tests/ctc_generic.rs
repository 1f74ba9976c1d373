//! The computed-torque law with models of our own: the trait serves other robots, and the law,
//! feed-forward switch, torque limit and errors behave as documented.
//!
//! Models: a decoupled N-DOF inertia-plus-constant-load model, and the textbook two-link planar
//! arm (coupled M(q), non-zero C(q, q̇), configuration-dependent gravity).
#![cfg(feature = "ctc")]

use approx::assert_relative_eq;
use ctc_control::controllers;
use ctc_control::delta_dynamics::{DynamicsError, DynamicsModel, DynamicsTerms};
use ctc_control::nalgebra::{SMatrix, SVector, Vector2};
use ctc_control::{
    AntiWindup, ComputedTorque, CtcError, DiscretePid, FeedForward, JointMeasurement, JointPids,
    JointReference, ParallelPid, TorqueLimit,
};

/// `diag(m) q̈ + load = τ`: a constant load makes `θ̈ = u` exact under a zero-order hold.
#[derive(Debug, Clone, Copy)]
struct Decoupled<const N: usize> {
    inertia: SVector<f64, N>,
    load: SVector<f64, N>,
}

impl<const N: usize> DynamicsModel<N> for Decoupled<N> {
    fn terms(
        &self,
        q: &SVector<f64, N>,
        _dq: &SVector<f64, N>,
    ) -> Result<DynamicsTerms<N>, DynamicsError> {
        if q.iter().any(|x| x.abs() > 10.0) {
            return Err(DynamicsError::InvalidParameter {
                name: "q",
                value: q.amax(),
                reason: "outside the model's range |q| <= 10",
            });
        }
        Ok(DynamicsTerms {
            mass: SMatrix::from_diagonal(&self.inertia),
            coriolis: SMatrix::zeros(),
            gravity: self.load,
        })
    }
}

/// The two-link planar arm (point masses at the link ends, links of length l1, l2, gravity g
/// along −y): Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, §7.4.
#[derive(Debug, Clone, Copy)]
struct PlanarArm {
    m1: f64,
    m2: f64,
    l1: f64,
    l2: f64,
    g: f64,
}

impl DynamicsModel<2> for PlanarArm {
    fn terms(
        &self,
        q: &Vector2<f64>,
        dq: &Vector2<f64>,
    ) -> Result<DynamicsTerms<2>, DynamicsError> {
        let (m1, m2, l1, l2, g) = (self.m1, self.m2, self.l1, self.l2, self.g);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c2;
        let m12 = m2 * l2 * l2 + m2 * l1 * l2 * c2;
        let m22 = m2 * l2 * l2;
        let h = m2 * l1 * l2 * s2;
        Ok(DynamicsTerms {
            mass: SMatrix::<f64, 2, 2>::new(m11, m12, m12, m22),
            coriolis: SMatrix::<f64, 2, 2>::new(-h * dq[1], -h * (dq[0] + dq[1]), h * dq[0], 0.0),
            gravity: Vector2::new(
                (m1 + m2) * g * l1 * q[0].cos() + m2 * g * l2 * (q[0] + q[1]).cos(),
                m2 * g * l2 * (q[0] + q[1]).cos(),
            ),
        })
    }
}

const ARM: PlanarArm = PlanarArm {
    m1: 1.2,
    m2: 0.8,
    l1: 0.5,
    l2: 0.4,
    g: 9.81,
};

fn pids<const N: usize>(gains: ParallelPid) -> JointPids<N> {
    JointPids::uniform(DiscretePid::new(gains, 1e-3).unwrap())
}

fn at_rest<const N: usize>(q: SVector<f64, N>) -> JointReference<N> {
    JointReference {
        position: q,
        velocity: SVector::zeros(),
        acceleration: SVector::zeros(),
    }
}

#[test]
fn law_is_eq18_on_a_coupled_arm() {
    // τ = M(q) (ff + c) + C(q, q̇) q̇ + N(q), with c from twin PIDs stepped on the same errors.
    for ff in [FeedForward::None, FeedForward::DesiredAcceleration] {
        let gains = controllers::angel_viola_2018();
        let mut ctc = ComputedTorque::new(ARM, pids::<2>(gains)).with_feed_forward(ff);
        let mut twin = pids::<2>(gains);
        for k in 0..50 {
            let t = k as f64 * 1e-3;
            let q = Vector2::new(0.3 + 0.2 * t, -0.7 + 0.1 * (5.0 * t).sin());
            let dq = Vector2::new(0.2, 0.5 * (5.0 * t).cos());
            let reference = JointReference {
                position: q + Vector2::new(1e-3 * (3.0 * t).cos(), -2e-3),
                velocity: dq,
                acceleration: Vector2::new(1.5, -0.4),
            };
            let tau = ctc
                .update(
                    &JointMeasurement {
                        position: q,
                        velocity: dq,
                    },
                    &reference,
                )
                .unwrap();
            let c = twin.update(&(reference.position - q)).unwrap();
            let terms = ARM.terms(&q, &dq).unwrap();
            let u = match ff {
                FeedForward::None => c,
                FeedForward::DesiredAcceleration => c + reference.acceleration,
            };
            let expected = terms.mass * u + terms.coriolis * dq + terms.gravity;
            assert_relative_eq!(tau, expected, max_relative = 1e-12);
        }
    }
}

/// Runs the loop `steps` samples on plant `Decoupled` (same as the model unless `plant` differs)
/// with exact zero-order-hold integration, from the reference's initial state; returns max |e|.
fn run_decoupled<const N: usize>(
    model: Decoupled<N>,
    plant: Decoupled<N>,
    ff: FeedForward,
    reference: impl Fn(f64) -> JointReference<N>,
    steps: usize,
) -> (f64, SVector<f64, N>) {
    let t = 1e-3;
    let mut ctc = ComputedTorque::new(model, pids::<N>(controllers::angel_viola_2018()))
        .with_feed_forward(ff);
    let r0 = reference(0.0);
    let (mut q, mut dq) = (r0.position, r0.velocity);
    let mut max_error: f64 = 0.0;
    let mut e = SVector::zeros();
    for k in 0..steps {
        let r = reference(k as f64 * t);
        e = r.position - q;
        max_error = max_error.max(e.amax());
        let tau = ctc
            .update(
                &JointMeasurement {
                    position: q,
                    velocity: dq,
                },
                &r,
            )
            .unwrap();
        let ddq = plant.forward_dynamics(&q, &dq, &tau).unwrap();
        q += dq * t + ddq * (0.5 * t * t);
        dq += ddq * t;
    }
    (max_error, e)
}

#[test]
fn feed_forward_with_exact_model_tracks_exactly() {
    // PAPER-NOTES point 10: with an exact model and θ̈d fed forward the error stays zero
    // (here exactly, since θ̈d is constant and the hold is exact); without it, it does not.
    let model = Decoupled::<5> {
        inertia: SVector::from([0.08, 0.1, 0.5, 1.0, 2.0]),
        load: SVector::from([-2.2, 1.0, 0.0, 3.0, -0.5]),
    };
    let a = SVector::<f64, 5>::from([2.0, -1.0, 0.5, 3.0, -4.0]);
    let v0 = SVector::<f64, 5>::from([0.1, 0.0, -0.2, 0.3, 0.0]);
    let reference = |t: f64| JointReference {
        position: v0 * t + a * (0.5 * t * t),
        velocity: v0 + a * t,
        acceleration: a,
    };
    let (with_ff, _) = run_decoupled(
        model,
        model,
        FeedForward::DesiredAcceleration,
        reference,
        2000,
    );
    let (without, _) = run_decoupled(model, model, FeedForward::None, reference, 2000);
    assert!(with_ff < 1e-12, "with feed-forward: {with_ff}");
    // Without it the loop must build up the acceleration through the error: for a PID on 1/s²
    // the peak error to a parabola is of order a/Kp.
    assert!(
        without > 0.5 * 4.0 / 583.42,
        "without feed-forward: {without}"
    );
}

#[test]
fn loop_converges_with_a_mismatched_plant() {
    // The controller's model is 30 % light and ignores part of the load; the integrator removes
    // the static error (a step of 0.1 rad on each joint).
    let model = Decoupled::<3> {
        inertia: SVector::from([0.08, 0.08, 0.08]),
        load: SVector::from([-2.0, -2.0, -2.0]),
    };
    let plant = Decoupled::<3> {
        inertia: model.inertia * 1.3,
        load: SVector::from([-2.5, -1.5, -2.2]),
    };
    let reference = |t: f64| {
        at_rest(if t > 0.0 {
            SVector::repeat(0.1)
        } else {
            SVector::zeros()
        })
    };
    let (_, e_end) = run_decoupled(model, plant, FeedForward::None, reference, 8000);
    assert!(e_end.amax() < 1e-6, "final error {e_end}");
}

#[test]
fn torque_limit_holds_and_windup_is_bounded() {
    let model = Decoupled::<2> {
        inertia: SVector::from([0.1, 0.2]),
        load: SVector::from([1.0, -1.0]),
    };
    let limit = TorqueLimit::new(SVector::from([2.0, 3.0])).unwrap();
    let measured = JointMeasurement {
        position: SVector::zeros(),
        velocity: SVector::zeros(),
    };
    let reference = at_rest(SVector::from([0.5, -0.5]));
    let integrators = |anti_windup, steps: usize| {
        let pid = DiscretePid::new(controllers::angel_viola_2018(), 1e-3)
            .unwrap()
            .with_anti_windup(anti_windup)
            .unwrap();
        let mut ctc =
            ComputedTorque::new(model, JointPids::<2>::uniform(pid)).with_torque_limit(limit);
        let mut tau = SVector::zeros();
        for _ in 0..steps {
            tau = ctc.update(&measured, &reference).unwrap();
            assert!(tau[0].abs() <= 2.0 && tau[1].abs() <= 3.0, "{tau}");
        }
        // The error stays large (the plant is held): both joints end at their limits. (During
        // the derivative kick of the first samples, back-calculation pulls the integrator down
        // and the output may briefly leave the limit.)
        assert_relative_eq!(tau[0], 2.0);
        assert_relative_eq!(tau[1], -3.0);
        ctc.law().pids().map(|p| p.integrator())
    };
    let none_short = integrators(AntiWindup::None, 1000);
    let none_long = integrators(AntiWindup::None, 10_000);
    assert!(none_long[0] > 9.0 * none_short[0] && none_long[0] > 1e4);
    // Conditional integration: frozen, the same after 1000 and 10 000 steps.
    let short = integrators(AntiWindup::ConditionalIntegration, 1000);
    let long = integrators(AntiWindup::ConditionalIntegration, 10_000);
    assert_eq!(short.map(f64::to_bits), long.map(f64::to_bits));
    assert!(long[0].abs() < 10.0 && long[1].abs() < 10.0, "{long:?}");
    // Back-calculation: converges to its fixed point (see the PID unit tests), where the
    // realised output is the acceleration the clamped torque gives, c' = (τ_lim − load)/m.
    let tt = 0.05;
    let long = integrators(AntiWindup::BackCalculation { tracking_time: tt }, 10_000);
    let g = controllers::angel_viola_2018();
    for (j, (tau_lim, e)) in [(2.0, 0.5), (-3.0, -0.5)].into_iter().enumerate() {
        let realised = (tau_lim - model.load[j]) / model.inertia[j];
        let expected =
            realised + g.ki() * tt * e - (g.kp() - g.ki() * g.tf()) * e - g.ki() * 1e-3 * e;
        assert_relative_eq!(long[j], expected, max_relative = 1e-9);
    }
}

#[test]
fn saturation_is_mapped_back_through_the_inertia() {
    // One saturated step on the coupled arm from rest, back-calculation with Tt = T: the
    // integrator is corrected by the whole excess, c − c', where the realised c' is what the
    // (exact) model accelerates under the clamped torque: c' = M⁻¹(τ_sat − C q̇ − N).
    let gains = controllers::angel_viola_2018();
    let pid = DiscretePid::new(gains, 1e-3)
        .unwrap()
        .with_anti_windup(AntiWindup::BackCalculation {
            tracking_time: 1e-3,
        })
        .unwrap();
    let limit = TorqueLimit::uniform(5.0).unwrap();
    let mut ctc = ComputedTorque::new(ARM, JointPids::<2>::uniform(pid)).with_torque_limit(limit);
    let q = Vector2::new(0.4, -0.9);
    let dq = Vector2::new(0.3, -0.2);
    let e = Vector2::new(0.05, 0.02);
    let tau = ctc
        .update(
            &JointMeasurement {
                position: q,
                velocity: dq,
            },
            &at_rest(q + e),
        )
        .unwrap();
    assert_relative_eq!(tau[0].abs(), 5.0);
    let realised = ARM.forward_dynamics(&q, &dq, &tau).unwrap();
    let n0 = pid.z_transfer_function().numerator[0];
    for j in 0..2 {
        let computed = n0 * e[j];
        let proposal_integrator = gains.ki() * 1e-3 / 2.0 * e[j];
        let expected = proposal_integrator - (computed - realised[j]);
        assert_relative_eq!(
            ctc.law().pids()[j].integrator(),
            expected,
            max_relative = 1e-9
        );
    }
}

#[test]
fn bad_inputs_are_named_errors_and_leave_state() {
    let mut ctc = ComputedTorque::new(ARM, pids::<2>(controllers::angel_viola_2018()));
    let good_m = JointMeasurement {
        position: Vector2::new(0.1, 0.2),
        velocity: Vector2::zeros(),
    };
    let good_r = at_rest(Vector2::new(0.11, 0.19));
    ctc.update(&good_m, &good_r).unwrap();
    let before = ctc.law().clone();

    let mut m = good_m;
    m.velocity[1] = f64::NAN;
    // Joints are numbered from 1, as in the paper's tables: the second joint is joint 2.
    match ctc.update(&m, &good_r) {
        Err(
            e @ CtcError::NonFiniteInput {
                quantity: "measured velocity",
                joint: 2,
                ..
            },
        ) => assert_eq!(
            e.to_string(),
            "non-finite input `measured velocity` at joint 2: NaN"
        ),
        other => panic!("{other:?}"),
    }
    type Spoil = fn(&mut JointReference<2>);
    let cases: [(Spoil, &str); 3] = [
        (|r| r.position[0] = f64::INFINITY, "reference position"),
        (|r| r.velocity[1] = f64::NAN, "reference velocity"),
        (
            |r| r.acceleration[0] = f64::NEG_INFINITY,
            "reference acceleration",
        ),
    ];
    for (spoil, name) in cases {
        let mut r = good_r;
        spoil(&mut r);
        match ctc.update(&good_m, &r) {
            Err(CtcError::NonFiniteInput { quantity, .. }) => assert_eq!(quantity, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let mut m = good_m;
    m.position[0] = f64::NAN;
    assert!(matches!(
        ctc.update(&m, &good_r),
        Err(CtcError::NonFiniteInput {
            quantity: "measured position",
            joint: 1,
            ..
        })
    ));
    assert_eq!(ctc.law(), &before);

    // A model failure is passed on, and also leaves the state.
    let model = Decoupled::<2> {
        inertia: SVector::from([1.0, 1.0]),
        load: SVector::zeros(),
    };
    let mut ctc = ComputedTorque::new(model, pids::<2>(controllers::angel_viola_2018()));
    ctc.update(
        &JointMeasurement {
            position: SVector::zeros(),
            velocity: SVector::zeros(),
        },
        &at_rest(SVector::repeat(0.1)),
    )
    .unwrap();
    let before = ctc.law().clone();
    let far = JointMeasurement {
        position: SVector::from([20.0, 0.0]),
        velocity: SVector::zeros(),
    };
    assert!(matches!(
        ctc.update(&far, &at_rest(SVector::zeros())),
        Err(CtcError::Dynamics(DynamicsError::InvalidParameter {
            name: "q",
            ..
        }))
    ));
    assert_eq!(ctc.law(), &before);

    // A model whose terms overflow gives a named torque error, not a NaN torque.
    let huge = Decoupled::<2> {
        inertia: SVector::from([1e308, 1.0]),
        load: SVector::zeros(),
    };
    let mut ctc = ComputedTorque::new(huge, pids::<2>(controllers::angel_viola_2018()));
    assert!(matches!(
        ctc.update(&good_m, &good_r),
        Err(CtcError::NonFiniteTorque { joint: 1, .. })
    ));

    for bad in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            TorqueLimit::<2>::new(SVector::from([1.0, bad])),
            Err(CtcError::InvalidParameter {
                name: "torque_limit",
                ..
            })
        ));
    }
}

#[test]
fn reset_clears_every_joint() {
    let mut ctc = ComputedTorque::new(ARM, pids::<2>(controllers::angel_viola_2018()));
    let m = JointMeasurement {
        position: Vector2::new(0.1, 0.2),
        velocity: Vector2::zeros(),
    };
    let first = ctc.update(&m, &at_rest(Vector2::new(0.2, 0.3))).unwrap();
    for _ in 0..20 {
        ctc.update(&m, &at_rest(Vector2::new(0.0, 0.5))).unwrap();
    }
    ctc.reset();
    let again = ctc.update(&m, &at_rest(Vector2::new(0.2, 0.3))).unwrap();
    assert_eq!(first.map(f64::to_bits), again.map(f64::to_bits));
}

#[test]
fn saturation_with_an_indefinite_model_inertia_is_an_error() {
    // The realised acceleration needs M̂⁻¹; a model with an indefinite M̂ cannot give it.
    let model = Decoupled::<2> {
        inertia: SVector::from([-1.0, 1.0]),
        load: SVector::zeros(),
    };
    let mut ctc = ComputedTorque::new(model, pids::<2>(controllers::angel_viola_2018()))
        .with_torque_limit(TorqueLimit::uniform(1.0).unwrap());
    let m = JointMeasurement {
        position: SVector::zeros(),
        velocity: SVector::zeros(),
    };
    let before = ctc.law().clone();
    assert!(matches!(
        ctc.update(&m, &at_rest(SVector::repeat(0.1))),
        Err(CtcError::InertiaNotPositiveDefinite)
    ));
    assert_eq!(ctc.law(), &before);
    // Unsaturated, the law itself does not need the inverse.
    assert!(ctc.update(&m, &at_rest(SVector::repeat(1e-6))).is_ok());
}
