//! The paper's simulation set-ups (section 4.2): Table IV (nominal) and Table VI (robustness), and
//! the separate mass-mismatch study.

use ctc_control::{ComputedTorque, DiscretePid, FeedForward, JointLaw, JointPids};
use delta_dynamics::{DeltaDynamics, DeltaParameters};
use delta_kinematics::DeltaGeometry;
use robot_sim::{
    BacklashDrive, ControlLaw, DigitalLaw, EncoderQuantisation, FrictionPlant, GearBacklash,
    JointFriction, LoopEffects, Plant, SeriesSink, Simulation, TorqueRateLimit,
    check_noise_amplitude,
};
use traj_plan::joint::JointTrajectory;
use traj_plan::{CartesianPath, ModifiedTrapezoid, TABLE_III, Waypoint};

use super::controller::Controller;
use super::delta::{DeltaPlant, SharedKinematics, SharedState, SharingPlant};
use super::inputs::{DEFAULT_NOISE_SEED, TABLE_VI_NOISE_AMPLITUDE, table_vi_disturbance};
use super::reference::{StreamedReference, sample_reference};
use super::{
    ReferenceTrack, SimulationResult, SinusoidalDisturbance, Timing, TrackingMetrics, UniformNoise,
};
use crate::Error;

/// The geared joint of a plant with backlash ([`Scenario::with_backlash`]): the gear and the
/// motor-side inertia `Jm` referred to the joint (kg·m²).
///
/// [`GearedJoint::ASSUMED`] is an assumption, not a measurement: the paper's Table I gives the
/// motor shaft's inertia `Im = 1.8e-4 kg·m²` and adds it to each joint unscaled; behind a reduction
/// gear of ratio `n` the motor reflects `n²·Im` (a ratio of 7.5 gives 0.01 kg·m²). With
/// `Jm = 1.8e-4` the eq. 32 loop destabilises the free motor inside the gap at 1 kHz (measured:
/// the motor rate passes 1000 rad/s after 4 ms with 2, 4 or 8 RK4 substeps), so the assumed
/// `Jm = 0.01 kg·m²` with [`GearBacklash::ASSUMED_GEARHEAD`] (play 0.2°, 700 N·m/rad,
/// 0.5 N·m·s/rad). With one period of computation delay that loop diverges (measured: 1.13 s,
/// and the same without play: the drive's resonance, not the dead zone); it tracks again from
/// `Jm = 0.03 kg·m²` (`tests/geared_stability.rs`).
///
/// ```
/// use delta_pid::simulation::{Controller, GearedJoint, Scenario};
/// let rigid = Scenario::nominal().run(&Controller::RobustPid)?.metrics;
/// let geared = Scenario::nominal().with_backlash(Some(GearedJoint::ASSUMED)).run(&Controller::RobustPid)?.metrics;
/// // The play and the gear's compliance add to the tracking error.
/// assert!((0..3).all(|i| geared.rms_joint_deg[i] > rigid.rms_joint_deg[i]));
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearedJoint {
    /// Play, stiffness and damping of the gear.
    pub gear: GearBacklash,
    /// Motor-side inertia referred to the joint (kg·m², > 0).
    pub motor_inertia: f64,
}

impl GearedJoint {
    /// [`GearBacklash::ASSUMED_GEARHEAD`] and `Jm = 0.01 kg·m²` (see the type's docs).
    pub const ASSUMED: Self = Self {
        gear: GearBacklash::ASSUMED_GEARHEAD,
        motor_inertia: 0.01,
    };
}

/// Which of the paper's set-ups a [`Scenario`] started from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ScenarioKind {
    /// Table IV: exact model, no noise, no disturbance.
    Nominal,
    /// Table VI: measurement noise and torque disturbance, plant masses nominal by default
    /// (PAPER-NOTES point 18).
    Robustness,
    /// Not in the paper: the Table VI inputs with a plant whose masses differ from the
    /// controller's model (the paper's missing Table V "real masses").
    MassMismatch,
}

