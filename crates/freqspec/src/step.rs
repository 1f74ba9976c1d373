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
//! exact up to rounding, and so are the metrics between samples: one more state integrates
//! y − y(∞), and the state at any time between two samples is the exact discretisation over the
//! fraction of the step, so level crossings (rise and settling times, the zeros of y − y(∞)) and
//! the peak (dy/dt = 0) are found by safeguarded Newton iterations on the exact response, and the
//! IAE is the sum of |∫(y − y(∞))| between consecutive sign changes. (A sign change missed
//! because y − y(∞) crosses zero twice between two samples would count as cancelling area; the
//! default grid resolves every mode with at least 8 samples per radian while it lasts, which
//! rules that out in practice.) The default grid is piecewise uniform (one matrix exponential per
//! piece): a pole p sets a step of at most 1/(8|p|) until its mode has decayed by e^{−14}
//! (t = 14/σ_p), and no step exceeds T/1000; so a loop whose time scales span five decades (the
//! paper's PID on 1/s², integral time 1074 s, filter 4 ms) costs a few thousand samples.
//!
//! **Conventions** (those of MATLAB's `stepinfo`, except the IAE): the final value is the exact DC
//! gain H(0); the peak is max |y|; the overshoot is 100·(max y·sgn y(∞) − |y(∞)|)/|y(∞)| % (0 when
//! the response never exceeds its final value); the settling time is the last time |y − y(∞)|
//! leaves the band of 2 % of |y(∞)| (of the peak when y(∞) = 0, as for a load disturbance with
//! integral action); the IAE is ∫₀^T |y − y(∞)| dt over the horizon T, which is the IAE of the
//! control error e = r − y for a loop with integral action (y(∞) = 1 for the reference step,
//! 0 for the disturbance). The default horizon is 20/σ with σ the smallest decay rate −Re p of
//! the poles, doubled (at most three times) until the response has settled.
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
    /// Every sample's state (row-major, `realisation.dim()` per sample), for exact evaluation
    /// between samples.
    states: Vec<f64>,
    realisation: Realisation,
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
    /// ∫₀^T (y − y(∞)) dt over the horizon T, signed. For a unit load step under a controller
    /// with integral action Kp/(Ti s) it tends to Ti/Kp as T → ∞ (the classical IE = Ti/Kp: the
    /// integral term must end at u = −1).
    pub integral_error: f64,
    /// The horizon T (s).
    pub horizon: f64,
}

fn is_stable(poles: &[Complex64]) -> bool {
    poles.iter().all(|p| p.re < -STABILITY_TOL * p.norm())
}

