//! The population state of PSO, DE and PSO-DE, with the public primitives their steps are made
//! of, so that new population methods and hybrids can be written outside the crate.
//!
//! A step is built from four kinds of primitive, all allocation-free:
//!
//! 1. **generate** candidates into the trial rows and **evaluate** them as one batch
//!    ([`Population::generate_and_evaluate`]; under
//!    [`ConstraintHandling::Resample`] the infeasible ones are regenerated, in rounds — the
//!    paper's steps 2, 6 and 13); a generator sees one [`TrialRow`] at a time and may repair it
//!    with [`BoundaryHandling::apply`](crate::BoundaryHandling::apply);
//! 2. **commit** a trial as the member's current position ([`Population::commit_trial`]);
//! 3. **select** by Deb's rules: [`Population::update_personal_best`] (PSO, the position against
//!    its personal best) or [`Population::select_trial`] (DE, the trial against its target);
//! 4. **update the best so far** ([`Population::offer_global_best`],
//!    [`Population::rescan_global_best`]) and close the generation
//!    ([`Population::finish_generation`]).
//!
//! [`pso::move_particle`](crate::pso::move_particle) and [`de::trial_vector`](crate::de::trial_vector)
//! are the crate's two generators; the integration test `tests/custom_algorithm.rs` writes a new
//! algorithm from these pieces alone.

use crate::Error;
use crate::handling::{ConstraintHandling, epsilon_better};
use crate::problem::{Problem, check_values, validate_problem};
use crate::state::State;
use rand::Rng;

/// Everything a population optimizer knows between two steps: current positions and velocities,
/// the best point each member has seen, the global best, the generation and evaluation counters.
///
/// The same type serves all three population algorithms:
///
/// | field | PSO / PSO-DE | DE |
/// |---|---|---|
/// | positions | the particles `η^i` | the last trial vectors `u^i` |
/// | velocities | `V^i` | zeros (unused) |
/// | personal bests | the cognitive experiences `P^i` (PSO-DE: also evolved by DE) | the population `x^i` |
/// | best | the social experience `P^best` | the best member |
///
/// Points are stored row-major in flat slices (`population × dimension`);
/// [`position`](Population::position), [`personal_best`](Population::personal_best) etc. give one
/// row. Every comparison uses Deb's feasibility rules (see [`handling`](crate::handling)), or
/// under [`ConstraintHandling::Epsilon`] the ε-level comparison at the current
/// [`epsilon`](Population::epsilon) (0, i.e. Deb's rules, otherwise). All
/// buffers, velocities included, are allocated once by [`Population::new`]; no primitive
/// allocates (unless NaN is reported: the error carries the point).
///
/// # Example
/// One hand-written generation of random search: each member draws a trial around its personal
/// best, and keeps it if it is better.
/// ```
/// use rand::{Rng, SeedableRng};
/// use swarm_opt::{ConstraintHandling, Population, Rows, State, benchmarks::Sphere};
/// let problem = Sphere::new(2);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let mut pop = Population::new(&problem, 10)?;
/// pop.initialise(&problem, &mut rng, ConstraintHandling::Deb)?;
/// let start = pop.best_objective();
/// for _ in 0..50 {
///     pop.generate_and_evaluate(&problem, &mut rng, ConstraintHandling::Deb, Rows::All, |row, rng| {
///         let p = &row.personal_bests[row.index * row.dimension..][..row.dimension];
///         for j in 0..row.dimension {
///             let (lo, hi) = row.bounds[j];
///             row.trial[j] = (p[j] + rng.random_range(-1.0..1.0)).clamp(lo, hi);
///         }
///     })?;
///     for i in 0..pop.population() {
///         let improved = pop.select_trial(i, true);
///         pop.set_improved(i, improved);
///         pop.offer_global_best(i);
///     }
///     pop.finish_generation();
/// }
/// assert_eq!(pop.generation(), 50);
/// assert_eq!(pop.evaluations(), 10 * 51);
/// assert!(pop.best_objective() < start);
/// # Ok::<(), swarm_opt::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Population {
    dim: usize,
    m: usize,
    np: usize,
    bounds: Vec<(f64, f64)>,

    positions: Vec<f64>,
    velocities: Vec<f64>,
    objectives: Vec<f64>,
    violations: Vec<f64>,
    constraints: Vec<f64>,

    best_positions: Vec<f64>,
    best_objectives: Vec<f64>,
    best_violations: Vec<f64>,
    best_constraints: Vec<f64>,
    best: usize,

    improved: Vec<bool>,
    // Whether a velocity was ever committed (else every velocity is 0: nothing to compact).
    moved: bool,
    generation: usize,
    evaluations: usize,
    // The ε-constrained method's ε(0) and current level (both 0 unless its handling is used).
    epsilon0: f64,
    epsilon: f64,

    // Scratch, allocated once.
    trial: Vec<f64>,
    trial_velocity: Vec<f64>,
    trial_objective: Vec<f64>,
    trial_violation: Vec<f64>,
    trial_constraints: Vec<f64>,
    batch_x: Vec<f64>,
    batch_f: Vec<f64>,
    batch_g: Vec<f64>,
    pending: Vec<usize>,
}

