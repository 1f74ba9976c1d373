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
//! matrix exponential is the scaling-and-squaring Padé algorithm of N. J. Higham, *SIAM J.
//! Matrix Anal. Appl.* 26 (2005) 1179–1193, on reusable buffers. The samples are therefore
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
//! **Storage.** [`StepWorkspace`] computes the metrics without storing the samples: the
//! response is simulated twice (the second pass with the settling band known), and the
//! refinements use the two samples around them, kept as they stream past; so once sized for an
//! order it allocates nothing, however many samples a response needs (the tuning objectives'
//! hot path). [`StepResponse::metrics`] runs the same passes over its stored samples: the two
//! give the same bits (tested).
//!
//! **Stability.** A response is stable when every pole has Re p < −10⁻⁹·|p| (marginal poles count
//! as unstable). Without an explicit horizon an unstable system gives
//! [`FreqSpecError::UnstableLoop`]; with one, the diverging samples are returned as long as they
//! stay finite, and [`StepResponse::metrics`] gives the same error.

use crate::error::{FreqSpecError, Result};
use crate::lti::{add_desc_into, cancel_origin, feedback};
use crate::poly::RootScratch;
use crate::tf::{TransferFunction, convolve_into, roots_into};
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

/// The scaling-and-squaring matrix exponential with Padé approximants of degree 3, 5, 7, 9 or
/// 13 chosen by the 1-norm (N. J. Higham, "The scaling and squaring method for the matrix
/// exponential revisited", *SIAM J. Matrix Anal. Appl.* 26 (2005) 1179–1193, Algorithm 2.3 and
/// Table 2.3), on reusable row-major buffers: no allocation once sized.
#[derive(Debug, Clone, Default, PartialEq)]
struct Expm {
    a: Vec<f64>,
    a2: Vec<f64>,
    a4: Vec<f64>,
    a6: Vec<f64>,
    a8: Vec<f64>,
    t: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
    piv: Vec<usize>,
}

/// θ_m of Higham (2005), Table 2.3: the largest 1-norm for which the Padé approximant r_m is
/// accurate to unit roundoff.
const THETA: [(usize, f64); 4] = [
    (3, 1.495_585_217_958_292e-2),
    (5, 2.539_398_330_063_23e-1),
    (7, 9.504_178_996_162_932e-1),
    (9, 2.097_847_961_257_068e0),
];
const THETA_13: f64 = 5.371_920_351_148_152;
/// Most squarings [`Expm::exp`] performs: beyond them (‖M‖₁ > θ₁₃·2¹⁰⁰ ≈ 6.8e30, a step of that
/// many time constants) rounding swamps the result, and the exponential is refused (NaN, which
/// the step response reports as its horizon error). `nalgebra`'s algorithm, used before, failed
/// near the same size (its norm estimates overflow).
const MAX_SQUARINGS: i32 = 100;
const PADE_3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const PADE_5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const PADE_7: [f64; 8] = [
    17_297_280.0,
    8_648_640.0,
    1_995_840.0,
    277_200.0,
    25_200.0,
    1_512.0,
    56.0,
    1.0,
];
const PADE_9: [f64; 10] = [
    17_643_225_600.0,
    8_821_612_800.0,
    2_075_673_600.0,
    302_702_400.0,
    30_270_240.0,
    2_162_160.0,
    110_880.0,
    3_960.0,
    90.0,
    1.0,
];
const PADE_13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// out = x·y (m × m, row-major).
fn matmul(m: usize, x: &[f64], y: &[f64], out: &mut [f64]) {
    out[..m * m].fill(0.0);
    for i in 0..m {
        let row = &mut out[i * m..(i + 1) * m];
        for k in 0..m {
            let xik = x[i * m + k];
            if xik == 0.0 {
                continue;
            }
            for (o, yk) in row.iter_mut().zip(&y[k * m..(k + 1) * m]) {
                *o += xik * yk;
            }
        }
    }
}

