//! CMA-ES, the covariance matrix adaptation evolution strategy, with IPOP restarts, a smooth
//! bound transformation and Deb's ranking for constraints.
//!
//! N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772 (2016); the equation
//! numbers below are those of its Appendix A ("Algorithm summary: the (μ/μ_W, λ)-CMA-ES") and
//! Table 1 (default parameters). One [`Algorithm::step`] is one generation:
//!
//! * **sampling**, eqs. (38)–(40): `z_k ~ N(0, I)`, `y_k = B D z_k ~ N(0, C)`,
//!   `x_k = m + σ y_k`, `k = 1..λ` (standard normals by the ziggurat method of Marsaglia and
//!   Tsang, drawn serially from the runner's generator, so a [`Parallel`](crate::Parallel)
//!   batch gives the same bits; `B D` is kept as a matrix between decompositions);
//! * **selection and recombination**, eqs. (41)–(42): the λ points are ranked (below),
//!   `⟨y⟩_w = Σ_{i≤μ} w_i y_{i:λ}`, `m ← m + c_m σ ⟨y⟩_w` with `c_m = 1` (eq. 54);
//! * **step-size control** (cumulative step-size adaptation), eqs. (43)–(44):
//!   `p_σ ← (1 − c_σ) p_σ + √(c_σ (2 − c_σ) μ_eff) C^{-1/2} ⟨y⟩_w`,
//!   `σ ← σ exp((c_σ/d_σ)(‖p_σ‖ / E‖N(0, I)‖ − 1))`, with
//!   `E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²))` (the exponent is capped at 1, pycma's safeguard
//!   against a blow-up in the first generations; it never binds in a normal run);
//! * **covariance matrix adaptation**, eqs. (45)–(47): the evolution path
//!   `p_c ← (1 − c_c) p_c + h_σ √(c_c (2 − c_c) μ_eff) ⟨y⟩_w` with the stall indicator
//!   `h_σ = 1` iff `‖p_σ‖ / √(1 − (1 − c_σ)^{2(g+1)}) < (1.4 + 2/(n + 1)) E‖N(0, I)‖`; the
//!   rank-one and rank-μ updates
//!   `C ← (1 + c_1 δ(h_σ) − c_1 − c_μ Σ_j w_j) C + c_1 p_c p_cᵀ + c_μ Σ_{i=1}^{λ} w°_i y_{i:λ} y_{i:λ}ᵀ`
//!   with `δ(h_σ) = (1 − h_σ) c_c (2 − c_c)` and `w°_i = w_i` for `w_i ≥ 0`, else
//!   `w_i n / ‖C^{-1/2} y_{i:λ}‖²` (eq. 46; here `C^{-1/2} y_k = B z_k`, so the norm is `‖z_k‖`);
//! * **parameters** (Table 1): `λ = 4 + ⌊3 ln n⌋` (eq. 48), `μ = ⌊λ/2⌋`,
//!   `w'_i = ln((λ + 1)/2) − ln i` (eq. 49), `μ_eff = (Σ_{i≤μ} w'_i)² / Σ_{i≤μ} w'_i²`,
//!   `c_σ = (μ_eff + 2)/(n + μ_eff + 5)`, `d_σ = 1 + 2 max(0, √((μ_eff − 1)/(n + 1)) − 1) + c_σ`
//!   (eq. 55), `c_c = (4 + μ_eff/n)/(n + 4 + 2 μ_eff/n)` (eq. 56),
//!   `c_1 = 2/((n + 1.3)² + μ_eff)` (eq. 57),
//!   `c_μ = min(1 − c_1, 2 (μ_eff − 2 + 1/μ_eff)/((n + 2)² + μ_eff))` (eq. 58, `α_cov = 2`).
//!   **Weights**: by default the tutorial's *active* CMA weights of eq. (53): the positive ones
//!   `w'_i / Σ w'^+` for `i ≤ μ`, the negative ones scaled to
//!   `min(α_μ^-, α_{μeff}^-, α_posdef^-)` (eqs. 50–52) of their sum; with
//!   [`CmaEs::with_active`]`(false)` the classic positive log weights (`w_i = 0` for `i > μ`).
//! * **eigendecomposition** `C = B D² Bᵀ` by Householder tridiagonalisation and the implicit QL
//!   iteration (EISPACK's `tred2`/`tql2`, as in Hansen's reference `cmaes.c`; written here, into
//!   buffers allocated by `init`: no allocation per generation), lazily: by default
//!   ([`EigenSchedule::Lazy`]) once more than `0.5 n λ (c_1 + c_μ)⁻¹ / n²` evaluations have
//!   passed, the rule of Hansen's `purecma.py` and pycma; or every `⌈1/(10 n (c_1 + c_μ))⌉`
//!   generations as the tutorial suggests (section B.2, [`EigenSchedule::Tutorial`], every
//!   generation at n = 30); eigenvalues below `1e-20 · max` are raised to it.
//!
//! **Coordinates and bounds.** The strategy runs in normalised coordinates: variable `j` is
//! `x_j = centre_j + width_j · T(v_j)`, so `σ` is a fraction of each variable's range (initial
//! [`CmaEs::with_sigma`], default 0.3, the tutorial's advice of about a third of the interval
//! where the optimum is expected) and `C = I` at the start. `T` is the boundary transformation
//! of Hansen's pycma (`BoundTransform`, its default): the identity on
//! `[−0.5 + a, 0.5 − a]` (with `a =` [`BOUND_MARGIN`] = 0.05: 90 % of each range), quadratic
//! near each bound, reaching it with zero slope, and extended periodically beyond. Chosen over
//! clamping with a penalty or resampling because every sample is evaluated inside the box (no
//! evaluation is wasted and no penalty weight must be adapted), the tutorial's updates are
//! untouched in the interior, the map is smooth (so `C` can still learn near a bound), and an
//! optimum on a bound is reached exactly. The initial mean is the box centre, or a start
//! [`CmaEs::init_at`] gives (mapped through `T`'s inverse); [`State::best_position`] is the
//! best point evaluated, in the problem's coordinates.
//!
//! **Constraints** `g(x) ≤ 0` are handled by ranking the sampled population with Deb's rules
//! ([`handling`](crate::handling)): feasible points first, by objective; then infeasible ones, by
//! total violation. It needs no penalty parameter and is what PSO, DE and PSO-DE use, so the
//! same [`Problem`] runs unchanged under every algorithm (an augmented-Lagrangian CMA-ES would
//! need its own multipliers and their update).
//!
//! **Termination and IPOP restarts** (A. Auger, N. Hansen, "A restart CMA evolution strategy
//! with increasing population size", IEEE CEC 2005, doi:10.1109/CEC.2005.1554902). A run ends on
//! the tutorial's criteria (section B.3), [`CmaStop`]: TolFun (the best objectives of the last
//! `10 + ⌈30 n/λ⌉` generations and all of the current one span less than [`TOL_FUN`]), TolX
//! (`σ p_c` and `σ √C_ii` below [`TOL_X`] times the initial σ in every coordinate),
//! NoEffectAxis (a step of `0.1 σ` along the principal axis `g mod n` leaves the mean unchanged),
//! NoEffectCoord (`0.2 σ √C_ii` on some coordinate does), ConditionCov (`cond(C) >`
//! [`CONDITION_COV`]), or a non-finite σ or C. Then, while [`CmaEs::restarts`] allow, the strategy
//! restarts with λ doubled, from a mean drawn uniformly in the box, with the initial σ and
//! `C = I`; the evaluation budget is the [`Runner`](crate::Runner)'s (checked between
//! generations, so the last generation may overshoot it by less than λ). A restart that needs a
//! larger λ than any before grows the sample buffers: the only allocation after `init`, at most
//! once per restart (ordinary generations allocate nothing). The best point is kept across
//! restarts; when no restart is left, [`State::is_converged`] is true.
//!
//! `init` evaluates the initial mean (generation 0, one evaluation); each generation evaluates λ
//! points in one batch.

use crate::Error;
use crate::algorithm::Algorithm;
use crate::params::validated_settings;
use crate::problem::{Problem, check_values, validate_problem};
use crate::state::State;
use core::cmp::Ordering;
use rand::Rng;

/// The smallest population (λ) CMA-ES accepts.
pub const MIN_POPULATION: usize = 2;
/// TolFun: a run ends when the recent best objectives and the current ones span less than this.
pub const TOL_FUN: f64 = 1e-12;
/// TolX, relative to the initial σ: a run ends when `σ p_c` and `σ √C_ii` fall below
/// `TOL_X · σ₀` in every (normalised) coordinate.
pub const TOL_X: f64 = 1e-12;
/// ConditionCov: a run ends when the condition number of C exceeds this.
pub const CONDITION_COV: f64 = 1e14;
/// The margin (a fraction of each variable's range) of the bound transformation's quadratic
/// part at each bound.
pub const BOUND_MARGIN: f64 = 0.05;

