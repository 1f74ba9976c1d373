//! The crate's single error type.

use std::string::String;
use std::vec::Vec;

/// Everything that can go wrong in `swarm-opt`: bad bounds, bad parameters, a user objective
/// returning NaN, or a state that does not belong to the problem it is stepped with.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The problem has no variables (`bounds()` is empty or `dimension()` is 0).
    #[error("the problem has no variables (empty bounds)")]
    EmptyBounds,
    /// `dimension()` and `bounds().len()` disagree.
    #[error("dimension() is {dimension} but bounds() has {bounds} entries")]
    DimensionMismatch {
        /// What `Problem::dimension` returned.
        dimension: usize,
        /// How many bounds `Problem::bounds` returned.
        bounds: usize,
    },
    /// A lower or upper bound is NaN or infinite.
    #[error("bound {index} is not finite: [{lower}, {upper}]")]
    NonFiniteBounds {
        /// Variable index.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A lower bound is above its upper bound (equal bounds are allowed: the variable is frozen).
    #[error("bound {index} is inverted: lower {lower} must be <= upper {upper}")]
    InvertedBounds {
        /// Variable index.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// The population is too small for the algorithm (DE and PSO-DE need at least 4).
    #[error("population {population} is too small: {algorithm} needs at least {minimum}")]
    PopulationTooSmall {
        /// The requested population size.
        population: usize,
        /// The smallest population the algorithm accepts.
        minimum: usize,
        /// The algorithm's name.
        algorithm: &'static str,
    },
    /// A scalar parameter (F, CR, χ, c1, c2, velocity clamp, ...) is outside its valid range.
    #[error("parameter {name} = {value} is outside its valid range {range}")]
    ParameterOutOfRange {
        /// The parameter's name, e.g. `"F"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The valid range, in interval notation, e.g. `"(0, 2]"`.
        range: &'static str,
    },
    /// The user's objective returned NaN.
    #[error("the objective returned NaN at {point:?}")]
    NanObjective {
        /// The point where it happened.
        point: Vec<f64>,
    },
    /// The user's constraint function returned NaN for constraint `index`.
    #[error("constraint {index} returned NaN at {point:?}")]
    NanConstraint {
        /// The point where it happened.
        point: Vec<f64>,
        /// The constraint's index.
        index: usize,
    },
    /// A state was stepped with a problem of another shape.
    #[error(
        "state has dimension {state_dimension} and {state_constraints} constraints, problem has {problem_dimension} and {problem_constraints}"
    )]
    StateMismatch {
        /// Dimension stored in the state.
        state_dimension: usize,
        /// Constraint count stored in the state.
        state_constraints: usize,
        /// Dimension of the problem.
        problem_dimension: usize,
        /// Constraint count of the problem.
        problem_constraints: usize,
    },
    /// A start point of the wrong length or with a non-finite coordinate.
    #[error("start point {start:?} does not fit a problem of dimension {dimension}")]
    StartMismatch {
        /// The problem's dimension.
        dimension: usize,
        /// The start given.
        start: Vec<f64>,
    },
    /// More start points than the population has members.
    #[error("{starts} start points given for a population of {population}")]
    TooManyStarts {
        /// How many start points were given.
        starts: usize,
        /// The population size.
        population: usize,
    },
    /// A start point outside the search box.
    #[error("start point {point}: variable {variable} = {value} is outside [{lower}, {upper}]")]
    StartOutOfBounds {
        /// The point's index among the starts.
        point: usize,
        /// The variable's index.
        variable: usize,
        /// Its value.
        value: f64,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// An algorithm that cannot start from user points was given some.
    #[error("{algorithm} does not take start points")]
    StartsUnsupported {
        /// The algorithm's name.
        algorithm: &'static str,
    },
    /// An [`AnyAlgorithm`](crate::AnyAlgorithm) was stepped with the state of another kind of
    /// algorithm (a population for Nelder–Mead, a simplex for PSO).
    #[error("{algorithm} cannot step this kind of state")]
    WrongState {
        /// The algorithm's name.
        algorithm: &'static str,
    },
    /// An algorithm name that [`AnyAlgorithm`](crate::AnyAlgorithm)'s `FromStr` does not know.
    #[error(
        "unknown algorithm {name:?}: expected one of \"pso\", \"de\", \"pso-de\", \"nelder-mead\", \"cmaes\", \"jde\", \"lshade\""
    )]
    UnknownAlgorithm {
        /// The name given.
        name: String,
    },
    /// The runner was given no way to stop (every termination criterion disabled).
    #[error("no termination criterion is set: give at least a generation or evaluation budget")]
    NoTermination,
    /// A multi-objective problem or indicator was given an objective count it does not support
    /// (a problem with no objectives; a hypervolume in more than 3 objectives).
    #[error("{objectives} objectives given: {what} supports {supported}")]
    UnsupportedObjectives {
        /// The number of objectives given.
        objectives: usize,
        /// What refused it (`"MultiProblem"`, `"hypervolume"`).
        what: &'static str,
        /// The supported counts, e.g. `"1 to 3"`.
        supported: &'static str,
    },
    /// A slice given to a multi-objective routine has the wrong length (a reference point with
    /// another number of objectives than the points, a point set not a whole number of rows).
    #[error("{what} has length {found}, expected {expected}")]
    LengthMismatch {
        /// Which argument.
        what: &'static str,
        /// The length needed.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A multi-objective value (an objective of a point, a coordinate of a reference point or
    /// front) is NaN, where an indicator or the algorithm cannot rank it.
    #[error("{what} contains NaN at index {index}")]
    NanValue {
        /// Which argument.
        what: &'static str,
        /// The first offending index.
        index: usize,
    },
    /// A benchmark function name that the suite does not know.
    #[error("unknown benchmark function {name:?}")]
    UnknownFunction {
        /// The name given.
        name: String,
    },
}