impl ScenarioKind {
    /// `"nominal"`, `"robustness"` or `"mass-mismatch"` (the CLI's `--scenario`).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Nominal => "nominal",
            Self::Robustness => "robustness",
            Self::MassMismatch => "mass-mismatch",
        }
    }
}

/// A closed-loop tracking simulation of the Delta robot: trajectory, plant, controller model,
/// inputs and timing. Run it with a [`Controller`] (a PID per joint, [`Scenario::run`]), with any
/// per-joint [`JointLaw`] inside the computed-torque loop ([`Scenario::run_with`]), or with any
/// complete [`ControlLaw`] ([`Scenario::run_control`]).
///
/// Built from [`Scenario::nominal`], [`Scenario::robustness`] or [`Scenario::mass_mismatch`] and
/// changed with by-value setters (those that can get a bad value return `Result`). Defaults:
/// the Table III trajectory ([`traj_plan::table_iii`], modified trapezoid) on the paper geometry,
/// plant and controller model [`DeltaParameters::paper`] (Table I), 1 kHz control with one 1 ms
/// RK4 step per period ([`Timing::PAPER`]), no feed-forward ([`FeedForward::None`], PAPER-NOTES
/// point 10), no time series kept.
///
/// ```
/// use delta_pid::simulation::{Controller, Scenario};
/// let nominal = Scenario::nominal();
/// let robust = nominal.run(&Controller::RobustPid)?.metrics;
/// let baseline = nominal.run(&Controller::AngelViola)?.metrics;
/// assert_eq!(robust.samples, 12_001); // 1 kHz samples of [0, 12] s
/// // The paper's claim (Table IV): the robust PID tracks better than the baseline of [2].
/// for i in 0..3 {
///     assert!(robust.rms_position_mm[i] < baseline.rms_position_mm[i]);
///     assert!(robust.rms_joint_deg[i] < baseline.rms_joint_deg[i]);
/// }
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    kind: ScenarioKind,
    trajectory: JointTrajectory<Vec<Waypoint>>,
    reference: ReferenceTrack,
    plant: DeltaParameters,
    model: DeltaParameters,
    noise_amplitude: f64,
    seed: u64,
    disturbance: Option<SinusoidalDisturbance>,
    feed_forward: FeedForward,
    timing: Timing,
    record: bool,
    friction: Option<JointFriction<3>>,
    effects: LoopEffects<3>,
    backlash: Option<GearedJoint>,
    plant_geometry: Option<DeltaGeometry>,
}

impl Scenario {
    fn base(kind: ScenarioKind) -> Self {
        let path = CartesianPath::new(TABLE_III.to_vec(), ModifiedTrapezoid)
            .expect("Table III is a valid path (tested in traj-plan)");
        let trajectory = JointTrajectory::new(path, DeltaGeometry::paper())
            .expect("the paper geometry reaches all of Table III (tested)");
        let reference = sample_reference(&trajectory, Timing::PAPER.control_rate())
            .expect("Table III sampled at 1 kHz (tested)");
        Self {
            kind,
            trajectory,
            reference,
            plant: DeltaParameters::paper(),
            model: DeltaParameters::paper(),
            noise_amplitude: 0.0,
            seed: DEFAULT_NOISE_SEED,
            disturbance: None,
            feed_forward: FeedForward::None,
            timing: Timing::PAPER,
            record: false,
            friction: None,
            effects: LoopEffects::default(),
            backlash: None,
            plant_geometry: None,
        }
    }

    /// Table IV: the Table III trajectory, exact model, no noise, no disturbance.
    #[must_use]
    pub fn nominal() -> Self {
        Self::base(ScenarioKind::Nominal)
    }

