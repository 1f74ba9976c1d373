//! Loop analysis of L = C·G on a logarithmic frequency grid with local refinement: gain and phase
//! crossovers, phase and gain margins, the sensitivities S = 1/(1 + L), T = L/(1 + L), their
//! suprema over half-lines, and the flat-phase cost (24) (paper section 3.2; Monje et al. 2008).
//!
//! Method (allocation-free): the grid [`FrequencyGrid`] is walked once; every sign change of
//! ln|L| (gain crossover) or of φ + π − 2πk (phase crossover, φ the continuous phase) is refined by
//! the Illinois false-position method in ln ω to ~1e-13 relative; every grid-local maximum of |T|
//! or |S| is refined by golden-section search in ln ω. Features narrower than the grid spacing
//! (two crossovers closer than one grid step, a resonance peak narrower than a step) can be
//! missed: raise [`FrequencyGrid::new`]'s `points_per_decade` for very lightly damped loops.

use crate::error::{FreqSpecError, Result};
use crate::quadrature::GaussLegendre;
use crate::response::FrequencyResponse;
use core::f64::consts::PI;
use num_complex::Complex64;

/// How many crossings a [`Crossings`] set holds without allocating (more spill to the heap).
pub const INLINE_CROSSINGS: usize = 16;

/// S(jω) = 1/(1 + L(jω)).
#[inline]
pub fn sensitivity<L: FrequencyResponse + ?Sized>(l: &L, omega: f64) -> Complex64 {
    sensitivities(l.response(omega)).0
}

/// T(jω) = L(jω)/(1 + L(jω)).
#[inline]
pub fn complementary_sensitivity<L: FrequencyResponse + ?Sized>(l: &L, omega: f64) -> Complex64 {
    sensitivities(l.response(omega)).1
}

/// (S, T) = (1/(1 + L), L/(1 + L)) from the value of L: the one place both are computed.
#[inline]
pub(crate) fn sensitivities(l: Complex64) -> (Complex64, Complex64) {
    let d = 1.0 + l;
    (d.inv(), l / d)
}

/// 20·log₁₀ of a magnitude.
#[inline]
#[must_use]
pub fn to_db(magnitude: f64) -> f64 {
    20.0 * magnitude.log10()
}

/// A point where |L| = 1 (gain crossover) or φ = −π mod 2π (phase crossover).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Crossing {
    /// Frequency (rad/s).
    pub omega: f64,
    /// |L(jω)| there.
    pub magnitude: f64,
    /// Continuous phase of L there (rad).
    pub phase: f64,
}

impl Crossing {
    /// Phase margin 180° + φ (degrees), φ the **continuous** phase (meaningful at a gain crossover).
    #[must_use]
    pub fn phase_margin_deg(&self) -> f64 {
        180.0 + self.phase.to_degrees()
    }
    /// Gain margin 1/|L| (meaningful at a phase crossover).
    #[must_use]
    pub fn gain_margin(&self) -> f64 {
        1.0 / self.magnitude
    }
}

/// A set of crossings, sorted by frequency, without a capacity: the first
/// [`INLINE_CROSSINGS`] are stored inline (no allocation, which covers every rational loop of
/// ordinary order), further ones spill to the heap (a delayed loop crosses −180° about
/// ω_max·L/(2π) times).
#[derive(Debug, Clone)]
pub struct Crossings {
    items: [Crossing; INLINE_CROSSINGS],
    len: usize,
    /// Every crossing, once there are more than [`INLINE_CROSSINGS`] (empty until then).
    spilled: Vec<Crossing>,
}

