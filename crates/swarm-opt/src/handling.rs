//! Constraint handling (Deb's feasibility rules, resample-until-feasible, the ε-constrained
//! method) and boundary handling.
//!
//! **Deb's feasibility rules** (K. Deb, "An efficient constraint handling method for genetic
//! algorithms", Comput. Methods Appl. Mech. Engrg. 186, 311–338, 2000,
//! doi:10.1016/S0045-7825(99)00389-8): of two candidates, a feasible one beats an infeasible one;
//! of two feasible ones the smaller objective wins; of two infeasible ones the smaller total
//! violation `Σ_k max(0, g_k(x))` wins. A point is feasible when its total violation is exactly 0,
//! i.e. every `g_k(x) ≤ 0`. These rules rank every comparison the optimizers make (personal-best
//! updates, the global best, DE selection) under both constraint-handling modes.
//!
//! **Resample until feasible** is the paper's rule (Pak, Kong & Ri 2023, section 3.3, steps 2, 6
//! and 13): a candidate that violates a constraint is generated again (re-initialised in step 2,
//! a new PSO move with fresh r1, r2 in step 6, a new mutation and crossover in step 13). The paper
//! repeats "until it does" (step 2 literally says "if it *agrees* with" the constraints,
//! "initialize the particle again" — read as *disagrees*, as in steps 6 and 13); we bound the repetitions by `max_retries`, count each retry as an
//! evaluation, and after the bound keep the last candidate and rank it with Deb's rules.
//!
//! **The ε-constrained method** (T. Takahama, S. Sakai, "Constrained optimization by the ε
//! constrained differential evolution with an archive and gradient-based mutation", Proc. IEEE
//! CEC 2010, 1680–1688, doi:10.1109/CEC.2010.5586484, the winner of the CEC 2010 competition on
//! constrained optimization; the method itself: T. Takahama, S. Sakai, "Constrained optimization
//! by the ε constrained differential evolution with gradient-based mutation and feasible
//! elites", Proc. IEEE CEC 2006, 1–8, doi:10.1109/CEC.2006.1688283). Candidates are compared by
//! the **ε-level comparison** ([`epsilon_better`]): two candidates whose total violations are
//! both ≤ ε (or equal) are ranked by objective, otherwise by violation. So while ε > 0 points
//! slightly outside the feasible region compete on their objective, and a population can cross
//! an infeasible gap or approach an optimum on an active constraint from both sides. The level
//! follows the papers' schedule ([`EpsilonLevel`]):
//!
//! * ε(0) = φ(x_θ), the total violation of the θ-th best member of the initial population by
//!   violation, θ = ⌈θ_rate · N⌉ (θ_rate = 0.2 in both papers);
//! * ε(t) = ε(0) · (1 − t/T_c)^cp for t < T_c, and 0 from T_c on (both papers' eq. for the
//!   level; cp = 5 in the 2006 paper; T_c = 0.2 · T_max in the 2010 paper).
//!
//! Here t counts **evaluations**, not generations (so the schedule means the same for every
//! population size and for L-SHADE's shrinking population), and T_c is given in evaluations.
//! From T_c on the comparison is exactly Deb's rules, so the run ends ranked by true feasibility.
//! The population algorithms (PSO, DE, PSO-DE, jDE, L-SHADE: every comparison goes through
//! [`Population`](crate::Population)) accept it; it is not a default anywhere. The papers'
//! gradient-based mutation and archive are not part of this option, and without them a long
//! ε phase can hurt: on g06 ([`G06`](crate::benchmarks::G06), an all-infeasible initial
//! population, the objective smallest at an infeasible corner) DE/rand/1 with 20 000
//! evaluations reaches the optimum in 9 of 10 seeds with T_c = 500 but in 0 of 10 with
//! T_c ≥ 2000 (the population gathers at the corner while ε is large and cannot leave it),
//! while L-SHADE does in 10 of 10 for every T_c from 500 to 4000 (`tests/epsilon.rs`).

