//! Differential evolution.
//!
//! R. Storn and K. Price, "Differential evolution — a simple and efficient heuristic for global
//! optimization over continuous spaces", J. Global Optim. 11, 341–359 (1997),
//! doi:10.1023/A:1008202821328. For each target `x^i` a mutant `v^i` is built from distinct random
//! members `r1, r2, r3 ≠ i`:
//!
//! | strategy | mutant |
//! |---|---|
//! | DE/rand/1/bin | `v = x^r1 + F (x^r2 − x^r3)` |
//! | DE/best/1/bin | `v = x^best + F (x^r1 − x^r2)` |
//! | DE/current-to-best/1/bin | `v = x^i + F (x^best − x^i) + F (x^r1 − x^r2)` |
//!
//! then binomial crossover (`u_j = v_j` if `rand_j < CR` or `j = j_rand`, else `x^i_j`), boundary
//! handling on `u`, and greedy selection (`u` replaces `x^i` if it is not worse by Deb's rules —
//! Storn & Price's `≤`). All trials of a generation are built from the generation's population and
//! evaluated as one batch. All strategies need NP ≥ 4.
//!
//! [`DeSettings`] holds F, CR and the strategy, validated once (by its builder and on
//! deserialisation); [`De`] and [`PsoDe`](crate::PsoDe) embed it. [`trial_vector`] is public so
//! that hybrids outside the crate can reuse the operator.

use crate::algorithm::Algorithm;
use crate::handling::{BoundaryHandling, ConstraintHandling};
use crate::params::{check_cr, check_f, common_settings, validated_settings, variation_settings};
use crate::population::{Population, Rows, TrialRow};
use crate::problem::Problem;
use crate::{Error, defaults};
use rand::Rng;

/// The smallest population DE (and PSO-DE) accept: target plus three distinct others.
pub const DE_MIN_POPULATION: usize = 4;

/// DE mutation strategy (all with binomial crossover).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum DeStrategy {
    /// DE/rand/1/bin (the default; serde name `"rand1-bin"`).
    #[default]
    Rand1Bin,
    /// DE/best/1/bin (`"best1-bin"`).
    Best1Bin,
    /// DE/current-to-best/1/bin (`"current-to-best1-bin"`).
    CurrentToBest1Bin,
}

validated_settings! {
    /// The DE operator's parameters: differential weight F ∈ (0, 2], crossover rate CR ∈ [0, 1] and
    /// the mutation strategy; the default is Table II (F = 0.5, CR = 0.9) with DE/rand/1/bin. With
    /// feature `serde` it deserialises through the same checks.
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{DeStrategy, de::DeSettings};
    /// let s = DeSettings::default().with_f(0.8)?.with_strategy(DeStrategy::Best1Bin);
    /// assert_eq!((s.f(), s.cr(), s.strategy()), (0.8, 0.9, DeStrategy::Best1Bin));
    /// assert!(DeSettings::default().with_cr(1.5).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct DeSettings via DeSettingsTwin = "DeSettingsTwin" {
        f: f64,
        cr: f64,
        strategy: DeStrategy,
    }
    |r| DeSettings::new(r.f, r.cr, r.strategy)
}

impl Default for DeSettings {
    fn default() -> Self {
        Self::TABLE_II
    }
}

impl DeSettings {
    /// Table II: F = 0.5, CR = 0.9, with DE/rand/1/bin.
    pub const TABLE_II: Self = Self {
        f: defaults::F,
        cr: defaults::CR,
        strategy: DeStrategy::Rand1Bin,
    };

    /// Validated settings.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] naming the first bad value.
    pub fn new(f: f64, cr: f64, strategy: DeStrategy) -> Result<Self, Error> {
        Ok(Self::default()
            .with_f(f)?
            .with_cr(cr)?
            .with_strategy(strategy))
    }
    /// Differential weight F ∈ (0, 2].
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_f(mut self, f: f64) -> Result<Self, Error> {
        self.f = check_f(f)?;
        Ok(self)
    }
    /// Crossover rate CR ∈ [0, 1].
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_cr(mut self, cr: f64) -> Result<Self, Error> {
        self.cr = check_cr(cr)?;
        Ok(self)
    }
    /// Mutation strategy.
    #[must_use]
    pub fn with_strategy(mut self, strategy: DeStrategy) -> Self {
        self.strategy = strategy;
        self
    }
    /// F.
    #[must_use]
    pub fn f(&self) -> f64 {
        self.f
    }
    /// CR.
    #[must_use]
    pub fn cr(&self) -> f64 {
        self.cr
    }
    /// Mutation strategy.
    #[must_use]
    pub fn strategy(&self) -> DeStrategy {
        self.strategy
    }
    /// Settings from values the caller has already kept in range (jDE's self-adapted
    /// F ∈ [0.1, 1] and CR ∈ [0, 1]).
    pub(crate) const fn in_range(f: f64, cr: f64, strategy: DeStrategy) -> Self {
        Self { f, cr, strategy }
    }
}

/// Draws an index in `0..np` different from every index in `not`.
#[inline]
fn distinct<R: Rng + ?Sized>(rng: &mut R, np: usize, not: &[usize]) -> usize {
    loop {
        let r = rng.random_range(0..np);
        if !not.contains(&r) {
            return r;
        }
    }
}

