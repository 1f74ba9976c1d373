//! Particle swarm optimisation with Clerc–Kennedy constriction.
//!
//! M. Clerc and J. Kennedy, "The particle swarm — explosion, stability, and convergence in a
//! multidimensional complex space", IEEE Trans. Evol. Comput. 6(1), 58–73 (2002),
//! doi:10.1109/4235.985692; as written in Pak, Kong & Ri (2023), eqs. (30)–(31):
//!
//! ```text
//! V^i ← χ (V^i + c1 r1 ∘ (P^i − η^i) + c2 r2 ∘ (P^best − η^i))      (30)
//! η^i ← η^i + V^i                                                   (31)
//! ```
//!
//! **r1, r2** are drawn independently and uniformly in [0, 1) *for every particle, every
//! dimension and every generation* (the paper says only "randomly chosen in each generation";
//! per-dimension draws are Clerc & Kennedy's and the common reading). Each velocity component is
//! clamped to `±velocity_clamp·(upper − lower)`; initial velocities are zero. Out-of-box positions
//! are handled by [`BoundaryHandling`]. Updates are synchronous: every particle moves with the
//! global best of the previous generation, the whole swarm is evaluated as one batch (parallel
//! with [`Parallel`](crate::Parallel)), then personal bests and the global best are updated by
//! Deb's rules.
//!
//! [`PsoSettings`] holds eq. (30)'s coefficients and the clamp, validated once (by its builder and
//! on deserialisation); [`Pso`] and [`PsoDe`](crate::PsoDe) embed it. [`move_particle`] and
//! [`generation`] are public so that hybrids outside the crate can reuse the move.

use crate::algorithm::Algorithm;
use crate::handling::{BoundaryHandling, ConstraintHandling};
use crate::params::{
    check_chi, check_coefficient, check_velocity_clamp, common_settings, swarm_settings,
    validated_settings,
};
use crate::population::{Population, Rows, TrialRow};
use crate::problem::Problem;
use crate::uniform::{self, Words};
use crate::{Error, defaults};
use rand::Rng;

validated_settings! {
    /// The PSO move's coefficients (eq. 30) and velocity clamp; the default is Table II
    /// (χ = 0.72984, c1 = c2 = 2.05) with the clamp of [`defaults::VELOCITY_CLAMP`].
    ///
    /// Valid ranges: χ ∈ (0, 1], c1, c2 ∈ [0, ∞), velocity clamp ∈ (0, ∞] (a fraction of each
    /// variable's range; ∞ = none). With feature `serde` it deserialises through the same checks
    /// (absent fields take the defaults, unknown fields are refused).
    ///
    /// # Example
    /// ```
    /// use swarm_opt::pso::PsoSettings;
    /// let s = PsoSettings::default().with_chi(0.7)?.with_velocity_clamp(0.5)?;
    /// assert_eq!((s.chi(), s.coefficients(), s.velocity_clamp()), (0.7, (2.05, 2.05), 0.5));
    /// assert!(PsoSettings::default().with_chi(1.5).is_err());
    /// # Ok::<(), swarm_opt::Error>(())
    /// ```
    pub struct PsoSettings via PsoSettingsTwin = "PsoSettingsTwin" {
        chi: f64,
        c1: f64,
        c2: f64,
        velocity_clamp: f64,
    }
    |r| PsoSettings::new(r.chi, r.c1, r.c2, r.velocity_clamp)
}

impl Default for PsoSettings {
    fn default() -> Self {
        Self::TABLE_II
    }
}

impl PsoSettings {
    /// Table II: χ = 0.72984, c1 = c2 = 2.05, with the velocity clamp of
    /// [`defaults::VELOCITY_CLAMP`].
    pub const TABLE_II: Self = Self {
        chi: defaults::CHI,
        c1: defaults::C1,
        c2: defaults::C2,
        velocity_clamp: defaults::VELOCITY_CLAMP,
    };

