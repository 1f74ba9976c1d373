//! The closed-loop engine: sampled control of a continuous plant, RK4-integrated, with the
//! torque held by a zero-order hold between controller ticks.

use ctc_control::JointReference;
use delta_dynamics::{DynamicsError, DynamicsTerms};
use nalgebra::SVector;

use crate::SimError;
use crate::backlash::{BacklashDrive, Drive, Rigid};
use crate::inputs::{MeasurementNoise, NoDisturbance, NoNoise, TorqueDisturbance};
use crate::law::ControlLaw;
use crate::output::{
    MetricsAccumulator, SeriesRow, SeriesSink, SimulationResult, TimeSeries, TrackingMetrics,
};
use crate::plant::Plant;
use crate::reference::{
    ReferencePoint, ReferenceSource, ReferenceTrack, check_point, check_spacing,
};
use crate::timing::check_substeps;

/// Default largest |qi| (rad) before a run reports [`SimError::Diverged`]: π, half a turn away
/// from the zero configuration (for the Delta robot an upper arm pointing into the base plane,
/// far outside any working configuration). Change it with [`Simulation::with_bounds`].
pub const DIVERGENCE_ANGLE: f64 = core::f64::consts::PI;

/// Default largest |q̇i| (rad/s) before a run reports [`SimError::Diverged`]: 1000 rad/s, two
/// orders of magnitude above the Delta robot's Table III joint rates (a few rad/s).
pub const DIVERGENCE_RATE: f64 = 1e3;

/// One closed-loop simulation set-up: a plant, a reference, the inputs and the integrator
/// settings; [`Simulation::run`] closes the loop with a [`ControlLaw`].
///
/// * The plant starts **at rest at `qd(t₀)`** and the law is [`reset`](ControlLaw::reset)
///   (PAPER-NOTES point 17).
/// * At each tick `t_k` of the reference (its rate is the controller rate) the loop evaluates the
///   plant at the true state, records `qd − q` and `Xd − X`, draws the noise, asks the law for
///   `τ_k` from `q + noise` and the true `q̇`, and (except at the last tick) integrates the plant
///   over `[t_k, t_{k+1}]` with `τ_k` held, in `substeps` classic RK4 steps, the disturbance
///   evaluated at every stage time.
/// * With [`Simulation::with_series`], one [`SeriesRow`] per tick is kept in a buffer reserved
///   once up front; the loop itself never allocates.
///
/// # Example
/// A unit point mass `q̈ = τ` (one joint, no task space) under a PD law, from `q = 0` towards a
/// constant `qd = 0` — it stays at rest; a kick of 1 N·m after 0.5 s moves it.
/// ```
/// use robot_sim::delta_dynamics::{DynamicsError, DynamicsModel, DynamicsTerms};
/// use robot_sim::ctc_control::{JointMeasurement, JointReference};
/// use robot_sim::nalgebra::{SMatrix, SVector, Vector1};
/// use robot_sim::{ControlLaw, FnDisturbance, ModelPlant, NoTaskSpace, ReferencePoint, ReferenceTrack, Simulation};
///
/// struct PointMass;
/// impl DynamicsModel<1> for PointMass {
///     fn terms(&self, _: &Vector1<f64>, _: &Vector1<f64>) -> Result<DynamicsTerms<1>, DynamicsError> {
///         Ok(DynamicsTerms { mass: SMatrix::identity(), coriolis: SMatrix::zeros(), gravity: SVector::zeros() })
///     }
/// }
/// struct Pd;
/// impl ControlLaw<1> for Pd {
///     type Error = std::convert::Infallible;
///     fn reset(&mut self) {}
///     fn torque(&mut self, m: &JointMeasurement<1>, r: &JointReference<1>) -> Result<Vector1<f64>, Self::Error> {
///         Ok((r.position - m.position) * 100.0 - m.velocity * 20.0)
///     }
/// }
/// let points: Vec<_> = (0..=1000).map(|k| ReferencePoint {
///     time: k as f64 * 1e-3, theta: Vector1::zeros(), theta_dot: Vector1::zeros(),
///     theta_ddot: Vector1::zeros(), position: SVector::<f64, 0>::zeros(),
/// }).collect();
/// let reference = ReferenceTrack::new(1000.0, points)?;
/// let plant = ModelPlant::new(PointMass, NoTaskSpace);
/// let quiet = Simulation::new(&plant, &reference).run(&mut Pd)?;
/// assert_eq!(quiet.metrics.max_joint_deg, [0.0]);
/// let kick = FnDisturbance(|t: f64| Vector1::new(if t >= 0.5 { 1.0 } else { 0.0 }));
/// let kicked = Simulation::new(&plant, &reference).with_disturbance(kick).run(&mut Pd)?;
/// // The static deflection of the PD loop under a unit load is 1/kp = 0.01 rad.
/// assert!(kicked.metrics.max_joint_deg[0] > 0.5 && kicked.metrics.max_joint_deg[0] < 0.7);
/// # Ok::<(), robot_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Simulation<'r, P, Nz, Dz, const N: usize, const D: usize> {
    plant: P,
    reference: &'r ReferenceTrack<N, D>,
    noise: Nz,
    disturbance: Dz,
    substeps: u32,
    record: bool,
    max_angle: f64,
    max_rate: f64,
    limits: Option<(SVector<f64, N>, SVector<f64, N>)>,
    backlash: Option<BacklashDrive<N>>,
}

