//! The tuning configuration (builder) and the outcome of one run. The optimizer and all its
//! settings are swarm-opt's own [`AnyAlgorithm`] (validated there, once).

use crate::Error;
use crate::controllers::StandardPid;
use crate::freqspec::{LoopSpec, SpecReport};
use crate::swarm_opt::{
    AnyAlgorithm, AnyState, ConstraintHandling, GenerationRecord, Population, Runner, State,
    defaults,
};
use crate::tuning::gains::GainBounds;
use crate::tuning::generic::{Parameterisation, TuningObjective, TuningProblem, TuningReport};
use crate::tuning::problem::SearchScale;
use core::ops::ControlFlow;

/// Everything that defines one tuning run; [`TuningConfig::paper`] is the paper's setting.
///
/// Defaults (Table II, section 4.1, PAPER-NOTES points 11–13 and 15): PSO-DE with Table II's
/// settings ([`PsoDe::TABLE_II`](crate::swarm_opt::PsoDe::TABLE_II): NP = 50, χ = 0.72984,
/// c1 = c2 = 2.05, F = 0.5, CR = 0.9, Deb's feasibility rules), seed 0, 50 generations, specs
/// (a)–(e) of [`LoopSpec::paper`], the bounds of [`GainBounds::paper`], the linear search scale.
///
/// # Example
/// ```
/// use delta_pid::swarm_opt::PsoDe;
/// use delta_pid::tuning::TuningConfig;
/// let outcome = TuningConfig::paper()
///     .algorithm(PsoDe::default().into())
///     .seed(7)
///     .population(20)?
///     .generations(20)
///     .tune()?;
/// assert!(outcome.feasible);
/// // Spec (a) and (b), re-read from the returned report.
/// assert!(outcome.report.phase_margin_deg >= 45.0);
/// assert!((50.0..=150.0).contains(&outcome.report.gain_crossover));
/// assert_eq!(outcome.history.len(), 21);
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TuningConfig {
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
    bounds: GainBounds,
    spec: LoopSpec,
    scale: SearchScale,
}

impl Default for TuningConfig {
    fn default() -> Self {
        Self::paper()
    }
}

impl TuningConfig {
    /// The paper's setting (see the type's docs).
    #[must_use]
    pub fn paper() -> Self {
        Self {
            algorithm: AnyAlgorithm::default(),
            seed: 0,
            generations: defaults::GENERATIONS,
            bounds: GainBounds::paper(),
            spec: LoopSpec::paper(),
            scale: SearchScale::Linear,
        }
    }

    /// The optimizer with all its settings (population, coefficients, strategy, boundary and
    /// constraint handling, update order; validated by swarm-opt).
    #[must_use]
    pub fn algorithm(mut self, algorithm: AnyAlgorithm) -> Self {
        self.algorithm = algorithm;
        self
    }

    /// The seed of the ChaCha8 generator (same seed, same bits).
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The population size NP of the chosen algorithm (Table II: 50; no effect on Nelder–Mead).
    ///
    /// # Errors
    /// [`Error::Optimizer`] below the algorithm's minimum (1 for PSO, 4 for DE and PSO-DE).
    pub fn population(mut self, population: usize) -> Result<Self, Error> {
        self.algorithm = self.algorithm.with_population(population)?;
        Ok(self)
    }

    /// The number of generations after initialisation (Table II: 50; 0 returns the best of the
    /// initial population).
    #[must_use]
    pub fn generations(mut self, generations: usize) -> Self {
        self.generations = generations;
        self
    }

    /// The search box of (Kp, Ti, Td).
    #[must_use]
    pub fn bounds(mut self, bounds: GainBounds) -> Self {
        self.bounds = bounds;
        self
    }

    /// The loop specification (a)–(e).
    #[must_use]
    pub fn spec(mut self, spec: LoopSpec) -> Self {
        self.spec = spec;
        self
    }

    /// How infeasible candidates are treated: Deb's rules (default) or the paper's
    /// resample-until-feasible of steps 2, 6 and 13 (bounded).
    #[must_use]
    pub fn constraint_handling(mut self, constraints: ConstraintHandling) -> Self {
        self.algorithm = self.algorithm.with_constraint_handling(constraints);
        self
    }

    /// The search scale: the paper's (Kp, Ti, Td) (default) or their logarithms.
    #[must_use]
    pub fn scale(mut self, scale: SearchScale) -> Self {
        self.scale = scale;
        self
    }