fn one_norm(m: usize, x: &[f64]) -> f64 {
    (0..m)
        .map(|j| (0..m).map(|i| x[i * m + j].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

impl Expm {
    fn resize(&mut self, m: usize) {
        for b in [
            &mut self.a,
            &mut self.a2,
            &mut self.a4,
            &mut self.a6,
            &mut self.a8,
            &mut self.t,
            &mut self.u,
            &mut self.v,
        ] {
            b.clear();
            b.resize(m * m, 0.0);
        }
        self.piv.clear();
        self.piv.resize(m, 0);
    }

    /// out = e^x (m × m, row-major; m ≥ 1).
    fn exp(&mut self, m: usize, x: &[f64], out: &mut [f64]) {
        if m == 1 {
            out[0] = x[0].exp();
            return;
        }
        self.resize(m);
        let norm = one_norm(m, x);
        self.a.copy_from_slice(&x[..m * m]);
        let mut squarings = 0;
        if let Some(&(order, _)) = THETA.iter().find(|&&(_, theta)| norm <= theta) {
            let b: &[f64] = match order {
                3 => &PADE_3,
                5 => &PADE_5,
                7 => &PADE_7,
                _ => &PADE_9,
            };
            matmul(m, &self.a, &self.a, &mut self.a2);
            let q = order / 2;
            if q >= 2 {
                matmul(m, &self.a2, &self.a2, &mut self.a4);
            }
            if q >= 3 {
                matmul(m, &self.a4, &self.a2, &mut self.a6);
            }
            if q >= 4 {
                matmul(m, &self.a6, &self.a2, &mut self.a8);
            }
            let powers = [&self.a2, &self.a4, &self.a6, &self.a8];
            // t = Σ b_{2j+1} A^{2j}, v = Σ b_{2j} A^{2j} (A⁰ = I).
            for (idx, (t, v)) in self.t.iter_mut().zip(self.v.iter_mut()).enumerate() {
                let diag = if idx / m == idx % m { 1.0 } else { 0.0 };
                let (mut st, mut sv) = (b[1] * diag, b[0] * diag);
                for (j, p) in powers.iter().enumerate().take(q) {
                    st += b[2 * j + 3] * p[idx];
                    sv += b[2 * j + 2] * p[idx];
                }
                *t = st;
                *v = sv;
            }
            matmul(m, &self.a, &self.t, &mut self.u);
        } else {
            // Scale A by 2^-s so that ‖A‖₁ ≤ θ₁₃, then square s times.
            let s = (norm / THETA_13).log2().ceil();
            squarings = if s > 0.0 { s as i32 } else { 0 };
            if squarings > MAX_SQUARINGS {
                out[..m * m].fill(f64::NAN);
                return;
            }
            let scale = 2f64.powi(-squarings);
            self.a.iter_mut().for_each(|v| *v *= scale);
            let b = &PADE_13;
            matmul(m, &self.a, &self.a, &mut self.a2);
            matmul(m, &self.a2, &self.a2, &mut self.a4);
            matmul(m, &self.a4, &self.a2, &mut self.a6);
            // t = b13 A6 + b11 A4 + b9 A2 (in a8), then t = A6·t + b7 A6 + b5 A4 + b3 A2 + b1 I.
            for idx in 0..m * m {
                self.a8[idx] = b[13] * self.a6[idx] + b[11] * self.a4[idx] + b[9] * self.a2[idx];
            }
            matmul(m, &self.a6, &self.a8, &mut self.t);
            for idx in 0..m * m {
                let diag = if idx / m == idx % m { 1.0 } else { 0.0 };
                self.t[idx] +=
                    b[7] * self.a6[idx] + b[5] * self.a4[idx] + b[3] * self.a2[idx] + b[1] * diag;
            }
            matmul(m, &self.a, &self.t, &mut self.u);
            for idx in 0..m * m {
                self.a8[idx] = b[12] * self.a6[idx] + b[10] * self.a4[idx] + b[8] * self.a2[idx];
            }
            matmul(m, &self.a6, &self.a8, &mut self.v);
            for idx in 0..m * m {
                let diag = if idx / m == idx % m { 1.0 } else { 0.0 };
                self.v[idx] +=
                    b[6] * self.a6[idx] + b[4] * self.a4[idx] + b[2] * self.a2[idx] + b[0] * diag;
            }
        }
        // Solve (V − U) X = (V + U): q in t, p in out.
        for (idx, o) in out[..m * m].iter_mut().enumerate() {
            let (u, v) = (self.u[idx], self.v[idx]);
            self.t[idx] = v - u;
            *o = v + u;
        }
        lu_solve(m, &mut self.t, &mut self.piv, out);
        for _ in 0..squarings {
            matmul(m, out, out, &mut self.a2);
            out[..m * m].copy_from_slice(&self.a2);
        }
    }
}

/// Solves Q X = P in place (X into `p`) by LU with partial pivoting of `q` (m × m, row-major).
fn lu_solve(m: usize, q: &mut [f64], piv: &mut [usize], p: &mut [f64]) {
    for k in 0..m {
        let (mut best, mut big) = (k, q[k * m + k].abs());
        for i in k + 1..m {
            let v = q[i * m + k].abs();
            if v > big {
                (best, big) = (i, v);
            }
        }
        piv[k] = best;
        if best != k {
            for j in 0..m {
                q.swap(k * m + j, best * m + j);
                p.swap(k * m + j, best * m + j);
            }
        }
        let pivot = q[k * m + k];
        if pivot == 0.0 {
            continue;
        }
        for i in k + 1..m {
            let f = q[i * m + k] / pivot;
            if f == 0.0 {
                continue;
            }
            q[i * m + k] = f;
            for j in k + 1..m {
                q[i * m + j] -= f * q[k * m + j];
            }
            for j in 0..m {
                p[i * m + j] -= f * p[k * m + j];
            }
        }
    }
    // Back substitution, column by column of P.
    for i in (0..m).rev() {
        let pivot = q[i * m + i];
        for j in 0..m {
            let mut acc = p[i * m + j];
            for k in i + 1..m {
                acc -= q[i * m + k] * p[k * m + j];
            }
            p[i * m + j] = acc / pivot;
        }
    }
}

/// The controllable canonical realisation of a transfer function in scaled time t̃ = ω₀ t, with
/// one more state I, dI/dt̃ = (y − y_ref)/ω₀, so that I(t) = ∫₀ᵗ (y − y_ref) dt exactly.
#[derive(Debug, Clone, Default, PartialEq)]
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

/// Storage of one exact discretisation: the augmented matrix, its exponential and the
/// exponential's own buffers.
#[derive(Debug, Clone, Default, PartialEq)]
struct Discretiser {
    mat: Vec<f64>,
    exp: Vec<f64>,
    expm: Expm,
}

impl Realisation {
    /// Realises num/den (highest power first, den trimmed).
    fn set(&mut self, num: &[f64], den: &[f64], omega0: f64, y_ref: f64) {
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
        self.a.clear();
        self.a.extend((0..n).map(|k| scaled(den, k)));
        let d = scaled(num, n);
        self.c.clear();
        for k in 0..n {
            let v = scaled(num, k) - d * self.a[k];
            self.c.push(v);
        }
        self.n = n;
        self.d = d;
        self.omega0 = omega0;
        self.y_ref = y_ref;
    }

    /// Number of states including the integral.
    fn dim(&self) -> usize {
        self.n + 1
    }

    /// Exact discretisation over a scaled step h̃ for a unit step input: Φ (row-major) into
    /// `phi`, Γ into `gamma`.
    fn discretise(&self, h: f64, s: &mut Discretiser, phi: &mut Vec<f64>, gamma: &mut Vec<f64>) {
        let (n, m) = (self.n, self.dim());
        let size = m + 1;
        let mat = &mut s.mat;
        mat.clear();
        mat.resize(size * size, 0.0);
        let at = |i: usize, j: usize| i * size + j;
        for i in 0..n.saturating_sub(1) {
            mat[at(i, i + 1)] = h;
        }
        if n > 0 {
            for (k, ak) in self.a.iter().enumerate() {
                mat[at(n - 1, k)] = -ak * h;
            }
            mat[at(n - 1, m)] = h;
        }
        for (k, ck) in self.c.iter().enumerate() {
            mat[at(n, k)] = ck / self.omega0 * h;
        }
        mat[at(n, m)] = (self.d - self.y_ref) / self.omega0 * h;
        s.exp.clear();
        s.exp.resize(size * size, 0.0);
        s.expm.exp(size, mat, &mut s.exp);
        phi.clear();
        gamma.clear();
        for i in 0..m {
            phi.extend_from_slice(&s.exp[at(i, 0)..at(i, m)]);
            gamma.push(s.exp[at(i, m)]);
        }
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

    /// y, dy/dt and d²y/dt² (physical time) at state `z` (`v`, `w`: n-long scratch).
    fn output_derivatives(&self, z: &[f64], v: &mut [f64], w: &mut [f64]) -> (f64, f64, f64) {
        let n = self.n;
        self.derivative(&z[..n], v);
        // d/dt̃ (A x + B) = A (A x + B), i.e. the companion map applied without the input.
        if n > 0 {
            w[..n - 1].copy_from_slice(&v[1..n]);
            w[n - 1] = -self
                .a
                .iter()
                .zip(v.iter())
                .map(|(a, vi)| a * vi)
                .sum::<f64>();
        }
        let dot = |u: &[f64]| self.c.iter().zip(u).map(|(c, x)| c * x).sum::<f64>();
        (
            self.output(z),
            self.omega0 * dot(v),
            self.omega0 * self.omega0 * dot(w),
        )
    }
}

/// One step x_{k+1} = Φ x_k + Γ; `false` on a non-finite value.
fn advance(dim: usize, phi: &[f64], gamma: &[f64], prev: &[f64], out: &mut [f64]) -> bool {
    for (i, o) in out[..dim].iter_mut().enumerate() {
        let row = &phi[i * dim..(i + 1) * dim];
        let mut acc = gamma[i];
        for (p, xj) in row.iter().zip(prev) {
            acc += p * xj;
        }
        *o = acc;
    }
    out[..dim].iter().all(|v| v.is_finite())
}

/// Scratch of the exact evaluation between samples (crossings, extrema).
#[derive(Debug, Clone, Default, PartialEq)]
struct Evaluator {
    disc: Discretiser,
    phi: Vec<f64>,
    gamma: Vec<f64>,
    z: Vec<f64>,
    v: Vec<f64>,
    w: Vec<f64>,
}

/// Two consecutive samples k, k + 1 (time, output, state), or the samples i − 1, i of an
/// extremum with the time of i + 1.
#[derive(Debug, Clone, Default, PartialEq)]
struct Window {
    t: [f64; 3],
    y: [f64; 3],
    z0: Vec<f64>,
    z1: Vec<f64>,
    /// Index of the middle (extremum) or first (interval) sample.
    index: usize,
    /// Whether the third sample is still to come.
    pending: bool,
    set: bool,
}

impl Window {
    fn fill(&mut self, index: usize, prev: &Sample<'_>, cur: &Sample<'_>) {
        self.index = index;
        self.t[0] = prev.t;
        self.t[1] = cur.t;
        self.y[0] = prev.y;
        self.y[1] = cur.y;
        self.z0.clear();
        self.z0.extend_from_slice(prev.z);
        self.z1.clear();
        self.z1.extend_from_slice(cur.z);
        self.pending = true;
        self.set = true;
    }
}

/// One sample as the passes see it.
#[derive(Debug, Clone, Copy)]
struct Sample<'a> {
    t: f64,
    y: f64,
    z: &'a [f64],
}

impl Evaluator {
    /// The state at time `t` from the sample window (t_a, z_a), (t_b, z_b), t_a ≤ t (exact: the
    /// discretisation from the later sample not after t), into `self.z`.
    fn state_at(&mut self, real: &Realisation, t: f64, ta: f64, za: &[f64], tb: f64, zb: &[f64]) {
        let (t0, z) = if t >= tb { (tb, zb) } else { (ta, za) };
        let dim = real.dim();
        self.z.clear();
        let tau = real.omega0 * (t - t0);
        if tau == 0.0 {
            self.z.extend_from_slice(z);
            return;
        }
        real.discretise(tau, &mut self.disc, &mut self.phi, &mut self.gamma);
        for i in 0..dim {
            let v = self.gamma[i]
                + self.phi[i * dim..(i + 1) * dim]
                    .iter()
                    .zip(z)
                    .map(|(p, x)| p * x)
                    .sum::<f64>();
            self.z.push(v);
        }
    }

    fn derivatives(&mut self, real: &Realisation) -> (f64, f64, f64) {
        let n = real.n;
        self.v.resize(n, 0.0);
        self.w.resize(n, 0.0);
        real.output_derivatives(&self.z, &mut self.v, &mut self.w)
    }

    /// The time in [t_a, t_b] where y = `level` (y − level changes sign there), by Newton's
    /// method on the exact response, safeguarded by bisection.
    fn crossing(
        &mut self,
        real: &Realisation,
        (ta, ya, za): (f64, f64, &[f64]),
        (tb, yb, zb): (f64, f64, &[f64]),
        level: f64,
    ) -> f64 {
        let (mut a, mut b) = (ta, tb);
        let (fa, fb) = (ya - level, yb - level);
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
            self.state_at(real, t, ta, za, tb, zb);
            let (y, dy, _) = self.derivatives(real);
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

    /// The extremum of `sign`·y near sample `w.index` (an interior local maximum of the
    /// samples), by Newton's method on dy/dt = 0 from the parabola's vertex, kept within the
    /// neighbouring samples; falls back to the sample. Returns (time, value).
    fn extremum(&mut self, real: &Realisation, w: &Window, last: usize, sign: f64) -> (f64, f64) {
        let (t_i, y_i) = (w.t[1], w.y[1]);
        if w.index == 0 || w.index >= last {
            return (t_i, y_i);
        }
        let (lo, hi) = (w.t[0], w.t[2]);
        let (t0, _) = refine_extremum(&w.t, &w.y, 1);
        let mut t = t0;
        for _ in 0..20 {
            self.state_at(real, t, w.t[0], &w.z0, w.t[1], &w.z1);
            let (_, dy, ddy) = self.derivatives(real);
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
        self.state_at(real, t, w.t[0], &w.z0, w.t[1], &w.z1);
        let y = real.output(&self.z);
        if y * sign >= y_i * sign {
            (t, y)
        } else {
            (t_i, y_i)
        }
    }
}

/// What the first pass over the samples finds: the peak of |y| and of sgn(y(∞))·y with their
/// neighbourhoods, the last output, the number of samples.
#[derive(Debug, Clone, Default, PartialEq)]
struct FirstPass {
    peak_abs: f64,
    /// |y| peak (first index of the largest |y|).
    ip: Window,
    ip_abs: f64,
    /// sgn(y(∞))·y peak.
    im: Window,
    im_val: f64,
    sign: f64,
    y0: f64,
    last_y: f64,
    count: usize,
    prev_t: f64,
    prev_y: f64,
    prev_z: Vec<f64>,
}

impl FirstPass {
    fn start(&mut self, sign: f64) {
        self.peak_abs = 0.0;
        self.ip.set = false;
        self.im.set = false;
        self.sign = sign;
        self.count = 0;
    }

    fn push(&mut self, s: Sample<'_>) {
        let i = self.count;
        self.peak_abs = self.peak_abs.max(s.y.abs());
        for w in [&mut self.ip, &mut self.im] {
            if w.pending {
                w.t[2] = s.t;
                w.y[2] = s.y;
                w.pending = false;
            }
        }
        let prev = Sample {
            t: self.prev_t,
            y: self.prev_y,
            z: &self.prev_z,
        };
        if i == 0 {
            self.y0 = s.y;
            self.ip.fill(0, &s, &s);
            self.im.fill(0, &s, &s);
            self.ip_abs = s.y.abs();
            self.im_val = s.y * self.sign;
        } else {
            if s.y.abs() > self.ip_abs {
                self.ip.fill(i, &prev, &s);
                self.ip_abs = s.y.abs();
            }
            if s.y * self.sign > self.im_val {
                self.im.fill(i, &prev, &s);
                self.im_val = s.y * self.sign;
            }
        }
        self.last_y = s.y;
        self.prev_t = s.t;
        self.prev_y = s.y;
        self.prev_z.clear();
        self.prev_z.extend_from_slice(s.z);
        self.count += 1;
    }

    /// The half-width of the settling band: 2 % of |y(∞)|, or of the peak when y(∞) = 0.
    fn band(&self, yf: f64) -> f64 {
        if yf.abs() > 1e-9 * self.peak_abs {
            0.02 * yf.abs()
        } else {
            0.02 * self.peak_abs
        }
    }

    fn settled(&self, yf: f64) -> bool {
        (self.last_y - yf).abs() <= self.band(yf)
    }
}

/// The second pass: rise-time levels, the last exit from the band, the IAE's sign changes.
#[derive(Debug, Clone, Default, PartialEq)]
struct SecondPass {
    levels: [Option<f64>; 2],
    resolved: [bool; 2],
    /// The last sample outside the band and the one after it.
    exit: Window,
    iae: f64,
    segment_start: f64,
    last_integral: f64,
    prev_t: f64,
    prev_y: f64,
    prev_z: Vec<f64>,
    count: usize,
}

/// The metrics from the samples, in two passes (`first` done; `second` replays the samples
/// through `push`): see [`StepResponse::metrics`].
struct MetricsRun<'a> {
    real: &'a Realisation,
    yf: f64,
    band: f64,
    noise: f64,
    nonzero_final: bool,
    sign: f64,
}

impl<'a> MetricsRun<'a> {
    fn new(real: &'a Realisation, first: &FirstPass, yf: f64) -> Self {
        let peak_abs = first.peak_abs;
        Self {
            real,
            yf,
            band: first.band(yf),
            noise: 1e-12 * peak_abs.max(yf.abs()),
            nonzero_final: yf.abs() > 1e-9 * peak_abs,
            sign: yf.signum(),
        }
    }

    fn start(&self, second: &mut SecondPass, y0: f64) {
        second.levels = [None; 2];
        second.resolved = [false; 2];
        for (k, frac) in [0.1, 0.9].into_iter().enumerate() {
            let target = frac * self.yf;
            if y0 * self.sign >= target * self.sign {
                second.levels[k] = Some(0.0);
                second.resolved[k] = true;
            }
        }
        second.exit.set = false;
        second.exit.pending = false;
        second.iae = 0.0;
        second.segment_start = 0.0;
        second.count = 0;
    }

    fn push(&self, p: &mut SecondPass, ev: &mut Evaluator, s: Sample<'_>) {
        let dim = self.real.dim();
        let yf = self.yf;
        if p.exit.pending {
            p.exit.t[1] = s.t;
            p.exit.y[1] = s.y;
            p.exit.z1.clear();
            p.exit.z1.extend_from_slice(s.z);
            p.exit.pending = false;
        }
        if p.count > 0 {
            let a = (p.prev_t, p.prev_y, &p.prev_z[..]);
            let b = (s.t, s.y, s.z);
            if self.nonzero_final {
                for (k, frac) in [0.1, 0.9].into_iter().enumerate() {
                    let target = frac * yf;
                    if !p.resolved[k] && s.y * self.sign >= target * self.sign {
                        p.levels[k] = Some(ev.crossing(self.real, a, b, target));
                        p.resolved[k] = true;
                    }
                }
            }
            // IAE: the exact integral of y − y(∞) between consecutive sign changes.
            let (ea, eb) = (p.prev_y - yf, s.y - yf);
            if eb == 0.0 {
                let at = s.z[dim - 1];
                p.iae += (at - p.segment_start).abs();
                p.segment_start = at;
            } else if ea != 0.0 && (ea < 0.0) != (eb < 0.0) && ea.abs().max(eb.abs()) > self.noise {
                let t = ev.crossing(self.real, a, b, yf);
                ev.state_at(self.real, t, a.0, a.2, b.0, b.2);
                let at = ev.z[dim - 1];
                p.iae += (at - p.segment_start).abs();
                p.segment_start = at;
            }
        }
        if (s.y - yf).abs() > self.band {
            let w = &mut p.exit;
            w.index = p.count;
            w.t[0] = s.t;
            w.y[0] = s.y;
            w.z0.clear();
            w.z0.extend_from_slice(s.z);
            w.pending = true;
            w.set = true;
        }
        p.last_integral = s.z[dim - 1];
        p.prev_t = s.t;
        p.prev_y = s.y;
        p.prev_z.clear();
        p.prev_z.extend_from_slice(s.z);
        p.count += 1;
    }

    fn finish(
        &self,
        first: &FirstPass,
        p: &mut SecondPass,
        ev: &mut Evaluator,
        horizon: f64,
    ) -> StepMetrics {
        let last = first.count - 1;
        let (peak_time, peak) = ev.extremum(self.real, &first.ip, last, first.ip.y[1].signum());
        let (rise_time, overshoot_percent) = if self.nonzero_final {
            let rise = match (p.levels[0], p.levels[1]) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            };
            let same = first.im.index == first.ip.index;
            let top = if same && (first.ip.y[1] > 0.0) == (self.sign > 0.0) {
                peak
            } else {
                ev.extremum(self.real, &first.im, last, self.sign).1
            };
            let over = (100.0 * (top * self.sign - self.yf.abs()) / self.yf.abs()).max(0.0);
            (rise, Some(over))
        } else {
            (None, None)
        };
        let settling_time = if !p.exit.set {
            Some(0.0)
        } else if p.exit.index == last {
            None
        } else {
            let w = &p.exit;
            let edge = if w.y[0] > self.yf {
                self.yf + self.band
            } else {
                self.yf - self.band
            };
            Some(ev.crossing(
                self.real,
                (w.t[0], w.y[0], &w.z0),
                (w.t[1], w.y[1], &w.z1),
                edge,
            ))
        };
        let ie = p.last_integral;
        let iae = p.iae + (ie - p.segment_start).abs();
        StepMetrics {
            final_value: self.yf,
            peak,
            peak_time,
            rise_time,
            overshoot_percent,
            settling_time,
            iae,
            integral_error: ie,
            horizon,
        }
    }
}

/// The time grid, the step's discretisation and the running state of a simulation.
#[derive(Debug, Clone, Default, PartialEq)]
struct Simulator {
    segments: Vec<(f64, usize)>,
    ends: Vec<f64>,
    disc: Discretiser,
    phi: Vec<f64>,
    gamma: Vec<f64>,
    z: Vec<f64>,
    next: Vec<f64>,
}

impl Simulator {
    /// The segments for `horizon` (`samples` intervals, or the default grid).
    fn plan(&mut self, poles: &[Complex64], horizon: f64, samples: Option<usize>) {
        self.segments.clear();
        match samples {
            Some(n) => self.segments.push((horizon, n)),
            None => default_grid(poles, horizon, &mut self.ends, &mut self.segments),
        }
    }

    /// Runs the planned grid from the zero state, calling `visit` with every sample in order;
    /// `false` (and stops) on a non-finite state.
    fn run(&mut self, real: &Realisation, mut visit: impl FnMut(Sample<'_>)) -> bool {
        let dim = real.dim();
        self.z.clear();
        self.z.resize(dim, 0.0);
        self.next.clear();
        self.next.resize(dim, 0.0);
        visit(Sample {
            t: 0.0,
            y: real.output(&self.z),
            z: &self.z,
        });
        let mut start = 0.0;
        for s in 0..self.segments.len() {
            let (end, n) = self.segments[s];
            let dt = (end - start) / n as f64;
            real.discretise(
                real.omega0 * dt,
                &mut self.disc,
                &mut self.phi,
                &mut self.gamma,
            );
            for k in 1..=n {
                if !advance(dim, &self.phi, &self.gamma, &self.z, &mut self.next) {
                    return false;
                }
                core::mem::swap(&mut self.z, &mut self.next);
                let t = if k == n { end } else { start + k as f64 * dt };
                visit(Sample {
                    t,
                    y: real.output(&self.z),
                    z: &self.z,
                });
            }
            start = end;
        }
        true
    }

    fn total(&self) -> usize {
        self.segments.iter().map(|&(_, n)| n).sum()
    }
}

/// Which closed-loop step [`StepWorkspace::loop_step`] computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepInput {
    /// A unit setpoint step: T = CG/(1 + CG) ([`reference_step`]).
    Reference,
    /// A unit step added to the plant input: G/(1 + CG) ([`load_disturbance_step`]).
    LoadDisturbance,
}

/// Reusable storage of step-response metrics: the closed loop's polynomials and poles, the
/// realisation, the exact discretisation (its own matrix exponential), and the samples as they
/// stream past (two passes; no sample is stored). Once it has computed the metrics of a system
/// of some order, computing those of systems of no higher order allocates nothing, whatever the
/// number of samples. The metrics are those of [`StepResponse::metrics`], bit for bit.
///
/// ```
/// use freqspec::{StepInput, StepOptions, StepWorkspace, TransferFunction, reference_step};
/// let plant = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0])?;
/// let mut ws = StepWorkspace::with_order(5);
/// for kp in [1.0, 2.0] {
///     // C = Kp (1 + 1/s + 0.5 s)/(0.05 s + 1) = (0.5 Kp s² + Kp s + Kp)/(0.05 s² + s).
///     let (num, den) = ([0.5 * kp, kp, kp], [0.05, 1.0, 0.0]);
///     let g = [plant.numerator(), plant.denominator()];
///     let m = ws.loop_step(StepInput::Reference, [&num, &den], g, &StepOptions::new(), |_, _| {})?;
///     let c = TransferFunction::new(&num, &den)?;
///     assert_eq!(m, reference_step(&c, &plant, &StepOptions::new())?.metrics()?);
/// }
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepWorkspace {
    cn: Vec<f64>,
    cd: Vec<f64>,
    gn: Vec<f64>,
    gd: Vec<f64>,
    ln: Vec<f64>,
    ld: Vec<f64>,
    t1: Vec<f64>,
    t2: Vec<f64>,
    num: Vec<f64>,
    den: Vec<f64>,
    roots: RootScratch,
    poles: Vec<Complex64>,
    real: Realisation,
    sim: Simulator,
    eval: Evaluator,
    first: FirstPass,
    second: SecondPass,
}

/// Removes leading zeros in place, with [`TransferFunction::new`]'s checks.
fn trim_in_place(which: &'static str, p: &mut Vec<f64>) -> Result<()> {
    let first = crate::tf::leading_zeros(which, p)?;
    p.drain(..first);
    Ok(())
}

/// `num`/`den` as [`TransferFunction::new`] would hold them (trimmed, checked, proper).
fn checked(num: &mut Vec<f64>, den: &mut Vec<f64>) -> Result<()> {
    trim_in_place("numerator", num)?;
    trim_in_place("denominator", den)?;
    if num.len() > den.len() {
        return Err(FreqSpecError::ImproperTransferFunction {
            numerator_degree: num.len() - 1,
            denominator_degree: den.len() - 1,
        });
    }
    Ok(())
}

/// Capacity for at least `n` elements.
fn grow<T>(v: &mut Vec<T>, n: usize) {
    v.reserve(n.saturating_sub(v.len()));
}

impl Discretiser {
    fn reserve(&mut self, dim: usize) {
        let size = (dim + 1) * (dim + 1);
        grow(&mut self.mat, size);
        grow(&mut self.exp, size);
        let e = &mut self.expm;
        for b in [
            &mut e.a, &mut e.a2, &mut e.a4, &mut e.a6, &mut e.a8, &mut e.t, &mut e.u, &mut e.v,
        ] {
            grow(b, size);
        }
        grow(&mut e.piv, dim + 1);
    }
}

impl Simulator {
    fn reserve(&mut self, poles: usize, dim: usize) {
        grow(&mut self.segments, poles + 1);
        grow(&mut self.ends, poles + 1);
        self.disc.reserve(dim);
        grow(&mut self.phi, dim * dim);
        grow(&mut self.gamma, dim);
        grow(&mut self.z, dim);
        grow(&mut self.next, dim);
    }
}

impl Evaluator {
    fn reserve(&mut self, dim: usize) {
        self.disc.reserve(dim);
        grow(&mut self.phi, dim * dim);
        grow(&mut self.gamma, dim);
        grow(&mut self.z, dim);
        grow(&mut self.v, dim);
        grow(&mut self.w, dim);
    }
}

fn set(buf: &mut Vec<f64>, p: &[f64]) {
    buf.clear();
    buf.extend_from_slice(p);
}

impl StepWorkspace {
    /// An empty workspace (allocates on first use).
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// A workspace with room for systems of denominator degree up to `order` (e.g. deg C +
    /// deg G for a loop): no allocation on any later call for such systems.
    #[must_use]
    pub fn with_order(order: usize) -> Self {
        let mut ws = Self::new();
        ws.reserve(order);
        ws
    }

    /// Makes room for systems of denominator degree up to `order` (allocates only when the
    /// workspace is smaller).
    pub fn reserve(&mut self, order: usize) {
        let (n, dim) = (order + 1, order + 1);
        for b in [
            &mut self.cn,
            &mut self.cd,
            &mut self.gn,
            &mut self.gd,
            &mut self.ln,
            &mut self.ld,
            &mut self.t1,
            &mut self.t2,
            &mut self.num,
            &mut self.den,
        ] {
            grow(b, n + 1);
        }
        self.roots.reserve(n);
        grow(&mut self.poles, n);
        grow(&mut self.real.a, n);
        grow(&mut self.real.c, n);
        self.sim.reserve(n, dim);
        self.eval.reserve(dim);
        for w in [
            &mut self.first.ip,
            &mut self.first.im,
            &mut self.second.exit,
        ] {
            grow(&mut w.z0, dim);
            grow(&mut w.z1, dim);
        }
        grow(&mut self.first.prev_z, dim);
        grow(&mut self.second.prev_z, dim);
    }

    /// The metrics of the unit-step response of `system` (as
    /// `system.step_response(options)?.metrics()`, bit for bit).
    ///
    /// # Errors
    /// As [`TransferFunction::step_response`] and [`StepResponse::metrics`].
    pub fn metrics(
        &mut self,
        system: &TransferFunction,
        options: &StepOptions,
    ) -> Result<StepMetrics> {
        set(&mut self.num, system.numerator());
        set(&mut self.den, system.denominator());
        self.run(options, |_, _| {})
    }

    /// The metrics of a closed-loop step of the unity negative-feedback loop of the controller
    /// `controller` = [numerator, denominator] and the plant `plant` = [numerator, denominator]
    /// (coefficients highest power first), as [`reference_step`] or [`load_disturbance_step`]
    /// of the two transfer functions followed by [`StepResponse::metrics`], bit for bit.
    /// `visit(t, y)` sees every sample of the final response in order (e.g. for an ITAE).
    ///
    /// # Errors
    /// As [`TransferFunction::new`] for the two factors and the closed loop, [`feedback`],
    /// [`TransferFunction::step_response`] and [`StepResponse::metrics`].
    pub fn loop_step(
        &mut self,
        input: StepInput,
        controller: [&[f64]; 2],
        plant: [&[f64]; 2],
        options: &StepOptions,
        visit: impl FnMut(f64, f64),
    ) -> Result<StepMetrics> {
        set(&mut self.cn, controller[0]);
        set(&mut self.cd, controller[1]);
        checked(&mut self.cn, &mut self.cd)?;
        set(&mut self.gn, plant[0]);
        set(&mut self.gd, plant[1]);
        checked(&mut self.gn, &mut self.gd)?;
        match input {
            StepInput::Reference => {
                // L = C·G (TransferFunction::series), then L/(1 + L) (closed_loop).
                convolve_into(&self.cn, &self.gn, &mut self.ln);
                convolve_into(&self.cd, &self.gd, &mut self.ld);
                checked(&mut self.ln, &mut self.ld)?;
                convolve_into(&self.ln, &[1.0], &mut self.num);
                convolve_into(&self.ld, &[1.0], &mut self.t1);
                convolve_into(&self.ln, &[1.0], &mut self.t2);
            }
            StepInput::LoadDisturbance => {
                // feedback(G, C) = Ng·Dc / (Dg·Dc + Ng·Nc).
                convolve_into(&self.gn, &self.cd, &mut self.num);
                convolve_into(&self.gd, &self.cd, &mut self.t1);
                convolve_into(&self.gn, &self.cn, &mut self.t2);
            }
        }
        add_desc_into(&self.t1, &self.t2, &mut self.den);
        cancel_origin(&mut self.num, &mut self.den);
        checked(&mut self.num, &mut self.den)?;
        self.run(options, visit)
    }

    /// The metrics of `self.num`/`self.den` (trimmed, proper).
    fn run(
        &mut self,
        options: &StepOptions,
        mut visit: impl FnMut(f64, f64),
    ) -> Result<StepMetrics> {
        roots_into(&self.den, &mut self.roots, &mut self.poles);
        let poles = &self.poles;
        if !is_stable(poles) {
            // No metrics for an unstable system, with or without a horizon.
            return Err(FreqSpecError::UnstableLoop {
                max_real_part: max_real_part(poles),
            });
        }
        let (omega0, mut horizon, auto) = time_scales(poles, options);
        let final_value = dc_gain_of(&self.num, &self.den);
        self.real.set(&self.num, &self.den, omega0, final_value);
        let real = &self.real;
        let sign = final_value.signum();
        let mut doublings = 0;
        loop {
            self.sim.plan(poles, horizon, options.samples);
            let first = &mut self.first;
            first.start(sign);
            if !self.sim.run(real, |s| first.push(s)) {
                return Err(overflow(horizon));
            }
            if !auto || doublings == 3 || first.settled(final_value) {
                break;
            }
            horizon *= 2.0;
            doublings += 1;
        }
        let run = MetricsRun::new(real, &self.first, final_value);
        let (second, eval) = (&mut self.second, &mut self.eval);
        run.start(second, self.first.y0);
        self.sim.run(real, |s| {
            visit(s.t, s.y);
            run.push(second, eval, s);
        });
        Ok(run.finish(&self.first, second, eval, horizon))
    }
}

/// A stable system's discretisation overflowing: only through an absurdly long step.
fn overflow(horizon: f64) -> FreqSpecError {
    FreqSpecError::InvalidParameter {
        name: "horizon",
        value: horizon,
        requirement: "short enough for the exact discretisation to stay finite",
    }
}

/// ω₀ (the largest pole modulus, 1 without poles), the horizon and whether it is automatic.
fn time_scales(poles: &[Complex64], options: &StepOptions) -> (f64, f64, bool) {
    let omega0 = poles.iter().map(|p| p.norm()).fold(0.0_f64, f64::max);
    let omega0 = if omega0 > 0.0 { omega0 } else { 1.0 };
    match options.horizon {
        Some(t) => (omega0, t, false),
        None => {
            let sigma = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
            (
                omega0,
                if sigma.is_finite() { 20.0 / sigma } else { 1.0 },
                true,
            )
        }
    }
}

/// [`TransferFunction::dc_gain`] of num/den.
fn dc_gain_of(n: &[f64], d: &[f64]) -> f64 {
    let zeros = |p: &[f64]| p.iter().rev().take_while(|&&c| c == 0.0).count();
    let k = zeros(n).min(zeros(d));
    n[n.len() - 1 - k] / d[d.len() - 1 - k]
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
        let unstable = || FreqSpecError::UnstableLoop {
            max_real_part: max_real_part(&poles),
        };
        if options.horizon.is_none() && !stable {
            return Err(unstable());
        }
        let (omega0, mut horizon, auto) = time_scales(&poles, options);
        let final_value = if stable { self.dc_gain() } else { f64::NAN };
        let mut real = Realisation::default();
        real.set(
            self.numerator(),
            self.denominator(),
            omega0,
            if stable { final_value } else { 0.0 },
        );
        let dim = real.dim();
        let mut sim = Simulator::default();
        let mut doublings = 0;
        loop {
            sim.plan(&poles, horizon, options.samples);
            let total = sim.total();
            let mut time = Vec::with_capacity(total + 1);
            let mut output = Vec::with_capacity(total + 1);
            let mut states = Vec::with_capacity((total + 1) * dim);
            let finite = sim.run(&real, |s| {
                time.push(s.t);
                output.push(s.y);
                states.extend_from_slice(s.z);
            });
            if !finite {
                return Err(if stable {
                    overflow(horizon)
                } else {
                    unstable()
                });
            }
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

    fn sample(&self, k: usize) -> Sample<'_> {
        let dim = self.realisation.dim();
        Sample {
            t: self.time[k],
            y: self.output[k],
            z: &self.states[k * dim..(k + 1) * dim],
        }
    }

    fn settled(&self) -> bool {
        let peak = self.output.iter().fold(0.0_f64, |m, y| m.max(y.abs()));
        let band = if self.final_value.abs() > 1e-9 * peak {
            0.02 * self.final_value.abs()
        } else {
            0.02 * peak
        };
        let last = self.output[self.output.len() - 1];
        (last - self.final_value).abs() <= band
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
        let t = t.max(0.0);
        let last = self.time.len() - 1;
        let k = self
            .time
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(last);
        let s = self.sample(k);
        let mut ev = Evaluator::default();
        ev.state_at(&self.realisation, t, s.t, s.z, f64::INFINITY, s.z);
        self.realisation.output(&ev.z)
    }

    /// The metrics (see the [module docs](self)); the same bits as [`StepWorkspace`]'s.
    ///
    /// # Errors
    /// [`FreqSpecError::UnstableLoop`] for an unstable system.
    pub fn metrics(&self) -> Result<StepMetrics> {
        if !self.stable {
            return Err(FreqSpecError::UnstableLoop {
                max_real_part: self.max_real_part(),
            });
        }
        let yf = self.final_value;
        let mut first = FirstPass::default();
        first.start(yf.signum());
        for k in 0..self.time.len() {
            first.push(self.sample(k));
        }
        let run = MetricsRun::new(&self.realisation, &first, yf);
        let mut second = SecondPass::default();
        let mut eval = Evaluator::default();
        run.start(&mut second, first.y0);
        for k in 0..self.time.len() {
            run.push(&mut second, &mut eval, self.sample(k));
        }
        Ok(run.finish(&first, &mut second, &mut eval, self.horizon()))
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

/// The default time grid: segments (end time, intervals) into `segments`. A pole p's mode is
/// resolved with a step of at most 1/(8|p|) until it has decayed by e^{−14} (t = 14/σ_p), and no
/// step is longer than T/1000, so the grid is fine where the fast modes live and coarse where
/// only slow ones remain.
fn default_grid(
    poles: &[Complex64],
    horizon: f64,
    ends: &mut Vec<f64>,
    segments: &mut Vec<(f64, usize)>,
) {
    let expiry = |p: &Complex64| {
        if p.re < 0.0 {
            14.0 / -p.re
        } else {
            f64::INFINITY
        }
    };
    ends.clear();
    ends.extend(
        poles
            .iter()
            .map(expiry)
            .filter(|&e| e < horizon)
            .chain(core::iter::once(horizon)),
    );
    // Equal keys under total_cmp are equal bits: the unstable sort gives the stable order.
    ends.sort_unstable_by(f64::total_cmp);
    ends.dedup();
    segments.clear();
    let mut start = 0.0;
    for &end in ends.iter() {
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
    fn a_step_of_absurdly_many_time_constants_is_the_horizon_error() {
        // Regression (CLI `step --horizon 1e300`): the exponential of a step of ~1e297 time
        // constants is refused instead of returning rounding noise as finite samples.
        let g = TransferFunction::new(&[1.0], &[1.0, 2.0]).unwrap();
        let opts = StepOptions::new().horizon(1e300).unwrap();
        let horizon_error = |e: FreqSpecError| {
            matches!(
                e,
                FreqSpecError::InvalidParameter {
                    name: "horizon",
                    ..
                }
            )
        };
        assert!(horizon_error(g.step_response(&opts).unwrap_err()));
        let mut ws = StepWorkspace::new();
        assert!(horizon_error(ws.metrics(&g, &opts).unwrap_err()));
        // A long but sane horizon still works: y = (1 − e^{−2t})/2 settles at 1/2.
        let opts = StepOptions::new().horizon(1e4).unwrap();
        let m = g.step_response(&opts).unwrap().metrics().unwrap();
        assert!(
            (m.final_value - 0.5).abs() < 1e-15 && (m.iae - 0.25).abs() < 1e-9,
            "{m:?}"
        );
        assert_eq!(ws.metrics(&g, &opts).unwrap(), m);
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