    /// Table VI: as [`Scenario::nominal`] plus i.i.d. uniform ±0.1° noise on every measured angle
    /// (held one controller period, seed [`DEFAULT_NOISE_SEED`]) and the
    /// [`table_vi_disturbance`](super::table_vi_disturbance) torques on `[4, 8]` s. The plant masses stay nominal
    /// (PAPER-NOTES point 18: Table V is missing, and a large gravity-load mismatch shows as a
    /// static z offset that cannot reproduce Table VI); see [`Scenario::mass_mismatch`].
    #[must_use]
    pub fn robustness() -> Self {
        Self {
            noise_amplitude: TABLE_VI_NOISE_AMPLITUDE,
            disturbance: Some(table_vi_disturbance()),
            ..Self::base(ScenarioKind::Robustness)
        }
    }

    /// The mass-mismatch study (not a table of the paper): the Table VI inputs with a plant of
    /// masses `plant`, while the controller keeps the nominal model.
    #[must_use]
    pub fn mass_mismatch(plant: DeltaParameters) -> Self {
        Self {
            kind: ScenarioKind::MassMismatch,
            plant,
            ..Self::robustness()
        }
    }

    /// The plant's physical parameters (the "real masses"); the controller model is unchanged.
    #[must_use]
    pub fn with_plant_parameters(mut self, plant: DeltaParameters) -> Self {
        self.plant = plant;
        self
    }

    /// The controller model's parameters (`M̂, Ĉ, N̂` of eq. 18); nominal unless set.
    #[must_use]
    pub fn with_model_parameters(mut self, model: DeltaParameters) -> Self {
        self.model = model;
        self
    }

    /// Another geometry for plant, controller and trajectory (the trajectory is re-validated).
    ///
    /// # Errors
    /// [`Error::Trajectory`] if the geometry cannot follow the trajectory.
    pub fn with_geometry(mut self, geometry: DeltaGeometry) -> Result<Self, Error> {
        let (path, _) = self.trajectory.into_parts();
        self.trajectory = JointTrajectory::new(path, geometry)?;
        self.reference = sample_reference(&self.trajectory, self.timing.control_rate())?;
        Ok(self)
    }

    /// Another path (straight segments through timed waypoints, modified trapezoid), validated
    /// against the geometry.
    ///
    /// # Errors
    /// [`Error::Trajectory`] for bad waypoints or a path the geometry cannot follow.
    pub fn with_waypoints(mut self, waypoints: Vec<Waypoint>) -> Result<Self, Error> {
        let geometry = *self.trajectory.geometry();
        let path = CartesianPath::new(waypoints, ModifiedTrapezoid)?;
        self.trajectory = JointTrajectory::new(path, geometry)?;
        self.reference = sample_reference(&self.trajectory, self.timing.control_rate())?;
        Ok(self)
    }

    /// Uniform measurement noise of half-width `amplitude` (rad; 0 switches it off).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless finite and ≥ 0.
    pub fn with_noise_amplitude(mut self, amplitude: f64) -> Result<Self, Error> {
        self.noise_amplitude = check_noise_amplitude(amplitude)?;
        Ok(self)
    }

    /// The seed of the measurement noise (ChaCha8).
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// A torque disturbance, or none.
    #[must_use]
    pub fn with_disturbance(mut self, disturbance: Option<SinusoidalDisturbance>) -> Self {
        self.disturbance = disturbance;
        self
    }

    /// Feed-forward of θ̈d (eq. 21 as printed) or not (the paper's tables, PAPER-NOTES point 10).
    #[must_use]
    pub fn with_feed_forward(mut self, feed_forward: FeedForward) -> Self {
        self.feed_forward = feed_forward;
        self
    }

    /// Controller rate and integrator substeps (the reference is resampled at the new rate).
    ///
    /// # Errors
    /// [`Error::Trajectory`] or [`Error::InvalidParameter`] if the trajectory cannot be sampled at
    /// that rate.
    pub fn with_timing(mut self, timing: Timing) -> Result<Self, Error> {
        if timing.control_rate().to_bits() != self.timing.control_rate().to_bits() {
            self.reference = sample_reference(&self.trajectory, timing.control_rate())?;
        }
        self.timing = timing;
        Ok(self)
    }

