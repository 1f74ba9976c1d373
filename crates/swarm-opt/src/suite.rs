//! A CEC-style benchmark suite of shifted and rotated functions, reusable outside the crate.
//!
//! Nine functions ([`Function`]): sphere, ellipsoid (condition 1e6), Rosenbrock, Rastrigin,
//! Schwefel 2.26, Ackley, Griewank, Levy and Zakharov, in the forms of the CEC 2005/2014
//! definitions (P. N. Suganthan et al., "Problem definitions and evaluation criteria for the CEC
//! 2005 special session on real-parameter optimization", 2005; J. J. Liang, B. Y. Qu, P. N.
//! Suganthan, CEC 2014 technical report). Each instance ([`SuiteProblem`]) is
//!
//! ```text
//! f(x) = base(R (x − o) + c)
//! ```
//!
//! on the function's customary box, with `o` a seeded shift (uniform in the central 80 % of the
//! box), `R` a seeded random orthogonal matrix (Gram–Schmidt on standard normals) and `c` the
//! base function's own optimum (1 for Rosenbrock and Levy, 0 otherwise), so that the optimum is
//! `x* = o` with `f(x*) = 0`. The exception is Schwefel 2.26, whose optimum
//! (`z_i = 420.9687…`) lies near the edge of its box and which is defined by its box: a shift or
//! a rotation would move better points outside the box into reach. Its instances are mirrored
//! instead, `R = diag(±1)` (seeded signs, an orthogonal matrix too), `o = 0`, `c = 0`, so the
//! optimum is a seeded corner-near point `x*_i = ±420.9687…` and `f(x*) ≈ 0` (below 1e-11).
//!
//! The shift and the matrix are public ([`SuiteProblem::shift`], [`SuiteProblem::rotation`]) so
//! that another implementation (the repository's `scripts/compare_swarm_opt.py`, through the
//! `cec_suite` example's `--export`) evaluates exactly the same functions. The error of a run is
//! `f − f(x*)` ([`SuiteProblem::error`]); CEC counts an error ≤ 1e-8 as a success
//! ([`SUCCESS`]). The budget is `10 000 · D` evaluations ([`budget`]).
//!
//! Evaluation allocates nothing (stack buffers, up to [`MAX_DIMENSION`] variables).
//!
//! ```
//! use swarm_opt::suite::{Function, SuiteProblem};
//! use swarm_opt::{CmaEs, Problem, Runner};
//! let p = SuiteProblem::new(Function::Sphere, 10, 1)?;
//! assert_eq!(p.objective(p.optimum()), 0.0);
//! let r = Runner::new(&p, CmaEs::default()).unlimited_generations().max_evaluations(20_000).seed(3).run()?;
//! assert!(p.error(r.objective) < 1e-8);
//! # Ok::<(), swarm_opt::Error>(())
//! ```

use crate::{Error, Problem};
use core::f64::consts::{E, PI};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The largest dimension of a [`SuiteProblem`] (its stack buffers).
pub const MAX_DIMENSION: usize = 128;

/// CEC's success threshold on the error `f − f*`.
pub const SUCCESS: f64 = 1e-8;

/// Schwefel 2.26's optimum per coordinate.
pub const SCHWEFEL_OPTIMUM: f64 = 420.968_746_359_982;

/// The CEC budget: `10 000 · dimension` evaluations.
#[must_use]
pub const fn budget(dimension: usize) -> usize {
    10_000 * dimension
}

