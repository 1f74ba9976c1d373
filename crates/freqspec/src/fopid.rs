//! Frequency responses of the fractional-order PID and of Oustaloup's approximation of s^α.
//!
//! The types are [`controllers::FractionalPid`] (C(s) = (Kp + Ki s^(−λ) + Kd s^μ)/(Tf s + 1),
//! the PIλDμ of Podlubny, IEEE TAC 44(1), 208–214, 1999, tuned by the flat-phase specification of
//! Monje et al., Control Eng. Pract. 16(7), 798–812, 2008) and [`controllers::Oustaloup`]
//! (Oustaloup et al., IEEE TCAS-I 47(1), 25–39, 2000), re-exported by this crate.
//!
//! # Exact response
//! (jω)^α = ω^α e^{jαπ/2} on the principal branch, so
//! C(jω) = (Kp + Ki ω^(−λ) e^{−jλπ/2} + Kd ω^μ e^{jμπ/2}) / (1 + jTfω): no approximation, so the
//! loop FOPID × 1/s² goes through the general analysis ([`crate::LoopSpec::evaluate`]) and specs
//! (a)–(e) and the flat-phase cost (24) apply unchanged.
//!
//! # Continuous phase, analytically
//! Write the numerator as N(ω) = a(ω) + j b(ω). Its imaginary part
//! b = Kd ω^μ sin(μπ/2) − Ki ω^(−λ) sin(λπ/2) is strictly increasing in ω for 0 < λ, μ < 2
//! (when Ki, Kd > 0), so N crosses the real axis exactly once, at
//! ω₀ = (Ki sin(λπ/2) / (Kd sin(μπ/2)))^(1/(λ+μ)). If a(ω₀) ≥ 0 it crosses the positive real axis
//! and arg N = atan2(b, a) is continuous; if a(ω₀) < 0 (possible when λ + μ > 2) it crosses the
//! negative real axis and the continuous phase is atan2(−b, −a) − π. (With Ki = 0 or Kd = 0, b
//! keeps one sign and atan2 is continuous.) Anchored at low frequency, the phase starts at −λπ/2
//! (Ki > 0) as the integer PID's −π/2 does, and the filter adds −atan(Tf ω). The convention is the
//! crate's ([`FrequencyResponse::phase`]); the tests check it against the numerical continuation.
//!
//! # Stability by the Nyquist criterion
//! The FOPID loop is not rational, so Routh–Hurwitz does not apply; its response is analytic in
//! the open right half plane (principal branch) with a pole of order λ (+ 2 for 1/s²) at the
//! origin, and `Series<FractionalPid, DoubleIntegrator>` (also with a [`crate::TransferFunction`]
//! or a [`crate::DelayedPlant`]) is checked by the Nyquist criterion ([`crate::nyquist()`]) on the
//! spec's grid. When the criterion cannot decide on that grid the result is
//! [`Stability::Unknown`], which by the crate's one rule ([`Stability::constraint_margin`])
//! violates the stability constraint. Specs (a)–(e) and the cost are computed as for any loop.

use crate::response::FrequencyResponse;
#[cfg(doc)]
use crate::response::{DoubleIntegrator, Series, Stability};
use controllers::{FractionalPid, Oustaloup};
use core::f64::consts::{FRAC_PI_2, PI};
use num_complex::Complex64;

/// (cos(απ/2), sin(απ/2)), exact at α = 1 (so that λ = μ = 1 reproduces the PID's bits).
#[inline]
fn unit(alpha: f64) -> (f64, f64) {
    if (alpha - 1.0).abs() < f64::MIN_POSITIVE {
        (0.0, 1.0)
    } else {
        let x = alpha * FRAC_PI_2;
        (x.cos(), x.sin())
    }
}

/// The numerator N(jω) = Kp + Ki (jω)^(−λ) + Kd (jω)^μ as (re, im).
#[inline]
fn numerator(c: &FractionalPid, omega: f64) -> (f64, f64) {
    let (cl, sl) = unit(c.lambda());
    let (cm, sm) = unit(c.mu());
    let i = if c.ki() > 0.0 {
        c.ki() * omega.powf(-c.lambda())
    } else {
        0.0
    };
    let d = if c.kd() > 0.0 {
        c.kd() * omega.powf(c.mu())
    } else {
        0.0
    };
    (c.kp() + i * cl + d * cm, d * sm - i * sl)
}