    /// Controller rate and integrator substeps, **without** resampling the held reference (only
    /// the rate is checked): for the `run_*_streaming` runs, which sample the trajectory tick by
    /// tick, so that a high rate costs time but no memory. [`Scenario::reference`] keeps the
    /// previous rate; a held run ([`Scenario::run`], …) samples the reference at the new rate
    /// for itself.
    ///
    /// # Errors
    /// [`Error::Trajectory`] if the trajectory cannot be sampled at that rate.
    pub fn with_streamed_timing(mut self, timing: Timing) -> Result<Self, Error> {
        self.trajectory.samples(timing.control_rate())?;
        self.timing = timing;
        Ok(self)
    }

    /// Keep the time series (one row per controller tick, reserved once before the loop).
    #[must_use]
    pub fn with_series(mut self, record: bool) -> Self {
        self.record = record;
        self
    }

    /// Joint friction in the plant (smooth Coulomb + Stribeck + viscous per joint,
    /// [`StribeckFriction`](robot_sim::StribeckFriction)), or none (the paper's plant, the
    /// default).
    #[must_use]
    pub fn with_friction(mut self, friction: Option<JointFriction<3>>) -> Self {
        self.friction = friction;
        self
    }

    /// Encoder quantisation of the measured angles (after the noise), or none (the default).
    #[must_use]
    pub fn with_encoder(mut self, encoder: Option<EncoderQuantisation>) -> Self {
        self.effects.encoder = encoder;
        self
    }

    /// The actuators' torque rate limit `|dτ/dt| ≤ r` (applied per controller period), or none
    /// (the default). It acts on the torque after the controller's own torque limit, if any.
    #[must_use]
    pub fn with_torque_rate_limit(mut self, limit: Option<TorqueRateLimit<3>>) -> Self {
        self.effects.rate_limit = limit;
        self
    }

    /// One controller period of computation delay (the torque computed at a tick is applied at
    /// the next), or none (the default).
    #[must_use]
    pub fn with_computation_delay(mut self, delay: bool) -> Self {
        self.effects.delay = delay;
        self
    }

    /// Gear backlash on every joint (a two-inertia joint: motor and link coupled through a gear
    /// with play, stiffness and damping, [`GearedJoint`]; the controller measures the motor
    /// side), or none (the rigid joint, the default). The motor side gets the geared joint's
    /// motor inertia, which replaces the plant's `Im`; the link side is the rest of the arm.
    #[must_use]
    pub fn with_backlash(mut self, backlash: Option<GearedJoint>) -> Self {
        self.backlash = backlash;
        self
    }

    /// The plant's own geometry (manufacturing errors: link lengths and radii that differ from
    /// the nominal ones), or none (the plant has the scenario's geometry, the default). The
    /// controller model and the reference keep the scenario's geometry; the platform position of
    /// the metrics is the plant's forward kinematics.
    #[must_use]
    pub fn with_plant_geometry(mut self, geometry: Option<DeltaGeometry>) -> Self {
        self.plant_geometry = geometry;
        self
    }

    /// The gear backlash.
    #[must_use]
    pub fn backlash(&self) -> Option<&GearedJoint> {
        self.backlash.as_ref()
    }

    /// The plant's own geometry, if it differs from the scenario's.
    #[must_use]
    pub fn plant_geometry(&self) -> Option<&DeltaGeometry> {
        self.plant_geometry.as_ref()
    }

    /// The plant's joint friction.
    #[must_use]
    pub fn friction(&self) -> Option<&JointFriction<3>> {
        self.friction.as_ref()
    }

    /// The sensing, computing and actuation effects (encoder, rate limit, delay).
    #[must_use]
    pub fn loop_effects(&self) -> &LoopEffects<3> {
        &self.effects
    }

    /// The set-up this scenario started from.
    #[must_use]
    pub fn kind(&self) -> ScenarioKind {
        self.kind
    }

