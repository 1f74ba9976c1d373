#![doc = include_str!("../README.md")]

pub mod benchmarks;
pub mod cmaes;
pub mod de;
pub mod defaults;
pub mod handling;
pub mod indicators;
pub mod jde;
pub mod lshade;
pub mod multi_benchmarks;
pub mod nelder_mead;
pub mod nsga2;
pub mod pso;
pub mod psode;
pub mod suite;

mod algorithm;
mod error;
mod multi;
mod multi_runner;
mod params;
mod population;
mod problem;
mod runner;
mod state;
mod uniform;
mod wrappers;

pub use algorithm::{Algorithm, AnyAlgorithm, AnyState};
pub use cmaes::{CmaEs, CmaState, CmaStop, EigenSchedule};
pub use de::{De, DeSettings, DeStrategy};
pub use error::Error;
pub use handling::{BoundaryHandling, ConstraintHandling, EpsilonLevel};
pub use jde::{Jde, JdeState};
pub use lshade::{Lshade, LshadeState, LshadeVariant};
pub use multi::{MultiProblem, validate_multi_problem};
pub use multi_runner::{FrontPoint, FrontRecord, MultiObserver, MultiReport, MultiRunner};
pub use nelder_mead::{InitialStep, NelderMead, Simplex};
pub use nsga2::{Nsga2, Nsga2State};
pub use population::{Population, Rows, TrialRow};
pub use problem::{Parallel, Problem, evaluate_point, validate_problem};
pub use pso::{Pso, PsoSettings};
pub use psode::{PsoDe, UpdateOrder};
pub use runner::{GenerationRecord, Monitor, Observer, PolishReport, Report, Runner, Termination};
pub use state::State;
pub use wrappers::{FnProblem, Integral, NoConstraints, problem_fn};

/// The random-number crates of the public API (`Rng` bounds, [`Runner::with_rng`]), re-exported
/// so that users name the same versions.
pub use rand;
pub use rand_chacha;
pub use rand_chacha::ChaCha8Rng;