/// Which trial rows [`Population::generate_and_evaluate`] generates and evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Rows {
    /// Every member, in index order (one batch: PSO, DE).
    All,
    /// One member (the paper's asynchronous PSO-DE).
    One(usize),
    /// The members whose [`improved`](Population::improved) flag is set, in index order
    /// (synchronous PSO-DE's DE batch).
    Improved,
}

/// A generator's view of one trial row and of the population it is built from: read-only
/// positions, velocities and personal bests, writable trial point and trial velocity.
#[derive(Debug)]
#[non_exhaustive]
pub struct TrialRow<'a> {
    /// The member's index.
    pub index: usize,
    /// Number of variables.
    pub dimension: usize,
    /// The search box.
    pub bounds: &'a [(f64, f64)],
    /// The member's current position.
    pub position: &'a [f64],
    /// The member's current velocity (zeros unless a PSO move set it).
    pub velocity: &'a [f64],
    /// Every personal best, row-major (`population × dimension`; DE's population).
    pub personal_bests: &'a [f64],
    /// Index of the global best among the personal bests.
    pub best: usize,
    /// The trial point to write.
    pub trial: &'a mut [f64],
    /// The trial velocity to write (committed with the point by
    /// [`Population::commit_trial`]).
    pub trial_velocity: &'a mut [f64],
}

impl Population {
    /// Validates `problem` and allocates every buffer for `population` members (velocities
    /// included, so that any step may move particles without allocating). Nothing is evaluated
    /// yet: call [`initialise`](Self::initialise).
    ///
    /// # Errors
    /// The errors of [`validate_problem`]; [`Error::PopulationTooSmall`] for 0 members.
    pub fn new<P: Problem + ?Sized>(problem: &P, population: usize) -> Result<Self, Error> {
        validate_problem(problem)?;
        crate::params::check_population(population, 1, "Population")?;
        let np = population;
        let dim = problem.dimension();
        let m = problem.num_constraints();
        Ok(Self {
            dim,
            m,
            np,
            bounds: problem.bounds().to_vec(),
            positions: vec![0.0; np * dim],
            velocities: vec![0.0; np * dim],
            moved: false,
            objectives: vec![f64::INFINITY; np],
            violations: vec![0.0; np],
            constraints: vec![0.0; np * m],
            best_positions: vec![0.0; np * dim],
            best_objectives: vec![f64::INFINITY; np],
            best_violations: vec![0.0; np],
            best_constraints: vec![0.0; np * m],
            best: 0,
            improved: vec![false; np],
            generation: 0,
            evaluations: 0,
            epsilon0: 0.0,
            epsilon: 0.0,
            trial: vec![0.0; np * dim],
            trial_velocity: vec![0.0; np * dim],
            trial_objective: vec![f64::INFINITY; np],
            trial_violation: vec![0.0; np],
            trial_constraints: vec![0.0; np * m],
            batch_x: vec![0.0; np * dim],
            batch_f: vec![0.0; np],
            batch_g: vec![0.0; np * m],
            pending: Vec::with_capacity(np),
        })
    }

    /// [`new`](Self::new) then [`initialise`](Self::initialise): what the crate's population
    /// algorithms do in `init`.
    ///
    /// # Errors
    /// As both.
    pub fn random<P: Problem + ?Sized, R: Rng + ?Sized>(
        problem: &P,
        population: usize,
        rng: &mut R,
        handling: ConstraintHandling,
    ) -> Result<Self, Error> {
        let mut s = Self::new(problem, population)?;
        s.initialise(problem, rng, handling)?;
        Ok(s)
    }

