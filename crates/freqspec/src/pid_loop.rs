//! The specialised fast path for the paper's loop: a filtered PID in series with the double
//! integrator, L(s) = (Kd s² + Kp s + Ki) / (s³ (Tf s + 1)) (eqs. 20, 22; PAPER-NOTES points 8–9).
//!
//! With x = ω², N(jω) = Ki − Kd x + j Kp ω and D(jω) = Tf x² − j ω³:
//! * |L|² = 1 ⇔ Tf² x⁴ + x³ − Kd² x² + (2 Ki Kd − Kp²) x − Ki² = 0 — all gain crossovers are the
//!   positive roots of this quartic (by Descartes' rule there is exactly one when Kp² ≥ 2 Ki Kd,
//!   i.e. Ti ≥ 2 Td, and one or three otherwise);
//! * φ(ω) = arg[(Ki − Kd x + j Kp ω)(1 − j Tf ω)] − 3π/2, one atan2, continuous;
//! * |T|² = A/B, |S|² = C/B with A = |N|², C = |D|², B = |N + D|² polynomials in x, so the
//!   critical points of |T| and |S| are the real roots of A′B − AB′ and C′B − CB′; Descartes'
//!   rule on the shifted polynomials certifies in O(n²) flops when there is none in the interval
//!   (then the supremum is the end value), otherwise the roots are isolated exactly;
//! * the cost (24) is a fixed 8-point Gauss–Legendre rule on as many equal panels as needed for
//!   every singularity of the integrand (ω = 0, ω = j/Tf and the controller zeros mapped to the ω
//!   plane) to lie outside the Bernstein ellipse of parameter 5 of each panel, so the quadrature
//!   error is of order 5⁻¹⁶ ≈ 7e-12 relative (worst seen over 3000 random gains in the default
//!   bounds: 3e-10 against a Simpson reference);
//! * closed-loop stability by Routh–Hurwitz on Tf s⁴ + s³ + Kd s² + Kp s + Ki (margin
//!   1 − Tf Kp/Kd − Ki/(Kp Kd)).
//!
//! The general path ([`LoopSpec::evaluate`]) on [`Series`]`<`[`ParallelPid`]`, `[`DoubleIntegrator`]`>`
//! gives the same report (tested over random gains).

use crate::analysis::{Crossing, Crossings, Peak};
use crate::error::{FreqSpecError, Result, positive};
use crate::pid::{parallel_phase, pid_double_integrator_margin};
use crate::poly::{
    MAX_DEGREE, bracketed_root_from, descartes_bound_above, descartes_bound_in_zero_to,
    falling_roots_in, horner_asc, real_roots_in, root_bound,
};
use crate::response::{ClosedLoopStability, FrequencyResponse, Stability};
#[cfg(doc)]
use crate::response::{DoubleIntegrator, Series};
use crate::spec::{LoopSpec, Measured, SpecReport};
use controllers::{ParallelPid, StandardPid};
use core::f64::consts::PI;
use num_complex::Complex64;

/// Points of the fast path's Gauss–Legendre rule.
pub(crate) const FAST_GL_POINTS: usize = 8;
/// Bernstein-ellipse parameter that every integrand singularity must exceed for each panel of the
/// fast flat-phase quadrature (n-point Gauss–Legendre: error ∝ ρ⁻²ⁿ).
const RHO_MIN: f64 = 5.0;
/// Upper limit on the number of quadrature panels of the fast path.
const MAX_PANELS: usize = 256;

/// L(s) = C(s)/s² with C a filtered PID, all of Kp, Ki, Kd, Tf > 0 — the loop of the paper,
/// evaluated in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ParallelPid", into = "ParallelPid")
)]
pub struct PidLoop {
    pid: ParallelPid,
}