impl PartialEq for Crossings {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl Default for Crossings {
    fn default() -> Self {
        Self {
            items: [Crossing {
                omega: 0.0,
                magnitude: 0.0,
                phase: 0.0,
            }; INLINE_CROSSINGS],
            len: 0,
            spilled: Vec::new(),
        }
    }
}

impl Crossings {
    /// The crossings as a slice, by increasing frequency.
    #[must_use]
    pub fn as_slice(&self) -> &[Crossing] {
        if self.spilled.is_empty() {
            &self.items[..self.len]
        } else {
            &self.spilled
        }
    }
    /// How many.
    #[must_use]
    pub fn len(&self) -> usize {
        self.as_slice().len()
    }
    /// `true` when there is none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub(crate) fn push(&mut self, c: Crossing) {
        if !self.spilled.is_empty() {
            self.spilled.push(c);
        } else if self.len < INLINE_CROSSINGS {
            self.items[self.len] = c;
            self.len += 1;
        } else {
            self.spilled.reserve(4 * INLINE_CROSSINGS);
            self.spilled.extend_from_slice(&self.items);
            self.spilled.push(c);
        }
    }
    /// The crossing with the smallest phase margin (for gain crossovers).
    #[must_use]
    pub fn worst_phase_margin(&self) -> Option<Crossing> {
        self.as_slice()
            .iter()
            .copied()
            .min_by(|a, b| a.phase.total_cmp(&b.phase))
    }
    /// The crossing whose gain margin is closest to 0 dB, i.e. of smallest |ln(1/|L|)| (for
    /// phase crossovers): a gain margin below 1 (a conditionally stable loop's low-frequency
    /// crossover, where *reducing* the gain destabilises) counts as much as its inverse above 1.
    #[must_use]
    pub fn worst_gain_margin(&self) -> Option<Crossing> {
        self.as_slice()
            .iter()
            .copied()
            .min_by(|a, b| a.magnitude.ln().abs().total_cmp(&b.magnitude.ln().abs()))
    }
}

/// Classical stability margins (MATLAB `margin` convention: the worst crossing of each kind).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Margins {
    /// The gain crossover with the smallest phase margin; `None` if |L| never crosses 1.
    pub phase_margin: Option<Crossing>,
    /// The phase crossover with the gain margin closest to 0 dB; `None` if φ never crosses
    /// −π mod 2π.
    pub gain_margin: Option<Crossing>,
}

/// The maximum of a magnitude over an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Peak {
    /// Where (rad/s).
    pub omega: f64,
    /// The maximal magnitude (absolute, not dB).
    pub magnitude: f64,
}

impl Peak {
    /// The magnitude in dB.
    #[must_use]
    pub fn db(&self) -> f64 {
        to_db(self.magnitude)
    }
}

/// The logarithmic search grid of the general analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "FrequencyGridRepr", into = "FrequencyGridRepr")
)]
pub struct FrequencyGrid {
    omega_min: f64,
    omega_max: f64,
    points_per_decade: u32,
}

impl Default for FrequencyGrid {
    /// [1e-4, 1e6] rad/s, 40 points per decade.
    fn default() -> Self {
        Self {
            omega_min: 1e-4,
            omega_max: 1e6,
            points_per_decade: 40,
        }
    }
}

/// Illinois false position for f(u) = 0 on [a, b] with f(a)·f(b) < 0.
pub(crate) fn illinois(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..100 {
        let c = (a * fb - b * fa) / (fb - fa);
        if !c.is_finite() || (b - a).abs() <= 1e-14 * (1.0 + a.abs().max(b.abs())) {
            return 0.5 * (a + b);
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if (fc < 0.0) == (fb < 0.0) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    0.5 * (a + b)
}

/// Golden-section maximisation of f on [a, b]; returns (argmax, max).
pub(crate) fn golden_max(mut f: impl FnMut(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let mut fc = f(c);
    let mut fd = f(d);
    while (b - a).abs() > 1e-10 * (1.0 + a.abs().max(b.abs())) {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
    }
    if fc > fd { (c, fc) } else { (d, fd) }
}

/// Brent's method (parabolic interpolation safeguarded by golden-section steps) maximising f on
/// [a, b] from an interior point `x0` with the known value `f0` = f(x0); returns (argmax, max).
/// R. P. Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 5: superlinear
/// near a smooth maximum, so a peak bracketed by two grid steps is found in about ten
/// evaluations (golden section needs about fifty to the same interval). The tolerance on the
/// abscissa is 2e-8·|x| + 1e-10 — about √ε, below which the values of a smooth maximum are flat
/// to rounding, so the maximum's value is accurate to rounding.
pub(crate) fn brent_max(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    x0: f64,
    f0: f64,
) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    // Minimise g = −f.
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut gx, mut gw, mut gv) = (-f0, -f0, -f0);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..100 {
        let xm = 0.5 * (a + b);
        let tol1 = 2e-8 * x.abs() + 1e-10;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Parabola through (x, gx), (w, gw), (v, gv).
            let r = (x - w) * (gx - gv);
            let mut q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let gu = -f(u);
        if gu <= gx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, gv) = (w, gw);
            (w, gw) = (x, gx);
            (x, gx) = (u, gu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if gu <= gw || w.to_bits() == x.to_bits() {
                (v, gv) = (w, gw);
                (w, gw) = (u, gu);
            } else if gu <= gv || v.to_bits() == x.to_bits() || v.to_bits() == w.to_bits() {
                (v, gv) = (u, gu);
            }
        }
    }
    (x, -gx)
}