    /// A label for reports: the kind's name, with `" + mass mismatch"` when the plant's parameters
    /// differ from the controller model's and the kind does not already say so.
    #[must_use]
    pub fn label(&self) -> String {
        let name = self.kind.name();
        if self.has_mass_mismatch() && self.kind != ScenarioKind::MassMismatch {
            format!("{name} + mass mismatch")
        } else {
            name.to_owned()
        }
    }

    /// Whether the plant's parameters differ from the controller model's.
    #[must_use]
    pub fn has_mass_mismatch(&self) -> bool {
        self.plant != self.model
    }

    /// The joint-space trajectory (Figs. 9–10).
    #[must_use]
    pub fn trajectory(&self) -> &JointTrajectory<Vec<Waypoint>> {
        &self.trajectory
    }
    /// The trajectory sampled at the controller ticks.
    #[must_use]
    pub fn reference(&self) -> &ReferenceTrack {
        &self.reference
    }
    /// The plant's parameters.
    #[must_use]
    pub fn plant_parameters(&self) -> &DeltaParameters {
        &self.plant
    }
    /// The controller model's parameters.
    #[must_use]
    pub fn model_parameters(&self) -> &DeltaParameters {
        &self.model
    }
    /// Half-width of the measurement noise (rad).
    #[must_use]
    pub fn noise_amplitude(&self) -> f64 {
        self.noise_amplitude
    }
    /// The noise seed.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The torque disturbance.
    #[must_use]
    pub fn disturbance(&self) -> Option<&SinusoidalDisturbance> {
        self.disturbance.as_ref()
    }
    /// The feed-forward choice.
    #[must_use]
    pub fn feed_forward(&self) -> FeedForward {
        self.feed_forward
    }
    /// Controller rate and integrator step.
    #[must_use]
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// Runs the closed loop with `controller` (one discrete PID per joint at the scenario's
    /// controller rate, computed torque with the controller model): [`Scenario::run_with`] with
    /// [`JointPids`].
    ///
    /// # Errors
    /// [`Error::Control`] if the gains cannot be discretised at the controller rate; otherwise as
    /// [`Scenario::run_with`].
    pub fn run(&self, controller: &Controller) -> Result<SimulationResult, Error> {
        let pid = DiscretePid::new(controller.gains(), self.timing.control_period())?;
        self.run_with(JointPids::uniform(pid))
    }

    /// Runs the closed loop with the per-joint law `law` inside the computed-torque loop of
    /// eq. 18, with the scenario's controller model (`M̂, Ĉ, N̂`) and feed-forward choice. `law`
    /// must be discretised at the scenario's controller rate ([`Timing::control_period`]).
    ///
    /// ```
    /// use delta_pid::control::{DiscretePid, JointPids};
    /// use delta_pid::controllers::ROBUST_PID_EQ32;
    /// use delta_pid::simulation::{Controller, Scenario};
    /// let scenario = Scenario::nominal();
    /// let pid = DiscretePid::new(ROBUST_PID_EQ32, scenario.timing().control_period())?;
    /// let with_law = scenario.run_with(JointPids::uniform(pid))?.metrics;
    /// assert_eq!(with_law, scenario.run(&Controller::RobustPid)?.metrics);
    /// # Ok::<(), delta_pid::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Simulation`] naming the simulated time (divergence, an invalid state, a failed
    /// controller step), never NaN metrics.
    pub fn run_with<L: JointLaw<3>>(&self, law: L) -> Result<SimulationResult, Error> {
        self.run_with_into(law, None::<&mut ()>)
    }