impl PidLoop {
    /// The loop of a parallel-form PID with 1/s².
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless Kp, Ki, Kd, Tf are all finite and > 0.
    pub fn new(pid: &ParallelPid) -> Result<Self> {
        // The closed forms need integral action (q(0) = −Ki² < 0), derivative action and a filter.
        positive("kp", pid.kp())?;
        positive("ki", pid.ki())?;
        positive("kd", pid.kd())?;
        positive("tf", pid.tf())?;
        Ok(Self { pid: *pid })
    }

    /// The loop of a standard-form PID with 1/s².
    ///
    /// # Errors
    /// As [`PidLoop::new`] (Ti must be finite, Td and Tf > 0).
    pub fn from_standard(pid: &StandardPid) -> Result<Self> {
        Self::new(&pid.to_parallel())
    }

    /// The paper's parametrisation: standard form (Kp, Ti, Td) with Tf from eq. 23
    /// ([`StandardPid::with_eq23_filter`]).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidController`] for gains the controller rule refuses;
    /// [`FreqSpecError::InvalidParameter`] unless Kp, Ti, Td are finite and > 0.
    #[inline]
    pub fn from_standard_eq23(kp: f64, ti: f64, td: f64) -> Result<Self> {
        Self::from_standard(&StandardPid::with_eq23_filter(kp, ti, td)?)
    }

    /// The controller in parallel form.
    #[must_use]
    pub fn controller(&self) -> ParallelPid {
        self.pid
    }

    /// (Kp, Ki, Kd, Tf).
    #[inline]
    fn gains(&self) -> (f64, f64, f64, f64) {
        (self.pid.kp(), self.pid.ki(), self.pid.kd(), self.pid.tf())
    }

    /// The crossover quartic q(x), x = ω², lowest power first.
    #[inline]
    fn crossover_quartic(&self) -> [f64; 5] {
        let (kp, ki, kd, tf) = self.gains();
        [-ki * ki, 2.0 * ki * kd - kp * kp, -kd * kd, 1.0, tf * tf]
    }

    /// |N|², |D|², |N + D|² at x = ω², in the numerically stable factored form.
    #[inline]
    fn squares(&self, x: f64) -> (f64, f64, f64) {
        let (kp, ki, kd, tf) = self.gains();
        let re_n = ki - kd * x;
        let n2 = re_n * re_n + kp * kp * x;
        let re_d = tf * x * x;
        let d2 = re_d * re_d + x * x * x;
        let re = re_n + re_d;
        let im = kp - x; // (Kp ω − ω³)/ω
        let b = re * re + x * im * im;
        (n2, d2, b)
    }

    /// The positive roots x = ω² of the crossover quartic, increasing, written to `roots`;
    /// returns how many (at least one: q(0) = −Ki² < 0 and q(∞) = +∞).
    fn crossover_squares(&self, roots: &mut [f64; MAX_DEGREE]) -> usize {
        let q = self.crossover_quartic();
        let n = if q[1] <= 0.0 {
            // Exactly one positive root (Descartes); q(0) = −Ki² < 0.
            // Where the derivative (x ≈ Kd²) or the proportional term (x ≈ Kp) balances 1/s³.
            let guess = (self.pid.kd() * self.pid.kd()).max(self.pid.kp());
            let (mut lo, mut hi) = (0.0, guess);
            while horner_asc(&q, hi) <= 0.0 {
                lo = hi;
                hi *= 4.0;
            }
            roots[0] = bracketed_root_from(&q, lo, hi, guess);
            1
        } else {
            real_roots_in(&q, 0.0, root_bound(&q), roots)
        };
        // Keep the strictly positive ones (x = 0 is not a root since q(0) < 0).
        let mut m = 0;
        for i in 0..n {
            if roots[i] > 0.0 {
                roots[m] = roots[i];
                m += 1;
            }
        }
        m
    }

    /// All gain crossovers (exact roots of the quartic), by increasing frequency.
    #[must_use]
    pub fn gain_crossovers(&self) -> Crossings {
        let mut roots = [0.0; MAX_DEGREE];
        let n = self.crossover_squares(&mut roots);
        let mut out = Crossings::default();
        for &x in roots.iter().take(n) {
            let omega = x.sqrt();
            // At most 4 roots: inline, no allocation.
            out.push(Crossing {
                omega,
                magnitude: self.magnitude(omega),
                phase: self.phase(omega),
            });
        }
        out
    }

