//! Step responses of rational systems and their metrics: rise time (10–90 %), overshoot,
//! settling time (2 %), IAE, peak and final value, for the reference step T = CG/(1 + CG) and the
//! load-disturbance step G/(1 + CG) (a unit step added to the plant input) of a loop; a delay
//! enters through its Padé approximant ([`TransferFunction::pade`]).
//!
//! **Method.** The transfer function is realised in controllable canonical form after a time
//! scaling s = ω₀ s̃ (ω₀ the largest pole modulus, so the scaled companion matrix has all
//! eigenvalues in the unit disc), and discretised **exactly** for a constant input: with
//! M = [[A, B], [0, 0]]·h, e^M = [[Φ, Γ], [0, 1]], x_{k+1} = Φ x_k + Γ (zero-order hold is exact
//! for a step; C.-T. Chen, *Linear System Theory and Design*, 3rd ed., Oxford 1999, §4.2.1). The
//! matrix exponential is `nalgebra`'s scaling-and-squaring Padé algorithm (A. H. Al-Mohy and
//! N. J. Higham, *SIAM J. Matrix Anal. Appl.* 31 (2009) 970–989). The samples are therefore
//! exact up to rounding; the metrics between samples are interpolated: rise and settling times
//! linearly, the peak by a parabola through the three samples around it, the IAE by the
//! trapezoidal rule with each sign change of the error split at its linear zero.
//!
//! **Conventions** (those of MATLAB's `stepinfo`, except the IAE): the final value is the exact DC
//! gain H(0); the peak is max |y|; the overshoot is 100·(max y·sgn y(∞) − |y(∞)|)/|y(∞)| % (0 when
//! the response never exceeds its final value); the settling time is the last time |y − y(∞)|
//! leaves the band of 2 % of |y(∞)| (of the peak when y(∞) = 0, as for a load disturbance with
//! integral action); the IAE is ∫₀^T |y − y(∞)| dt over the horizon T, which is the IAE of the
//! control error e = r − y for a loop with integral action (y(∞) = 1 for the reference step,
//! 0 for the disturbance). The default horizon is 20/σ with σ the smallest decay rate −Re p of
//! the poles, doubled (at most three times) until the response has settled; the default number of
//! intervals is 4·ω₀·T clamped to [4000, 200 000].
//!
//! **Stability.** A response is stable when every pole has Re p < −10⁻⁹·|p| (marginal poles count
//! as unstable). Without an explicit horizon an unstable system gives
//! [`FreqSpecError::UnstableLoop`]; with one, the diverging samples are returned as long as they
//! stay finite, and [`StepResponse::metrics`] gives the same error.

use crate::error::{FreqSpecError, Result};
use crate::lti::feedback;
use crate::tf::TransferFunction;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Fewest intervals of the default time grid.
const MIN_SAMPLES: usize = 4000;
/// Most intervals of the default time grid (and largest accepted number).
pub const MAX_STEP_SAMPLES: usize = 2_000_000;
/// Relative tolerance of the stability test Re p < −tol·|p|.
const STABILITY_TOL: f64 = 1e-9;

/// Options of a step-response computation: the horizon and the number of intervals.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepOptions {
    horizon: Option<f64>,
    samples: Option<usize>,
}

impl StepOptions {
    /// Automatic horizon and number of intervals (see the [module docs](self)).
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Simulates over [0, `horizon`] seconds.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless `horizon` is finite and > 0.
    pub fn horizon(self, horizon: f64) -> Result<Self> {
        crate::error::positive("horizon", horizon)?;
        Ok(Self {
            horizon: Some(horizon),
            ..self
        })
    }

    /// Uses `samples` intervals (`samples + 1` points).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless 2 ≤ `samples` ≤ [`MAX_STEP_SAMPLES`].
    pub fn samples(self, samples: usize) -> Result<Self> {
        if !(2..=MAX_STEP_SAMPLES).contains(&samples) {
            return Err(FreqSpecError::InvalidParameter {
                name: "samples",
                value: samples as f64,
                requirement: "between 2 and MAX_STEP_SAMPLES (2 000 000)",
            });
        }
        Ok(Self {
            samples: Some(samples),
            ..self
        })
    }