fn max_real_part(poles: &[Complex64]) -> f64 {
    poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The controllable canonical realisation of a transfer function in scaled time t̃ = ω₀ t, with
/// one more state I, dI/dt̃ = (y − y_ref)/ω₀, so that I(t) = ∫₀ᵗ (y − y_ref) dt exactly.
#[derive(Debug, Clone, PartialEq)]
struct Realisation {
    /// Number of states of the transfer function (the degree of its denominator).
    n: usize,
    /// Monic scaled denominator, ascending: ã₀ … ã_{n−1}.
    a: Vec<f64>,
    /// Output row C (n).
    c: Vec<f64>,
    /// Feed-through D.
    d: f64,
    /// Time scale ω₀ (rad/s).
    omega0: f64,
    /// The level the integral state integrates the output about.
    y_ref: f64,
}

impl Realisation {
    fn new(tf: &TransferFunction, omega0: f64, y_ref: f64) -> Self {
        let den = tf.denominator();
        let num = tf.numerator();
        let n = den.len() - 1;
        let lead = den[0];
        // Coefficient of s^k, divided by a_n ω₀^{n−k} (H(ω₀ s̃) made monic).
        let scaled = |p: &[f64], k: usize| -> f64 {
            let len = p.len();
            if k >= len {
                return 0.0;
            }
            p[len - 1 - k] / lead / omega0.powi((n - k) as i32)
        };
        let a: Vec<f64> = (0..n).map(|k| scaled(den, k)).collect();
        let d = scaled(num, n);
        let c: Vec<f64> = (0..n).map(|k| scaled(num, k) - d * a[k]).collect();
        Self {
            n,
            a,
            c,
            d,
            omega0,
            y_ref,
        }
    }

    /// Number of states including the integral.
    fn dim(&self) -> usize {
        self.n + 1
    }

    /// Exact discretisation over a scaled step h̃ for a unit step input: (Φ row-major, Γ).
    fn discretise(&self, h: f64) -> (Vec<f64>, Vec<f64>) {
        let (n, m) = (self.n, self.dim());
        let mut mat = DMatrix::<f64>::zeros(m + 1, m + 1);
        for i in 0..n.saturating_sub(1) {
            mat[(i, i + 1)] = h;
        }
        if n > 0 {
            for (k, ak) in self.a.iter().enumerate() {
                mat[(n - 1, k)] = -ak * h;
            }
            mat[(n - 1, m)] = h;
        }
        for (k, ck) in self.c.iter().enumerate() {
            mat[(n, k)] = ck / self.omega0 * h;
        }
        mat[(n, m)] = (self.d - self.y_ref) / self.omega0 * h;
        let e = mat.exp();
        let mut phi = vec![0.0; m * m];
        let mut gamma = vec![0.0; m];
        for i in 0..m {
            for j in 0..m {
                phi[i * m + j] = e[(i, j)];
            }
            gamma[i] = e[(i, m)];
        }
        (phi, gamma)
    }

    fn output(&self, z: &[f64]) -> f64 {
        self.d + self.c.iter().zip(z).map(|(c, x)| c * x).sum::<f64>()
    }

    /// ẋ (scaled time) at state `z` with unit input.
    fn derivative(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n;
        if n > 0 {
            out[..n - 1].copy_from_slice(&x[1..n]);
            out[n - 1] = 1.0 - self.a.iter().zip(x).map(|(a, xi)| a * xi).sum::<f64>();
        }
    }

    /// y, dy/dt and d²y/dt² (physical time) at state `z`.
    fn output_derivatives(&self, z: &[f64]) -> (f64, f64, f64) {
        let n = self.n;
        let mut v = vec![0.0; n];
        self.derivative(&z[..n], &mut v);
        // d/dt̃ (A x + B) = A (A x + B), i.e. the companion map applied without the input.
        let mut w = vec![0.0; n];
        if n > 0 {
            w[..n - 1].copy_from_slice(&v[1..n]);
            w[n - 1] = -self.a.iter().zip(&v).map(|(a, vi)| a * vi).sum::<f64>();
        }
        let dot = |u: &[f64]| self.c.iter().zip(u).map(|(c, x)| c * x).sum::<f64>();
        (
            self.output(z),
            self.omega0 * dot(&v),
            self.omega0 * self.omega0 * dot(&w),
        )
    }
}

/// Steps x_{k+1} = Φ x_k + Γ from the state in the first row, storing every state (row k at
/// `k·dim`); `false` on a non-finite value.
fn simulate(dim: usize, phi: &[f64], gamma: &[f64], states: &mut [f64]) -> bool {
    let steps = states.len() / dim;
    for k in 1..steps {
        let (done, rest) = states.split_at_mut(k * dim);
        let prev = &done[(k - 1) * dim..];
        for (i, out) in rest[..dim].iter_mut().enumerate() {
            let row = &phi[i * dim..(i + 1) * dim];
            let mut acc = gamma[i];
            for (p, xj) in row.iter().zip(prev) {
                acc += p * xj;
            }
            *out = acc;
        }
        if rest[..dim].iter().any(|v| !v.is_finite()) {
            return false;
        }
    }
    true
}

impl TransferFunction {
    /// The unit-step response of this transfer function (zero initial state).
    ///
    /// # Errors
    /// [`FreqSpecError::UnstableLoop`] for an unstable (or marginally stable) system without an
    /// explicit horizon, or when its response overflows within the horizon;
    /// [`FreqSpecError::InvalidParameter`] (`"horizon"`) when a stable system's discretisation
    /// overflows (a horizon of very many time constants with few samples).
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
        let real = Realisation::new(self, omega0, if stable { final_value } else { 0.0 });
        let dim = real.dim();
        let mut doublings = 0;
        loop {
            let segments = match options.samples {
                Some(n) => vec![(horizon, n)],
                None => default_grid(&poles, horizon),
            };
            let total: usize = segments.iter().map(|&(_, n)| n).sum();
            let mut time = Vec::with_capacity(total + 1);
            time.push(0.0);
            let mut states = vec![0.0; (total + 1) * dim];
            let (mut start, mut first) = (0.0, 0);
            for &(end, n) in &segments {
                let dt = (end - start) / n as f64;
                let (phi, gamma) = real.discretise(omega0 * dt);
                let rows = &mut states[first * dim..(first + n + 1) * dim];
                if !simulate(dim, &phi, &gamma, rows) {
                    return Err(if stable {
                        // A stable system overflows only through an absurdly long step.
                        FreqSpecError::InvalidParameter {
                            name: "horizon",
                            value: horizon,
                            requirement: "short enough for the exact discretisation to stay finite",
                        }
                    } else {
                        unstable()
                    });
                }
                time.extend((1..=n).map(|k| if k == n { end } else { start + k as f64 * dt }));
                start = end;
                first += n;
            }
            let output = states.chunks_exact(dim).map(|z| real.output(z)).collect();
            let response = StepResponse {
                time,
                output,
                states,
                realisation: real.clone(),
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

    /// The state at time `t` (exact: the discretisation from the sample before `t`).
    fn state_at(&self, t: f64) -> Vec<f64> {
        let dim = self.realisation.dim();
        let last = self.time.len() - 1;
        let k = self
            .time
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(last);
        let z = &self.states[k * dim..(k + 1) * dim];
        let tau = self.realisation.omega0 * (t - self.time[k]);
        if tau == 0.0 {
            return z.to_vec();
        }
        let (phi, gamma) = self.realisation.discretise(tau);
        (0..dim)
            .map(|i| {
                gamma[i]
                    + phi[i * dim..(i + 1) * dim]
                        .iter()
                        .zip(z)
                        .map(|(p, x)| p * x)
                        .sum::<f64>()
            })
            .collect()
    }

    /// The exact output y(t) at any time t ≥ 0 (between samples, or past the horizon, by the
    /// exact discretisation from the sample before t); y(0) for t < 0.
    ///
    /// ```
    /// use freqspec::{StepOptions, TransferFunction};
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?;
    /// let r = g.step_response(&StepOptions::new())?;
    /// assert!((r.output_at(0.123_456) - (1.0 - (-0.123_456f64).exp())).abs() < 1e-14);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    #[must_use]
    pub fn output_at(&self, t: f64) -> f64 {
        self.realisation.output(&self.state_at(t.max(0.0)))
    }

    /// The time in [t_k, t_{k+1}] where y = `level` (y − level changes sign there), by Newton's
    /// method on the exact response, safeguarded by bisection.
    fn crossing(&self, k: usize, level: f64) -> f64 {
        let (mut a, mut b) = (self.time[k], self.time[k + 1]);
        let (fa, fb) = (self.output[k] - level, self.output[k + 1] - level);
        if fa == 0.0 {
            return a;
        }
        if fb == 0.0 {
            return b;
        }
        let rising = fb > fa;
        let width = b - a;
        let mut t = a + (b - a) * fa / (fa - fb);
        for _ in 0..30 {
            let (y, dy, _) = self.realisation.output_derivatives(&self.state_at(t));
            let f = y - level;
            if f == 0.0 {
                return t;
            }
            if (f > 0.0) == rising {
                b = t;
            } else {
                a = t;
            }
            let newton = t - f / dy;
            let next = if newton.is_finite() && newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            if (next - t).abs() <= 1e-13 * width {
                return next;
            }
            t = next;
        }
        t
    }

    /// The extremum of `sign`·y near sample `i` (an interior local maximum of the samples), by
    /// Newton's method on dy/dt = 0 from the parabola's vertex, kept within the neighbouring
    /// samples; falls back to the sample. Returns (time, value).
    fn extremum(&self, i: usize, sign: f64) -> (f64, f64) {
        let (t_i, y_i) = (self.time[i], self.output[i]);
        if i == 0 || i + 1 >= self.output.len() {
            return (t_i, y_i);
        }
        let (lo, hi) = (self.time[i - 1], self.time[i + 1]);
        let (t0, _) = refine_extremum(&self.time, &self.output, i);
        let mut t = t0;
        for _ in 0..20 {
            let (_, dy, ddy) = self.realisation.output_derivatives(&self.state_at(t));
            let next = t - dy / ddy;
            if !(next.is_finite() && next > lo && next < hi) || ddy * sign >= 0.0 {
                break;
            }
            let done = (next - t).abs() <= 1e-13 * (hi - lo);
            t = next;
            if done {
                break;
            }
        }
        let y = self.realisation.output(&self.state_at(t));
        if y * sign >= y_i * sign {
            (t, y)
        } else {
            (t_i, y_i)
        }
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
        let dim = self.realisation.dim();
        let integral = |k: usize| self.states[k * dim + dim - 1];
        let peak_abs = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let nonzero_final = yf.abs() > 1e-9 * peak_abs;

        // Peak of |y|.
        let ip = y.iter().enumerate().fold(
            0,
            |best, (i, v)| if v.abs() > y[best].abs() { i } else { best },
        );
        let (peak_time, peak) = self.extremum(ip, y[ip].signum());

        let (rise_time, overshoot_percent) = if nonzero_final {
            let sign = yf.signum();
            let level = |frac: f64| {
                let target = frac * yf;
                if y[0] * sign >= target * sign {
                    return Some(0.0);
                }
                (0..y.len() - 1)
                    .find(|&k| y[k + 1] * sign >= target * sign)
                    .map(|k| self.crossing(k, target))
            };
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
            let top = if im == ip && (y[ip] > 0.0) == (sign > 0.0) {
                peak
            } else {
                self.extremum(im, sign).1
            };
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
                let edge = if y[k] > yf { yf + band } else { yf - band };
                Some(self.crossing(k, edge))
            }
        };

        // IAE: the exact integral of y − y(∞) between consecutive sign changes (found exactly).
        // Sign changes of y − y(∞) within rounding of y(∞) (the settled tail) are not refined:
        // the area they could cancel is below 1e-12·peak·Δt per interval.
        let noise = 1e-12 * peak_abs.max(yf.abs());
        let mut iae = 0.0;
        let mut segment_start = 0.0;
        for k in 0..y.len() - 1 {
            let (a, b) = (y[k] - yf, y[k + 1] - yf);
            if b == 0.0 {
                // A sample exactly at y(∞) closes a segment.
                let at = integral(k + 1);
                iae += (at - segment_start).abs();
                segment_start = at;
            } else if a != 0.0 && (a < 0.0) != (b < 0.0) && a.abs().max(b.abs()) > noise {
                let t = self.crossing(k, yf);
                let at = self.state_at(t)[dim - 1];
                iae += (at - segment_start).abs();
                segment_start = at;
            }
        }
        let ie = integral(y.len() - 1);
        iae += (ie - segment_start).abs();

        Ok(StepMetrics {
            final_value: yf,
            peak,
            peak_time,
            rise_time,
            overshoot_percent,
            settling_time,
            iae,
            integral_error: ie,
            horizon: self.horizon(),
        })
    }
}

/// Time and value of the extremum at sample `i`, refined by the parabola through its neighbours
/// (any spacing).
fn refine_extremum(t: &[f64], y: &[f64], i: usize) -> (f64, f64) {
    if i == 0 || i + 1 >= y.len() {
        return (t[i], y[i]);
    }
    let (t0, t1, t2) = (t[i - 1], t[i], t[i + 1]);
    let (y0, y1, y2) = (y[i - 1], y[i], y[i + 1]);
    // Divided differences: y ≈ y1 + d1 (t − t1) + c (t − t1)(t − t0)... in Newton form.
    let d01 = (y1 - y0) / (t1 - t0);
    let d12 = (y2 - y1) / (t2 - t1);
    let c = (d12 - d01) / (t2 - t0);
    if c == 0.0 || !c.is_finite() {
        return (t1, y1);
    }
    // p(t) = y0 + d01 (t − t0) + c (t − t0)(t − t1); p'(t) = 0 at:
    let tv = 0.5 * (t0 + t1) - d01 / (2.0 * c);
    if tv.is_nan() || tv <= t0 || tv >= t2 {
        return (t1, y1);
    }
    (tv, y0 + d01 * (tv - t0) + c * (tv - t0) * (tv - t1))
}

/// The default time grid: segments (end time, intervals). A pole p's mode is resolved with a step
/// of at most 1/(8|p|) until it has decayed by e^{−14} (t = 14/σ_p), and no step is longer than
/// T/1000, so the grid is fine where the fast modes live and coarse where only slow ones remain.
fn default_grid(poles: &[Complex64], horizon: f64) -> Vec<(f64, usize)> {
    let expiry = |p: &Complex64| {
        if p.re < 0.0 {
            14.0 / -p.re
        } else {
            f64::INFINITY
        }
    };
    let mut ends: Vec<f64> = poles
        .iter()
        .map(expiry)
        .filter(|&e| e < horizon)
        .chain(core::iter::once(horizon))
        .collect();
    ends.sort_by(f64::total_cmp);
    ends.dedup();
    let mut segments = Vec::with_capacity(ends.len());
    let mut start = 0.0;
    for end in ends {
        let dt = poles
            .iter()
            .filter(|p| expiry(p) > start && p.norm() > 0.0)
            .map(|p| 1.0 / (8.0 * p.norm()))
            .fold(horizon / 1000.0, f64::min);
        let n = ((end - start) / dt).ceil();
        let n = if n.is_finite() {
            (n as usize).clamp(1, MAX_STEP_SAMPLES)
        } else {
            1
        };
        segments.push((end, n));
        start = end;
    }
    segments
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
