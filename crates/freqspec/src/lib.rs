#![doc = include_str!("../README.md")]

mod adrc;
pub mod analysis;
mod bode;
mod delay;
mod error;
mod fopid;
mod lti;
mod margins;
pub mod nyquist;
mod pade;
mod pid;
mod pid_loop;
mod poly;
mod quadrature;
mod response;
mod sampled;
mod spec;
pub mod step;
mod tf;

pub use adrc::AdrcReferencePath;
pub use analysis::{Crossing, Crossings, FrequencyGrid, INLINE_CROSSINGS, Margins, Peak};
pub use bode::{LogSpace, LoopPoint, LoopResponse, loop_response};
/// The controller parameterisations (one crate owns them; re-exported here).
pub use controllers;
pub use controllers::{
    ANGEL_VIOLA_2018_PRINTED, ControllerError, EQ23_FILTER_RATIO, FractionalPid, LinearAdrc,
    Oustaloup, OustaloupBand, ParallelPid, ROBUST_PID_EQ32, StandardPid, angel_viola_2018,
    eq23_filter,
};
pub use delay::{Delay, DelayedPlant};
pub use error::{FreqSpecError, Result};
pub use lti::{feedback, polynomial_roots};
pub use margins::{
    DiskMargin, GridSamples, LoopMargins, MarginOptions, MarginWorkspace, all_margins, delay_margin,
};
pub use num_complex::Complex64;
pub use nyquist::{
    NyquistChecked, NyquistReport, OpenLoopPoles, nyquist, nyquist_stability, routh_hurwitz,
};
pub use pade::MAX_PADE_ORDER;
pub use pid_loop::PidLoop;
pub use response::{
    ClosedLoopStability, DoubleIntegrator, FrequencyResponse, PHASE_ANCHOR_OMEGA, Series,
    Stability, Unchecked,
};
pub use sampled::{MAX_ZOH_ORDER, Tustin, ZohPlant, nyquist_grid};
pub use spec::{
    Constraint, ConstraintKind, Constraints, LoopSpec, LoopSpecBuilder, MAX_CONSTRAINTS, SpecReport,
};
pub use step::{
    MAX_STEP_SAMPLES, StepInput, StepMetrics, StepOptions, StepResponse, StepWorkspace,
    load_disturbance_step, reference_step,
};
pub use tf::TransferFunction;
