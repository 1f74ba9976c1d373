//! Gear backlash: each joint a two-inertia system, a motor coupled to the link through a gear
//! with play, the controller measuring the motor side.
//!
//! Per joint `i` (everything referred to the joint side of the gear):
//!
//! ```text
//! Jm θ̈m = τ + τd − τs                              (motor, commanded torque τ, disturbance τd)
//! M(q)q̈ + C(q, q̇)q̇ + N(q) = τs                    (link: the rigid-body plant, any `Plant`)
//! τs = k·D_α(θm − q) + c·(θ̇m − q̇)·[|θm − q| > α]   (shaft torque through the gear)
//! D_α(δ) = δ − α sgn δ for |δ| > α, 0 inside the gap
//! ```
//!
//! This is the *dead-zone model* of backlash (Nordin & Gutman, "Controlling mechanical systems with
//! backlash — a survey", Automatica 38(10), 2002, 1633–1649, section 2: the shaft torque of a
//! two-mass system with an elastic shaft and a dead zone of total width `2α`), with the shaft
//! damping acting only in contact, so that no torque crosses the open gap. Stiffness `k` and
//! damping `c` are those of the gear in contact; `Jm` is the motor (rotor + gear input) inertia.
//!
//! The engine integrates `(q, q̇, θm, θ̇m)` with the same classic RK4 as the rigid plant; the
//! controller sees `θm + noise` and `θ̇m` (the encoder sits on the motor shaft), the metrics and
//! the joint limits use the true link angles `q`. Without damping the total energy
//! `½ Jm θ̇m² + ½ q̇ᵀM(q)q̇ + V(q) + ½ k D_α(δ)²` is conserved (tested); `D_α` has kinks at the
//! gap's edges, where RK4 drops to a lower order for the one step that crosses it.
//!
//! The run starts with the motor at rest at the link angle (the gap centred): the load takes up
//! the play in the first milliseconds.

use ctc_control::JointMeasurement;
use delta_dynamics::DynamicsTerms;
use nalgebra::SVector;

use crate::SimError;
use crate::engine::plant_error;
use crate::inputs::TorqueDisturbance;
use crate::plant::Plant;

/// The gear of one joint: backlash (total play `2α`), contact stiffness `k` and damping `c`.
///
/// ```
/// use robot_sim::GearBacklash;
/// let g = GearBacklash::new(0.2_f64.to_radians(), 700.0, 0.07)?;
/// // Inside the play no torque is transmitted, at rest or not.
/// assert_eq!(g.shaft_torque(0.05_f64.to_radians(), 3.0), 0.0);
/// // In contact: spring beyond the gap's edge plus damping.
/// let alpha = g.half_width();
/// assert!((g.shaft_torque(alpha + 1e-3, 0.0) - 0.7).abs() < 1e-12);
/// assert!(GearBacklash::new(-1e-3, 700.0, 0.0).is_err());
/// # Ok::<(), robot_sim::SimError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearBacklash {
    half_width: f64,
    stiffness: f64,
    damping: f64,
}

impl GearBacklash {
    /// An assumption, not a measurement (the paper names "backlash of reduction gears" as the
    /// cause of its experimental errors but gives no gear data): total play `2α = 0.2°`
    /// (12 arcmin, the order of a standard-grade small planetary gearhead), contact stiffness
    /// `k = 700 N·m/rad`, damping `c = 0.5 N·m·s/rad` (about 10 % of critical, `2·0.1·√(k·Jm)`,
    /// for a motor-side inertia `Jm = 0.01 kg·m²` referred to the joint). With the Delta robot's
    /// upper-arm inertia `JL ≈ 0.03 kg·m²` on the link side the contact resonance is
    /// `√(k(1/Jm + 1/JL)) ≈ 300 rad/s`: `ωh ≈ 0.3` for the 1 ms RK4 step, well inside RK4's
    /// stability interval (`|ωh| < 2.8`). A stiffer gear or a smaller motor inertia raises the
    /// resonance: shorten the step with substeps.
    pub const ASSUMED_GEARHEAD: Self = Self {
        half_width: 0.1 * core::f64::consts::PI / 180.0,
        stiffness: 700.0,
        damping: 0.5,
    };

