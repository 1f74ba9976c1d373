//! Sampled loops in the frequency domain: a controller discretised by Tustin's rule (optionally
//! prewarped), a rational plant discretised with a zero-order hold, both evaluated on the unit
//! circle z = e^{jωT}, 0 < ω ≤ π/T. The paper's controller runs at 1 kHz; this gives the margins
//! of that implementation (Eq. 32: PM 54.9° continuous, 52.7° sampled at 1 kHz; see the tests).
//!
//! * Tustin: s ← (2/T)(z − 1)/(z + 1), and on the unit circle (z − 1)/(z + 1) = j tan(ωT/2), so
//!   C_d(e^{jωT}) = C(jω′) exactly, ω′ = (2/T) tan(ωT/2); with prewarping at ωp the factor 2/T
//!   becomes ωp/tan(ωpT/2), so that C_d = C at ωp (K. J. Åström and B. Wittenmark,
//!   *Computer-Controlled Systems*, 3rd ed., 1997, §8.2).
//! * Zero-order hold: G_d(z) = C_s (zI − Φ)⁻¹ Γ + D_s with Φ = e^{AT}, Γ = ∫₀ᵀ e^{Aτ} dτ B of a
//!   state-space realisation (controllable canonical form) of G, both from one matrix exponential
//!   of [[A, B], [0, 0]]·T (scaling and squaring with a degree-18 Taylor polynomial) (Åström &
//!   Wittenmark §2.3; C. Van Loan, IEEE TAC 23(3), 395–404, 1978). For 1/s² this is
//!   T²(z + 1)/(2(z − 1)²) (tested). A dead time τ = mT + δ is z⁻ᵐ times the exact
//!   fractional-delay ZOH equivalent (modified z-transform, Åström & Wittenmark §2.3; see
//!   [`ZohPlant::with_fractional_delay`]; [`ZohPlant::new`] takes whole samples only).
//!
//! Continuous phase: a Tustin controller's phase is the continuous controller's at ω′ (ω′ is
//! increasing in ω); the ZOH plant's phase is taken as φ_G(ω) − ωT/2 plus the principal value of
//! arg(G_d / (G(jω) e^{−jωT/2})) — exact while the ZOH equivalent stays within ±180° of the
//! continuous plant with a half-sample delay, which holds below the Nyquist frequency for plants
//! without lightly damped modes near it.
//!
//! The unit circle is the sampled loop's Nyquist contour: the open-loop poles keep their side
//! (left half plane ↔ inside, origin ↔ z = 1), so [`crate::nyquist()`] applies on a grid whose
//! upper end is the Nyquist frequency π/T ([`nyquist_grid`]), where L is real.

// Dense fixed-size matrix kernels (expm, Gaussian elimination) read clearer with indices.
#![allow(clippy::needless_range_loop)]

use crate::analysis::FrequencyGrid;
use crate::error::{FreqSpecError, Result, positive};
use crate::nyquist::OpenLoopPoles;
use crate::response::{ClosedLoopStability, FrequencyResponse, Series, Stability};
use crate::tf::TransferFunction;
use core::f64::consts::PI;
use num_complex::Complex64;

/// Largest plant order of [`ZohPlant`].
pub const MAX_ZOH_ORDER: usize = 8;

/// A continuous controller C(s) discretised by Tustin's rule at period T, evaluated exactly on the
/// unit circle (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tustin<C> {
    controller: C,
    period: f64,
    /// ω′ = scale · tan(ωT/2).
    scale: f64,
}

impl<C> Tustin<C> {
    /// C discretised at `sample_rate_hz` (> 0) without prewarping.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a rate that is not finite and > 0.
    pub fn new(controller: C, sample_rate_hz: f64) -> Result<Self> {
        let period = 1.0 / positive("sample_rate_hz", sample_rate_hz)?;
        Ok(Self {
            controller,
            period,
            scale: 2.0 / period,
        })
    }