    /// Validated settings.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] naming the first bad value.
    pub fn new(chi: f64, c1: f64, c2: f64, velocity_clamp: f64) -> Result<Self, Error> {
        Self::default()
            .with_chi(chi)?
            .with_coefficients(c1, c2)?
            .with_velocity_clamp(velocity_clamp)
    }
    /// Constriction factor χ ∈ (0, 1].
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_chi(mut self, chi: f64) -> Result<Self, Error> {
        self.chi = check_chi(chi)?;
        Ok(self)
    }
    /// Cognitive and social coefficients c1, c2 ≥ 0 (finite).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_coefficients(mut self, c1: f64, c2: f64) -> Result<Self, Error> {
        self.c1 = check_coefficient("c1", c1)?;
        self.c2 = check_coefficient("c2", c2)?;
        Ok(self)
    }
    /// Velocity clamp as a fraction of each variable's range, > 0 (`f64::INFINITY`: none).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn with_velocity_clamp(mut self, fraction: f64) -> Result<Self, Error> {
        self.velocity_clamp = check_velocity_clamp(fraction)?;
        Ok(self)
    }
    /// Constriction factor χ.
    #[must_use]
    pub fn chi(&self) -> f64 {
        self.chi
    }
    /// `(c1, c2)`.
    #[must_use]
    pub fn coefficients(&self) -> (f64, f64) {
        (self.c1, self.c2)
    }
    /// Velocity clamp fraction.
    #[must_use]
    pub fn velocity_clamp(&self) -> f64 {
        self.velocity_clamp
    }
}

/// Writes the moved particle (eqs. 30–31, against the row's global best) into the trial row,
/// with its new velocity; out-of-box coordinates are repaired by `boundary`. Draws r1, r2 per
/// dimension, in dimension order (under a rule that draws nothing, a block of them at a time with
/// one `fill_bytes`: the same numbers for ChaCha8 and rand's generators, see the crate README).
#[inline]
pub fn move_particle<R: Rng + ?Sized>(
    row: TrialRow<'_>,
    rng: &mut R,
    k: &PsoSettings,
    boundary: BoundaryHandling,
) {
    move_particle_with(row, rng, k, boundary, &mut Words::new());
}

/// [`move_particle`] with the caller's block buffer (one per generation).
#[inline]
pub(crate) fn move_particle_with<R: Rng + ?Sized>(
    row: TrialRow<'_>,
    rng: &mut R,
    k: &PsoSettings,
    boundary: BoundaryHandling,
    words: &mut Words,
) {
    if uniform::draws(boundary) {
        return move_one_by_one(row, rng, k, boundary);
    }
    let d = row.dimension;
    let own = &row.personal_bests[row.index * d..][..d];
    let global = &row.personal_bests[row.best * d..][..d];
    let (bounds, position, velocity) = (&row.bounds[..d], &row.position[..d], &row.velocity[..d]);
    let (trial, trial_velocity) = (&mut row.trial[..d], &mut row.trial_velocity[..d]);
    // The rule draws nothing: r1, r2 of `CHUNK` coordinates at a time, in one block read, and
    // the rare out-of-box coordinates repaired afterwards (the rule's result does not depend on
    // when it runs).
    const CHUNK: usize = uniform::WORDS / 2;
    let mut outside = false;
    let mut start = 0;
    while start < d {
        let n = CHUNK.min(d - start);
        let r = &words.fill(rng, 2 * n)[..2 * n];
        let s = start..start + n;
        let m = Move {
            k: *k,
            own: &own[s.clone()],
            global: &global[s.clone()],
            bounds: &bounds[s.clone()],
            position: &position[s.clone()],
            velocity: &velocity[s.clone()],
        };
        let (trial, trial_velocity) = (&mut trial[s.clone()], &mut trial_velocity[s]);
        for t in 0..n {
            let (moved, v) = m.coordinate(
                t,
                uniform::unit_le(r[2 * t]),
                uniform::unit_le(r[2 * t + 1]),
            );
            let (lo, hi) = m.bounds[t];
            trial[t] = moved;
            trial_velocity[t] = v;
            outside |= !(moved >= lo && moved <= hi);
        }
        start += n;
    }
    if outside {
        for j in 0..d {
            let (lo, hi) = bounds[j];
            let moved = trial[j];
            if !(moved >= lo && moved <= hi) {
                let (x, rule) = boundary.apply(moved, lo, hi, rng);
                trial[j] = x;
                trial_velocity[j] = rule.of(trial_velocity[j]);
            }
        }
    }
}

/// [`move_particle`] drawing r1, r2 one coordinate at a time (a rule that draws may draw
/// between two coordinates).
fn move_one_by_one<R: Rng + ?Sized>(
    row: TrialRow<'_>,
    rng: &mut R,
    k: &PsoSettings,
    boundary: BoundaryHandling,
) {
    let d = row.dimension;
    let (bounds, trial, trial_velocity) = (
        &row.bounds[..d],
        &mut row.trial[..d],
        &mut row.trial_velocity[..d],
    );
    let m = Move {
        k: *k,
        own: &row.personal_bests[row.index * d..][..d],
        global: &row.personal_bests[row.best * d..][..d],
        bounds,
        position: &row.position[..d],
        velocity: &row.velocity[..d],
    };
    for j in 0..d {
        let r1: f64 = rng.random();
        let r2: f64 = rng.random();
        let (moved, v) = m.coordinate(j, r1, r2);
        let (lo, hi) = bounds[j];
        if moved >= lo && moved <= hi {
            trial[j] = moved;
            trial_velocity[j] = v;
        } else {
            let (x, rule) = boundary.apply(moved, lo, hi, rng);
            trial[j] = x;
            trial_velocity[j] = rule.of(v);
        }
    }
}

