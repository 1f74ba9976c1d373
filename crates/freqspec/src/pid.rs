//! Frequency responses of the filtered PID of eqs. 22–23 in both forms (PAPER-NOTES points 8–9).
//!
//! The controller types are [`controllers::StandardPid`] (eq. 22, C(s) = Kp (1 + 1/(Ti s) +
//! Td s)/(Tf s + 1), Eq. 32's form) and [`controllers::ParallelPid`] (C(s) = (Kp + Ki/s +
//! Kd s)/(Tf s + 1), the form of ref. \[2\]'s gains), re-exported by this crate; they own the
//! validation (the one rule for P, PI, PD and PID) and eq. 23. This module gives them a
//! [`FrequencyResponse`] (continuous phase by one atan2), a rational [`TransferFunction`], and the
//! exact closed-loop stability test with the double integrator 1/s².

use crate::error::Result;
use crate::response::{
    ClosedLoopStability, DoubleIntegrator, FrequencyResponse, Series, Stability,
};
use crate::tf::TransferFunction;
use controllers::{ParallelPid, StandardPid};
use core::f64::consts::FRAC_PI_2;
use num_complex::Complex64;

impl TransferFunction {
    /// A filtered PID (either form) as the rational transfer function
    /// (Kd s² + Kp s + Ki)/(Tf s² + s) (allocates).
    ///
    /// # Errors
    /// None for a valid controller in practice; the [`TransferFunction::new`] checks apply.
    ///
    /// # Example
    /// ```
    /// use freqspec::{FrequencyResponse, ROBUST_PID_EQ32, TransferFunction};
    /// let tf = TransferFunction::from_pid(ROBUST_PID_EQ32)?;
    /// let w = 76.5;
    /// assert!((tf.response(w) - ROBUST_PID_EQ32.response(w)).norm() < 1e-9 * tf.response(w).norm());
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn from_pid(pid: impl Into<ParallelPid>) -> Result<Self> {
        let p = pid.into();
        TransferFunction::new(&[p.kd(), p.kp(), p.ki()], &[p.tf(), 1.0, 0.0])
    }
}

/// Continuous phase of (Kd s² + Kp s + Ki)/(s (Tf s + 1)) at s = jω with one atan2:
/// arg[(Ki − Kd ω² + j Kp ω)(1 − j Tf ω)] − π/2. The first factor's argument is in [0, π]
/// (its imaginary part is ≥ 0) and the second's in (−π/2, 0], so the product's argument lies in
/// (−π/2, π] and atan2 returns it without a wrap.
#[inline]
pub(crate) fn parallel_phase(kp: f64, ki: f64, kd: f64, tf: f64, omega: f64) -> f64 {
    let a = ki - kd * omega * omega;
    let b = kp * omega;
    let c = tf * omega;
    (b - a * c).atan2(a + b * c) - FRAC_PI_2
}

#[inline]
fn parallel_response(kp: f64, ki: f64, kd: f64, tf: f64, omega: f64) -> Complex64 {
    // jω (1 + jTf ω) written out: (−ω·Tf ω, ω), the general product's bits up to the sign of
    // a zero (it adds 0·1 and 0·Tf ω).
    (Complex64::new(ki - kd * omega * omega, kp * omega))
        / Complex64::new(-(omega * (tf * omega)), omega)
}

impl FrequencyResponse for ParallelPid {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        parallel_response(self.kp(), self.ki(), self.kd(), self.tf(), omega)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        parallel_phase(self.kp(), self.ki(), self.kd(), self.tf(), omega)
    }
}

impl FrequencyResponse for StandardPid {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        let s = Complex64::new(0.0, omega);
        // Ti = ∞ (no integral action) would give ∞·(0 + jω) = NaN + j∞.
        let integral = if self.ti().is_finite() {
            1.0 / (self.ti() * s)
        } else {
            Complex64::new(0.0, 0.0)
        };
        self.kp() * (1.0 + integral + self.td() * s) / (self.tf() * s + 1.0)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        let ki = self.kp() / self.ti();
        parallel_phase(self.kp(), ki, self.kp() * self.td(), self.tf(), omega)
    }
}

/// Normalised Hurwitz margin of a real polynomial of degree ≤ 4 (highest power first, leading
/// coefficient > 0): > 0 iff all roots are in the open left half plane.
///
/// Degree 3: 1 − a₃a₀/(a₂a₁); degree 4: Δ₃/(a₁a₂a₃) = 1 − a₄a₁/(a₃a₂) − a₃a₀/(a₁a₂) (Routh–Hurwitz;
/// Δ₃ > 0 with positive coefficients implies Δ₂ > 0). A non-positive coefficient gives −1.
pub(crate) fn hurwitz_margin(p: &[f64]) -> f64 {
    if p.iter().any(|&c| c <= 0.0) {
        return -1.0;
    }
    match p {
        [a3, a2, a1, a0] => 1.0 - a3 * a0 / (a2 * a1),
        [a4, a3, a2, a1, a0] => 1.0 - a4 * a1 / (a3 * a2) - a3 * a0 / (a1 * a2),
        _ => 1.0,
    }
}