/// Whether the numerator crosses the real axis on its negative side (see the module docs).
#[inline]
fn crosses_negative_axis(c: &FractionalPid) -> bool {
    if !(c.ki() > 0.0 && c.kd() > 0.0) {
        return false;
    }
    let (_, sl) = unit(c.lambda());
    let (_, sm) = unit(c.mu());
    let omega0 = (c.ki() * sl / (c.kd() * sm)).powf(1.0 / (c.lambda() + c.mu()));
    numerator(c, omega0).0 < 0.0
}

impl FrequencyResponse for FractionalPid {
    /// The exact C(jω) (module docs).
    ///
    /// # Example
    /// ```
    /// use freqspec::{FractionalPid, FrequencyResponse};
    /// // A half-order integrator: (jω)^(−1/2) = ω^(−1/2) e^{−jπ/4}.
    /// let c = FractionalPid::new(0.0, 1.0, 0.0, 0.5, 1.0, 0.0)?;
    /// let h = c.response(4.0);
    /// assert!((h.norm() - 0.5).abs() < 1e-15);
    /// assert!((c.phase(4.0) + std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    /// # Ok::<(), freqspec::ControllerError>(())
    /// ```
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        let (re, im) = numerator(self, omega);
        Complex64::new(re, im) / Complex64::new(1.0, self.tf() * omega)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        let (re, im) = numerator(self, omega);
        let n = if crosses_negative_axis(self) {
            (-im).atan2(-re) - PI
        } else {
            im.atan2(re)
        };
        n - (self.tf() * omega).atan()
    }
}

