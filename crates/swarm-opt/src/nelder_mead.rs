//! The Nelder–Mead simplex method, restarted, with an extreme barrier: a local method for
//! polishing the best point of a global run (like scipy's `polish=True`), or a local search of
//! its own.
//!
//! J. A. Nelder and R. Mead, "A simplex method for function minimization", The Computer Journal
//! 7(4), 308–313 (1965), doi:10.1093/comjnl/7.4.308. The variant used:
//!
//! * **standard coefficients**: reflection 1, expansion 2, contraction ½ (outside if the
//!   reflected point beats the worst vertex, inside otherwise), shrink ½ towards the best vertex;
//!   a vertex is replaced by the expansion if that beats the reflection (greedy minimisation), by
//!   a contraction only if it beats both the worst vertex and the reflection;
//! * **axis simplex**: vertex `j` is the start plus `step` along axis `j` (minus, if the plus
//!   side costs +∞), with `step` absolute or a fraction of the variable's range
//!   ([`InitialStep`]);
//! * **extreme barrier** for constraints and bounds: a point outside the box or with any
//!   `g_k > 0` costs +∞ (so every vertex that ever becomes the best is feasible, and the result
//!   of a feasible start is feasible by construction);
//! * **convergence** of one run when the simplex has collapsed (largest coordinate distance to
//!   the best vertex below [`X_TOLERANCE`]) or its values agree (`f_worst − f_best ≤`
//!   [`F_TOLERANCE`]` · |f_best|`), or its share of the evaluation budget is spent;
//! * **restarts**: each run starts from an axis simplex around the best result so far (the
//!   *anchor*); a run whose result beats the anchor by more than the relative
//!   [`RESTART_IMPROVEMENT`] moves the anchor and restarts at the same size, otherwise the size
//!   shrinks by [`RESTART_FACTOR`]; the method has converged when the size falls to
//!   [`NelderMead::min_step`] or the evaluation budget is spent.
//!
//! Every proposed point counts as an evaluation, including points outside the box (which cost
//! +∞ without calling the problem). One [`Algorithm::step`] is one simplex iteration (one
//! reflection and what follows), or the end of a run and the start of the next.
//! [`State::best_position`] is the best point the method has evaluated (the lowest barrier
//! value, the first of equals; the start if no point beats it): the anchor at the end of a run,
//! the best vertex in the middle of one, so a run stopped by the runner's budget, a target or an
//! observer reports the best vertex so far rather than the anchor it started from.

use crate::Error;
use crate::algorithm::Algorithm;
use crate::params::validated_settings;
use crate::problem::{Problem, evaluate_point, validate_problem};
use crate::state::State;
use rand::Rng;

/// Reflection coefficient.
pub const REFLECTION: f64 = 1.0;
/// Expansion coefficient.
pub const EXPANSION: f64 = 2.0;
/// Contraction coefficient (outside and inside).
pub const CONTRACTION: f64 = 0.5;
/// Shrink coefficient.
pub const SHRINK: f64 = 0.5;
/// A run ends when every vertex is within this distance (per coordinate) of the best.
pub const X_TOLERANCE: f64 = 1e-12;
/// A run ends when `f_worst − f_best ≤ F_TOLERANCE · |f_best|` (finite `f_worst`).
pub const F_TOLERANCE: f64 = 1e-15;
/// A restart result must beat the anchor by this relative amount to move it.
pub const RESTART_IMPROVEMENT: f64 = 1e-13;
/// The simplex size shrinks by this factor after a run that did not move the anchor.
pub const RESTART_FACTOR: f64 = 0.1;

/// The size of the initial (axis) simplex of each run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum InitialStep {
    /// The same step on every axis, in the problem's units.
    Absolute(f64),
    /// A fraction of each variable's range `upper − lower` (the default, 0.05).
    Relative(f64),
}

impl InitialStep {
    fn value(self) -> f64 {
        match self {
            Self::Absolute(v) | Self::Relative(v) => v,
        }
    }
}