    /// sup over ω ≥ ωt of |T(jω)|² and its argmax.
    fn sup_t2(&self, omega_t: f64) -> (f64, f64) {
        let (kp, ki, kd, tf) = self.gains();
        let a = [ki * ki, kp * kp - 2.0 * ki * kd, kd * kd];
        let b = [
            ki * ki,
            kp * kp - 2.0 * kd * ki,
            kd * kd + 2.0 * tf * ki - 2.0 * kp,
            1.0 - 2.0 * tf * kd,
            tf * tf,
        ];
        let p = cross_derivative(&a, &b);
        let xt = omega_t * omega_t;
        let t2 = |x: f64| {
            let (n2, _, b2) = self.squares(x);
            n2 / b2
        };
        let mut best = (t2(xt), omega_t);
        if descartes_bound_above(&p, xt) > 0 {
            let mut roots = [0.0; MAX_DEGREE];
            let hi = root_bound(&p).max(xt);
            let n = falling_roots_in(&p, xt, hi, &mut roots);
            for &x in roots.iter().take(n) {
                let v = t2(x);
                if v > best.0 {
                    best = (v, x.sqrt());
                }
            }
        }
        best
    }

    /// sup over 0 ≤ ω ≤ ωs of |S(jω)|² and its argmax.
    fn sup_s2(&self, omega_s: f64) -> (f64, f64) {
        let (kp, ki, kd, tf) = self.gains();
        let c = [0.0, 0.0, 0.0, 1.0, tf * tf];
        let b = [
            ki * ki,
            kp * kp - 2.0 * kd * ki,
            kd * kd + 2.0 * tf * ki - 2.0 * kp,
            1.0 - 2.0 * tf * kd,
            tf * tf,
        ];
        let full = cross_derivative(&c, &b);
        // C has the factor x³, so C′B − CB′ = x² R(x) with R(0) = 3 Ki² > 0.
        let r = &full[2..];
        let xs = omega_s * omega_s;
        let s2 = |x: f64| {
            let (_, d2, b2) = self.squares(x);
            d2 / b2
        };
        let mut best = (s2(xs), omega_s);
        if descartes_bound_in_zero_to(r, xs) > 0 {
            let mut roots = [0.0; MAX_DEGREE];
            let n = falling_roots_in(r, 0.0, xs, &mut roots);
            for &x in roots.iter().take(n) {
                let v = s2(x);
                if v > best.0 {
                    best = (v, x.sqrt());
                }
            }
        }
        best
    }

    /// sup over ω ≥ ωt of |T(jω)| (exact critical points of |T|², see the module docs).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless ωt is finite and > 0.
    pub fn sup_complementary_sensitivity(&self, omega_t: f64) -> Result<Peak> {
        let (t2, omega) = self.sup_t2(positive("omega_t", omega_t)?);
        Ok(Peak {
            omega,
            magnitude: t2.sqrt(),
        })
    }

    /// sup over 0 ≤ ω ≤ ωs of |S(jω)| (exact critical points of |S|², see the module docs).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless ωs is finite and > 0.
    pub fn sup_sensitivity(&self, omega_s: f64) -> Result<Peak> {
        let (s2, omega) = self.sup_s2(positive("omega_s", omega_s)?);
        Ok(Peak {
            omega,
            magnitude: s2.sqrt(),
        })
    }

    /// The flat-phase cost (24) of `spec` (its band and target) centred on `gain_crossover`.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless `gain_crossover` is finite and > 0.
    pub fn flat_phase_cost(&self, spec: &LoopSpec, gain_crossover: f64) -> Result<f64> {
        let [a, b] = spec.band(positive("gain_crossover", gain_crossover)?);
        Ok(self.cost(spec, a, b))
    }