    /// [`Scenario::run_with`], streamed: the reference is sampled tick by tick at the
    /// scenario's rate ([`StreamedReference`]), each tick's row goes to `sink` as it is produced
    /// and the metrics are accumulated on the fly, so memory does not grow with the number of
    /// ticks ([`Scenario::with_series`] is not used). The metrics are those of
    /// [`Scenario::run_with`] bit for bit, and the rows its series'.
    ///
    /// ```
    /// use delta_pid::control::{DiscretePid, JointPids};
    /// use delta_pid::controllers::ROBUST_PID_EQ32;
    /// use delta_pid::simulation::{Scenario, TimeSeries};
    /// let scenario = Scenario::robustness().with_series(true);
    /// let pid = JointPids::uniform(DiscretePid::new(ROBUST_PID_EQ32, scenario.timing().control_period())?);
    /// let held = scenario.run_with(pid.clone())?;
    /// let mut rows = TimeSeries::default();
    /// assert_eq!(scenario.run_with_streaming(pid, &mut rows)?, held.metrics);
    /// assert_eq!(Some(rows), held.series);
    /// # Ok::<(), delta_pid::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Scenario::run_with`]; [`Error::Simulation`] with
    /// [`SimError::SinkFailed`](robot_sim::SimError::SinkFailed) when the sink fails.
    pub fn run_with_streaming<L: JointLaw<3>, S: SeriesSink<3, 3>>(
        &self,
        law: L,
        sink: &mut S,
    ) -> Result<TrackingMetrics, Error> {
        Ok(self.run_with_into(law, Some(sink))?.metrics)
    }

    /// [`Scenario::run_with`], held (`sink` `None`) or streamed into `sink`.
    pub(crate) fn run_with_into<L: JointLaw<3>, S: SeriesSink<3, 3>>(
        &self,
        law: L,
        sink: Option<&mut S>,
    ) -> Result<SimulationResult, Error> {
        let geometry = *self.trajectory.geometry();
        // The plant hands its kinematic state at the true (θ, θ̇) of each tick to the controller's
        // model, which reuses it when it is evaluated there (no noise): same bits, one FK less.
        let shared = SharedState::new(None);
        let model = SharedKinematics {
            dynamics: DeltaDynamics::new(geometry, self.model),
            shared: &shared,
        };
        let mut ctc = ComputedTorque::new(model, law).with_feed_forward(self.feed_forward);
        let plant = SharingPlant {
            plant: self.delta_plant()?,
            shared: &shared,
            // The model may reuse the plant's kinematics only when both have the same geometry.
            share: self.plant_geometry.is_none_or(|g| g == geometry),
        };
        self.simulate(plant, &mut ctc, sink)
    }

    /// Runs the closed loop with any complete control law `law` (measurement + reference →
    /// torque; no computed-torque loop around it) on the scenario's plant, reference and inputs.
    /// The scenario's controller model and feed-forward choice are not used.
    ///
    /// # Errors
    /// As [`Scenario::run_with`].
    pub fn run_control<C: ControlLaw<3>>(&self, law: &mut C) -> Result<SimulationResult, Error> {
        self.simulate(self.delta_plant()?, law, None::<&mut ()>)
    }

    /// [`Scenario::run_control`], streamed into `sink` (see [`Scenario::run_with_streaming`]).
    ///
    /// # Errors
    /// As [`Scenario::run_with_streaming`].
    pub fn run_control_streaming<C: ControlLaw<3>, S: SeriesSink<3, 3>>(
        &self,
        law: &mut C,
        sink: &mut S,
    ) -> Result<TrackingMetrics, Error> {
        Ok(self.simulate(self.delta_plant()?, law, Some(sink))?.metrics)
    }

    /// The plant's rigid body: its geometry and masses, without the motor inertia when a gear
    /// with backlash carries it.
    fn delta_plant(&self) -> Result<DeltaPlant, Error> {
        let geometry = self
            .plant_geometry
            .unwrap_or_else(|| *self.trajectory.geometry());
        let parameters = if self.backlash.is_some() {
            self.plant.with_motor_inertia(0.0)?
        } else {
            self.plant
        };
        Ok(DeltaPlant(DeltaDynamics::new(geometry, parameters)))
    }