/// How candidates that violate `g(x) ≤ 0` are treated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum ConstraintHandling {
    /// Deb's feasibility rules only (the default; serde `"deb"`).
    #[default]
    Deb,
    /// The paper's rule: regenerate an infeasible candidate up to `max_retries` times (each retry
    /// is one more evaluation); a candidate still infeasible after that is kept and ranked by Deb's
    /// rules. Serde: `{"resample": {"max_retries": 20}}` (TOML:
    /// `constraints = { resample = { max_retries = 20 } }`).
    Resample {
        /// The most regenerations per candidate and generation.
        max_retries: usize,
    },
    /// The ε-constrained method (Takahama & Sakai): ε-level comparisons with the level of
    /// [`EpsilonLevel`], decreasing to 0 (Deb's rules) after `EpsilonLevel::control_evaluations`
    /// evaluations. Serde: `{"epsilon": {"control_evaluations": 1000}}` (the other fields
    /// defaulted).
    Epsilon(EpsilonLevel),
}

impl ConstraintHandling {
    /// The default bound on retries for [`ConstraintHandling::Resample`].
    pub const DEFAULT_MAX_RETRIES: usize = 20;

    /// `Resample { max_retries: DEFAULT_MAX_RETRIES }`.
    #[must_use]
    pub const fn resample() -> Self {
        Self::Resample {
            max_retries: Self::DEFAULT_MAX_RETRIES,
        }
    }

    /// The most regenerations per candidate: 0 for [`Deb`](Self::Deb).
    ///
    /// ```
    /// use swarm_opt::ConstraintHandling;
    /// assert_eq!(ConstraintHandling::Deb.max_retries(), 0);
    /// assert_eq!(ConstraintHandling::resample().max_retries(), 20);
    /// ```
    #[must_use]
    pub const fn max_retries(self) -> usize {
        match self {
            Self::Deb | Self::Epsilon(_) => 0,
            Self::Resample { max_retries } => max_retries,
        }
    }
}

crate::params::validated_settings! {
    /// The ε level schedule of the ε-constrained method (see the [module docs](self)):
    /// ε(0) = the violation of the θ-th member by violation (θ = ⌈`theta` · N⌉), then
    /// ε(t) = ε(0) (1 − t/T_c)^cp for t < T_c evaluations, 0 after. Defaults: θ rate 0.2 and
    /// cp = 5 (Takahama & Sakai 2006), T_c = 1000 evaluations (the papers' 0.2 · T_max is a
    /// fraction of the budget, which the handling does not know: give
    /// [`with_control_evaluations`](Self::with_control_evaluations) for yours).
    ///
    /// # Example
    /// ```
    /// use swarm_opt::handling::EpsilonLevel;
    /// let e = EpsilonLevel::default().with_control_evaluations(400)?;
    /// assert_eq!(e.level(2.0, 0), 2.0);
    /// assert!((e.level(2.0, 200) - 2.0 * 0.5f64.powi(5)).abs() < 1e-15);
    /// assert_eq!(e.level(2.0, 400), 0.0);
    /// assert!(EpsilonLevel::default().with_cp(-1.0).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct EpsilonLevel via EpsilonLevelTwin = "EpsilonLevelTwin" {
        theta: f64,
        cp: f64,
        control_evaluations: usize,
    }
    |r| EpsilonLevel::new(r.theta, r.cp, r.control_evaluations)
}

impl Default for EpsilonLevel {
    fn default() -> Self {
        Self::TAKAHAMA_SAKAI
    }
}

impl EpsilonLevel {
    /// θ rate 0.2, cp = 5, T_c = 1000 evaluations.
    pub const TAKAHAMA_SAKAI: Self = Self {
        theta: 0.2,
        cp: 5.0,
        control_evaluations: 1000,
    };