    /// The flat-phase cost (24) over [ω_low, ω_high] with the target phase of `spec`.
    fn cost(&self, spec: &LoopSpec, omega_low: f64, omega_high: f64) -> f64 {
        let target = spec.derived.target;
        let gl = &spec.derived.gl;
        let panels = self.panels(omega_low, omega_high);
        let h = (omega_high - omega_low) / panels as f64;
        let mut sum = 0.0;
        for k in 0..panels {
            let a = omega_low + h * k as f64;
            sum += gl.integrate(a, a + h, |w| {
                let e = self.phase(w) - target;
                e * e
            });
        }
        sum
    }

    /// Number of equal panels such that each integrand singularity has Bernstein parameter ≥
    /// [`RHO_MIN`] with respect to every panel.
    fn panels(&self, lo: f64, hi: f64) -> usize {
        let (kp, ki, kd, tf) = self.gains();
        // Singularities in the ω plane (upper half; the integrand is real so the set is
        // symmetric): ω = 0, ω = j/Tf, and ω = −j s for each zero s of Kd s² + Kp s + Ki.
        let mut sing = [Complex64::new(0.0, 0.0); 4];
        sing[1] = Complex64::new(0.0, 1.0 / tf);
        let disc = kp * kp - 4.0 * kd * ki;
        if disc >= 0.0 {
            let r = disc.sqrt();
            sing[2] = Complex64::new(0.0, (kp + r) / (2.0 * kd));
            sing[3] = Complex64::new(0.0, 2.0 * ki / (kp + r));
        } else {
            let sigma = kp / (2.0 * kd);
            let beta = (-disc).sqrt() / (2.0 * kd);
            sing[2] = Complex64::new(beta, sigma);
            sing[3] = Complex64::new(-beta, sigma);
        }
        // ρ ≥ R ⇔ |z − 1| + |z + 1| ≥ R + 1/R (sum of focal distances of the ellipse).
        let need = RHO_MIN + 1.0 / RHO_MIN;
        let fits = |m: usize| {
            let h = (hi - lo) / m as f64;
            (0..m).all(|k| {
                let mid = lo + h * (k as f64 + 0.5);
                sing.iter().all(|s| {
                    let zr = (s.re - mid) * 2.0 / h;
                    let zi = s.im * 2.0 / h;
                    let zi2 = zi * zi;
                    ((zr - 1.0) * (zr - 1.0) + zi2).sqrt() + ((zr + 1.0) * (zr + 1.0) + zi2).sqrt()
                        >= need
                })
            })
        };
        let mut m = 1;
        while m < MAX_PANELS && !fits(m) {
            m *= 2;
        }
        m
    }
}

/// P = A′B − AB′ for ascending A (degree ≤ 4) and B (degree 4), degree ≤ 7.
fn cross_derivative(a: &[f64], b: &[f64; 5]) -> [f64; 8] {
    let mut p = [0.0; 8];
    for i in 1..a.len() {
        for (j, &bj) in b.iter().enumerate() {
            p[i - 1 + j] += i as f64 * a[i] * bj;
        }
    }
    for (i, &ai) in a.iter().enumerate() {
        for j in 1..5 {
            p[i + j - 1] -= ai * j as f64 * b[j];
        }
    }
    p
}

impl FrequencyResponse for PidLoop {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        let (kp, ki, kd, tf) = self.gains();
        let x = omega * omega;
        let n = Complex64::new(ki - kd * x, kp * omega);
        let d = Complex64::new(tf * x * x, -x * omega);
        n / d
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        let (kp, ki, kd, tf) = self.gains();
        parallel_phase(kp, ki, kd, tf, omega) - PI
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        let (n2, d2, _) = self.squares(omega * omega);
        (n2 / d2).sqrt()
    }
}

impl ClosedLoopStability for PidLoop {
    /// Routh–Hurwitz on Tf s⁴ + s³ + Kd s² + Kp s + Ki: margin 1 − Tf Kp/Kd − Ki/(Kp Kd).
    fn closed_loop_stability(&self) -> Stability {
        let (kp, ki, kd, tf) = self.gains();
        Stability::from_margin(pid_double_integrator_margin(kp, ki, kd, tf))
    }
}