/// Why a CMA-ES run ended (the tutorial's termination criteria, section B.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum CmaStop {
    /// The recent best objectives and the current population's span less than [`TOL_FUN`].
    TolFun,
    /// The distribution is smaller than [`TOL_X`] times the initial σ in every coordinate.
    TolX,
    /// A step of 0.1 σ along a principal axis does not change the mean.
    NoEffectAxis,
    /// A step of 0.2 σ √C_ii in some coordinate does not change the mean.
    NoEffectCoord,
    /// The condition number of C exceeds [`CONDITION_COV`].
    ConditionCov,
    /// σ or C became non-finite.
    NonFinite,
}

/// When CMA-ES recomputes the eigendecomposition `C = B D² Bᵀ` (an O(n³) step; between two
/// decompositions the samples are drawn with the last `B` and `D` while `C` keeps learning).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum EigenSchedule {
    /// The tutorial's rule (Hansen 2016, section B.2): every `max(1, ⌈1/(10 n (c_1 + c_μ))⌉)`
    /// generations — every generation for the default λ up to n ≈ 60 (serde `"tutorial"`).
    Tutorial,
    /// The lazy rule of Hansen's `purecma.py` (`CMAESParameters.lazy_gap_evals`, "chosen
    /// such that eig takes 2 times the time of tell in ≥ 20-D"), as pycma's: once more than
    /// `0.5 n λ (c_1 + c_μ)⁻¹ / n²` evaluations have passed since the last decomposition
    /// (every 3 generations at n = 30, λ = 14; every 2 at n = 10, λ = 10). The default
    /// (serde `"lazy"`).
    #[default]
    Lazy,
}

impl EigenSchedule {
    /// Generations between two decompositions for `n` variables, population `lambda` and the
    /// learning rates `c1 + c_mu`.
    fn interval(self, n: usize, lambda: usize, c1_plus_c_mu: f64) -> usize {
        let nf = n as f64;
        match self {
            Self::Tutorial => (1.0 / (10.0 * nf * c1_plus_c_mu)).ceil().max(1.0) as usize,
            Self::Lazy => {
                // The first whole number of generations whose λ-sample evaluations exceed
                // the gap.
                let gap = 0.5 * nf * lambda as f64 / c1_plus_c_mu / (nf * nf);
                (gap / lambda as f64).floor() as usize + 1
            }
        }
    }
}

validated_settings! {
    /// CMA-ES with IPOP restarts (see the [module docs](self)). Defaults: the tutorial's λ,
    /// active weights, initial σ 0.3 of each range, at most 9 restarts (λ up to 512 times the
    /// default; the runner's evaluation budget usually ends the run first).
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{CmaEs, Runner, benchmarks::Ellipsoid};
    /// // The rotated ellipsoid of condition 1e6: CMA-ES learns the rotation and the scales.
    /// let report = Runner::new(Ellipsoid::rotated(10, 1), CmaEs::default())
    ///     .seed(4)
    ///     .unlimited_generations()
    ///     .max_evaluations(100_000)
    ///     .target(1e-8)?
    ///     .run()?;
    /// assert!(report.objective <= 1e-8);
    /// assert!(CmaEs::default().with_sigma(0.0).is_err());
    /// assert!(CmaEs::default().with_population(1).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct CmaEs via CmaEsTwin = "CmaEsTwin" {
        population: Option<usize>,
        sigma: f64,
        restarts: usize,
        active: bool,
        eigen_schedule: EigenSchedule,
    }
    |r| {
        let a = CmaEs::default()
            .with_sigma(r.sigma)?
            .with_restarts(r.restarts)
            .with_active(r.active)
            .with_eigen_schedule(r.eigen_schedule);
        match r.population {
            Some(p) => a.with_population(p),
            None => Ok(a),
        }
    }
}

impl Default for CmaEs {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl CmaEs {
    /// The smallest population (λ).
    pub const MIN_POPULATION: usize = MIN_POPULATION;
    /// The defaults (see the type's docs).
    pub const DEFAULT: Self = Self {
        population: None,
        sigma: 0.3,
        restarts: 9,
        active: true,
        eigen_schedule: EigenSchedule::Lazy,
    };

    /// The initial population λ (≥ 2; the tutorial's `4 + ⌊3 ln n⌋` unless set). IPOP doubles
    /// it at each restart.
    ///
    /// # Errors
    /// [`Error::PopulationTooSmall`] below 2.
    pub fn with_population(mut self, population: usize) -> Result<Self, Error> {
        self.population = Some(crate::params::check_population(
            population,
            MIN_POPULATION,
            "CMA-ES",
        )?);
        Ok(self)
    }
    /// The initial step size σ, as a fraction of each variable's range: finite and > 0.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_sigma(mut self, sigma: f64) -> Result<Self, Error> {
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(Error::ParameterOutOfRange {
                name: "sigma",
                value: sigma,
                range: "(0, inf)",
            });
        }
        self.sigma = sigma;
        Ok(self)
    }
    /// The most IPOP restarts (0: a single run, which then reports
    /// [`Termination::Converged`](crate::Termination::Converged) on the first criterion).
    #[must_use]
    pub fn with_restarts(mut self, restarts: usize) -> Self {
        self.restarts = restarts;
        self
    }
    /// Active CMA (the tutorial's negative weights, eq. 53; the default) or positive weights
    /// only.
    #[must_use]
    pub fn with_active(mut self, active: bool) -> Self {
        self.active = active;
        self
    }
    /// When the eigendecomposition of C is recomputed ([`EigenSchedule::Lazy`], the default,
    /// or the tutorial's rule).
    ///
    /// ```
    /// use swarm_opt::{CmaEs, cmaes::EigenSchedule};
    /// let a = CmaEs::default().with_eigen_schedule(EigenSchedule::Tutorial);
    /// assert_eq!(a.eigen_schedule(), EigenSchedule::Tutorial);
    /// assert_eq!(CmaEs::default().eigen_schedule(), EigenSchedule::Lazy);
    /// ```
    #[must_use]
    pub fn with_eigen_schedule(mut self, schedule: EigenSchedule) -> Self {
        self.eigen_schedule = schedule;
        self
    }
    /// The initial population λ, `None` for the tutorial's default `4 + ⌊3 ln n⌋`.
    #[must_use]
    pub fn population(&self) -> Option<usize> {
        self.population
    }
    /// The initial step size (fraction of each range).
    #[must_use]
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// The most IPOP restarts.
    #[must_use]
    pub fn restarts(&self) -> usize {
        self.restarts
    }
    /// Whether the negative (active) weights are used.
    #[must_use]
    pub fn active(&self) -> bool {
        self.active
    }
    /// When the eigendecomposition is recomputed.
    #[must_use]
    pub fn eigen_schedule(&self) -> EigenSchedule {
        self.eigen_schedule
    }

    /// The tutorial's default λ for `n` variables, `4 + ⌊3 ln n⌋` (eq. 48).
    ///
    /// ```
    /// assert_eq!(swarm_opt::CmaEs::default_population(10), 10);
    /// assert_eq!(swarm_opt::CmaEs::default_population(30), 14);
    /// ```
    #[must_use]
    pub fn default_population(n: usize) -> usize {
        4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
    }

    /// Validates `problem`, starts the mean at `start` (in the box) and evaluates it.
    ///
    /// # Errors
    /// The errors of [`validate_problem`]; [`Error::StartMismatch`] if `start` has the wrong
    /// length, a non-finite coordinate or one outside the box; NaN from the problem.
    pub fn init_at<P: Problem + ?Sized>(
        &self,
        problem: &P,
        start: &[f64],
    ) -> Result<CmaState, Error> {
        validate_problem(problem)?;
        let bounds = problem.bounds();
        let n = problem.dimension();
        let inside = start.len() == n
            && start
                .iter()
                .zip(bounds)
                .all(|(x, &(lo, hi))| x.is_finite() && (lo..=hi).contains(x));
        if !inside {
            return Err(Error::StartMismatch {
                dimension: n,
                start: start.to_vec(),
            });
        }
        let mut s = CmaState::new(problem, self);
        for (j, x) in start.iter().enumerate() {
            s.mean[j] = untransform((x - s.centre[j]) / s.width[j]);
        }
        s.evaluate_mean(problem)?;
        Ok(s)
    }
}

impl Algorithm for CmaEs {
    type State = CmaState;

    fn name(&self) -> &'static str {
        "CMA-ES"
    }

    /// Starts the mean at the box centre (use [`CmaEs::init_at`] for a chosen start); draws no
    /// random number.
    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        _rng: &mut R,
    ) -> Result<CmaState, Error> {
        validate_problem(problem)?;
        let mut s = CmaState::new(problem, self);
        s.evaluate_mean(problem)?;
        Ok(s)
    }

    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        s: &mut CmaState,
        rng: &mut R,
    ) -> Result<(), Error> {
        if problem.dimension() != s.n || problem.num_constraints() != s.m {
            return Err(Error::StateMismatch {
                state_dimension: s.n,
                state_constraints: s.m,
                problem_dimension: problem.dimension(),
                problem_constraints: problem.num_constraints(),
            });
        }
        if s.finished {
            return Ok(());
        }
        s.sample(rng);
        s.evaluate_samples(problem)?;
        s.rank();
        s.update();
        s.run_generation += 1;
        if s.run_generation - s.last_eigen >= s.p.eigen_interval {
            s.decompose();
        }
        if let Some(stop) = s.stop_criterion() {
            s.last_stop = Some(stop);
            if s.restarts < self.restarts {
                s.restart(rng);
            } else {
                s.finished = true;
            }
        }
        s.generation += 1;
        Ok(())
    }
}