/// The suite's functions (base forms, with `z` the transformed point).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum Function {
    /// `Σ z_i²` on `[-100, 100]^D`.
    Sphere,
    /// `Σ 10^{6 (i−1)/(D−1)} z_i²` (condition 1e6) on `[-100, 100]^D`.
    Ellipsoid,
    /// `Σ 100 (z_{i+1} − z_i²)² + (1 − z_i)²` on `[-30, 30]^D` (`c = 1`).
    Rosenbrock,
    /// `10 D + Σ (z_i² − 10 cos 2π z_i)` on `[-5.12, 5.12]^D`.
    Rastrigin,
    /// Schwefel 2.26, `418.9828872724338 D − Σ z_i sin √|z_i|` on `[-500, 500]^D`, mirrored
    /// (see the module docs).
    Schwefel,
    /// `−20 exp(−0.2 √(Σ z²/D)) − exp(Σ cos(2π z_i)/D) + 20 + e` on `[-32.768, 32.768]^D`.
    Ackley,
    /// `1 + Σ z_i²/4000 − Π cos(z_i/√i)` on `[-600, 600]^D`.
    Griewank,
    /// Levy, with `w_i = 1 + (z_i − 1)/4`: `sin²(π w_1) + Σ_{i<D} (w_i − 1)² (1 + 10 sin²(π w_i
    /// + 1)) + (w_D − 1)² (1 + sin²(2π w_D))` on `[-10, 10]^D` (`c = 1`).
    Levy,
    /// Zakharov `Σ z_i² + (Σ 0.5 i z_i)² + (Σ 0.5 i z_i)⁴` on `[-5, 10]^D`.
    Zakharov,
}

impl Function {
    /// All nine, in the order of the tables.
    pub const ALL: [Self; 9] = [
        Self::Sphere,
        Self::Ellipsoid,
        Self::Rosenbrock,
        Self::Rastrigin,
        Self::Schwefel,
        Self::Ackley,
        Self::Griewank,
        Self::Levy,
        Self::Zakharov,
    ];

    /// Lower-case name (`"sphere"`, `"ellipsoid"`, …), as in the exported JSON.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Ellipsoid => "ellipsoid",
            Self::Rosenbrock => "rosenbrock",
            Self::Rastrigin => "rastrigin",
            Self::Schwefel => "schwefel",
            Self::Ackley => "ackley",
            Self::Griewank => "griewank",
            Self::Levy => "levy",
            Self::Zakharov => "zakharov",
        }
    }

    /// The customary box `(lower, upper)`, the same for every variable.
    #[must_use]
    pub fn bounds(self) -> (f64, f64) {
        match self {
            Self::Sphere | Self::Ellipsoid => (-100.0, 100.0),
            Self::Rosenbrock => (-30.0, 30.0),
            Self::Rastrigin => (-5.12, 5.12),
            Self::Schwefel => (-500.0, 500.0),
            Self::Ackley => (-32.768, 32.768),
            Self::Griewank => (-600.0, 600.0),
            Self::Levy => (-10.0, 10.0),
            Self::Zakharov => (-5.0, 10.0),
        }
    }

    /// The base function's optimum coordinate `c` (added after the rotation).
    #[must_use]
    pub fn offset(self) -> f64 {
        match self {
            Self::Rosenbrock | Self::Levy => 1.0,
            _ => 0.0,
        }
    }

    fn index(self) -> u64 {
        Self::ALL.iter().position(|&f| f == self).unwrap_or(0) as u64
    }

    /// The base function at `z`.
    #[must_use]
    pub fn base(self, z: &[f64]) -> f64 {
        let n = z.len();
        match self {
            Self::Sphere => z.iter().map(|v| v * v).sum(),
            Self::Ellipsoid => z
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let e = if n > 1 {
                        6.0 * i as f64 / (n - 1) as f64
                    } else {
                        0.0
                    };
                    10f64.powf(e) * v * v
                })
                .sum(),
            Self::Rosenbrock => z
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum(),
            Self::Rastrigin => {
                10.0 * n as f64
                    + z.iter()
                        .map(|v| v * v - 10.0 * (2.0 * PI * v).cos())
                        .sum::<f64>()
            }
            Self::Schwefel => {
                418.982_887_272_433_8 * n as f64
                    - z.iter().map(|v| v * v.abs().sqrt().sin()).sum::<f64>()
            }
            Self::Ackley => {
                let s2 = z.iter().map(|v| v * v).sum::<f64>() / n as f64;
                let sc = z.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n as f64;
                -20.0 * (-0.2 * s2.sqrt()).exp() - sc.exp() + 20.0 + E
            }
            Self::Griewank => {
                let s = z.iter().map(|v| v * v).sum::<f64>() / 4000.0;
                let p: f64 = z
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v / ((i + 1) as f64).sqrt()).cos())
                    .product();
                1.0 + s - p
            }
            Self::Levy => {
                let w = |v: f64| 1.0 + (v - 1.0) / 4.0;
                let w1 = w(z[0]);
                let wn = w(z[n - 1]);
                let middle: f64 = z[..n - 1]
                    .iter()
                    .map(|&v| {
                        let wi = w(v);
                        (wi - 1.0).powi(2) * (1.0 + 10.0 * (PI * wi + 1.0).sin().powi(2))
                    })
                    .sum();
                (PI * w1).sin().powi(2)
                    + middle
                    + (wn - 1.0).powi(2) * (1.0 + (2.0 * PI * wn).sin().powi(2))
            }
            Self::Zakharov => {
                let s1: f64 = z.iter().map(|v| v * v).sum();
                let s2: f64 = z
                    .iter()
                    .enumerate()
                    .map(|(i, v)| 0.5 * (i + 1) as f64 * v)
                    .sum();
                s1 + s2 * s2 + s2.powi(4)
            }
        }
    }
}