    /// The explicit horizon, if set.
    #[must_use]
    pub fn horizon_s(&self) -> Option<f64> {
        self.horizon
    }

    /// The explicit number of intervals, if set.
    #[must_use]
    pub fn num_samples(&self) -> Option<usize> {
        self.samples
    }
}

/// The sampled unit-step response of a rational system, with its poles and final value.
#[derive(Debug, Clone, PartialEq)]
pub struct StepResponse {
    time: Vec<f64>,
    output: Vec<f64>,
    final_value: f64,
    poles: Vec<Complex64>,
    stable: bool,
}

/// The metrics of a stable step response (see the [module docs](self) for the conventions).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepMetrics {
    /// y(∞) = H(0), exact.
    pub final_value: f64,
    /// The value of y at its largest |y| (signed; parabolic refinement between samples).
    pub peak: f64,
    /// When the peak occurs (s).
    pub peak_time: f64,
    /// Time from 10 % to 90 % of y(∞) (s); `None` when y(∞) = 0 or a level is never reached.
    pub rise_time: Option<f64>,
    /// Overshoot in percent of |y(∞)|, ≥ 0; `None` when y(∞) = 0.
    pub overshoot_percent: Option<f64>,
    /// Last exit from the 2 % band (s); `None` if still outside it at the end of the horizon.
    pub settling_time: Option<f64>,
    /// ∫₀^T |y − y(∞)| dt over the horizon T.
    pub iae: f64,
    /// The horizon T (s).
    pub horizon: f64,
}

fn is_stable(poles: &[Complex64]) -> bool {
    poles.iter().all(|p| p.re < -STABILITY_TOL * p.norm())
}