/// The strategy parameters for one λ (Table 1).
#[derive(Debug, Clone, Copy)]
struct Params {
    lambda: usize,
    mu: usize,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c1: f64,
    c_mu: f64,
    weight_sum: f64,
    chi_n: f64,
    eigen_interval: usize,
    history: usize,
}

impl Params {
    /// The parameters for `n` variables and population `lambda`; writes the weights (eq. 53, or
    /// the positive ones only) into `weights[..lambda]`.
    fn new(
        n: usize,
        lambda: usize,
        active: bool,
        schedule: EigenSchedule,
        weights: &mut [f64],
    ) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let w = &mut weights[..lambda];
        let half = ((lambda as f64 + 1.0) / 2.0).ln();
        for (i, wi) in w.iter_mut().enumerate() {
            *wi = half - ((i + 1) as f64).ln(); // eq. 49
        }
        let (pos, pos2) = w[..mu]
            .iter()
            .fold((0.0, 0.0), |(s, s2), &v| (s + v, s2 + v * v));
        let mu_eff = pos * pos / pos2;
        let (neg, neg2) = w[mu..]
            .iter()
            .filter(|v| **v < 0.0)
            .fold((0.0, 0.0), |(s, s2), &v| (s - v, s2 + v * v));
        let mu_eff_minus = if neg2 > 0.0 { neg * neg / neg2 } else { 0.0 };
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let alpha_cov = 2.0;
        let c1 = alpha_cov / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu = (1.0 - c1).min(
            alpha_cov * (mu_eff - 2.0 + 1.0 / mu_eff)
                / ((nf + 2.0).powi(2) + alpha_cov * mu_eff / 2.0),
        );
        // eqs. 50–52: the negative weights' total, bounded so that C stays positive definite.
        let alpha_minus = (1.0 + c1 / c_mu)
            .min(1.0 + 2.0 * mu_eff_minus / (mu_eff + 2.0))
            .min((1.0 - c1 - c_mu) / (nf * c_mu));
        for (i, wi) in w.iter_mut().enumerate() {
            *wi = if i < mu && *wi > 0.0 {
                *wi / pos
            } else if active && *wi < 0.0 && neg > 0.0 && alpha_minus.is_finite() {
                alpha_minus * *wi / neg
            } else {
                0.0
            };
        }
        let weight_sum = w.iter().sum();
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let eigen_interval = schedule.interval(n, lambda, c1 + c_mu);
        Self {
            lambda,
            mu,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c1,
            c_mu,
            weight_sum,
            chi_n,
            eigen_interval,
            history: history_length(n, lambda),
        }
    }
}

/// `10 + ⌈30 n / λ⌉`, the TolFun window.
fn history_length(n: usize, lambda: usize) -> usize {
    10 + (30 * n).div_ceil(lambda)
}

/// The state of [`CmaEs`]: the distribution (mean, σ, C and its eigendecomposition, the two
/// evolution paths), the current samples and their values, the best point so far, the restart
/// count and the counters. Allocated by `init`; a generation allocates nothing (a restart to a
/// larger λ than any before grows the sample buffers once).
#[derive(Debug, Clone)]
pub struct CmaState {
    n: usize,
    m: usize,
    centre: Vec<f64>,
    width: Vec<f64>,
    active: bool,
    schedule: EigenSchedule,
    sigma0: f64,
    p: Params,
    weights: Vec<f64>,
    mean: Vec<f64>,
    sigma: f64,
    p_sigma: Vec<f64>,
    p_c: Vec<f64>,
    /// Row-major n × n.
    cov: Vec<f64>,
    /// Eigenvectors of C in the columns (row-major n × n).
    b: Vec<f64>,
    /// Square roots of C's eigenvalues.
    d: Vec<f64>,
    /// The standard normal sampler's tables.
    ziggurat: Ziggurat,
    /// `B D` in panels of [`PANEL`] rows (the last padded with zero rows), each panel stored
    /// column by column: element `(i, j)` at `(i / P) P n + P j + i mod P`, `P = PANEL`;
    /// refreshed with `B` and `D`. The sampling's `y = B D z` runs down a panel's columns with
    /// its row sums in registers.
    bd_panels: Vec<f64>,
    work: Vec<f64>,
    /// Standard normal samples, λ × n; after the update, the rank-μ coefficient rows
    /// `c_μ w° y_k` of the ranked samples (see `update`).
    z: Vec<f64>,
    /// `B D z`, λ × n, and [`BLOCK`] elements of padding (read, never used, by the last
    /// sample's blocks in the covariance update).
    y: Vec<f64>,
    /// The samples in the problem's coordinates, λ × n.
    xs: Vec<f64>,
    fs: Vec<f64>,
    gs: Vec<f64>,
    vs: Vec<f64>,
    order: Vec<usize>,
    zw: Vec<f64>,
    yw: Vec<f64>,
    best_x: Vec<f64>,
    best_g: Vec<f64>,
    best_f: f64,
    best_v: f64,
    history: Vec<f64>,
    history_len: usize,
    history_pos: usize,
    generation: usize,
    run_generation: usize,
    last_eigen: usize,
    evaluations: usize,
    restarts: usize,
    last_stop: Option<CmaStop>,
    finished: bool,
}

impl CmaState {
    fn new<P: Problem + ?Sized>(problem: &P, a: &CmaEs) -> Self {
        let n = problem.dimension();
        let m = problem.num_constraints();
        let lambda = a.population.unwrap_or_else(|| CmaEs::default_population(n));
        let mut weights = vec![0.0; lambda];
        let p = Params::new(n, lambda, a.active, a.eigen_schedule, &mut weights);
        let mut s = Self {
            n,
            m,
            centre: problem
                .bounds()
                .iter()
                .map(|&(lo, hi)| 0.5 * (lo + hi))
                .collect(),
            width: problem.bounds().iter().map(|&(lo, hi)| hi - lo).collect(),
            active: a.active,
            schedule: a.eigen_schedule,
            sigma0: a.sigma,
            p,
            weights,
            mean: vec![0.0; n],
            sigma: a.sigma,
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            cov: vec![0.0; n * n],
            b: vec![0.0; n * n],
            bd_panels: vec![0.0; n.div_ceil(PANEL) * PANEL * n],
            ziggurat: Ziggurat::new(),
            d: vec![1.0; n],
            work: vec![0.0; (n * n).max(2 * n)],
            z: vec![0.0; lambda * n],
            y: vec![0.0; lambda * n + BLOCK],
            xs: vec![0.0; lambda * n],
            fs: vec![0.0; lambda],
            gs: vec![0.0; lambda * m],
            vs: vec![0.0; lambda],
            order: (0..lambda).collect(),
            zw: vec![0.0; n],
            yw: vec![0.0; n],
            best_x: vec![0.0; n],
            best_g: vec![0.0; m],
            best_f: f64::INFINITY,
            best_v: f64::INFINITY,
            history: vec![0.0; p.history],
            history_len: 0,
            history_pos: 0,
            generation: 0,
            run_generation: 0,
            last_eigen: 0,
            evaluations: 0,
            restarts: 0,
            last_stop: None,
            finished: false,
        };
        s.reset_distribution();
        s
    }

    /// σ₀, C = I, B = I, D = 1, zero paths, empty TolFun history.
    fn reset_distribution(&mut self) {
        let n = self.n;
        self.sigma = self.sigma0;
        self.cov.fill(0.0);
        self.b.fill(0.0);
        for i in 0..n {
            self.cov[i * n + i] = 1.0;
            self.b[i * n + i] = 1.0;
        }
        self.d.fill(1.0);
        self.refresh_bd();
        self.p_sigma.fill(0.0);
        self.p_c.fill(0.0);
        self.history_len = 0;
        self.history_pos = 0;
        self.run_generation = 0;
        self.last_eigen = 0;
    }

    /// Evaluates the mean (into sample slot 0) and offers it as the best point.
    fn evaluate_mean<P: Problem + ?Sized>(&mut self, problem: &P) -> Result<(), Error> {
        let n = self.n;
        for j in 0..n {
            self.xs[j] = self.phenotype(j, self.mean[j]);
        }
        problem.evaluate_batch(&self.xs[..n], &mut self.fs[..1], &mut self.gs[..self.m]);
        self.evaluations += 1;
        let (f, v) = check_values(&self.xs[..n], self.fs[0], &self.gs[..self.m])?;
        self.vs[0] = v;
        self.offer_best(0, f, v);
        Ok(())
    }

    /// Coordinate `j` of genotype value `v` in the problem's units.
    #[inline]
    fn phenotype(&self, j: usize, v: f64) -> f64 {
        phenotype(self.centre[j], self.width[j], v)
    }

    fn offer_best(&mut self, k: usize, f: f64, v: f64) {
        if crate::handling::deb_better(f, v, self.best_f, self.best_v) {
            let (n, m) = (self.n, self.m);
            self.best_x.copy_from_slice(&self.xs[k * n..(k + 1) * n]);
            self.best_g.copy_from_slice(&self.gs[k * m..(k + 1) * m]);
            self.best_f = f;
            self.best_v = v;
        }
    }

