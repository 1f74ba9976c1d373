//! Frequency response of the linear ADRC through its equivalent two-degree-of-freedom form.
//!
//! The ADRC is [`controllers::LinearAdrc`] (Z. Gao, "Scaling and bandwidth-parameterization based
//! controller tuning", ACC 2003: third-order linear ESO with poles at −ωo, law
//! `u = (kp(r − z₁) − kd z₂ − z₃)/b₀`, kp = ωc², kd = 2ωc). Eliminating the observer, as in
//! G. Tian and Z. Gao, "Frequency response analysis of active disturbance rejection based control
//! system", IEEE CCA 2007, gives `u = Cr(s) r − C(s) y` with
//!
//! ```text
//! C(s)  = (n₂ s² + n₁ s + n₀) / (b₀ s (s² + d₁ s + d₀)),
//! Cr(s) = ωc² (s + ωo)³        / (b₀ s (s² + d₁ s + d₀)),
//! n₂ = 3ωc²ωo + 6ωcωo² + ωo³,  n₁ = 3ωc²ωo² + 2ωcωo³,  n₀ = ωc²ωo³,
//! d₁ = 2ωc + 3ωo,              d₀ = ωc² + 6ωcωo + 3ωo²
//! ```
//!
//! (the `controllers` module docs derive it). The loop that specs (a)–(e) and the flat-phase cost
//! (24) are about is the feedback path: `impl FrequencyResponse for LinearAdrc` is **C(s)**, and
//! the loop is `Series<LinearAdrc, DoubleIntegrator>`, L = C/s², exactly as for the PID (with
//! b₀ ≠ 1 the loop sees the mismatch b/b₀ = 1/b₀ of the exact computed-torque plant). The
//! reference path Cr is [`AdrcReferencePath`]; the prefilter F = Cr/C does not enter the loop.
//!
//! # Phase, analytically
//! Both quadratics have positive coefficients, so their roots are in the open left half-plane
//! and, at s = jω, their imaginary parts (n₁ω, d₁ω) are positive for ω > 0: each phase is the
//! continuous `atan2(·)` in (0, π). arg C(jω) = atan2(n₁ω, n₀ − n₂ω²) − π/2 − atan2(d₁ω, d₀ − ω²),
//! starting at −π/2 (the integrator) like the PID's.
//!
//! # Stability: Routh–Hurwitz
//! The loop is rational, so its closed-loop stability is decided exactly by the characteristic
//! polynomial s³(s² + d₁s + d₀) + (n₂s² + n₁s + n₀)/b₀ (degree 5; for b₀ = 1 it is
//! (s + ωc)²(s + ωo)³). By the Liénard–Chipart form of the Routh–Hurwitz criterion it is
//! Hurwitz iff every coefficient is > 0 and the Hurwitz determinants Δ₂ and Δ₄ are > 0; the
//! margin is min(Δ₂/(a₄a₃), Δ₄/(a₄a₃a₂a₁)), each determinant normalised by the product of its
//! diagonal (dimensionless, the analogue of the PID's Δ₃/(a₁a₂a₃)). The tests check the verdict
//! against the roots of the polynomial ([`crate::TransferFunction`]).

use crate::response::{
    ClosedLoopStability, DoubleIntegrator, FrequencyResponse, Series, Stability,
};
use controllers::LinearAdrc;
use core::f64::consts::FRAC_PI_2;
use num_complex::Complex64;

/// `a s² + b s + c` at s = jω.
#[inline]
fn quadratic([a, b, c]: [f64; 3], omega: f64) -> Complex64 {
    Complex64::new(c - a * omega * omega, b * omega)
}

