//! Linear active disturbance rejection control (LADRC) with the bandwidth parameterisation.
//!
//! Z. Gao, "Scaling and bandwidth-parameterization based controller tuning", *Proc. American
//! Control Conference* 2003, 4989–4996. The paper (Pak, Kong & Ri 2023) names ADRC as future work
//! in its conclusion (issue 12).
//!
//! # The plant and the extended state observer (Gao 2003, §3)
//! A second-order plant `ÿ = f(y, ẏ, w, t) + b u` — with computed torque (eqs. 18–20 of Pak, Kong
//! & Ri 2023) each joint is `θ̈ = u` plus the model error, so b = 1 — is written with the total
//! disturbance `f` as an extended state x₃ = f:
//!
//! ```text
//! ẋ₁ = x₂,  ẋ₂ = x₃ + b₀ u,  ẋ₃ = ḟ,  y = x₁.
//! ```
//!
//! The third-order linear extended state observer (LESO, Gao 2003 eq. 13)
//!
//! ```text
//! ż₁ = z₂ + l₁ (y − z₁),   ż₂ = z₃ + b₀ u + l₂ (y − z₁),   ż₃ = l₃ (y − z₁)
//! ```
//!
//! has its three poles at −ωo with the bandwidth parameterisation (Gao 2003 eq. 17):
//! s³ + l₁s² + l₂s + l₃ = (s + ωo)³, i.e. **l₁ = 3ωo, l₂ = 3ωo², l₃ = ωo³**
//! ([`LinearAdrc::observer_gains`]).
//!
//! # The control law (Gao 2003 eqs. 10–11, 18)
//! The disturbance estimate is cancelled and the remaining double integrator is closed by a PD with
//! both poles at −ωc: s² + kd s + kp = (s + ωc)², **kp = ωc², kd = 2ωc**
//! ([`LinearAdrc::kp`], [`LinearAdrc::kd`]):
//!
//! ```text
//! u = (kp (r − z₁) − kd z₂ − z₃) / b₀            (the variant without reference derivatives)
//! ```
//!
//! This is the variant the workspace's frequency analysis uses: the reference enters only through
//! `kp r`. The discrete law of `ctc-control` can also feed the reference derivatives,
//! `u = (kp (r − z₁) + kd (ṙ − z₂) + r̈ − z₃)/b₀`, which changes only the prefilter below, not the
//! feedback path (so every loop spec is the same for both).
//!
//! # Equivalent two-degree-of-freedom form
//! Eliminating the observer (Laplace transform of the LESO and the law, as in G. Tian and Z. Gao,
//! "Frequency response analysis of active disturbance rejection based control system", *IEEE CCA*
//! 2007, 1595–1599) gives
//! `u = Cr(s) r − C(s) y` with the **feedback controller**
//!
//! ```text
//! C(s) = (n₂ s² + n₁ s + n₀) / (b₀ s (s² + d₁ s + d₀)),
//!   n₂ = 3ωc²ωo + 6ωcωo² + ωo³,  n₁ = 3ωc²ωo² + 2ωcωo³,  n₀ = ωc²ωo³,
//!   d₁ = 2ωc + 3ωo,              d₀ = ωc² + 6ωcωo + 3ωo²,
//! ```
//!
//! ([`LinearAdrc::feedback_numerator`], [`LinearAdrc::feedback_denominator`]) and the reference
//! path `Cr(s) = ωc² (s + ωo)³ / (b₀ s (s² + d₁ s + d₀))`, i.e. a prefilter F = Cr/C in front of a
//! unity-feedback loop. C(s) has an integrator: an ADRC is a filtered PID-like controller with one
//! more pole pair. With the plant b/s² the closed-loop characteristic polynomial is
//! s³(s² + d₁s + d₀) + (b/b₀)(n₂s² + n₁s + n₀), which for b = b₀ is exactly (s + ωc)²(s + ωo)³
//! (the separation principle), and the reference-to-output response is ωc²/(s + ωc)².
//! (Derived with sympy; `freqspec`'s tests check C(s) against a time-domain simulation of the
//! observer and the law.)
//!
//! # The rule
//! | parameter | admissible |
//! |---|---|
//! | ωc (controller bandwidth, rad/s) | finite, > 0 |
//! | ωo (observer bandwidth, rad/s) | finite, > 0 (Gao's rule of thumb: 3–10 ωc) |
//! | b₀ (high-frequency gain estimate; 1 inside an exact computed-torque loop) | finite, > 0 |

use crate::error::{Result, positive, serde_repr, tri};

/// Linear ADRC with the bandwidth parameterisation of Gao (ACC 2003): controller bandwidth ωc,
/// observer bandwidth ωo, input-gain estimate b₀ ([module docs](self)).
///
/// Deserialization validates too (`omega_c`, `omega_o`, `b0`; unknown fields are refused).
///
/// # Example
/// ```
/// use controllers::{ControllerError, LinearAdrc};
/// let a = LinearAdrc::new(40.0, 200.0, 1.0)?;
/// assert_eq!((a.kp(), a.kd()), (1600.0, 80.0));
/// assert_eq!(a.observer_gains(), [600.0, 120_000.0, 8.0e6]);
/// // The equivalent feedback controller's integrator and pole pair.
/// assert_eq!(a.feedback_denominator(), [1.0, 680.0, 1600.0 + 48_000.0 + 120_000.0, 0.0]);
/// let err = LinearAdrc::new(40.0, 0.0, 1.0).unwrap_err();
/// assert_eq!(err.parameter(), "omega_o");
/// # Ok::<(), ControllerError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "LinearAdrcRepr", into = "LinearAdrcRepr")
)]
pub struct LinearAdrc {
    omega_c: f64,
    omega_o: f64,
    b0: f64,
}