    /// Eqs. (38)–(40): λ samples, serially.
    fn sample<R: Rng + ?Sized>(&mut self, rng: &mut R) {
        let (n, lambda) = (self.n, self.p.lambda);
        for z in &mut self.z[..lambda * n] {
            *z = self.ziggurat.sample(rng);
        }
        for k in 0..lambda {
            let z = &self.z[k * n..(k + 1) * n];
            let y = &mut self.y[k * n..(k + 1) * n];
            // y_i = Σ_j (B_ij D_j) z_j, summed over j in order (from −0.0, as `Iterator::sum`).
            panel_matvec(y, z, &self.bd_panels);
            let xs = &mut self.xs[k * n..(k + 1) * n];
            let sigma = self.sigma;
            for ((((x, &m), &yj), &c), &w) in xs
                .iter_mut()
                .zip(&self.mean)
                .zip(&*y)
                .zip(&self.centre)
                .zip(&self.width)
            {
                *x = phenotype(c, w, m + sigma * yj);
            }
        }
    }

    /// One batch evaluation of the λ samples; NaN checks; best-so-far.
    fn evaluate_samples<P: Problem + ?Sized>(&mut self, problem: &P) -> Result<(), Error> {
        let (n, m, lambda) = (self.n, self.m, self.p.lambda);
        problem.evaluate_batch(
            &self.xs[..lambda * n],
            &mut self.fs[..lambda],
            &mut self.gs[..lambda * m],
        );
        self.evaluations += lambda;
        for k in 0..lambda {
            let (f, v) = check_values(
                &self.xs[k * n..(k + 1) * n],
                self.fs[k],
                &self.gs[k * m..(k + 1) * m],
            )?;
            self.vs[k] = v;
            self.offer_best(k, f, v);
        }
        Ok(())
    }

    /// Ranks the samples by Deb's rules (ties by index, so the order is fully determined).
    fn rank(&mut self) {
        let lambda = self.p.lambda;
        let (fs, vs) = (&self.fs, &self.vs);
        let order = &mut self.order[..lambda];
        for (i, o) in order.iter_mut().enumerate() {
            *o = i;
        }
        order.sort_unstable_by(|&a, &b| deb_order(fs[a], vs[a], fs[b], vs[b]).then(a.cmp(&b)));
    }

    /// Eqs. (41)–(47).
    fn update(&mut self) {
        let n = self.n;
        let p = self.p;
        // (41): ⟨y⟩_w and, for C^{-1/2}⟨y⟩_w = B ⟨z⟩_w, ⟨z⟩_w.
        self.yw.fill(0.0);
        self.zw.fill(0.0);
        for r in 0..p.mu {
            let (k, w) = (self.order[r], self.weights[r]);
            for j in 0..n {
                self.yw[j] += w * self.y[k * n + j];
                self.zw[j] += w * self.z[k * n + j];
            }
        }
        // (42), c_m = 1.
        for j in 0..n {
            self.mean[j] += self.sigma * self.yw[j];
        }
        // (43)
        let cs = (p.c_sigma * (2.0 - p.c_sigma) * p.mu_eff).sqrt();
        for i in 0..n {
            let bz: f64 = self.b[i * n..(i + 1) * n]
                .iter()
                .zip(&self.zw)
                .map(|(b, z)| b * z)
                .sum();
            self.p_sigma[i] = (1.0 - p.c_sigma) * self.p_sigma[i] + cs * bz;
        }
        let norm_ps = self.p_sigma.iter().map(|v| v * v).sum::<f64>().sqrt();
        // (44)
        self.sigma *= ((p.c_sigma / p.d_sigma) * (norm_ps / p.chi_n - 1.0))
            .min(1.0)
            .exp();
        // h_σ and (45)
        let g1 = (self.run_generation + 1) as f64;
        let h_sigma = norm_ps / (1.0 - (1.0 - p.c_sigma).powf(2.0 * g1)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * p.chi_n;
        let cc = (p.c_c * (2.0 - p.c_c) * p.mu_eff).sqrt();
        for j in 0..n {
            self.p_c[j] = (1.0 - p.c_c) * self.p_c[j] + if h_sigma { cc * self.yw[j] } else { 0.0 };
        }
        // (46): the rank-μ coefficients c_μ w°_i y_{i:λ}, written over z_{i:λ} (z is not
        // needed again before the next sample).
        for r in 0..p.lambda {
            let w = self.weights[r];
            if w == 0.0 {
                continue;
            }
            let k = self.order[r];
            let w_circ = if w >= 0.0 {
                w
            } else {
                let z2: f64 = self.z[k * n..(k + 1) * n].iter().map(|v| v * v).sum();
                w * n as f64 / z2.max(f64::MIN_POSITIVE)
            };
            let a = p.c_mu * w_circ;
            let (u, y) = (&mut self.z[k * n..(k + 1) * n], &self.y[k * n..(k + 1) * n]);
            for (uj, &yj) in u.iter_mut().zip(y) {
                *uj = a * yj;
            }
        }
        // (47), upper triangle row by row, then mirrored: C_ij ← keep C_ij + c_1 p_ci p_cj,
        // then + (c_μ w°_r y_ri) y_rj for the ranks r in order, in blocks of up to 16 columns
        // whose sums stay in registers over all ranks (`RankMu::block`).
        let delta = if h_sigma { 0.0 } else { p.c_c * (2.0 - p.c_c) };
        let keep = 1.0 + p.c1 * delta - p.c1 - p.c_mu * p.weight_sum;
        let lambda = p.lambda;
        let ranks = RankMu {
            n,
            weights: &self.weights[..lambda],
            order: &self.order[..lambda],
            u: &self.z,
            y: &self.y,
            keep,
        };
        for i in 0..n {
            let c1_pi = p.c1 * self.p_c[i];
            let row = &mut self.cov[i * n + i..(i + 1) * n];
            let mut j = 0;
            while j < row.len() {
                // The narrowest block that covers the rest (of at most 16 columns).
                j += match row.len() - j {
                    1 => ranks.block::<1>(row, &self.p_c, i, j, c1_pi),
                    2 => ranks.block::<2>(row, &self.p_c, i, j, c1_pi),
                    3 | 4 => ranks.block::<4>(row, &self.p_c, i, j, c1_pi),
                    5..=8 => ranks.block::<8>(row, &self.p_c, i, j, c1_pi),
                    _ => ranks.block::<BLOCK>(row, &self.p_c, i, j, c1_pi),
                };
            }
        }
        for i in 0..n {
            for j in 0..i {
                self.cov[i * n + j] = self.cov[j * n + i];
            }
        }
    }

    /// `C = B D² Bᵀ` ([`symmetric_eigen`]) in the preallocated buffers.
    fn decompose(&mut self) {
        self.last_eigen = self.run_generation;
        let n = self.n;
        if self.cov.iter().any(|c| !c.is_finite()) {
            return; // the NonFinite criterion ends the run
        }
        self.b.copy_from_slice(&self.cov);
        let (eigenvalues, scratch) = self.work.split_at_mut(n);
        symmetric_eigen(n, &mut self.b, eigenvalues, &mut scratch[..n]);
        let max = eigenvalues.iter().copied().fold(0.0, f64::max);
        let floor = (max * 1e-20).max(f64::MIN_POSITIVE);
        for (d, &l) in self.d.iter_mut().zip(eigenvalues.iter()) {
            *d = l.max(floor).sqrt();
        }
        self.refresh_bd();
    }

    /// `bd_panels = B D` from `B` and `D`.
    fn refresh_bd(&mut self) {
        let n = self.n;
        for (g, panel) in self.bd_panels.chunks_exact_mut(PANEL * n).enumerate() {
            for (j, column) in panel.chunks_exact_mut(PANEL).enumerate() {
                for (t, c) in column.iter_mut().enumerate() {
                    let i = g * PANEL + t;
                    *c = if i < n {
                        self.b[i * n + j] * self.d[j]
                    } else {
                        0.0
                    };
                }
            }
        }
    }

    /// The first termination criterion met, if any.
    // Exact comparisons: "no effect" means that the sum rounds back to the mean.
    #[allow(clippy::float_cmp)]
    fn stop_criterion(&mut self) -> Option<CmaStop> {
        let n = self.n;
        let lambda = self.p.lambda;
        if !self.sigma.is_finite() || self.cov.iter().any(|c| !c.is_finite()) {
            return Some(CmaStop::NonFinite);
        }
        // TolFun
        let best = self.fs[self.order[0]];
        let cap = self.p.history.min(self.history.len());
        self.history[self.history_pos] = best;
        self.history_pos = (self.history_pos + 1) % cap;
        self.history_len = (self.history_len + 1).min(cap);
        if self.history_len == cap {
            let (lo, hi) = range(self.history[..cap].iter().chain(&self.fs[..lambda]));
            if hi - lo < TOL_FUN {
                return Some(CmaStop::TolFun);
            }
        }
        // TolX
        let tol_x = TOL_X * self.sigma0;
        if (0..n).all(|i| {
            self.sigma * self.p_c[i].abs() < tol_x
                && self.sigma * self.cov[i * n + i].sqrt() < tol_x
        }) {
            return Some(CmaStop::TolX);
        }
        // NoEffectAxis
        let axis = self.run_generation % n;
        let step = 0.1 * self.sigma * self.d[axis];
        if (0..n).all(|j| self.mean[j] + step * self.b[j * n + axis] == self.mean[j]) {
            return Some(CmaStop::NoEffectAxis);
        }
        // NoEffectCoord
        if (0..n)
            .any(|j| self.mean[j] + 0.2 * self.sigma * self.cov[j * n + j].sqrt() == self.mean[j])
        {
            return Some(CmaStop::NoEffectCoord);
        }
        // ConditionCov
        let (dmin, dmax) = range(self.d.iter());
        if (dmax / dmin).powi(2) > CONDITION_COV {
            return Some(CmaStop::ConditionCov);
        }
        None
    }

    /// IPOP: λ doubled, a uniform mean in the box, the initial distribution.
    fn restart<R: Rng + ?Sized>(&mut self, rng: &mut R) {
        let (n, m) = (self.n, self.m);
        let lambda = 2 * self.p.lambda;
        if lambda > self.weights.len() {
            // The only allocation after `init`: once per restart to a new largest λ.
            self.weights.resize(lambda, 0.0);
            self.z.resize(lambda * n, 0.0);
            self.y.resize(lambda * n + BLOCK, 0.0);
            self.xs.resize(lambda * n, 0.0);
            self.fs.resize(lambda, 0.0);
            self.gs.resize(lambda * m, 0.0);
            self.vs.resize(lambda, 0.0);
            self.order.resize(lambda, 0);
        }
        self.p = Params::new(n, lambda, self.active, self.schedule, &mut self.weights);
        for v in &mut self.mean {
            *v = rng.random::<f64>() - 0.5;
        }
        self.reset_distribution();
        self.restarts += 1;
    }

    /// Number of variables.
    #[must_use]
    pub fn dimension(&self) -> usize {
        self.n
    }
    /// The current population λ.
    #[must_use]
    pub fn population(&self) -> usize {
        self.p.lambda
    }
    /// The current step size σ (a fraction of each variable's range).
    #[must_use]
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// The current mean, in the problem's coordinates.
    ///
    /// # Errors
    /// None; writes into `out` (`out.len() == dimension()`, else nothing is written).
    pub fn mean_into(&self, out: &mut [f64]) {
        if out.len() == self.n {
            for (j, o) in out.iter_mut().enumerate() {
                *o = self.phenotype(j, self.mean[j]);
            }
        }
    }
    /// The covariance matrix C (row-major `n × n`, in normalised coordinates).
    #[must_use]
    pub fn covariance(&self) -> &[f64] {
        &self.cov
    }
    /// The condition number of C at the last eigendecomposition.
    #[must_use]
    pub fn condition(&self) -> f64 {
        let (lo, hi) = range(self.d.iter());
        (hi / lo).powi(2)
    }
    /// IPOP restarts so far.
    #[must_use]
    pub fn restarts(&self) -> usize {
        self.restarts
    }
    /// Why the last run ended (`None` while the first is still going).
    #[must_use]
    pub fn last_stop(&self) -> Option<CmaStop> {
        self.last_stop
    }
}

impl State for CmaState {
    fn generation(&self) -> usize {
        self.generation
    }
    fn evaluations(&self) -> usize {
        self.evaluations
    }
    fn best_position(&self) -> &[f64] {
        &self.best_x
    }
    fn best_objective(&self) -> f64 {
        self.best_f
    }
    fn best_violation(&self) -> f64 {
        self.best_v
    }
    fn best_constraints(&self) -> &[f64] {
        &self.best_g
    }
    /// Mean objective of the last generation's samples (of the initial mean after `init`).
    fn mean_objective(&self) -> f64 {
        let k = if self.generation == 0 {
            1
        } else {
            self.p.lambda
        };
        self.fs[..k].iter().sum::<f64>() / k as f64
    }
    fn feasible_fraction(&self) -> f64 {
        let k = if self.generation == 0 {
            1
        } else {
            self.p.lambda
        };
        self.vs[..k].iter().filter(|&&v| v <= 0.0).count() as f64 / k as f64
    }
    fn is_converged(&self) -> bool {
        self.finished
    }
}

/// Deb's rules as a total order: feasible by objective, then infeasible by violation.
fn deb_order(fa: f64, va: f64, fb: f64, vb: f64) -> Ordering {
    match (va <= 0.0, vb <= 0.0) {
        (true, true) => fa.total_cmp(&fb),
        (true, false) => Ordering::Less,
        (false, true) => Ordering::Greater,
        (false, false) => va.total_cmp(&vb),
    }
}

/// The operands of the covariance update (47), for [`RankMu::block`].
struct RankMu<'a> {
    n: usize,
    /// The weights by rank (zero: the rank is skipped).
    weights: &'a [f64],
    /// The sample of each rank.
    order: &'a [usize],
    /// The rank-μ coefficient rows `c_μ w° y_k`, by sample.
    u: &'a [f64],
    /// The samples `y_k`, by sample.
    y: &'a [f64],
    keep: f64,
}

