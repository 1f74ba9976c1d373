//! L-SHADE: success-history adaptive DE with linear population size reduction.
//!
//! R. Tanabe, A. Fukunaga, "Improving the search performance of SHADE using linear population
//! size reduction", Proc. IEEE CEC 2014, 1658–1665, doi:10.1109/CEC.2014.6900380 (the winner of
//! the CEC 2014 competition), building on SHADE (R. Tanabe, A. Fukunaga, IEEE CEC 2013,
//! doi:10.1109/CEC.2013.6557555). One generation, for each member `x_i` of the population `P`:
//!
//! 1. pick a memory slot `r_i` uniformly in `1..H`; `CR_i = N(M_CR,r_i, 0.1)` clipped to [0, 1]
//!    (0 when `M_CR,r_i` holds the terminal value ⊥); `F_i = Cauchy(M_F,r_i, 0.1)`, drawn again
//!    while ≤ 0 and truncated at 1;
//! 2. current-to-pbest/1: `v = x_i + F_i (x_pbest − x_i) + F_i (x_r1 − x̃_r2)`, with `x_pbest`
//!    uniform among the `max(2, round(p·N))` best members, `x_r1 ∈ P` and `x̃_r2 ∈ P ∪ A` (the
//!    external archive), `r1 ≠ i`, `r2 ∉ {i, r1}`;
//! 3. binomial crossover with `CR_i` (`j_rand` always from `v`); a coordinate outside `[lo, hi]`
//!    is repaired to the midpoint with the parent, `(lo + x_i,j)/2` or `(hi + x_i,j)/2`;
//! 4. selection `u_i` replaces `x_i` if not worse (Deb's rules, `≤`); if strictly better, `x_i`
//!    goes to the archive (a random member is overwritten when it is full) and `(F_i, CR_i)` with
//!    the improvement `Δ_i` join `S_F`, `S_CR`.
//!
//! Then memory slot `k` (cycling through `1..H`) becomes the weighted Lehmer mean
//! `Σ w F² / Σ w F` of `S_F` and likewise of `S_CR` (`w_i = Δ_i / Σ Δ`; the authors' code and
//! the L-SHADE paper use the Lehmer mean for both, SHADE 2013 the arithmetic mean for CR); `M_CR,k`
//! becomes ⊥ once it is ⊥ or `max S_CR = 0`. Both memories start at 0.5. Finally the next size is
//! `N_{G+1} = round(N_init + (N_min − N_init) · NFE / MAX_NFE)` (eq. (10) of the paper; N_min = 4)
//! and the worst members are removed ([`Population::retain_best`], allocation-free); the archive
//! keeps at most `round(2.6 · N)` members (the authors' code drops the last ones).
//!
//! Defaults are the paper's: `N_init = 18·D`, H = 6, p = 0.11, archive rate 2.6. The size
//! reduction needs the evaluation budget `MAX_NFE`: it is a setting
//! ([`Lshade::with_max_evaluations`]), by default 10 000·D (the CEC budget); the state reports
//! itself converged once it is spent, so a [`Runner`](crate::Runner) stops there
//! ([`Termination::Converged`](crate::Termination::Converged)). Give the runner the same (or no)
//! evaluation limit.
//!
//! # The jSO variant
//!
//! [`LshadeVariant::Jso`] ([`Lshade::JSO`]) is jSO: J. Brest, M. S. Maučec, B. Bošković, "Single
//! objective real-parameter optimization: algorithm jSO", Proc. IEEE CEC 2017, 1311–1318,
//! doi:10.1109/CEC.2017.7969456 (second in the CEC 2017 competition), which is iL-SHADE
//! (Brest et al., CEC 2016, doi:10.1109/CEC.2016.7743922) with a weighted mutation. With
//! `nfe` the evaluations so far and `MAX` the budget, it changes L-SHADE in these points:
//!
//! - `N_init = round(25 · √D · ln D)` (48 at D = 3), H = 5, archive rate 1, both memories start
//!   at `M_F = 0.3`, `M_CR = 0.8`, and the last slot `M_H` holds `(0.9, 0.9)` for good;
//! - `CR_i` is raised to at least 0.7 while `nfe < 0.25 MAX` and 0.6 while `nfe < 0.5 MAX`; `F_i`
//!   is capped at 0.7 while `nfe < 0.6 MAX`;
//! - current-to-pBest-w/1: `v = x_i + F_w (x_pbest − x_i) + F_i (x_r1 − x̃_r2)` with
//!   `F_w = 0.7 F_i` (`nfe < 0.2 MAX`), `0.8 F_i` (`nfe < 0.4 MAX`), `1.2 F_i` after; `x_pbest ≠ x_i`
//!   while `nfe < 0.5 MAX`;
//! - p falls linearly from `p_max` (the [`with_p`](Lshade::with_p) setting, 0.25) to `p_max / 2`:
//!   `p = p_max (1 − nfe / (2 MAX))` (the paper's rule; the authors' code compounds this factor
//!   once per reduction);
//! - the memory update averages with the old value: `M_F,k = (mean_WL(S_F) + M_F,k) / 2`, and
//!   likewise `M_CR,k` (⊥ stays ⊥ as in L-SHADE); the slot index cycles through all H slots as
//!   in the authors' code, and an update that falls on the fixed slot is dropped (their code
//!   writes it there but never reads it: the same run).
//!
//! Everything else (archive, midpoint repair, LPSR, the constraint handling) is L-SHADE's.
//!
//! Under constraints the comparisons are Deb's rules; the improvement `Δ_i` is `|f(x_i) − f(u_i)|`
//! for a feasible parent and the drop in total violation otherwise. Under
//! [`ConstraintHandling::Epsilon`] every comparison (ranking, selection, size reduction) is the
//! ε-level comparison, and `Δ_i` is the objective's change when the two were compared by
//! objective.

