//! What a [`Runner`](crate::Runner) needs to know of an algorithm's state, whatever its shape.
//!
//! The trait follows argmin's `State`: an algorithm keeps its own state type (a population for
//! PSO, DE and PSO-DE, a simplex for Nelder–Mead; a mean, covariance and step size for CMA-ES, a
//! Pareto archive for a multi-objective method), and the runner reads only the counters and the
//! best point through this trait to decide termination, record the history and build the
//! [`Report`](crate::Report).

/// The part of an optimizer state that the runner reads.
///
/// "Best" is by Deb's feasibility rules (see [`handling`](crate::handling)): a feasible point
/// beats an infeasible one, then the smaller objective (feasible) or the smaller total violation
/// (infeasible) wins.
///
/// # Example
/// A state of a (1+1) search that keeps only its best point:
/// ```
/// use swarm_opt::State;
/// struct Best {
///     x: Vec<f64>,
///     f: f64,
///     evaluations: usize,
///     generation: usize,
/// }
/// impl State for Best {
///     fn generation(&self) -> usize { self.generation }
///     fn evaluations(&self) -> usize { self.evaluations }
///     fn best_position(&self) -> &[f64] { &self.x }
///     fn best_objective(&self) -> f64 { self.f }
///     fn best_violation(&self) -> f64 { 0.0 }
///     fn best_constraints(&self) -> &[f64] { &[] }
/// }
/// let s = Best { x: vec![0.5], f: 0.25, evaluations: 3, generation: 1 };
/// assert!(s.best_is_feasible());
/// assert_eq!(s.mean_objective().to_bits(), 0.25f64.to_bits()); // defaults to the best
/// assert!(!s.is_converged());
/// ```
pub trait State {
    /// Completed generations (iterations); 0 right after `init`.
    fn generation(&self) -> usize;
    /// Objective evaluations so far, including initialisation and every retry.
    fn evaluations(&self) -> usize;
    /// The best point found so far.
    fn best_position(&self) -> &[f64];
    /// Its objective value.
    fn best_objective(&self) -> f64;
    /// Its total constraint violation `Σ max(0, g_k)` (0 when feasible).
    fn best_violation(&self) -> f64;
    /// Its constraint values `g_k`.
    fn best_constraints(&self) -> &[f64];
    /// Whether the best point satisfies every constraint.
    fn best_is_feasible(&self) -> bool {
        self.best_violation() <= 0.0
    }
    /// Mean objective of the members the algorithm keeps (for the history); defaults to the best
    /// objective for a state with a single member.
    fn mean_objective(&self) -> f64 {
        self.best_objective()
    }
    /// Fraction of the kept members that are feasible (for the history); defaults to 1 or 0 by
    /// the best point.
    fn feasible_fraction(&self) -> f64 {
        if self.best_is_feasible() { 1.0 } else { 0.0 }
    }
    /// Whether the algorithm has converged by its own criterion (a collapsed simplex, a spent
    /// internal budget); the runner then stops with
    /// [`Termination::Converged`](crate::Termination::Converged). Defaults to never.
    fn is_converged(&self) -> bool {
        false
    }
    /// The spread of the kept members in the problem's units: the largest, over the variables,
    /// of `max − min` across the members (for [`Runner::tolerance_x`](crate::Runner::tolerance_x)).
    /// Defaults to `None` (no population: the criterion never fires).
    fn spread(&self) -> Option<f64> {
        None
    }
}
