#![doc = include_str!("../README.md")]
#![no_std]

pub mod adrc;
#[cfg(feature = "ctc")]
pub mod ctc;
pub mod error;
pub mod joints;
pub mod law;
pub mod pid;

pub use adrc::{AdrcProposal, AdrcReference, DiscreteAdrc, JointAdrcs};
/// The controller parameterisations the discrete law is built from (re-exported).
pub use controllers;
pub use controllers::LinearAdrc;
pub use controllers::{ParallelPid, StandardPid};
#[cfg(feature = "ctc")]
pub use ctc::{ComputedTorque, FeedForward, TorqueLimit};
#[cfg(feature = "ctc")]
pub use delta_dynamics;
pub use error::CtcError;
pub use joints::{Joints, ScalarLaw};
pub use law::{JointLaw, JointMeasurement, JointReference};
pub use nalgebra;
pub use pid::{
    AntiWindup, DEFAULT_SAMPLE_PERIOD, DiscreteFractionalPid, DiscretePid, FractionalProposal,
    JointFractionalPids, JointPids, OutputLimit, PidProposal, ZTransferFunction,
};
