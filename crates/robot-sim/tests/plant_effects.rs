//! The plant effects against independent truths, on small robots:
//!
//! * friction only dissipates: a pendulum released without torque loses energy monotonically (up
//!   to the RK4 error), and the energy lost equals `∫ τf(q̇)·q̇ dt`; without friction it keeps it;
//! * every effect off gives the run without wrappers bit for bit (noise included);
//! * the encoder error of every measurement the law sees is at most half a count;
//! * the computation delay shifts the applied torque by exactly one period;
//! * the rate limit bounds the torque change per period, and the computed-torque law's anti-windup
//!   still keeps its integrator from winding up while the torque saturates;
//! * with gear backlash the law measures the motor: at rest under gravity the link hangs the
//!   half play plus the gear's deflection below the measured motor angle;
//! * a joint leaving its limits stops the run with the time, the joint, its angle and the limit.

use robot_sim::ctc_control::{
    AntiWindup, ComputedTorque, DiscretePid, JointMeasurement, JointPids, JointReference,
    ParallelPid, TorqueLimit,
};
use robot_sim::delta_dynamics::{DynamicsError, DynamicsModel, DynamicsTerms};
use robot_sim::nalgebra::{Matrix2, SMatrix, SVector, Vector1, Vector2};
use robot_sim::{
    BacklashDrive, ControlLaw, DigitalLaw, EncoderQuantisation, FrictionPlant, GearBacklash,
    JointFriction, LoopEffects, ModelPlant, NoTaskSpace, ReferencePoint, ReferenceTrack, SimError,
    Simulation, StribeckFriction, TorqueRateLimit, UniformNoise,
};

const RATE: f64 = 1000.0;
const T: f64 = 1.0 / RATE;

/// `ml²θ̈ + mgl sin θ = τ`.
#[derive(Debug, Clone, Copy)]
struct Pendulum {
    m: f64,
    l: f64,
    g: f64,
}

impl DynamicsModel<1> for Pendulum {
    fn terms(&self, q: &Vector1<f64>, _: &Vector1<f64>) -> Result<DynamicsTerms<1>, DynamicsError> {
        Ok(DynamicsTerms {
            mass: SMatrix::from_element(self.m * self.l * self.l),
            coriolis: SMatrix::zeros(),
            gravity: Vector1::new(self.m * self.g * self.l * q[0].sin()),
        })
    }
}

const PENDULUM: Pendulum = Pendulum {
    m: 1.0,
    l: 0.5,
    g: 9.81,
};

impl Pendulum {
    fn energy(&self, q: f64, v: f64) -> f64 {
        0.5 * self.m * self.l * self.l * v * v + self.m * self.g * self.l * (1.0 - q.cos())
    }
}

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

/// A constant reference `q0` over `[0, duration]` s (the plant starts at rest there).
fn constant<const N: usize>(q0: SVector<f64, N>, duration: f64) -> ReferenceTrack<N, 0> {
    let n = (duration * RATE).round() as usize;
    let points: Vec<_> = (0..=n)
        .map(|k| ReferencePoint {
            time: k as f64 * T,
            theta: q0,
            theta_dot: SVector::zeros(),
            theta_ddot: SVector::zeros(),
            position: SVector::<f64, 0>::zeros(),
        })
        .collect();
    ReferenceTrack::new(RATE, points).unwrap()
}

/// `qd = A sin(ωt)` per joint over [0, 2] s.
fn swing() -> ReferenceTrack<2, 0> {
    let points: Vec<_> = (0..=2000)
        .map(|k| {
            let t = f64::from(k) * T;
            ReferencePoint {
                time: t,
                theta: Vector2::new(0.3 * (3.0 * t).sin(), -0.2 * (5.0 * t).sin()),
                theta_dot: Vector2::new(0.9 * (3.0 * t).cos(), -(5.0 * t).cos()),
                theta_ddot: Vector2::new(-2.7 * (3.0 * t).sin(), 5.0 * (5.0 * t).sin()),
                position: SVector::<f64, 0>::zeros(),
            }
        })
        .collect();
    ReferenceTrack::new(RATE, points).unwrap()
}

