//! A run allocates nothing per step, for any plant, law and inputs: without a time series it
//! allocates nothing at all, and with one it allocates the row buffer once, whatever the number of
//! steps. Here, with and without the plant effects (friction, encoder, rate limit, delay, joint
//! limits): a 2-joint decoupled plant under computed torque with a PID per joint, with seeded
//! noise, a disturbance and RK4 substeps.

use std::alloc::System;

use robot_sim::ctc_control::{ComputedTorque, DiscretePid, JointPids, ParallelPid};
use robot_sim::delta_dynamics::{DynamicsError, DynamicsModel, DynamicsTerms};
use robot_sim::nalgebra::{Matrix2, Vector2};
use robot_sim::{
    BacklashDrive, DigitalLaw, EncoderQuantisation, FrictionPlant, GearBacklash, JointFriction,
    LoopEffects, ModelPlant, NoTaskSpace, ReferencePoint, ReferenceTrack, Simulation,
    SinusoidalDisturbance, StribeckFriction, TorqueRateLimit, UniformNoise,
};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// `diag(2, 1) q̈ + (0, 9.81) = τ`.
#[derive(Debug, Clone, Copy)]
struct Axes;

impl DynamicsModel<2> for Axes {
    fn terms(&self, _: &Vector2<f64>, _: &Vector2<f64>) -> Result<DynamicsTerms<2>, DynamicsError> {
        Ok(DynamicsTerms {
            mass: Matrix2::new(2.0, 0.0, 0.0, 1.0),
            coriolis: Matrix2::zeros(),
            gravity: Vector2::new(0.0, 9.81),
        })
    }
}

#[test]
fn runs_allocate_nothing_per_step() {
    // The counter works.
    let probe = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(probe.change().allocations >= 1 && v.len() == 16);

    let count = |steps: usize, record: bool, effects: bool| {
        let points: Vec<_> = (0..steps)
            .map(|k| ReferencePoint {
                time: k as f64 * 1e-3,
                theta: Vector2::new((k as f64 * 1e-3).sin(), 0.0),
                theta_dot: Vector2::zeros(),
                theta_ddot: Vector2::zeros(),
                position: robot_sim::nalgebra::SVector::<f64, 0>::zeros(),
            })
            .collect();
        let reference = ReferenceTrack::new(1000.0, points).unwrap();
        let pid =
            DiscretePid::new(ParallelPid::new(400.0, 100.0, 40.0, 0.004).unwrap(), 1e-3).unwrap();
        let ctc = ComputedTorque::new(Axes, JointPids::<2>::uniform(pid));
        // The plant effects: friction, backlash, encoder, rate limit, delay, joint limits.
        let loop_effects = LoopEffects {
            encoder: effects.then(|| EncoderQuantisation::new(4096).unwrap()),
            rate_limit: effects.then(|| TorqueRateLimit::uniform(1e3).unwrap()),
            delay: effects,
        };
        let mut law = DigitalLaw::new(ctc, loop_effects, 1e-3).unwrap();
        let friction = effects.then(|| JointFriction::uniform(StribeckFriction::ASSUMED_SERVO));
        let disturbance =
            SinusoidalDisturbance::new(Vector2::new(0.5, 0.5), Vector2::new(10.0, 15.0), 0.2, 0.8)
                .unwrap();
        let plant = FrictionPlant::new(ModelPlant::new(Axes, NoTaskSpace), friction);
        let mut sim = Simulation::new(plant, &reference)
            .with_noise(Some(UniformNoise::<2>::new(1e-3, 1).unwrap()))
            .with_disturbance(disturbance)
            .with_substeps(2)
            .unwrap()
            .with_series(record)
            .with_backlash(
                effects
                    .then(|| BacklashDrive::uniform(GearBacklash::ASSUMED_GEARHEAD, 0.5).unwrap()),
            )
            .with_joint_limits(Vector2::repeat(-2.0), Vector2::repeat(2.0))
            .unwrap();
        let region = Region::new(GLOBAL);
        let run = sim.run(&mut law).unwrap();
        let change = region.change();
        assert_eq!(run.metrics.samples, steps);
        drop(run);
        (change.allocations, change.reallocations)
    };
    for effects in [false, true] {
        assert_eq!(count(100, false, effects), (0, 0));
        assert_eq!(count(1000, false, effects), (0, 0));
        // Recording: one buffer of rows reserved up front, never grown.
        assert_eq!(count(100, true, effects), (1, 0));
        assert_eq!(count(1000, true, effects), (1, 0));
    }
}