serde_repr!(LinearAdrc, LinearAdrcRepr, omega_c, omega_o, b0);

impl LinearAdrc {
    /// The ADRC with controller bandwidth `omega_c` (rad/s), observer bandwidth `omega_o`
    /// (rad/s) and input-gain estimate `b0`.
    ///
    /// # Errors
    /// [`ControllerError::InvalidParameter`](crate::ControllerError::InvalidParameter) naming
    /// `"omega_c"`, `"omega_o"` or `"b0"` unless it is finite and > 0.
    #[inline]
    pub const fn new(omega_c: f64, omega_o: f64, b0: f64) -> Result<Self> {
        let omega_c = tri!(positive("omega_c", omega_c));
        let omega_o = tri!(positive("omega_o", omega_o));
        let b0 = tri!(positive("b0", b0));
        Ok(Self {
            omega_c,
            omega_o,
            b0,
        })
    }

    /// Controller bandwidth ωc (rad/s).
    #[must_use]
    #[inline]
    pub const fn omega_c(&self) -> f64 {
        self.omega_c
    }
    /// Observer bandwidth ωo (rad/s).
    #[must_use]
    #[inline]
    pub const fn omega_o(&self) -> f64 {
        self.omega_o
    }
    /// Input-gain estimate b₀.
    #[must_use]
    #[inline]
    pub const fn b0(&self) -> f64 {
        self.b0
    }
    /// Proportional gain kp = ωc² (Gao 2003 eq. 18).
    #[must_use]
    #[inline]
    pub const fn kp(&self) -> f64 {
        self.omega_c * self.omega_c
    }
    /// Derivative gain kd = 2ωc (Gao 2003 eq. 18).
    #[must_use]
    #[inline]
    pub const fn kd(&self) -> f64 {
        2.0 * self.omega_c
    }
    /// The observer gains (l₁, l₂, l₃) = (3ωo, 3ωo², ωo³) (Gao 2003 eq. 17).
    #[must_use]
    #[inline]
    pub const fn observer_gains(&self) -> [f64; 3] {
        let w = self.omega_o;
        [3.0 * w, 3.0 * w * w, w * w * w]
    }

    /// The same ADRC with another b₀ (e.g. a plain ADRC without computed torque, b₀ = 1/M̂ᵢᵢ).
    ///
    /// # Errors
    /// As [`LinearAdrc::new`].
    #[inline]
    pub const fn with_b0(self, b0: f64) -> Result<Self> {
        Self::new(self.omega_c, self.omega_o, b0)
    }

    /// Numerator (n₂, n₁, n₀) of the equivalent feedback controller C(s), highest power first
    /// ([module docs](self#equivalent-two-degree-of-freedom-form)).
    #[must_use]
    pub const fn feedback_numerator(&self) -> [f64; 3] {
        let (c, o) = (self.omega_c, self.omega_o);
        [
            3.0 * c * c * o + 6.0 * c * o * o + o * o * o,
            3.0 * c * c * o * o + 2.0 * c * o * o * o,
            c * c * o * o * o,
        ]
    }

    /// Denominator of C(s) divided by b₀, highest power first: s (s² + d₁ s + d₀) =
    /// `[1, d₁, d₀, 0]` ([module docs](self#equivalent-two-degree-of-freedom-form)).
    #[must_use]
    pub const fn feedback_denominator(&self) -> [f64; 4] {
        let (c, o) = (self.omega_c, self.omega_o);
        [
            1.0,
            2.0 * c + 3.0 * o,
            c * c + 6.0 * c * o + 3.0 * o * o,
            0.0,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ControllerError;

    #[test]
    fn rejects_non_positive_and_non_finite_parameters() {
        for (wc, wo, b0, name) in [
            (0.0, 1.0, 1.0, "omega_c"),
            (-1.0, 1.0, 1.0, "omega_c"),
            (f64::NAN, 1.0, 1.0, "omega_c"),
            (1.0, f64::INFINITY, 1.0, "omega_o"),
            (1.0, -3.0, 1.0, "omega_o"),
            (1.0, 3.0, 0.0, "b0"),
        ] {
            let err = LinearAdrc::new(wc, wo, b0).unwrap_err();
            assert!(matches!(err, ControllerError::InvalidParameter { .. }));
            assert_eq!(err.parameter(), name);
        }
    }

    /// Polynomial product, highest power first.
    fn mul(a: &[f64], b: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                out[i + j] += x * y;
            }
        }
    }

    #[test]
    fn closed_loop_with_exact_b_is_the_bandwidth_polynomial() {
        // s³(s² + d₁s + d₀) + n₂s² + n₁s + n₀ = (s + ωc)²(s + ωo)³.
        for (wc, wo) in [(40.0, 200.0), (1.0, 1.0), (7.5, 90.0)] {
            let a = LinearAdrc::new(wc, wo, 2.5).unwrap();
            let (n, d) = (a.feedback_numerator(), a.feedback_denominator());
            let char = [1.0, d[1], d[2], n[0], n[1], n[2]];
            let mut c2 = [0.0; 3];
            mul(&[1.0, wc], &[1.0, wc], &mut c2);
            let mut o2 = [0.0; 3];
            mul(&[1.0, wo], &[1.0, wo], &mut o2);
            let mut o3 = [0.0; 4];
            mul(&o2, &[1.0, wo], &mut o3);
            let mut expected = [0.0; 6];
            mul(&c2, &o3, &mut expected);
            for (x, y) in char.iter().zip(&expected) {
                assert!((x - y).abs() <= 1e-12 * y.abs(), "{char:?} {expected:?}");
            }
        }
    }
}