/// Writes the DE trial vector for target `row.index` (mutation from the personal bests, binomial
/// crossover, boundary handling) into the trial row. Needs at least [`DE_MIN_POPULATION`]
/// personal bests (check with
/// [`Population::check_population`](crate::Population::check_population)).
#[inline]
pub fn trial_vector<R: Rng + ?Sized>(
    row: TrialRow<'_>,
    rng: &mut R,
    k: &DeSettings,
    boundary: BoundaryHandling,
) {
    let (i, d) = (row.index, row.dimension);
    let x = row.personal_bests;
    let np = x.len() / d;
    let r1 = distinct(rng, np, &[i]);
    let r2 = distinct(rng, np, &[i, r1]);
    let r3 = distinct(rng, np, &[i, r1, r2]);
    let jrand = rng.random_range(0..d);
    let member = |r: usize| &x[r * d..][..d];
    let (target, f) = (member(i), k.f);
    let out = Crossover {
        trial: row.trial,
        bounds: row.bounds,
        target,
        jrand,
        cr: k.cr,
        boundary,
    };
    // One loop per strategy (the same arithmetic as the table above, term by term).
    match k.strategy {
        DeStrategy::Rand1Bin => {
            let (a, b, c) = (member(r1), member(r2), member(r3));
            out.apply(rng, |j| a[j] + f * (b[j] - c[j]));
        }
        DeStrategy::Best1Bin => {
            let (best, a, b) = (member(row.best), member(r1), member(r2));
            out.apply(rng, |j| best[j] + f * (a[j] - b[j]));
        }
        DeStrategy::CurrentToBest1Bin => {
            let (best, a, b) = (member(row.best), member(r1), member(r2));
            out.apply(rng, |j| {
                target[j] + f * (best[j] - target[j]) + f * (a[j] - b[j])
            });
        }
    }
}

/// Binomial crossover of a mutant with `target` into `trial`, then the boundary rule.
struct Crossover<'a> {
    trial: &'a mut [f64],
    bounds: &'a [(f64, f64)],
    target: &'a [f64],
    jrand: usize,
    cr: f64,
    boundary: BoundaryHandling,
}

impl Crossover<'_> {
    /// `u_j = mutant(j)` if `j = j_rand` or `rand_j < CR` (no number is drawn for `j_rand`),
    /// else `target_j`; out-of-box coordinates repaired by the boundary rule.
    #[inline(always)]
    fn apply<R: Rng + ?Sized>(self, rng: &mut R, mutant: impl Fn(usize) -> f64) {
        let d = self.target.len();
        let (trial, bounds, target) = (&mut self.trial[..d], &self.bounds[..d], self.target);
        for j in 0..d {
            let u = if j == self.jrand || rng.random::<f64>() < self.cr {
                mutant(j)
            } else {
                target[j]
            };
            let (lo, hi) = bounds[j];
            trial[j] = if u >= lo && u <= hi {
                u
            } else {
                self.boundary.apply(u, lo, hi, rng).0
            };
        }
    }
}

validated_settings! {
    /// Differential evolution (Storn & Price 1997); defaults from Table II (NP 50, F 0.5, CR 0.9),
    /// DE/rand/1/bin, clamp at the bounds, Deb's rules.
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{De, DeStrategy, Runner, benchmarks::Sphere};
    /// let de = De::default().with_strategy(DeStrategy::Best1Bin);
    /// let report = Runner::new(Sphere::new(3), de).seed(7).run().unwrap();
    /// assert!(report.objective < 1e-3);
    /// ```
    pub struct De via DeTwin = "DeTwin" {
        population: usize,
        variation: DeSettings,
        boundary: BoundaryHandling,
        constraints: ConstraintHandling,
    }
    |r| Ok(De::default()
        .with_population(r.population)?
        .with_variation(r.variation)
        .with_boundary(r.boundary)
        .with_constraint_handling(r.constraints))
}

impl Default for De {
    fn default() -> Self {
        Self::TABLE_II
    }
}

impl De {
    /// Table II (the default): NP 50 and [`DeSettings::TABLE_II`], clamp at the bounds, Deb's
    /// rules.
    pub const TABLE_II: Self = Self {
        population: defaults::POPULATION,
        variation: DeSettings::TABLE_II,
        boundary: BoundaryHandling::Clamp,
        constraints: ConstraintHandling::Deb,
    };
    /// The smallest population DE accepts ([`DE_MIN_POPULATION`]).
    pub const MIN_POPULATION: usize = DE_MIN_POPULATION;

    common_settings!("DE");
    variation_settings!();
}

impl Algorithm for De {
    type State = Population;

    fn name(&self) -> &'static str {
        "DE"
    }

    fn init<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        rng: &mut R,
    ) -> Result<Population, Error> {
        Population::random(problem, self.population, rng, self.constraints)
    }

    fn init_from<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        starts: &[f64],
        rng: &mut R,
    ) -> Result<Population, Error> {
        Population::random_from(problem, self.population, starts, rng, self.constraints)
    }

    fn step<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        state: &mut Population,
        rng: &mut R,
    ) -> Result<(), Error> {
        state.check_problem(problem)?;
        state.check_population(DE_MIN_POPULATION, "DE")?;
        let (k, boundary) = (self.variation, self.boundary);
        state.generate_and_evaluate(problem, rng, self.constraints, Rows::All, |row, rng| {
            trial_vector(row, rng, &k, boundary);
        })?;
        state.commit_all_trial_points();
        for i in 0..state.population() {
            let improved = state.select_committed(i, false);
            state.set_improved(i, improved);
        }
        state.rescan_global_best();
        state.finish_generation();
        Ok(())
    }
}
