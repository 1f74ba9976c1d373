//! The algorithm trait: initialise a state, then step it one generation at a time; and
//! [`AnyAlgorithm`], the crate's algorithms chosen at run time.

use crate::cmaes::{CmaEs, CmaState};
use crate::nelder_mead::{NelderMead, Simplex};
use crate::population::Population;
use crate::state::State;
use crate::{
    BoundaryHandling, ConstraintHandling, De, Error, Jde, JdeState, Lshade, LshadeState, Problem,
    Pso, PsoDe,
};
use rand::Rng;

/// An optimizer as two step functions over an explicit state of its own type (argmin's
/// `Solver`: the algorithm holds the settings, the state holds everything that changes).
///
/// `init` validates the problem and the parameters, allocates the state and evaluates the
/// starting point(s) (generation 0); `step` performs one generation (one iteration). Neither
/// allocates after `init`. Random numbers come only from `rng`, serially, so the same seed gives
/// the same bits. The [`Runner`](crate::Runner) reads the state through the [`State`] trait, so
/// an algorithm with another state (a simplex, a covariance matrix, an archive) runs the same
/// way; the population algorithms share [`Population`] and its public primitives.
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// use swarm_opt::{Algorithm, De, State, benchmarks::Sphere};
/// let problem = Sphere::new(2);
/// let de = De::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
/// let mut state = de.init(&problem, &mut rng).unwrap();
/// let start = state.best_objective();
/// for _ in 0..30 {
///     de.step(&problem, &mut state, &mut rng).unwrap();
/// }
/// assert_eq!(state.generation(), 30);
/// assert_eq!(state.evaluations(), 50 * 31);
/// assert!(state.best_objective() < 1e-3 * start);
/// ```
pub trait Algorithm {
    /// The state this algorithm steps.
    type State: State;

    /// A short name ("PSO", "DE", "PSO-DE", "Nelder-Mead").
    fn name(&self) -> &'static str;

    /// Validates `problem` and the parameters, then draws and evaluates the starting point(s).
    ///
    /// # Errors
    /// Bad bounds, a too-small population, or NaN from the problem.
    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<Self::State, Error>;

    /// Advances `state` by one generation.
    ///
    /// # Errors
    /// [`Error::StateMismatch`] if `state` was built for another problem shape; NaN from the
    /// problem.
    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut Self::State,
        rng: &mut R,
    ) -> Result<(), Error>;

    /// [`init`](Self::init) from user start points (scipy's `x0`): `starts` holds `k` points
    /// row-major (`k × dimension`). The population algorithms put them in the first `k` members
    /// ([`Population::initialise_from`]); Nelder–Mead starts from the single point. With no
    /// points this is `init`. The default refuses points.
    ///
    /// # Errors
    /// As `init`; [`Error::StartMismatch`], [`Error::TooManyStarts`] or
    /// [`Error::StartOutOfBounds`] for bad points; [`Error::StartsUnsupported`] from the default.
    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<Self::State, Error> {
        if starts.is_empty() {
            self.init(problem, rng)
        } else {
            Err(Error::StartsUnsupported {
                algorithm: self.name(),
            })
        }
    }
}

impl<A: Algorithm + ?Sized> Algorithm for &A {
    type State = A::State;
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<A::State, Error> {
        (**self).init(problem, rng)
    }
    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut A::State,
        rng: &mut R,
    ) -> Result<(), Error> {
        (**self).step(problem, state, rng)
    }
    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<A::State, Error> {
        (**self).init_from(problem, starts, rng)
    }
}

/// One of the crate's algorithms, chosen at run time (from a command-line flag or a
/// configuration file), with its settings.
///
/// With feature `serde` it is internally tagged by `kind` (`"pso"`, `"de"`, `"pso-de"`,
/// `"nelder-mead"`, `"cma-es"`), the other fields being the algorithm's own, each validated on
/// deserialisation:
///
/// ```
/// # #[cfg(feature = "serde")] {
/// use swarm_opt::{AnyAlgorithm, De, DeStrategy};
/// let a: AnyAlgorithm = serde_json::from_str(
///     r#"{"kind": "de", "population": 20, "variation": {"strategy": "best1-bin"}}"#,
/// ).unwrap();
/// assert_eq!(a, De::default().with_population(20).unwrap().with_strategy(DeStrategy::Best1Bin).into());
/// assert!(serde_json::from_str::<AnyAlgorithm>(r#"{"kind": "de", "population": 3}"#).is_err());
/// # }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum AnyAlgorithm {
    /// Particle swarm optimisation.
    Pso(Pso),
    /// Differential evolution.
    De(De),
    /// The PSO-DE hybrid.
    PsoDe(PsoDe),
    /// The Nelder–Mead simplex method (a local method; usually a polish, see
    /// [`Runner::polish`](crate::Runner::polish)).
    NelderMead(NelderMead),
    /// CMA-ES with IPOP restarts (serde kind `"cma-es"`).
    CmaEs(CmaEs),
    /// jDE, DE with self-adapted F and CR (Brest et al. 2006).
    Jde(Jde),
    /// L-SHADE (Tanabe & Fukunaga 2014).
    Lshade(Lshade),
}