use crate::Error;
use crate::algorithm::Algorithm;
use crate::handling::{ConstraintHandling, epsilon_better};
use crate::params::validated_settings;
use crate::population::{Population, Rows};
use crate::problem::{Problem, validate_problem};
use crate::state::State;
use core::cmp::Ordering;
use core::f64::consts::PI;
use rand::Rng;

/// The smallest population L-SHADE reduces to (N_min) and accepts.
pub const LSHADE_MIN_POPULATION: usize = 4;

/// The terminal value ⊥ of the CR memory (any negative value reads as ⊥).
const TERMINAL: f64 = -1.0;

/// jSO's fixed last memory slot, `M_F,H = M_CR,H = 0.9`.
const JSO_FIXED_SLOT: f64 = 0.9;

/// Which member of the L-SHADE family an [`Lshade`] runs (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum LshadeVariant {
    /// L-SHADE as Tanabe & Fukunaga (CEC 2014) describe it (the default; serde `"lshade"`).
    #[default]
    Lshade,
    /// jSO (Brest, Maučec & Bošković, CEC 2017; serde `"jso"`): weighted current-to-pbest
    /// mutation, phase-dependent F and CR limits, a falling p, averaged memory updates.
    Jso,
}

validated_settings! {
    /// L-SHADE (Tanabe & Fukunaga 2014) with the paper's defaults: `N_init = 18·D`, H = 6,
    /// p = 0.11, archive rate 2.6, a budget of 10 000·D evaluations; Deb's rules for
    /// constraints. The boundary rule is the paper's midpoint repair (not configurable).
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{Lshade, Runner, Termination, benchmarks::Rosenbrock};
    /// let lshade = Lshade::default().with_max_evaluations(20_000)?;
    /// // The runner's own limit is never reached: L-SHADE stops at its budget.
    /// let report = Runner::new(Rosenbrock::new(4), lshade)
    ///     .unlimited_generations()
    ///     .max_evaluations(40_000)
    ///     .run()?;
    /// assert_eq!(report.termination, Termination::Converged);
    /// assert!(report.evaluations >= 20_000 && report.objective < 1e-8);
    /// assert!(Lshade::default().with_p(0.0).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    ///
    /// jSO ([`Lshade::JSO`]) at the same budget:
    /// ```
    /// use swarm_opt::{Lshade, LshadeVariant, Runner, benchmarks::Rosenbrock};
    /// let jso = Lshade::JSO.with_max_evaluations(20_000)?;
    /// assert_eq!(jso.variant(), LshadeVariant::Jso);
    /// assert_eq!(jso.initial_population(4), 69); // round(25 · √4 · ln 4)
    /// let report = Runner::new(Rosenbrock::new(4), jso)
    ///     .unlimited_generations()
    ///     .max_evaluations(40_000)
    ///     .run()?;
    /// assert!(report.objective < 1e-8);
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct Lshade via LshadeTwin = "LshadeTwin" {
        population: Option<usize>,
        memory_size: usize,
        p: f64,
        archive_rate: f64,
        max_evaluations: Option<usize>,
        constraints: ConstraintHandling,
        variant: LshadeVariant,
    }
    |r| {
        let mut l = Lshade::default()
            .with_variant(r.variant)
            .with_memory_size(r.memory_size)?
            .with_p(r.p)?
            .with_archive_rate(r.archive_rate)?
            .with_constraint_handling(r.constraints);
        if let Some(n) = r.population {
            l = l.with_population(n)?;
        }
        if let Some(e) = r.max_evaluations {
            l = l.with_max_evaluations(e)?;
        }
        Ok(l)
    }
}