    /// C discretised at `sample_rate_hz` with prewarping at `omega_p` rad/s (0 < ωp < π fs), so
    /// that C_d(e^{jωpT}) = C(jωp).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a bad rate or ωp outside (0, π fs).
    pub fn prewarped(controller: C, sample_rate_hz: f64, omega_p: f64) -> Result<Self> {
        let period = 1.0 / positive("sample_rate_hz", sample_rate_hz)?;
        if !(omega_p.is_finite() && omega_p > 0.0 && omega_p * period < PI) {
            return Err(FreqSpecError::InvalidParameter {
                name: "omega_p",
                value: omega_p,
                requirement: "in (0, pi * sample_rate_hz)",
            });
        }
        Ok(Self {
            controller,
            period,
            scale: omega_p / (0.5 * omega_p * period).tan(),
        })
    }

    /// The sampling period T (s).
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The continuous frequency at which C is evaluated for ω: scale · tan(ωT/2).
    #[inline]
    #[must_use]
    pub fn warped(&self, omega: f64) -> f64 {
        self.scale * (0.5 * omega * self.period).tan()
    }
}

impl<C: FrequencyResponse> FrequencyResponse for Tustin<C> {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        self.controller.response(self.warped(omega))
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        self.controller.phase(self.warped(omega))
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        self.controller.magnitude(self.warped(omega))
    }
}

impl<C: OpenLoopPoles> OpenLoopPoles for Tustin<C> {
    fn unstable_poles(&self) -> usize {
        self.controller.unstable_poles()
    }
    fn integrator_order(&self) -> f64 {
        self.controller.integrator_order()
    }
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        // jω0 maps to e^{jθ} with tan(θ/2) = ω0/scale.
        let (scale, t) = (self.scale, self.period);
        self.controller
            .visit_axis_poles(&mut |w0, m| visit(2.0 * (w0 / scale).atan() / t, m));
    }
}

/// A rational plant (order ≤ [`MAX_ZOH_ORDER`]) behind a zero-order hold at period T, with a dead
/// time (whole samples and an exact fraction of one; module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ZohPlant {
    plant: TransferFunction,
    n: usize,
    phi: [[f64; MAX_ZOH_ORDER]; MAX_ZOH_ORDER],
    gamma: [f64; MAX_ZOH_ORDER],
    /// Γ₁ of a fractional delay (zero without one).
    gamma1: [f64; MAX_ZOH_ORDER],
    c: [f64; MAX_ZOH_ORDER],
    d: f64,
    period: f64,
    delay_samples: u32,
    /// The fractional part δ ∈ [0, T) of the delay (s).
    fraction: f64,
}