validated_settings! {
    /// The Nelder–Mead simplex method (see the [module docs](self)); defaults: initial step 5 % of
    /// each range, at most 1000 evaluations, restarts down to a step of 1e-9 (relative to the
    /// initial one's unit).
    ///
    /// # Example
    /// Polish the best point of a short PSO run ([`Runner::polish`](crate::Runner::polish)), or run
    /// the simplex from a point of your own:
    /// ```
    /// use swarm_opt::{NelderMead, Pso, Runner, State, benchmarks::Rosenbrock};
    /// let pso = Runner::new(Rosenbrock::new(2), Pso::default()).seed(3).max_generations(20);
    /// let global = pso.run()?;
    /// let polished = Runner::new(Rosenbrock::new(2), Pso::default())
    ///     .seed(3)
    ///     .max_generations(20)
    ///     .polish(NelderMead::default())
    ///     .run()?;
    /// assert!(polished.objective < 1e-8 && polished.objective < global.objective);
    /// // The budget is checked between iterations: an overshoot of at most one (d + 1 evaluations).
    /// assert!(polished.polish.unwrap().evaluations <= 1000 + 3);
    ///
    /// let nm = NelderMead::default();
    /// let mut simplex = nm.init_at(&Rosenbrock::new(2), &[-1.2, 1.0])?;
    /// while !simplex.is_converged() {
    ///     nm.step_simplex(&Rosenbrock::new(2), &mut simplex)?;
    /// }
    /// assert!((simplex.best_position()[0] - 1.0).abs() < 1e-4);
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct NelderMead via NelderMeadTwin = "NelderMeadTwin" {
        initial_step: InitialStep,
        max_evaluations: usize,
        min_step: f64,
    }
    |r| NelderMead::default()
        .with_initial_step(r.initial_step)?
        .with_max_evaluations(r.max_evaluations)?
        .with_min_step(r.min_step)
}

impl Default for NelderMead {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl NelderMead {
    /// The defaults (see the type's docs).
    pub const DEFAULT: Self = Self {
        initial_step: InitialStep::Relative(0.05),
        max_evaluations: 1000,
        min_step: 1e-9,
    };

    /// The size of each run's initial simplex, finite and > 0.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_initial_step(mut self, step: InitialStep) -> Result<Self, Error> {
        let v = step.value();
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::ParameterOutOfRange {
                name: "initial_step",
                value: v,
                range: "(0, inf)",
            });
        }
        self.initial_step = step;
        Ok(self)
    }
    /// The evaluation budget (≥ 1), the start included; checked between iterations, so a run
    /// may overshoot it by one iteration (at most `dimension + 1` evaluations).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for 0.
    pub fn with_max_evaluations(mut self, evaluations: usize) -> Result<Self, Error> {
        if evaluations == 0 {
            return Err(Error::ParameterOutOfRange {
                name: "max_evaluations",
                value: 0.0,
                range: "[1, inf)",
            });
        }
        self.max_evaluations = evaluations;
        Ok(self)
    }
    /// The restarts stop once the simplex size (in the initial step's unit) is ≤ this, finite
    /// and ≥ 0.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_min_step(mut self, min_step: f64) -> Result<Self, Error> {
        if !(min_step.is_finite() && min_step >= 0.0) {
            return Err(Error::ParameterOutOfRange {
                name: "min_step",
                value: min_step,
                range: "[0, inf)",
            });
        }
        self.min_step = min_step;
        Ok(self)
    }
    /// The initial step.
    #[must_use]
    pub fn initial_step(&self) -> InitialStep {
        self.initial_step
    }
    /// The evaluation budget.
    #[must_use]
    pub fn max_evaluations(&self) -> usize {
        self.max_evaluations
    }
    /// The smallest restart size.
    #[must_use]
    pub fn min_step(&self) -> f64 {
        self.min_step
    }

    /// Validates `problem`, evaluates `start` and builds the first simplex around it.
    ///
    /// # Errors
    /// The errors of [`validate_problem`]; [`Error::StartMismatch`] if `start` has the wrong
    /// length or a non-finite coordinate; NaN from the problem.
    pub fn init_at<P: Problem + ?Sized>(
        &self,
        problem: &P,
        start: &[f64],
    ) -> Result<Simplex, Error> {
        validate_problem(problem)?;
        let (d, m) = (problem.dimension(), problem.num_constraints());
        if start.len() != d || start.iter().any(|x| !x.is_finite()) {
            return Err(Error::StartMismatch {
                dimension: d,
                start: start.to_vec(),
            });
        }
        let bounds = problem.bounds().to_vec();
        let scale = match self.initial_step {
            InitialStep::Absolute(_) => vec![1.0; d],
            InitialStep::Relative(_) => bounds.iter().map(|(lo, hi)| hi - lo).collect(),
        };
        let mut s = Simplex {
            dim: d,
            m,
            bounds,
            scale,
            points: vec![0.0; (d + 1) * d],
            values: vec![f64::INFINITY; d + 1],
            objectives: vec![f64::INFINITY; d + 1],
            violations: vec![0.0; d + 1],
            constraints: vec![0.0; (d + 1) * m],
            order: (0..=d).collect(),
            centroid: vec![0.0; d],
            sum: vec![0.0; d],
            sum_age: 0,
            reflected: Trial::new(d, m),
            trial: Trial::new(d, m),
            anchor: Trial::new(d, m),
            best: Trial::new(d, m),
            step: self.initial_step.value(),
            run_budget: 0,
            spent: 0,
            generation: 0,
            evaluations: 0,
            finished: false,
        };
        s.anchor.x.copy_from_slice(start);
        let a = &mut s.anchor;
        (a.value, a.objective, a.violation) =
            barrier(problem, &s.bounds, &a.x, &mut a.g, &mut s.evaluations)?;
        s.best.clone_from(&s.anchor);
        s.restart_or_finish(problem, self)?;
        Ok(s)
    }

    /// One step of `simplex` (what [`Algorithm::step`] does, without a random generator: the
    /// method draws none after `init`). A converged simplex is left unchanged.
    ///
    /// # Errors
    /// [`Error::StateMismatch`] for a simplex of another problem shape; NaN from the problem.
    pub fn step_simplex<P: Problem + ?Sized>(
        &self,
        problem: &P,
        s: &mut Simplex,
    ) -> Result<(), Error> {
        if problem.dimension() != s.dim || problem.num_constraints() != s.m {
            return Err(Error::StateMismatch {
                state_dimension: s.dim,
                state_constraints: s.m,
                problem_dimension: problem.dimension(),
                problem_constraints: problem.num_constraints(),
            });
        }
        if s.finished {
            return Ok(());
        }
        if s.spent < s.run_budget {
            s.sort();
            if s.collapsed() {
                s.end_run(problem, self)?;
            } else {
                s.iterate(problem)?;
            }
        } else {
            s.end_run(problem, self)?;
        }
        s.generation += 1;
        Ok(())
    }
}