    /// Total play `width = 2α ≥ 0` (rad; 0 is an elastic gear without play), stiffness `k > 0`
    /// (N·m/rad), damping `c ≥ 0` (N·m·s/rad).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad one (`"backlash_width"`,
    /// `"gear_stiffness"`, `"gear_damping"`), NaN and infinities included.
    pub fn new(width: f64, stiffness: f64, damping: f64) -> Result<Self, SimError> {
        for (name, value) in [("backlash_width", width), ("gear_damping", damping)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SimError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite and >= 0",
                });
            }
        }
        SimError::check_positive("gear_stiffness", stiffness, "must be finite and > 0")?;
        Ok(Self {
            half_width: 0.5 * width,
            stiffness,
            damping,
        })
    }

    /// The same gear with another total play (rad).
    ///
    /// # Errors
    /// As [`GearBacklash::new`].
    pub fn with_width(self, width: f64) -> Result<Self, SimError> {
        Self::new(width, self.stiffness, self.damping)
    }

    /// Half the play, `α` (rad).
    #[must_use]
    pub fn half_width(&self) -> f64 {
        self.half_width
    }
    /// Total play `2α` (rad).
    #[must_use]
    pub fn width(&self) -> f64 {
        2.0 * self.half_width
    }
    /// `k` (N·m/rad).
    #[must_use]
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    /// `c` (N·m·s/rad).
    #[must_use]
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// `D_α(δ)`: the spring's deflection beyond the gap (0 inside it).
    #[inline]
    #[must_use]
    pub fn deflection(&self, delta: f64) -> f64 {
        if delta > self.half_width {
            delta - self.half_width
        } else if delta < -self.half_width {
            delta + self.half_width
        } else {
            0.0
        }
    }

    /// The torque the gear passes from motor to link at the angle difference `delta = θm − q`
    /// and rate difference `rate = θ̇m − q̇`.
    #[inline]
    #[must_use]
    pub fn shaft_torque(&self, delta: f64, rate: f64) -> f64 {
        let d = self.deflection(delta);
        if d == 0.0 {
            0.0
        } else {
            self.stiffness * d + self.damping * rate
        }
    }

    /// The spring's stored energy `½ k D_α(δ)²` (J).
    #[must_use]
    pub fn energy(&self, delta: f64) -> f64 {
        let d = self.deflection(delta);
        0.5 * self.stiffness * d * d
    }
}

/// A geared drive on every joint: one [`GearBacklash`] and one motor inertia per joint. Give it to
/// [`Simulation::with_backlash`](crate::Simulation::with_backlash); the plant is then the link
/// side only (take the motor inertia out of it, or it is counted twice).
///
/// ```
/// use robot_sim::{BacklashDrive, GearBacklash};
/// use robot_sim::nalgebra::Vector3;
/// let drive = BacklashDrive::<3>::uniform(GearBacklash::ASSUMED_GEARHEAD, 1.8e-4)?;
/// assert_eq!(drive.motor_inertia(), &Vector3::repeat(1.8e-4));
/// assert!(BacklashDrive::<3>::uniform(GearBacklash::ASSUMED_GEARHEAD, 0.0).is_err());
/// # Ok::<(), robot_sim::SimError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacklashDrive<const N: usize> {
    gears: [GearBacklash; N],
    motor_inertia: SVector<f64, N>,
}

impl<const N: usize> BacklashDrive<N> {
    /// One gear and one motor inertia `Jm > 0` (kg·m², referred to the joint) per joint.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] (`"motor_inertia"`) unless every inertia is finite and > 0.
    pub fn new(gears: [GearBacklash; N], motor_inertia: SVector<f64, N>) -> Result<Self, SimError> {
        for &j in &motor_inertia {
            SimError::check_positive("motor_inertia", j, "must be finite and > 0 (kg·m²)")?;
        }
        Ok(Self {
            gears,
            motor_inertia,
        })
    }