impl FrequencyResponse for LinearAdrc {
    /// The equivalent feedback controller C(jω) (module docs).
    ///
    /// # Example
    /// ```
    /// use freqspec::{FrequencyResponse, LinearAdrc};
    /// let a = LinearAdrc::new(40.0, 200.0, 1.0)?;
    /// // At low frequency C is an integrator n₀/(b₀ d₀ s).
    /// let (n0, d0) = (a.feedback_numerator()[2], a.feedback_denominator()[2]);
    /// let w = 1e-3;
    /// assert!((a.magnitude(w) * w - n0 / d0).abs() < 1e-6 * n0 / d0);
    /// assert!((a.phase(w) + std::f64::consts::FRAC_PI_2).abs() < 1e-4);
    /// # Ok::<(), freqspec::ControllerError>(())
    /// ```
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        let [_, d1, d0, _] = self.feedback_denominator();
        let n = quadratic(self.feedback_numerator(), omega);
        let d = quadratic([1.0, d1, d0], omega) * Complex64::new(0.0, omega * self.b0());
        n / d
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        let [n2, n1, n0] = self.feedback_numerator();
        let [_, d1, d0, _] = self.feedback_denominator();
        (n1 * omega).atan2(n0 - n2 * omega * omega)
            - FRAC_PI_2
            - (d1 * omega).atan2(d0 - omega * omega)
    }
}

/// The reference path Cr(s) = ωc²(s + ωo)³/(b₀ s (s² + d₁s + d₀)) of the ADRC's two-degree-of-
/// freedom form (module docs), `u = Cr r − C y`.
///
/// # Example
/// ```
/// use freqspec::{AdrcReferencePath, FrequencyResponse, LinearAdrc};
/// let a = LinearAdrc::new(40.0, 200.0, 1.0)?;
/// // At low frequency Cr and C agree (the prefilter F = Cr/C → 1): no steady-state error.
/// let w = 1e-3;
/// let ratio = AdrcReferencePath(a).response(w) / a.response(w);
/// assert!((ratio.re - 1.0).abs() < 1e-6 && ratio.im.abs() < 1e-4);
/// # Ok::<(), freqspec::ControllerError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdrcReferencePath(pub LinearAdrc);

impl FrequencyResponse for AdrcReferencePath {
    fn response(&self, omega: f64) -> Complex64 {
        let a = &self.0;
        let [_, d1, d0, _] = a.feedback_denominator();
        let p = Complex64::new(a.omega_o(), omega);
        let n = p * p * p * a.kp();
        n / (quadratic([1.0, d1, d0], omega) * Complex64::new(0.0, omega * a.b0()))
    }
    fn phase(&self, omega: f64) -> f64 {
        let [_, d1, d0, _] = self.0.feedback_denominator();
        3.0 * (omega / self.0.omega_o()).atan() - FRAC_PI_2 - (d1 * omega).atan2(d0 - omega * omega)
    }
}

/// The closed-loop characteristic polynomial of C(s)/s², highest power first (module docs).
fn characteristic(a: &LinearAdrc) -> [f64; 6] {
    let [n2, n1, n0] = a.feedback_numerator();
    let [_, d1, d0, _] = a.feedback_denominator();
    let b = a.b0();
    [1.0, d1, d0, n2 / b, n1 / b, n0 / b]
}

/// The normalised Liénard–Chipart margin of a degree-5 polynomial (module docs): > 0 iff Hurwitz.
fn hurwitz_margin_5(p: &[f64; 6]) -> f64 {
    // NaN counts as non-positive.
    if p.iter().any(|&c| c.is_nan() || c <= 0.0) {
        return -1.0;
    }
    let [a5, a4, a3, a2, a1, a0] = *p;
    let delta2 = a4 * a3 - a5 * a2;
    // Δ₄ of the Hurwitz matrix [[a4, a2, a0, 0], [a5, a3, a1, 0], [0, a4, a2, a0], [0, a5, a3, a1]].
    let h = [
        [a4, a2, a0, 0.0],
        [a5, a3, a1, 0.0],
        [0.0, a4, a2, a0],
        [0.0, a5, a3, a1],
    ];
    let delta4 = det4(&h);
    (delta2 / (a4 * a3)).min(delta4 / (a4 * a3 * a2 * a1))
}