    /// The chosen algorithm and its settings.
    #[must_use]
    pub fn optimizer(&self) -> AnyAlgorithm {
        self.algorithm
    }
    /// The seed.
    #[must_use]
    pub fn seed_value(&self) -> u64 {
        self.seed
    }
    /// NP of the chosen algorithm (`None` for Nelder–Mead).
    #[must_use]
    pub fn population_size(&self) -> Option<usize> {
        self.algorithm.population()
    }
    /// The generation budget.
    #[must_use]
    pub fn generation_budget(&self) -> usize {
        self.generations
    }
    /// The search box.
    #[must_use]
    pub fn gain_bounds(&self) -> GainBounds {
        self.bounds
    }
    /// The specification.
    #[must_use]
    pub fn loop_spec(&self) -> &LoopSpec {
        &self.spec
    }
    /// The constraint handling of the chosen algorithm (`None` for Nelder–Mead's barrier).
    #[must_use]
    pub fn constraint_handling_rule(&self) -> Option<ConstraintHandling> {
        self.algorithm.constraint_handling()
    }
    /// The search scale.
    #[must_use]
    pub fn search_scale(&self) -> SearchScale {
        self.scale
    }

    /// The optimisation problem this configuration describes.
    #[must_use]
    pub fn problem(&self) -> TuningProblem {
        TuningProblem::new(self.spec, self.bounds).with_scale(self.scale)
    }

    /// Runs the optimizer; see [`tune`].
    ///
    /// # Errors
    /// As [`tune`].
    pub fn tune(&self) -> Result<TuningOutcome, Error> {
        tune(self)
    }
}

/// The result of one tuning run: of the paper's problem by default, of any
/// [`TuningProblem<P, O>`](TuningProblem) as `TuningOutcome<P::Controller, O::Report>`
/// ([`tune_problem`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TuningOutcome<C = StandardPid, R = SpecReport> {
    /// The algorithm that produced it, with its settings.
    pub algorithm: AnyAlgorithm,
    /// The seed.
    pub seed: u64,
    /// The best controller found (for the paper's problem, Tf from eq. 23).
    pub gains: C,
    /// Its flat-phase cost J (eq. 24, rad²·rad/s).
    pub cost: f64,
    /// Every spec's value and margin at [`TuningOutcome::gains`]: PM, ωcg, sup |T| over [ωt, ∞),
    /// sup |S| over [0, ωs], |T(jωt)|, |S(jωs)|, stability.
    pub report: R,
    /// Whether specs (a)–(e) and closed-loop stability all hold (the optimizer's verdict and the
    /// report's).
    pub feasible: bool,
    /// Cost evaluations used (including resampling retries).
    pub evaluations: usize,
    /// Generations completed.
    pub generations: usize,
    /// One record per generation (best cost, its violation, mean, feasible fraction,
    /// evaluations so far), starting with the initial population (generation 0).
    pub history: Vec<GenerationRecord>,
}

/// Tunes the controller of eq. 22 by solving eq. 29 with the configured algorithm.
///
/// # Errors
/// [`Error::Optimizer`] for an optimizer failure; [`Error::Spec`] if the best point cannot be
/// re-analysed (it always can when it is feasible).
pub fn tune(config: &TuningConfig) -> Result<TuningOutcome, Error> {
    tune_problem(
        &config.problem(),
        config.algorithm,
        config.seed,
        config.generations,
    )
}

/// Solves any [`TuningProblem`] with `algorithm` from `seed` for `generations` generations, and
/// reports the best controller with the objective's full analysis
/// ([`tune_problem_within`] with [`Budget::generations`]).
///
/// # Errors
/// [`Error::Optimizer`] for an optimizer failure; the decoder's or the objective's error if the
/// best point cannot be decoded or re-analysed (it always can when it is feasible).
pub fn tune_problem<P, O>(
    problem: &TuningProblem<P, O>,
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
) -> Result<TuningOutcome<P::Controller, O::Report>, Error>
where
    P: Parameterisation + Sync,
    O: TuningObjective<P::Controller> + Sync,
    O::Report: TuningReport,
{
    tune_problem_within(problem, algorithm, seed, Budget::generations(generations))
}

