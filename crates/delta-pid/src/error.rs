//! The facade's error type.

/// Everything that can go wrong in the paper's pipelines.
///
/// Errors of the component crates are wrapped as they are; the facade adds the conditions only it
/// can see (a diverging simulation at a given time). The facade does no I/O: files are the
/// application's (`delta-pid-cli`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Kinematics failed (unreachable pose, singular configuration, non-finite input).
    #[error(transparent)]
    Kinematics(#[from] crate::kinematics::KinematicsError),
    /// The dynamics model failed.
    #[error(transparent)]
    Dynamics(#[from] crate::dynamics::DynamicsError),
    /// A trajectory could not be built or sampled (unreachable or singular point, bad times).
    #[error(transparent)]
    Trajectory(#[from] crate::trajectory::TrajectoryError),
    /// Controller parameters break the rule of the `controllers` crate (names the parameter).
    #[error(transparent)]
    Controller(#[from] crate::controllers::ControllerError),
    /// A controller could not be built (invalid gains, sample period or limit).
    #[error(transparent)]
    Control(#[from] crate::control::CtcError),
    /// A closed-loop simulation failed (divergence, an invalid state, a failed controller step,
    /// each with the simulated time) or was given a bad setting.
    #[error(transparent)]
    Simulation(#[from] robot_sim::SimError),
    /// A parameter is out of range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// The loop analysis of `freqspec` failed (gains out of range, a loop without gain crossover).
    #[error(transparent)]
    Spec(#[from] crate::freqspec::FreqSpecError),
    /// The optimizer of `swarm-opt` failed (bad population or parameters, NaN from a problem).
    #[error(transparent)]
    Optimizer(#[from] crate::swarm_opt::Error),
    /// A local polish was started from a point that violates the constraints or the search box.
    #[error("start {x:?} is not feasible")]
    InfeasibleStart {
        /// The start's decision vector (for the paper's problem (Kp, Ti, Td)).
        x: Vec<f64>,
    },
    /// A name that is not one of the accepted ones (a tracking scenario, an aggregate).
    #[error("unknown {what} '{name}': expected {expected}")]
    UnknownName {
        /// What was being named.
        what: &'static str,
        /// The rejected name.
        name: String,
        /// The accepted names.
        expected: &'static str,
    },
    /// A tuning spec that no loop can meet or that is malformed (`tuning::PlantSpec`).
    #[error("spec {spec}: {value}: {reason}")]
    InvalidSpec {
        /// The spec's short name (`pm`, `gm`, `wc`, `ms`, `mt`, `d`, `e`, `flat`).
        spec: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// A tuning problem whose objective nothing bounds (an IAE without specs or integral
    /// action).
    #[error("objective {objective}: {reason}")]
    UnboundedTuning {
        /// The objective's name.
        objective: &'static str,
        /// Why it is unbounded.
        reason: &'static str,
    },
    /// A tuning objective that needs a spec the problem was not given (the flat-phase cost of
    /// eq. 24 without a phase-margin spec).
    #[error("objective {objective} needs the spec {spec}: {reason}")]
    MissingSpec {
        /// The objective's name.
        objective: &'static str,
        /// The missing spec's short name.
        spec: &'static str,
        /// What to give.
        reason: &'static str,
    },
}