impl RankMu<'_> {
    /// Columns `i + j .. i + j + w`, `w = min(W, n − i − j)` (returned), of row `i` of the upper
    /// triangle (`row` is `C[i][i..]`): `keep C_ij + c_1 p_ci p_cj`, then `+ y_rj (c_μ w°_r
    /// y_ri)` for the ranks in order, the sums in registers (the bits of one pass per term: the
    /// same products, added in the same order). All `W ≤` [`BLOCK`] lanes are computed, those
    /// beyond `w` from the next values in `y` (the next sample, or the padding) and dropped.
    #[inline]
    fn block<const W: usize>(
        &self,
        row: &mut [f64],
        p_c: &[f64],
        i: usize,
        j: usize,
        c1_pi: f64,
    ) -> usize {
        let n = self.n;
        let w = (row.len() - j).min(W);
        let (mut acc, mut pc) = ([0.0; W], [0.0; W]);
        acc[..w].copy_from_slice(&row[j..j + w]);
        pc[..w].copy_from_slice(&p_c[i + j..i + j + w]);
        for t in 0..W {
            acc[t] = self.keep * acc[t] + c1_pi * pc[t];
        }
        for (&weight, &k) in self.weights.iter().zip(self.order) {
            if weight == 0.0 {
                continue;
            }
            let ui = self.u[k * n + i];
            let yk: [f64; W] = to_array(&self.y[k * n + i + j..]);
            for t in 0..W {
                acc[t] += yk[t] * ui;
            }
        }
        row[j..j + w].copy_from_slice(&acc[..w]);
        w
    }
}

/// Columns per block of the covariance update ([`RankMu::block`]): sixteen sums in eight
/// SSE2 registers.
const BLOCK: usize = 16;

/// `(min, max)` of finite-or-not values.
fn range<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    })
}

/// Rows per panel of [`CmaState`]'s `B D`: sixteen row sums in eight SSE2 registers, which
/// leaves room for the column and the broadcast `z_j` (16 registers); at n = 30 it pads two
/// zero rows, as eight would (at n = 10, six: the sampling is a small part of a generation
/// there). The whole sampling step at n = 30 (`examples/overhead_profile.rs`): 5 300
/// instructions per sample with 8 rows, 4 900 with 16.
const PANEL: usize = 16;

/// `y = M z` for `M` stored in panels of [`PANEL`] rows as `CmaState::bd_panels`, `n =
/// y.len()`: each `y_i` summed over `j` in order from −0.0 (the bits of `Iterator::sum` of
/// `M_ij z_j`), a panel of rows at a time with the sums in registers, so that `M` is read once and
/// `y` written once.
#[inline]
fn panel_matvec(y: &mut [f64], z: &[f64], panels: &[f64]) {
    let n = y.len();
    for (panel, rows) in panels.chunks_exact(PANEL * n).zip(y.chunks_mut(PANEL)) {
        let mut acc = [-0.0; PANEL];
        for (column, &zj) in panel.chunks_exact(PANEL).zip(z) {
            for t in 0..PANEL {
                acc[t] += column[t] * zj;
            }
        }
        rows.copy_from_slice(&acc[..rows.len()]);
    }
}

/// The first `K` elements of `s` (at least `K` long) as an array (one bounds check, one
/// block copy).
#[inline]
fn to_array<T: Copy, const K: usize>(s: &[T]) -> [T; K] {
    match <[T; K]>::try_from(&s[..K]) {
        Ok(a) => a,
        Err(_) => unreachable!("a slice of length K"),
    }
}

/// Standard normal variates by the ziggurat method: G. Marsaglia, W. W. Tsang, "The ziggurat
/// method for generating random variables", J. Stat. Softw. 5(8), 2000,
/// doi:10.18637/jss.v005.i08, with 128 layers in J. A. Doornik's form ("An improved ziggurat
/// method to generate normal random samples", 2005: the layer index and the uniform from
/// disjoint bits of one 64-bit draw). About 99 % of the samples cost one draw, a multiply and a
/// comparison (no logarithm or sine, unlike Box–Muller); the others fall in a wedge (two
/// exponentials and one more draw) or the tail beyond [`ZIGGURAT_R`] (Marsaglia's tail method).
/// Exact: the layers have equal areas, so the samples follow N(0, 1) up to floating-point
/// resolution.
#[derive(Debug, Clone)]
struct Ziggurat {
    /// Layer edges: `x[0] = V / f(R)` (the base layer's width, tail included), `x[1] = R`,
    /// decreasing to `x[128] = 0`; `f(x) = exp(−x²/2)`.
    x: [f64; ZIGGURAT_LAYERS + 1],
    /// `x[i + 1] / x[i]`: below it a sample is inside layer i's inner rectangle.
    ratio: [f64; ZIGGURAT_LAYERS],
}