/// How long one tuning run may go on: a number of generations, a number of cost evaluations, or
/// both (the run stops at the first reached).
///
/// Generations are a fair budget only between algorithms that spend the same per generation: at
/// the paper's 50 generations PSO and DE (NP = 50) spend 2 550 evaluations, CMA-ES (λ = 7 for
/// three variables) 351. An evaluation budget is the same for all: the run stops **before** a
/// generation that could take it past the budget, so it spends at most the budget and stops
/// within one generation of it. "Could" is the generation's most evaluations under Deb's rules:
/// NP for PSO, DE and jDE, 2·NP for PSO-DE (its DE step on every improved personal best), the
/// current population for L-SHADE, the current λ for CMA-ES (a restart has already doubled it),
/// 2·D + 2 for Nelder–Mead (a shrink, or a restart's new simplex with mirrored vertices).
/// Resampling retries (`ConstraintHandling::Resample`) are not bounded that way: a generation
/// that resamples can pass the budget by its retries, and the run then stops there.
///
/// # Example
/// ```
/// use delta_pid::swarm_opt::{CmaEs, Pso};
/// use delta_pid::tuning::{Budget, TuningConfig, tune_problem_within};
/// let problem = TuningConfig::paper().problem();
/// let budget = Budget::evaluations(500);
/// for algorithm in [Pso::default().into(), CmaEs::default().into()] {
///     let out = tune_problem_within(&problem, algorithm, 1, budget)?;
///     // PSO: NP = 50, 9 generations after the initial population; CMA-ES: λ = 7 per generation.
///     assert!(out.evaluations <= 500 && out.evaluations > 500 - 50);
/// }
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Budget {
    generations: Option<usize>,
    evaluations: Option<usize>,
}

impl Budget {
    /// `generations` generations after the initial population.
    #[must_use]
    pub fn generations(generations: usize) -> Self {
        Self {
            generations: Some(generations),
            evaluations: None,
        }
    }

    /// At most `evaluations` cost evaluations (the initial population's included).
    #[must_use]
    pub fn evaluations(evaluations: usize) -> Self {
        Self {
            generations: None,
            evaluations: Some(evaluations),
        }
    }

    /// Also stop after `generations` generations.
    #[must_use]
    pub fn with_generations(mut self, generations: usize) -> Self {
        self.generations = Some(generations);
        self
    }

    /// The generation limit, if any.
    #[must_use]
    pub fn generation_limit(&self) -> Option<usize> {
        self.generations
    }

    /// The evaluation limit, if any.
    #[must_use]
    pub fn evaluation_limit(&self) -> Option<usize> {
        self.evaluations
    }

    /// The most evaluations the next generation of `algorithm` can spend from `state`, without
    /// resampling retries (see the type's docs).
    #[must_use]
    pub fn next_generation_bound(algorithm: &AnyAlgorithm, state: &AnyState) -> usize {
        match state {
            AnyState::Cma(s) => s.population(),
            AnyState::Simplex(s) => 2 * s.dimension() + 2,
            other => {
                let np = other.as_population().map_or(0, Population::population);
                match algorithm {
                    AnyAlgorithm::PsoDe(_) => 2 * np,
                    _ => np,
                }
            }
        }
    }
}

/// Solves any [`TuningProblem`] with `algorithm` from `seed` within `budget` (see [`Budget`]),
/// and reports the best controller with the objective's full analysis.
///
/// # Errors
/// [`Error::InvalidParameter`] (`evaluations`) if the algorithm's initialisation alone spends
/// more than the evaluation budget; [`Error::Optimizer`] for an optimizer failure; the
/// decoder's or the objective's error if the best point cannot be decoded or re-analysed (it
/// always can when it is feasible).
pub fn tune_problem_within<P, O>(
    problem: &TuningProblem<P, O>,
    algorithm: AnyAlgorithm,
    seed: u64,
    budget: Budget,
) -> Result<TuningOutcome<P::Controller, O::Report>, Error>
where
    P: Parameterisation + Sync,
    O: TuningObjective<P::Controller> + Sync,
    O::Report: TuningReport,
{
    let mut runner = Runner::new(problem, algorithm).seed(seed);
    runner = match budget.generations {
        Some(g) => runner.max_generations(g),
        None => runner.unlimited_generations(),
    };
    if let Some(limit) = budget.evaluations {
        runner = runner.max_evaluations(limit).monitor(move |_, state| {
            let next = Budget::next_generation_bound(&algorithm, state);
            if state.evaluations().saturating_add(next) > limit {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
    }
    let report = runner.run()?;
    let over = budget
        .evaluations
        .filter(|&limit| report.evaluations > limit);
    if let (Some(limit), 0) = (over, report.generations) {
        return Err(Error::InvalidParameter {
            name: "evaluations",
            value: limit as f64,
            reason: "fewer than the algorithm's initialisation spends",
        });
    }
    let gains = problem.decode(&report.x)?;
    let analysis = problem.objective().report(&gains)?;
    Ok(TuningOutcome {
        algorithm,
        seed,
        gains,
        cost: analysis.cost(),
        feasible: report.feasible && analysis.feasible(),
        report: analysis,
        evaluations: report.evaluations,
        generations: report.generations,
        history: report.history,
    })
}
