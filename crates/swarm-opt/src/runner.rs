//! The runner: owns the RNG, termination, the observers, the per-generation history and an
//! optional local polish; generic over the algorithm's state (argmin's `Executor`).

use crate::handling::deb_better;
use crate::nelder_mead::NelderMead;
use crate::{Algorithm, Error, Problem, State, defaults};
use core::ops::ControlFlow;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Termination {
    /// The generation budget was used up.
    MaxGenerations,
    /// The evaluation budget was reached (checked between generations, so a run may overshoot
    /// it by up to one generation's evaluations).
    MaxEvaluations,
    /// A feasible point with objective ≤ the target was found.
    TargetReached,
    /// The best point did not improve for the given number of generations.
    Stagnation,
    /// The algorithm reported convergence by its own criterion ([`State::is_converged`]).
    Converged,
    /// A monitor asked to stop ([`Runner::monitor`]).
    Stopped,
    /// The members' objectives collapsed: `mean − best ≤ atol + rtol·|best|`
    /// ([`Runner::tolerance_f`]).
    FunctionTolerance,
    /// The members' spread fell to the tolerance ([`Runner::tolerance_x`]).
    SpreadTolerance,
    /// The wall-clock limit passed ([`Runner::time_limit`]).
    TimeLimit,
}

/// One row of the history, recorded after initialisation (generation 0) and after every step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GenerationRecord {
    /// Completed generations.
    pub generation: usize,
    /// Objective of the best point so far.
    pub best_objective: f64,
    /// Total constraint violation of the best point so far (0 when feasible).
    pub best_violation: f64,
    /// Mean objective over the personal bests (DE: the population).
    pub mean_objective: f64,
    /// Fraction of the personal bests that are feasible.
    pub feasible_fraction: f64,
    /// Evaluations so far.
    pub evaluations: usize,
}

impl GenerationRecord {
    /// The record of a state as it stands.
    #[must_use]
    pub fn of<S: State + ?Sized>(state: &S) -> Self {
        Self {
            generation: state.generation(),
            best_objective: state.best_objective(),
            best_violation: state.best_violation(),
            mean_objective: state.mean_objective(),
            feasible_fraction: state.feasible_fraction(),
            evaluations: state.evaluations(),
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Report {
    /// The best point found (by Deb's rules).
    pub x: Vec<f64>,
    /// Its objective.
    pub objective: f64,
    /// Its constraint values `g_k(x)`.
    pub constraints: Vec<f64>,
    /// Its total violation `Σ max(0, g_k)`.
    pub violation: f64,
    /// Whether every `g_k(x) ≤ 0`.
    pub feasible: bool,
    /// Objective evaluations used, including every resampling retry.
    pub evaluations: usize,
    /// Generations completed.
    pub generations: usize,
    /// Why the run stopped.
    pub termination: Termination,
    /// One record per generation, starting with generation 0 (of the main run; the polish has
    /// no records).
    pub history: Vec<GenerationRecord>,
    /// What the local polish did, if one was asked for ([`Runner::polish`]).
    pub polish: Option<PolishReport>,
}

/// The local polish of a run ([`Runner::polish`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PolishReport {
    /// Evaluations the polish used (included in [`Report::evaluations`]).
    pub evaluations: usize,
    /// Simplex iterations.
    pub iterations: usize,
    /// Whether the polished point replaced the run's best (strictly better by Deb's rules).
    pub improved: bool,
}

/// An observer: called with each new history record and the state it describes.
pub type Observer<'o, S> = Box<dyn FnMut(&GenerationRecord, &S) + 'o>;

/// A monitor: an observer that can stop the run by returning [`ControlFlow::Break`].
pub type Monitor<'o, S> = Box<dyn FnMut(&GenerationRecord, &S) -> ControlFlow<()> + 'o>;

/// Runs an [`Algorithm`] on a [`Problem`] until a termination criterion holds.
///
/// Defaults: seed 0 (ChaCha8), 50 generations (Table II), no evaluation budget, no target, no
/// stagnation limit, no polish. The criteria are checked after initialisation and after every
/// generation, in the order target, convergence (the algorithm's own), stagnation, evaluations,
/// generations. Observers are called in the order they were added; adding one keeps the others.
///
/// # Example
/// ```
/// use swarm_opt::{PsoDe, Runner, Termination, benchmarks::Sphere};
/// let mut seen = 0;
/// let report = Runner::new(Sphere::new(3), PsoDe::default())
///     .seed(42)
///     .max_generations(200)
///     .target(1e-10)
///     .unwrap()
///     .observer(|_record, _state| seen += 1)
///     .observer(|record, _state| assert!(record.best_objective.is_finite()))
///     .run()
///     .unwrap();
/// assert_eq!(report.termination, Termination::TargetReached);
/// assert!(report.feasible && report.objective <= 1e-10);
/// assert_eq!(report.history.len(), report.generations + 1);
/// assert_eq!(seen, report.history.len());
/// ```
pub struct Runner<'o, P, A: Algorithm, R = ChaCha8Rng> {
    problem: P,
    algorithm: A,
    rng: R,
    max_generations: Option<usize>,
    max_evaluations: Option<usize>,
    target: Option<f64>,
    stagnation: Option<usize>,
    observers: Vec<Observer<'o, A::State>>,
    polish: Option<NelderMead>,
    starts: Vec<f64>,
    stops: Stops<'o, A::State>,
}

/// The optional stopping rules beyond the budgets (kept together so `with_rng` moves them at once).
struct Stops<'o, S> {
    monitors: Vec<Monitor<'o, S>>,
    tolerance_f: Option<(f64, f64)>,
    tolerance_x: Option<f64>,
    time_limit: Option<Duration>,
}