    /// [`new`](Self::new) then [`initialise_from`](Self::initialise_from): the population
    /// algorithms' `init_from` (user start points first, the rest drawn uniformly).
    ///
    /// # Errors
    /// As both.
    pub fn random_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        problem: &P,
        population: usize,
        starts: &[f64],
        rng: &mut R,
        handling: ConstraintHandling,
    ) -> Result<Self, Error> {
        let mut s = Self::new(problem, population)?;
        s.initialise_from(problem, starts, rng, handling)?;
        Ok(s)
    }

    /// Number of variables.
    #[must_use]
    pub fn dimension(&self) -> usize {
        self.dim
    }
    /// Number of inequality constraints.
    #[must_use]
    pub fn num_constraints(&self) -> usize {
        self.m
    }
    /// Population size NP.
    #[must_use]
    pub fn population(&self) -> usize {
        self.np
    }
    /// The search box.
    #[must_use]
    pub fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }
    /// Completed generations (0 right after initialisation).
    #[must_use]
    pub fn generation(&self) -> usize {
        self.generation
    }
    /// Objective evaluations so far, including initialisation and every resampling retry.
    #[must_use]
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }
    /// The ε level every comparison uses now: under [`ConstraintHandling::Epsilon`] the
    /// schedule's ε(t) at the evaluation count of the last
    /// [`generate_and_evaluate`](Self::generate_and_evaluate); otherwise 0 (Deb's rules).
    #[must_use]
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }
    /// Is `a = (objective, violation)` strictly better than `b` at the current ε level (Deb's
    /// rules at ε = 0)?
    #[inline]
    #[must_use]
    pub fn better(&self, fa: f64, va: f64, fb: f64, vb: f64) -> bool {
        epsilon_better(fa, va, fb, vb, self.epsilon)
    }

    /// All current positions, row-major (`population × dimension`).
    #[must_use]
    pub fn positions(&self) -> &[f64] {
        &self.positions
    }
    /// Current position of member `i`. Panics if `i >= population()`.
    #[must_use]
    pub fn position(&self, i: usize) -> &[f64] {
        &self.positions[i * self.dim..(i + 1) * self.dim]
    }
    /// All velocities, row-major (zeros for DE, which does not use them).
    #[must_use]
    pub fn velocities(&self) -> &[f64] {
        &self.velocities
    }
    /// Objective value at each current position.
    #[must_use]
    pub fn objectives(&self) -> &[f64] {
        &self.objectives
    }
    /// Total constraint violation `Σ max(0, g_k)` at each current position.
    #[must_use]
    pub fn violations(&self) -> &[f64] {
        &self.violations
    }

    /// All personal bests (DE: the population), row-major.
    #[must_use]
    pub fn personal_bests(&self) -> &[f64] {
        &self.best_positions
    }
    /// Personal best of member `i`. Panics if `i >= population()`.
    #[must_use]
    pub fn personal_best(&self, i: usize) -> &[f64] {
        &self.best_positions[i * self.dim..(i + 1) * self.dim]
    }
    /// Objective value of each personal best.
    #[must_use]
    pub fn personal_best_objectives(&self) -> &[f64] {
        &self.best_objectives
    }
    /// Total violation of each personal best.
    #[must_use]
    pub fn personal_best_violations(&self) -> &[f64] {
        &self.best_violations
    }
    /// Constraint values `g(P^i)` of personal best `i`.
    #[must_use]
    pub fn personal_best_constraints(&self, i: usize) -> &[f64] {
        &self.best_constraints[i * self.m..(i + 1) * self.m]
    }
    /// Which personal bests changed in the last step (by the PSO move or by DE selection).
    #[must_use]
    pub fn improved(&self) -> &[bool] {
        &self.improved
    }
    /// Sets the improved flag of member `i` (what a step reports, and what [`Rows::Improved`]
    /// selects).
    pub fn set_improved(&mut self, i: usize, improved: bool) {
        self.improved[i] = improved;
    }

    /// The last trial point of member `i`, from
    /// [`generate_and_evaluate`](Self::generate_and_evaluate) until the trials are committed.
    /// The steps of PSO, DE, jDE and L-SHADE commit every trial by swapping buffers, so after
    /// them the last trial is the member's [`position`](Self::position) and this row is scratch
    /// (as it is after [`retain_best`](Self::retain_best)).
    #[must_use]
    pub fn trial(&self, i: usize) -> &[f64] {
        &self.trial[i * self.dim..(i + 1) * self.dim]
    }
    /// The objective and total violation of the last trial of member `i`.
    #[must_use]
    pub fn trial_value(&self, i: usize) -> (f64, f64) {
        (self.trial_objective[i], self.trial_violation[i])
    }

    /// Index of the global best among the personal bests.
    #[must_use]
    pub fn best_index(&self) -> usize {
        self.best
    }
    /// The best point found so far.
    #[must_use]
    pub fn best_position(&self) -> &[f64] {
        self.personal_best(self.best)
    }
    /// Its objective value.
    #[must_use]
    pub fn best_objective(&self) -> f64 {
        self.best_objectives[self.best]
    }
    /// Its total constraint violation (0 when feasible).
    #[must_use]
    pub fn best_violation(&self) -> f64 {
        self.best_violations[self.best]
    }
    /// Its constraint values.
    #[must_use]
    pub fn best_constraints(&self) -> &[f64] {
        self.personal_best_constraints(self.best)
    }
    /// Whether the best point satisfies every constraint.
    #[must_use]
    pub fn best_is_feasible(&self) -> bool {
        self.best_violation() <= 0.0
    }
    /// Mean objective of the personal bests.
    #[must_use]
    pub fn mean_objective(&self) -> f64 {
        self.best_objectives.iter().sum::<f64>() / self.np as f64
    }
    /// Fraction of personal bests that are feasible.
    #[must_use]
    pub fn feasible_fraction(&self) -> f64 {
        self.best_violations.iter().filter(|&&v| v <= 0.0).count() as f64 / self.np as f64
    }

    /// Errors unless `problem` has the shape this population was built for.
    ///
    /// # Errors
    /// [`Error::StateMismatch`].
    pub fn check_problem<P: Problem + ?Sized>(&self, problem: &P) -> Result<(), Error> {
        let (d, m) = (problem.dimension(), problem.num_constraints());
        if d != self.dim || m != self.m {
            return Err(Error::StateMismatch {
                state_dimension: self.dim,
                state_constraints: self.m,
                problem_dimension: d,
                problem_constraints: m,
            });
        }
        Ok(())
    }

    /// Errors unless the population has at least `minimum` members (a step's precondition).
    ///
    /// # Errors
    /// [`Error::PopulationTooSmall`] naming `algorithm`.
    pub fn check_population(&self, minimum: usize, algorithm: &'static str) -> Result<(), Error> {
        crate::params::check_population(self.np, minimum, algorithm).map(|_| ())
    }

    /// The generator's view of trial row `i`.
    fn trial_row(&mut self, i: usize) -> TrialRow<'_> {
        let d = self.dim;
        let row = i * d..(i + 1) * d;
        TrialRow {
            index: i,
            dimension: d,
            bounds: &self.bounds,
            position: &self.positions[row.clone()],
            velocity: &self.velocities[row.clone()],
            personal_bests: &self.best_positions,
            best: self.best,
            trial: &mut self.trial[row.clone()],
            trial_velocity: &mut self.trial_velocity[row],
        }
    }

    /// Evaluates the trial rows listed in `rows` (in increasing order), in one batch. Rows that
    /// are consecutive (every member, or one) are handed to the problem where they lie; others
    /// are first gathered into the batch buffer.
    fn evaluate_rows<P: Problem + ?Sized>(
        &mut self,
        problem: &P,
        rows: &[usize],
    ) -> Result<(), Error> {
        let (d, m, k) = (self.dim, self.m, rows.len());
        let first = rows.first().copied().unwrap_or(0);
        let consecutive = rows.iter().enumerate().all(|(slot, &i)| i == first + slot);
        if !consecutive {
            for (slot, &i) in rows.iter().enumerate() {
                self.batch_x[slot * d..(slot + 1) * d]
                    .copy_from_slice(&self.trial[i * d..(i + 1) * d]);
            }
        }
        let points: &[f64] = if consecutive {
            &self.trial[first * d..(first + k) * d]
        } else {
            &self.batch_x[..k * d]
        };
        problem.evaluate_batch(points, &mut self.batch_f[..k], &mut self.batch_g[..k * m]);
        self.evaluations += k;
        for (slot, &i) in rows.iter().enumerate() {
            let g = &self.batch_g[slot * m..(slot + 1) * m];
            let (f, v) = check_values(&points[slot * d..(slot + 1) * d], self.batch_f[slot], g)?;
            self.trial_objective[i] = f;
            self.trial_violation[i] = v;
            self.trial_constraints[i * m..(i + 1) * m].copy_from_slice(g);
        }
        Ok(())
    }

    /// Generates (with `generate`, called once per row with that row's [`TrialRow`]) and
    /// evaluates the trial rows chosen by `rows`, in one batch; under
    /// [`ConstraintHandling::Resample`] regenerates and re-evaluates the infeasible ones, in
    /// rounds, up to `max_retries` times. Random numbers are drawn serially in row order, so a
    /// parallel `evaluate_batch` gives the same bits. Every evaluation is counted.
    ///
    /// # Errors
    /// NaN from the problem ([`Error::NanObjective`], [`Error::NanConstraint`]).
    pub fn generate_and_evaluate<P, R, G>(
        &mut self,
        problem: &P,
        rng: &mut R,
        handling: ConstraintHandling,
        rows: Rows,
        mut generate: G,
    ) -> Result<(), Error>
    where
        P: Problem + ?Sized,
        R: Rng + ?Sized,
        G: FnMut(TrialRow<'_>, &mut R),
    {
        if let ConstraintHandling::Epsilon(level) = handling {
            self.epsilon = level.level(self.epsilon0, self.evaluations);
        }
        let mut pending = core::mem::take(&mut self.pending);
        pending.clear();
        match rows {
            Rows::All => pending.extend(0..self.np),
            Rows::One(i) => pending.push(i),
            Rows::Improved => pending.extend((0..self.np).filter(|&i| self.improved[i])),
        }
        let result = (|| {
            for &i in &pending {
                generate(self.trial_row(i), rng);
            }
            self.evaluate_rows(problem, &pending)?;
            for _ in 0..handling.max_retries() {
                pending.retain(|&i| self.trial_violation[i] > 0.0);
                if pending.is_empty() {
                    break;
                }
                for &i in &pending {
                    generate(self.trial_row(i), rng);
                }
                self.evaluate_rows(problem, &pending)?;
            }
            Ok(())
        })();
        pending.clear();
        self.pending = pending;
        result
    }

    /// Copies trial row `i` (point, velocity, values) into current position `i` (PSO).
    pub fn commit_trial(&mut self, i: usize) {
        let d = self.dim;
        self.moved = true;
        self.velocities[i * d..(i + 1) * d]
            .copy_from_slice(&self.trial_velocity[i * d..(i + 1) * d]);
        self.commit_trial_point(i);
    }

    /// [`commit_trial`](Self::commit_trial) of every row (a synchronous PSO generation), the
    /// points and velocities by swapping buffers instead of copying: the trial rows then hold
    /// the previous positions, scratch for the next generation.
    pub(crate) fn commit_all_trials(&mut self) {
        let (d, m, np) = (self.dim, self.m, self.np);
        core::mem::swap(&mut self.positions, &mut self.trial);
        core::mem::swap(&mut self.velocities, &mut self.trial_velocity);
        debug_assert!(self.positions.len() == np * d && self.velocities.len() == np * d);
        self.moved = true;
        self.objectives[..np].copy_from_slice(&self.trial_objective[..np]);
        self.violations[..np].copy_from_slice(&self.trial_violation[..np]);
        self.constraints[..np * m].copy_from_slice(&self.trial_constraints[..np * m]);
    }

    /// [`commit_trial_point`](Self::commit_trial_point) of every row (a DE-type generation), the
    /// points by swapping buffers: the trial rows then hold the previous positions, so select
    /// with [`select_committed`](Self::select_committed), not
    /// [`select_trial`](Self::select_trial).
    pub(crate) fn commit_all_trial_points(&mut self) {
        let (m, np) = (self.m, self.np);
        core::mem::swap(&mut self.positions, &mut self.trial);
        self.objectives[..np].copy_from_slice(&self.trial_objective[..np]);
        self.violations[..np].copy_from_slice(&self.trial_violation[..np]);
        self.constraints[..np * m].copy_from_slice(&self.trial_constraints[..np * m]);
    }

    /// [`select_trial`](Self::select_trial) after
    /// [`commit_all_trial_points`](Self::commit_all_trial_points): the same decision and copy,
    /// from the committed position `i` (the trial's point and values).
    pub(crate) fn select_committed(&mut self, i: usize, strict: bool) -> bool {
        let (ft, vt) = (self.objectives[i], self.violations[i]);
        self.select_into_best(i, ft, vt, strict, Row::Current)
    }

    /// The DE selection of [`select_trial`](Self::select_trial) and
    /// [`select_committed`](Self::select_committed): personal best `i` becomes the point of
    /// `row` `i`, with values `(ft, vt)`, if that is better (`strict`) or not worse (`!strict`).
    #[inline]
    fn select_into_best(&mut self, i: usize, ft: f64, vt: f64, strict: bool, row: Row) -> bool {
        let (fb, vb) = (self.best_objectives[i], self.best_violations[i]);
        let accept = if strict {
            self.better(ft, vt, fb, vb)
        } else {
            !self.better(fb, vb, ft, vt)
        };
        if accept {
            self.store_best(i, ft, vt, row);
        }
        accept
    }

    /// Copies the point and constraint values of `row` `i`, with values `(f, v)`, into personal
    /// best `i`.
    #[inline]
    fn store_best(&mut self, i: usize, f: f64, v: f64, row: Row) {
        let (d, m) = (self.dim, self.m);
        let (x, g) = match row {
            Row::Current => (&self.positions, &self.constraints),
            Row::Trial => (&self.trial, &self.trial_constraints),
        };
        self.best_positions[i * d..(i + 1) * d].copy_from_slice(&x[i * d..(i + 1) * d]);
        self.best_objectives[i] = f;
        self.best_violations[i] = v;
        self.best_constraints[i * m..(i + 1) * m].copy_from_slice(&g[i * m..(i + 1) * m]);
    }

    /// Copies trial row `i` (point and values, not the velocity) into current position `i` (DE).
    pub fn commit_trial_point(&mut self, i: usize) {
        let (d, m) = (self.dim, self.m);
        self.positions[i * d..(i + 1) * d].copy_from_slice(&self.trial[i * d..(i + 1) * d]);
        self.objectives[i] = self.trial_objective[i];
        self.violations[i] = self.trial_violation[i];
        self.constraints[i * m..(i + 1) * m]
            .copy_from_slice(&self.trial_constraints[i * m..(i + 1) * m]);
    }

    /// Replaces personal best `i` by current position `i` if that is strictly better (Deb's
    /// rules, or the ε-level comparison: [`better`](Self::better));
    /// returns whether it did.
    pub fn update_personal_best(&mut self, i: usize) -> bool {
        if !self.better(
            self.objectives[i],
            self.violations[i],
            self.best_objectives[i],
            self.best_violations[i],
        ) {
            return false;
        }
        let (f, v) = (self.objectives[i], self.violations[i]);
        self.store_best(i, f, v, Row::Current);
        true
    }

    /// DE selection: replaces personal best `i` by trial `i` if the trial is better (`strict`) or
    /// not worse (`!strict`) by Deb's rules (or the ε-level comparison); returns whether it did.
    pub fn select_trial(&mut self, i: usize, strict: bool) -> bool {
        let (ft, vt) = (self.trial_objective[i], self.trial_violation[i]);
        self.select_into_best(i, ft, vt, strict, Row::Trial)
    }

    /// Makes personal best `i` the global best if it is strictly better (Deb, or the
    /// ε-level comparison).
    pub fn offer_global_best(&mut self, i: usize) {
        let b = self.best;
        if self.better(
            self.best_objectives[i],
            self.best_violations[i],
            self.best_objectives[b],
            self.best_violations[b],
        ) {
            self.best = i;
        }
    }

    /// Offers every personal best, in index order, as the global best.
    pub fn rescan_global_best(&mut self) {
        for i in 0..self.np {
            self.offer_global_best(i);
        }
    }

    /// Closes a step: the generation counter advances by one.
    pub fn finish_generation(&mut self) {
        self.generation += 1;
    }

    /// Random initialisation (paper steps 1–3): uniform positions in the box, zero velocities,
    /// re-initialised while infeasible under [`ConstraintHandling::Resample`]; personal bests are
    /// the initial positions; generation 0. The same as
    /// [`initialise_from`](Self::initialise_from) with no start points.
    ///
    /// # Errors
    /// NaN from the problem.
    pub fn initialise<P: Problem + ?Sized, R: Rng + ?Sized>(
        &mut self,
        problem: &P,
        rng: &mut R,
        handling: ConstraintHandling,
    ) -> Result<(), Error> {
        self.initialise_from(problem, &[], rng, handling)
    }

    /// Initialisation with user start points (scipy's `x0`, pagmo's "seeded population"):
    /// `starts` holds `k` points row-major (`k × dimension`, `k ≤ population`), which become
    /// members `0..k`; the other members are drawn uniformly in the box (no numbers are drawn
    /// for the start points, so the random members differ from an unseeded run's). A start point is not
    /// resampled on the first pass; under [`ConstraintHandling::Resample`] an infeasible one is
    /// replaced by random draws on the retries, like any other member. Frozen variables (equal
    /// bounds) must be given at their value.
    ///
    /// # Errors
    /// [`Error::StartMismatch`] if `starts.len()` is not a multiple of the dimension or holds a
    /// non-finite coordinate; [`Error::TooManyStarts`] for more points than members;
    /// [`Error::StartOutOfBounds`] for a coordinate outside its bounds; NaN from the problem.
    ///
    /// # Example
    /// ```
    /// use rand::SeedableRng;
    /// use swarm_opt::{ConstraintHandling, Population, benchmarks::Sphere};
    /// let problem = Sphere::new(2);
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    /// let mut pop = Population::new(&problem, 10)?;
    /// pop.initialise_from(&problem, &[0.5, -0.5], &mut rng, ConstraintHandling::Deb)?;
    /// assert_eq!(pop.personal_best(0), &[0.5, -0.5]);
    /// assert_eq!(pop.best_objective(), 0.5);
    /// assert!(pop.initialise_from(&problem, &[0.5, 200.0], &mut rng, ConstraintHandling::Deb).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub fn initialise_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &mut self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
        handling: ConstraintHandling,
    ) -> Result<(), Error> {
        self.check_problem(problem)?;
        let k = check_starts(&self.bounds, starts, self.np)?;
        let d = self.dim;
        let np = self.np;
        let mut calls = 0usize;
        self.generate_and_evaluate(problem, rng, handling, Rows::All, |row, rng| {
            let first_pass = calls < np;
            calls += 1;
            if first_pass && row.index < k {
                row.trial
                    .copy_from_slice(&starts[row.index * d..(row.index + 1) * d]);
            } else {
                for (x, &(lo, hi)) in row.trial.iter_mut().zip(row.bounds) {
                    *x = lo + rng.random::<f64>() * (hi - lo);
                }
            }
            row.trial_velocity.fill(0.0);
        })?;
        for i in 0..self.np {
            self.commit_trial_point(i);
        }
        // Zero velocities (the trial velocities above), not yet moved.
        self.velocities.fill(0.0);
        self.moved = false;
        self.best_positions.copy_from_slice(&self.positions);
        self.best_objectives.copy_from_slice(&self.objectives);
        self.best_violations.copy_from_slice(&self.violations);
        self.best_constraints.copy_from_slice(&self.constraints);
        self.improved.fill(true);
        if let ConstraintHandling::Epsilon(level) = handling {
            // ε(0): the θ-th smallest violation of the initial population (scratch: batch_f).
            let scratch = &mut self.batch_f[..np];
            scratch.copy_from_slice(&self.violations);
            self.epsilon0 = level.initial_level(scratch);
            self.epsilon = level.level(self.epsilon0, 0);
        } else {
            self.epsilon0 = 0.0;
            self.epsilon = 0.0;
        }
        self.best = 0;
        self.rescan_global_best();
        self.generation = 0;
        Ok(())
    }

    /// Removes the worst members (Deb's rules or the ε-level comparison; of equals, the first found) until `n` remain,
    /// keeping the others in order (L-SHADE's population size reduction). Buffers keep their
    /// capacity, so nothing is allocated or freed; the population cannot grow back. `n` is
    /// clamped to `1..=population()`.
    ///
    /// The members removed are those that removing the worst one at a time would remove (the
    /// worst first, of equals the lowest index first): they are found by one selection
    /// (`select_nth_unstable_by`) and removed in one pass over each buffer.
    /// The trial rows ([`trial`](Self::trial), [`trial_value`](Self::trial_value)) are scratch
    /// for the next [`generate_and_evaluate`](Self::generate_and_evaluate): they are cut to `n`
    /// rows, not compacted, so after a reduction they no longer belong to the members of the
    /// same index.
    pub fn retain_best(&mut self, n: usize) {
        let n = n.clamp(1, self.np);
        let (d, m, np) = (self.dim, self.m, self.np);
        if n < np {
            let mut order = core::mem::take(&mut self.pending);
            order.clear();
            order.extend(0..np);
            let (f, v, eps) = (&self.best_objectives, &self.best_violations, self.epsilon);
            // Worst first; of equals, the lower index first (a total order, so the first
            // `np - n` are one set, found without sorting the rest).
            order.select_nth_unstable_by(np - n - 1, |&a, &b| {
                if epsilon_better(f[b], v[b], f[a], v[a], eps) {
                    core::cmp::Ordering::Less
                } else if epsilon_better(f[a], v[a], f[b], v[b], eps) {
                    core::cmp::Ordering::Greater
                } else {
                    a.cmp(&b)
                }
            });
            let removed = &mut order[..np - n];
            removed.sort_unstable();
            let removed = &order[..np - n];
            for (buffer, w) in [
                (&mut self.positions, d),
                (&mut self.best_positions, d),
                (&mut self.objectives, 1),
                (&mut self.violations, 1),
                (&mut self.best_objectives, 1),
                (&mut self.best_violations, 1),
                (&mut self.constraints, m),
                (&mut self.best_constraints, m),
            ] {
                compact(buffer, w, np, removed);
            }
            if self.moved {
                compact(&mut self.velocities, d, np, removed);
            } else {
                // Never set (DE-type algorithms): all zeros, the same after any compaction.
                self.velocities.truncate(n * d);
            }
            // The trial rows are the next generation's scratch (every generator writes a row
            // before it is read): shortened, not compacted (two fewer d-wide buffers to shift).
            for (buffer, w) in [
                (&mut self.trial, d),
                (&mut self.trial_velocity, d),
                (&mut self.trial_objective, 1),
                (&mut self.trial_violation, 1),
                (&mut self.trial_constraints, m),
            ] {
                buffer.truncate(n * w);
            }
            compact(&mut self.improved, 1, np, removed);
            order.clear();
            self.pending = order;
            self.np = n;
        }
        self.best = 0;
        self.rescan_global_best();
    }
}