/// Zero torque; records the measured (true, without noise) state of every tick.
#[derive(Debug, Default)]
struct Recorder<const N: usize> {
    states: Vec<(SVector<f64, N>, SVector<f64, N>)>,
}

impl<const N: usize> ControlLaw<N> for Recorder<N> {
    type Error = std::convert::Infallible;
    fn reset(&mut self) {
        self.states.clear();
    }
    fn torque(
        &mut self,
        m: &JointMeasurement<N>,
        _: &JointReference<N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        self.states.push((m.position, m.velocity));
        Ok(SVector::zeros())
    }
}

fn pid() -> DiscretePid {
    DiscretePid::new(ParallelPid::new(400.0, 100.0, 40.0, 0.004).unwrap(), T).unwrap()
}

#[test]
fn friction_only_dissipates_and_the_loss_is_the_friction_work() {
    let reference = constant(Vector1::new(1.2), 4.0);
    let friction = JointFriction::uniform(StribeckFriction::ASSUMED_SERVO);
    let run = |friction: Option<JointFriction<1>>| {
        let plant = FrictionPlant::new(ModelPlant::new(PENDULUM, NoTaskSpace), friction);
        let mut law = Recorder::<1>::default();
        Simulation::new(plant, &reference)
            .with_substeps(4)
            .unwrap()
            .run(&mut law)
            .unwrap();
        law.states
    };
    let energy = |s: &(Vector1<f64>, Vector1<f64>)| PENDULUM.energy(s.0[0], s.1[0]);

    // Without friction the energy is conserved to RK4 accuracy.
    let free = run(None);
    let e0 = energy(&free[0]);
    assert!(free.iter().all(|s| (energy(s) - e0).abs() < 1e-9 * e0));

    let states = run(Some(friction));
    assert_eq!(states.len(), 4001);
    let mut work = 0.0; // ∫ τf·q̇ dt, trapezoid over the ticks
    let power = |s: &(Vector1<f64>, Vector1<f64>)| friction.torque(&s.1).dot(&s.1);
    for w in states.windows(2) {
        // Non-increasing up to the integration error.
        assert!(energy(&w[1]) <= energy(&w[0]) + 1e-10 * e0);
        work += 0.5 * T * (power(&w[0]) + power(&w[1]));
    }
    let lost = e0 - energy(&states[4000]);
    assert!(lost > 0.5 * e0, "friction removed only {lost} J of {e0} J");
    assert!(
        (lost - work).abs() < 1e-4 * lost,
        "energy lost {lost} J, friction work {work} J"
    );
}

#[test]
fn every_effect_off_is_the_plain_run_bit_for_bit() {
    let reference = swing();
    let run = |wrapped: bool| {
        let mut law = ComputedTorque::new(Axes, JointPids::<2>::uniform(pid()));
        let noise = Some(UniformNoise::<2>::new(1e-3, 7).unwrap());
        if wrapped {
            let plant = FrictionPlant::new(ModelPlant::new(Axes, NoTaskSpace), None);
            let mut law = DigitalLaw::new(&mut law, LoopEffects::default(), T).unwrap();
            Simulation::new(plant, &reference)
                .with_noise(noise)
                .with_backlash(None)
                .with_series(true)
                .run(&mut law)
                .unwrap()
        } else {
            Simulation::new(ModelPlant::new(Axes, NoTaskSpace), &reference)
                .with_noise(noise)
                .with_series(true)
                .run(&mut law)
                .unwrap()
        }
    };
    let (plain, wrapped) = (run(false), run(true));
    assert_eq!(plain.metrics, wrapped.metrics);
    let bits = |r: &robot_sim::SimulationResult<2, 0>| -> Vec<u64> {
        r.series
            .as_ref()
            .unwrap()
            .rows()
            .iter()
            .flat_map(|row| row.theta.iter().chain(row.torque.iter()).copied())
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&plain), bits(&wrapped));
}