impl Default for AnyAlgorithm {
    fn default() -> Self {
        Self::PsoDe(PsoDe::default())
    }
}

impl AnyAlgorithm {
    /// The paper's three algorithms with Table II's defaults, in the order PSO-DE, PSO, DE (the
    /// order of the paper's Fig. 5).
    pub const PAPER: [Self; 3] = [
        Self::PsoDe(PsoDe::TABLE_II),
        Self::Pso(Pso::TABLE_II),
        Self::De(De::TABLE_II),
    ];

    /// The command-line and file name: `"pso"`, `"de"`, `"pso-de"`, `"nelder-mead"` or
    /// `"cmaes"`.
    #[must_use]
    pub fn key(&self) -> &'static str {
        match self {
            Self::Pso(_) => "pso",
            Self::De(_) => "de",
            Self::PsoDe(_) => "pso-de",
            Self::NelderMead(_) => "nelder-mead",
            Self::CmaEs(_) => "cmaes",
            Self::Jde(_) => "jde",
            Self::Lshade(_) => "lshade",
        }
    }

    /// Whether `other` is the same algorithm (whatever the settings).
    #[must_use]
    pub fn same_kind(&self, other: &Self) -> bool {
        core::mem::discriminant(self) == core::mem::discriminant(other)
    }

    /// Population size; `None` for Nelder–Mead, which has none, and for CMA-ES with the
    /// default λ (which depends on the dimension).
    /// Population size; `None` for Nelder–Mead, which has none, and for L-SHADE with its default
    /// initial size 18·D.
    #[must_use]
    pub fn population(&self) -> Option<usize> {
        match self {
            Self::Pso(a) => Some(a.population()),
            Self::De(a) => Some(a.population()),
            Self::PsoDe(a) => Some(a.population()),
            Self::NelderMead(_) => None,
            Self::CmaEs(a) => a.population(),
            Self::Jde(a) => Some(a.population()),
            Self::Lshade(a) => a.population(),
        }
    }

    /// Sets the population size of a population algorithm (no effect on Nelder–Mead).
    ///
    /// # Errors
    /// [`Error::PopulationTooSmall`] below the algorithm's minimum.
    pub fn with_population(self, population: usize) -> Result<Self, Error> {
        Ok(match self {
            Self::Pso(a) => a.with_population(population)?.into(),
            Self::De(a) => a.with_population(population)?.into(),
            Self::PsoDe(a) => a.with_population(population)?.into(),
            Self::NelderMead(a) => a.into(),
            Self::CmaEs(a) => a.with_population(population)?.into(),
            Self::Jde(a) => a.with_population(population)?.into(),
            Self::Lshade(a) => a.with_population(population)?.into(),
        })
    }

    /// Constraint handling of a population algorithm; Nelder–Mead always uses its barrier,
    /// CMA-ES always Deb's ranking.
    #[must_use]
    pub fn constraint_handling(&self) -> Option<ConstraintHandling> {
        match self {
            Self::Pso(a) => Some(a.constraint_handling()),
            Self::De(a) => Some(a.constraint_handling()),
            Self::PsoDe(a) => Some(a.constraint_handling()),
            Self::NelderMead(_) => None,
            Self::CmaEs(_) => Some(ConstraintHandling::Deb),
            Self::Jde(a) => Some(a.constraint_handling()),
            Self::Lshade(a) => Some(a.constraint_handling()),
        }
    }

    /// Sets the constraint handling of a population algorithm (no effect on Nelder–Mead and
    /// CMA-ES).
    #[must_use]
    pub fn with_constraint_handling(self, constraints: ConstraintHandling) -> Self {
        match self {
            Self::Pso(a) => a.with_constraint_handling(constraints).into(),
            Self::De(a) => a.with_constraint_handling(constraints).into(),
            Self::PsoDe(a) => a.with_constraint_handling(constraints).into(),
            Self::NelderMead(a) => a.into(),
            Self::CmaEs(a) => a.into(),
            Self::Jde(a) => a.with_constraint_handling(constraints).into(),
            Self::Lshade(a) => a.with_constraint_handling(constraints).into(),
        }
    }

    /// Sets the boundary handling of a population algorithm (no effect on Nelder–Mead, whose
    /// barrier refuses out-of-box points, on CMA-ES, which maps its samples into the box, nor on
    /// L-SHADE, whose midpoint repair is part of the method).
    #[must_use]
    pub fn with_boundary(self, boundary: BoundaryHandling) -> Self {
        match self {
            Self::Pso(a) => a.with_boundary(boundary).into(),
            Self::De(a) => a.with_boundary(boundary).into(),
            Self::PsoDe(a) => a.with_boundary(boundary).into(),
            Self::NelderMead(a) => a.into(),
            Self::CmaEs(a) => a.into(),
            Self::Jde(a) => a.with_boundary(boundary).into(),
            Self::Lshade(a) => a.into(),
        }
    }
}

