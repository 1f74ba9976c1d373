//! The crate's single error type.

/// Everything that can go wrong in this crate.
///
/// Every variant carries the offending value and names what it belongs to, so a message can be
/// traced back to its input without a debugger. Joints are numbered **from 1**, as in the
/// paper's tables and in the errors of `delta-kinematics` and `robot-sim`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CtcError {
    /// A controller or design parameter is outside its valid range (or not finite).
    #[error("invalid parameter `{name}` = {value}: must be {expected}")]
    InvalidParameter {
        /// The parameter's name, e.g. `"kp"`, `"ti"`, `"sample_period"`, `"zeta"`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The requirement it violates, e.g. `"finite and > 0"`.
        expected: &'static str,
    },
    /// The continuous controller's parameters break the rule of the `controllers` crate.
    #[error("invalid controller: {source}")]
    InvalidController {
        /// The controller crate's error (names the parameter).
        #[from]
        source: controllers::ControllerError,
    },
    /// A lower bound was not strictly below its upper bound.
    #[error("invalid limit: lower bound {lower} must be < upper bound {upper}")]
    InvalidLimit {
        /// The lower bound given.
        lower: f64,
        /// The upper bound given.
        upper: f64,
    },
    /// An input to a controller step is NaN or infinite.
    #[error("non-finite input `{quantity}` at joint {joint}: {value}")]
    NonFiniteInput {
        /// Which input, e.g. `"error"`, `"measured position"`, `"reference acceleration"`.
        quantity: &'static str,
        /// The joint, numbered from 1 as in the paper's tables (1 for a single-loop controller).
        joint: usize,
        /// The value given.
        value: f64,
    },
    /// The controller's dynamics model failed at the measured state.
    #[cfg(feature = "ctc")]
    #[error("dynamics model failed: {0}")]
    Dynamics(#[from] delta_dynamics::DynamicsError),
    /// The computed torque is NaN or infinite (the model's terms are not finite there).
    #[error("non-finite computed torque at joint {joint}: {value}")]
    NonFiniteTorque {
        /// The joint, numbered from 1 as in the paper's tables.
        joint: usize,
        /// The computed value.
        value: f64,
    },
    /// A torque saturated and the model's inertia matrix `M̂` could not be Cholesky-factorised to
    /// map the saturation back to the realised acceleration (anti-windup).
    #[error("inertia matrix is not positive definite (needed to map torque saturation back)")]
    InertiaNotPositiveDefinite,
}