impl core::fmt::Display for Function {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for Function {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| Error::UnknownFunction { name: s.to_owned() })
    }
}

/// One instance of the suite: a [`Function`] in `D` variables under a seeded shift and rotation
/// (module docs). Equal seeds give equal instances.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteProblem {
    function: Function,
    seed: u64,
    bounds: Vec<(f64, f64)>,
    shift: Vec<f64>,
    rotation: Vec<f64>,
    optimum: Vec<f64>,
    optimum_value: f64,
}

impl SuiteProblem {
    /// The instance of `function` in `dimension` variables drawn from `seed` (ChaCha8, stream
    /// `function index · 1000 + dimension`; first the shift, then the matrix).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for a dimension of 0, 1 (Rosenbrock and Levy need two) or
    /// above [`MAX_DIMENSION`].
    pub fn new(function: Function, dimension: usize, seed: u64) -> Result<Self, Error> {
        if !(2..=MAX_DIMENSION).contains(&dimension) {
            return Err(Error::ParameterOutOfRange {
                name: "dimension",
                value: dimension as f64,
                range: "[2, 128]",
            });
        }
        let n = dimension;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(function.index() * 1000 + n as u64);
        let (lo, hi) = function.bounds();
        let mut rotation = vec![0.0; n * n];
        let (shift, optimum) = if function == Function::Schwefel {
            for i in 0..n {
                rotation[i * n + i] = if rng.random::<bool>() { 1.0 } else { -1.0 };
            }
            let optimum = (0..n)
                .map(|i| rotation[i * n + i] * SCHWEFEL_OPTIMUM)
                .collect();
            (vec![0.0; n], optimum)
        } else {
            let shift: Vec<f64> = (0..n)
                .map(|_| lo + (hi - lo) * (0.1 + 0.8 * rng.random::<f64>()))
                .collect();
            crate::cmaes::fill_standard_normal(&mut rng, &mut rotation);
            // Modified Gram–Schmidt on the rows.
            for i in 0..n {
                for k in 0..i {
                    let dot: f64 = (0..n)
                        .map(|j| rotation[i * n + j] * rotation[k * n + j])
                        .sum();
                    for j in 0..n {
                        rotation[i * n + j] -= dot * rotation[k * n + j];
                    }
                }
                let norm = (0..n)
                    .map(|j| rotation[i * n + j].powi(2))
                    .sum::<f64>()
                    .sqrt();
                for j in 0..n {
                    rotation[i * n + j] /= norm;
                }
            }
            (shift.clone(), shift)
        };
        let mut p = Self {
            function,
            seed,
            bounds: vec![(lo, hi); n],
            shift,
            rotation,
            optimum,
            optimum_value: 0.0,
        };
        p.optimum_value = p.objective(&p.optimum.clone());
        Ok(p)
    }