impl Default for Lshade {
    fn default() -> Self {
        Self::TANABE_2014
    }
}

impl Lshade {
    /// The paper's settings (the default).
    pub const TANABE_2014: Self = Self {
        population: None,
        memory_size: 6,
        p: 0.11,
        archive_rate: 2.6,
        max_evaluations: None,
        constraints: ConstraintHandling::Deb,
        variant: LshadeVariant::Lshade,
    };
    /// jSO's settings (Brest, Maučec & Bošković 2017): H = 5, `p_max` = 0.25, archive rate 1,
    /// `N_init = round(25 · √D · ln D)`, [`LshadeVariant::Jso`]; Deb's rules for constraints.
    pub const JSO: Self = Self {
        population: None,
        memory_size: 5,
        p: 0.25,
        archive_rate: 1.0,
        max_evaluations: None,
        constraints: ConstraintHandling::Deb,
        variant: LshadeVariant::Jso,
    };
    /// The smallest initial population ([`LSHADE_MIN_POPULATION`]).
    pub const MIN_POPULATION: usize = LSHADE_MIN_POPULATION;
    /// The default initial population per variable (`N_init = 18·D`).
    pub const POPULATION_PER_VARIABLE: usize = 18;
    /// The default evaluation budget per variable (10 000·D).
    pub const EVALUATIONS_PER_VARIABLE: usize = 10_000;

    /// The paper's defaults.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
    /// The initial population `N_init` (at least [`Self::MIN_POPULATION`]); by default 18·D.
    ///
    /// # Errors
    /// [`Error::PopulationTooSmall`].
    pub fn with_population(mut self, population: usize) -> Result<Self, Error> {
        self.population = Some(crate::params::check_population(
            population,
            Self::MIN_POPULATION,
            "L-SHADE",
        )?);
        Ok(self)
    }
    /// The memory size H ≥ 1.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for 0.
    pub fn with_memory_size(mut self, h: usize) -> Result<Self, Error> {
        if h == 0 {
            return Err(Error::ParameterOutOfRange {
                name: "H",
                value: 0.0,
                range: "[1, inf)",
            });
        }
        self.memory_size = h;
        Ok(self)
    }
    /// The pbest fraction p ∈ (0, 1].
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_p(mut self, p: f64) -> Result<Self, Error> {
        if !(p > 0.0 && p <= 1.0) {
            return Err(Error::ParameterOutOfRange {
                name: "p",
                value: p,
                range: "(0, 1]",
            });
        }
        self.p = p;
        Ok(self)
    }
    /// The archive rate (archive size / population), finite and ≥ 0 (0: no archive).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_archive_rate(mut self, rate: f64) -> Result<Self, Error> {
        self.archive_rate = crate::params::check_coefficient("archive_rate", rate)?;
        Ok(self)
    }
    /// The evaluation budget `MAX_NFE` over which the population shrinks to 4 (≥ 1); by default
    /// 10 000·D.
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
        self.max_evaluations = Some(evaluations);
        Ok(self)
    }
    /// Constraint handling.
    #[must_use]
    pub fn with_constraint_handling(mut self, constraints: ConstraintHandling) -> Self {
        self.constraints = constraints;
        self
    }
    /// The variant's rules, keeping the other settings (H, p, archive rate, population):
    /// start from [`Lshade::JSO`] for jSO's settings as well.
    #[must_use]
    pub fn with_variant(mut self, variant: LshadeVariant) -> Self {
        self.variant = variant;
        self
    }
    /// The variant.
    #[must_use]
    pub fn variant(&self) -> LshadeVariant {
        self.variant
    }
    /// The configured initial population (`None`: 18·D).
    #[must_use]
    pub fn population(&self) -> Option<usize> {
        self.population
    }
    /// The initial population for a problem of `dimension` variables: the setting, else 18·D
    /// (jSO: `round(25 · √D · ln D)`), at least [`Self::MIN_POPULATION`].
    #[must_use]
    pub fn initial_population(&self, dimension: usize) -> usize {
        let default = match self.variant {
            LshadeVariant::Lshade => Self::POPULATION_PER_VARIABLE * dimension,
            LshadeVariant::Jso => {
                let d = dimension as f64;
                (25.0 * d.sqrt() * d.ln()).round() as usize
            }
        };
        self.population.unwrap_or(default.max(Self::MIN_POPULATION))
    }
    /// The configured budget (`None`: 10 000·D).
    #[must_use]
    pub fn max_evaluations(&self) -> Option<usize> {
        self.max_evaluations
    }
    /// The budget for a problem of `dimension` variables.
    #[must_use]
    pub fn budget(&self, dimension: usize) -> usize {
        self.max_evaluations
            .unwrap_or(Self::EVALUATIONS_PER_VARIABLE * dimension)
    }
    /// The memory size H.
    #[must_use]
    pub fn memory_size(&self) -> usize {
        self.memory_size
    }
    /// The pbest fraction p.
    #[must_use]
    pub fn p(&self) -> f64 {
        self.p
    }
    /// The archive rate.
    #[must_use]
    pub fn archive_rate(&self) -> f64 {
        self.archive_rate
    }
    /// Constraint handling.
    #[must_use]
    pub fn constraint_handling(&self) -> ConstraintHandling {
        self.constraints
    }
}