/// Number of layers.
const ZIGGURAT_LAYERS: usize = 128;
/// Where the tail starts, for 128 layers (Marsaglia & Tsang).
const ZIGGURAT_R: f64 = 3.442_619_855_899;
/// The area of each layer, for 128 layers (Marsaglia & Tsang).
const ZIGGURAT_V: f64 = 9.912_563_035_262_17e-3;

impl Ziggurat {
    fn new() -> Self {
        let f = |x: f64| (-0.5 * x * x).exp();
        let mut x = [0.0; ZIGGURAT_LAYERS + 1];
        x[0] = ZIGGURAT_V / f(ZIGGURAT_R);
        x[1] = ZIGGURAT_R;
        for i in 2..ZIGGURAT_LAYERS {
            x[i] = (-2.0 * (ZIGGURAT_V / x[i - 1] + f(x[i - 1])).ln()).sqrt();
        }
        x[ZIGGURAT_LAYERS] = 0.0;
        let mut ratio = [0.0; ZIGGURAT_LAYERS];
        for (i, r) in ratio.iter_mut().enumerate() {
            *r = x[i + 1] / x[i];
        }
        Self { x, ratio }
    }

    /// One standard normal variate.
    #[inline]
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
        loop {
            let bits = rng.next_u64();
            let i = (bits & 0x7f) as usize; // the low 7 bits: the layer
            let u = 2.0 * ((bits >> 11) as f64 * SCALE) - 1.0; // the high 53: uniform in [−1, 1)
            let x = u * self.x[i];
            if u.abs() < self.ratio[i] {
                return x;
            }
            if i == 0 {
                return ziggurat_tail(rng, u < 0.0);
            }
            // The wedge between f(x[i]) and f(x[i + 1]): accept below f(x).
            let f0 = (-0.5 * (self.x[i] * self.x[i] - x * x)).exp();
            let f1 = (-0.5 * (self.x[i + 1] * self.x[i + 1] - x * x)).exp();
            if f1 + (f0 - f1) * rng.random::<f64>() < 1.0 {
                return x;
            }
        }
    }
}

/// A normal variate beyond ±[`ZIGGURAT_R`] (Marsaglia's method for the tail).
#[cold]
fn ziggurat_tail<R: Rng + ?Sized>(rng: &mut R, negative: bool) -> f64 {
    loop {
        let x = (1.0 - rng.random::<f64>()).ln() / ZIGGURAT_R; // ≤ 0
        let y = (1.0 - rng.random::<f64>()).ln();
        if -2.0 * y >= x * x {
            return if negative {
                x - ZIGGURAT_R
            } else {
                ZIGGURAT_R - x
            };
        }
    }
}

/// Fills `out` with standard normal numbers by the Box–Muller transform (two per pair of
/// uniforms; an odd tail discards the second). The suite's rotations are drawn with it; CMA-ES
/// samples with [`Ziggurat`].
pub(crate) fn fill_standard_normal<R: Rng + ?Sized>(rng: &mut R, out: &mut [f64]) {
    for pair in out.chunks_mut(2) {
        let u1 = 1.0 - rng.random::<f64>(); // (0, 1]
        let u2 = rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (core::f64::consts::TAU * u2).sin_cos();
        pair[0] = r * c;
        if let Some(second) = pair.get_mut(1) {
            *second = r * s;
        }
    }
}

/// Genotype value `v` of a variable with box centre `centre` and width `width` in the problem's
/// units: `centre + width · T(v)`, kept in the box against rounding.
#[inline]
fn phenotype(centre: f64, width: f64, v: f64) -> f64 {
    let half = 0.5 * width;
    let (lo, hi) = (centre - half, centre + half);
    let x = centre + width * transform(v);
    // `clamp(lo, hi)` (lo ≤ hi always) without its assertion.
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// pycma's `BoundTransform` on `[−0.5, 0.5]` with margin [`BOUND_MARGIN`]: the identity inside
/// `[−0.5 + a, 0.5 − a]`, quadratic to each bound (reached with slope 0 at `∓(0.5 + a)`),
/// mirrored beyond `±(0.5 + a)` and periodic with period `2 (1 + 2a)`.
///
/// ```text
/// T(v) = −0.5 + (v + 0.5 + a)² / (4a)   for v < −0.5 + a
///        v                               for |v| ≤ 0.5 − a
///        0.5 − (v − 0.5 − a)² / (4a)     for v > 0.5 − a
/// ```
pub(crate) fn transform(v: f64) -> f64 {
    const A: f64 = BOUND_MARGIN;
    const LB: f64 = -0.5;
    const UB: f64 = 0.5;
    // The identity part first (the common case; the same value as the steps below give).
    if (LB + A..UB - A).contains(&v) {
        return v;
    }
    let mut v = v;
    if !v.is_finite() {
        return 0.0;
    }
    let (lo, hi) = (LB - 2.0 * A - 0.5, UB + 2.0 * A + 0.5);
    if v < lo || v > hi {
        let period = 2.0 * (UB - LB + 2.0 * A);
        v -= period * ((v - lo) / period).floor();
    }
    if v > UB + A {
        v -= 2.0 * (v - UB - A);
    }
    if v < LB - A {
        v += 2.0 * (LB - A - v);
    }
    if v < LB + A {
        LB + (v - (LB - A)).powi(2) / (4.0 * A)
    } else if v < UB - A {
        v
    } else {
        UB - (v - (UB + A)).powi(2) / (4.0 * A)
    }
}

/// The inverse of [`transform`] on `[−0.5, 0.5]`, into `[−0.5 − a, 0.5 + a]`.
pub(crate) fn untransform(u: f64) -> f64 {
    const A: f64 = BOUND_MARGIN;
    let u = u.clamp(-0.5, 0.5);
    if u < -0.5 + A {
        -0.5 - A + 2.0 * (A * (u + 0.5)).sqrt()
    } else if u > 0.5 - A {
        0.5 + A - 2.0 * (A * (0.5 - u)).sqrt()
    } else {
        u
    }
}

/// Eigendecomposition of the symmetric `n × n` matrix given in `v` (row-major): on return `v`
/// holds the orthonormal eigenvectors in its columns, `d` the eigenvalues (unsorted), `e` is
/// scratch. Householder reduction to tridiagonal form, then the implicit QL iteration with
/// Wilkinson-type shifts, accumulating the transformations: the EISPACK procedures `tred2` and
/// `tql2` (H. Bowdler, R. S. Martin, C. Reinsch, J. H. Wilkinson, Numer. Math. 11, 293–306
/// (1968); R. S. Martin, C. Reinsch, J. H. Wilkinson, Numer. Math. 11, 181–195 (1968)), the
/// method of Hansen's reference C implementation of CMA-ES (`cmaes.c`). About `9 n³` flops
/// against the `O(10) · 6 n³` of cyclic Jacobi sweeps. No allocation.
///
/// Both procedures work on the transpose of `v` (element `(i, j)` of the procedures is stored at
/// `j n + i`), so that their O(n³) inner loops, which run down a column, read contiguous memory
/// (and the QL rotations vectorise); the result is transposed back at the end. The input is
/// read from its upper triangle (the lower one of the transpose): `v` must be exactly
/// symmetric, as the covariance matrix is. The arithmetic, element by element and in order, is
/// the procedures' own, except that `tql2`'s `√(p² + e²)` is computed plainly where that cannot
/// over- or underflow ([`pythag`]) rather than by libm's `hypot`.
pub(crate) fn symmetric_eigen(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) {
    if n == 0 {
        return;
    }
    tridiagonalise(n, v, d, e);
    tridiagonal_ql(n, v, d, e);
    for i in 0..n {
        for j in i + 1..n {
            v.swap(i * n + j, j * n + i);
        }
    }
}

/// `tred2`: `v = Q`, `d` the diagonal and `e[1..]` the sub-diagonal of `Qᵀ A Q`.
#[inline(never)]
fn tridiagonalise(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) {
    // Transposed storage (see `symmetric_eigen`).
    let at = |i: usize, j: usize| j * n + i;
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
    }
    for i in (1..n).rev() {
        // Scale row i's part left of the diagonal to avoid under/overflow.
        let scale: f64 = d[..i].iter().map(|x| x.abs()).sum();
        let mut h = 0.0;
        if scale == 0.0 {
            e[i] = d[i - 1];
            for j in 0..i {
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
                v[at(j, i)] = 0.0;
            }
        } else {
            // The Householder vector.
            for dk in &mut d[..i] {
                *dk /= scale;
                h += *dk * *dk;
            }
            let f = d[i - 1];
            let g = if f > 0.0 { -h.sqrt() } else { h.sqrt() };
            e[i] = scale * g;
            h -= f * g;
            d[i - 1] = f - g;
            e[..i].fill(0.0);
            // Apply the similarity transformation to the remaining columns.
            for j in 0..i {
                let f = d[j];
                v[at(j, i)] = f;
                // Column j, rows 0..i: `v[at(k, j)]` for k < i.
                let col = &v[j * n..j * n + i];
                let mut g = e[j] + col[j] * f;
                for ((vk, dk), ek) in col[j + 1..].iter().zip(&d[j + 1..i]).zip(&mut e[j + 1..i]) {
                    g += vk * dk;
                    *ek += vk * f;
                }
                e[j] = g;
            }
            let mut f = 0.0;
            for j in 0..i {
                e[j] /= h;
                f += e[j] * d[j];
            }
            let hh = f / (h + h);
            for j in 0..i {
                e[j] -= hh * d[j];
            }
            for j in 0..i {
                let (f, g) = (d[j], e[j]);
                let col = &mut v[j * n..j * n + i];
                for ((vk, ek), dk) in col[j..].iter_mut().zip(&e[j..i]).zip(&d[j..i]) {
                    *vk -= f * ek + g * dk;
                }
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
            }
        }
        d[i] = h;
    }
    // Accumulate the transformations.
    for i in 0..n - 1 {
        v[at(n - 1, i)] = v[at(i, i)];
        v[at(i, i)] = 1.0;
        let h = d[i + 1];
        if h != 0.0 {
            for k in 0..=i {
                d[k] = v[at(k, i + 1)] / h;
            }
            // Columns j ≤ i and i + 1, rows 0..=i.
            let (head, tail) = v.split_at_mut((i + 1) * n);
            let next = &tail[..=i];
            for j in 0..=i {
                let col = &mut head[j * n..=j * n + i];
                let mut g = 0.0;
                for (a, b) in next.iter().zip(col.iter()) {
                    g += a * b;
                }
                for (vk, dk) in col.iter_mut().zip(&d[..=i]) {
                    *vk -= g * dk;
                }
            }
        }
        for k in 0..=i {
            v[at(k, i + 1)] = 0.0;
        }
    }
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
        v[at(n - 1, j)] = 0.0;
    }
    v[at(n - 1, n - 1)] = 1.0;
    e[0] = 0.0;
}

