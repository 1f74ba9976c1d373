//! The frequency-response abstraction, series connection and the double-integrator plant.
//!
//! A linear time-invariant element is anything that maps a frequency ω (rad/s, ω > 0) to its
//! complex response H(jω): see [`FrequencyResponse`]. Loop analysis ([`crate::analysis`]) needs the
//! **continuous** (unwrapped) phase, not the atan2 value in (−π, π]; every element of this crate
//! supplies it analytically through [`FrequencyResponse::phase`].

use core::f64::consts::{FRAC_PI_2, PI};
use num_complex::Complex64;

/// Lowest frequency (rad/s) of the numerical phase continuation used by the default
/// [`FrequencyResponse::phase`].
pub const PHASE_ANCHOR_OMEGA: f64 = 1e-6;

/// A frequency response ω ↦ H(jω), ω in rad/s.
pub trait FrequencyResponse {
    /// The complex response H(jω) at `omega` rad/s.
    fn response(&self, omega: f64) -> Complex64;

    /// The continuous phase of H(jω) in radians.
    ///
    /// Convention (used by all elements of this crate): the phase is continuous in ω > 0 and, for a
    /// rational H = k·Π(s − zᵢ)/Π(s − pⱼ), equals arg k + Σ arg(jω − zᵢ) − Σ arg(jω − pⱼ), where
    /// arg k ∈ {0, −π}, a root at the origin contributes ±π/2, a left-half-plane root contributes
    /// 0 at ω = 0 and a right-half-plane root (or pair) contributes ±π at ω = 0 (a pair sums to
    /// 0). So 1/s³ has phase −3π/2, not +π/2.
    ///
    /// The default implementation continues `arg H(jω)` numerically from
    /// [`PHASE_ANCHOR_OMEGA`] (or `omega`, if lower), choosing at the anchor the branch closest to
    /// −n·π/2 with n the low-frequency slope of |H| in decades per decade, and then unwrapping along
    /// a logarithmic walk with step refinement. It costs hundreds of evaluations and assumes no
    /// pole or zero lies on the imaginary axis between the anchor and `omega`; override it when the
    /// phase is known in closed form.
    fn phase(&self, omega: f64) -> f64 {
        numerical_phase(|w| self.response(w), omega)
    }

    /// |H(jω)|. Override when a cheaper closed form exists.
    fn magnitude(&self, omega: f64) -> f64 {
        self.response(omega).norm()
    }
}

impl<T: FrequencyResponse + ?Sized> FrequencyResponse for &T {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        (**self).response(omega)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        (**self).phase(omega)
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        (**self).magnitude(omega)
    }
}

fn numerical_phase(h: impl Fn(f64) -> Complex64, omega: f64) -> f64 {
    let anchor = PHASE_ANCHOR_OMEGA.min(omega);
    let h0 = h(anchor);
    let h1 = h(anchor * 1.01);
    let slope = (h1.norm().ln() - h0.norm().ln()) / 1.01_f64.ln();
    let n = (-slope).round();
    let wrapped = h0.arg();
    let target = -n * FRAC_PI_2;
    let mut phase = wrapped + 2.0 * PI * ((target - wrapped) / (2.0 * PI)).round();
    if omega <= anchor {
        return phase;
    }
    let mut w = anchor;
    let mut prev = h0;
    let mut step = 10f64.powf(0.05);
    while w < omega {
        let next = (w * step).min(omega);
        let hn = h(next);
        let delta = (hn / prev).arg();
        if delta.abs() > PI / 8.0 && step > 1.0 + 1e-9 {
            step = step.sqrt();
            continue;
        }
        phase += delta;
        prev = hn;
        w = next;
        step = (step * step).min(10f64.powf(0.05));
    }
    phase
}

/// Continuous phase contribution arg(jω − r) of one root `r` under the convention of
/// [`FrequencyResponse::phase`].
#[inline]
pub(crate) fn root_phase(root: Complex64, omega: f64) -> f64 {
    let (a, b) = (root.re, root.im);
    let t = omega - b;
    if a < 0.0 {
        (t / -a).atan()
    } else if a > 0.0 {
        let base = -(t / a).atan();
        if b >= 0.0 { PI + base } else { -PI + base }
    } else if t > 0.0 {
        FRAC_PI_2
    } else if t < 0.0 {
        -FRAC_PI_2
    } else {
        0.0
    }
}