impl FrequencyResponse for Oustaloup {
    /// K Π (jω + ω′ₖ)/(jω + ωₖ).
    ///
    /// # Example
    /// ```
    /// use freqspec::{FrequencyResponse, Oustaloup, OustaloupBand};
    /// let o = Oustaloup::new(0.5, OustaloupBand::FOMCON)?;
    /// // Mid-band it is (jω)^0.5 = e^{jπ/4} at ω = 1 to a few hundredths of a degree.
    /// assert!((o.phase(1.0).to_degrees() - 45.0).abs() < 0.05);
    /// assert!((o.magnitude(1.0) - 1.0).abs() < 1e-3);
    /// # Ok::<(), freqspec::ControllerError>(())
    /// ```
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        let s = Complex64::new(0.0, omega);
        self.zeros()
            .iter()
            .zip(self.poles())
            .fold(Complex64::new(self.gain(), 0.0), |h, (&z, &p)| {
                h * (s + z) / (s + p)
            })
    }
    /// Σ atan(ω/ω′ₖ) − atan(ω/ωₖ) (left-half-plane zeros and poles, K > 0).
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        self.zeros()
            .iter()
            .zip(self.poles())
            .map(|(&z, &p)| (omega / z).atan() - (omega / p).atan())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::response::{ClosedLoopStability, DoubleIntegrator, Series, Stability};
    use controllers::{OustaloupBand, ParallelPid};
    use proptest::prelude::*;

    struct Opaque<F: Fn(f64) -> Complex64>(F);
    impl<F: Fn(f64) -> Complex64> FrequencyResponse for Opaque<F> {
        fn response(&self, omega: f64) -> Complex64 {
            (self.0)(omega)
        }
    }

    #[test]
    fn response_at_chosen_frequencies_by_hand() {
        // Kp = 2, Ki = 3, λ = 0.5, Kd = 0.4, μ = 1.5, Tf = 0.1, at ω = 4:
        // ω^(−0.5) = 0.5, ω^1.5 = 8; e^{−jπ/4} = (1 − j)/√2, e^{j3π/4} = (−1 + j)/√2.
        // N = 2 + 1.5(1 − j)/√2 + 3.2(−1 + j)/√2 = 2 − 1.7/√2 + j 1.7/√2; C = N/(1 + 0.4j).
        let c = FractionalPid::new(2.0, 3.0, 0.4, 0.5, 1.5, 0.1).unwrap();
        let r = core::f64::consts::FRAC_1_SQRT_2;
        let n = Complex64::new(2.0 - 1.7 * r, 1.7 * r);
        let expected = n / Complex64::new(1.0, 0.4);
        let h = c.response(4.0);
        assert!(
            (h - expected).norm() < 1e-14 * expected.norm(),
            "{h} {expected}"
        );
        let phase = (1.7 * r).atan2(2.0 - 1.7 * r) - 0.4f64.atan();
        assert!((c.phase(4.0) - phase).abs() < 1e-14);
        // Kd only, μ = 0.5, Tf = 0.5 at ω = 16: 4 e^{jπ/4}/(1 + 8j).
        let c = FractionalPid::new(0.0, 0.0, 1.0, 1.0, 0.5, 0.5).unwrap();
        let expected = Complex64::from_polar(4.0, PI / 4.0) / Complex64::new(1.0, 8.0);
        assert!((c.response(16.0) - expected).norm() < 1e-14 * expected.norm());
        assert!((c.phase(16.0) - (PI / 4.0 - 8f64.atan())).abs() < 1e-14);
        // Ki only, λ = 1.5, at ω = 0.25: 8 e^{−j3π/4}; continuous phase −135°, not +225°.
        let c = FractionalPid::new(0.0, 1.0, 0.0, 1.5, 1.0, 0.0).unwrap();
        let expected = Complex64::from_polar(8.0, -0.75 * PI);
        assert!((c.response(0.25) - expected).norm() < 1e-14 * 8.0);
        assert!((c.phase(0.25) + 0.75 * PI).abs() < 1e-14);
    }

    #[test]
    fn lambda_mu_one_is_the_pid() {
        for p in [
            controllers::angel_viola_2018(),
            controllers::ROBUST_PID_EQ32.to_parallel(),
            ParallelPid::new(3.0, 20.0, 0.0, 0.0).unwrap(),
        ] {
            let f = FractionalPid::from(p);
            for w in [1e-3, 0.1, 1.0, 10.0, 76.5, 350.0, 1e4] {
                let (a, b) = (f.response(w), p.response(w));
                assert!((a - b).norm() <= 1e-15 * b.norm(), "{w}: {a} {b}");
                assert!((f.phase(w) - p.phase(w)).abs() <= 1e-15 * p.phase(w).abs().max(1.0));
            }
        }
    }

    #[test]
    fn integer_orders_get_the_pid_verdict_by_nyquist() {
        let f = FractionalPid::from(controllers::ROBUST_PID_EQ32.to_parallel());
        let l = Series::new(f, DoubleIntegrator);
        assert!(l.closed_loop_stability().is_stable());
        let r = crate::LoopSpec::paper().evaluate(&l).unwrap();
        assert!(r.stability.is_stable());
        // Eq. 32 as a FOPID with λ = μ = 1 meets the paper's specs, as the PID does.
        assert!(r.feasible());
        // The PID's Routh verdict agrees on stable and unstable gains (λ = μ = 1).
        for (kp, ki, kd, tf) in [
            (1853.4, 1.72619, 76.54542, 0.00413),
            (583.42, 3012.1, 40.5073, 0.0069),
            (10.0, 1000.0, 1.0, 0.01),
            (100.0, 10.0, 0.5, 0.01),
        ] {
            let p = ParallelPid::new(kp, ki, kd, tf).unwrap();
            let fo = Series::new(FractionalPid::from(p), DoubleIntegrator);
            let routh = Series::new(p, DoubleIntegrator).closed_loop_stability();
            assert_eq!(
                fo.closed_loop_stability().is_stable(),
                routh.is_stable(),
                "{kp} {ki} {kd} {tf}"
            );
            assert_ne!(fo.closed_loop_stability(), Stability::Unknown);
        }
        // Every other spec is the PID's, through the general analysis.
        let pid = crate::LoopSpec::paper()
            .evaluate(&Series::new(controllers::ROBUST_PID_EQ32, DoubleIntegrator))
            .unwrap();
        assert!((r.cost - pid.cost).abs() <= 1e-9 * pid.cost);
        assert!((r.phase_margin_deg - pid.phase_margin_deg).abs() < 1e-9);
        assert!((r.t_max_db - pid.t_max_db).abs() < 1e-9);
        assert!((r.s_max_db - pid.s_max_db).abs() < 1e-9);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The analytic phase equals the numerical continuation from low frequency, including
        /// λ + μ > 2 with small Kp, where the numerator crosses the negative real axis.
        #[test]
        fn analytic_phase_is_the_continuous_phase(
            kp in prop_oneof![Just(0.0), 0.01..100.0f64],
            ki in prop_oneof![Just(0.0), 0.1..100.0f64],
            kd in 0.0..10.0f64,
            lambda in 0.05..1.95f64,
            mu in 0.05..1.95f64,
            tf in 0.0001..0.1f64,
            w in 0.01..1e4f64,
        ) {
            prop_assume!(kp + ki + kd > 0.0);
            let c = FractionalPid::new(kp, ki, kd, lambda, mu, tf).unwrap();
            let numerical = Opaque(|w| c.response(w)).phase(w);
            prop_assert!((c.phase(w) - numerical).abs() < 1e-6, "{} vs {}", c.phase(w), numerical);
        }
    }

    #[test]
    fn negative_axis_crossing_is_unwrapped() {
        // λ = μ = 1.8, Kp = 0: the numerator's path goes through −π (below −180°).
        let c = FractionalPid::new(0.0, 1.0, 1.0, 1.8, 1.8, 0.001).unwrap();
        assert!(crosses_negative_axis(&c));
        assert!((c.phase(1e-3) + 0.9 * PI + 1e-6f64.atan()).abs() < 1e-9);
        assert!(c.phase(1.0) < -PI + 1e-9);
        assert!((c.phase(1e2) - (0.9 * PI - 2.0 * PI - 0.1f64.atan())).abs() < 1e-6);
        let numerical = Opaque(|w| c.response(w)).phase(1e2);
        assert!((c.phase(1e2) - numerical).abs() < 1e-9);
    }

    /// Max |dB| and |degrees| of H(jω)/(jω)^α over [lo, hi] (400 log-spaced points).
    fn worst(o: &Oustaloup, lo: f64, hi: f64) -> (f64, f64) {
        let (mut db, mut deg) = (0.0f64, 0.0f64);
        for i in 0..=400 {
            let w = lo * (hi / lo).powf(f64::from(i) / 400.0);
            db = db.max((20.0 * (o.magnitude(w) / w.powf(o.alpha())).log10()).abs());
            deg = deg.max((o.phase(w) - o.alpha() * FRAC_PI_2).to_degrees().abs());
            // The continuous phase is the argument of the response.
            let h = o.response(w);
            assert!((h.arg() - o.phase(w)).abs() < 1e-9);
            assert!((h.norm() - o.magnitude(w)).abs() < 1e-12 * h.norm());
        }
        (db, deg)
    }

    #[test]
    fn oustaloup_matches_the_fractional_power_inside_the_band() {
        // Measured (FOMCON's N = 5 over [1e-3, 1e3] and the Delta choice [1e-2, 1e4]), for
        // |α| ≤ 0.9: over [100 ωb, ωh/100] ≤ 0.008 dB and ≤ 0.57°; over [10 ωb, ωh/10]
        // ≤ 0.04 dB and ≤ 5.2° — the phase error there is the band edges'
        // ≈ |α|·atan(1/10) (5.1° at |α| = 0.9), which no order N removes.
        for band in [OustaloupBand::FOMCON, OustaloupBand::DELTA_1KHZ] {
            let (wb, wh) = (band.omega_b(), band.omega_h());
            for alpha in [-0.9, -0.5, -0.1, 0.1, 0.5, 0.9] {
                let o = Oustaloup::new(alpha, band).unwrap();
                let (db, deg) = worst(&o, 100.0 * wb, wh / 100.0);
                assert!(
                    db <= 0.008 && deg <= 0.57,
                    "{alpha} {band:?}: {db} dB {deg}°"
                );
                let (db, deg) = worst(&o, 10.0 * wb, wh / 10.0);
                let edge = alpha.abs() * 0.1f64.atan().to_degrees();
                assert!(
                    db <= 0.04 && deg <= 1.02 * edge,
                    "{alpha} {band:?}: {db} dB {deg}° (edge {edge}°)"
                );
            }
        }
        // The phase error grows towards the edges: at the edges themselves it is about α·45°.
        let o = Oustaloup::new(0.5, OustaloupBand::FOMCON).unwrap();
        assert!(o.phase(1e3).to_degrees() < 45.0 - 10.0);
    }
}