fn check(quantity: &'static str, omega: f64, v: f64) -> Result<f64> {
    if v.is_nan() {
        Err(FreqSpecError::NonFinite { quantity, omega })
    } else {
        Ok(v)
    }
}

impl FrequencyGrid {
    /// A grid over [`omega_min`, `omega_max`] rad/s with `points_per_decade` ≥ 4 points per decade.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidRange`] unless 0 < omega_min < omega_max < ∞;
    /// [`FreqSpecError::InvalidParameter`] for fewer than 4 points per decade.
    pub fn new(omega_min: f64, omega_max: f64, points_per_decade: u32) -> Result<Self> {
        if !(omega_min.is_finite()
            && omega_max.is_finite()
            && omega_min > 0.0
            && omega_max > omega_min)
        {
            return Err(FreqSpecError::InvalidRange {
                low: omega_min,
                high: omega_max,
            });
        }
        if points_per_decade < 4 {
            return Err(FreqSpecError::InvalidParameter {
                name: "points_per_decade",
                value: f64::from(points_per_decade),
                requirement: ">= 4",
            });
        }
        Ok(Self {
            omega_min,
            omega_max,
            points_per_decade,
        })
    }

    /// Lower end (rad/s).
    #[must_use]
    pub fn omega_min(&self) -> f64 {
        self.omega_min
    }
    /// Upper end (rad/s).
    #[must_use]
    pub fn omega_max(&self) -> f64 {
        self.omega_max
    }
    /// Points per decade.
    #[must_use]
    pub fn points_per_decade(&self) -> u32 {
        self.points_per_decade
    }

    /// The number of steps of the walk over [lo, hi] (at most 1/points_per_decade decade each).
    pub(crate) fn steps(&self, lo: f64, hi: f64) -> usize {
        let (ul, uh) = (lo.ln(), hi.ln());
        (((uh - ul) / core::f64::consts::LN_10) * f64::from(self.points_per_decade))
            .ceil()
            .max(1.0) as usize
    }

    /// Walks ln ω over [lo, hi] in steps of at most 1/points_per_decade decade, calling
    /// `visit(u_prev, u)` for each step (u = ln ω).
    pub(crate) fn walk(
        &self,
        lo: f64,
        hi: f64,
        mut visit: impl FnMut(f64, f64) -> Result<()>,
    ) -> Result<()> {
        let (ul, uh) = (lo.ln(), hi.ln());
        let steps = (((uh - ul) / core::f64::consts::LN_10) * f64::from(self.points_per_decade))
            .ceil()
            .max(1.0) as usize;
        let du = (uh - ul) / steps as f64;
        let mut prev = ul;
        for k in 1..=steps {
            let u = if k == steps { uh } else { ul + du * k as f64 };
            visit(prev, u)?;
            prev = u;
        }
        Ok(())
    }

    /// All gain crossovers (|L(jω)| = 1) in the grid's range, by increasing frequency.
    ///
    /// # Errors
    /// [`FreqSpecError::NonFinite`] if L evaluates to NaN.
    pub fn gain_crossovers<L: FrequencyResponse + ?Sized>(&self, l: &L) -> Result<Crossings> {
        let mut out = Crossings::default();
        self.for_each_gain_crossover(l, |c| {
            out.push(c);
            Ok(())
        })?;
        Ok(out)
    }