    /// The same gear and motor inertia on every joint.
    ///
    /// # Errors
    /// As [`BacklashDrive::new`].
    pub fn uniform(gear: GearBacklash, motor_inertia: f64) -> Result<Self, SimError> {
        Self::new([gear; N], SVector::repeat(motor_inertia))
    }

    /// The gears.
    #[must_use]
    pub fn gears(&self) -> &[GearBacklash; N] {
        &self.gears
    }

    /// The motor inertias (kg·m²).
    #[must_use]
    pub fn motor_inertia(&self) -> &SVector<f64, N> {
        &self.motor_inertia
    }

    /// The shaft torques `τs` for the link state `(q, q̇)` and the motor state `(θm, θ̇m)`.
    #[inline]
    #[must_use]
    pub fn shaft_torque(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qm: &SVector<f64, N>,
        dqm: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.gears[i].shaft_torque(qm[i] - q[i], dqm[i] - dq[i]))
    }

    /// Kinetic energy of the motors plus the energy stored in the gears (J), for the motor state
    /// `(θm, θ̇m)` and the link angles `q`. Add the link's own energy for the total.
    #[must_use]
    pub fn energy(&self, q: &SVector<f64, N>, qm: &SVector<f64, N>, dqm: &SVector<f64, N>) -> f64 {
        (0..N)
            .map(|i| {
                0.5 * self.motor_inertia[i] * dqm[i] * dqm[i] + self.gears[i].energy(qm[i] - q[i])
            })
            .sum()
    }
}

/// What lies between the commanded torque and the link, as the engine integrates it: a rigid
/// drive (the torque acts on the link, the sensors see the link) or a [`BacklashDrive`] with its
/// motor state. Crate-private: the engine's loop is generic over it, so that the rigid path
/// compiles to exactly the loop without a drive.
pub(crate) trait Drive<const N: usize> {
    /// The drive's own integrated state.
    type State: Copy;
    /// The state at the start, the link at rest at `q`.
    fn start(&self, q: &SVector<f64, N>) -> Self::State;
    /// What the sensors see (before noise): position and rate.
    fn measure(
        &self,
        state: &Self::State,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        noise: &SVector<f64, N>,
    ) -> JointMeasurement<N>;
    /// One RK4 step of link and drive over `[t, t + h]` with the commanded torque `tau` held.
    #[allow(clippy::too_many_arguments)]
    fn rk4_step<P: Plant<N, D>, Dz: TorqueDisturbance<N>, const D: usize>(
        &self,
        plant: &P,
        disturbance: &Dz,
        tau: &SVector<f64, N>,
        t: f64,
        h: f64,
        link: (&mut SVector<f64, N>, &mut SVector<f64, N>),
        state: &mut Self::State,
        first: Option<&DynamicsTerms<N>>,
    ) -> Result<(), SimError>;
    /// `Err(Diverged)` if the drive's state is non-finite or beyond the bounds.
    fn check(
        &self,
        time: f64,
        state: &Self::State,
        max_angle: f64,
        max_rate: f64,
    ) -> Result<(), SimError>;
}

/// The rigid drive: the plant of the engine without a gear.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rigid;

impl<const N: usize> Drive<N> for Rigid {
    type State = ();

    #[inline]
    fn start(&self, _: &SVector<f64, N>) {}

    #[inline]
    fn measure(
        &self,
        (): &(),
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        noise: &SVector<f64, N>,
    ) -> JointMeasurement<N> {
        JointMeasurement {
            position: q + noise,
            velocity: *dq,
        }
    }

    #[inline]
    fn rk4_step<P: Plant<N, D>, Dz: TorqueDisturbance<N>, const D: usize>(
        &self,
        plant: &P,
        disturbance: &Dz,
        tau: &SVector<f64, N>,
        t: f64,
        h: f64,
        link: (&mut SVector<f64, N>, &mut SVector<f64, N>),
        (): &mut (),
        first: Option<&DynamicsTerms<N>>,
    ) -> Result<(), SimError> {
        crate::engine::rk4_step(plant, disturbance, tau, t, h, link, first)
    }