impl Algorithm for NelderMead {
    type State = Simplex;

    fn name(&self) -> &'static str {
        "Nelder-Mead"
    }

    /// Starts from a point drawn uniformly in the box (use [`NelderMead::init_at`] for a chosen
    /// start).
    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<Simplex, Error> {
        validate_problem(problem)?;
        let start: Vec<f64> = problem
            .bounds()
            .iter()
            .map(|&(lo, hi)| lo + rng.random::<f64>() * (hi - lo))
            .collect();
        self.init_at(problem, &start)
    }

    /// Starts from the single point in `starts` (checked against the box), or as
    /// [`init`](Algorithm::init) when `starts` is empty.
    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<Simplex, Error> {
        if starts.is_empty() {
            return self.init(problem, rng);
        }
        validate_problem(problem)?;
        crate::population::check_starts(problem.bounds(), starts, 1)?;
        self.init_at(problem, starts)
    }

    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut Simplex,
        _rng: &mut R,
    ) -> Result<(), Error> {
        self.step_simplex(problem, state)
    }
}

/// One evaluated point: coordinates, barrier value, objective, violation, constraint values.
#[derive(Debug, Clone)]
struct Trial {
    x: Vec<f64>,
    g: Vec<f64>,
    value: f64,
    objective: f64,
    violation: f64,
}

impl Trial {
    fn new(d: usize, m: usize) -> Self {
        Self {
            x: vec![0.0; d],
            g: vec![0.0; m],
            value: f64::INFINITY,
            objective: f64::INFINITY,
            violation: f64::INFINITY,
        }
    }
}

/// Stable insertion sort of `order` by `values[order[..]]` (`total_cmp`), allocation-free.
fn sort_by_value(order: &mut [usize], values: &[f64]) {
    // Skip the sorted prefix (after most iterations all but the replaced vertex, the last):
    // insertion sort leaves it as it is, so the permutation is the same.
    let mut start = order.len();
    for (i, w) in order.windows(2).enumerate() {
        if greater(values[w[0]], values[w[1]]) {
            start = i + 1;
            break;
        }
    }
    for i in start..order.len() {
        // Vertex `order[i]` moves down past every greater one (the swaps of insertion sort, as
        // one shift).
        let (x, vx) = (order[i], values[order[i]]);
        let mut j = i;
        while j > 0 && greater(values[order[j - 1]], vx) {
            order[j] = order[j - 1];
            j -= 1;
        }
        order[j] = x;
    }
}