    /// The gain crossovers of [`FrequencyGrid::gain_crossovers`], handed to `out` one by one
    /// (no capacity).
    pub(crate) fn for_each_gain_crossover<L: FrequencyResponse + ?Sized>(
        &self,
        l: &L,
        mut out: impl FnMut(Crossing) -> Result<()>,
    ) -> Result<()> {
        let g = |u: f64| l.magnitude(u.exp()).ln();
        let mut g_prev = check("|L|", self.omega_min, g(self.omega_min.ln()))?;
        // The sample before `a` (log ω and ln|L|), to spot a pair of crossovers that falls
        // between two samples: ln|L| keeps its sign but |ln|L|| has a local minimum.
        let mut before: Option<(f64, f64)> = None;
        self.walk(self.omega_min, self.omega_max, |a, b| {
            let gb = check("|L|", b.exp(), g(b))?;
            // A sample with |L| = 1 exactly counts as "not below 1", so it is found once.
            if (g_prev < 0.0) != (gb < 0.0) {
                let u = illinois(g, a, b, g_prev, gb);
                let omega = u.exp();
                out(Crossing {
                    omega,
                    magnitude: l.magnitude(omega),
                    phase: l.phase(omega),
                })?;
            } else if let Some((u0, g0)) = before {
                let same_sign = (g0 < 0.0) == (g_prev < 0.0);
                if same_sign && g_prev.abs() < g0.abs() && g_prev.abs() < gb.abs() {
                    // Bracketed extremum of ln|L| towards 0 on [u0, b]: if it crosses 0, two
                    // crossovers hide between the samples (one on each side of it).
                    let s = if g_prev > 0.0 { -1.0 } else { 1.0 };
                    let (ue, ve) = golden_max(|u| s * g(u), u0, b);
                    let ge = s * ve;
                    if ge.is_finite() && (ge < 0.0) != (g_prev < 0.0) {
                        for (lo, hi, glo, ghi) in [(u0, ue, g0, ge), (ue, b, ge, gb)] {
                            let u = illinois(g, lo, hi, glo, ghi);
                            let omega = u.exp();
                            out(Crossing {
                                omega,
                                magnitude: l.magnitude(omega),
                                phase: l.phase(omega),
                            })?;
                        }
                    }
                }
            }
            before = Some((a, g_prev));
            g_prev = gb;
            Ok(())
        })
    }

    /// All phase crossovers (continuous phase φ = −π + 2πk, any integer k) in the grid's range.
    ///
    /// # Errors
    /// As [`FrequencyGrid::gain_crossovers`].
    pub fn phase_crossovers<L: FrequencyResponse + ?Sized>(&self, l: &L) -> Result<Crossings> {
        let mut out = Crossings::default();
        self.for_each_phase_crossover(l, 0.0, |c| {
            out.push(c);
            Ok(())
        })?;
        Ok(out)
    }

