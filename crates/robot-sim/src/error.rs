//! The crate's single error type.

use delta_dynamics::DynamicsError;

/// Everything that can go wrong in setting up or running a simulation.
///
/// Failures during a run carry the simulated time at which they were detected, so a diverging
/// run is an error naming its time, never NaN metrics.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A setting is out of range (rate, substeps, noise amplitude, disturbance, reference).
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The setting's name, e.g. `"control_rate"`, `"substeps"`, `"noise_amplitude"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// The closed loop diverged: a state became non-finite or left its bound.
    #[error("simulation diverged at t = {time} s: {quantity} = {value}")]
    Diverged {
        /// Simulated time (s) at which the divergence was detected.
        time: f64,
        /// What diverged, e.g. `"joint angle"`, `"joint rate"`, `"joint acceleration"`.
        quantity: &'static str,
        /// The offending value (NaN or infinite when the quantity is not finite).
        value: f64,
    },
    /// The plant reached a state its model cannot evaluate (for a Delta robot: no forward
    /// kinematics, a singular Jacobian; for any model: a mass matrix that is not positive definite).
    #[error("simulation reached an invalid state at t = {time} s, theta = {theta:?} rad: {source}")]
    InvalidState {
        /// Simulated time (s).
        time: f64,
        /// The plant's joint coordinates there (rad, or m for a prismatic joint).
        theta: Vec<f64>,
        /// What the model reported.
        source: DynamicsError,
    },
    /// A joint left its limits ([`Simulation::with_joint_limits`](crate::Simulation::with_joint_limits)).
    #[error(
        "joint {joint} left its limits at t = {time} s: angle {angle} rad outside [{min}, {max}]"
    )]
    JointLimit {
        /// Simulated time (s).
        time: f64,
        /// The joint, numbered from 1 (the first one outside its limits).
        joint: usize,
        /// Its angle (rad, or m for a prismatic joint).
        angle: f64,
        /// Its lower limit.
        min: f64,
        /// Its upper limit.
        max: f64,
    },
    /// The control law failed during the run.
    #[error("controller failed at t = {time} s: {source}")]
    ControllerFailed {
        /// Simulated time (s).
        time: f64,
        /// What the law reported (for [`ComputedTorque`](ctc_control::ComputedTorque) a
        /// [`CtcError`](ctc_control::CtcError); downcast to inspect it).
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A streamed reference ([`ReferenceSource`](crate::ReferenceSource)) could not produce its
    /// next point.
    #[error("reference failed after t = {time} s: {source}")]
    ReferenceFailed {
        /// Simulated time (s) of the last tick that had its point.
        time: f64,
        /// What the source reported.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The [`SeriesSink`](crate::SeriesSink) of a streaming run refused a row.
    #[error("series sink failed at t = {time} s: {source}")]
    SinkFailed {
        /// Simulated time (s) of the row.
        time: f64,
        /// What the sink reported (downcast to inspect it).
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

impl SimError {
    /// `InvalidParameter` unless `value` is finite and `> 0`.
    pub(crate) fn check_positive(
        name: &'static str,
        value: f64,
        unit: &'static str,
    ) -> Result<f64, Self> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(Self::InvalidParameter {
                name,
                value,
                reason: unit,
            })
        }
    }
}