/// Records what the law measured, then a PD torque.
#[derive(Debug, Default)]
struct MeasuringPd {
    measured: Vec<f64>,
}

impl ControlLaw<1> for MeasuringPd {
    type Error = std::convert::Infallible;
    fn reset(&mut self) {
        self.measured.clear();
    }
    fn torque(
        &mut self,
        m: &JointMeasurement<1>,
        r: &JointReference<1>,
    ) -> Result<Vector1<f64>, Self::Error> {
        self.measured.push(m.position[0]);
        Ok((r.position - m.position) * 20.0 - m.velocity * 2.0
            + Vector1::new(PENDULUM.m * PENDULUM.g * PENDULUM.l * r.position[0].sin()))
    }
}

fn pendulum_swing() -> ReferenceTrack<1, 0> {
    let points: Vec<_> = (0..=2000)
        .map(|k| {
            let t = f64::from(k) * T;
            ReferencePoint {
                time: t,
                theta: Vector1::new(0.4 * (2.0 * t).sin()),
                theta_dot: Vector1::new(0.8 * (2.0 * t).cos()),
                theta_ddot: Vector1::new(-1.6 * (2.0 * t).sin()),
                position: SVector::<f64, 0>::zeros(),
            }
        })
        .collect();
    ReferenceTrack::new(RATE, points).unwrap()
}

#[test]
fn encoder_error_is_at_most_half_a_count() {
    let reference = pendulum_swing();
    let encoder = EncoderQuantisation::new(1024).unwrap();
    let effects = LoopEffects {
        encoder: Some(encoder),
        ..LoopEffects::default()
    };
    let mut law = DigitalLaw::new(MeasuringPd::default(), effects, T).unwrap();
    let run = Simulation::new(ModelPlant::new(PENDULUM, NoTaskSpace), &reference)
        .with_series(true)
        .run(&mut law)
        .unwrap();
    let rows = run.series.unwrap();
    let measured = &law.law().measured;
    assert_eq!(measured.len(), rows.len());
    let half = 0.5 * encoder.resolution();
    let mut worst: f64 = 0.0;
    for (m, row) in measured.iter().zip(rows.rows()) {
        worst = worst.max((m - row.theta[0]).abs());
    }
    assert!(worst <= half * (1.0 + 1e-12), "{worst} > {half}");
    // The error is really there: a coarse encoder is off by a good fraction of a count.
    assert!(worst > 0.5 * half);
}

/// An open-loop law: τ = (2 qd, −qd); its torques do not depend on the plant.
struct OpenLoop;
impl ControlLaw<2> for OpenLoop {
    type Error = std::convert::Infallible;
    fn reset(&mut self) {}
    fn torque(
        &mut self,
        _: &JointMeasurement<2>,
        r: &JointReference<2>,
    ) -> Result<Vector2<f64>, Self::Error> {
        Ok(Vector2::new(2.0 * r.position[0], -r.position[1] + 9.81))
    }
}

fn torques(
    reference: &ReferenceTrack<2, 0>,
    law: &mut impl ControlLaw<2>,
    plant: FrictionPlant<ModelPlant<Axes, NoTaskSpace>, 2>,
) -> Vec<Vector2<f64>> {
    let run = Simulation::new(plant, reference)
        .with_series(true)
        .run(law)
        .unwrap();
    run.series
        .unwrap()
        .rows()
        .iter()
        .map(|r| r.torque)
        .collect()
}

