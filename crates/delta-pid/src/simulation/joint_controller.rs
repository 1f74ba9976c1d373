//! Beyond the PID (issue 12): the fractional-order PID and the linear ADRC in the same
//! simulator, as one choice ([`JointController`]) run by [`Scenario::run_joint_controller`], and
//! the ADRC without the computed-torque inner loop ([`PlainAdrc`], [`Scenario::run_plain_adrc`]).

use ctc_control::{
    AdrcProposal, AdrcReference, CtcError, DiscreteAdrc, DiscreteFractionalPid, DiscretePid,
    JointAdrcs, JointFractionalPids, JointLaw, JointMeasurement, JointPids, JointReference,
    TorqueLimit,
};
use delta_dynamics::{DeltaDynamics, DynamicsModel};
use nalgebra::SVector;
use robot_sim::{ControlLaw, SeriesSink};

use super::controller::Controller;
use super::scenario::Scenario;
use super::{SimulationResult, TrackingMetrics};
use crate::Error;
use crate::controllers::{FractionalPid, LinearAdrc, OustaloupBand};

/// The per-joint law inside the computed-torque loop: the paper's PID, a FOPID or an ADRC.
///
/// ```
/// use delta_pid::controllers::LinearAdrc;
/// use delta_pid::control::AdrcReference;
/// use delta_pid::simulation::{Controller, JointController, Scenario};
/// let scenario = Scenario::nominal();
/// let pid = scenario.run_joint_controller(&JointController::Pid(Controller::RobustPid))?;
/// assert_eq!(pid.metrics, scenario.run(&Controller::RobustPid)?.metrics);
/// let adrc = JointController::Adrc {
///     design: LinearAdrc::new(40.0, 200.0, 1.0)?,
///     reference: AdrcReference::Derivatives,
/// };
/// let run = scenario.run_joint_controller(&adrc)?;
/// assert!(run.metrics.rms_position_mm.iter().all(|e| *e < 1.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum JointController {
    /// The filtered PID of eq. 22 ([`Scenario::run`]).
    Pid(Controller),
    /// The fractional-order PID, realised by Oustaloup's approximation over `band` and Tustin
    /// ([`DiscreteFractionalPid`]).
    Fopid {
        /// The continuous FOPID.
        gains: FractionalPid,
        /// The Oustaloup order and band ([`OustaloupBand::DELTA_1KHZ`] for the 1 kHz loop).
        band: OustaloupBand,
    },
    /// The linear ADRC ([`DiscreteAdrc`], current discrete ESO), b₀ = 1 in the CTC loop.
    Adrc {
        /// The continuous design (ωc, ωo, b₀).
        design: LinearAdrc,
        /// Which reference terms the law uses.
        reference: AdrcReference,
    },
}

impl JointController {
    /// A short name: the PID's ([`Controller::name`]), `"fopid"` or `"adrc"`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Pid(c) => c.name(),
            Self::Fopid { .. } => "fopid",
            Self::Adrc { .. } => "adrc",
        }
    }
}

impl From<Controller> for JointController {
    fn from(c: Controller) -> Self {
        Self::Pid(c)
    }
}

impl Scenario {
    /// Runs the closed loop with `controller` inside the computed-torque loop
    /// ([`Scenario::run_with`] with [`JointPids`], [`JointFractionalPids`] or [`JointAdrcs`],
    /// discretised at the scenario's controller rate).
    ///
    /// # Errors
    /// [`Error::Control`] if the law cannot be discretised; otherwise as [`Scenario::run_with`].
    pub fn run_joint_controller(
        &self,
        controller: &JointController,
    ) -> Result<SimulationResult, Error> {
        self.run_joint_controller_into(controller, None::<&mut ()>)
    }

    /// [`Scenario::run_joint_controller`], streamed into `sink` (see
    /// [`Scenario::run_with_streaming`]).
    ///
    /// # Errors
    /// As [`Scenario::run_joint_controller`] and [`Scenario::run_with_streaming`].
    pub fn run_joint_controller_streaming<S: SeriesSink<3, 3>>(
        &self,
        controller: &JointController,
        sink: &mut S,
    ) -> Result<TrackingMetrics, Error> {
        Ok(self
            .run_joint_controller_into(controller, Some(sink))?
            .metrics)
    }

    fn run_joint_controller_into<S: SeriesSink<3, 3>>(
        &self,
        controller: &JointController,
        sink: Option<&mut S>,
    ) -> Result<SimulationResult, Error> {
        let t = self.timing().control_period();
        match *controller {
            JointController::Pid(c) => self.run_with_into(
                JointPids::<3>::uniform(DiscretePid::new(c.gains(), t)?),
                sink,
            ),
            JointController::Fopid { gains, band } => self.run_with_into(
                JointFractionalPids::<3>::uniform(DiscreteFractionalPid::new(gains, band, t)?),
                sink,
            ),
            JointController::Adrc { design, reference } => self.run_with_into(
                JointAdrcs::<3>::uniform(DiscreteAdrc::new(design, t)?.with_reference(reference)),
                sink,
            ),
        }
    }