impl LoopSpec {
    /// The fast, allocation-free evaluation for L = PID · 1/s² (closed forms, see [`PidLoop`]).
    /// Agrees with [`LoopSpec::evaluate`] (the general path) to the accuracy of the latter.
    ///
    /// # Errors
    /// [`FreqSpecError::NonFinite`] if the gains are so extreme that a result overflows.
    pub fn evaluate_pid_loop(&self, l: &PidLoop) -> Result<SpecReport> {
        let mut roots = [0.0; MAX_DEGREE];
        let n = l.crossover_squares(&mut roots);
        if n == 0 {
            return Err(FreqSpecError::NoGainCrossover {
                omega_min: 0.0,
                omega_max: f64::INFINITY,
            });
        }
        // The crossover of smallest phase margin (as [`Crossings::worst_phase_margin`]).
        let mut worst = Crossing {
            omega: f64::NAN,
            magnitude: 1.0,
            phase: f64::INFINITY,
        };
        for &x in roots.iter().take(n) {
            let omega = x.sqrt();
            let phase = l.phase(omega);
            if phase < worst.phase {
                worst = Crossing {
                    omega,
                    magnitude: 1.0,
                    phase,
                };
            }
        }
        let [a, b] = self.band(worst.omega);
        let cost = l.cost(self, a, b);
        let (t2, t_omega) = l.sup_t2(self.omega_t);
        let (s2, s_omega) = l.sup_s2(self.omega_s);
        let (n2t, _, b2t) = l.squares(self.omega_t * self.omega_t);
        let (_, d2s, b2s) = l.squares(self.omega_s * self.omega_s);
        self.report(Measured {
            cost,
            gain_crossover: worst.omega,
            crossover_count: n,
            phase_margin_deg: worst.phase_margin_deg(),
            lowest: roots[0].sqrt(),
            highest: roots[n - 1].sqrt(),
            t_at_wt_db: 10.0 * (n2t / b2t).log10(),
            s_at_ws_db: 10.0 * (d2s / b2s).log10(),
            t_max_db: 10.0 * t2.log10(),
            t_max_omega: t_omega,
            s_max_db: 10.0 * s2.log10(),
            s_max_omega: s_omega,
            stability: l.closed_loop_stability(),
        })
        .check_finite()
    }
}

impl TryFrom<ParallelPid> for PidLoop {
    type Error = FreqSpecError;
    /// As [`PidLoop::new`].
    fn try_from(pid: ParallelPid) -> Result<Self> {
        Self::new(&pid)
    }
}

impl From<PidLoop> for ParallelPid {
    fn from(l: PidLoop) -> Self {
        l.pid
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cross_derivative_matches_finite_difference() {
        let a = [3.0, -1.0, 0.5];
        let b = [2.0, 1.0, -0.3, 0.2, 0.01];
        let p = cross_derivative(&a, &b);
        let r = |x: f64| horner_asc(&a, x) / horner_asc(&b, x);
        for &x in &[0.3, 1.7, 4.0] {
            let h = 1e-6;
            let fd = (r(x + h) - r(x - h)) / (2.0 * h);
            let bx = horner_asc(&b, x);
            assert_relative_eq!(horner_asc(&p, x) / (bx * bx), fd, max_relative = 1e-6);
        }
    }

    #[test]
    fn quartic_roots_are_unit_magnitude() {
        let l = PidLoop::from_standard(&controllers::ROBUST_PID_EQ32).unwrap();
        let c = l.gain_crossovers();
        assert_eq!(c.len(), 1);
        assert_relative_eq!(l.magnitude(c.as_slice()[0].omega), 1.0, epsilon = 1e-12);
        assert_relative_eq!(
            l.response(c.as_slice()[0].omega).norm(),
            1.0,
            epsilon = 1e-12
        );
    }
}