impl<'r, P: Plant<N, D>, const N: usize, const D: usize>
    Simulation<'r, P, NoNoise, NoDisturbance, N, D>
{
    /// The plant `plant` following `reference`, without noise or disturbance, one RK4 step per
    /// controller period, no series, the default divergence bounds ([`DIVERGENCE_ANGLE`],
    /// [`DIVERGENCE_RATE`]).
    #[must_use]
    pub fn new(plant: P, reference: &'r ReferenceTrack<N, D>) -> Self {
        Self {
            plant,
            reference,
            noise: NoNoise,
            disturbance: NoDisturbance,
            substeps: 1,
            record: false,
            max_angle: DIVERGENCE_ANGLE,
            max_rate: DIVERGENCE_RATE,
            limits: None,
            backlash: None,
        }
    }
}

impl<'r, P, Nz, Dz, const N: usize, const D: usize> Simulation<'r, P, Nz, Dz, N, D>
where
    P: Plant<N, D>,
    Nz: MeasurementNoise<N>,
    Dz: TorqueDisturbance<N>,
{
    /// The same set-up with measurement noise `noise` (e.g. a [`UniformNoise`](crate::UniformNoise),
    /// or an `Option` of one).
    #[must_use]
    pub fn with_noise<Nz2: MeasurementNoise<N>>(
        self,
        noise: Nz2,
    ) -> Simulation<'r, P, Nz2, Dz, N, D> {
        Simulation {
            plant: self.plant,
            reference: self.reference,
            noise,
            disturbance: self.disturbance,
            substeps: self.substeps,
            record: self.record,
            max_angle: self.max_angle,
            max_rate: self.max_rate,
            limits: self.limits,
            backlash: self.backlash,
        }
    }

    /// The same set-up with the torque disturbance `disturbance`.
    #[must_use]
    pub fn with_disturbance<Dz2: TorqueDisturbance<N>>(
        self,
        disturbance: Dz2,
    ) -> Simulation<'r, P, Nz, Dz2, N, D> {
        Simulation {
            plant: self.plant,
            reference: self.reference,
            noise: self.noise,
            disturbance,
            substeps: self.substeps,
            record: self.record,
            max_angle: self.max_angle,
            max_rate: self.max_rate,
            limits: self.limits,
            backlash: self.backlash,
        }
    }

    /// `substeps` RK4 steps per controller period.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] (`"substeps"`) for 0.
    pub fn with_substeps(mut self, substeps: u32) -> Result<Self, SimError> {
        self.substeps = check_substeps(substeps)?;
        Ok(self)
    }

    /// Keep the time series (one row per controller tick, reserved once before the loop).
    #[must_use]
    pub fn with_series(mut self, record: bool) -> Self {
        self.record = record;
        self
    }

    /// Divergence bounds: the run stops with [`SimError::Diverged`] when a `|qi|` exceeds
    /// `max_angle` or a `|q̇i|` exceeds `max_rate` (`+inf` switches a bound off; non-finite states
    /// always stop the run).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] unless both are `> 0` (NaN fails).
    pub fn with_bounds(mut self, max_angle: f64, max_rate: f64) -> Result<Self, SimError> {
        for (name, value) in [("max_angle", max_angle), ("max_rate", max_rate)] {
            if value.is_nan() || value <= 0.0 {
                return Err(SimError::InvalidParameter {
                    name,
                    value,
                    reason: "must be > 0",
                });
            }
        }
        self.max_angle = max_angle;
        self.max_rate = max_rate;
        Ok(self)
    }

    /// Joint limits: the run stops with [`SimError::JointLimit`] (time, joint numbered from 1,
    /// angle, limit) when a `qi` leaves `[min[i], max[i]]` (bounds included), checked at the start
    /// and after every controller period; `±inf` leaves a side open. None by default.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] (`"joint_limits"`) for a NaN bound or `min[i] >= max[i]`.
    pub fn with_joint_limits(
        mut self,
        min: SVector<f64, N>,
        max: SVector<f64, N>,
    ) -> Result<Self, SimError> {
        for i in 0..N {
            if min[i].is_nan() || max[i].is_nan() || min[i] >= max[i] {
                return Err(SimError::InvalidParameter {
                    name: "joint_limits",
                    value: if min[i].is_nan() { min[i] } else { max[i] },
                    reason: "need min < max, not NaN",
                });
            }
        }
        self.limits = Some((min, max));
        Ok(self)
    }

    /// A geared drive with backlash on every joint (a two-inertia joint, the controller measuring
    /// the motor side; see [`BacklashDrive`]), or none (the rigid plant, the default). The plant
    /// is then the link side only. Off, the run is the rigid run bit for bit.
    #[must_use]
    pub fn with_backlash(mut self, backlash: Option<BacklashDrive<N>>) -> Self {
        self.backlash = backlash;
        self
    }

    /// The reference.
    #[must_use]
    pub fn reference(&self) -> &'r ReferenceTrack<N, D> {
        self.reference
    }

    /// Runs the closed loop with `law` (see the type's docs). The noise continues from its
    /// current state: a second run on the same set-up sees the next draws.
    ///
    /// # Errors
    /// [`SimError::ControllerFailed`], [`SimError::InvalidState`] (the model cannot be evaluated,
    /// mass matrix not SPD) and [`SimError::Diverged`] (non-finite state or beyond the bounds),
    /// each with the simulated time.
    pub fn run<C: ControlLaw<N>>(
        &mut self,
        law: &mut C,
    ) -> Result<SimulationResult<N, D>, SimError> {
        let reference = self.reference;
        let mut series = self
            .record
            .then(|| TimeSeries::with_capacity(reference.points().len()));
        let points = reference.points().iter().map(|p| Ok(*p));
        let metrics = self.run_over(law, reference.rate(), points, &mut series)?;
        Ok(SimulationResult { metrics, series })
    }

    /// Runs the closed loop with `law` over the streamed `reference` (its points produced tick
    /// by tick, not the set-up's [`ReferenceTrack`]), handing each tick's [`SeriesRow`] to
    /// `sink` as it is produced and accumulating the metrics on the fly: memory does not grow
    /// with the number of ticks (`with_series` is not used). Over the points of the set-up's own
    /// reference with a [`TimeSeries`] sink, the metrics and rows are those of
    /// [`Simulation::run`] bit for bit.
    ///
    /// ```
    /// # use robot_sim::delta_dynamics::{DynamicsError, DynamicsModel, DynamicsTerms};
    /// # use robot_sim::ctc_control::{JointMeasurement, JointReference};
    /// # use robot_sim::nalgebra::{SMatrix, SVector, Vector1};
    /// # use robot_sim::{ControlLaw, ModelPlant, NoTaskSpace, ReferencePoint, ReferenceTrack, Simulation, TimeSeries};
    /// # struct PointMass;
    /// # impl DynamicsModel<1> for PointMass {
    /// #     fn terms(&self, _: &Vector1<f64>, _: &Vector1<f64>) -> Result<DynamicsTerms<1>, DynamicsError> {
    /// #         Ok(DynamicsTerms { mass: SMatrix::identity(), coriolis: SMatrix::zeros(), gravity: SVector::zeros() })
    /// #     }
    /// # }
    /// # struct Pd;
    /// # impl ControlLaw<1> for Pd {
    /// #     type Error = std::convert::Infallible;
    /// #     fn reset(&mut self) {}
    /// #     fn torque(&mut self, m: &JointMeasurement<1>, r: &JointReference<1>) -> Result<Vector1<f64>, Self::Error> {
    /// #         Ok((r.position - m.position) * 100.0 - m.velocity * 20.0)
    /// #     }
    /// # }
    /// let points: Vec<_> = (0..=1000).map(|k| ReferencePoint {
    ///     time: k as f64 * 1e-3, theta: Vector1::new(0.1), theta_dot: Vector1::zeros(),
    ///     theta_ddot: Vector1::zeros(), position: SVector::<f64, 0>::zeros(),
    /// }).collect();
    /// let reference = ReferenceTrack::new(1000.0, points)?;
    /// let plant = ModelPlant::new(PointMass, NoTaskSpace);
    /// let held = Simulation::new(&plant, &reference).with_series(true).run(&mut Pd)?;
    /// let mut rows = TimeSeries::default();
    /// let streamed = Simulation::new(&plant, &reference).run_streaming(&mut Pd, &reference, &mut rows)?;
    /// assert_eq!(streamed, held.metrics);
    /// assert_eq!(Some(rows), held.series);
    /// # Ok::<(), robot_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Simulation::run`]; [`SimError::InvalidParameter`] (`"control_rate"`, `"reference"`)
    /// for a bad rate, no points, a non-finite point or ticks not `1/rate` apart;
    /// [`SimError::ReferenceFailed`] when the source fails and [`SimError::SinkFailed`] when the
    /// sink does, each with the simulated time.
    pub fn run_streaming<C, R, S>(
        &mut self,
        law: &mut C,
        reference: &R,
        sink: &mut S,
    ) -> Result<TrackingMetrics<N, D>, SimError>
    where
        C: ControlLaw<N>,
        R: ReferenceSource<N, D>,
        S: SeriesSink<N, D>,
    {
        let rate = SimError::check_positive(
            "control_rate",
            reference.rate(),
            "must be finite and > 0 (Hz)",
        )?;
        let mut previous: Option<ReferencePoint<N, D>> = None;
        let points = reference.points().map(move |p| {
            let p = p.map_err(|source| SimError::ReferenceFailed {
                time: previous.map_or(f64::NAN, |q| q.time),
                source: Box::new(source),
            })?;
            check_point(&p)?;
            if let Some(q) = &previous {
                check_spacing(q, &p, rate)?;
            }
            previous = Some(p);
            Ok(p)
        });
        self.run_over(law, rate, points, sink)
    }

    /// The loop over `points` at `rate` Hz, rows to `sink`, with the set-up's drive.
    fn run_over<C, I, S>(
        &mut self,
        law: &mut C,
        rate: f64,
        points: I,
        sink: &mut S,
    ) -> Result<TrackingMetrics<N, D>, SimError>
    where
        C: ControlLaw<N>,
        I: Iterator<Item = Result<ReferencePoint<N, D>, SimError>>,
        S: SeriesSink<N, D>,
    {
        match self.backlash {
            None => self.run_with_drive(&Rigid, law, rate, points, sink),
            Some(drive) => self.run_with_drive(&drive, law, rate, points, sink),
        }
    }

    /// The loop of [`Simulation::run`] with the drive `drive` between the torque and the link.
    fn run_with_drive<Dr, C, I, S>(
        &mut self,
        drive: &Dr,
        law: &mut C,
        rate: f64,
        mut points: I,
        sink: &mut S,
    ) -> Result<TrackingMetrics<N, D>, SimError>
    where
        Dr: Drive<N>,
        C: ControlLaw<N>,
        I: Iterator<Item = Result<ReferencePoint<N, D>, SimError>>,
        S: SeriesSink<N, D>,
    {
        let Some(start) = points.next().transpose()? else {
            return Err(SimError::InvalidParameter {
                name: "reference",
                value: 0.0,
                reason: "has no samples",
            });
        };
        let h = 1.0 / (rate * f64::from(self.substeps));
        let mut theta = start.theta;
        let mut dtheta = SVector::zeros();
        let mut motor = drive.start(&theta);
        self.check_limits(start.time, &theta)?;
        law.reset();

        let mut metrics = MetricsAccumulator::default();
        let mut r = start;
        loop {
            let t = r.time;
            let here = self
                .plant
                .evaluate(&theta, &dtheta)
                .map_err(|e| plant_error(t, &theta, e))?;
            let joint_error = r.theta - theta;
            metrics.push(&(r.position - here.position), &joint_error);

            let measured = drive.measure(&motor, &theta, &dtheta, &self.noise.sample(t));
            let desired = JointReference {
                position: r.theta,
                velocity: r.theta_dot,
                acceleration: r.theta_ddot,
            };
            let tau =
                law.torque(&measured, &desired)
                    .map_err(|source| SimError::ControllerFailed {
                        time: t,
                        source: Box::new(source),
                    })?;

            sink.push(&SeriesRow {
                time: t,
                theta_desired: r.theta,
                theta,
                joint_error,
                torque: tau,
                position_desired: r.position,
                position: here.position,
            })
            .map_err(|source| SimError::SinkFailed {
                time: t,
                source: Box::new(source),
            })?;
            let Some(next) = points.next().transpose()? else {
                break;
            };
            for j in 0..self.substeps {
                let ts = t + f64::from(j) * h;
                let first = (j == 0).then_some(&here.terms);
                drive.rk4_step(
                    &self.plant,
                    &self.disturbance,
                    &tau,
                    ts,
                    h,
                    (&mut theta, &mut dtheta),
                    &mut motor,
                    first,
                )?;
            }
            self.check_state(next.time, &theta, &dtheta)?;
            drive.check(next.time, &motor, self.max_angle, self.max_rate)?;
            self.check_limits(next.time, &theta)?;
            r = next;
        }
        Ok(metrics.finish())
    }

    /// `Err(Diverged)` if a coordinate or rate is non-finite or beyond its bound.
    fn check_state(
        &self,
        time: f64,
        theta: &SVector<f64, N>,
        dtheta: &SVector<f64, N>,
    ) -> Result<(), SimError> {
        for (quantity, v, bound) in [
            ("joint angle", theta, self.max_angle),
            ("joint rate", dtheta, self.max_rate),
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

impl<P, Nz, Dz, const N: usize, const D: usize> Simulation<'_, P, Nz, Dz, N, D> {
    /// `Err(JointLimit)` for the first joint outside its limits, if limits are set.
    #[inline]
    fn check_limits(&self, time: f64, theta: &SVector<f64, N>) -> Result<(), SimError> {
        if let Some((min, max)) = &self.limits {
            for i in 0..N {
                if theta[i] < min[i] || theta[i] > max[i] {
                    return Err(SimError::JointLimit {
                        time,
                        joint: i + 1,
                        angle: theta[i],
                        min: min[i],
                        max: max[i],
                    });
                }
            }
        }
        Ok(())
    }
}

/// Attaches the time and the state to a failure of the plant model.
pub(crate) fn plant_error<const N: usize>(
    time: f64,
    theta: &SVector<f64, N>,
    source: DynamicsError,
) -> SimError {
    match source {
        DynamicsError::NonFinite { quantity } => SimError::Diverged {
            time,
            quantity,
            value: f64::NAN,
        },
        source => SimError::InvalidState {
            time,
            theta: theta.iter().copied().collect(),
            source,
        },
    }
}

/// One classic RK4 step of `M(q)q̈ + C(q, q̇)q̇ + N(q) = τ + τd(t)` with the commanded torque
/// `tau` held over the step and the disturbance evaluated at the stage times. `first`, if given,
/// are the plant's terms at the step's initial state (shared with the metrics).
#[inline]
pub(crate) fn rk4_step<P, Dz, const N: usize, const D: usize>(
    plant: &P,
    disturbance: &Dz,
    tau: &SVector<f64, N>,
    t: f64,
    h: f64,
    (theta, dtheta): (&mut SVector<f64, N>, &mut SVector<f64, N>),
    first: Option<&DynamicsTerms<N>>,
) -> Result<(), SimError>
where
    P: Plant<N, D>,
    Dz: TorqueDisturbance<N>,
{
    let accel = |time: f64, q: &SVector<f64, N>, dq: &SVector<f64, N>| {
        let total = tau + disturbance.torque(time);
        plant
            .acceleration(q, dq, &total)
            .map_err(|e| plant_error(time, q, e))
    };
    let (q0, v0) = (*theta, *dtheta);
    let a1 = match first {
        Some(terms) => terms
            .acceleration(&v0, &(tau + disturbance.torque(t)))
            .map_err(|e| plant_error(t, &q0, e))?,
        None => accel(t, &q0, &v0)?,
    };
    let (q1, v1) = (q0 + v0 * (0.5 * h), v0 + a1 * (0.5 * h));
    let a2 = accel(t + 0.5 * h, &q1, &v1)?;
    let (q2, v2) = (q0 + v1 * (0.5 * h), v0 + a2 * (0.5 * h));
    let a3 = accel(t + 0.5 * h, &q2, &v2)?;
    let (q3, v3) = (q0 + v2 * h, v0 + a3 * h);
    let a4 = accel(t + h, &q3, &v3)?;
    *theta = q0 + (v0 + (v1 + v2) * 2.0 + v3) * (h / 6.0);
    *dtheta = v0 + (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inputs::FnDisturbance;
    use crate::plant::{ModelPlant, NoTaskSpace};
    use delta_dynamics::DynamicsModel;
    use nalgebra::{Matrix3, Vector3};

    /// Three decoupled unit masses without gravity: θ̈ = τ.
    #[derive(Debug, Clone, Copy)]
    struct DoubleIntegrator;
    impl DynamicsModel<3> for DoubleIntegrator {
        fn terms(
            &self,
            _: &SVector<f64, 3>,
            _: &SVector<f64, 3>,
        ) -> Result<DynamicsTerms<3>, DynamicsError> {
            Ok(DynamicsTerms {
                mass: Matrix3::identity(),
                coriolis: Matrix3::zeros(),
                gravity: Vector3::zeros(),
            })
        }
    }

    fn step<Dz: TorqueDisturbance<3>>(
        d: &Dz,
        tau: &Vector3<f64>,
        t: f64,
        h: f64,
        q: &mut Vector3<f64>,
        v: &mut Vector3<f64>,
    ) {
        let plant = ModelPlant::new(DoubleIntegrator, NoTaskSpace);
        rk4_step::<_, _, 3, 0>(&plant, d, tau, t, h, (q, v), None).unwrap();
    }

    #[test]
    fn rk4_is_exact_for_a_cubic_and_fourth_order_for_a_sine() {
        // θ̈ = τ + d(t) with d = t: θ(t) = t³/6 + τ t²/2 is a cubic, which RK4 integrates exactly.
        let d = FnDisturbance(|t: f64| Vector3::new(t, 2.0 * t, 0.0));
        let tau = Vector3::new(1.0, 0.0, -1.0);
        let (mut q, mut v) = (Vector3::zeros(), Vector3::zeros());
        let h = 0.1;
        for i in 0..10 {
            step(&d, &tau, f64::from(i) * h, h, &mut q, &mut v);
        }
        let exact = |a: f64, b: f64| a / 6.0 + b / 2.0; // at t = 1
        approx::assert_relative_eq!(q[0], exact(1.0, 1.0), epsilon = 1e-14);
        approx::assert_relative_eq!(q[1], exact(2.0, 0.0), epsilon = 1e-14);
        approx::assert_relative_eq!(q[2], exact(0.0, -1.0), epsilon = 1e-14);
        approx::assert_relative_eq!(v[0], 1.5, epsilon = 1e-14);

        // θ̈ = sin t, θ(0) = 0, θ̇(0) = −1 → θ = −sin t. Halving h divides the error by ≈ 16.
        let err = |h: f64| {
            let s = FnDisturbance(|t: f64| Vector3::new(t.sin(), 0.0, 0.0));
            let (mut q, mut v) = (Vector3::zeros(), Vector3::new(-1.0, 0.0, 0.0));
            let steps = (2.0 / h).round() as i32;
            for i in 0..steps {
                step(&s, &Vector3::zeros(), f64::from(i) * h, h, &mut q, &mut v);
            }
            (q[0] + 2.0_f64.sin()).abs()
        };
        let ratio = err(0.1) / err(0.05);
        assert!((14.0..18.0).contains(&ratio), "RK4 order ratio {ratio}");
    }

    #[test]
    fn state_checks_name_the_quantity() {
        let points = vec![crate::ReferencePoint {
            time: 0.0,
            theta: Vector3::zeros(),
            theta_dot: Vector3::zeros(),
            theta_ddot: Vector3::zeros(),
            position: SVector::<f64, 0>::zeros(),
        }];
        let reference = ReferenceTrack::new(1000.0, points).unwrap();
        let sim = Simulation::new(ModelPlant::new(DoubleIntegrator, NoTaskSpace), &reference);
        let ok = Vector3::new(0.1, 0.2, 0.3);
        assert!(sim.check_state(1.0, &ok, &ok).is_ok());
        match sim.check_state(2.5, &Vector3::new(0.0, f64::NAN, 0.0), &ok) {
            Err(SimError::Diverged {
                time,
                quantity,
                value,
            }) => {
                assert!((time - 2.5).abs() < 1e-15);
                assert_eq!(quantity, "joint angle");
                assert!(value.is_nan());
            }
            other => panic!("{other:?}"),
        }
        match sim.check_state(3.0, &ok, &Vector3::new(0.0, 0.0, -2e3)) {
            Err(SimError::Diverged { quantity, .. }) => assert_eq!(quantity, "joint rate"),
            other => panic!("{other:?}"),
        }
        // Wider bounds accept the same rate; bad bounds are refused.
        let wide = sim.clone().with_bounds(10.0, 1e4).unwrap();
        assert!(
            wide.check_state(3.0, &ok, &Vector3::new(0.0, 0.0, -2e3))
                .is_ok()
        );
        assert!(sim.clone().with_bounds(f64::NAN, 1.0).is_err());
        assert!(sim.clone().with_bounds(1.0, 0.0).is_err());
        assert!(sim.with_substeps(0).is_err());
    }
}