    /// A validated schedule.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`](crate::Error::ParameterOutOfRange) naming the first bad
    /// value.
    pub fn new(theta: f64, cp: f64, control_evaluations: usize) -> Result<Self, crate::Error> {
        Self::default()
            .with_theta(theta)?
            .with_cp(cp)?
            .with_control_evaluations(control_evaluations)
    }
    /// The θ rate ∈ (0, 1]: ε(0) is the violation of the ⌈θ · N⌉-th member by violation.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`](crate::Error::ParameterOutOfRange).
    pub fn with_theta(mut self, theta: f64) -> Result<Self, crate::Error> {
        if !(theta > 0.0 && theta <= 1.0) {
            return Err(crate::Error::ParameterOutOfRange {
                name: "epsilon theta",
                value: theta,
                range: "(0, 1]",
            });
        }
        self.theta = theta;
        Ok(self)
    }
    /// The exponent cp > 0 (finite) of the schedule.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`](crate::Error::ParameterOutOfRange).
    pub fn with_cp(mut self, cp: f64) -> Result<Self, crate::Error> {
        if !(cp > 0.0 && cp.is_finite()) {
            return Err(crate::Error::ParameterOutOfRange {
                name: "epsilon cp",
                value: cp,
                range: "(0, inf)",
            });
        }
        self.cp = cp;
        Ok(self)
    }
    /// T_c ≥ 1: the evaluation count from which ε = 0.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`](crate::Error::ParameterOutOfRange).
    pub fn with_control_evaluations(mut self, evaluations: usize) -> Result<Self, crate::Error> {
        if evaluations == 0 {
            return Err(crate::Error::ParameterOutOfRange {
                name: "epsilon control evaluations",
                value: 0.0,
                range: "[1, inf)",
            });
        }
        self.control_evaluations = evaluations;
        Ok(self)
    }
    /// The θ rate.
    #[must_use]
    pub fn theta(&self) -> f64 {
        self.theta
    }
    /// The exponent cp.
    #[must_use]
    pub fn cp(&self) -> f64 {
        self.cp
    }
    /// T_c in evaluations.
    #[must_use]
    pub fn control_evaluations(&self) -> usize {
        self.control_evaluations
    }
    /// ε(t) = ε(0) (1 − t/T_c)^cp for t < T_c evaluations, else 0.
    #[must_use]
    pub fn level(&self, epsilon0: f64, evaluations: usize) -> f64 {
        if evaluations >= self.control_evaluations {
            return 0.0;
        }
        let r = 1.0 - evaluations as f64 / self.control_evaluations as f64;
        epsilon0 * r.powf(self.cp)
    }
    /// ε(0) from the members' total violations: the ⌈θ · N⌉-th smallest. Reorders `scratch`
    /// (which holds the violations on entry; no allocation).
    pub(crate) fn initial_level(&self, scratch: &mut [f64]) -> f64 {
        if scratch.is_empty() {
            return 0.0;
        }
        let n = scratch.len();
        let k = ((self.theta * n as f64).ceil() as usize).clamp(1, n) - 1;
        let (_, v, _) = scratch.select_nth_unstable_by(k, f64::total_cmp);
        if v.is_finite() { *v } else { 0.0 }
    }
}

/// What to do with a coordinate that a PSO move or a DE mutation puts outside `[lower, upper]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum BoundaryHandling {
    /// Set it to the violated bound (PSO: and zero that velocity component). The default; serde
    /// `"clamp"` (likewise `"reflect"`, `"resample"`).
    #[default]
    Clamp,
    /// Mirror it back into the box (repeatedly, for a far overshoot; PSO: and reverse that
    /// velocity component).
    Reflect,
    /// Draw it again uniformly in `[lower, upper]` (PSO: and zero that velocity component).
    Resample,
}

