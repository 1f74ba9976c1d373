//! The PSO-DE hybrid: PSO whose personal bests are evolved by DE.
//!
//! M. G. Epitropakis, V. P. Plagianakos and M. N. Vrahatis, "Evolving cognitive and social
//! experience in Particle Swarm Optimization through Differential Evolution: A hybrid approach",
//! Information Sciences 216, 50–92 (2012), doi:10.1016/j.ins.2012.05.017; as used by Pak, Kong &
//! Ri (2023), section 3.3, steps 1–17 with Table II (PAPER-NOTES point 15).
//!
//! In the paper's order ([`UpdateOrder::Asynchronous`], the default) one generation is, for each
//! particle `i` in turn:
//!
//! 1. move `η^i` by eqs. (30)–(31) ([`pso`](crate::pso)) and evaluate it (steps 6–7);
//! 2. if it beats `P^i`, replace `P^i`, and `P^best` if it beats that (step 8);
//! 3. only if `P^i` changed (step 9): build a DE trial `u^i` with `P^i` as target and mutation from
//!    the set of personal bests `S^p` as it stands ([`de`](crate::de); steps 10–12), evaluate it,
//!    and replace `P^i` (and `P^best`) if `u^i` is strictly better (steps 13–14).
//!
//! The particle's position is not changed by the DE step; only its cognitive experience is.
//! Every "better" is Deb's rule; under [`ConstraintHandling::Resample`] steps 6 and 13 regenerate
//! infeasible candidates (bounded). The paper does not name a DE strategy; the default is
//! DE/rand/1/bin.
//!
//! [`UpdateOrder::Synchronous`] is the batched variant: the whole swarm moves with the previous
//! generation's `P^best` and is evaluated as one batch, then all improved personal bests get their
//! DE trials (built from `S^p` after the PSO step), evaluated as a second batch. It is what
//! [`Parallel`](crate::Parallel) can speed up; it is *not* the paper's order.

use crate::algorithm::Algorithm;
use crate::de::{DE_MIN_POPULATION, DeSettings, trial_vector};
use crate::handling::{BoundaryHandling, ConstraintHandling};
use crate::params::{common_settings, swarm_settings, validated_settings, variation_settings};
use crate::population::{Population, Rows};
use crate::problem::Problem;
use crate::pso::{PsoSettings, generation, move_particle_with};
use crate::uniform::Words;
use crate::{Error, defaults};
use rand::Rng;

/// When the swarm's bests are updated within a PSO-DE generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum UpdateOrder {
    /// The paper's steps 5–16: particle by particle, `P^best` updated at once (the default;
    /// serde name `"asynchronous"`).
    #[default]
    Asynchronous,
    /// Generation-wise in two batches (PSO move, then DE on the improved personal bests;
    /// `"synchronous"`).
    Synchronous,
}

validated_settings! {
    /// The PSO-DE hybrid of Epitropakis et al. (2012) as in the paper's steps 1–17; defaults from
    /// Table II (NP 50, χ 0.72984, c1 = c2 = 2.05, F 0.5, CR 0.9), DE/rand/1/bin, velocity clamp 1.0 ×
    /// range, clamp at the bounds (both the PSO move and the DE trial), Deb's rules, asynchronous
    /// (paper) order. Its settings are the PSO move's ([`PsoSettings`]) and the DE operator's
    /// ([`DeSettings`]) plus the population, boundary and constraint handling and the update order.
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{PsoDe, Runner, benchmarks::Rastrigin};
    /// let report = Runner::new(Rastrigin::new(2), PsoDe::default())
    ///     .seed(1)
    ///     .max_generations(100)
    ///     .run()
    ///     .unwrap();
    /// assert!(report.objective < 1e-6);
    /// ```
    pub struct PsoDe via PsoDeTwin = "PsoDeTwin" {
        population: usize,
        swarm: PsoSettings,
        variation: DeSettings,
        boundary: BoundaryHandling,
        constraints: ConstraintHandling,
        order: UpdateOrder,
    }
    |r| Ok(PsoDe::default()
        .with_population(r.population)?
        .with_swarm(r.swarm)
        .with_variation(r.variation)
        .with_boundary(r.boundary)
        .with_constraint_handling(r.constraints)
        .with_update_order(r.order))
}

impl Default for PsoDe {
    fn default() -> Self {
        Self::TABLE_II
    }
}

impl PsoDe {
    /// Table II (the default; see the type's docs).
    pub const TABLE_II: Self = Self {
        population: defaults::POPULATION,
        swarm: PsoSettings::TABLE_II,
        variation: DeSettings::TABLE_II,
        boundary: BoundaryHandling::Clamp,
        constraints: ConstraintHandling::Deb,
        order: UpdateOrder::Asynchronous,
    };
    /// The smallest population PSO-DE accepts (for its DE step: [`DE_MIN_POPULATION`]).
    pub const MIN_POPULATION: usize = DE_MIN_POPULATION;

    common_settings!("PSO-DE");
    swarm_settings!();
    variation_settings!();

    /// Update order.
    #[must_use]
    pub fn with_update_order(mut self, order: UpdateOrder) -> Self {
        self.order = order;
        self
    }
    /// Update order.
    #[must_use]
    pub fn update_order(&self) -> UpdateOrder {
        self.order
    }

    fn asynchronous<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        s: &mut Population,
        rng: &mut R,
    ) -> Result<(), Error> {
        let (pso, de, boundary) = (self.swarm, self.variation, self.boundary);
        let mut words = Words::new();
        for i in 0..s.population() {
            // Steps 6–7: move and evaluate particle i (regenerated while infeasible if asked).
            s.generate_and_evaluate(problem, rng, self.constraints, Rows::One(i), |row, rng| {
                move_particle_with(row, rng, &pso, boundary, &mut words);
            })?;
            s.commit_trial(i);
            // Step 8.
            let changed = s.update_personal_best(i);
            s.set_improved(i, changed);
            if changed {
                s.offer_global_best(i);
                // Steps 9–14: one DE step on P^i within S^p.
                s.generate_and_evaluate(
                    problem,
                    rng,
                    self.constraints,
                    Rows::One(i),
                    |row, rng| {
                        trial_vector(row, rng, &de, boundary);
                    },
                )?;
                if s.select_trial(i, true) {
                    s.offer_global_best(i);
                }
            }
        }
        Ok(())
    }

    fn synchronous<P: Problem + ?Sized, R: Rng + ?Sized>(
        &self,
        problem: &P,
        s: &mut Population,
        rng: &mut R,
    ) -> Result<(), Error> {
        generation(
            problem,
            s,
            rng,
            &self.swarm,
            self.boundary,
            self.constraints,
        )?;
        if !s.improved().contains(&true) {
            return Ok(());
        }
        let (de, boundary) = (self.variation, self.boundary);
        s.generate_and_evaluate(
            problem,
            rng,
            self.constraints,
            Rows::Improved,
            |row, rng| {
                trial_vector(row, rng, &de, boundary);
            },
        )?;
        for i in 0..s.population() {
            if s.improved()[i] {
                s.select_trial(i, true);
            }
        }
        s.rescan_global_best();
        Ok(())
    }
}

impl Algorithm for PsoDe {
    type State = Population;

    fn name(&self) -> &'static str {
        "PSO-DE"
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
        state.check_population(DE_MIN_POPULATION, "PSO-DE")?;
        match self.order {
            UpdateOrder::Asynchronous => self.asynchronous(problem, state, rng)?,
            UpdateOrder::Synchronous => self.synchronous(problem, state, rng)?,
        }
        state.finish_generation();
        Ok(())
    }
}
