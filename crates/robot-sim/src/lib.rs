#![doc = include_str!("../README.md")]

mod backlash;
mod effects;
mod engine;
mod error;
mod inputs;
mod law;
mod output;
mod plant;
mod reference;
mod timing;

pub use backlash::{BacklashDrive, GearBacklash};
pub use ctc_control;
pub use delta_dynamics;
pub use effects::{
    DigitalLaw, EncoderQuantisation, FrictionPlant, JointFriction, LoopEffects, StribeckFriction,
    TorqueRateLimit,
};
pub use engine::{DIVERGENCE_ANGLE, DIVERGENCE_RATE, Simulation};
pub use error::SimError;
pub use inputs::{
    FnDisturbance, FnNoise, MeasurementNoise, NoDisturbance, NoNoise, SinusoidalDisturbance,
    TorqueDisturbance, UniformNoise, check_noise_amplitude,
};
pub use law::ControlLaw;
pub use nalgebra;
pub use output::{SeriesRow, SeriesSink, SimulationResult, TimeSeries, TrackingMetrics};
pub use plant::{ModelPlant, NoTaskSpace, Plant, PlantEvaluation, TaskMap};
pub use reference::{ReferencePoint, ReferenceSource, ReferenceTrack};
pub use timing::Timing;