/// `tql2`: the eigenvalues of the tridiagonal matrix (`d`, `e[1..]`) into `d`, the
/// transformations accumulated into `v`'s columns.
#[inline(never)]
fn tridiagonal_ql(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) {
    /// At most this many QL iterations per eigenvalue (about 1.5 are typical); a guard only.
    const MAX_ITERATIONS: usize = 60;
    for i in 1..n {
        e[i - 1] = e[i];
    }
    e[n - 1] = 0.0;
    let mut f = 0.0;
    let mut tst1: f64 = 0.0;
    let eps = f64::EPSILON;
    for l in 0..n {
        // Find a small sub-diagonal element.
        tst1 = tst1.max(d[l].abs() + e[l].abs());
        let mut m = l;
        while m < n - 1 && e[m].abs() > eps * tst1 {
            m += 1;
        }
        // e[m] is negligible: d[l] is an eigenvalue once e[l] is; iterate until it is.
        if m > l {
            for _ in 0..MAX_ITERATIONS {
                // The shift.
                let mut g = d[l];
                let mut p = (d[l + 1] - g) / (2.0 * e[l]);
                let mut r = pythag(p, 1.0);
                if p < 0.0 {
                    r = -r;
                }
                d[l] = e[l] / (p + r);
                d[l + 1] = e[l] * (p + r);
                let dl1 = d[l + 1];
                let mut h = g - d[l];
                for di in &mut d[l + 2..n] {
                    *di -= h;
                }
                f += h;
                // The implicit QL transformation.
                p = d[m];
                let (mut c, mut c2, mut c3) = (1.0, 1.0, 1.0);
                let el1 = e[l + 1];
                let (mut s, mut s2) = (0.0, 0.0);
                for i in (l..m).rev() {
                    c3 = c2;
                    c2 = c;
                    s2 = s;
                    g = c * e[i];
                    h = c * p;
                    r = pythag(p, e[i]);
                    e[i + 1] = s * r;
                    s = e[i] / r;
                    c = p / r;
                    p = c * d[i] - s * g;
                    d[i + 1] = h + s * (c * g + s * d[i]);
                    // Columns i and i + 1 of the procedure's matrix: rows of the transposed
                    // storage.
                    let (head, tail) = v.split_at_mut((i + 1) * n);
                    let (col_i, col_i1) = (&mut head[i * n..], &mut tail[..n]);
                    for (a, b) in col_i.iter_mut().zip(col_i1.iter_mut()) {
                        let (vi, vi1) = (*a, *b);
                        *b = s * vi + c * vi1;
                        *a = c * vi - s * vi1;
                    }
                }
                p = -s * s2 * c3 * el1 * e[l] / dl1;
                e[l] = s * p;
                d[l] = c * p;
                if e[l].abs() <= eps * tst1 {
                    break;
                }
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
}

/// `√(a² + b²)` as [`f64::hypot`], without its cost (a libm call of about 65 instructions here,
/// more than the rest of a QL rotation's scalar work): the plain formula, within about one ulp,
/// unless the sum of squares overflows or falls below the normal range, where `hypot`'s scaling
/// is needed (never for a covariance matrix in normalised coordinates; kept for any input).
#[inline]
fn pythag(a: f64, b: f64) -> f64 {
    let s = a * a + b * b;
    if s.is_finite() && s >= f64::MIN_POSITIVE {
        s.sqrt()
    } else {
        a.hypot(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use rand::SeedableRng;

    #[test]
    fn eigen_reconstructs_symmetric_matrices() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for n in [1, 2, 3, 6, 17, 30] {
            for case in 0..4 {
                let mut m = vec![0.0; n * n];
                for i in 0..n {
                    for j in i..n {
                        let x = match case {
                            0 => rng.random::<f64>() - 0.5,
                            // a zero row and column (scale = 0 in the reduction)
                            1 if i == n / 2 || j == n / 2 => 0.0,
                            1 => rng.random::<f64>() - 0.5,
                            // diagonal, with a repeated eigenvalue
                            2 if i == j => f64::from(u32::try_from(i % 3).unwrap()),
                            2 => 0.0,
                            // ill-conditioned: eigenvalues 1 .. 1e12 in a random basis
                            _ => 0.0,
                        };
                        m[i * n + j] = x;
                        m[j * n + i] = x;
                    }
                }
                if case == 3 {
                    let mut q = vec![0.0; n * n];
                    fill_standard_normal(&mut rng, &mut q);
                    let (mut d, mut e) = (vec![0.0; n], vec![0.0; n]);
                    let mut sym = q.clone();
                    for i in 0..n {
                        for j in 0..n {
                            sym[i * n + j] = q[i * n + j] + q[j * n + i];
                        }
                    }
                    symmetric_eigen(n, &mut sym, &mut d, &mut e); // a random orthogonal basis
                    for i in 0..n {
                        for j in 0..n {
                            m[i * n + j] = (0..n)
                                .map(|k| {
                                    let l = 10f64.powf(12.0 * k as f64 / (n.max(2) - 1) as f64);
                                    sym[i * n + k] * l * sym[j * n + k]
                                })
                                .sum();
                        }
                    }
                }
                let mut v = m.clone();
                let (mut d, mut e) = (vec![0.0; n], vec![0.0; n]);
                symmetric_eigen(n, &mut v, &mut d, &mut e);
                let norm = m.iter().map(|x| x.abs()).fold(1e-300, f64::max);
                for i in 0..n {
                    for j in 0..n {
                        let r: f64 = (0..n).map(|k| v[i * n + k] * d[k] * v[j * n + k]).sum();
                        assert!(
                            (r - m[i * n + j]).abs() <= 1e-13 * norm,
                            "n {n} case {case} ({i}, {j}): {r} vs {}",
                            m[i * n + j]
                        );
                        let o: f64 = (0..n).map(|k| v[k * n + i] * v[k * n + j]).sum();
                        assert_relative_eq!(o, if i == j { 1.0 } else { 0.0 }, epsilon = 1e-13);
                    }
                }
            }
        }
    }

    /// Eigenvalues of a symmetric matrix by cyclic Jacobi rotations (an independent method,
    /// for the check below), ascending.
    fn jacobi_eigenvalues(n: usize, m: &[f64]) -> Vec<f64> {
        let mut a = m.to_vec();
        for _sweep in 0..100 {
            let off: f64 = (0..n)
                .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
                .map(|(i, j)| a[i * n + j] * a[i * n + j])
                .sum();
            if off < 1e-40 {
                break;
            }
            for p in 0..n {
                for q in p + 1..n {
                    let apq = a[p * n + q];
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    for k in 0..n {
                        let (akp, akq) = (a[k * n + p], a[k * n + q]);
                        a[k * n + p] = c * akp - s * akq;
                        a[k * n + q] = s * akp + c * akq;
                    }
                    for k in 0..n {
                        let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                        a[p * n + k] = c * apk - s * aqk;
                        a[q * n + k] = s * apk + c * aqk;
                    }
                }
            }
        }
        let mut d: Vec<f64> = (0..n).map(|i| a[i * n + i]).collect();
        d.sort_by(f64::total_cmp);
        d
    }

    /// tred2 + tql2 against Jacobi on random SPD matrices `A Aᵀ + εI` (eigenvalues to 1e-13 of
    /// the largest), with the reconstruction `B diag(d) Bᵀ = C` and `Bᵀ B = I` to 1e-13.
    #[test]
    fn eigen_matches_jacobi_on_random_spd_matrices() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        for n in [2, 5, 10, 30] {
            for _ in 0..5 {
                let mut a = vec![0.0; n * n];
                fill_standard_normal(&mut rng, &mut a);
                let mut c = vec![0.0; n * n];
                for i in 0..n {
                    for j in 0..n {
                        c[i * n + j] = (0..n).map(|k| a[i * n + k] * a[j * n + k]).sum::<f64>()
                            + if i == j { 1e-3 } else { 0.0 };
                    }
                }
                // exactly symmetric, as the covariance update leaves C
                for i in 0..n {
                    for j in 0..i {
                        c[i * n + j] = c[j * n + i];
                    }
                }
                let mut v = c.clone();
                let (mut d, mut e) = (vec![0.0; n], vec![0.0; n]);
                symmetric_eigen(n, &mut v, &mut d, &mut e);
                let mut sorted = d.clone();
                sorted.sort_by(f64::total_cmp);
                let reference = jacobi_eigenvalues(n, &c);
                let max = reference[n - 1];
                for (x, r) in sorted.iter().zip(&reference) {
                    assert!((x - r).abs() <= 1e-13 * max, "n {n}: {x} vs {r}");
                }
                for i in 0..n {
                    for j in 0..n {
                        let r: f64 = (0..n).map(|k| v[i * n + k] * d[k] * v[j * n + k]).sum();
                        assert!((r - c[i * n + j]).abs() <= 1e-13 * max, "n {n} ({i}, {j})");
                        let o: f64 = (0..n).map(|k| v[k * n + i] * v[k * n + j]).sum();
                        assert_relative_eq!(o, if i == j { 1.0 } else { 0.0 }, epsilon = 1e-13);
                    }
                }
            }
        }
    }

    #[test]
    fn pythag_is_hypot_within_an_ulp_and_safe_at_the_extremes() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..10_000 {
            let a = (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-8..8));
            let b = (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-8..8));
            let (p, h) = (pythag(a, b), a.hypot(b));
            assert!(
                (p - h).abs() <= 2.0 * f64::EPSILON * h,
                "{a} {b}: {p} vs {h}"
            );
        }
        // overflow and underflow of the squares fall back to hypot's scaling
        for (a, b) in [(1e200, 3e200), (-1e-200, 4e-200), (0.0, 0.0), (5e-324, 0.0)] {
            assert_eq!(pythag(a, b).to_bits(), a.hypot(b).to_bits(), "{a} {b}");
        }
    }

    #[test]
    fn bound_transform_is_identity_inside_smooth_and_invertible() {
        for &v in &[-0.45, -0.2, 0.0, 0.3, 0.45] {
            assert_relative_eq!(transform(v), v, epsilon = 1e-15);
        }
        // reaches the bounds with zero slope, stays in the box everywhere
        assert_relative_eq!(transform(-0.55), -0.5, epsilon = 1e-15);
        assert_relative_eq!(transform(0.55), 0.5, epsilon = 1e-15);
        for k in -2000..2000 {
            let v = f64::from(k) * 0.0123;
            let u = transform(v);
            assert!((-0.5..=0.5).contains(&u), "{v} -> {u}");
            // continuity
            assert!((transform(v + 1e-9) - u).abs() < 1e-8, "{v}");
        }
        // periodic: period 2 (1 + 2a)
        assert_relative_eq!(transform(0.52 + 2.2), transform(0.52), epsilon = 1e-12);
        for &u in &[-0.5, -0.48, -0.3, 0.0, 0.46, 0.5] {
            assert_relative_eq!(transform(untransform(u)), u, epsilon = 1e-15);
        }
    }

    #[test]
    fn table_1_parameters() {
        // n = 10, λ = 10: μ = 5; the weights of eq. 49 normalised; c_1 = 2 / (11.3² + μ_eff).
        let mut w = vec![0.0; 10];
        let p = Params::new(10, 10, true, EigenSchedule::Tutorial, &mut w);
        assert_eq!((p.lambda, p.mu), (10, 5));
        assert_relative_eq!(w[..5].iter().sum::<f64>(), 1.0, epsilon = 1e-15);
        assert!(w[5..].iter().all(|&v| v < 0.0));
        assert_relative_eq!(p.c1, 2.0 / (11.3f64.powi(2) + p.mu_eff), epsilon = 1e-15);
        // (Σ w')² / Σ w'² of ln 5.5 − ln i, i = 1..5, computed independently (python)
        assert_relative_eq!(p.mu_eff, 3.167_299_281_410_702_6, epsilon = 1e-13);
        let mut w2 = vec![0.0; 10];
        let q = Params::new(10, 10, false, EigenSchedule::Tutorial, &mut w2);
        assert!(w2[5..].iter().all(|&v| v == 0.0));
        assert_relative_eq!(q.weight_sum, 1.0, epsilon = 1e-15);
        // active weights sum to 1 − α⁻ with α⁻ = min(α_μ⁻, α_μeff⁻, α_posdef⁻)
        assert!(p.weight_sum < 1.0);
    }

    #[test]
    fn ziggurat_layers_have_equal_areas_and_samples_are_standard_normal() {
        let z = Ziggurat::new();
        let f = |x: f64| (-0.5 * x * x).exp();
        // Every layer has the area V, and the table closes: the top layer, whose edge is 0 and
        // not computed, too (to 1e-8 only: R and V are published to 13 digits, and the
        // recursion for the edges carries their rounding up to it; it is 1.2e-9 off).
        for i in 1..ZIGGURAT_LAYERS {
            let area = z.x[i] * (f(z.x[i + 1]) - f(z.x[i]));
            let tolerance = if i + 1 < ZIGGURAT_LAYERS { 1e-12 } else { 1e-8 };
            assert_relative_eq!(area, ZIGGURAT_V, max_relative = tolerance);
        }
        assert!(z.x[ZIGGURAT_LAYERS - 1] > 0.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let n = 400_000;
        let (mut sum, mut sum2, mut sum4) = (0.0, 0.0, 0.0);
        // Φ(−3), Φ(−2), Φ(−1), Φ(0), Φ(1), Φ(2.5), Φ(3.5) (tables)
        let cuts = [-3.0, -2.0, -1.0, 0.0, 1.0, 2.5, 3.5];
        let cdf = [
            0.001_349_898,
            0.022_750_132,
            0.158_655_254,
            0.5,
            0.841_344_746,
            0.993_790_335,
            0.999_767_371,
        ];
        let mut below = [0usize; 7];
        for _ in 0..n {
            let v = z.sample(&mut rng);
            sum += v;
            sum2 += v * v;
            sum4 += v * v * v * v;
            for (b, &c) in below.iter_mut().zip(&cuts) {
                *b += usize::from(v < c);
            }
        }
        let nf = f64::from(n);
        assert!((sum / nf).abs() < 0.01, "mean {}", sum / nf);
        assert!((sum2 / nf - 1.0).abs() < 0.01, "variance {}", sum2 / nf);
        assert!(
            (sum4 / nf - 3.0).abs() < 0.06,
            "fourth moment {}",
            sum4 / nf
        );
        for ((&b, &p), &c) in below.iter().zip(&cdf).zip(&cuts) {
            let observed = b as f64 / nf;
            // five binomial standard deviations
            let tolerance = 5.0 * (p * (1.0 - p) / nf).sqrt();
            assert!(
                (observed - p).abs() < tolerance,
                "P(z < {c}) = {observed}, not {p}"
            );
        }
    }

    #[test]
    fn eigen_schedules() {
        // n = 30, λ = 14: the tutorial's rule decomposes every generation, the lazy one every 3
        // (gap 0.5 · 14 / (30 (c1 + cμ)) ≈ 37.6 evaluations); n = 10, λ = 10: 1 and 2.
        for (n, lambda, tutorial, lazy) in [(30, 14, 1, 3), (10, 10, 1, 2)] {
            let mut w = vec![0.0; lambda];
            let t = Params::new(n, lambda, true, EigenSchedule::Tutorial, &mut w);
            let l = Params::new(n, lambda, true, EigenSchedule::Lazy, &mut w);
            assert_eq!(
                (t.eigen_interval, l.eigen_interval),
                (tutorial, lazy),
                "n {n}"
            );
            let gap = 0.5 * n as f64 * lambda as f64 / (l.c1 + l.c_mu) / (n * n) as f64;
            assert!(((lazy - 1) * lambda) as f64 <= gap && gap < (lazy * lambda) as f64);
        }
    }

    #[test]
    fn standard_normals_have_unit_variance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let mut z = vec![0.0; 20_001];
        fill_standard_normal(&mut rng, &mut z);
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.03,
            "{mean} {var}"
        );
    }
}