/// e^{M}, M of size k ≤ MAX_ZOH_ORDER + 1, by scaling and squaring with a Taylor polynomial.
fn expm(
    m: &[[f64; MAX_ZOH_ORDER + 1]; MAX_ZOH_ORDER + 1],
    k: usize,
) -> [[f64; MAX_ZOH_ORDER + 1]; MAX_ZOH_ORDER + 1] {
    type M = [[f64; MAX_ZOH_ORDER + 1]; MAX_ZOH_ORDER + 1];
    let mul = |a: &M, b: &M| {
        let mut c = [[0.0; MAX_ZOH_ORDER + 1]; MAX_ZOH_ORDER + 1];
        for i in 0..k {
            for l in 0..k {
                let x = a[i][l];
                if x != 0.0 {
                    for j in 0..k {
                        c[i][j] += x * b[l][j];
                    }
                }
            }
        }
        c
    };
    let norm = (0..k)
        .map(|i| (0..k).map(|j| m[i][j].abs()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    // Scale to norm ≤ 1/2.
    let squarings = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as u32
    } else {
        0
    };
    let s = 0.5_f64.powi(squarings as i32);
    let mut a = *m;
    for row in a.iter_mut().take(k) {
        for v in row.iter_mut().take(k) {
            *v *= s;
        }
    }
    // Taylor: I + A + A²/2! + … + A¹⁸/18! (Horner form).
    let mut e = [[0.0; MAX_ZOH_ORDER + 1]; MAX_ZOH_ORDER + 1];
    for i in 0..k {
        e[i][i] = 1.0;
    }
    for j in (1..=18).rev() {
        let mut t = mul(&a, &e);
        for row in t.iter_mut().take(k) {
            for v in row.iter_mut().take(k) {
                *v /= f64::from(j);
            }
        }
        for i in 0..k {
            t[i][i] += 1.0;
        }
        e = t;
    }
    for _ in 0..squarings {
        e = mul(&e, &e);
    }
    e
}

impl ZohPlant {
    /// `plant` (proper) behind a zero-order hold at `sample_rate_hz`, followed by a dead time of
    /// `delay` seconds, which must be a whole number of samples (to 1e-9 relative); for any
    /// delay see [`ZohPlant::with_fractional_delay`].
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a bad rate, a negative delay or one that is not a
    /// whole number of samples, or a plant of order above [`MAX_ZOH_ORDER`].
    ///
    /// ```
    /// use freqspec::{FrequencyResponse, TransferFunction, ZohPlant};
    /// // 1/s² at 1 kHz: G_d(z) = T²(z + 1)/(2(z − 1)²).
    /// let g = ZohPlant::new(&TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0])?, 1000.0, 0.0)?;
    /// let (t, w) = (1e-3, 76.5_f64);
    /// let z = num_complex::Complex64::from_polar(1.0, w * t);
    /// let exact = t * t * (z + 1.0) / (2.0 * (z - 1.0) * (z - 1.0));
    /// assert!((g.response(w) - exact).norm() < 1e-9 * exact.norm());
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn new(plant: &TransferFunction, sample_rate_hz: f64, delay: f64) -> Result<Self> {
        let period = 1.0 / positive("sample_rate_hz", sample_rate_hz)?;
        let samples = delay / period;
        if !(delay.is_finite() && delay >= 0.0)
            || (samples - samples.round()).abs() > 1e-9 * samples.max(1.0)
        {
            return Err(FreqSpecError::InvalidParameter {
                name: "delay",
                value: delay,
                requirement: "finite, >= 0 and a whole number of sample periods",
            });
        }
        Self::with_fractional_delay(plant, sample_rate_hz, delay)
    }

    /// `plant` (proper) behind a zero-order hold at `sample_rate_hz`, followed by a dead time of
    /// `delay` seconds: τ = mT + δ, 0 ≤ δ < T (a delay within 1e-9 relative of a whole number of
    /// samples is taken as whole). The whole samples are z⁻ᵐ; the fraction δ is exact (the
    /// modified z-transform, Åström & Wittenmark §2.3): with the held input the state obeys
    /// x₊ = Φx + Γ₀u_k + Γ₁u_{k−1}, Γ₀ = ∫₀^{T−δ} e^{Aσ}dσ B, Γ₁ = e^{A(T−δ)} ∫₀^δ e^{Aσ}dσ B, and
    /// G_d(z) = z⁻ᵐ [C (zI − Φ)⁻¹ (Γ₀ + Γ₁ z⁻¹) + D z⁻¹] (D z⁰ when δ = 0).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a bad rate, a negative or non-finite delay, or a
    /// plant of order above [`MAX_ZOH_ORDER`].
    ///
    /// ```
    /// use freqspec::{FrequencyResponse, TransferFunction, ZohPlant};
    /// // 1/(s + 1) with a dead time of 1.5 samples at 100 Hz.
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?;
    /// let d = ZohPlant::with_fractional_delay(&g, 100.0, 0.015)?;
    /// assert!((d.delay() - 0.015).abs() < 1e-15);
    /// assert!(ZohPlant::new(&g, 100.0, 0.015).is_err()); // `new` takes whole samples only
    /// // Below the Nyquist frequency its phase is near the plant's with the delay and the
    /// // hold's half sample.
    /// let w = 2.0;
    /// assert!((d.phase(w) - (g.phase(w) - w * (0.015 + 0.005))).abs() < 1e-3);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn with_fractional_delay(
        plant: &TransferFunction,
        sample_rate_hz: f64,
        delay: f64,
    ) -> Result<Self> {
        let period = 1.0 / positive("sample_rate_hz", sample_rate_hz)?;
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(FreqSpecError::InvalidParameter {
                name: "delay",
                value: delay,
                requirement: "finite and >= 0",
            });
        }
        let samples = delay / period;
        let (whole, fraction) = if (samples - samples.round()).abs() <= 1e-9 * samples.max(1.0) {
            (samples.round(), 0.0)
        } else {
            let m = samples.floor();
            (m, delay - m * period)
        };
        if whole > f64::from(u32::MAX) {
            return Err(FreqSpecError::InvalidParameter {
                name: "delay",
                value: delay,
                requirement: "at most u32::MAX sample periods",
            });
        }
        let den = plant.denominator();
        let n = den.len() - 1;
        if n > MAX_ZOH_ORDER {
            return Err(FreqSpecError::InvalidParameter {
                name: "plant order",
                value: n as f64,
                requirement: "<= MAX_ZOH_ORDER (8)",
            });
        }
        let a: Vec<f64> = den.iter().map(|v| v / den[0]).collect();
        let mut b = vec![0.0; n + 1];
        let num = plant.numerator();
        for (i, v) in num.iter().enumerate() {
            b[n + 1 - num.len() + i] = v / den[0];
        }
        // Controllable canonical form, augmented with the input: [[A, B], [0, 0]]·T.
        let mut m = [[0.0; MAX_ZOH_ORDER + 1]; MAX_ZOH_ORDER + 1];
        for i in 0..n.saturating_sub(1) {
            m[i][i + 1] = period;
        }
        if n > 0 {
            for j in 0..n {
                m[n - 1][j] = -a[n - j] * period;
            }
            m[n - 1][n] = period;
        }
        let scaled = |h: f64| {
            let mut mh = m;
            for row in mh.iter_mut().take(n + 1) {
                for v in row.iter_mut().take(n + 1) {
                    *v *= h / period;
                }
            }
            expm(&mh, n + 1)
        };
        let mut phi = [[0.0; MAX_ZOH_ORDER]; MAX_ZOH_ORDER];
        let mut gamma = [0.0; MAX_ZOH_ORDER];
        let mut gamma1 = [0.0; MAX_ZOH_ORDER];
        let mut c = [0.0; MAX_ZOH_ORDER];
        if fraction == 0.0 {
            let e = expm(&m, n + 1);
            for i in 0..n {
                phi[i][..n].copy_from_slice(&e[i][..n]);
                gamma[i] = e[i][n];
            }
        } else {
            // e^{A(T−δ)} and Γ₀ from one exponential, e^{Aδ} and ∫₀^δ from another.
            let e1 = scaled(period - fraction);
            let e2 = scaled(fraction);
            for i in 0..n {
                gamma[i] = e1[i][n];
                for j in 0..n {
                    phi[i][j] = (0..n).map(|l| e1[i][l] * e2[l][j]).sum();
                }
                gamma1[i] = (0..n).map(|l| e1[i][l] * e2[l][n]).sum();
            }
        }
        for i in 0..n {
            c[i] = b[n - i] - a[n - i] * b[0];
        }
        Ok(Self {
            plant: plant.clone(),
            n,
            phi,
            gamma,
            gamma1,
            c,
            d: b[0],
            period,
            delay_samples: whole as u32,
            fraction,
        })
    }

    /// The sampling period T (s).
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The continuous plant.
    #[must_use]
    pub fn plant(&self) -> &TransferFunction {
        &self.plant
    }

    /// The dead time (s): whole samples plus the fraction.
    #[must_use]
    pub fn delay(&self) -> f64 {
        f64::from(self.delay_samples) * self.period + self.fraction
    }

    /// C (zI − Φ)⁻¹ (Γ₀ + Γ₁ z⁻¹) + D z⁻ᵏ at z, k = 1 with a fractional delay and 0 without
    /// (complex Gaussian elimination with partial pivoting, fixed size), without z⁻ᵐ.
    fn eval_z(&self, z: Complex64) -> Complex64 {
        let n = self.n;
        let mut a = [[Complex64::new(0.0, 0.0); MAX_ZOH_ORDER]; MAX_ZOH_ORDER];
        let mut x = [Complex64::new(0.0, 0.0); MAX_ZOH_ORDER];
        for i in 0..n {
            for j in 0..n {
                a[i][j] = Complex64::new(-self.phi[i][j], 0.0);
            }
            a[i][i] += z;
            x[i] = if self.fraction > 0.0 {
                self.gamma[i] + self.gamma1[i] / z
            } else {
                Complex64::new(self.gamma[i], 0.0)
            };
        }
        for col in 0..n {
            let p = (col..n)
                .max_by(|&i, &j| a[i][col].norm().total_cmp(&a[j][col].norm()))
                .unwrap_or(col);
            a.swap(col, p);
            x.swap(col, p);
            let piv = a[col][col];
            for r in col + 1..n {
                let f = a[r][col] / piv;
                if f.norm() != 0.0 {
                    for j in col..n {
                        let v = a[col][j];
                        a[r][j] -= f * v;
                    }
                    let v = x[col];
                    x[r] -= f * v;
                }
            }
        }
        for col in (0..n).rev() {
            let mut s = x[col];
            for j in col + 1..n {
                s -= a[col][j] * x[j];
            }
            x[col] = s / a[col][col];
        }
        let mut y = if self.fraction > 0.0 {
            self.d / z
        } else {
            Complex64::new(self.d, 0.0)
        };
        for i in 0..n {
            y += self.c[i] * x[i];
        }
        y
    }
}