/// `round(rate · n)`.
fn archive_size(n: usize, rate: f64) -> usize {
    (rate * n as f64).round() as usize
}

/// The state of an [`Lshade`] run: the (shrinking) population, the memories, the archive.
#[derive(Debug, Clone)]
pub struct LshadeState {
    population: Population,
    initial_population: usize,
    max_evaluations: usize,
    memory_f: Vec<f64>,
    memory_cr: Vec<f64>,
    memory_position: usize,
    archive: Vec<f64>,
    archive_len: usize,
    archive_limit: usize,
    order: Vec<usize>,
    trial_f: Vec<f64>,
    trial_cr: Vec<f64>,
    success_f: Vec<f64>,
    success_cr: Vec<f64>,
    success_weight: Vec<f64>,
}

impl LshadeState {
    /// The population (its size shrinks from `N_init` to 4).
    #[must_use]
    pub fn population(&self) -> &Population {
        &self.population
    }
    /// The memory of F, `M_F` (H values).
    #[must_use]
    pub fn memory_f(&self) -> &[f64] {
        &self.memory_f
    }
    /// The memory of CR, `M_CR` (H values; `None` for the terminal value ⊥).
    pub fn memory_cr(&self) -> impl Iterator<Item = Option<f64>> + '_ {
        self.memory_cr
            .iter()
            .map(|&v| if v < 0.0 { None } else { Some(v) })
    }
    /// How many parents the archive holds.
    #[must_use]
    pub fn archive_len(&self) -> usize {
        self.archive_len
    }
    /// The evaluation budget the population shrinks over.
    #[must_use]
    pub fn max_evaluations(&self) -> usize {
        self.max_evaluations
    }
}

impl State for LshadeState {
    fn generation(&self) -> usize {
        self.population.generation()
    }
    fn evaluations(&self) -> usize {
        self.population.evaluations()
    }
    fn best_position(&self) -> &[f64] {
        self.population.best_position()
    }
    fn best_objective(&self) -> f64 {
        self.population.best_objective()
    }
    fn best_violation(&self) -> f64 {
        self.population.best_violation()
    }
    fn best_constraints(&self) -> &[f64] {
        self.population.best_constraints()
    }
    fn mean_objective(&self) -> f64 {
        self.population.mean_objective()
    }
    fn feasible_fraction(&self) -> f64 {
        self.population.feasible_fraction()
    }
    fn spread(&self) -> Option<f64> {
        self.population.spread()
    }
    /// The evaluation budget is spent.
    fn is_converged(&self) -> bool {
        self.population.evaluations() >= self.max_evaluations
    }
}