/// `a.total_cmp(&b).is_gt()`, by the plain comparisons first (the same answer: they differ
/// from `total_cmp` only for equal values, ±0 and NaN, which go to `total_cmp`).
#[inline(always)]
fn greater(a: f64, b: f64) -> bool {
    if a > b {
        true
    } else if a < b {
        false
    } else {
        a.total_cmp(&b).is_gt()
    }
}

/// The barrier value of `x` (+∞ outside the box or when infeasible), its objective and its
/// violation; counts one evaluation.
fn barrier<P: Problem + ?Sized>(
    problem: &P,
    bounds: &[(f64, f64)],
    x: &[f64],
    g: &mut [f64],
    evaluations: &mut usize,
) -> Result<(f64, f64, f64), Error> {
    *evaluations += 1;
    // Every coordinate tested, without an early exit (a loop the compiler can vectorise).
    let inside = x.iter().zip(bounds).fold(true, |inside, (x, &(lo, hi))| {
        inside & (lo <= *x && *x <= hi)
    });
    if !inside {
        return Ok((f64::INFINITY, f64::INFINITY, f64::INFINITY));
    }
    let (f, v) = evaluate_point(problem, x, g)?;
    Ok((if v > 0.0 { f64::INFINITY } else { f }, f, v))
}

/// The state of [`NelderMead`]: the `d + 1` vertices with their values, the anchor (best restart
/// result), the current simplex size and the counters. All buffers are allocated by
/// [`NelderMead::init_at`]; a step allocates nothing.
#[derive(Debug, Clone)]
pub struct Simplex {
    dim: usize,
    m: usize,
    bounds: Vec<(f64, f64)>,
    scale: Vec<f64>,
    points: Vec<f64>,
    values: Vec<f64>,
    objectives: Vec<f64>,
    violations: Vec<f64>,
    constraints: Vec<f64>,
    /// Vertex indices from best to worst (after a sort).
    order: Vec<usize>,
    centroid: Vec<f64>,
    /// Σ of all d + 1 vertices, updated as vertices are replaced (the centroid of all but the
    /// worst is `(sum − worst) / d`: O(d) per iteration) and summed afresh after a shrink, at
    /// a restart and every d + 1 iterations (so rounding cannot accumulate).
    sum: Vec<f64>,
    /// Iterations since `sum` was last summed afresh.
    sum_age: usize,
    reflected: Trial,
    trial: Trial,
    anchor: Trial,
    /// The best point evaluated so far (lowest barrier value, the first of equals): what
    /// [`State`] reports.
    best: Trial,
    step: f64,
    run_budget: usize,
    spent: usize,
    generation: usize,
    evaluations: usize,
    finished: bool,
}

impl Simplex {
    /// Number of variables.
    #[must_use]
    pub fn dimension(&self) -> usize {
        self.dim
    }
    /// Vertex `i` (`0..=dimension()`, in storage order).
    #[must_use]
    pub fn vertex(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }
    /// The barrier value of each vertex (+∞ for an infeasible or out-of-box vertex).
    #[must_use]
    pub fn vertex_values(&self) -> &[f64] {
        &self.values
    }
    /// The current run's simplex size (in the initial step's unit).
    #[must_use]
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// Stable insertion sort of `order` by value (allocation-free; the same permutation as any
    /// stable sort).
    fn sort(&mut self) {
        sort_by_value(&mut self.order, &self.values);
    }

    /// Whether the (sorted) simplex has collapsed or its values agree: the largest coordinate
    /// distance to the best vertex is below [`X_TOLERANCE`] (searched only until one distance
    /// is not: O(1) for a simplex that has not collapsed), or the values agree.
    fn collapsed(&self) -> bool {
        let d = self.dim;
        let (lo, hi) = (self.order[0], self.order[d]);
        let (f_lo, f_hi) = (self.values[lo], self.values[hi]);
        if f_hi.is_finite() && f_hi - f_lo <= F_TOLERANCE * f_lo.abs() {
            return true;
        }
        let best = &self.points[lo * d..(lo + 1) * d];
        // (A NaN distance counts as small, as it did in the maximum this replaces.)
        !self.order[1..].iter().any(|&v| {
            self.points[v * d..(v + 1) * d]
                .iter()
                .zip(best)
                .any(|(a, b)| (a - b).abs() >= X_TOLERANCE)
        })
    }