impl FrequencyResponse for ZohPlant {
    fn response(&self, omega: f64) -> Complex64 {
        let theta = omega * self.period;
        let z = Complex64::from_polar(1.0, theta);
        let delay = Complex64::from_polar(1.0, -theta * f64::from(self.delay_samples));
        self.eval_z(z) * delay
    }
    /// φ_G(ω) − ωT/2 − ωδ − mωT plus the principal correction (module docs).
    fn phase(&self, omega: f64) -> f64 {
        let theta = omega * self.period;
        let lag = 0.5 * theta + omega * self.fraction;
        let reference = self.plant.phase(omega) - lag;
        let gd = self.eval_z(Complex64::from_polar(1.0, theta));
        let g = self.plant.response(omega) * Complex64::from_polar(1.0, -lag);
        reference + (gd / g).arg() - theta * f64::from(self.delay_samples)
    }
}

impl OpenLoopPoles for ZohPlant {
    /// Poles e^{pT} outside the unit circle ⇔ p in the right half plane.
    fn unstable_poles(&self) -> usize {
        self.plant.unstable_poles()
    }
    fn integrator_order(&self) -> f64 {
        self.plant.integrator_order()
    }
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        self.plant.visit_axis_poles(visit);
    }
}

/// The grid of a sampled loop at `sample_rate_hz`: [ω_min, π fs] with `points_per_decade`; its
/// upper end is the Nyquist frequency, where the sampled loop's Nyquist contour closes.
///
/// # Errors
/// As [`FrequencyGrid::new`]; [`FreqSpecError::InvalidParameter`] for a bad rate.
pub fn nyquist_grid(
    sample_rate_hz: f64,
    omega_min: f64,
    points_per_decade: u32,
) -> Result<FrequencyGrid> {
    let fs = positive("sample_rate_hz", sample_rate_hz)?;
    FrequencyGrid::new(omega_min, PI * fs, points_per_decade)
}

