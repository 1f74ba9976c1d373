//! jDE: differential evolution with self-adapted F and CR per individual.
//!
//! J. Brest, S. Greiner, B. Bošković, M. Mernik, V. Žumer, "Self-adapting control parameters in
//! differential evolution: a comparative study on numerical benchmark problems", IEEE Trans.
//! Evol. Comput. 10(6), 646–657 (2006), doi:10.1109/TEVC.2006.872133.
//!
//! Every member `i` carries its own `F_i` and `CR_i` (initially 0.5 and 0.9). Before its trial
//! vector is built, new values are drawn (the paper's eqs. (10) and (11)):
//!
//! ```text
//! F_i,G+1  = F_l + rand1 · F_u   if rand2 < τ1,   else F_i,G
//! CR_i,G+1 = rand3               if rand4 < τ2,   else CR_i,G
//! ```
//!
//! with `rand1..4` uniform in [0, 1), τ1 = τ2 = 0.1, F_l = 0.1, F_u = 0.9 (so F ∈ [0.1, 1],
//! CR ∈ [0, 1]). The trial is DE/rand/1/bin ([`de::trial_vector`](crate::de::trial_vector)) with
//! these values; the new `F_i`, `CR_i` survive only if the trial replaces the target (greedy
//! selection, `≤` by Deb's rules, as [`De`](crate::De)). NP defaults to 100, the paper's.

use crate::algorithm::Algorithm;
use crate::de::{DE_MIN_POPULATION, DeSettings, DeStrategy, trial_vector};
use crate::handling::{BoundaryHandling, ConstraintHandling};
use crate::params::{check_cr, check_f, common_settings, validated_settings};
use crate::population::{Population, Rows};
use crate::problem::Problem;
use crate::state::State;
use crate::{Error, defaults};
use rand::Rng;

validated_settings! {
    /// jDE (Brest et al. 2006) with the paper's defaults: NP 100, τ1 = τ2 = 0.1, F_l = 0.1,
    /// F_u = 0.9, initial F = 0.5 and CR = 0.9; clamp at the bounds, Deb's rules.
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{Jde, Runner, benchmarks::Rastrigin};
    /// let jde = Jde::default().with_population(30)?;
    /// let report = Runner::new(Rastrigin::new(2), jde).seed(1).max_generations(200).run()?;
    /// assert!(report.objective < 1e-8);
    /// assert!(Jde::default().with_tau(1.5, 0.1).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct Jde via JdeTwin = "JdeTwin" {
        population: usize,
        tau1: f64,
        tau2: f64,
        f_lower: f64,
        f_upper: f64,
        f_initial: f64,
        cr_initial: f64,
        boundary: BoundaryHandling,
        constraints: ConstraintHandling,
    }
    |r| Jde::default()
        .with_population(r.population)?
        .with_tau(r.tau1, r.tau2)?
        .with_f_range(r.f_lower, r.f_upper)?
        .with_initial(r.f_initial, r.cr_initial)
        .map(|j| j.with_boundary(r.boundary).with_constraint_handling(r.constraints))
}

impl Default for Jde {
    fn default() -> Self {
        Self::BREST_2006
    }
}

/// Checks a probability in `[0, 1]`.
fn check_tau(name: &'static str, value: f64) -> Result<f64, Error> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(Error::ParameterOutOfRange {
            name,
            value,
            range: "[0, 1]",
        })
    }
}

impl Jde {
    /// The paper's settings (the default).
    pub const BREST_2006: Self = Self {
        population: 100,
        tau1: 0.1,
        tau2: 0.1,
        f_lower: 0.1,
        f_upper: 0.9,
        f_initial: defaults::F,
        cr_initial: defaults::CR,
        boundary: BoundaryHandling::Clamp,
        constraints: ConstraintHandling::Deb,
    };
    /// The smallest population jDE accepts (DE/rand/1 needs the target and three others).
    pub const MIN_POPULATION: usize = DE_MIN_POPULATION;

    common_settings!("jDE");