    /// Runs the ADRC **without** the computed-torque loop ([`PlainAdrc`]): each joint's law
    /// outputs torque, with b₀,ᵢ = 1/M̂ᵢᵢ(θd(0)) from the scenario's controller model at the
    /// start of the reference; gravity, coupling and the model error are all left to the
    /// observers. `design.b0()` is ignored.
    ///
    /// # Errors
    /// [`Error::Dynamics`] if the model fails at the start; [`Error::Control`] if the law cannot
    /// be discretised; otherwise as [`Scenario::run_control`].
    pub fn run_plain_adrc(
        &self,
        design: LinearAdrc,
        reference: AdrcReference,
        torque_limit: Option<TorqueLimit<3>>,
    ) -> Result<SimulationResult, Error> {
        self.run_plain_adrc_into(design, reference, torque_limit, None::<&mut ()>)
    }

    /// [`Scenario::run_plain_adrc`], streamed into `sink` (see
    /// [`Scenario::run_with_streaming`]).
    ///
    /// # Errors
    /// As [`Scenario::run_plain_adrc`] and [`Scenario::run_with_streaming`].
    pub fn run_plain_adrc_streaming<S: SeriesSink<3, 3>>(
        &self,
        design: LinearAdrc,
        reference: AdrcReference,
        torque_limit: Option<TorqueLimit<3>>,
        sink: &mut S,
    ) -> Result<TrackingMetrics, Error> {
        Ok(self
            .run_plain_adrc_into(design, reference, torque_limit, Some(sink))?
            .metrics)
    }

    fn run_plain_adrc_into<S: SeriesSink<3, 3>>(
        &self,
        design: LinearAdrc,
        reference: AdrcReference,
        torque_limit: Option<TorqueLimit<3>>,
        sink: Option<&mut S>,
    ) -> Result<SimulationResult, Error> {
        let model = DeltaDynamics::new(*self.trajectory().geometry(), *self.model_parameters());
        let start = self.reference().points()[0].theta;
        let mass = model.terms(&start, &SVector::zeros())?.mass;
        let t = self.timing().control_period();
        let mut laws = [DiscreteAdrc::new(design, t)?; 3];
        for (i, law) in laws.iter_mut().enumerate() {
            *law = DiscreteAdrc::new(design.with_b0(1.0 / mass[(i, i)])?, t)?
                .with_reference(reference);
        }
        let mut plain = PlainAdrc {
            laws: JointAdrcs::new(laws),
            torque_limit,
        };
        match sink {
            None => self.run_control(&mut plain),
            Some(sink) => Ok(SimulationResult {
                metrics: self.run_control_streaming(&mut plain, sink)?,
                series: None,
            }),
        }
    }
}

/// A linear ADRC per joint that outputs torque directly (no computed-torque loop): b₀,ᵢ is the
/// inverse of the joint's inertia, the torque is clamped to the optional limit, and each observer
/// is fed the clamped torque (anti-windup).
#[derive(Debug, Clone, PartialEq)]
pub struct PlainAdrc {
    laws: JointAdrcs<3>,
    torque_limit: Option<TorqueLimit<3>>,
}

impl PlainAdrc {
    /// The laws (b₀ in 1/(kg·m²)) and an optional torque limit.
    #[must_use]
    pub fn new(laws: JointAdrcs<3>, torque_limit: Option<TorqueLimit<3>>) -> Self {
        Self { laws, torque_limit }
    }
}

impl ControlLaw<3> for PlainAdrc {
    type Error = CtcError;

    fn reset(&mut self) {
        self.laws.reset();
    }

    fn torque(
        &mut self,
        measured: &JointMeasurement<3>,
        reference: &JointReference<3>,
    ) -> Result<SVector<f64, 3>, CtcError> {
        let proposals: [AdrcProposal; 3] = self.laws.propose(measured, reference);
        let tau = self.laws.limit(&proposals);
        if let Some(i) = tau.iter().position(|t| !t.is_finite()) {
            return Err(CtcError::NonFiniteTorque {
                joint: i + 1,
                value: tau[i],
            });
        }
        let tau = match &self.torque_limit {
            Some(l) => SVector::from_fn(|i, _| tau[i].clamp(-l.max()[i], l.max()[i])),
            None => tau,
        };
        self.laws.commit(proposals, &tau);
        Ok(tau)
    }
}
