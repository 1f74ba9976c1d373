//! Problems built without a new type: a closure ([`problem_fn`]) and integer variables on any
//! problem ([`Integral`]).

use crate::{Error, Problem, validate_problem};

/// The constraint function of a [`FnProblem`] without constraints.
pub type NoConstraints = fn(&[f64], &mut [f64]);

/// A problem made of closures ([`problem_fn`]).
#[derive(Clone)]
pub struct FnProblem<F, G = NoConstraints> {
    bounds: Vec<(f64, f64)>,
    objective: F,
    num_constraints: usize,
    constraints: G,
}

impl<F, G> core::fmt::Debug for FnProblem<F, G> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("FnProblem")
            .field("bounds", &self.bounds)
            .field("num_constraints", &self.num_constraints)
            .finish_non_exhaustive()
    }
}

/// A problem from its box and an objective closure (scipy's `minimize(fun, bounds=...)`);
/// constraints optional ([`FnProblem::with_constraints`]). The box is checked like any
/// problem's ([`validate_problem`]), here at once.
///
/// ```
/// use swarm_opt::{De, Runner, problem_fn};
/// let p = problem_fn(vec![(-5.0, 5.0); 2], |x| (x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2))?
///     .with_constraints(1, |x, g| g[0] = x[0] + x[1]); // x + y ≤ 0
/// let r = Runner::new(&p, De::default()).max_generations(200).seed(1).run()?;
/// assert!(r.feasible && (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] + 2.0).abs() < 1e-6);
/// assert!(problem_fn(vec![(1.0, 0.0)], |x| x[0]).is_err());
/// # Ok::<(), swarm_opt::Error>(())
/// ```
///
/// # Errors
/// As [`validate_problem`]: empty, non-finite or inverted bounds.
pub fn problem_fn<F: Fn(&[f64]) -> f64>(
    bounds: Vec<(f64, f64)>,
    objective: F,
) -> Result<FnProblem<F>, Error> {
    let p = FnProblem {
        bounds,
        objective,
        num_constraints: 0,
        constraints: (|_, _| {}) as NoConstraints,
    };
    validate_problem(&p)?;
    Ok(p)
}

impl<F: Fn(&[f64]) -> f64, G> FnProblem<F, G> {
    /// Adds `count` inequality constraints `g_k(x) ≤ 0`, written by `constraints(x, g)` into
    /// `g` (length `count`).
    #[must_use]
    pub fn with_constraints<G2: Fn(&[f64], &mut [f64])>(
        self,
        count: usize,
        constraints: G2,
    ) -> FnProblem<F, G2> {
        FnProblem {
            bounds: self.bounds,
            objective: self.objective,
            num_constraints: count,
            constraints,
        }
    }
}

impl<F: Fn(&[f64]) -> f64, G: Fn(&[f64], &mut [f64])> Problem for FnProblem<F, G> {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (self.objective)(x)
    }
    fn num_constraints(&self) -> usize {
        self.num_constraints
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        (self.constraints)(x, g);
    }
}

/// The largest dimension of an [`Integral`] problem (its stack buffer).
const INTEGRAL_MAX: usize = 128;