    #[inline]
    fn check(&self, _: f64, (): &(), _: f64, _: f64) -> Result<(), SimError> {
        Ok(())
    }
}

/// Motor angles and rates `(θm, θ̇m)`.
pub(crate) type MotorState<const N: usize> = (SVector<f64, N>, SVector<f64, N>);

impl<const N: usize> Drive<N> for BacklashDrive<N> {
    type State = MotorState<N>;

    #[inline]
    fn start(&self, q: &SVector<f64, N>) -> MotorState<N> {
        (*q, SVector::zeros())
    }

    #[inline]
    fn measure(
        &self,
        (qm, dqm): &MotorState<N>,
        _: &SVector<f64, N>,
        _: &SVector<f64, N>,
        noise: &SVector<f64, N>,
    ) -> JointMeasurement<N> {
        JointMeasurement {
            position: qm + noise,
            velocity: *dqm,
        }
    }

    #[inline]
    fn rk4_step<P: Plant<N, D>, Dz: TorqueDisturbance<N>, const D: usize>(
        &self,
        plant: &P,
        disturbance: &Dz,
        tau: &SVector<f64, N>,
        t: f64,
        h: f64,
        (theta, dtheta): (&mut SVector<f64, N>, &mut SVector<f64, N>),
        (motor, dmotor): &mut MotorState<N>,
        first: Option<&DynamicsTerms<N>>,
    ) -> Result<(), SimError> {
        // The motor's acceleration under the drive torque (commanded + disturbance) less the shaft
        // torque, and the link's under the shaft torque.
        let motor_accel = |time: f64, shaft: &SVector<f64, N>| {
            (tau + disturbance.torque(time) - shaft).component_div(&self.motor_inertia)
        };
        let rates = |time: f64,
                     q: &SVector<f64, N>,
                     v: &SVector<f64, N>,
                     qm: &SVector<f64, N>,
                     vm: &SVector<f64, N>| {
            let shaft = self.shaft_torque(q, v, qm, vm);
            let a = plant
                .acceleration(q, v, &shaft)
                .map_err(|e| plant_error(time, q, e))?;
            Ok::<_, SimError>((a, motor_accel(time, &shaft)))
        };
        let (q0, v0, m0, w0) = (*theta, *dtheta, *motor, *dmotor);
        let (a1, b1) = match first {
            Some(terms) => {
                let shaft = self.shaft_torque(&q0, &v0, &m0, &w0);
                let a = terms
                    .acceleration(&v0, &shaft)
                    .map_err(|e| plant_error(t, &q0, e))?;
                (a, motor_accel(t, &shaft))
            }
            None => rates(t, &q0, &v0, &m0, &w0)?,
        };
        let half = 0.5 * h;
        let (q1, v1, m1, w1) = (
            q0 + v0 * half,
            v0 + a1 * half,
            m0 + w0 * half,
            w0 + b1 * half,
        );
        let (a2, b2) = rates(t + half, &q1, &v1, &m1, &w1)?;
        let (q2, v2, m2, w2) = (
            q0 + v1 * half,
            v0 + a2 * half,
            m0 + w1 * half,
            w0 + b2 * half,
        );
        let (a3, b3) = rates(t + half, &q2, &v2, &m2, &w2)?;
        let (q3, v3, m3, w3) = (q0 + v2 * h, v0 + a3 * h, m0 + w2 * h, w0 + b3 * h);
        let (a4, b4) = rates(t + h, &q3, &v3, &m3, &w3)?;
        let sixth = h / 6.0;
        *theta = q0 + (v0 + (v1 + v2) * 2.0 + v3) * sixth;
        *dtheta = v0 + (a1 + (a2 + a3) * 2.0 + a4) * sixth;
        *motor = m0 + (w0 + (w1 + w2) * 2.0 + w3) * sixth;
        *dmotor = w0 + (b1 + (b2 + b3) * 2.0 + b4) * sixth;
        Ok(())
    }