    /// Sums the vertices afresh into `sum`.
    fn recompute_sum(&mut self) {
        let d = self.dim;
        self.sum.fill(0.0);
        for vertex in self.points.chunks_exact(d) {
            for (s, x) in self.sum.iter_mut().zip(vertex) {
                *s += x;
            }
        }
        self.sum_age = 0;
    }

    /// Copies `t` into vertex `v`.
    fn store(&mut self, v: usize, which: Which) {
        let (d, m) = (self.dim, self.m);
        let t = match which {
            Which::Reflected => &self.reflected,
            Which::Trial => &self.trial,
            Which::Anchor => &self.anchor,
        };
        let vertex = &mut self.points[v * d..(v + 1) * d];
        for ((s, old), new) in self.sum.iter_mut().zip(vertex.iter()).zip(&t.x) {
            *s += new - old;
        }
        vertex.copy_from_slice(&t.x);
        self.constraints[v * m..(v + 1) * m].copy_from_slice(&t.g);
        self.values[v] = t.value;
        self.objectives[v] = t.objective;
        self.violations[v] = t.violation;
        if t.value < self.best.value {
            let b = &mut self.best;
            b.x.copy_from_slice(&t.x);
            b.g.copy_from_slice(&t.g);
            b.value = t.value;
            b.objective = t.objective;
            b.violation = t.violation;
        }
    }

    /// Evaluates `centroid + t (vertex w − centroid)` (or, for a shrink, around vertex `base`)
    /// into the reflected or the trial buffer.
    fn propose<P: Problem + ?Sized>(
        &mut self,
        problem: &P,
        base: Option<usize>,
        w: usize,
        t: f64,
        into: Which,
    ) -> Result<f64, Error> {
        let d = self.dim;
        let out = match into {
            Which::Reflected => &mut self.reflected,
            _ => &mut self.trial,
        };
        let c: &[f64] = match base {
            None => &self.centroid,
            Some(b) => &self.points[b * d..(b + 1) * d],
        };
        let wv = &self.points[w * d..(w + 1) * d];
        let (c, bounds) = (&c[..d], &self.bounds[..d]);
        for (k, x) in out.x[..d].iter_mut().enumerate() {
            let (lo, hi) = bounds[k];
            let y = c[k] + t * (wv[k] - c[k]);
            // A frozen variable (equal bounds) stays exactly at its value.
            *x = if hi <= lo { lo } else { y };
        }
        (out.value, out.objective, out.violation) = barrier(
            problem,
            &self.bounds,
            &out.x,
            &mut out.g,
            &mut self.evaluations,
        )?;
        Ok(out.value)
    }

    /// One Nelder–Mead iteration on the sorted simplex.
    fn iterate<P: Problem + ?Sized>(&mut self, problem: &P) -> Result<(), Error> {
        let d = self.dim;
        if self.sum_age > d {
            self.recompute_sum();
        }
        self.sum_age += 1;
        let (best, second_worst, worst) = (self.order[0], self.order[d - 1], self.order[d]);
        // The centroid of all vertices but the worst, from the running sum: O(d).
        let n = d as f64;
        let w = &self.points[worst * d..(worst + 1) * d];
        for ((c, s), x) in self.centroid.iter_mut().zip(&self.sum).zip(w) {
            *c = (s - x) / n;
        }
        let fr = self.propose(problem, None, worst, -REFLECTION, Which::Reflected)?;
        self.spent += 1;
        if fr < self.values[best] {
            let fe = self.propose(problem, None, worst, -EXPANSION, Which::Trial)?;
            self.spent += 1;
            self.store(
                worst,
                if fe < fr {
                    Which::Trial
                } else {
                    Which::Reflected
                },
            );
        } else if fr < self.values[second_worst] {
            self.store(worst, Which::Reflected);
        } else {
            let t = if fr < self.values[worst] {
                -CONTRACTION
            } else {
                CONTRACTION
            };
            let fk = self.propose(problem, None, worst, t, Which::Trial)?;
            self.spent += 1;
            if fk < self.values[worst].min(fr) {
                self.store(worst, Which::Trial);
            } else {
                for r in 1..=d {
                    let v = self.order[r];
                    self.propose(problem, Some(best), v, SHRINK, Which::Trial)?;
                    self.store(v, Which::Trial);
                    self.spent += 1;
                }
                self.recompute_sum();
            }
        }
        Ok(())
    }