/// Removes rows `removed` (increasing) of width `w` from the first `np` rows of `buffer`,
/// keeping the others in order, and truncates it.
fn compact<T: Copy>(buffer: &mut Vec<T>, w: usize, np: usize, removed: &[usize]) {
    let mut write = 0;
    let mut start = 0;
    for &r in removed.iter().chain(core::iter::once(&np)) {
        let run = r - start;
        if write != start {
            buffer.copy_within(start * w..r * w, write * w);
        }
        write += run;
        start = r + 1;
    }
    buffer.truncate(write * w);
}

/// Checks user start points against the box; returns how many there are.
pub(crate) fn check_starts(
    bounds: &[(f64, f64)],
    starts: &[f64],
    population: usize,
) -> Result<usize, Error> {
    let d = bounds.len();
    if starts.len() % d != 0 || starts.iter().any(|x| !x.is_finite()) {
        return Err(Error::StartMismatch {
            dimension: d,
            start: starts.to_vec(),
        });
    }
    let k = starts.len() / d;
    if k > population {
        return Err(Error::TooManyStarts {
            starts: k,
            population,
        });
    }
    for (point, x) in starts.chunks_exact(d).enumerate() {
        for (variable, (&value, &(lower, upper))) in x.iter().zip(bounds).enumerate() {
            if !(lower..=upper).contains(&value) {
                return Err(Error::StartOutOfBounds {
                    point,
                    variable,
                    value,
                    lower,
                    upper,
                });
            }
        }
    }
    Ok(k)
}