/// Sampled loops are checked by the Nyquist criterion on the unit circle (on the grid given, whose
/// upper end must be the Nyquist frequency, e.g. [`nyquist_grid`]).
impl<C: FrequencyResponse + OpenLoopPoles> ClosedLoopStability for Series<Tustin<C>, ZohPlant> {
    /// On [`nyquist_grid`]`(fs, 1e-4, 40)`.
    fn closed_loop_stability(&self) -> Stability {
        match nyquist_grid(1.0 / self.second.period, 1e-4, 40) {
            Ok(grid) => crate::nyquist::nyquist_stability(self, &grid),
            Err(_) => Stability::Unknown,
        }
    }
    fn closed_loop_stability_on(&self, grid: &FrequencyGrid) -> Stability {
        crate::nyquist::nyquist_stability(self, grid)
    }
    fn closed_loop_stability_sampled(&self, samples: &mut crate::GridSamples) -> Stability {
        match samples.grid() {
            Some(_) => crate::nyquist::nyquist_stability_sampled(self, samples),
            None => self.closed_loop_stability(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DoubleIntegrator, MarginOptions, ROBUST_PID_EQ32, all_margins};
    use approx::assert_relative_eq;

    #[test]
    fn zoh_of_a_first_order_lag_is_the_textbook_one() {
        // a/(s + a) → (1 − e^{−aT})/(z − e^{−aT}).
        let (a, fs) = (3.0, 20.0);
        let g = ZohPlant::new(&TransferFunction::new(&[a], &[1.0, a]).unwrap(), fs, 0.0).unwrap();
        let p = (-a / fs).exp();
        for w in [0.1, 1.0, 10.0, 60.0] {
            let z = Complex64::from_polar(1.0, w / fs);
            let exact = (1.0 - p) / (z - p);
            assert!((g.response(w) - exact).norm() < 1e-12, "{w}");
        }
    }

    #[test]
    fn fractional_delay_is_the_modified_z_transform() {
        // a/(s + a) e^{−sτ}, τ = mT + δ: with the held input, x₊ = p x + (1 − e^{−a(T−δ)}) u_k
        // + (e^{−a(T−δ)} − p) u_{k−1}, p = e^{−aT} (a closed form written out by hand), so
        // G_d(z) = z^{−m} ((1 − q) z + (q − p)) / (z (z − p)), q = e^{−a(T−δ)}.
        let (a, fs) = (3.0, 20.0);
        let t = 1.0 / fs;
        let tf = TransferFunction::new(&[a], &[1.0, a]).unwrap();
        for (m, frac) in [(0u32, 0.3), (2, 0.75), (1, 0.01)] {
            let tau = (f64::from(m) + frac) * t;
            let g = ZohPlant::with_fractional_delay(&tf, fs, tau).unwrap();
            assert_relative_eq!(g.delay(), tau, max_relative = 1e-12);
            let (p, q) = ((-a * t).exp(), (-a * (t - frac * t)).exp());
            for w in [0.1, 1.0, 10.0, 60.0] {
                let z = Complex64::from_polar(1.0, w * t);
                let exact = ((1.0 - q) * z + (q - p)) / (z * (z - p)) * z.powi(-(m as i32));
                assert!((g.response(w) - exact).norm() < 1e-12, "{m} {frac} {w}");
                // The continuous phase is a representative of the argument and near the
                // continuous plant's with the delay and half a sample more.
                let ph = g.phase(w);
                assert!(
                    ((ph - exact.arg()) / (2.0 * PI)).fract().abs() < 1e-9
                        || (1.0 - ((ph - exact.arg()) / (2.0 * PI)).fract().abs()) < 1e-9
                );
                // (Well below the Nyquist frequency 62.8 rad/s.)
                if w <= 10.0 {
                    let approx = tf.phase(w) - w * (tau + 0.5 * t);
                    assert!((ph - approx).abs() < 0.05, "{ph} {approx}");
                }
            }
        }
        // A whole number of samples (to rounding) keeps the whole-sample form.
        let g = ZohPlant::with_fractional_delay(&tf, fs, 0.15).unwrap();
        let p = (-a * t).exp();
        let z = Complex64::from_polar(1.0, 2.0 * t);
        let exact = (1.0 - p) / (z - p) * z.powi(-3);
        assert!((g.response(2.0) - exact).norm() < 1e-12);
    }

    #[test]
    fn tustin_is_exact_on_the_unit_circle_and_prewarping_matches() {
        let fs = 1000.0;
        let c = Tustin::new(ROBUST_PID_EQ32, fs).unwrap();
        let t = 1.0 / fs;
        let w = 300.0_f64;
        let z = Complex64::from_polar(1.0, w * t);
        let s = 2.0 / t * (z - 1.0) / (z + 1.0);
        let (kp, ti, td, tf) = (
            ROBUST_PID_EQ32.kp(),
            ROBUST_PID_EQ32.ti(),
            ROBUST_PID_EQ32.td(),
            ROBUST_PID_EQ32.tf(),
        );
        let exact = kp * (1.0 + 1.0 / (ti * s) + td * s) / (tf * s + 1.0);
        assert!((c.response(w) - exact).norm() < 1e-9 * exact.norm());
        let pw = Tustin::prewarped(ROBUST_PID_EQ32, fs, 76.5).unwrap();
        assert_relative_eq!(pw.warped(76.5), 76.5, max_relative = 1e-12);
        assert!(Tustin::prewarped(ROBUST_PID_EQ32, fs, 4000.0).is_err());
    }

    #[test]
    fn eq32_sampled_at_one_kilohertz() {
        // Issue 11: continuous PM 54.9° becomes about 52.7° at 1 kHz.
        let fs = 1000.0;
        let plant = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap();
        let l = Series::new(
            Tustin::new(ROBUST_PID_EQ32, fs).unwrap(),
            ZohPlant::new(&plant, fs, 0.0).unwrap(),
        );
        let grid = nyquist_grid(fs, 1e-4, 40).unwrap();
        let m = all_margins(&l, &grid, MarginOptions::default()).unwrap();
        let continuous = all_margins(
            &Series::new(ROBUST_PID_EQ32, DoubleIntegrator),
            &FrequencyGrid::default(),
            MarginOptions::default(),
        )
        .unwrap();
        let pm_c = continuous.phase_margins[0].phase_margin_deg();
        let pm_d = m.phase_margins[0].phase_margin_deg();
        assert!((pm_c - 54.9).abs() < 0.01, "{pm_c}");
        assert!((pm_d - 52.7).abs() < 0.05, "{pm_d}");
        assert!(m.stability.is_stable(), "{:?}", m.stability);
        // Slower rates: the Nyquist verdict on the unit circle against the roots of the
        // discrete characteristic polynomial (Tustin PID and ZOH 1/s² as polynomials in z).
        let p = ROBUST_PID_EQ32.to_parallel();
        for fs in [200.0, 50.0, 45.0, 40.0, 30.0] {
            let l = Series::new(
                Tustin::new(ROBUST_PID_EQ32, fs).unwrap(),
                ZohPlant::new(&plant, fs, 0.0).unwrap(),
            );
            let grid = nyquist_grid(fs, 1e-4, 40).unwrap();
            let t = 1.0 / fs;
            let k = 2.0 / t;
            let mul = |a: &[f64], b: &[f64]| {
                let mut o = vec![0.0; a.len() + b.len() - 1];
                for (i, x) in a.iter().enumerate() {
                    for (j, y) in b.iter().enumerate() {
                        o[i + j] += x * y;
                    }
                }
                o
            };
            let (zm, zp) = ([1.0, -1.0], [1.0, 1.0]);
            let (zm2, zp2, zmp) = (mul(&zm, &zm), mul(&zp, &zp), mul(&zm, &zp));
            let nc: Vec<f64> = (0..3)
                .map(|i| p.kd() * k * k * zm2[i] + p.kp() * k * zmp[i] + p.ki() * zp2[i])
                .collect();
            let dc: Vec<f64> = (0..3)
                .map(|i| p.tf() * k * k * zm2[i] + k * zmp[i])
                .collect();
            let ng = [0.5 * t * t, 0.5 * t * t];
            let dg = zm2.clone();
            let a = mul(&dc, &dg);
            let b = mul(&nc, &ng);
            let mut cl = a.clone();
            let off = a.len() - b.len();
            for (i, v) in b.iter().enumerate() {
                cl[off + i] += v;
            }
            let roots = TransferFunction::new(&[1.0], &cl).unwrap();
            let inside = roots.poles().iter().all(|r| r.norm() < 1.0);
            let nyq = l.closed_loop_stability_on(&grid);
            assert_eq!(
                nyq.is_stable(),
                inside,
                "{fs} Hz: {nyq:?} {:?}",
                roots.poles()
            );
            // Both verdicts occur: 200 Hz is stable, 30 Hz is not.
            assert_eq!(inside, fs > 40.0, "{fs} Hz");
        }
    }

    #[test]
    fn bad_sampling_input() {
        let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
        assert!(ZohPlant::new(&g, 0.0, 0.0).is_err());
        assert!(ZohPlant::new(&g, 100.0, 0.015).is_err());
        assert!(ZohPlant::new(&g, 100.0, -0.01).is_err());
        assert!(ZohPlant::new(&g, 100.0, f64::INFINITY).is_err());
        assert!(ZohPlant::with_fractional_delay(&g, 100.0, 0.015).is_ok());
        assert!(ZohPlant::with_fractional_delay(&g, 100.0, -0.01).is_err());
        assert!(ZohPlant::with_fractional_delay(&g, 100.0, f64::NAN).is_err());
        assert!(ZohPlant::with_fractional_delay(&g, 0.0, 0.01).is_err());
        assert!(ZohPlant::new(&g, f64::NAN, 0.0).is_err());
        assert!(ZohPlant::new(&g, -5.0, 0.0).is_err());
        assert!(ZohPlant::new(&g, 100.0, 0.03).is_ok());
        assert!(Tustin::new(ROBUST_PID_EQ32, f64::NAN).is_err());
    }
}