/// The per-generation rules of a variant at the budget fraction `t = nfe / MAX_NFE`
/// (L-SHADE: no floors, caps or weights, so its arithmetic is unchanged).
#[derive(Debug, Clone, Copy)]
struct Phase {
    p_factor: f64,
    cr_floor: f64,
    f_cap: f64,
    fw_scale: f64,
    pbest_not_self: bool,
}

impl Phase {
    fn of(variant: LshadeVariant, t: f64) -> Self {
        match variant {
            LshadeVariant::Lshade => Self {
                p_factor: 1.0,
                cr_floor: 0.0,
                f_cap: 1.0,
                fw_scale: 1.0,
                pbest_not_self: false,
            },
            // Brest, Maučec & Bošković (2017), Algorithm 1 and the authors' code.
            LshadeVariant::Jso => Self {
                p_factor: 1.0 - 0.5 * t.min(1.0),
                cr_floor: if t < 0.25 {
                    0.7
                } else if t < 0.5 {
                    0.6
                } else {
                    0.0
                },
                f_cap: if t < 0.6 { 0.7 } else { 1.0 },
                fw_scale: if t < 0.2 {
                    0.7
                } else if t < 0.4 {
                    0.8
                } else {
                    1.2
                },
                pbest_not_self: t < 0.5,
            },
        }
    }
}

/// A standard normal deviate (Box–Muller, one pair of uniforms per deviate).
#[inline]
fn normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let u1 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// The weighted Lehmer mean `Σ w x² / Σ w x` (weights normalised by the caller or not: the ratio
/// is the same); equal weights when the weights are not usable (an infinite improvement).
fn lehmer(x: &[f64], w: &[f64]) -> f64 {
    let total: f64 = w.iter().sum();
    let usable = total.is_finite() && total > 0.0;
    let (mut num, mut den) = (0.0, 0.0);
    for (&x, &w) in x.iter().zip(w) {
        let w = if usable { w / total } else { 1.0 };
        num += w * x * x;
        den += w * x;
    }
    num / den
}

impl Algorithm for Lshade {
    type State = LshadeState;