impl core::fmt::Display for AnyAlgorithm {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.key())
    }
}

/// Parses `"pso"`, `"de"`, `"pso-de"` (also `"psode"`, `"pso_de"`) or `"nelder-mead"` (also
/// `"neldermead"`, `"nelder_mead"`, `"nm"`) or `"cmaes"` (also `"cma-es"`, `"cma_es"`, `"cma"`),
/// in any case, into the algorithm with its defaults
/// (Table II for the paper's three).
/// Parses `"pso"`, `"de"`, `"pso-de"` (also `"psode"`, `"pso_de"`), `"nelder-mead"` (also
/// `"neldermead"`, `"nelder_mead"`, `"nm"`), `"jde"` or `"lshade"` (also `"l-shade"`,
/// `"l_shade"`), in any case, into the algorithm with its defaults (Table II for the paper's
/// three, the papers' own for the others).
///
/// ```
/// use swarm_opt::{Algorithm, AnyAlgorithm};
/// let a: AnyAlgorithm = "PSO-DE".parse().unwrap();
/// assert_eq!(a.name(), "PSO-DE");
/// assert_eq!(a.key(), "pso-de");
/// assert_eq!("nm".parse::<AnyAlgorithm>().unwrap().key(), "nelder-mead");
/// assert_eq!("CMA-ES".parse::<AnyAlgorithm>().unwrap().name(), "CMA-ES");
/// assert_eq!("L-SHADE".parse::<AnyAlgorithm>().unwrap().name(), "L-SHADE");
/// assert_eq!("jde".parse::<AnyAlgorithm>().unwrap().key(), "jde");
/// assert!("genetic".parse::<AnyAlgorithm>().is_err());
/// ```
impl core::str::FromStr for AnyAlgorithm {
    type Err = Error;

    fn from_str(name: &str) -> Result<Self, Error> {
        match name.to_ascii_lowercase().as_str() {
            "pso" => Ok(Pso::default().into()),
            "de" => Ok(De::default().into()),
            "pso-de" | "psode" | "pso_de" => Ok(PsoDe::default().into()),
            "nelder-mead" | "neldermead" | "nelder_mead" | "nm" => Ok(NelderMead::default().into()),
            "cmaes" | "cma-es" | "cma_es" | "cma" => Ok(CmaEs::default().into()),
            "jde" => Ok(Jde::default().into()),
            "lshade" | "l-shade" | "l_shade" => Ok(Lshade::default().into()),
            _ => Err(Error::UnknownAlgorithm {
                name: name.to_owned(),
            }),
        }
    }
}

impl From<Pso> for AnyAlgorithm {
    fn from(a: Pso) -> Self {
        Self::Pso(a)
    }
}
impl From<De> for AnyAlgorithm {
    fn from(a: De) -> Self {
        Self::De(a)
    }
}
impl From<PsoDe> for AnyAlgorithm {
    fn from(a: PsoDe) -> Self {
        Self::PsoDe(a)
    }
}
impl From<NelderMead> for AnyAlgorithm {
    fn from(a: NelderMead) -> Self {
        Self::NelderMead(a)
    }
}
impl From<CmaEs> for AnyAlgorithm {
    fn from(a: CmaEs) -> Self {
        Self::CmaEs(a)
    }
}
impl From<Jde> for AnyAlgorithm {
    fn from(a: Jde) -> Self {
        Self::Jde(a)
    }
}
impl From<Lshade> for AnyAlgorithm {
    fn from(a: Lshade) -> Self {
        Self::Lshade(a)
    }
}

/// The state of an [`AnyAlgorithm`]: the population of PSO, DE and PSO-DE, the simplex of
/// Nelder–Mead, or the distribution of CMA-ES.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum AnyState {
    /// PSO, DE, PSO-DE.
    Population(Population),
    /// Nelder–Mead.
    Simplex(Simplex),
    /// CMA-ES (boxed: its state is much larger than the others).
    Cma(Box<CmaState>),
    /// jDE: the population with each member's F and CR.
    Jde(JdeState),
    /// L-SHADE: the shrinking population, memories and archive.
    Lshade(LshadeState),
}