impl<S> Default for Stops<'_, S> {
    fn default() -> Self {
        Self {
            monitors: Vec::new(),
            tolerance_f: None,
            tolerance_x: None,
            time_limit: None,
        }
    }
}

impl<P, A, R> core::fmt::Debug for Runner<'_, P, A, R>
where
    P: core::fmt::Debug,
    A: Algorithm + core::fmt::Debug,
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Runner")
            .field("problem", &self.problem)
            .field("algorithm", &self.algorithm)
            .field("max_generations", &self.max_generations)
            .field("max_evaluations", &self.max_evaluations)
            .field("target", &self.target)
            .field("stagnation", &self.stagnation)
            .field("observers", &self.observers.len())
            .field("polish", &self.polish)
            .field("monitors", &self.stops.monitors.len())
            .field("tolerance_f", &self.stops.tolerance_f)
            .field("tolerance_x", &self.stops.tolerance_x)
            .field("time_limit", &self.stops.time_limit)
            .finish_non_exhaustive()
    }
}

impl<'o, P: Problem, A: Algorithm> Runner<'o, P, A> {
    /// A runner with the defaults above.
    #[must_use]
    pub fn new(problem: P, algorithm: A) -> Self {
        Self {
            problem,
            algorithm,
            rng: ChaCha8Rng::seed_from_u64(0),
            max_generations: Some(defaults::GENERATIONS),
            max_evaluations: None,
            target: None,
            stagnation: None,
            observers: Vec::new(),
            polish: None,
            starts: Vec::new(),
            stops: Stops::default(),
        }
    }

    /// Seeds the ChaCha8 generator.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
        self
    }
}