/// Integer variables on any problem, as scipy's `integrality`: the chosen variables are
/// rounded to the nearest integer before every evaluation, so the optimizers search a
/// continuous box but the problem only ever sees integers there.
///
/// Each integer variable's box `[lo, hi]` becomes `[⌈lo⌉ − 0.5, ⌊hi⌋ + 0.5]`, so that every
/// integer in it gets the same share of the box, and a rounded value is clamped to
/// `[⌈lo⌉, ⌊hi⌋]`; a box holding a single integer freezes the variable there. The point a
/// run reports is the unrounded one: [`Integral::round`] gives the point the problem saw.
/// Evaluation allocates nothing (a stack buffer, up to 128 variables).
///
/// ```
/// use swarm_opt::{Integral, Jde, Problem, Runner, benchmarks::Sphere, problem_fn};
/// // min (x − 2.4)² + (n − 2.6)² with n an integer: n = 3.
/// let p = problem_fn(vec![(-10.0, 10.0); 2], |x| (x[0] - 2.4).powi(2) + (x[1] - 2.6).powi(2))?;
/// let p = Integral::new(p, &[1])?;
/// let r = Runner::new(&p, Jde::default()).max_generations(100).seed(2).run()?;
/// let x = p.round(&r.x);
/// assert_eq!(x[1], 3.0);
/// assert!((x[0] - 2.4).abs() < 1e-6);
/// assert!(Integral::new(Sphere::new(2), &[2]).is_err()); // no variable 2
/// # Ok::<(), swarm_opt::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Integral<P> {
    inner: P,
    integer: Vec<bool>,
    bounds: Vec<(f64, f64)>,
    /// The rounded values' range per integer variable.
    limits: Vec<(f64, f64)>,
}

impl<P: Problem> Integral<P> {
    /// `inner` with the variables at `indices` integer.
    ///
    /// # Errors
    /// `inner`'s own box errors ([`validate_problem`]); [`Error::ParameterOutOfRange`] for an
    /// index ≥ the dimension, a dimension above 128, or an integer variable whose box holds no
    /// integer.
    pub fn new(inner: P, indices: &[usize]) -> Result<Self, Error> {
        validate_problem(&inner)?;
        let d = inner.dimension();
        if d > INTEGRAL_MAX {
            return Err(Error::ParameterOutOfRange {
                name: "dimension",
                value: d as f64,
                range: "[1, 128] for integer variables",
            });
        }
        let mut integer = vec![false; d];
        for &i in indices {
            if i >= d {
                return Err(Error::ParameterOutOfRange {
                    name: "integer variable index",
                    value: i as f64,
                    range: "[0, dimension)",
                });
            }
            integer[i] = true;
        }
        let mut bounds = inner.bounds().to_vec();
        let mut limits = bounds.clone();
        for (j, b) in bounds.iter_mut().enumerate() {
            if !integer[j] {
                continue;
            }
            let (lo, hi) = (b.0.ceil(), b.1.floor());
            if lo > hi {
                return Err(Error::ParameterOutOfRange {
                    name: "integer variable bounds",
                    value: b.0,
                    range: "a box holding an integer",
                });
            }
            limits[j] = (lo, hi);
            *b = if lo >= hi {
                (lo, hi)
            } else {
                (lo - 0.5, hi + 0.5)
            };
        }
        Ok(Self {
            inner,
            integer,
            bounds,
            limits,
        })
    }

    /// The point the problem sees for `x`: the integer variables rounded (and clamped to
    /// their integers), the others as they are.
    #[must_use]
    pub fn round(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        self.round_into(x, &mut y);
        y
    }

    /// The wrapped problem.
    #[must_use]
    pub fn inner(&self) -> &P {
        &self.inner
    }

    fn round_into(&self, x: &[f64], y: &mut [f64]) {
        for (j, (y, &x)) in y.iter_mut().zip(x).enumerate() {
            *y = if self.integer[j] {
                let (lo, hi) = self.limits[j];
                x.round().clamp(lo, hi)
            } else {
                x
            };
        }
    }
}

impl<P: Problem> Problem for Integral<P> {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let mut y = [0.0; INTEGRAL_MAX];
        self.round_into(x, &mut y[..x.len()]);
        self.inner.objective(&y[..x.len()])
    }
    fn num_constraints(&self) -> usize {
        self.inner.num_constraints()
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        let mut y = [0.0; INTEGRAL_MAX];
        self.round_into(x, &mut y[..x.len()]);
        self.inner.constraints(&y[..x.len()], g);
    }
    fn evaluate(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let mut y = [0.0; INTEGRAL_MAX];
        self.round_into(x, &mut y[..x.len()]);
        self.inner.evaluate(&y[..x.len()], g)
    }
}