impl State for Population {
    fn generation(&self) -> usize {
        Population::generation(self)
    }
    fn evaluations(&self) -> usize {
        Population::evaluations(self)
    }
    fn best_position(&self) -> &[f64] {
        Population::best_position(self)
    }
    fn best_objective(&self) -> f64 {
        Population::best_objective(self)
    }
    fn best_violation(&self) -> f64 {
        Population::best_violation(self)
    }
    fn best_constraints(&self) -> &[f64] {
        Population::best_constraints(self)
    }
    fn mean_objective(&self) -> f64 {
        Population::mean_objective(self)
    }
    fn feasible_fraction(&self) -> f64 {
        Population::feasible_fraction(self)
    }
    /// Over the personal bests (DE: the population).
    fn spread(&self) -> Option<f64> {
        let d = self.dim;
        let n = Population::population(self);
        let mut widest = 0.0f64;
        for j in 0..d {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for i in 0..n {
                let v = self.best_positions[i * d + j];
                lo = lo.min(v);
                hi = hi.max(v);
            }
            widest = widest.max(hi - lo);
        }
        Some(widest)
    }
}

/// Which row of a [`Population`] a point is copied from.
#[derive(Debug, Clone, Copy)]
enum Row {
    /// The current positions.
    Current,
    /// The trial rows.
    Trial,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::benchmarks::Sphere;
    use crate::handling::deb_better;
    use rand::SeedableRng;