/// Determinant of a 4×4 matrix by cofactor expansion along the first row.
fn det4(m: &[[f64; 4]; 4]) -> f64 {
    let det3 = |skip: usize| {
        let c: [usize; 3] = match skip {
            0 => [1, 2, 3],
            1 => [0, 2, 3],
            2 => [0, 1, 3],
            _ => [0, 1, 2],
        };
        let r = |i: usize, j: usize| m[i][c[j]];
        r(1, 0) * (r(2, 1) * r(3, 2) - r(2, 2) * r(3, 1))
            - r(1, 1) * (r(2, 0) * r(3, 2) - r(2, 2) * r(3, 0))
            + r(1, 2) * (r(2, 0) * r(3, 1) - r(2, 1) * r(3, 0))
    };
    m[0][0] * det3(0) - m[0][1] * det3(1) + m[0][2] * det3(2) - m[0][3] * det3(3)
}

impl ClosedLoopStability for Series<LinearAdrc, DoubleIntegrator> {
    /// Exact Routh–Hurwitz (Liénard–Chipart) test of the degree-5 characteristic polynomial
    /// (module docs).
    fn closed_loop_stability(&self) -> Stability {
        Stability::from_margin(hurwitz_margin_5(&characteristic(&self.first)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TransferFunction;
    use core::f64::consts::PI;

    /// C(s) as a general transfer function, from the same coefficients.
    fn as_tf(a: &LinearAdrc) -> TransferFunction {
        let d = a.feedback_denominator().map(|c| c * a.b0());
        TransferFunction::new(&a.feedback_numerator(), &d).unwrap()
    }

    #[test]
    fn response_and_phase_match_the_general_transfer_function() {
        for (wc, wo, b0) in [(40.0, 200.0, 1.0), (5.0, 5.0, 0.3), (80.0, 1500.0, 2.0)] {
            let a = LinearAdrc::new(wc, wo, b0).unwrap();
            let tf = as_tf(&a);
            for i in 0..=120 {
                let w = 10f64.powf(-3.0 + 7.0 * f64::from(i) / 120.0);
                let (h, g) = (a.response(w), tf.response(w));
                assert!((h - g).norm() <= 1e-12 * g.norm(), "{w}: {h} {g}");
                assert!((a.phase(w) - tf.phase(w)).abs() < 1e-9, "{w}");
                assert!(
                    (a.response(w).arg() - a.phase(w)).rem_euclid(2.0 * PI) < 1e-9
                        || (a.response(w).arg() - a.phase(w)).rem_euclid(2.0 * PI)
                            > 2.0 * PI - 1e-9
                );
            }
        }
    }

    #[test]
    fn routh_verdict_agrees_with_the_roots() {
        // b₀ = 1 is (s + ωc)²(s + ωo)³: stable. A small b₀ (loop gain 1/b₀ too high) destabilises.
        let mut stable = 0;
        let mut unstable = 0;
        for wc in [1.0, 10.0, 50.0, 200.0] {
            for ratio in [1.0, 3.0, 10.0] {
                for b0 in [0.01, 0.1, 0.3, 0.5, 1.0, 3.0, 100.0] {
                    let a = LinearAdrc::new(wc, ratio * wc, b0).unwrap();
                    let routh = Series::new(a, DoubleIntegrator).closed_loop_stability();
                    let loop_tf = as_tf(&a)
                        .series(&TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap())
                        .unwrap();
                    let roots = loop_tf.closed_loop_stability();
                    assert_eq!(routh.is_stable(), roots.is_stable(), "{wc} {ratio} {b0}");
                    if routh.is_stable() {
                        stable += 1;
                    } else {
                        unstable += 1;
                    }
                    if (b0 - 1.0_f64).abs() < f64::EPSILON {
                        assert!(routh.is_stable());
                    }
                }
            }
        }
        assert!(stable > 0 && unstable > 0, "{stable} {unstable}");
    }

    /// The steady-state response u to the input `x = sin(ωt)` of the observer and law
    /// (module docs), integrated by RK4 at `h`, as a complex amplitude (u ≈ Im(A e^{jωt})).
    /// `into_y`: x is the measurement y (r = 0); else x is the reference r (y = 0).
    fn simulated(a: &LinearAdrc, omega: f64, into_y: bool) -> Complex64 {
        let [l1, l2, l3] = a.observer_gains();
        let (kp, kd, b0) = (a.kp(), a.kd(), a.b0());
        let law = |z: [f64; 3], r: f64| (kp * (r - z[0]) - kd * z[1] - z[2]) / b0;
        let f = |t: f64, z: [f64; 3]| {
            let x = (omega * t).sin();
            let (y, r) = if into_y { (x, 0.0) } else { (0.0, x) };
            let u = law(z, r);
            let e = y - z[0];
            [z[1] + l1 * e, z[2] + b0 * u + l2 * e, l3 * e]
        };
        let period = 2.0 * PI / omega;
        // Settle (the slowest decaying mode of C is its pole pair, ≥ ωc), then project over
        // an integer number of periods (orthogonal to the integrator's constant offset).
        let settle = (40.0 / a.omega_c()).max(2.0 * period);
        let periods = 4.0;
        let steps_per_period = 4000.0;
        let h = period / steps_per_period;
        let n_settle = (settle / h).ceil() as usize;
        let n_measure = (periods * steps_per_period) as usize;
        let mut z = [0.0; 3];
        let mut t = 0.0;
        let (mut s, mut c) = (0.0, 0.0);
        for k in 0..n_settle + n_measure {
            if k >= n_settle {
                // The rectangle rule over whole periods integrates a sinusoid exactly.
                let r = if into_y { 0.0 } else { (omega * t).sin() };
                let u = law(z, r);
                s += u * (omega * t).sin();
                c += u * (omega * t).cos();
            }
            let add = |z: [f64; 3], k: [f64; 3], w: f64| core::array::from_fn(|i| z[i] + w * k[i]);
            let k1 = f(t, z);
            let k2 = f(t + h / 2.0, add(z, k1, h / 2.0));
            let k3 = f(t + h / 2.0, add(z, k2, h / 2.0));
            let k4 = f(t + h, add(z, k3, h));
            z = core::array::from_fn(|i| {
                z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            t += h;
        }
        let n = n_measure as f64;
        // u = |A| sin(ωt + φ) = Im(A e^{jωt}) with A = (2s/n) + j(2c/n).
        Complex64::new(2.0 * s / n, 2.0 * c / n)
    }

    #[test]
    fn two_degree_of_freedom_form_matches_a_time_domain_simulation_of_the_observer() {
        for (wc, wo, b0) in [(40.0, 200.0, 1.0), (20.0, 60.0, 0.5)] {
            let a = LinearAdrc::new(wc, wo, b0).unwrap();
            for omega in [3.0, 30.0, 150.0, 900.0] {
                // y = sin ωt, r = 0: u = −C y.
                let u = simulated(&a, omega, true);
                let c = -a.response(omega);
                assert!(
                    (u - c).norm() < 1e-6 * c.norm(),
                    "C {wc} {wo} {omega}: {u} vs {c}"
                );
                // r = sin ωt, y = 0: u = Cr r.
                let u = simulated(&a, omega, false);
                let cr = AdrcReferencePath(a).response(omega);
                assert!(
                    (u - cr).norm() < 1e-6 * cr.norm(),
                    "Cr {omega}: {u} vs {cr}"
                );
            }
        }
    }

    #[test]
    fn reference_path_phase_is_continuous() {
        let a = LinearAdrc::new(30.0, 300.0, 1.0).unwrap();
        let p = AdrcReferencePath(a);
        struct Opaque<F: Fn(f64) -> Complex64>(F);
        impl<F: Fn(f64) -> Complex64> FrequencyResponse for Opaque<F> {
            fn response(&self, omega: f64) -> Complex64 {
                (self.0)(omega)
            }
        }
        for w in [0.1, 30.0, 300.0, 5e3, 1e5] {
            let numerical = Opaque(|w| p.response(w)).phase(w);
            assert!((p.phase(w) - numerical).abs() < 1e-6, "{w}");
        }
    }
}