    /// The loop with the scenario's inputs and plant effects (each a pass-through when off:
    /// the run is then bit for bit that of the bare plant and law). With joint limits in the
    /// geometry the run stops when a joint leaves them ([`SimError::JointLimit`](robot_sim::SimError::JointLimit)).
    /// `sink` `None`: the held reference (sampled here if the timing was set without it) and
    /// the series if recording; `Some`: the reference streamed, the rows to the sink.
    pub(crate) fn simulate<P: Plant<3, 3>, C: ControlLaw<3>, S: SeriesSink<3, 3>>(
        &self,
        plant: P,
        law: &mut C,
        sink: Option<&mut S>,
    ) -> Result<SimulationResult, Error> {
        let noise = if self.noise_amplitude > 0.0 {
            Some(UniformNoise::new(self.noise_amplitude, self.seed)?)
        } else {
            None
        };
        let plant = FrictionPlant::new(plant, self.friction);
        let mut law = DigitalLaw::new(law, self.effects, self.timing.control_period())?;
        let backlash = match self.backlash {
            Some(joint) => Some(BacklashDrive::uniform(joint.gear, joint.motor_inertia)?),
            None => None,
        };
        let rate = self.timing.control_rate();
        let resampled = match sink {
            None if rate.to_bits() != self.reference.rate().to_bits() => {
                Some(sample_reference(&self.trajectory, rate)?)
            }
            _ => None,
        };
        let mut simulation = Simulation::new(plant, resampled.as_ref().unwrap_or(&self.reference))
            .with_backlash(backlash)
            .with_noise(noise)
            .with_disturbance(self.disturbance)
            .with_substeps(self.timing.substeps())?
            .with_series(self.record);
        if let Some(limits) = self.trajectory.geometry().joint_limits() {
            simulation = simulation.with_joint_limits(limits.min().into(), limits.max().into())?;
        }
        match sink {
            None => Ok(simulation.run(&mut law)?),
            Some(sink) => {
                let reference = StreamedReference::new(&self.trajectory, rate)?;
                let metrics = simulation.run_streaming(&mut law, &reference, sink)?;
                Ok(SimulationResult {
                    metrics,
                    series: None,
                })
            }
        }
    }
}

/// RMS errors as printed in the paper (Tables IV and VI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PublishedRms {
    /// RMS position error (x, y, z), mm.
    pub rms_position_mm: [f64; 3],
    /// RMS joint error (θ1, θ2, θ3), degrees.
    pub rms_joint_deg: [f64; 3],
}

/// Table IV, robust PID (eq. 32).
pub const TABLE_IV_ROBUST_PID: PublishedRms = PublishedRms {
    rms_position_mm: [0.539, 0.423, 0.370],
    rms_joint_deg: [0.095, 0.090, 0.092],
};
/// Table IV, method of ref. \[2\].
pub const TABLE_IV_ANGEL_VIOLA: PublishedRms = PublishedRms {
    rms_position_mm: [1.662, 1.388, 1.118],
    rms_joint_deg: [0.283, 0.268, 0.280],
};
/// Table VI, robust PID (eq. 32).
pub const TABLE_VI_ROBUST_PID: PublishedRms = PublishedRms {
    rms_position_mm: [0.518, 0.502, 0.449],
    rms_joint_deg: [0.225, 0.227, 0.226],
};
/// Table VI, method of ref. \[2\].
pub const TABLE_VI_ANGEL_VIOLA: PublishedRms = PublishedRms {
    rms_position_mm: [1.739, 1.570, 1.529],
    rms_joint_deg: [0.344, 0.343, 0.316],
};

/// The paper's row for a scenario kind and controller, if it printed one.
#[must_use]
pub fn published_rms(kind: ScenarioKind, controller: &Controller) -> Option<PublishedRms> {
    match (kind, controller) {
        (ScenarioKind::Nominal, Controller::RobustPid) => Some(TABLE_IV_ROBUST_PID),
        (ScenarioKind::Nominal, Controller::AngelViola) => Some(TABLE_IV_ANGEL_VIOLA),
        (ScenarioKind::Robustness, Controller::RobustPid) => Some(TABLE_VI_ROBUST_PID),
        (ScenarioKind::Robustness, Controller::AngelViola) => Some(TABLE_VI_ANGEL_VIOLA),
        _ => None,
    }
}