    /// Ends a run: the best vertex moves the anchor if it beats it by the relative
    /// [`RESTART_IMPROVEMENT`], else the size shrinks; then restarts or finishes.
    fn end_run<P: Problem + ?Sized>(&mut self, problem: &P, nm: &NelderMead) -> Result<(), Error> {
        self.sort();
        let (d, m) = (self.dim, self.m);
        let b = self.order[0];
        let f_anchor = self.anchor.value;
        let threshold = if f_anchor >= 0.0 {
            f_anchor * (1.0 - RESTART_IMPROVEMENT)
        } else {
            f_anchor * (1.0 + RESTART_IMPROVEMENT)
        };
        if self.values[b] < threshold {
            let a = &mut self.anchor;
            a.x.copy_from_slice(&self.points[b * d..(b + 1) * d]);
            a.g.copy_from_slice(&self.constraints[b * m..(b + 1) * m]);
            a.value = self.values[b];
            a.objective = self.objectives[b];
            a.violation = self.violations[b];
        } else {
            self.step *= RESTART_FACTOR;
        }
        self.restart_or_finish(problem, nm)
    }

    /// Starts a run around the anchor if the budget and the size allow, else finishes.
    fn restart_or_finish<P: Problem + ?Sized>(
        &mut self,
        problem: &P,
        nm: &NelderMead,
    ) -> Result<(), Error> {
        if !(self.evaluations < nm.max_evaluations && self.step > nm.min_step) {
            self.finished = true;
            return Ok(());
        }
        let d = self.dim;
        let budget = nm.max_evaluations - self.evaluations;
        for v in 0..=d {
            self.store(v, Which::Anchor);
            self.order[v] = v;
        }
        for i in 1..=d {
            let (lo, hi) = self.bounds[i - 1];
            let h = if hi <= lo {
                0.0
            } else {
                self.step * self.scale[i - 1]
            };
            let t = &mut self.trial;
            t.x.copy_from_slice(&self.anchor.x);
            t.x[i - 1] += h;
            (t.value, t.objective, t.violation) =
                barrier(problem, &self.bounds, &t.x, &mut t.g, &mut self.evaluations)?;
            if !t.value.is_finite() {
                t.x[i - 1] = self.anchor.x[i - 1] - h;
                (t.value, t.objective, t.violation) =
                    barrier(problem, &self.bounds, &t.x, &mut t.g, &mut self.evaluations)?;
            }
            self.store(i, Which::Trial);
        }
        self.recompute_sum();
        self.run_budget = budget.saturating_sub(2 * d);
        self.spent = 0;
        Ok(())
    }
}

#[derive(Debug, Clone, Copy)]
enum Which {
    Reflected,
    Trial,
    Anchor,
}

impl State for Simplex {
    fn generation(&self) -> usize {
        self.generation
    }
    fn evaluations(&self) -> usize {
        self.evaluations
    }
    fn best_position(&self) -> &[f64] {
        &self.best.x
    }
    fn best_objective(&self) -> f64 {
        self.best.objective
    }
    fn best_violation(&self) -> f64 {
        self.best.violation
    }
    fn best_constraints(&self) -> &[f64] {
        &self.best.g
    }
    fn mean_objective(&self) -> f64 {
        self.values.iter().sum::<f64>() / self.values.len() as f64
    }
    fn feasible_fraction(&self) -> f64 {
        self.violations.iter().filter(|&&v| v <= 0.0).count() as f64 / self.values.len() as f64
    }
    fn is_converged(&self) -> bool {
        self.finished
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// The insertion sort (with its sorted-prefix skip and the plain comparisons first) gives
    /// the permutation of a stable sort by `total_cmp`: with ties, ±0, infinities and NaN, from
    /// random orders and from sorted ones with the last entry replaced.
    #[test]
    fn sort_by_value_is_a_stable_total_cmp_sort() {
        let pool = [
            0.0,
            -0.0,
            1.0,
            1.0,
            -2.5,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            3.0,
            1e-300,
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for n in 1..12 {
            for trial in 0..200 {
                let values: Vec<f64> = (0..n)
                    .map(|_| pool[rng.random_range(0..pool.len())])
                    .collect();
                let mut order: Vec<usize> = (0..n).collect();
                if trial % 2 == 0 {
                    for i in (1..n).rev() {
                        order.swap(i, rng.random_range(0..=i));
                    }
                } else {
                    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
                    order.rotate_left(rng.random_range(0..n));
                }
                let mut expected = order.clone();
                expected.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
                sort_by_value(&mut order, &values);
                assert_eq!(order, expected, "n {n}, trial {trial}, values {values:?}");
            }
        }
    }
}
