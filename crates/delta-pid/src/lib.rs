#![doc = include_str!("../README.md")]

mod error;
pub mod reproduction;
pub mod robustness;
pub mod simulation;
pub mod tuning;

pub use controllers;
pub use ctc_control as control;
pub use delta_dynamics as dynamics;
pub use delta_kinematics as kinematics;
pub use error::Error;
pub use freqspec;
pub use nalgebra;
pub use robot_sim;
pub use swarm_opt;
pub use traj_plan as trajectory;

/// The traits a user of the facade needs in scope.
pub mod prelude {
    pub use crate::control::JointLaw;
    pub use crate::dynamics::DynamicsModel;
    pub use crate::freqspec::{ClosedLoopStability, FrequencyResponse};
    pub use crate::simulation::{ControlLaw, MeasurementNoise, Plant, TaskMap, TorqueDisturbance};
    pub use crate::swarm_opt::{Algorithm, Problem};
}