    /// The phase crossovers of [`FrequencyGrid::phase_crossovers`], handed to `out` one by one
    /// (no capacity); with `floor` > 0 a grid step whose two ends both have |L| < `floor` is
    /// skipped (the many crossings of a delayed loop's high-frequency tail, whose gain margins
    /// all exceed 1/`floor`).
    pub(crate) fn for_each_phase_crossover<L: FrequencyResponse + ?Sized>(
        &self,
        l: &L,
        floor: f64,
        mut out: impl FnMut(Crossing) -> Result<()>,
    ) -> Result<()> {
        let q = |u: f64| (l.phase(u.exp()) + PI) / (2.0 * PI);
        let mut q_prev = check("phase", self.omega_min, q(self.omega_min.ln()))?;
        self.walk(self.omega_min, self.omega_max, |a, b| {
            let qb = check("phase", b.exp(), q(b))?;
            // Integer branch indices of the two samples (exact small integers as f64 → i64).
            let (ka, kb) = (q_prev.floor() as i64, qb.floor() as i64);
            let skip = |a: f64, b: f64| {
                floor > 0.0 && l.magnitude(b.exp()) < floor && l.magnitude(a.exp()) < floor
            };
            if ka != kb && !skip(a, b) {
                // One integer level k between the two samples (several if the phase jumps).
                let (lo_k, hi_k) = if ka < kb { (ka + 1, kb) } else { (kb + 1, ka) };
                // By increasing ω: up the levels for a rising phase, down them for a falling one.
                for i in 0..=hi_k - lo_k {
                    let k = (if ka < kb { lo_k + i } else { hi_k - i }) as f64;
                    let h = |u: f64| q(u) - k;
                    let (ha, hb) = (q_prev - k, qb - k);
                    let u = if hb == 0.0 {
                        b
                    } else if ha == 0.0 {
                        a
                    } else {
                        illinois(h, a, b, ha, hb)
                    };
                    let omega = u.exp();
                    out(Crossing {
                        omega,
                        magnitude: l.magnitude(omega),
                        phase: l.phase(omega),
                    })?;
                }
            }
            q_prev = qb;
            Ok(())
        })
    }

    /// Worst phase margin and worst gain margin.
    ///
    /// # Errors
    /// As [`FrequencyGrid::gain_crossovers`].
    pub fn margins<L: FrequencyResponse + ?Sized>(&self, l: &L) -> Result<Margins> {
        // The worst crossings as they stream past (the first of equals, as
        // `Crossings::worst_*`): no list, so a delayed loop's many phase crossovers allocate
        // nothing either.
        let mut phase_margin: Option<Crossing> = None;
        self.for_each_gain_crossover(l, |c| {
            if phase_margin.is_none_or(|w| c.phase.total_cmp(&w.phase).is_lt()) {
                phase_margin = Some(c);
            }
            Ok(())
        })?;
        let mut gain_margin: Option<Crossing> = None;
        let closeness = |c: &Crossing| c.magnitude.ln().abs();
        self.for_each_phase_crossover(l, 0.0, |c| {
            if gain_margin.is_none_or(|w| closeness(&c).total_cmp(&closeness(&w)).is_lt()) {
                gain_margin = Some(c);
            }
            Ok(())
        })?;
        Ok(Margins {
            phase_margin,
            gain_margin,
        })
    }

    /// max |f| over [lo, hi]: grid walk, then golden-section refinement on the two grid intervals
    /// around every grid-local maximum (end points included, where only the one interval inside
    /// the range is refined).
    pub(crate) fn sup(
        &self,
        lo: f64,
        hi: f64,
        f: impl Fn(f64) -> f64,
        what: &'static str,
    ) -> Result<Peak> {
        let fu = |u: f64| f(u.exp());
        let v_lo = check(what, lo, f(lo))?;
        let mut best = Peak {
            omega: lo,
            magnitude: v_lo,
        };
        if hi <= lo {
            return Ok(best);
        }
        let refine = |a: f64, b: f64, best: &mut Peak| {
            let (u, v) = golden_max(fu, a, b);
            if v > best.magnitude {
                *best = Peak {
                    omega: u.exp(),
                    magnitude: v,
                };
            }
        };
        // (u, v) of the two previous samples; `None` before the first step.
        let mut prev2: Option<(f64, f64)> = None;
        let mut prev = (lo.ln(), v_lo);
        self.walk(lo, hi, |_, b| {
            let vb = check(what, b.exp(), fu(b))?;
            match prev2 {
                // The first sample (the lower end) is a local maximum: refine [u0, u1].
                None if prev.1 >= vb => refine(prev.0, b, &mut best),
                Some((ua, va)) if prev.1 >= va && prev.1 >= vb => refine(ua, b, &mut best),
                _ => {}
            }
            if vb > best.magnitude {
                best = Peak {
                    omega: b.exp(),
                    magnitude: vb,
                };
            }
            prev2 = Some(prev);
            prev = (b, vb);
            Ok(())
        })?;
        // The last sample (the upper end) is a local maximum: refine the last interval.
        if let Some((ua, va)) = prev2 {
            if prev.1 >= va {
                refine(ua, prev.0, &mut best);
            }
        }
        Ok(best)
    }