    /// `"L-SHADE"`, or `"jSO"` for that variant.
    fn name(&self) -> &'static str {
        match self.variant {
            LshadeVariant::Lshade => "L-SHADE",
            LshadeVariant::Jso => "jSO",
        }
    }

    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<LshadeState, Error> {
        self.init_from(problem, &[], rng)
    }

    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<LshadeState, Error> {
        validate_problem(problem)?;
        let d = problem.dimension();
        let n = self.initial_population(d);
        let mut population = Population::new(problem, n)?;
        population.initialise_from(problem, starts, rng, self.constraints)?;
        let capacity = archive_size(n, self.archive_rate);
        let (mf, mcr) = match self.variant {
            LshadeVariant::Lshade => (0.5, 0.5),
            LshadeVariant::Jso => (0.3, 0.8),
        };
        let (mut memory_f, mut memory_cr) =
            (vec![mf; self.memory_size], vec![mcr; self.memory_size]);
        if self.variant == LshadeVariant::Jso {
            // jSO's last slot is fixed at (0.9, 0.9) and never updated.
            memory_f[self.memory_size - 1] = JSO_FIXED_SLOT;
            memory_cr[self.memory_size - 1] = JSO_FIXED_SLOT;
        }
        Ok(LshadeState {
            population,
            initial_population: n,
            max_evaluations: self.budget(d),
            memory_f,
            memory_cr,
            memory_position: 0,
            archive: vec![0.0; capacity * d],
            archive_len: 0,
            archive_limit: capacity,
            order: (0..n).collect(),
            trial_f: vec![0.5; n],
            trial_cr: vec![0.5; n],
            success_f: Vec::with_capacity(n),
            success_cr: Vec::with_capacity(n),
            success_weight: Vec::with_capacity(n),
        })
    }

    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut LshadeState,
        rng: &mut R,
    ) -> Result<(), Error> {
        let LshadeState {
            population,
            initial_population,
            max_evaluations,
            memory_f,
            memory_cr,
            memory_position,
            archive,
            archive_len,
            archive_limit,
            order,
            trial_f,
            trial_cr,
            success_f,
            success_cr,
            success_weight,
        } = state;
        population.check_problem(problem)?;
        population.check_population(LSHADE_MIN_POPULATION, "L-SHADE")?;
        let (np, d) = (population.population(), population.dimension());
        if memory_f.len() != self.memory_size || order.len() < np {
            return Err(Error::WrongState {
                algorithm: "L-SHADE",
            });
        }
        // Rank the members by Deb's rules, or the ε-level comparison at the level of the last
        // generation (ties by index: a total order, so deterministic).
        let eps = population.epsilon();
        let order = &mut order[..np];
        for (k, o) in order.iter_mut().enumerate() {
            *o = k;
        }
        let phase = Phase::of(
            self.variant,
            population.evaluations() as f64 / *max_evaluations as f64,
        );
        let p = self.p * phase.p_factor;
        let p_num = ((p * np as f64).round() as usize).clamp(2, np);
        {
            let (fo, vo) = (
                population.personal_best_objectives(),
                population.personal_best_violations(),
            );
            let by_rank = |&a: &usize, &b: &usize| {
                if epsilon_better(fo[a], vo[a], fo[b], vo[b], eps) {
                    Ordering::Less
                } else if epsilon_better(fo[b], vo[b], fo[a], vo[a], eps) {
                    Ordering::Greater
                } else {
                    a.cmp(&b)
                }
            };
            // Only the p·N best are used, in rank order: select them, then sort them (the
            // same prefix as a full sort, the order being total).
            order.select_nth_unstable_by(p_num - 1, by_rank);
            order[..p_num].sort_unstable_by(by_rank);
        }
        let h = self.memory_size;
        let (alen, arch) = (*archive_len, &archive[..*archive_len * d]);
        let pbest_pool = &order[..p_num];
        population.generate_and_evaluate(
            problem,
            rng,
            self.constraints,
            Rows::All,
            |row, rng| {
                let i = row.index;
                let x = row.personal_bests;
                let r = rng.random_range(0..h);
                let (mf, mcr) = (memory_f[r], memory_cr[r]);
                let mut cr = if mcr < 0.0 {
                    0.0
                } else {
                    (mcr + 0.1 * normal(rng)).clamp(0.0, 1.0)
                };
                if cr < phase.cr_floor {
                    cr = phase.cr_floor;
                }
                let mut f = loop {
                    let f = mf + 0.1 * (PI * (rng.random::<f64>() - 0.5)).tan();
                    if f > 0.0 {
                        break f.min(1.0);
                    }
                };
                if f > phase.f_cap {
                    f = phase.f_cap;
                }
                trial_f[i] = f;
                trial_cr[i] = cr;
                let pbest = loop {
                    let b = pbest_pool[rng.random_range(0..p_num)];
                    if !(phase.pbest_not_self && b == i) {
                        break b;
                    }
                };
                let fw = f * phase.fw_scale;
                let r1 = loop {
                    let r = rng.random_range(0..np);
                    if r != i {
                        break r;
                    }
                };
                let r2 = loop {
                    let r = rng.random_range(0..np + alen);
                    if r != i && r != r1 {
                        break r;
                    }
                };
                let x_r2 = if r2 < np {
                    &x[r2 * d..(r2 + 1) * d]
                } else {
                    &arch[(r2 - np) * d..(r2 - np + 1) * d]
                };
                let jrand = rng.random_range(0..d);
                let (xs, xp, x1) = (&x[i * d..][..d], &x[pbest * d..][..d], &x[r1 * d..][..d]);
                let (x_r2, bounds, trial) = (&x_r2[..d], &row.bounds[..d], &mut row.trial[..d]);
                for j in 0..d {
                    let xi = xs[j];
                    trial[j] = if j == jrand || rng.random::<f64>() < cr {
                        let v = xi + fw * (xp[j] - xi) + f * (x1[j] - x_r2[j]);
                        let (lo, hi) = bounds[j];
                        if v < lo {
                            0.5 * (lo + xi)
                        } else if v > hi {
                            0.5 * (hi + xi)
                        } else {
                            v
                        }
                    } else {
                        xi
                    };
                }
            },
        )?;

        success_f.clear();
        success_cr.clear();
        success_weight.clear();
        // The trials become the current points (their values stay readable as trial values).
        population.commit_all_trial_points();
        for i in 0..np {
            let (ft, vt) = population.trial_value(i);
            let (fp, vp) = (
                population.personal_best_objectives()[i],
                population.personal_best_violations()[i],
            );
            if population.better(ft, vt, fp, vp) {
                if *archive_limit >= 1 {
                    let slot = if *archive_len < *archive_limit {
                        *archive_len += 1;
                        *archive_len - 1
                    } else {
                        rng.random_range(0..*archive_limit)
                    };
                    archive[slot * d..(slot + 1) * d].copy_from_slice(population.personal_best(i));
                }
                success_f.push(trial_f[i]);
                success_cr.push(trial_cr[i]);
                let eps = population.epsilon();
                let by_objective = (vp <= eps && vt <= eps) || vp.total_cmp(&vt).is_eq();
                success_weight.push(if vp <= 0.0 || (eps > 0.0 && by_objective) {
                    (fp - ft).abs()
                } else {
                    vp - vt
                });
            }
            let improved = population.select_committed(i, false);
            population.set_improved(i, improved);
        }
        population.rescan_global_best();

        // Success-history memory update (slot k cycles through 0..H).
        let fixed = self.variant == LshadeVariant::Jso && *memory_position == h - 1;
        if !success_f.is_empty() && fixed {
            // jSO: the update that falls on the fixed slot is not kept (the authors' code
            // writes it there and never reads it).
            *memory_position = 0;
        } else if !success_f.is_empty() {
            let k = *memory_position;
            let (old_f, old_cr) = (memory_f[k], memory_cr[k]);
            memory_f[k] = lehmer(success_f, success_weight);
            let max_cr = success_cr.iter().copied().fold(0.0, f64::max);
            memory_cr[k] = if memory_cr[k] < 0.0 || max_cr <= 0.0 {
                TERMINAL
            } else {
                lehmer(success_cr, success_weight)
            };
            if self.variant == LshadeVariant::Jso {
                memory_f[k] = 0.5 * (memory_f[k] + old_f);
                if memory_cr[k] >= 0.0 {
                    memory_cr[k] = 0.5 * (memory_cr[k] + old_cr);
                }
            }
            *memory_position = (k + 1) % h;
        }

        // Linear population size reduction, eq. (10).
        let n_init = *initial_population as f64;
        let nfe = population.evaluations().min(*max_evaluations) as f64;
        let n_min = LSHADE_MIN_POPULATION as f64;
        let plan = ((n_min - n_init) / *max_evaluations as f64 * nfe + n_init).round() as usize;
        let plan = plan.max(LSHADE_MIN_POPULATION);
        if plan < np {
            population.retain_best(plan);
            *archive_limit = archive_size(plan, self.archive_rate).min(archive.len() / d);
            *archive_len = (*archive_len).min(*archive_limit);
        }
        population.finish_generation();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// L-SHADE's phase changes nothing; jSO's follows the paper's breakpoints 0.2, 0.25, 0.4,
    /// 0.5 and 0.6 of the budget, and p falls linearly to half.
    #[test]
    fn phases_follow_the_papers_schedules() {
        for t in [0.0, 0.3, 0.7, 1.0, 2.0] {
            let l = Phase::of(LshadeVariant::Lshade, t);
            assert_eq!(
                (
                    l.p_factor,
                    l.cr_floor,
                    l.f_cap,
                    l.fw_scale,
                    l.pbest_not_self
                ),
                (1.0, 0.0, 1.0, 1.0, false),
                "t = {t}"
            );
        }
        // (t, cr floor, F cap, F_w / F, pbest ≠ target, p / p_max)
        let expected = [
            (0.0, 0.7, 0.7, 0.7, true, 1.0),
            (0.19, 0.7, 0.7, 0.7, true, 0.905),
            (0.2, 0.7, 0.7, 0.8, true, 0.9),
            (0.25, 0.6, 0.7, 0.8, true, 0.875),
            (0.4, 0.6, 0.7, 1.2, true, 0.8),
            (0.5, 0.0, 0.7, 1.2, false, 0.75),
            (0.6, 0.0, 1.0, 1.2, false, 0.7),
            (1.0, 0.0, 1.0, 1.2, false, 0.5),
            (1.5, 0.0, 1.0, 1.2, false, 0.5),
        ];
        for (t, cr, f, fw, not_self, p) in expected {
            let j = Phase::of(LshadeVariant::Jso, t);
            assert_eq!(
                (j.cr_floor, j.f_cap, j.fw_scale, j.pbest_not_self),
                (cr, f, fw, not_self),
                "t = {t}"
            );
            assert!((j.p_factor - p).abs() < 1e-12, "t = {t}: {}", j.p_factor);
        }
    }
}