/// One particle's inputs to eq. (30), sliced to the dimension.
struct Move<'a> {
    k: PsoSettings,
    own: &'a [f64],
    global: &'a [f64],
    bounds: &'a [(f64, f64)],
    position: &'a [f64],
    velocity: &'a [f64],
}

impl Move<'_> {
    /// Coordinate `j` moved with uniforms `r1`, `r2`: the new position before the boundary rule
    /// and the clamped velocity.
    #[inline(always)]
    fn coordinate(&self, j: usize, r1: f64, r2: f64) -> (f64, f64) {
        let PsoSettings {
            chi,
            c1,
            c2,
            velocity_clamp,
        } = self.k;
        let (lo, hi) = self.bounds[j];
        let x = self.position[j];
        let vmax = velocity_clamp * (hi - lo);
        let v =
            chi * (self.velocity[j] + c1 * r1 * (self.own[j] - x) + c2 * r2 * (self.global[j] - x));
        // `clamp(-vmax, vmax)` without its assertion (a frozen variable with no clamp gives
        // vmax = ∞ · 0 = NaN: the velocity is then left as it is; the boundary rule fixes x).
        let v = if v < -vmax { -vmax } else { v };
        let v = if v > vmax { vmax } else { v };
        (x + v, v)
    }
}

/// One synchronous PSO generation on `pop` (the whole swarm moved with the previous global best,
/// evaluated as one batch, then personal and global bests updated); sets the improved flags.
/// Does not advance the generation counter.
///
/// # Errors
/// NaN from the problem.
pub fn generation<P: Problem + ?Sized, R: Rng + ?Sized>(
    problem: &P,
    pop: &mut Population,
    rng: &mut R,
    k: &PsoSettings,
    boundary: BoundaryHandling,
    constraints: ConstraintHandling,
) -> Result<(), Error> {
    let mut words = Words::new();
    pop.generate_and_evaluate(problem, rng, constraints, Rows::All, |row, rng| {
        move_particle_with(row, rng, k, boundary, &mut words);
    })?;
    pop.commit_all_trials();
    for i in 0..pop.population() {
        let improved = pop.update_personal_best(i);
        pop.set_improved(i, improved);
    }
    for i in 0..pop.population() {
        if pop.improved()[i] {
            pop.offer_global_best(i);
        }
    }
    Ok(())
}

validated_settings! {
    /// Particle swarm optimisation with constriction (Clerc & Kennedy 2002); defaults from Table II:
    /// NP 50, χ 0.72984, c1 = c2 = 2.05; velocity clamp 1.0 × range; clamp at the bounds; Deb's
    /// rules.
    ///
    /// # Example
    /// ```
    /// use swarm_opt::{Pso, Runner, benchmarks::Sphere};
    /// let report = Runner::new(Sphere::new(3), Pso::default())
    ///     .seed(7)
    ///     .max_generations(200)
    ///     .run()
    ///     .unwrap();
    /// assert!(report.objective < 1e-6);
    /// ```
    pub struct Pso via PsoTwin = "PsoTwin" {
        population: usize,
        swarm: PsoSettings,
        boundary: BoundaryHandling,
        constraints: ConstraintHandling,
    }
    |r| Ok(Pso::default()
        .with_population(r.population)?
        .with_swarm(r.swarm)
        .with_boundary(r.boundary)
        .with_constraint_handling(r.constraints))
}

impl Default for Pso {
    fn default() -> Self {
        Self::TABLE_II
    }
}

impl Pso {
    /// Table II (the default): NP 50 and [`PsoSettings::TABLE_II`], clamp at the bounds, Deb's
    /// rules.
    pub const TABLE_II: Self = Self {
        population: defaults::POPULATION,
        swarm: PsoSettings::TABLE_II,
        boundary: BoundaryHandling::Clamp,
        constraints: ConstraintHandling::Deb,
    };
    /// The smallest swarm PSO accepts.
    pub const MIN_POPULATION: usize = 1;

    common_settings!("PSO");
    swarm_settings!();
}