    /// sup |T(jω)| over [ωt, max(omega_max, 10ωt)]: grid plus refinement (beyond the grid's upper
    /// end the loop is assumed to roll off, as any strictly proper loop does).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for ωt not finite and > 0; [`FreqSpecError::NonFinite`].
    pub fn sup_complementary_sensitivity<L: FrequencyResponse + ?Sized>(
        &self,
        l: &L,
        omega_t: f64,
    ) -> Result<Peak> {
        crate::error::positive("omega_t", omega_t)?;
        let hi = self.omega_max.max(10.0 * omega_t);
        self.sup(
            omega_t,
            hi,
            |w| complementary_sensitivity(l, w).norm(),
            "|T|",
        )
    }

    /// sup |S(jω)| over [min(omega_min, ωs/10), ωs] (below the grid's lower end S is assumed to
    /// keep falling, as it does for any loop with integral action).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for ωs not finite and > 0; [`FreqSpecError::NonFinite`].
    pub fn sup_sensitivity<L: FrequencyResponse + ?Sized>(
        &self,
        l: &L,
        omega_s: f64,
    ) -> Result<Peak> {
        crate::error::positive("omega_s", omega_s)?;
        let lo = self.omega_min.min(0.1 * omega_s);
        self.sup(lo, omega_s, |w| sensitivity(l, w).norm(), "|S|")
    }
}