#[test]
fn the_delay_shifts_the_torque_by_one_period() {
    let reference = swing();
    let plant = FrictionPlant::new(ModelPlant::new(Axes, NoTaskSpace), None);
    let now = torques(&reference, &mut OpenLoop, plant);
    let delayed = LoopEffects {
        delay: true,
        ..LoopEffects::default()
    };
    let mut law = DigitalLaw::new(OpenLoop, delayed, T).unwrap();
    let late = torques(&reference, &mut law, plant);
    assert_eq!(late[0], Vector2::zeros());
    for k in 1..now.len() {
        assert_eq!(late[k], now[k - 1], "tick {k}");
    }
    // A reset clears the pending torque: a second run is the same.
    assert_eq!(torques(&reference, &mut law, plant), late);

    // In a closed loop (PID on the plant with friction) the delay changes the motion.
    let friction = Some(JointFriction::uniform(StribeckFriction::ASSUMED_SERVO));
    let plant = FrictionPlant::new(ModelPlant::new(Axes, NoTaskSpace), friction);
    let mut ctc = ComputedTorque::new(Axes, JointPids::<2>::uniform(pid()));
    let now = torques(&reference, &mut ctc, plant);
    let mut late = DigitalLaw::new(&mut ctc, delayed, T).unwrap();
    let late = torques(&reference, &mut late, plant);
    assert_ne!(late[1..], now[..now.len() - 1]);
}

#[test]
fn rate_limit_bounds_the_slew_and_anti_windup_keeps_working() {
    // A 0.3 rad step on both axes from rest: the PID asks for a large torque at once; the run
    // ends 40 ms later, while the torque is still saturated.
    let reference = constant(Vector2::new(0.3, 0.3), 0.04);
    let start = ReferencePoint {
        theta: Vector2::zeros(),
        ..reference.points()[0]
    };
    let points: Vec<_> = std::iter::once(start)
        .chain(reference.points()[1..].iter().copied())
        .collect();
    let reference = ReferenceTrack::new(RATE, points).unwrap();
    let plant = FrictionPlant::new(ModelPlant::new(Axes, NoTaskSpace), None);
    let rate = 2000.0; // N·m/s: 2 N·m per period
    let limit = TorqueLimit::uniform(25.0).unwrap();
    let effects = LoopEffects {
        rate_limit: Some(TorqueRateLimit::uniform(rate).unwrap()),
        ..LoopEffects::default()
    };
    let run = |anti_windup: AntiWindup, effects: LoopEffects<2>| {
        let pid = pid().with_anti_windup(anti_windup).unwrap();
        let ctc = ComputedTorque::new(Axes, JointPids::<2>::uniform(pid)).with_torque_limit(limit);
        let mut law = DigitalLaw::new(ctc, effects, T).unwrap();
        let tau = torques(&reference, &mut law, plant);
        let integrator = law.law().law().pids()[0].integrator();
        (tau, integrator)
    };

    let (free, _) = run(AntiWindup::default(), LoopEffects::default());
    let slew = |tau: &[Vector2<f64>]| {
        tau.windows(2)
            .map(|w| (w[1] - w[0]).amax())
            .fold(0.0, f64::max)
    };
    assert!(slew(&free) > 2.0 * rate * T, "the step is not rate-limited");

    let (limited, kept) = run(AntiWindup::default(), effects);
    assert!(slew(&limited) <= rate * T * (1.0 + 1e-12));
    // The torque saturates for a while, and the integrator stays far below the one that winds up.
    assert!(
        limited
            .iter()
            .filter(|t| t[0].to_bits() == 25.0_f64.to_bits())
            .count()
            > 10
    );
    let (_, wound) = run(AntiWindup::None, effects);
    assert!(kept.abs() < 0.2 * wound.abs(), "{kept} vs {wound}");
}