impl Algorithm for Pso {
    type State = Population;

    fn name(&self) -> &'static str {
        "PSO"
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
        generation(
            problem,
            state,
            rng,
            &self.swarm,
            self.boundary,
            self.constraints,
        )?;
        state.finish_generation();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Runner;
    use crate::wrappers::problem_fn;

    /// A frozen variable (equal bounds) under no velocity clamp gives `vmax = ∞ · 0 = NaN`; the
    /// move once clamped with `f64::clamp(NaN, NaN)`, which panics. Now the velocity is left
    /// as it is and the boundary rule keeps the variable at its value.
    #[test]
    fn frozen_variable_without_velocity_clamp_does_not_panic() {
        let problem = problem_fn(vec![(-1.0, 1.0), (0.25, 0.25)], |x: &[f64]| {
            x[0] * x[0] + x[1]
        })
        .unwrap();
        let swarm = PsoSettings::default()
            .with_velocity_clamp(f64::INFINITY)
            .unwrap();
        let report = Runner::new(problem, Pso::default().with_swarm(swarm))
            .seed(3)
            .max_generations(20)
            .run()
            .unwrap();
        assert_eq!(report.x[1].to_bits(), 0.25f64.to_bits());
        assert!(report.objective.is_finite());
    }

    /// The block read of r1, r2 (a rule that draws nothing) moves every coordinate as drawing
    /// them one at a time does, bit for bit, and leaves the stream at the same place: for
    /// dimensions around the block size, with coordinates pushed out of the box on both sides.
    #[test]
    fn block_move_is_the_one_by_one_move() {
        use rand::{RngCore, SeedableRng};
        use rand_chacha::ChaCha8Rng;
        for d in [1usize, 2, 31, 32, 33, 64, 65, 100] {
            let bounds: Vec<(f64, f64)> =
                (0..d).map(|j| (-1.0 - j as f64, 2.0 + j as f64)).collect();
            let mut rng = ChaCha8Rng::seed_from_u64(d as u64);
            let mut row = |_| -> Vec<f64> {
                bounds
                    .iter()
                    .map(|&(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
                    .collect()
            };
            let (position, own_best) = (row(0), row(1));
            let global_best = row(2);
            // Large velocities: many coordinates leave the box.
            let velocity: Vec<f64> = row(3).iter().map(|v| 4.0 * v).collect();
            let personal_bests = [own_best, global_best].concat();
            for rule in [BoundaryHandling::Clamp, BoundaryHandling::Reflect] {
                for skip in [0usize, 1, 7] {
                    let mut out = [(vec![0.0; d], vec![0.0; d]), (vec![0.0; d], vec![0.0; d])];
                    let mut rngs = [ChaCha8Rng::seed_from_u64(9), ChaCha8Rng::seed_from_u64(9)];
                    for r in &mut rngs {
                        for _ in 0..skip {
                            r.next_u32();
                        }
                    }
                    for (which, ((trial, trial_velocity), r)) in
                        out.iter_mut().zip(&mut rngs).enumerate()
                    {
                        let row = TrialRow {
                            index: 0,
                            dimension: d,
                            bounds: &bounds,
                            position: &position,
                            velocity: &velocity,
                            personal_bests: &personal_bests,
                            best: 1,
                            trial,
                            trial_velocity,
                        };
                        if which == 0 {
                            move_particle(row, r, &PsoSettings::default(), rule);
                        } else {
                            move_one_by_one(row, r, &PsoSettings::default(), rule);
                        }
                    }
                    let [(xa, va), (xb, vb)] = &out;
                    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(xa), bits(xb), "d {d}, {rule:?}, skip {skip}");
                    assert_eq!(bits(va), bits(vb), "d {d}, {rule:?}, skip {skip}");
                    assert!(
                        xa.iter()
                            .zip(&bounds)
                            .all(|(x, &(lo, hi))| *x >= lo && *x <= hi)
                    );
                    // Not vacuous: under Clamp some coordinates were repaired onto a bound.
                    let at_bound = xa
                        .iter()
                        .zip(&bounds)
                        .filter(|(x, (lo, hi))| {
                            x.to_bits() == lo.to_bits() || x.to_bits() == hi.to_bits()
                        })
                        .count();
                    assert!(
                        d < 31 || rule != BoundaryHandling::Clamp || at_bound > 0,
                        "d {d}"
                    );
                    let [a, b] = &mut rngs;
                    assert_eq!(a.next_u64(), b.next_u64(), "d {d}, {rule:?}, skip {skip}");
                }
            }
        }
    }
}