/// The flat-phase cost of eq. 24: J = ∫_{ω_low}^{ω_high} (φ(ω) − target)² dω, φ the continuous
/// phase of `l` in rad, linear dω (PAPER-NOTES point 11; the paper's target is φm − π).
///
/// Adaptive Gauss–Legendre (10 points, bisection until two levels agree to 1e-12 relative), so
/// the result is accurate far beyond the 1e-6 required.
///
/// # Errors
/// [`FreqSpecError::InvalidRange`] for an empty or non-positive band; [`FreqSpecError::NonFinite`].
pub fn flat_phase_cost<L: FrequencyResponse + ?Sized>(
    l: &L,
    omega_low: f64,
    omega_high: f64,
    target: f64,
) -> Result<f64> {
    if !(omega_low.is_finite()
        && omega_high.is_finite()
        && omega_low > 0.0
        && omega_high > omega_low)
    {
        return Err(FreqSpecError::InvalidRange {
            low: omega_low,
            high: omega_high,
        });
    }
    let gl = GaussLegendre::<10>::new();
    let mut f = |w: f64| {
        let e = l.phase(w) - target;
        e * e
    };
    let j = gl.integrate_adaptive(omega_low, omega_high, 1e-12, 1e-300, &mut f);
    check("flat-phase cost", omega_low, j)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TransferFunction;
    use approx::assert_relative_eq;

    #[test]
    fn integrator_loop_closed_form() {
        // L = k/s: crossover at k, PM 90°, |T| = k/sqrt(w^2+k^2), |S| = w/sqrt(w^2+k^2).
        let k = 7.0;
        let l = TransferFunction::new(&[k], &[1.0, 0.0]).unwrap();
        let grid = FrequencyGrid::default();
        let c = grid.gain_crossovers(&l).unwrap();
        assert_eq!(c.len(), 1);
        assert_relative_eq!(c.as_slice()[0].omega, k, max_relative = 1e-12);
        assert_relative_eq!(c.as_slice()[0].phase_margin_deg(), 90.0, epsilon = 1e-10);
        let t = grid.sup_complementary_sensitivity(&l, 20.0).unwrap();
        assert_relative_eq!(
            t.magnitude,
            k / (400.0 + k * k).sqrt(),
            max_relative = 1e-12
        );
        let s = grid.sup_sensitivity(&l, 3.0).unwrap();
        assert_relative_eq!(
            s.magnitude,
            3.0 / (9.0 + k * k).sqrt(),
            max_relative = 1e-12
        );
        assert!(grid.phase_crossovers(&l).unwrap().is_empty());
        // J over [a, b] with target −π: (π/2)^2 (b − a)
        let j = flat_phase_cost(&l, 2.0, 5.0, -PI).unwrap();
        assert_relative_eq!(j, (PI / 2.0).powi(2) * 3.0, max_relative = 1e-13);
    }

    #[test]
    fn worst_margins_pick_the_crossing_nearest_instability() {
        let mut c = Crossings::default();
        for (omega, magnitude, phase) in [(0.1, 5.0, -PI), (10.0, 0.5, -PI)] {
            c.push(Crossing {
                omega,
                magnitude,
                phase,
            });
        }
        // GM 0.2 (−14 dB) vs GM 2 (+6 dB): the latter is nearer 0 dB.
        assert_relative_eq!(c.worst_gain_margin().unwrap().omega, 10.0);
        let mut g = Crossings::default();
        for (omega, phase) in [(1.0, -2.0), (2.0, -2.5), (3.0, -1.0)] {
            g.push(Crossing {
                omega,
                magnitude: 1.0,
                phase,
            });
        }
        assert_relative_eq!(g.worst_phase_margin().unwrap().omega, 2.0);
    }

    #[test]
    fn crossings_spill_past_the_inline_storage() {
        let mut c = Crossings::default();
        let at = |k: usize| Crossing {
            omega: k as f64,
            magnitude: 1.0,
            phase: -(k as f64),
        };
        for k in 0..3 * INLINE_CROSSINGS + 1 {
            c.push(at(k));
            assert_eq!(c.len(), k + 1);
            assert_eq!(c.as_slice()[k], at(k));
        }
        assert!(c.as_slice().iter().enumerate().all(|(k, x)| *x == at(k)));
        assert_relative_eq!(
            c.worst_phase_margin().unwrap().omega,
            (3 * INLINE_CROSSINGS) as f64
        );
        let mut d = Crossings::default();
        for k in 0..3 * INLINE_CROSSINGS + 1 {
            d.push(at(k));
        }
        assert_eq!(c, d);
        d.push(at(0));
        assert_ne!(c, d);
    }

    #[test]
    fn resonant_peak_is_found_between_grid_points() {
        // T of L = wn^2/(s(s + 2 zeta wn)) is the standard 2nd-order system:
        // peak 1/(2 zeta sqrt(1 - zeta^2)) at wn sqrt(1 - 2 zeta^2).
        let (wn, zeta) = (3.0_f64, 0.1_f64);
        let l = TransferFunction::new(&[wn * wn], &[1.0, 2.0 * zeta * wn, 0.0]).unwrap();
        let grid = FrequencyGrid::new(1e-3, 1e3, 10).unwrap();
        let t = grid.sup_complementary_sensitivity(&l, 0.5).unwrap();
        assert_relative_eq!(
            t.magnitude,
            1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt()),
            max_relative = 1e-9
        );
        assert_relative_eq!(
            t.omega,
            wn * (1.0 - 2.0 * zeta * zeta).sqrt(),
            max_relative = 1e-4
        );
    }
}

/// Serialized form of [`FrequencyGrid`], validated on deserialization; absent fields take the
/// default grid's values.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct FrequencyGridRepr {
    omega_min: f64,
    omega_max: f64,
    points_per_decade: u32,
}

#[cfg(feature = "serde")]
impl Default for FrequencyGridRepr {
    fn default() -> Self {
        FrequencyGrid::default().into()
    }
}

#[cfg(feature = "serde")]
impl TryFrom<FrequencyGridRepr> for FrequencyGrid {
    type Error = crate::FreqSpecError;
    fn try_from(v: FrequencyGridRepr) -> crate::Result<Self> {
        Self::new(v.omega_min, v.omega_max, v.points_per_decade)
    }
}

#[cfg(feature = "serde")]
impl From<FrequencyGrid> for FrequencyGridRepr {
    fn from(v: FrequencyGrid) -> Self {
        Self {
            omega_min: v.omega_min,
            omega_max: v.omega_max,
            points_per_decade: v.points_per_decade,
        }
    }
}