    /// `retain_best` removes the members that removing the worst one at a time (of equals,
    /// the first found) removes, with ties and infeasible members, for every target size.
    #[test]
    fn retain_best_removes_what_one_at_a_time_removal_removes() {
        let objectives = [3.0, 1.0, 3.0, 2.0, 5.0, 5.0, 1.0, 0.0, 5.0, 2.0, 4.0, 4.0];
        let violations = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0, 0.5];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for n in 0..=objectives.len() + 1 {
            let mut pop = Population::new(&Sphere::new(2), objectives.len()).unwrap();
            pop.initialise(&Sphere::new(2), &mut rng, ConstraintHandling::Deb)
                .unwrap();
            pop.best_objectives.copy_from_slice(&objectives);
            pop.best_violations.copy_from_slice(&violations);
            for (i, x) in pop.best_positions.chunks_exact_mut(2).enumerate() {
                x[0] = i as f64;
            }
            // The reference: remove the worst, one at a time.
            let mut kept: Vec<usize> = (0..objectives.len()).collect();
            while kept.len() > n.max(1) {
                let mut worst = 0;
                for j in 1..kept.len() {
                    let (a, b) = (kept[worst], kept[j]);
                    if deb_better(objectives[a], violations[a], objectives[b], violations[b]) {
                        worst = j;
                    }
                }
                kept.remove(worst);
            }
            pop.retain_best(n);
            let left: Vec<usize> = (0..pop.population())
                .map(|i| pop.personal_best(i)[0] as usize)
                .collect();
            assert_eq!(left, kept, "n = {n}");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let expected: Vec<f64> = kept.iter().map(|&i| objectives[i]).collect();
            assert_eq!(
                bits(pop.personal_best_objectives()),
                bits(&expected),
                "n = {n}"
            );
        }
    }

    /// `retain_best` compacts the velocities with the members once a move has set them, and
    /// leaves them all zero (only shortened) while none was ever committed.
    #[test]
    fn retain_best_keeps_velocities_with_their_members() {
        let problem = Sphere::new(2);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        for moved in [false, true] {
            let mut pop = Population::new(&problem, 6).unwrap();
            pop.initialise(&problem, &mut rng, ConstraintHandling::Deb)
                .unwrap();
            if moved {
                pop.trial_velocity = (0..12).map(|k| k as f64 + 1.0).collect();
                for i in 0..6 {
                    pop.trial[2 * i..2 * i + 2].copy_from_slice(&pop.positions[2 * i..2 * i + 2]);
                    pop.commit_trial(i);
                }
            }
            pop.best_objectives
                .copy_from_slice(&[5.0, 0.0, 4.0, 1.0, 3.0, 2.0]);
            pop.retain_best(3);
            // Members 1, 3, 5 are kept, in order.
            let expected: Vec<f64> = if moved {
                vec![3.0, 4.0, 7.0, 8.0, 11.0, 12.0]
            } else {
                vec![0.0; 6]
            };
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(pop.velocities()), bits(&expected), "moved {moved}");
        }
    }
}