    /// τ1 and τ2, the probabilities of drawing a new F and a new CR, each in [0, 1].
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_tau(mut self, tau1: f64, tau2: f64) -> Result<Self, Error> {
        self.tau1 = check_tau("tau1", tau1)?;
        self.tau2 = check_tau("tau2", tau2)?;
        Ok(self)
    }
    /// F_l > 0 and F_u ≥ 0: a new F is uniform in `[F_l, F_l + F_u)`, which must lie in (0, 2].
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_f_range(mut self, f_lower: f64, f_upper: f64) -> Result<Self, Error> {
        self.f_lower = check_f(f_lower)?;
        if !(f_upper.is_finite() && f_upper >= 0.0) {
            return Err(Error::ParameterOutOfRange {
                name: "F_u",
                value: f_upper,
                range: "[0, inf)",
            });
        }
        check_f(f_lower + f_upper).map_err(|_| Error::ParameterOutOfRange {
            name: "F_l + F_u",
            value: f_lower + f_upper,
            range: "(0, 2]",
        })?;
        self.f_upper = f_upper;
        Ok(self)
    }
    /// The initial F ∈ (0, 2] and CR ∈ [0, 1] of every member.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_initial(mut self, f: f64, cr: f64) -> Result<Self, Error> {
        self.f_initial = check_f(f)?;
        self.cr_initial = check_cr(cr)?;
        Ok(self)
    }
    /// `(τ1, τ2)`.
    #[must_use]
    pub fn tau(&self) -> (f64, f64) {
        (self.tau1, self.tau2)
    }
    /// `(F_l, F_u)`.
    #[must_use]
    pub fn f_range(&self) -> (f64, f64) {
        (self.f_lower, self.f_upper)
    }
    /// The initial `(F, CR)`.
    #[must_use]
    pub fn initial(&self) -> (f64, f64) {
        (self.f_initial, self.cr_initial)
    }
}

/// The state of a [`Jde`] run: the population and each member's F and CR.
#[derive(Debug, Clone)]
pub struct JdeState {
    population: Population,
    f: Vec<f64>,
    cr: Vec<f64>,
    trial_f: Vec<f64>,
    trial_cr: Vec<f64>,
}

impl JdeState {
    /// The population (personal bests are the DE population).
    #[must_use]
    pub fn population(&self) -> &Population {
        &self.population
    }
    /// Each member's current F.
    #[must_use]
    pub fn f(&self) -> &[f64] {
        &self.f
    }
    /// Each member's current CR.
    #[must_use]
    pub fn cr(&self) -> &[f64] {
        &self.cr
    }
}

impl State for JdeState {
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
}

impl Algorithm for Jde {
    type State = JdeState;

    fn name(&self) -> &'static str {
        "jDE"
    }

    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<JdeState, Error> {
        self.init_from(problem, &[], rng)
    }

    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<JdeState, Error> {
        let mut population = Population::new(problem, self.population)?;
        population.initialise_from(problem, starts, rng, self.constraints)?;
        let np = self.population;
        Ok(JdeState {
            population,
            f: vec![self.f_initial; np],
            cr: vec![self.cr_initial; np],
            trial_f: vec![self.f_initial; np],
            trial_cr: vec![self.cr_initial; np],
        })
    }

    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut JdeState,
        rng: &mut R,
    ) -> Result<(), Error> {
        let JdeState {
            population,
            f,
            cr,
            trial_f,
            trial_cr,
        } = state;
        population.check_problem(problem)?;
        population.check_population(DE_MIN_POPULATION, "jDE")?;
        if f.len() != population.population() {
            return Err(Error::WrongState { algorithm: "jDE" });
        }
        let boundary = self.boundary;
        population.generate_and_evaluate(
            problem,
            rng,
            self.constraints,
            Rows::All,
            |row, rng| {
                let i = row.index;
                // Eqs. (10), (11): the draws happen whatever their outcome, in a fixed order.
                let (r1, r2, r3, r4) = (
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                );
                trial_f[i] = if r2 < self.tau1 {
                    self.f_lower + r1 * self.f_upper
                } else {
                    f[i]
                };
                trial_cr[i] = if r4 < self.tau2 { r3 } else { cr[i] };
                let k = DeSettings::in_range(trial_f[i], trial_cr[i], DeStrategy::Rand1Bin);
                trial_vector(row, rng, &k, boundary);
            },
        )?;
        population.commit_all_trial_points();
        for i in 0..population.population() {
            let improved = population.select_committed(i, false);
            if improved {
                f[i] = trial_f[i];
                cr[i] = trial_cr[i];
            }
            population.set_improved(i, improved);
        }
        population.rescan_global_best();
        population.finish_generation();
        Ok(())
    }
}