impl<'o, P: Problem, A: Algorithm, R: Rng> Runner<'o, P, A, R> {
    /// Uses another random generator.
    #[must_use]
    pub fn with_rng<R2: Rng>(self, rng: R2) -> Runner<'o, P, A, R2> {
        Runner {
            problem: self.problem,
            algorithm: self.algorithm,
            rng,
            max_generations: self.max_generations,
            max_evaluations: self.max_evaluations,
            target: self.target,
            stagnation: self.stagnation,
            observers: self.observers,
            polish: self.polish,
            starts: self.starts,
            stops: self.stops,
        }
    }

    /// Stops after `generations` generations (0: return the initial population's best).
    #[must_use]
    pub fn max_generations(mut self, generations: usize) -> Self {
        self.max_generations = Some(generations);
        self
    }

    /// Removes the generation budget (then an evaluation budget is required).
    #[must_use]
    pub fn unlimited_generations(mut self) -> Self {
        self.max_generations = None;
        self
    }

    /// Stops once `evaluations` objective evaluations have been used.
    #[must_use]
    pub fn max_evaluations(mut self, evaluations: usize) -> Self {
        self.max_evaluations = Some(evaluations);
        self
    }

    /// Stops once a feasible point with objective ≤ `target` is found.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for NaN.
    pub fn target(mut self, target: f64) -> Result<Self, Error> {
        if target.is_nan() {
            return Err(Error::ParameterOutOfRange {
                name: "target",
                value: target,
                range: "not NaN",
            });
        }
        self.target = Some(target);
        Ok(self)
    }

    /// Stops when the best point has not improved (Deb's rules, strictly) for `generations`
    /// consecutive generations.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for 0.
    pub fn stagnation(mut self, generations: usize) -> Result<Self, Error> {
        if generations == 0 {
            return Err(Error::ParameterOutOfRange {
                name: "stagnation",
                value: 0.0,
                range: "[1, inf)",
            });
        }
        self.stagnation = Some(generations);
        Ok(self)
    }

    /// Adds an observer, called with every history record and the state it describes (a
    /// plugin: progress bars, logging, plots). Observers already added are kept and called
    /// first.
    #[must_use]
    pub fn observer(mut self, observer: impl FnMut(&GenerationRecord, &A::State) + 'o) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    /// Adds a monitor: an observer that stops the run by returning [`ControlFlow::Break`]
    /// ([`Termination::Stopped`]; the report is that of the state it saw). Called after the
    /// observers, in the order added.
    ///
    /// ```
    /// use core::ops::ControlFlow;
    /// use swarm_opt::{De, Runner, Termination, benchmarks::Sphere};
    /// let r = Runner::new(Sphere::new(2), De::default())
    ///     .max_generations(100)
    ///     .monitor(|rec, _| if rec.generation == 7 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) })
    ///     .run()?;
    /// assert_eq!((r.termination, r.generations), (Termination::Stopped, 7));
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    #[must_use]
    pub fn monitor(
        mut self,
        monitor: impl FnMut(&GenerationRecord, &A::State) -> ControlFlow<()> + 'o,
    ) -> Self {
        self.stops.monitors.push(Box::new(monitor));
        self
    }

    /// Stops when the members' objectives have collapsed onto the best, `mean − best ≤ atol +
    /// rtol·|best|` with a feasible best (scipy's `tol`/`atol`, on [`State::mean_objective`]:
    /// the personal bests, DE's population, CMA-ES's last samples, the simplex' vertices).
    /// A state with a single member never has a spread of objectives, so this fires at once
    /// for it.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for a negative or non-finite tolerance.
    pub fn tolerance_f(mut self, atol: f64, rtol: f64) -> Result<Self, Error> {
        for (name, value) in [("atol", atol), ("rtol", rtol)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::ParameterOutOfRange {
                    name,
                    value,
                    range: "[0, inf)",
                });
            }
        }
        self.stops.tolerance_f = Some((atol, rtol));
        Ok(self)
    }

    /// Stops when the members' spread ([`State::spread`]: the widest `max − min` over the
    /// variables, in the problem's units) is at most `tolerance`. States without a population
    /// (Nelder–Mead, CMA-ES, whose own TolX applies) report no spread, and this never fires.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for a negative or non-finite tolerance.
    pub fn tolerance_x(mut self, tolerance: f64) -> Result<Self, Error> {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(Error::ParameterOutOfRange {
                name: "tolerance_x",
                value: tolerance,
                range: "[0, inf)",
            });
        }
        self.stops.tolerance_x = Some(tolerance);
        Ok(self)
    }

    /// Stops once `limit` of wall-clock time has passed since `run` began (checked between
    /// generations, after the other criteria). **A wall-clock limit breaks determinism**: where
    /// the run stops depends on the machine's speed and load, so the same seed can give
    /// different results; everything up to the stop is still the seeded sequence.
    #[must_use]
    pub fn time_limit(mut self, limit: Duration) -> Self {
        self.stops.time_limit = Some(limit);
        self
    }

    /// After the run terminates, polishes its best point with `polish` (Nelder–Mead from that
    /// point, to its own convergence or evaluation budget; like scipy's `polish=True`). The
    /// polished point replaces the run's best if it is strictly better by Deb's rules; the
    /// report's evaluations include the polish's, its history and generations are the run's.
    #[must_use]
    pub fn polish(mut self, polish: NelderMead) -> Self {
        self.polish = Some(polish);
        self
    }

    /// Starts from user points (scipy's `x0`): `points` holds `k` points row-major
    /// (`k × dimension`), placed in the first `k` members of a population (the rest drawn at
    /// random) or, for Nelder–Mead, the single start. Checked by `run`
    /// ([`Algorithm::init_from`]).
    ///
    /// ```
    /// use swarm_opt::{Error, Jde, Runner, benchmarks::Sphere};
    /// let r = Runner::new(Sphere::new(2), Jde::default()).starts(&[0.0, 0.0]).max_generations(0).run()?;
    /// assert_eq!(r.objective, 0.0);
    /// let e = Runner::new(Sphere::new(2), Jde::default()).starts(&[0.0]).run().unwrap_err();
    /// assert!(matches!(e, Error::StartMismatch { .. }));
    /// # Ok::<(), Error>(())
    /// ```
    #[must_use]
    pub fn starts(mut self, points: &[f64]) -> Self {
        self.starts = points.to_vec();
        self
    }

    /// Runs to termination.
    ///
    /// # Errors
    /// [`Error::NoTermination`] without a generation or evaluation budget; any error of the
    /// algorithm's `init`/`step` (bad bounds or parameters, NaN from the problem).
    pub fn run(self) -> Result<Report, Error> {
        self.run_with_state().map(|(report, _)| report)
    }

    /// Runs to termination and also returns the algorithm's final state (before any polish).
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn run_with_state(mut self) -> Result<(Report, A::State), Error> {
        if self.max_generations.is_none() && self.max_evaluations.is_none() {
            return Err(Error::NoTermination);
        }
        let started = Instant::now();
        let mut state = self
            .algorithm
            .init_from(&self.problem, &self.starts, &mut self.rng)?;
        let mut history = Vec::with_capacity(self.max_generations.map_or(64, |g| g + 1));
        let mut since_improvement = 0usize;
        let mut last = (state.best_objective(), state.best_violation());
        let termination = loop {
            let record = GenerationRecord::of(&state);
            history.push(record);
            for observer in &mut self.observers {
                observer(&record, &state);
            }
            let mut stop = false;
            for monitor in &mut self.stops.monitors {
                stop |= monitor(&record, &state).is_break();
            }
            if stop {
                break Termination::Stopped;
            }
            let hit_target = self
                .target
                .is_some_and(|t| state.best_is_feasible() && state.best_objective() <= t);
            if hit_target {
                break Termination::TargetReached;
            }
            if state.is_converged() {
                break Termination::Converged;
            }
            if self.stagnation.is_some_and(|k| since_improvement >= k) {
                break Termination::Stagnation;
            }
            let best = state.best_objective();
            if self.stops.tolerance_f.is_some_and(|(atol, rtol)| {
                state.best_is_feasible()
                    && state.mean_objective() - best <= atol + rtol * best.abs()
            }) {
                break Termination::FunctionTolerance;
            }
            if self
                .stops
                .tolerance_x
                .is_some_and(|t| state.spread().is_some_and(|s| s <= t))
            {
                break Termination::SpreadTolerance;
            }
            if let Some(t) = budget_spent(
                self.max_generations,
                self.max_evaluations,
                state.generation(),
                state.evaluations(),
            ) {
                break t;
            }
            if self
                .stops
                .time_limit
                .is_some_and(|limit| started.elapsed() >= limit)
            {
                break Termination::TimeLimit;
            }
            self.algorithm
                .step(&self.problem, &mut state, &mut self.rng)?;
            let now = (state.best_objective(), state.best_violation());
            if deb_better(now.0, now.1, last.0, last.1) {
                since_improvement = 0;
                last = now;
            } else {
                since_improvement += 1;
            }
        };
        let mut report = Report {
            x: state.best_position().to_vec(),
            objective: state.best_objective(),
            constraints: state.best_constraints().to_vec(),
            violation: state.best_violation(),
            feasible: state.best_is_feasible(),
            evaluations: state.evaluations(),
            generations: state.generation(),
            termination,
            history,
            polish: None,
        };
        if let Some(nm) = self.polish {
            let mut simplex = nm.init_at(&self.problem, &report.x)?;
            while !simplex.is_converged() {
                nm.step_simplex(&self.problem, &mut simplex)?;
            }
            let improved = deb_better(
                simplex.best_objective(),
                simplex.best_violation(),
                report.objective,
                report.violation,
            );
            if improved {
                report.x.copy_from_slice(simplex.best_position());
                report.objective = simplex.best_objective();
                report
                    .constraints
                    .copy_from_slice(simplex.best_constraints());
                report.violation = simplex.best_violation();
                report.feasible = simplex.best_is_feasible();
            }
            report.evaluations += simplex.evaluations();
            report.polish = Some(PolishReport {
                evaluations: simplex.evaluations(),
                iterations: simplex.generation(),
                improved,
            });
        }
        Ok((report, state))
    }
}

/// The budget criteria shared by [`Runner`] and [`MultiRunner`](crate::MultiRunner): evaluations
/// first, then generations.
pub(crate) fn budget_spent(
    max_generations: Option<usize>,
    max_evaluations: Option<usize>,
    generation: usize,
    evaluations: usize,
) -> Option<Termination> {
    if max_evaluations.is_some_and(|e| evaluations >= e) {
        Some(Termination::MaxEvaluations)
    } else if max_generations.is_some_and(|g| generation >= g) {
        Some(Termination::MaxGenerations)
    } else {
        None
    }
}