fn max_real_part(poles: &[Complex64]) -> f64 {
    poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The exactly discretised controllable canonical realisation of a transfer function, in scaled
/// time t̃ = ω₀ t.
struct Discrete {
    n: usize,
    /// Φ, row-major n × n.
    phi: Vec<f64>,
    /// Γ (n).
    gamma: Vec<f64>,
    /// Output row C (n).
    c: Vec<f64>,
    /// Feed-through D.
    d: f64,
}

impl Discrete {
    fn new(tf: &TransferFunction, omega0: f64, dt: f64) -> Self {
        let den = tf.denominator();
        let num = tf.numerator();
        let n = den.len() - 1;
        let lead = den[0];
        // Ascending, monic, scaled: ã_k = a_k / (a_n ω₀^{n−k}), the same for b.
        let scaled = |p: &[f64], k: usize| -> f64 {
            // Coefficient of s^k of p (highest power first, len ≤ n + 1).
            let len = p.len();
            if k >= len {
                return 0.0;
            }
            p[len - 1 - k] / lead / omega0.powi((n - k) as i32)
        };
        let a: Vec<f64> = (0..n).map(|k| scaled(den, k)).collect();
        let d = scaled(num, n);
        let c: Vec<f64> = (0..n).map(|k| scaled(num, k) - d * a[k]).collect();
        let h = dt * omega0;
        let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
        for i in 0..n.saturating_sub(1) {
            m[(i, i + 1)] = h;
        }
        if n > 0 {
            for (k, ak) in a.iter().enumerate() {
                m[(n - 1, k)] = -ak * h;
            }
            m[(n - 1, n)] = h;
        }
        let e = if n > 0 { m.exp() } else { m };
        let mut phi = vec![0.0; n * n];
        let mut gamma = vec![0.0; n];
        for i in 0..n {
            for j in 0..n {
                phi[i * n + j] = e[(i, j)];
            }
            gamma[i] = e[(i, n)];
        }
        Self {
            n,
            phi,
            gamma,
            c,
            d,
        }
    }

    /// Fills `out` with y at t = k·dt from x(0) = 0, unit step input; `false` on a non-finite value.
    fn simulate(&self, out: &mut [f64]) -> bool {
        let n = self.n;
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        for y in out.iter_mut() {
            let mut v = self.d;
            for (ci, xi) in self.c.iter().zip(&x) {
                v += ci * xi;
            }
            if !v.is_finite() {
                return false;
            }
            *y = v;
            for (i, nx) in next.iter_mut().enumerate() {
                let row = &self.phi[i * n..(i + 1) * n];
                let mut acc = self.gamma[i];
                for (p, xj) in row.iter().zip(&x) {
                    acc += p * xj;
                }
                *nx = acc;
            }
            core::mem::swap(&mut x, &mut next);
        }
        true
    }
}

impl TransferFunction {
    /// The unit-step response of this transfer function (zero initial state).
    ///
    /// # Errors
    /// [`FreqSpecError::UnstableLoop`] for an unstable (or marginally stable) system without an
    /// explicit horizon, or when the response overflows within the horizon.
    ///
    /// # Example
    /// ```
    /// use freqspec::{StepOptions, TransferFunction};
    /// // 1/(s + 1): y = 1 − e^{−t}; rise time ln 9, settling time ln 50, IAE 1.
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?;
    /// let m = g.step_response(&StepOptions::new())?.metrics()?;
    /// assert!((m.rise_time.unwrap() - 9f64.ln()).abs() < 1e-5);
    /// assert!((m.settling_time.unwrap() - 50f64.ln()).abs() < 1e-5);
    /// assert!((m.iae - 1.0).abs() < 1e-5 && m.overshoot_percent == Some(0.0));
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn step_response(&self, options: &StepOptions) -> Result<StepResponse> {
        let poles = self.poles().to_vec();
        let stable = is_stable(&poles);
        let omega0 = poles.iter().map(|p| p.norm()).fold(0.0_f64, f64::max);
        let omega0 = if omega0 > 0.0 { omega0 } else { 1.0 };
        let unstable = || FreqSpecError::UnstableLoop {
            max_real_part: max_real_part(&poles),
        };
        let (mut horizon, auto) = match options.horizon {
            Some(t) => (t, false),
            None if !stable => return Err(unstable()),
            None => {
                let sigma = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
                (if sigma.is_finite() { 20.0 / sigma } else { 1.0 }, true)
            }
        };
        let final_value = if stable { self.dc_gain() } else { f64::NAN };
        let mut doublings = 0;
        loop {
            let samples = options.samples.unwrap_or_else(|| {
                let s = (4.0 * omega0 * horizon).ceil();
                if s.is_finite() {
                    (s as usize).clamp(MIN_SAMPLES, 200_000)
                } else {
                    200_000
                }
            });
            let dt = horizon / samples as f64;
            let sys = Discrete::new(self, omega0, dt);
            let mut output = vec![0.0; samples + 1];
            if !sys.simulate(&mut output) {
                return Err(unstable());
            }
            let time = (0..=samples).map(|k| k as f64 * dt).collect();
            let response = StepResponse {
                time,
                output,
                final_value,
                poles: poles.clone(),
                stable,
            };
            if !auto || doublings == 3 || response.settled() {
                return Ok(response);
            }
            horizon *= 2.0;
            doublings += 1;
        }
    }
}

/// The reference step response T = CG/(1 + CG) of the unity negative-feedback loop of
/// `controller` C and `plant` G.
///
/// # Errors
/// As [`feedback`] and [`TransferFunction::step_response`].
///
/// # Example
/// ```
/// use freqspec::{StepOptions, TransferFunction, reference_step};
/// // P-control Kp = 4 of 1/(s (s + 2)): ζ = 0.5, overshoot e^{−ζπ/√(1−ζ²)} = 16.3 %.
/// let c = TransferFunction::new(&[4.0], &[1.0])?;
/// let g = TransferFunction::new(&[1.0], &[1.0, 2.0, 0.0])?;
/// let m = reference_step(&c, &g, &StepOptions::new())?.metrics()?;
/// let expected = 100.0 * (-0.5 * std::f64::consts::PI / 0.75f64.sqrt()).exp();
/// assert!((m.overshoot_percent.unwrap() - expected).abs() < 1e-4);
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
pub fn reference_step(
    controller: &TransferFunction,
    plant: &TransferFunction,
    options: &StepOptions,
) -> Result<StepResponse> {
    controller
        .series(plant)?
        .closed_loop()?
        .step_response(options)
}

/// The response of the plant output to a unit step added to the plant input (a load
/// disturbance), G/(1 + CG), in the unity negative-feedback loop of `controller` C and `plant` G.
///
/// # Errors
/// As [`feedback`] and [`TransferFunction::step_response`].
pub fn load_disturbance_step(
    controller: &TransferFunction,
    plant: &TransferFunction,
    options: &StepOptions,
) -> Result<StepResponse> {
    feedback(plant, controller)?.step_response(options)
}

impl StepResponse {
    /// Sample times t_k = k·T/N (s).
    #[must_use]
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// y(t_k).
    #[must_use]
    pub fn output(&self) -> &[f64] {
        &self.output
    }

    /// The poles of the system.
    #[must_use]
    pub fn poles(&self) -> &[Complex64] {
        &self.poles
    }

    /// Whether every pole has Re p < −10⁻⁹·|p|.
    #[must_use]
    pub fn is_stable(&self) -> bool {
        self.stable
    }

    /// The largest real part of the poles (−∞ without poles).
    #[must_use]
    pub fn max_real_part(&self) -> f64 {
        max_real_part(&self.poles)
    }

    /// The horizon T (s).
    #[must_use]
    pub fn horizon(&self) -> f64 {
        self.time[self.time.len() - 1]
    }

    fn dt(&self) -> f64 {
        self.time[1] - self.time[0]
    }

    /// The half-width of the settling band: 2 % of |y(∞)|, or of the peak when y(∞) = 0.
    fn band(&self) -> f64 {
        let peak = self.output.iter().fold(0.0_f64, |m, y| m.max(y.abs()));
        if self.final_value.abs() > 1e-9 * peak {
            0.02 * self.final_value.abs()
        } else {
            0.02 * peak
        }
    }

    fn settled(&self) -> bool {
        let last = self.output[self.output.len() - 1];
        (last - self.final_value).abs() <= self.band()
    }

    /// The metrics (see the [module docs](self)).
    ///
    /// # Errors
    /// [`FreqSpecError::UnstableLoop`] for an unstable system.
    pub fn metrics(&self) -> Result<StepMetrics> {
        if !self.stable {
            return Err(FreqSpecError::UnstableLoop {
                max_real_part: self.max_real_part(),
            });
        }
        let y = &self.output;
        let yf = self.final_value;
        let dt = self.dt();
        let peak_abs = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let nonzero_final = yf.abs() > 1e-9 * peak_abs;

        // Peak of |y|.
        let ip = y.iter().enumerate().fold(
            0,
            |best, (i, v)| if v.abs() > y[best].abs() { i } else { best },
        );
        let (peak_time, peak) = refine_extremum(y, ip, dt);

        let (rise_time, overshoot_percent) = if nonzero_final {
            let sign = yf.signum();
            let level = |frac: f64| first_crossing(y, sign, frac * yf.abs(), dt);
            let rise = match (level(0.1), level(0.9)) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            };
            let im = y.iter().enumerate().fold(
                0,
                |best, (i, v)| {
                    if v * sign > y[best] * sign { i } else { best }
                },
            );
            let (_, top) = refine_extremum(y, im, dt);
            let over = (100.0 * (top * sign - yf.abs()) / yf.abs()).max(0.0);
            (rise, Some(over))
        } else {
            (None, None)
        };

        let band = self.band();
        let err = |k: usize| (y[k] - yf).abs();
        let settling_time = match (0..y.len()).rev().find(|&k| err(k) > band) {
            None => Some(0.0),
            Some(k) if k == y.len() - 1 => None,
            Some(k) => {
                let (ea, eb) = (err(k), err(k + 1));
                Some(self.time[k] + dt * (ea - band) / (ea - eb))
            }
        };

        let mut iae = 0.0;
        for w in y.windows(2) {
            let (a, b) = (w[0] - yf, w[1] - yf);
            iae += if (a < 0.0) != (b < 0.0) && a != 0.0 && b != 0.0 {
                (a * a + b * b) / (2.0 * (a.abs() + b.abs())) * dt
            } else {
                0.5 * (a.abs() + b.abs()) * dt
            };
        }

        Ok(StepMetrics {
            final_value: yf,
            peak,
            peak_time,
            rise_time,
            overshoot_percent,
            settling_time,
            iae,
            horizon: self.horizon(),
        })
    }
}