/// Whether the unity negative-feedback loop around a response is stable.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Stability {
    /// Verified stable; `margin` > 0 is a dimensionless distance to instability (see the
    /// implementing type).
    Stable {
        /// Dimensionless stability margin, > 0.
        margin: f64,
    },
    /// Verified unstable (or marginally stable); `margin` ≤ 0 measures how far.
    Unstable {
        /// Dimensionless stability margin, ≤ 0.
        margin: f64,
    },
    /// Not checked for this loop type.
    Unknown,
}

impl Stability {
    /// Classifies a margin: > 0 stable, otherwise unstable.
    #[must_use]
    pub fn from_margin(margin: f64) -> Self {
        if margin > 0.0 {
            Self::Stable { margin }
        } else {
            Self::Unstable { margin }
        }
    }

    /// The margin, if stability was checked.
    #[must_use]
    pub fn margin(&self) -> Option<f64> {
        match *self {
            Self::Stable { margin } | Self::Unstable { margin } => Some(margin),
            Self::Unknown => None,
        }
    }

    /// The signed margin of the closed-loop-stability constraint — **the** rule for what counts
    /// as stable, used by [`Stability::is_stable`], [`crate::SpecReport::feasible`] and the
    /// optimizer's values [`crate::SpecReport::write_constraint_values`] alike:
    /// * [`Stability::Stable`] with margin > 0: that margin (satisfied);
    /// * [`Stability::Unstable`], or a `Stable` whose margin is not > 0 (marginal stability):
    ///   min(margin, −[`f64::MIN_POSITIVE`]), strictly negative (violated);
    /// * [`Stability::Unknown`]: −[`f64::MIN_POSITIVE`] — not verified, so violated, by the least
    ///   amount, so that a Deb-style ranking among unverified loops is decided by the other
    ///   constraints.
    ///
    /// ```
    /// use freqspec::Stability;
    /// assert_eq!(Stability::Stable { margin: 0.25 }.constraint_margin(), 0.25);
    /// assert!(Stability::Unstable { margin: 0.0 }.constraint_margin() < 0.0);
    /// assert!(Stability::Unknown.constraint_margin() < 0.0);
    /// assert!(!Stability::Unknown.is_stable());
    /// ```
    #[must_use]
    pub fn constraint_margin(&self) -> f64 {
        match *self {
            Self::Stable { margin } if margin > 0.0 => margin,
            // `f64::min` returns the other operand for NaN, so a NaN margin is violated too.
            Self::Stable { margin } | Self::Unstable { margin } => margin.min(-f64::MIN_POSITIVE),
            Self::Unknown => -f64::MIN_POSITIVE,
        }
    }

    /// `true` only when stability was verified ([`Stability::constraint_margin`] > 0).
    #[must_use]
    pub fn is_stable(&self) -> bool {
        self.constraint_margin() > 0.0
    }
}

/// Closed-loop stability of the unity negative-feedback loop 1/(1 + L) around `self` = L.
///
/// A phase margin computed at a crossover is meaningful only when this loop is stable.
pub trait ClosedLoopStability {
    /// Checks the closed loop.
    fn closed_loop_stability(&self) -> Stability;

    /// Checks the closed loop with the analyses' frequency grid (used by loops checked by the
    /// Nyquist criterion, [`crate::nyquist()`]); the default ignores the grid.
    fn closed_loop_stability_on(&self, grid: &crate::FrequencyGrid) -> Stability {
        let _ = grid;
        self.closed_loop_stability()
    }

    /// Checks the closed loop given the samples of `self` that an analysis
    /// ([`crate::MarginWorkspace::analyze`]) has already taken on its grid: loops checked by the
    /// Nyquist criterion wind along those samples instead of evaluating the grid again
    /// (the same verdict as [`ClosedLoopStability::closed_loop_stability_on`] that grid). The
    /// default calls [`ClosedLoopStability::closed_loop_stability_on`] with the samples' grid
    /// ([`ClosedLoopStability::closed_loop_stability`] if there is none).
    fn closed_loop_stability_sampled(&self, samples: &mut crate::GridSamples) -> Stability {
        match samples.grid() {
            Some(grid) => self.closed_loop_stability_on(&grid),
            None => self.closed_loop_stability(),
        }
    }
}