impl BoundaryHandling {
    /// Applies the rule to coordinate `x` of a box `[lo, hi]`; returns the new coordinate and
    /// what becomes of a PSO velocity component `v`. Draws a random number only for
    /// [`Resample`](Self::Resample) and only when `x` is outside.
    ///
    /// ```
    /// use rand::SeedableRng;
    /// use swarm_opt::{BoundaryHandling, handling::Velocity};
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    /// let (x, v) = BoundaryHandling::Reflect.apply(1.25, 0.0, 1.0, &mut rng);
    /// assert!((x - 0.75).abs() < 1e-15 && v == Velocity::Reverse);
    /// assert_eq!(BoundaryHandling::Clamp.apply(0.5, 0.0, 1.0, &mut rng), (0.5, Velocity::Keep));
    /// ```
    #[inline]
    pub fn apply<R: rand::Rng + ?Sized>(
        self,
        x: f64,
        lo: f64,
        hi: f64,
        rng: &mut R,
    ) -> (f64, Velocity) {
        if x >= lo && x <= hi {
            return (x, Velocity::Keep);
        }
        match self {
            Self::Clamp => (x.clamp(lo, hi), Velocity::Zero),
            Self::Reflect => (reflect(x, lo, hi), Velocity::Reverse),
            Self::Resample => (lo + rng.random::<f64>() * (hi - lo), Velocity::Zero),
        }
    }
}

/// What a boundary rule does to the PSO velocity component of a coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Velocity {
    /// The coordinate was inside: keep the component.
    Keep,
    /// Set the component to zero.
    Zero,
    /// Reverse the component (reflection).
    Reverse,
}

impl Velocity {
    /// The velocity component `v` after the rule.
    #[inline]
    #[must_use]
    pub fn of(self, v: f64) -> f64 {
        match self {
            Self::Keep => v,
            Self::Zero => 0.0,
            Self::Reverse => -v,
        }
    }
}

/// Mirrors `x` into `[lo, hi]` (a triangle wave of period `2(hi − lo)`).
#[inline]
fn reflect(x: f64, lo: f64, hi: f64) -> f64 {
    let w = hi - lo;
    if !x.is_finite() || w <= 0.0 {
        return x.clamp(lo, hi);
    }
    let t = (x - lo).rem_euclid(2.0 * w);
    let y = if t > w { lo + (2.0 * w - t) } else { lo + t };
    y.clamp(lo, hi)
}

/// Total constraint violation `Σ max(0, g_k)`; 0 exactly when the point is feasible.
///
/// ```
/// assert_eq!(swarm_opt::handling::violation(&[-1.0, 0.5, 2.0]), 2.5);
/// ```
#[inline]
#[must_use]
pub fn violation(g: &[f64]) -> f64 {
    g.iter().map(|&v| if v > 0.0 { v } else { 0.0 }).sum()
}

/// Deb's rule: is candidate `a = (objective, violation)` strictly better than `b`?
///
/// ```
/// use swarm_opt::handling::deb_better;
/// assert!(deb_better(100.0, 0.0, -100.0, 1e-9)); // feasible beats infeasible
/// assert!(deb_better(1.0, 0.0, 2.0, 0.0)); // then the objective
/// assert!(deb_better(9.0, 0.5, -9.0, 1.0)); // infeasible: the violation
/// ```
#[inline]
#[must_use]
pub fn deb_better(fa: f64, va: f64, fb: f64, vb: f64) -> bool {
    match (va <= 0.0, vb <= 0.0) {
        (true, true) => fa < fb,
        (true, false) => true,
        (false, true) => false,
        (false, false) => va < vb,
    }
}

/// The ε-level comparison (Takahama & Sakai): is `a = (objective, violation)` strictly better
/// than `b` at level `epsilon`? Both violations ≤ ε, or equal: the smaller objective; otherwise
/// the smaller violation. At `epsilon <= 0` this is exactly [`deb_better`].
///
/// ```
/// use swarm_opt::handling::{deb_better, epsilon_better};
/// // A slightly infeasible point with a lower objective wins at ε = 0.1, not under Deb.
/// assert!(epsilon_better(1.0, 0.05, 2.0, 0.0, 0.1));
/// assert!(!deb_better(1.0, 0.05, 2.0, 0.0));
/// // Beyond ε the violation decides.
/// assert!(!epsilon_better(1.0, 0.5, 2.0, 0.0, 0.1));
/// ```
#[inline]
#[must_use]
pub fn epsilon_better(fa: f64, va: f64, fb: f64, vb: f64, epsilon: f64) -> bool {
    if epsilon <= 0.0 {
        return deb_better(fa, va, fb, vb);
    }
    if (va <= epsilon && vb <= epsilon) || va.total_cmp(&vb).is_eq() {
        fa < fb
    } else {
        va < vb
    }
}