    fn check(
        &self,
        time: f64,
        (qm, dqm): &MotorState<N>,
        max_angle: f64,
        max_rate: f64,
    ) -> Result<(), SimError> {
        for (quantity, v, bound) in [
            ("motor angle", qm, max_angle),
            ("motor rate", dqm, max_rate),
        ] {
            if let Some(&value) = v.iter().find(|x| x.is_nan() || x.abs() > bound) {
                return Err(SimError::Diverged {
                    time,
                    quantity,
                    value,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effects::{FrictionPlant, JointFriction, StribeckFriction};
    use crate::inputs::NoDisturbance;
    use crate::plant::{ModelPlant, NoTaskSpace};
    use delta_dynamics::{DynamicsError, DynamicsModel};
    use nalgebra::{SMatrix, Vector1};

    /// `ml²θ̈ + mgl sin θ = τ`, the link of the two-inertia tests.
    #[derive(Debug, Clone, Copy)]
    struct Pendulum;
    const ML2: f64 = 0.027; // the paper's upper-arm inertia order (kg·m²)
    const MGL: f64 = 2.5; // its gravity moment order (N·m)

    impl DynamicsModel<1> for Pendulum {
        fn terms(
            &self,
            q: &Vector1<f64>,
            _: &Vector1<f64>,
        ) -> Result<DynamicsTerms<1>, DynamicsError> {
            Ok(DynamicsTerms {
                mass: SMatrix::from_element(ML2),
                coriolis: SMatrix::zeros(),
                gravity: Vector1::new(MGL * q[0].sin()),
            })
        }
    }

    /// Free swing of pendulum + motor from `q = 0.6` rad, no torque; the total energy per step.
    fn swing(gear: GearBacklash, h: f64, steps: usize) -> Vec<f64> {
        swing_with(gear, None, h, steps)
    }

    /// As [`swing`], with link friction.
    fn swing_with(
        gear: GearBacklash,
        friction: Option<JointFriction<1>>,
        h: f64,
        steps: usize,
    ) -> Vec<f64> {
        let drive = BacklashDrive::<1>::uniform(gear, 1.8e-4).unwrap();
        let plant = FrictionPlant::new(ModelPlant::new(Pendulum, NoTaskSpace), friction);
        let (mut q, mut v) = (Vector1::new(0.6), Vector1::zeros());
        // Start in contact, 2 mrad beyond the gap: energy in the gear, the motor kicked back.
        let mut motor = (
            Vector1::new(0.6 + gear.half_width() + 2e-3),
            Vector1::zeros(),
        );
        let energy = |q: &Vector1<f64>, v: &Vector1<f64>, m: &MotorState<1>| {
            0.5 * ML2 * v[0] * v[0] + MGL * (1.0 - q[0].cos()) + drive.energy(q, &m.0, &m.1)
        };
        let mut out = vec![energy(&q, &v, &motor)];
        for k in 0..steps {
            let t = k as f64 * h;
            Drive::<1>::rk4_step::<_, _, 0>(
                &drive,
                &plant,
                &NoDisturbance,
                &Vector1::zeros(),
                t,
                h,
                (&mut q, &mut v),
                &mut motor,
                None,
            )
            .unwrap();
            out.push(energy(&q, &v, &motor));
        }
        out
    }

    #[test]
    fn backlash_without_damping_conserves_the_total_energy() {
        let gear = GearBacklash::new(0.5_f64.to_radians(), 700.0, 0.0).unwrap();
        let drift = |h: f64| {
            let e = swing(gear, h, (2.0 / h).round() as usize);
            e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / e[0]
        };
        // 2 s of swinging, the motor crossing the gap again and again (counted in `swing_crosses`):
        // the energy error is the integrator's and vanishes with the step (RK4 drops to about
        // second order at the gap's kinks).
        let (fine, coarse) = (drift(1e-5), drift(1e-4));
        assert!(fine < 1e-6, "relative energy drift {fine:e}");
        assert!(coarse > 10.0 * fine, "{coarse:e} vs {fine:e}");
    }

    #[test]
    fn link_friction_with_backlash_only_dissipates() {
        let gear = GearBacklash::new(0.5_f64.to_radians(), 700.0, 0.0).unwrap();
        let friction = JointFriction::uniform(StribeckFriction::ASSUMED_SERVO);
        let e = swing_with(gear, Some(friction), 1e-5, 200_000);
        // Non-increasing up to the undamped case's integration error (< 1e-6 of e0, above).
        for w in e.windows(2) {
            assert!(w[1] <= w[0] + 1e-7 * e[0], "{} -> {}", w[0], w[1]);
        }
        assert!(
            e[e.len() - 1] < 0.5 * e[0],
            "friction took only {}",
            e[0] - e[e.len() - 1]
        );
    }

    #[test]
    fn swing_crosses_the_gap() {
        // The free swing of the energy tests does leave and re-enter contact many times.
        let gear = GearBacklash::new(0.5_f64.to_radians(), 700.0, 0.0).unwrap();
        let drive = BacklashDrive::<1>::uniform(gear, 1.8e-4).unwrap();
        let plant = ModelPlant::new(Pendulum, NoTaskSpace);
        let (mut q, mut v) = (Vector1::new(0.6), Vector1::zeros());
        let mut motor = (
            Vector1::new(0.6 + gear.half_width() + 2e-3),
            Vector1::zeros(),
        );
        let (mut changes, mut contact) = (0, true);
        for k in 0..20_000 {
            Drive::<1>::rk4_step::<_, _, 0>(
                &drive,
                &plant,
                &NoDisturbance,
                &Vector1::zeros(),
                f64::from(k) * 1e-4,
                1e-4,
                (&mut q, &mut v),
                &mut motor,
                None,
            )
            .unwrap();
            let now = gear.deflection(motor.0[0] - q[0]) != 0.0;
            changes += usize::from(now != contact);
            contact = now;
        }
        assert!(changes > 20, "{changes} contact changes");
    }

    #[test]
    fn gear_damping_only_dissipates() {
        let gear = GearBacklash::new(0.5_f64.to_radians(), 700.0, 0.07).unwrap();
        let e = swing(gear, 1e-4, 20_000);
        // Non-increasing up to the (much smaller) integration error of the undamped case.
        for w in e.windows(2) {
            assert!(w[1] <= w[0] + 1e-9 * e[0], "{} -> {}", w[0], w[1]);
        }
        // The gear held 0.5·k·(2 mrad)² = 1.4 mJ at the start; its damping takes much of that (and
        // keeps taking energy from the swing at every contact).
        let stored = gear.energy(gear.half_width() + 2e-3);
        eprintln!("lost {} of {stored}", e[0] - e[e.len() - 1]);
        assert!(
            e[0] - e[e.len() - 1] > 0.5 * stored,
            "the contacts dissipate"
        );
    }

    #[test]
    #[allow(clippy::float_cmp)] // exact oddness is the property
    fn gear_parameters_are_validated_and_the_dead_zone_is_odd() {
        for (args, name) in [
            ((-1e-3, 700.0, 0.0), "backlash_width"),
            ((f64::NAN, 700.0, 0.0), "backlash_width"),
            ((1e-3, 0.0, 0.0), "gear_stiffness"),
            ((1e-3, f64::INFINITY, 0.0), "gear_stiffness"),
            ((1e-3, 700.0, -0.1), "gear_damping"),
        ] {
            match GearBacklash::new(args.0, args.1, args.2) {
                Err(SimError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{args:?}: {other:?}"),
            }
        }
        let g = GearBacklash::ASSUMED_GEARHEAD;
        for k in -100..=100 {
            let d = f64::from(k) * 1e-4;
            assert_eq!(g.deflection(-d), -g.deflection(d)); // exact (±0 compare equal)
            assert!(g.deflection(d).abs() <= d.abs());
            assert_eq!(g.deflection(d) == 0.0, d.abs() <= g.half_width());
        }
        assert!(BacklashDrive::<2>::new([g; 2], SVector::from([1e-4, f64::NAN])).is_err());
    }
}