/// Time and value of the extremum at sample `i`, refined by the parabola through its neighbours.
fn refine_extremum(y: &[f64], i: usize, dt: f64) -> (f64, f64) {
    if i == 0 || i + 1 >= y.len() {
        return (i as f64 * dt, y[i]);
    }
    let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
    let curvature = a - 2.0 * b + c;
    if curvature == 0.0 {
        return (i as f64 * dt, b);
    }
    let delta = 0.5 * (a - c) / curvature;
    if !(delta.abs() <= 1.0) {
        return (i as f64 * dt, b);
    }
    ((i as f64 + delta) * dt, b - 0.25 * (a - c) * delta)
}

/// First time y·sign reaches `level`, by linear interpolation.
fn first_crossing(y: &[f64], sign: f64, level: f64, dt: f64) -> Option<f64> {
    if y[0] * sign >= level {
        return Some(0.0);
    }
    y.windows(2).enumerate().find_map(|(k, w)| {
        let (a, b) = (w[0] * sign, w[1] * sign);
        (a < level && b >= level).then(|| (k as f64 + (level - a) / (b - a)) * dt)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_gain_is_flat() {
        let g = TransferFunction::new(&[3.0], &[2.0]).unwrap();
        let r = g.step_response(&StepOptions::new()).unwrap();
        assert!(r.output().iter().all(|&y| (y - 1.5).abs() < 1e-15));
        let m = r.metrics().unwrap();
        assert_eq!(m.settling_time, Some(0.0));
        assert_eq!(m.rise_time, Some(0.0));
    }

    #[test]
    fn unstable_without_horizon_is_an_error() {
        let g = TransferFunction::new(&[1.0], &[1.0, -1.0]).unwrap();
        assert!(matches!(
            g.step_response(&StepOptions::new()),
            Err(FreqSpecError::UnstableLoop { max_real_part }) if (max_real_part - 1.0).abs() < 1e-12
        ));
        // With a horizon: e^t − 1, finite, but no metrics.
        let r = g
            .step_response(&StepOptions::new().horizon(2.0).unwrap())
            .unwrap();
        let last = r.output()[r.output().len() - 1];
        assert!((last - (2f64.exp() - 1.0)).abs() < 1e-12 * last);
        assert!(matches!(
            r.metrics(),
            Err(FreqSpecError::UnstableLoop { .. })
        ));
        // Overflow within the horizon is the same error, not an infinite sample.
        assert!(matches!(
            g.step_response(&StepOptions::new().horizon(1e4).unwrap()),
            Err(FreqSpecError::UnstableLoop { .. })
        ));
    }

    #[test]
    fn marginal_loop_counts_as_unstable() {
        // 1/(s² + 1): poles ±j.
        let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 1.0]).unwrap();
        assert!(matches!(
            g.step_response(&StepOptions::new()),
            Err(FreqSpecError::UnstableLoop { .. })
        ));
    }

    #[test]
    fn bad_options_are_errors() {
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                StepOptions::new().horizon(t),
                Err(FreqSpecError::InvalidParameter {
                    name: "horizon",
                    ..
                })
            ));
        }
        assert!(StepOptions::new().samples(1).is_err());
        assert!(StepOptions::new().samples(MAX_STEP_SAMPLES + 1).is_err());
    }
}