impl AnyState {
    /// The population, if the state has one (PSO, DE, PSO-DE, jDE, L-SHADE).
    #[must_use]
    pub fn as_population(&self) -> Option<&Population> {
        match self {
            Self::Population(p) => Some(p),
            Self::Jde(s) => Some(s.population()),
            Self::Lshade(s) => Some(s.population()),
            _ => None,
        }
    }
    /// The simplex, if this is one.
    #[must_use]
    pub fn as_simplex(&self) -> Option<&Simplex> {
        match self {
            Self::Simplex(s) => Some(s),
            _ => None,
        }
    }
    /// The CMA-ES state, if this is one.
    #[must_use]
    pub fn as_cma(&self) -> Option<&CmaState> {
        match self {
            Self::Cma(s) => Some(s),
            _ => None,
        }
    }
    fn inner(&self) -> &dyn State {
        match self {
            Self::Population(p) => p,
            Self::Simplex(s) => s,
            Self::Cma(s) => &**s,
            Self::Jde(s) => s,
            Self::Lshade(s) => s,
        }
    }
}

impl State for AnyState {
    fn generation(&self) -> usize {
        self.inner().generation()
    }
    fn evaluations(&self) -> usize {
        self.inner().evaluations()
    }
    fn best_position(&self) -> &[f64] {
        self.inner().best_position()
    }
    fn best_objective(&self) -> f64 {
        self.inner().best_objective()
    }
    fn best_violation(&self) -> f64 {
        self.inner().best_violation()
    }
    fn best_constraints(&self) -> &[f64] {
        self.inner().best_constraints()
    }
    fn best_is_feasible(&self) -> bool {
        self.inner().best_is_feasible()
    }
    fn mean_objective(&self) -> f64 {
        self.inner().mean_objective()
    }
    fn feasible_fraction(&self) -> f64 {
        self.inner().feasible_fraction()
    }
    fn is_converged(&self) -> bool {
        self.inner().is_converged()
    }
    fn spread(&self) -> Option<f64> {
        self.inner().spread()
    }
}

impl Algorithm for AnyAlgorithm {
    type State = AnyState;

    fn name(&self) -> &'static str {
        match self {
            Self::Pso(a) => a.name(),
            Self::De(a) => a.name(),
            Self::PsoDe(a) => a.name(),
            Self::NelderMead(a) => a.name(),
            Self::CmaEs(a) => a.name(),
            Self::Jde(a) => a.name(),
            Self::Lshade(a) => a.name(),
        }
    }
    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<AnyState, Error> {
        Ok(match self {
            Self::Pso(a) => AnyState::Population(a.init(problem, rng)?),
            Self::De(a) => AnyState::Population(a.init(problem, rng)?),
            Self::PsoDe(a) => AnyState::Population(a.init(problem, rng)?),
            Self::NelderMead(a) => AnyState::Simplex(a.init(problem, rng)?),
            Self::CmaEs(a) => AnyState::Cma(Box::new(a.init(problem, rng)?)),
            Self::Jde(a) => AnyState::Jde(a.init(problem, rng)?),
            Self::Lshade(a) => AnyState::Lshade(a.init(problem, rng)?),
        })
    }
    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<AnyState, Error> {
        Ok(match self {
            Self::Pso(a) => AnyState::Population(a.init_from(problem, starts, rng)?),
            Self::De(a) => AnyState::Population(a.init_from(problem, starts, rng)?),
            Self::PsoDe(a) => AnyState::Population(a.init_from(problem, starts, rng)?),
            Self::NelderMead(a) => AnyState::Simplex(a.init_from(problem, starts, rng)?),
            // CMA-ES starts its mean at one point (`CmaEs::init_at`).
            Self::CmaEs(a) => AnyState::Cma(Box::new(if starts.is_empty() {
                a.init(problem, rng)?
            } else {
                a.init_at(problem, starts)?
            })),
            Self::Jde(a) => AnyState::Jde(a.init_from(problem, starts, rng)?),
            Self::Lshade(a) => AnyState::Lshade(a.init_from(problem, starts, rng)?),
        })
    }
    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut AnyState,
        rng: &mut R,
    ) -> Result<(), Error> {
        match (self, state) {
            (Self::Pso(a), AnyState::Population(s)) => a.step(problem, s, rng),
            (Self::De(a), AnyState::Population(s)) => a.step(problem, s, rng),
            (Self::PsoDe(a), AnyState::Population(s)) => a.step(problem, s, rng),
            (Self::NelderMead(a), AnyState::Simplex(s)) => a.step(problem, s, rng),
            (Self::CmaEs(a), AnyState::Cma(s)) => a.step(problem, s, rng),
            (Self::Jde(a), AnyState::Jde(s)) => a.step(problem, s, rng),
            (Self::Lshade(a), AnyState::Lshade(s)) => a.step(problem, s, rng),
            (a, _) => Err(Error::WrongState {
                algorithm: a.name(),
            }),
        }
    }
}