/// Wraps a loop whose closed-loop stability this crate cannot check (any [`FrequencyResponse`]),
/// so that it can be given to [`crate::LoopSpec::evaluate`]: it reports [`Stability::Unknown`],
/// which violates the stability constraint (see [`Stability::constraint_margin`]), so such a
/// loop's report is never feasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unchecked<L>(pub L);

impl<L: FrequencyResponse> FrequencyResponse for Unchecked<L> {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        self.0.response(omega)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        self.0.phase(omega)
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        self.0.magnitude(omega)
    }
}

impl<L> ClosedLoopStability for Unchecked<L> {
    fn closed_loop_stability(&self) -> Stability {
        Stability::Unknown
    }
}

/// Series connection A·B (zero-cost: responses multiply, continuous phases add).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Series<A, B> {
    /// The first factor (e.g. the controller C).
    pub first: A,
    /// The second factor (e.g. the plant G).
    pub second: B,
}

impl<A, B> Series<A, B> {
    /// The series connection `first · second`.
    #[must_use]
    pub fn new(first: A, second: B) -> Self {
        Self { first, second }
    }
}

impl<A: FrequencyResponse, B: FrequencyResponse> FrequencyResponse for Series<A, B> {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        self.first.response(omega) * self.second.response(omega)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        self.first.phase(omega) + self.second.phase(omega)
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        self.first.magnitude(omega) * self.second.magnitude(omega)
    }
}

/// The double integrator G(s) = 1/s², the CTC-linearised joint θ̈ = u (paper eq. 20).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DoubleIntegrator;

impl FrequencyResponse for DoubleIntegrator {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        Complex64::new(-1.0 / (omega * omega), 0.0)
    }
    /// Constant −π (two poles at the origin).
    #[inline]
    fn phase(&self, _omega: f64) -> f64 {
        -PI
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        1.0 / (omega * omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    struct Opaque<F: Fn(f64) -> Complex64>(F);
    impl<F: Fn(f64) -> Complex64> FrequencyResponse for Opaque<F> {
        fn response(&self, omega: f64) -> Complex64 {
            (self.0)(omega)
        }
    }

    #[test]
    fn numerical_phase_unwraps_a_triple_integrator_with_lead() {
        // L = (s + 1)^2 / s^3 / (0.01 s + 1): phase −270° + 2 atan ω − atan 0.01ω.
        let l = Opaque(|w: f64| {
            let s = Complex64::new(0.0, w);
            (s + 1.0) * (s + 1.0) / (s * s * s * (0.01 * s + 1.0))
        });
        for w in [1e-3_f64, 0.5, 3.0, 40.0, 900.0] {
            let exact = -1.5 * PI + 2.0 * w.atan() - (0.01 * w).atan();
            assert_relative_eq!(l.phase(w), exact, epsilon = 1e-9);
        }
    }

    #[test]
    fn root_phase_branches() {
        // LHP real root: atan(ω/a)
        assert_relative_eq!(root_phase(Complex64::new(-2.0, 0.0), 2.0), PI / 4.0);
        // RHP real root at ω = 0 contributes π and tends to π/2
        assert_relative_eq!(root_phase(Complex64::new(1.0, 0.0), 0.0), PI);
        assert_relative_eq!(
            root_phase(Complex64::new(1.0, 0.0), 1e9),
            FRAC_PI_2,
            epsilon = 1e-8
        );
        // RHP pair sums to 0 at ω = 0
        let s =
            root_phase(Complex64::new(1.0, 2.0), 0.0) + root_phase(Complex64::new(1.0, -2.0), 0.0);
        assert_relative_eq!(s, 0.0, epsilon = 1e-12);
        // Origin
        assert_relative_eq!(root_phase(Complex64::new(0.0, 0.0), 3.0), FRAC_PI_2);
    }
}