#[test]
fn leaving_a_joint_limit_stops_the_run() {
    // Without torque the z axis falls under gravity: z = −g t²/2 reaches −0.1 m at t ≈ 0.143 s.
    let reference = constant(Vector2::zeros(), 1.0);
    let plant = ModelPlant::new(Axes, NoTaskSpace);
    let sim = Simulation::new(plant, &reference)
        .with_joint_limits(Vector2::new(-1.0, -0.1), Vector2::new(1.0, 0.1))
        .unwrap();
    let mut law = Recorder::<2>::default();
    match sim.clone().run(&mut law) {
        Err(SimError::JointLimit {
            time,
            joint,
            angle,
            min,
            max,
        }) => {
            let t_hit = (2.0 * 0.1 / 9.81_f64).sqrt();
            assert!(time >= t_hit && time < t_hit + T, "{time}");
            assert_eq!(joint, 2);
            assert!(angle < -0.1 && angle > -0.1 - 9.81 * t_hit * T * 1.01);
            assert_eq!((min, max), (-0.1, 0.1));
        }
        other => panic!("{other:?}"),
    }
    // Open limits let it fall; bad limits are refused.
    let short = constant(Vector2::zeros(), 0.5);
    let open = Simulation::new(plant, &short)
        .with_joint_limits(Vector2::repeat(f64::NEG_INFINITY), Vector2::repeat(0.1))
        .unwrap();
    assert!(open.clone().run(&mut law).is_ok());
    assert!(
        open.clone()
            .with_joint_limits(Vector2::repeat(0.2), Vector2::repeat(0.1))
            .is_err()
    );
    assert!(
        open.with_joint_limits(Vector2::new(f64::NAN, 0.0), Vector2::repeat(0.1))
            .is_err()
    );
    // A start outside the limits is refused at t = 0.
    let mut outside = Simulation::new(plant, &reference)
        .with_joint_limits(Vector2::repeat(0.05), Vector2::repeat(0.1))
        .unwrap();
    assert!(matches!(
        outside.run(&mut law),
        Err(SimError::JointLimit { time, joint: 1, .. }) if time == 0.0
    ));
}

#[test]
fn with_backlash_the_law_measures_the_motor_and_the_link_hangs_behind() {
    let q0 = 0.4;
    let reference = constant(Vector1::new(q0), 3.0);
    let gear = GearBacklash::new(0.4_f64.to_radians(), 700.0, 0.07).unwrap();
    // A motor inertia of the pendulum's order (0.25 kg·m²): the PD's rate gain, made for the
    // pendulum, keeps the free motor stable inside the gap at 1 kHz.
    let drive = BacklashDrive::uniform(gear, 0.05).unwrap();
    let mut law = MeasuringPd::default();
    let run = Simulation::new(ModelPlant::new(PENDULUM, NoTaskSpace), &reference)
        .with_substeps(4)
        .unwrap()
        .with_backlash(Some(drive))
        .with_series(true)
        .run(&mut law)
        .unwrap();
    let rows = run.series.unwrap();
    let last = rows.rows()[rows.len() - 1];
    let measured = law.measured[law.measured.len() - 1];
    // The motor settles at the reference (gravity fed forward at qd, which the PD then holds)...
    assert!((measured - q0).abs() < 2e-3, "motor at {measured}");
    // ... and the link hangs below it by the half play and the spring's deflection under the
    // gravity torque mgl·sin q.
    let expected =
        gear.half_width() + PENDULUM.m * PENDULUM.g * PENDULUM.l * last.theta[0].sin() / 700.0;
    let hang = measured - last.theta[0];
    assert!((hang - expected).abs() < 1e-4, "hang {hang} vs {expected}");
    // The rigid plant under the same law has no such offset.
    let mut rigid = MeasuringPd::default();
    let plain = Simulation::new(ModelPlant::new(PENDULUM, NoTaskSpace), &reference)
        .with_series(true)
        .run(&mut rigid)
        .unwrap();
    let r = plain.series.unwrap();
    assert!(r.rows()[r.len() - 1].joint_error[0].abs() < 1e-4);
}