    /// The suite: every function at `dimension`, each drawn from `seed`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn all(dimension: usize, seed: u64) -> Result<Vec<Self>, Error> {
        Function::ALL
            .into_iter()
            .map(|f| Self::new(f, dimension, seed))
            .collect()
    }

    /// The function.
    #[must_use]
    pub fn function(&self) -> Function {
        self.function
    }

    /// The instance seed.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The shift `o` (zeros for Schwefel).
    #[must_use]
    pub fn shift(&self) -> &[f64] {
        &self.shift
    }

    /// The orthogonal matrix `R`, row-major `D × D` (diagonal ±1 for Schwefel).
    #[must_use]
    pub fn rotation(&self) -> &[f64] {
        &self.rotation
    }

    /// The optimum `x*`.
    #[must_use]
    pub fn optimum(&self) -> &[f64] {
        &self.optimum
    }

    /// `f(x*)`: 0, except Schwefel's rounding (below 1e-11).
    #[must_use]
    pub fn optimum_value(&self) -> f64 {
        self.optimum_value
    }

    /// The error of an objective value, `f − f(x*)`, clamped at 0 (Schwefel's rounding can put
    /// a point a few 1e-13 below `f(x*)`).
    #[must_use]
    pub fn error(&self, objective: f64) -> f64 {
        (objective - self.optimum_value).max(0.0)
    }
}

impl Problem for SuiteProblem {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let n = x.len();
        let mut d = [0.0; MAX_DIMENSION];
        for ((d, x), o) in d.iter_mut().zip(x).zip(&self.shift) {
            *d = x - o;
        }
        let mut z = [0.0; MAX_DIMENSION];
        let c = self.function.offset();
        for (i, z) in z[..n].iter_mut().enumerate() {
            let row = &self.rotation[i * n..(i + 1) * n];
            *z = row.iter().zip(&d[..n]).map(|(r, v)| r * v).sum::<f64>() + c;
        }
        self.function.base(&z[..n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn optimum_is_zero_and_inside_the_box() {
        for d in [2, 10, 30] {
            for p in SuiteProblem::all(d, 7).unwrap() {
                assert!(
                    p.optimum_value().abs() < 1e-11 * d as f64,
                    "{} {}",
                    p.function(),
                    p.optimum_value()
                );
                for (x, (lo, hi)) in p.optimum().iter().zip(p.bounds()) {
                    assert!(x > lo && x < hi);
                }
                // Away from the optimum the function is larger.
                let mut x = p.optimum().to_vec();
                x[0] += 0.01 * (p.bounds()[0].1 - p.bounds()[0].0);
                x[0] = x[0].min(p.bounds()[0].1);
                assert!(
                    p.objective(&x) > p.optimum_value() + 1e-6,
                    "{}",
                    p.function()
                );
            }
        }
    }

    #[test]
    fn rotations_are_orthogonal_and_seeded() {
        let p = SuiteProblem::new(Function::Rastrigin, 10, 3).unwrap();
        let r = p.rotation();
        for i in 0..10 {
            for k in 0..10 {
                let dot: f64 = (0..10).map(|j| r[i * 10 + j] * r[k * 10 + j]).sum();
                assert_relative_eq!(dot, if i == k { 1.0 } else { 0.0 }, epsilon = 1e-12);
            }
        }
        assert_eq!(p, SuiteProblem::new(Function::Rastrigin, 10, 3).unwrap());
        assert_ne!(p, SuiteProblem::new(Function::Rastrigin, 10, 4).unwrap());
        assert_ne!(
            p.rotation(),
            SuiteProblem::new(Function::Ackley, 10, 3)
                .unwrap()
                .rotation()
        );
    }

    #[test]
    fn base_functions_by_hand() {
        // Levy at z = 1: 0; Zakharov at (1, 1): 2 + 1.5² + 1.5⁴.
        assert_relative_eq!(Function::Levy.base(&[1.0; 4]), 0.0, epsilon = 1e-15);
        assert_relative_eq!(
            Function::Zakharov.base(&[1.0, 1.0]),
            2.0 + 2.25 + 5.0625,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            Function::Ellipsoid.base(&[0.0, 0.0, 1.0]),
            1e6,
            max_relative = 1e-12
        );
        assert!(Function::Schwefel.base(&[SCHWEFEL_OPTIMUM; 3]).abs() < 1e-10);
    }

    #[test]
    fn bad_dimension_and_name_are_errors() {
        assert!(matches!(
            SuiteProblem::new(Function::Sphere, 1, 0),
            Err(Error::ParameterOutOfRange { .. })
        ));
        assert!(SuiteProblem::new(Function::Sphere, 129, 0).is_err());
        assert!(matches!(
            "nope".parse::<Function>(),
            Err(Error::UnknownFunction { .. })
        ));
        assert_eq!("levy".parse::<Function>().unwrap(), Function::Levy);
    }
}