/// Deb's rule, non-strict: is `a` at least as good as `b`?
///
/// ```
/// assert!(swarm_opt::handling::deb_not_worse(2.0, 0.0, 2.0, 0.0));
/// ```
#[inline]
#[must_use]
pub fn deb_not_worse(fa: f64, va: f64, fb: f64, vb: f64) -> bool {
    !deb_better(fb, vb, fa, va)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn deb_rules() {
        // feasible beats infeasible, whatever the objectives
        assert!(deb_better(100.0, 0.0, -100.0, 1e-9));
        assert!(!deb_better(-100.0, 1e-9, 100.0, 0.0));
        // among feasible: objective
        assert!(deb_better(1.0, 0.0, 2.0, 0.0));
        assert!(!deb_better(2.0, 0.0, 2.0, 0.0));
        assert!(deb_not_worse(2.0, 0.0, 2.0, 0.0));
        // among infeasible: violation, objective ignored
        assert!(deb_better(100.0, 0.5, -100.0, 1.0));
        assert!(!deb_better(-100.0, 1.0, 100.0, 0.5));
    }

    #[test]
    fn violation_sums_positive_parts() {
        approx::assert_relative_eq!(violation(&[-1.0, 0.5, 2.0, 0.0]), 2.5, epsilon = 1e-15);
        assert!(violation(&[-1.0, 0.0, -3.0]) <= 0.0);
        assert!(violation(&[]) <= 0.0);
    }

    #[test]
    fn reflect_mirrors_into_box() {
        approx::assert_relative_eq!(reflect(1.2, 0.0, 1.0), 0.8, epsilon = 1e-12);
        approx::assert_relative_eq!(reflect(-0.3, 0.0, 1.0), 0.3, epsilon = 1e-12);
        // far overshoot: 2.3 → 0.3 (two widths), -1.2 → 0.8
        approx::assert_relative_eq!(reflect(2.3, 0.0, 1.0), 0.3, epsilon = 1e-12);
        approx::assert_relative_eq!(reflect(-1.2, 0.0, 1.0), 0.8, epsilon = 1e-12);
    }

    #[test]
    fn boundary_rules_stay_inside() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for rule in [
            BoundaryHandling::Clamp,
            BoundaryHandling::Reflect,
            BoundaryHandling::Resample,
        ] {
            for &x in &[-5.0, -1.0, 0.5, 3.0, 17.0, 1e300] {
                let (y, _) = rule.apply(x, -1.0, 3.0, &mut rng);
                assert!((-1.0..=3.0).contains(&y), "{rule:?} {x} -> {y}");
            }
            let (y, k) = rule.apply(0.25, -1.0, 3.0, &mut rng);
            approx::assert_relative_eq!(y, 0.25);
            assert_eq!(k, Velocity::Keep);
        }
        let (y, k) = BoundaryHandling::Clamp.apply(5.0, -1.0, 3.0, &mut rng);
        approx::assert_relative_eq!(y, 3.0);
        assert_eq!(k, Velocity::Zero);
        let (y, k) = BoundaryHandling::Reflect.apply(3.5, -1.0, 3.0, &mut rng);
        approx::assert_relative_eq!(y, 2.5);
        assert_eq!(k, Velocity::Reverse);
        assert_eq!(Velocity::Zero.of(-2.0).to_bits(), 0.0f64.to_bits());
        approx::assert_relative_eq!(Velocity::Reverse.of(-2.0), 2.0);
    }
}