/// Closed-loop characteristic polynomial of (Kp + Ki/s + Kd s)/(Tf s + 1) · 1/s², highest power
/// first, after cancelling the factor s when Ki = 0: Tf s⁴ + s³ + Kd s² + Kp s + Ki.
pub(crate) fn pid_double_integrator_margin(kp: f64, ki: f64, kd: f64, tf: f64) -> f64 {
    match (ki > 0.0, tf > 0.0) {
        (true, true) => hurwitz_margin(&[tf, 1.0, kd, kp, ki]),
        (true, false) => hurwitz_margin(&[1.0, kd, kp, ki]),
        (false, true) => hurwitz_margin(&[tf, 1.0, kd, kp]),
        (false, false) => hurwitz_margin(&[1.0, kd, kp]),
    }
}

impl ClosedLoopStability for Series<ParallelPid, DoubleIntegrator> {
    /// Exact Routh–Hurwitz test of Tf s⁴ + s³ + Kd s² + Kp s + Ki; the margin is the normalised
    /// Hurwitz determinant 1 − Tf Kp/Kd − Ki/(Kp Kd) (or its lower-degree analogue).
    fn closed_loop_stability(&self) -> Stability {
        let c = &self.first;
        Stability::from_margin(pid_double_integrator_margin(c.kp(), c.ki(), c.kd(), c.tf()))
    }
}

impl ClosedLoopStability for Series<StandardPid, DoubleIntegrator> {
    /// Exact Routh–Hurwitz test of Tf Ti s⁴ + Ti s³ + Kp Ti Td s² + Kp Ti s + Kp; the margin is
    /// 1 − Tf/Td − 1/(Kp Ti Td).
    fn closed_loop_stability(&self) -> Stability {
        Series::new(self.first.to_parallel(), DoubleIntegrator).closed_loop_stability()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn forms_agree_and_round_trip() {
        let s = controllers::ROBUST_PID_EQ32;
        assert_relative_eq!(s.tf(), 0.00413, epsilon = 1e-15);
        let p = s.to_parallel();
        let back = p.to_standard();
        assert_relative_eq!(back.ti(), s.ti(), max_relative = 1e-14);
        assert_relative_eq!(back.td(), s.td(), max_relative = 1e-14);
        for &w in &[0.01, 1.0, 76.6, 1e4] {
            let d = s.response(w) - p.response(w);
            assert!(d.norm() <= 1e-12 * s.response(w).norm());
            assert_relative_eq!(s.phase(w), p.phase(w), epsilon = 1e-12);
            // Against the transfer-function route (roots + per-root phases).
            let tf = TransferFunction::from_pid(s).unwrap();
            assert_relative_eq!(tf.phase(w), s.phase(w), epsilon = 1e-9);
            assert!((tf.response(w) - s.response(w)).norm() <= 1e-9 * s.response(w).norm());
        }
    }

    #[test]
    fn p_pi_and_pd_have_finite_responses() {
        // Ti = ∞ (PD): no pole at the origin, C(0) = Kp, and the two forms agree.
        let pd = StandardPid::new(10.0, f64::INFINITY, 0.1, 0.01).unwrap();
        let c = pd.response(1e-9);
        assert_relative_eq!(c.re, 10.0, max_relative = 1e-9);
        assert_relative_eq!(pd.phase(1e-9), 0.0, epsilon = 1e-9);
        for &w in &[0.1, 10.0, 1e3] {
            let d = pd.response(w) - pd.to_parallel().response(w);
            assert!(d.norm() <= 1e-12 * pd.response(w).norm());
            assert_relative_eq!(pd.phase(w), pd.to_parallel().phase(w), epsilon = 1e-12);
        }
        // PI with Tf = 0 (eq. 23 with Td = 0): C = Kp + Ki/s, a proper transfer function.
        let pi = StandardPid::with_eq23_filter(10.0, 2.0, 0.0).unwrap();
        let w = 3.0;
        let c = pi.response(w);
        assert_relative_eq!(c.re, 10.0, max_relative = 1e-15);
        assert_relative_eq!(c.im, -5.0 / 3.0, max_relative = 1e-15);
        assert_relative_eq!(pi.phase(w), (-5.0f64 / 30.0).atan(), epsilon = 1e-15);
        let tf = TransferFunction::from_pid(pi).unwrap();
        assert!((tf.response(w) - c).norm() <= 1e-12 * c.norm());
        // P: constant.
        let p = ParallelPid::new(4.0, 0.0, 0.0, 0.0).unwrap();
        assert_relative_eq!(p.response(7.0).re, 4.0, max_relative = 1e-15);
        assert_relative_eq!(p.phase(7.0), 0.0, epsilon = 1e-15);
    }

    #[test]
    fn routh_hurwitz_matches_roots() {
        // Compare the closed-form margin's sign with the closed-loop roots for several gains.
        let cases = [
            (1853.4, 1.72619, 76.54542, 0.00413),
            (583.42, 3012.1, 40.5073, 0.0069),
            (10.0, 1000.0, 1.0, 0.01), // Ki/(Kp Kd) = 100 > 1: unstable
            (100.0, 10.0, 0.5, 0.01),  // Tf Kp / Kd = 2 > 1: unstable
        ];
        for (kp, ki, kd, tf) in cases {
            let c = ParallelPid::new(kp, ki, kd, tf).unwrap();
            let rh = Series::new(c, DoubleIntegrator).closed_loop_stability();
            let l = TransferFunction::from_pid(c)
                .unwrap()
                .series(&TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap())
                .unwrap();
            assert_eq!(
                rh.is_stable(),
                l.closed_loop_stability().is_stable(),
                "{kp} {ki} {kd} {tf}"
            );
        }
    }
}
