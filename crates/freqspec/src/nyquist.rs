//! Closed-loop stability of any loop: the Nyquist criterion, and exact Routh–Hurwitz for rational
//! loops.
//!
//! # Nyquist criterion
//! For the unity negative-feedback loop around L, the number of closed-loop poles in the open
//! right half plane is Z = N + P, where P is the number of open-loop right-half-plane poles and N
//! the number of clockwise encirclements of the origin by 1 + L(s) as s runs the Nyquist contour
//! (H. Nyquist, "Regeneration theory", Bell Syst. Tech. J. 11, 126–147, 1932; K. J. Åström and
//! R. M. Murray, *Feedback Systems*, 2nd ed., 2021, Thm. 10.3). The contour is indented to the
//! right around poles on the imaginary axis: at the origin L ≈ K₀ s^(−n) and the small half circle
//! turns arg(1 + L) by −nπ (n may be fractional, e.g. 2 + λ for a PI^λ D^μ on 1/s², whose
//! response is analytic in the open right half plane on the principal branch); at a pole of
//! multiplicity m at ±jω₀ each half circle turns it by −mπ.
//!
//! With the conjugate symmetry L(−jω) = conj L(jω) and the right half of the contour, this gives
//!
//!  Z = P + n/2 − (A(∞) − A(0⁺))/π,
//!
//! A the continuous argument of 1 + L(jω) along ω > 0. It is computed on a
//! [`FrequencyGrid`]: A(0⁺) from the low-frequency asymptote (checked at the grid's lower end),
//! the walk over the grid with bisection wherever arg(1 + L) turns by more than π/4 (or the phase
//! of L by more than π/2) in one step, and where both ends of a step have |L| < 1 the increment
//! is exact (1 + L stays in the right half plane). Beyond the grid's upper end |L| < 1 is
//! required (checked at the end point), so the rest of the contour — the high-frequency tail and
//! the large half circle, on which |e^{−sL}| ≤ 1 — cannot encircle the origin. A winding number
//! that does not come out as an integer (to 0.1) is an error, never a guess.
//!
//! # Routh–Hurwitz
//! For rational loops the closed-loop characteristic polynomial D + N is tested by the Routh
//! array (E. J. Routh, *A Treatise on the Stability of a Given State of Motion*, 1877), in fixed
//! storage (degree ≤ [`MAX_ROUTH_DEGREE`]).

use crate::analysis::FrequencyGrid;
use crate::delay::{Delay, DelayedPlant};
use crate::error::{FreqSpecError, Result};
use crate::margins::{GridSample, GridSamples};
use crate::response::{
    ClosedLoopStability, DoubleIntegrator, FrequencyResponse, Series, Stability,
};
use crate::tf::TransferFunction;
use controllers::{FractionalPid, ParallelPid, StandardPid};
use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use num_complex::Complex64;

/// Largest closed-loop degree of the allocation-free Routh–Hurwitz test.
pub const MAX_ROUTH_DEGREE: usize = 40;
/// Most distinct poles on the positive imaginary axis (other than the origin) a Nyquist walk
/// handles.
pub const MAX_AXIS_POLES: usize = 8;

/// The open-loop pole information the Nyquist criterion needs.
pub trait OpenLoopPoles {
    /// Number of poles in the open right half plane (with multiplicity).
    fn unstable_poles(&self) -> usize;
    /// Order of the pole at the origin (integrators; negative for zeros at the origin; may be
    /// fractional): L(s) ≈ K₀ s^(−n) as s → 0.
    fn integrator_order(&self) -> f64;
    /// Calls `visit(ω₀, m)` for each pole at jω₀, ω₀ > 0, of multiplicity m (default: none).
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        let _ = visit;
    }
}

impl<T: OpenLoopPoles + ?Sized> OpenLoopPoles for &T {
    fn unstable_poles(&self) -> usize {
        (**self).unstable_poles()
    }
    fn integrator_order(&self) -> f64 {
        (**self).integrator_order()
    }
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        (**self).visit_axis_poles(visit);
    }
}

impl<A: OpenLoopPoles, B: OpenLoopPoles> OpenLoopPoles for Series<A, B> {
    fn unstable_poles(&self) -> usize {
        self.first.unstable_poles() + self.second.unstable_poles()
    }
    fn integrator_order(&self) -> f64 {
        self.first.integrator_order() + self.second.integrator_order()
    }
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        self.first.visit_axis_poles(visit);
        self.second.visit_axis_poles(visit);
    }
}

impl OpenLoopPoles for Delay {
    fn unstable_poles(&self) -> usize {
        0
    }
    fn integrator_order(&self) -> f64 {
        0.0
    }
}

impl OpenLoopPoles for DoubleIntegrator {
    fn unstable_poles(&self) -> usize {
        0
    }
    fn integrator_order(&self) -> f64 {
        2.0
    }
}

impl OpenLoopPoles for ParallelPid {
    fn unstable_poles(&self) -> usize {
        0
    }
    fn integrator_order(&self) -> f64 {
        if self.ki() > 0.0 { 1.0 } else { 0.0 }
    }
}

impl OpenLoopPoles for StandardPid {
    fn unstable_poles(&self) -> usize {
        0
    }
    fn integrator_order(&self) -> f64 {
        if self.ti().is_finite() { 1.0 } else { 0.0 }
    }
}

impl OpenLoopPoles for FractionalPid {
    fn unstable_poles(&self) -> usize {
        0
    }
    /// λ with integral action (C ≈ Ki s^(−λ)), else 0.
    fn integrator_order(&self) -> f64 {
        if self.ki() > 0.0 { self.lambda() } else { 0.0 }
    }
}

/// Whether a computed root lies on the imaginary axis (to rounding).
#[inline]
fn on_axis(r: Complex64) -> bool {
    r.re.abs() <= 1e-9 * r.norm().max(1e-300)
}

impl OpenLoopPoles for TransferFunction {
    fn unstable_poles(&self) -> usize {
        self.poles()
            .iter()
            .filter(|p| p.re > 0.0 && !on_axis(**p))
            .count()
    }
    /// Poles at the origin minus zeros at the origin.
    fn integrator_order(&self) -> f64 {
        let origin = |r: &[Complex64]| r.iter().filter(|z| z.norm() == 0.0).count() as f64;
        origin(self.poles()) - origin(self.zeros())
    }
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        let poles = self.poles();
        for (i, p) in poles.iter().enumerate() {
            if p.im > 0.0 && on_axis(*p) && !poles[..i].contains(p) {
                let m = poles.iter().filter(|q| *q == p).count() as u32;
                visit(p.im, m);
            }
        }
    }
}

/// The outcome of the Nyquist criterion on a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NyquistReport {
    /// Open-loop poles in the open right half plane (P).
    pub open_loop_unstable_poles: usize,
    /// Clockwise encirclements of −1 by L (N = Z − P).
    pub encirclements: i64,
    /// Closed-loop poles in the open right half plane (Z).
    pub closed_loop_unstable_poles: usize,
    /// The smallest |1 + L(jω)| seen on the walk's samples (an upper estimate of 1/Ms).
    pub min_return_difference: f64,
    /// 1 + L(jω) passed through 0 on the walk (a closed-loop pole on the imaginary axis).
    pub marginal: bool,
}

impl NyquistReport {
    /// [`Stability::Stable`] with margin = the smallest |1 + L| seen (≈ 1/Ms) when Z = 0 and the
    /// loop is not marginal, otherwise [`Stability::Unstable`] with margin −Z (0 if marginal).
    #[must_use]
    pub fn stability(&self) -> Stability {
        if self.marginal {
            Stability::Unstable { margin: 0.0 }
        } else if self.closed_loop_unstable_poles == 0 {
            Stability::from_margin(self.min_return_difference)
        } else {
            Stability::Unstable {
                margin: -(self.closed_loop_unstable_poles as f64),
            }
        }
    }
}

/// x wrapped into (−π, π].
#[inline]
fn wrap(x: f64) -> f64 {
    let y = x - 2.0 * PI * (x / (2.0 * PI)).round();
    if y <= -PI { y + 2.0 * PI } else { y }
}

/// Depth limit of the bisection of one grid step (2⁻³⁰ of a grid step).
const MAX_DEPTH: u32 = 30;

struct Walker<'a, L: ?Sized> {
    l: &'a L,
    min_dist: f64,
    marginal: bool,
}

#[derive(Clone, Copy)]
struct Sample {
    u: f64,
    /// 1 + L
    f: Complex64,
    /// continuous phase of L (computed where |L| ≥ 1, see `has_phase`)
    phase: f64,
    has_phase: bool,
    /// |L| ≥ 1
    big: bool,
}

impl<L: FrequencyResponse + ?Sized> Walker<'_, L> {
    fn sample(&mut self, u: f64) -> Result<Sample> {
        let w = u.exp();
        let f = 1.0 + self.l.response(w);
        // The phase of L is needed only where |L| ≥ 1 (outside the exact tail case).
        let phase = if (f - 1.0).norm() >= 1.0 {
            self.l.phase(w)
        } else {
            0.0
        };
        if !(f.re.is_finite() && f.im.is_finite() && phase.is_finite()) {
            return Err(FreqSpecError::NonFinite {
                quantity: "L (Nyquist walk)",
                omega: w,
            });
        }
        let has_phase = (f - 1.0).norm() >= 1.0;
        let d = f.norm();
        self.min_dist = self.min_dist.min(d);
        if d <= 1e-12 {
            self.marginal = true;
        }
        Ok(Sample {
            u,
            f,
            phase,
            has_phase,
            big: has_phase,
        })
    }

    /// A sample the analysis has already taken (its phase computed here if needed, and kept;
    /// |1 + L| as the analysis computed it).
    #[inline(always)]
    fn grid_sample(&mut self, gs: &mut GridSample) -> Result<Sample> {
        let f = 1.0 + gs.l;
        let big = gs.mag >= 1.0;
        // The phase is needed where |L| ≥ 1; elsewhere it is used if the analysis has it.
        let has_phase = big || gs.has_phase;
        let phase = if has_phase { gs.phase_of(self.l) } else { 0.0 };
        if !(f.re.is_finite() && f.im.is_finite() && phase.is_finite()) {
            return Err(FreqSpecError::NonFinite {
                quantity: "L (Nyquist walk)",
                omega: gs.w,
            });
        }
        let d = gs.dist;
        self.min_dist = self.min_dist.min(d);
        if d <= 1e-12 {
            self.marginal = true;
        }
        Ok(Sample {
            u: gs.u,
            f,
            phase,
            has_phase,
            big,
        })
    }

    /// Whether [`Walker::increment`] would take the step from `a` to `b` as it is (no
    /// bisection): both ends in the tail (|L| < 1), or arg(1 + L) turning by at most π/4 and
    /// the phase of L by at most π/2 — tested without computing the argument
    /// (|arg w| ≤ π/4 ⇔ Re w > 0 and |Im w| ≤ Re w, w = (1 + L_b)·conj(1 + L_a)).
    fn resolved_step(&self, a: &Sample, b: &Sample) -> bool {
        if !a.big && !b.big {
            return true;
        }
        let r = b.f * a.f.conj();
        if !(r.re > 0.0 && r.im.abs() <= r.re) {
            return false;
        }
        let phase = |s: &Sample| {
            if s.has_phase {
                s.phase
            } else {
                self.l.phase(s.u.exp())
            }
        };
        (phase(b) - phase(a)).abs() <= FRAC_PI_2
    }

    /// The change of arg(1 + L) from `a` to `b`, bisecting until each piece is resolved.
    fn increment(&mut self, a: Sample, b: Sample, depth: u32) -> Result<f64> {
        let d = (b.f / a.f).arg();
        let tail = !a.big && !b.big;
        if tail {
            return Ok(d);
        }
        let phase = |s: Sample| {
            if s.has_phase {
                s.phase
            } else {
                self.l.phase(s.u.exp())
            }
        };
        if d.abs() <= FRAC_PI_4 && (phase(b) - phase(a)).abs() <= FRAC_PI_2 {
            return Ok(d);
        }
        if depth == 0 || self.marginal {
            if self.marginal || self.min_dist < 1e-9 {
                self.marginal = true;
                return Ok(d);
            }
            return Err(FreqSpecError::UnresolvedLoop {
                omega: a.u.exp(),
                reason: "arg(1 + L) turns too fast to be followed",
            });
        }
        let m = self.sample(0.5 * (a.u + b.u))?;
        Ok(self.increment(a, m, depth - 1)? + self.increment(m, b, depth - 1)?)
    }

    /// Walks [lo, hi] on the grid's spacing; returns the change of arg(1 + L) and the last sample.
    fn segment(&mut self, grid: &FrequencyGrid, lo: Sample, hi: f64) -> Result<(f64, Sample)> {
        let mut acc = 0.0;
        let mut prev = lo;
        grid.walk(lo.u.exp(), hi, |_, b| {
            let s = self.sample(b)?;
            acc += self.increment(prev, s, MAX_DEPTH)?;
            prev = s;
            Ok(())
        })?;
        Ok((acc, prev))
    }
}

/// The Nyquist criterion for the unity negative-feedback loop around `l` on `grid` (module
/// docs). Allocation-free.
///
/// # Errors
/// [`FreqSpecError::UnresolvedLoop`] when |L| ≥ 1 at the grid's upper end, the grid's lower end
/// does not show the low-frequency asymptote (|L| ≤ 1 there for a loop with integrators, or L not
/// near its asymptote's direction), an imaginary-axis pole lies outside the grid, the loop has
/// more than [`MAX_AXIS_POLES`] of them, or the winding number is not an integer;
/// [`FreqSpecError::NonFinite`].
///
/// ```
/// use freqspec::{FrequencyGrid, FrequencyResponse, TransferFunction, nyquist};
/// // 1/(s³ + 2s² + s): stable with gain 1 (GM 2), unstable with gain 3.
/// let grid = FrequencyGrid::default();
/// let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 1.0, 0.0])?;
/// assert_eq!(nyquist(&l, &grid)?.closed_loop_unstable_poles, 0);
/// let l = TransferFunction::new(&[3.0], &[1.0, 2.0, 1.0, 0.0])?;
/// assert_eq!(nyquist(&l, &grid)?.closed_loop_unstable_poles, 2);
/// // With a dead time of 1 s it is unstable already at gain 1 (GM of the delayed loop < 1).
/// let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 1.0, 0.0])?.with_delay(1.0)?;
/// assert!(!nyquist(&l, &grid)?.stability().is_stable());
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
pub fn nyquist<L: FrequencyResponse + OpenLoopPoles + ?Sized>(
    l: &L,
    grid: &FrequencyGrid,
) -> Result<NyquistReport> {
    let (w_lo, w_hi) = (grid.omega_min(), grid.omega_max());
    let unresolved = |omega, reason| Err(FreqSpecError::UnresolvedLoop { omega, reason });
    let top = l.response(w_hi);
    if top.norm().is_nan() || top.norm() >= 1.0 {
        return unresolved(w_hi, "|L| >= 1 at the grid's upper end; raise omega_max");
    }
    // Poles on the positive imaginary axis, sorted and merged.
    let mut axis = [(0.0_f64, 0_u32); MAX_AXIS_POLES];
    let mut count = 0usize;
    let mut overflow = false;
    l.visit_axis_poles(&mut |w0, m| {
        if let Some(slot) = axis[..count]
            .iter_mut()
            .find(|(w, _)| w.to_bits() == w0.to_bits())
        {
            slot.1 += m;
        } else if count < MAX_AXIS_POLES {
            axis[count] = (w0, m);
            count += 1;
        } else {
            overflow = true;
        }
    });
    if overflow {
        return unresolved(w_lo, "more imaginary-axis poles than MAX_AXIS_POLES");
    }
    let axis = &mut axis[..count];
    axis.sort_by(|a, b| a.0.total_cmp(&b.0));
    const GAP: f64 = 1e-7;
    if axis
        .iter()
        .any(|&(w0, _)| !(w0 * (1.0 - GAP) > w_lo && w0 * (1.0 + GAP) < w_hi))
    {
        return unresolved(w_lo, "an imaginary-axis pole lies outside the grid");
    }

    let n = l.integrator_order().max(0.0);
    let mut walker = Walker {
        l,
        min_dist: f64::INFINITY,
        marginal: false,
    };
    let first = walker.sample(w_lo.ln())?;
    let start = start_angle(n, first, w_lo)?;
    // Walk the segments between the axis poles.
    let mut total = start;
    let mut from = first;
    for &(w0, m) in axis.iter() {
        let (d, last) = walker.segment(grid, from, w0 * (1.0 - GAP))?;
        total += d;
        let after = walker.sample((w0 * (1.0 + GAP)).ln())?;
        let mpi = f64::from(m) * PI;
        total += -mpi + wrap((after.f / last.f).arg() + mpi);
        from = after;
    }
    let (d, last) = walker.segment(grid, from, w_hi)?;
    total += d;
    // Close through the right half plane (|L| < 1 beyond the grid).
    total -= last.f.arg();
    finish(&walker, n, total, w_lo)
}

/// The change of arg(1 + L) from its low-frequency asymptote A(0⁺) to the first grid sample
/// (module docs), checking that the grid's lower end shows the asymptote.
fn start_angle(n: f64, first: Sample, w_lo: f64) -> Result<f64> {
    let unresolved = |omega, reason| Err(FreqSpecError::UnresolvedLoop { omega, reason });
    let lo_l = first.f - 1.0;
    // The asymptote's argument A(0+) and the representative of arg(1 + L(jω_lo)) next to it.
    let a0 = if n > 0.0 {
        if lo_l.norm().is_nan() || lo_l.norm() <= 1.0 {
            return unresolved(
                w_lo,
                "|L| <= 1 at the grid's lower end of a loop with integrators",
            );
        }
        // L (jω)^n ≈ K0, real.
        let k0_arg = lo_l.arg() + n * FRAC_PI_2;
        let k0 = if wrap(k0_arg).abs() <= FRAC_PI_4 {
            0.0
        } else if wrap(k0_arg - PI).abs() <= FRAC_PI_4 {
            PI
        } else {
            return unresolved(w_lo, "L is not near its low-frequency asymptote K0 s^-n");
        };
        k0 - n * FRAC_PI_2
    } else if first.f.re > 0.0 {
        0.0
    } else {
        PI
    };
    let start = a0 + wrap(first.f.arg() - a0);
    if (start - a0).abs() > FRAC_PI_2 {
        return unresolved(w_lo, "1 + L is not near its low-frequency value");
    }
    Ok(start - a0)
}

/// Z = P + n/2 − ΔA/π from the total change of arg(1 + L) (module docs).
fn finish<L: FrequencyResponse + OpenLoopPoles + ?Sized>(
    walker: &Walker<'_, L>,
    n: f64,
    total: f64,
    w_lo: f64,
) -> Result<NyquistReport> {
    let l = walker.l;
    let z = l.unstable_poles() as f64 + 0.5 * n - total / PI;
    let zr = z.round();
    if walker.marginal {
        return Ok(NyquistReport {
            open_loop_unstable_poles: l.unstable_poles(),
            encirclements: 0,
            closed_loop_unstable_poles: 0,
            min_return_difference: walker.min_dist,
            marginal: true,
        });
    }
    if (z - zr).abs() > 0.1 || zr < 0.0 {
        return Err(FreqSpecError::UnresolvedLoop {
            omega: w_lo,
            reason: "the winding number is not a non-negative integer",
        });
    }
    let p = l.unstable_poles();
    Ok(NyquistReport {
        open_loop_unstable_poles: p,
        encirclements: zr as i64 - p as i64,
        closed_loop_unstable_poles: zr as usize,
        min_return_difference: walker.min_dist,
        marginal: false,
    })
}

/// [`nyquist()`] from the samples an analysis has already taken on `grid` (the same points as
/// the criterion's walk): the walk reuses them and evaluates L only to bisect grid steps where
/// arg(1 + L) turns fast. A loop with poles on the imaginary axis (other than the origin), whose
/// walk steps around them off the grid, is handed to [`nyquist()`].
pub(crate) fn nyquist_sampled<L: FrequencyResponse + OpenLoopPoles + ?Sized>(
    l: &L,
    grid: &FrequencyGrid,
    items: &mut [GridSample],
) -> Result<NyquistReport> {
    let mut axis = false;
    l.visit_axis_poles(&mut |_, _| axis = true);
    if axis || items.len() < 2 {
        return nyquist(l, grid);
    }
    let (w_lo, w_hi) = (grid.omega_min(), grid.omega_max());
    let top = items[items.len() - 1].l.norm();
    if top.is_nan() || top >= 1.0 {
        return Err(FreqSpecError::UnresolvedLoop {
            omega: w_hi,
            reason: "|L| >= 1 at the grid's upper end; raise omega_max",
        });
    }
    let n = l.integrator_order().max(0.0);
    let mut walker = Walker {
        l,
        min_dist: f64::INFINITY,
        marginal: false,
    };
    let (head, rest) = items.split_at_mut(1);
    let first = walker.grid_sample(&mut head[0])?;
    let mut total = start_angle(n, first, w_lo)?;
    let mut prev = first;
    // A run of steps that need no bisection adds up their principal increments of arg(1 + L);
    // these telescope to arg(last) − arg(first) plus 2π for each crossing of the principal
    // branch cut (the negative real axis, where a step of at most π/4 has Re(1 + L) < 0 at both
    // ends), so a run costs one argument at each end instead of one per step. In the tail
    // (|L| < 1), 1 + L stays in the right half plane and never crosses the cut.
    // The run: 1 + L at its first sample, and its crossings of the branch cut.
    let mut run: Option<(Complex64, i32)> = None;
    let upper = |f: Complex64| !f.im.is_sign_negative();
    for gs in rest {
        let s = walker.grid_sample(gs)?;
        if walker.resolved_step(&prev, &s) {
            let (_, wraps) = run.get_or_insert((prev.f, 0));
            if prev.f.re + s.f.re < 0.0 && upper(prev.f) != upper(s.f) {
                *wraps += if upper(prev.f) { 1 } else { -1 };
            }
        } else {
            if let Some((from, wraps)) = run.take() {
                total += prev.f.arg() - from.arg() + 2.0 * PI * f64::from(wraps);
            }
            total += walker.increment(prev, s, MAX_DEPTH)?;
        }
        prev = s;
    }
    if let Some((from, wraps)) = run {
        total += prev.f.arg() - from.arg() + 2.0 * PI * f64::from(wraps);
    }
    // Close through the right half plane (|L| < 1 beyond the grid).
    total -= prev.f.arg();
    finish(&walker, n, total, w_lo)
}

/// [`nyquist_sampled`]'s verdict as a [`Stability`] ([`Stability::Unknown`] when the criterion
/// cannot decide); without samples, [`nyquist_stability`] on the default grid.
pub(crate) fn nyquist_stability_sampled<L: FrequencyResponse + OpenLoopPoles + ?Sized>(
    l: &L,
    samples: &mut GridSamples,
) -> Stability {
    match samples.grid {
        Some(grid) => nyquist_sampled(l, &grid, &mut samples.items)
            .map_or(Stability::Unknown, |r| r.stability()),
        None => nyquist_stability(l, &FrequencyGrid::default()),
    }
}

/// A loop whose closed-loop stability is checked by the Nyquist criterion ([`nyquist()`]) on
/// `grid` (any [`FrequencyResponse`] that knows its open-loop poles, [`OpenLoopPoles`]); an
/// error of the criterion reports [`Stability::Unknown`], which never counts as satisfied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NyquistChecked<L> {
    /// The loop.
    pub inner: L,
    /// The grid of the criterion (also used by [`ClosedLoopStability::closed_loop_stability`]).
    pub grid: FrequencyGrid,
}

impl<L> NyquistChecked<L> {
    /// `inner` checked on the default grid.
    pub fn new(inner: L) -> Self {
        Self {
            inner,
            grid: FrequencyGrid::default(),
        }
    }
}

impl<L: FrequencyResponse> FrequencyResponse for NyquistChecked<L> {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        self.inner.response(omega)
    }
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        self.inner.phase(omega)
    }
    #[inline]
    fn magnitude(&self, omega: f64) -> f64 {
        self.inner.magnitude(omega)
    }
}

impl<L: FrequencyResponse + OpenLoopPoles> ClosedLoopStability for NyquistChecked<L> {
    fn closed_loop_stability(&self) -> Stability {
        nyquist_stability(&self.inner, &self.grid)
    }
    fn closed_loop_stability_on(&self, grid: &FrequencyGrid) -> Stability {
        nyquist_stability(&self.inner, grid)
    }
    fn closed_loop_stability_sampled(&self, samples: &mut GridSamples) -> Stability {
        match samples.grid {
            Some(_) => nyquist_stability_sampled(&self.inner, samples),
            None => self.closed_loop_stability(),
        }
    }
}

impl<L: OpenLoopPoles> OpenLoopPoles for NyquistChecked<L> {
    fn unstable_poles(&self) -> usize {
        self.inner.unstable_poles()
    }
    fn integrator_order(&self) -> f64 {
        self.inner.integrator_order()
    }
    fn visit_axis_poles(&self, visit: &mut dyn FnMut(f64, u32)) {
        self.inner.visit_axis_poles(visit);
    }
}

/// [`nyquist()`]'s verdict as a [`Stability`]; [`Stability::Unknown`] when the criterion cannot
/// decide on this grid.
pub fn nyquist_stability<L: FrequencyResponse + OpenLoopPoles + ?Sized>(
    l: &L,
    grid: &FrequencyGrid,
) -> Stability {
    nyquist(l, grid).map_or(Stability::Unknown, |r| r.stability())
}

/// Routh–Hurwitz test of a real polynomial, highest power first (leading zeros allowed):
/// [`Stability::Stable`] iff every root is in the open left half plane. The margin is the
/// smallest entry of the Routh array's first column over the largest (in (0, 1] when stable,
/// ≤ 0 otherwise; a dimensionless Routh margin, not a distance in the s-plane). An entry that is
/// zero to rounding (a root on the imaginary axis, or the singular cases of the array) gives
/// `Unstable { margin: 0 }`. `None` above [`MAX_ROUTH_DEGREE`]. Allocation-free.
///
/// ```
/// use freqspec::routh_hurwitz;
/// // s³ + 2s² + s + 1 (stable), s³ + 2s² + s + 3 (unstable), s² + 1 (marginal).
/// assert!(routh_hurwitz(&[1.0, 2.0, 1.0, 1.0]).unwrap().is_stable());
/// assert!(!routh_hurwitz(&[1.0, 2.0, 1.0, 3.0]).unwrap().is_stable());
/// assert!(!routh_hurwitz(&[1.0, 0.0, 1.0]).unwrap().is_stable());
/// ```
#[must_use]
pub fn routh_hurwitz(p: &[f64]) -> Option<Stability> {
    let first = match p.iter().position(|&c| c != 0.0) {
        Some(i) => i,
        None => return Some(Stability::Unstable { margin: -1.0 }),
    };
    let p = &p[first..];
    let deg = p.len() - 1;
    if deg > MAX_ROUTH_DEGREE {
        return None;
    }
    if p.iter().any(|c| !c.is_finite()) {
        return Some(Stability::Unknown);
    }
    if deg == 0 {
        return Some(Stability::Stable { margin: 1.0 });
    }
    let sign = p[0].signum();
    const W: usize = MAX_ROUTH_DEGREE / 2 + 1;
    let mut r0 = [0.0_f64; W];
    let mut r1 = [0.0_f64; W];
    for (i, &c) in p.iter().enumerate() {
        if i % 2 == 0 {
            r0[i / 2] = sign * c;
        } else {
            r1[i / 2] = sign * c;
        }
    }
    let mut min_c = r0[0];
    let mut max_c = r0[0].abs();
    for row in 1..=deg {
        let c = r1[0];
        let scale = r0
            .iter()
            .chain(r1.iter())
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if c.abs() <= 1e-13 * scale {
            return Some(Stability::Unstable { margin: 0.0 });
        }
        min_c = min_c.min(c);
        max_c = max_c.max(c.abs());
        if row == deg {
            break;
        }
        // Next row: r2[i] = (c r0[i+1] − r0[0] r1[i+1]) / c.
        let mut r2 = [0.0_f64; W];
        for i in 0..W - 1 {
            r2[i] = (c * r0[i + 1] - r0[0] * r1[i + 1]) / c;
        }
        r0 = r1;
        r1 = r2;
    }
    Some(Stability::from_margin(min_c / max_c))
}

/// Polynomial D_c D_g + N_c N_g (highest power first), aligned at the constant term, into `out`;
/// returns its length, `None` if it does not fit.
fn characteristic(
    nc: &[f64],
    dc: &[f64],
    ng: &[f64],
    dg: &[f64],
    out: &mut [f64; MAX_ROUTH_DEGREE + 1],
) -> Option<usize> {
    let len_d = dc.len() + dg.len() - 1;
    let len_n = nc.len() + ng.len() - 1;
    let len = len_d.max(len_n);
    if len > out.len() {
        return None;
    }
    out[..len].fill(0.0);
    let mut add = |a: &[f64], b: &[f64], l: usize| {
        let off = len - l;
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                out[off + i + j] += x * y;
            }
        }
    };
    add(dc, dg, len_d);
    add(nc, ng, len_n);
    Some(len)
}

/// Exact closed-loop test of a filtered PID (parallel gains) on a rational plant: Routh–Hurwitz
/// of Dc·Dg + Nc·Ng with C = (Kd s² + Kp s + Ki)/(Tf s² + s), the factor s cancelled when Ki = 0.
fn pid_rational_stability(c: &ParallelPid, g: &TransferFunction) -> Stability {
    let (kp, ki, kd, tf) = (c.kp(), c.ki(), c.kd(), c.tf());
    let (nc, dc): (&[f64], &[f64]) = if ki > 0.0 {
        (&[kd, kp, ki], &[tf, 1.0, 0.0])
    } else {
        (&[kd, kp], &[tf, 1.0])
    };
    // Trim the leading zeros (Kd = 0, Tf = 0).
    let nz = nc.iter().position(|&v| v != 0.0).unwrap_or(nc.len() - 1);
    let dz = dc.iter().position(|&v| v != 0.0).unwrap_or(dc.len() - 1);
    let mut out = [0.0; MAX_ROUTH_DEGREE + 1];
    match characteristic(
        &nc[nz..],
        &dc[dz..],
        g.numerator(),
        g.denominator(),
        &mut out,
    ) {
        Some(len) => routh_hurwitz(&out[..len]).unwrap_or(Stability::Unknown),
        None => Stability::Unknown,
    }
}

impl ClosedLoopStability for Series<ParallelPid, TransferFunction> {
    /// Exact: Routh–Hurwitz of the closed-loop characteristic polynomial ([`routh_hurwitz`]).
    fn closed_loop_stability(&self) -> Stability {
        pid_rational_stability(&self.first, &self.second)
    }
}

impl ClosedLoopStability for Series<StandardPid, TransferFunction> {
    /// Exact: Routh–Hurwitz of the closed-loop characteristic polynomial ([`routh_hurwitz`]).
    fn closed_loop_stability(&self) -> Stability {
        pid_rational_stability(&self.first.to_parallel(), &self.second)
    }
}

/// Loops checked by the Nyquist criterion ([`nyquist_stability`]) on the analyses' grid
/// (the default grid for [`ClosedLoopStability::closed_loop_stability`]).
macro_rules! nyquist_checked {
    ($($t:ty),* $(,)?) => {$(
        impl ClosedLoopStability for $t {
            /// The Nyquist criterion on the default grid ([`nyquist_stability`]).
            fn closed_loop_stability(&self) -> Stability {
                nyquist_stability(self, &FrequencyGrid::default())
            }
            /// The Nyquist criterion on `grid` ([`nyquist_stability`]).
            fn closed_loop_stability_on(&self, grid: &FrequencyGrid) -> Stability {
                nyquist_stability(self, grid)
            }
            /// The Nyquist criterion along the analysis' samples.
            fn closed_loop_stability_sampled(&self, samples: &mut GridSamples) -> Stability {
                nyquist_stability_sampled(self, samples)
            }
        }
    )*};
}

nyquist_checked!(
    Series<ParallelPid, DelayedPlant>,
    Series<StandardPid, DelayedPlant>,
    Series<FractionalPid, DoubleIntegrator>,
    Series<FractionalPid, TransferFunction>,
    Series<FractionalPid, DelayedPlant>,
    DelayedPlant,
);

#[cfg(test)]
mod tests {
    use super::*;

    fn tf(n: &[f64], d: &[f64]) -> TransferFunction {
        TransferFunction::new(n, d).unwrap()
    }

    #[test]
    fn textbook_loops() {
        let grid = FrequencyGrid::default();
        // Open-loop unstable, closed-loop stable: 2/(s − 1) → s + 1.
        let r = nyquist(&tf(&[2.0], &[1.0, -1.0]), &grid).unwrap();
        assert_eq!(
            (r.open_loop_unstable_poles, r.closed_loop_unstable_poles),
            (1, 0)
        );
        assert_eq!(r.encirclements, -1);
        // 0.5/(s − 1): s − 0.5, one unstable closed-loop pole.
        let r = nyquist(&tf(&[0.5], &[1.0, -1.0]), &grid).unwrap();
        assert_eq!(r.closed_loop_unstable_poles, 1);
        // Poles on the imaginary axis: 1/(s (s² + 4)) → s³ + 4s + 1: two RHP roots.
        let r = nyquist(&tf(&[1.0], &[1.0, 0.0, 4.0, 0.0]), &grid).unwrap();
        assert_eq!(r.closed_loop_unstable_poles, 2);
        // (s + 1)/(s² + 4) → s² + s + 5: stable.
        let r = nyquist(&tf(&[1.0, 1.0], &[1.0, 0.0, 4.0]), &grid).unwrap();
        assert_eq!(r.closed_loop_unstable_poles, 0);
        // The paper's Eq. 32 PID on 1/s² (indentation around a triple pole at the origin).
        let l = Series::new(controllers::ROBUST_PID_EQ32, DoubleIntegrator);
        let r = nyquist(&l, &grid).unwrap();
        assert_eq!(r.closed_loop_unstable_poles, 0);
        assert!(r.stability().is_stable());
    }

    #[test]
    fn walk_along_the_analysis_samples_matches_the_separate_walk() {
        // Open-loop unstable, triple integrator (1 + L crosses the negative real axis at low
        // frequency), conditionally unstable gains and delays.
        let grid = FrequencyGrid::default();
        let opts = crate::MarginOptions::default();
        let eq32 = Series::new(controllers::ROBUST_PID_EQ32, DoubleIntegrator);
        let mut ws = crate::MarginWorkspace::new();
        let mut check = |l: &dyn Fn(&mut crate::MarginWorkspace) -> (Stability, Stability)| {
            let (sampled, separate) = l(&mut ws);
            assert_eq!(
                sampled.is_stable(),
                separate.is_stable(),
                "{sampled:?} {separate:?}"
            );
            match (sampled.margin(), separate.margin()) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} {b}"),
                (a, b) => assert_eq!(a.is_some(), b.is_some()),
            }
            sampled
        };
        let run = |l: NyquistChecked<TransferFunction>| {
            move |ws: &mut crate::MarginWorkspace| {
                let m = ws.analyze(&l, &grid, opts).unwrap().stability;
                (m, nyquist_stability(&l.inner, &grid))
            }
        };
        let unstable_open = check(&run(NyquistChecked::new(tf(&[2.0], &[1.0, -1.0]))));
        assert!(unstable_open.is_stable());
        assert!(!check(&run(NyquistChecked::new(tf(&[0.5], &[1.0, -1.0])))).is_stable());
        assert!(check(&run(NyquistChecked::new(tf(&[1.0], &[1.0, 2.0, 1.0, 0.0])))).is_stable());
        assert!(!check(&run(NyquistChecked::new(tf(&[3.0], &[1.0, 2.0, 1.0, 0.0])))).is_stable());
        let pid = TransferFunction::from_pid(controllers::ROBUST_PID_EQ32).unwrap();
        let eq32_tf = pid.series(&tf(&[1.0], &[1.0, 0.0, 0.0])).unwrap();
        assert!(check(&run(NyquistChecked::new(eq32_tf))).is_stable());
        assert!(
            check(&|ws| {
                let l = NyquistChecked::new(eq32);
                (
                    ws.analyze(&l, &grid, opts).unwrap().stability,
                    nyquist_stability(&eq32, &grid),
                )
            })
            .is_stable()
        );
        for (delay, stable) in [(0.5, true), (1.13, true), (1.17, false), (3.0, false)] {
            let l = tf(&[1.0], &[1.0, 1.0, 0.0]).with_delay(delay).unwrap();
            let v = check(&|ws| {
                (
                    ws.analyze(&l, &grid, opts).unwrap().stability,
                    nyquist_stability(&l, &grid),
                )
            });
            assert_eq!(v.is_stable(), stable, "{delay}");
        }
    }

    #[test]
    fn delay_destabilises_at_the_delay_margin() {
        // L = 1/(s (s + 1)) e^{−sL}: PM 51.8° at ωc = 0.786 → delay margin 1.150 s.
        let g = tf(&[1.0], &[1.0, 1.0, 0.0]);
        let grid = FrequencyGrid::default();
        for (delay, stable) in [
            (0.0, true),
            (1.0, true),
            (1.13, true),
            (1.17, false),
            (3.0, false),
        ] {
            let l = g.clone().with_delay(delay).unwrap();
            assert_eq!(nyquist_stability(&l, &grid).is_stable(), stable, "{delay}");
        }
    }

    #[test]
    fn routh_counts_and_edge_cases() {
        assert!(routh_hurwitz(&[2.0, 3.0, 1.0]).unwrap().is_stable());
        assert!(!routh_hurwitz(&[1.0, -3.0, 1.0]).unwrap().is_stable());
        // Leading zero trimmed, negative leading coefficient normalised.
        assert!(
            routh_hurwitz(&[0.0, -1.0, -2.0, -1.0, -1.0])
                .unwrap()
                .is_stable()
        );
        assert_eq!(
            routh_hurwitz(&[1.0, 1.0, 0.0]).unwrap(),
            Stability::Unstable { margin: 0.0 }
        );
        assert!(routh_hurwitz(&[1.0; MAX_ROUTH_DEGREE + 2]).is_none());
    }

    #[test]
    fn pid_on_rational_plant_matches_roots() {
        let g = tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
        for (kp, ki, kd, f) in [
            (1.14, 0.454, 0.0, 0.0),
            (1.0, 0.5, 0.5, 0.05),
            (8.0, 0.5, 0.0, 0.0),
            (5.0, 6.0, 0.1, 0.01),
        ] {
            let c = ParallelPid::new(kp, ki, kd, f).unwrap();
            let exact = TransferFunction::from_pid(c).unwrap().series(&g).unwrap();
            assert_eq!(
                Series::new(c, g.clone())
                    .closed_loop_stability()
                    .is_stable(),
                exact.closed_loop_stability().is_stable(),
                "{kp} {ki} {kd} {f}"
            );
        }
    }

    #[test]
    fn unresolvable_grids_are_errors() {
        // A loop that is still above 0 dB at the grid's upper end.
        let l = tf(&[1e9], &[1.0, 0.0]);
        let grid = FrequencyGrid::new(1e-2, 1e3, 20).unwrap();
        assert!(matches!(
            nyquist(&l, &grid),
            Err(FreqSpecError::UnresolvedLoop { .. })
        ));
        assert_eq!(nyquist_stability(&l, &grid), Stability::Unknown);
        // An integrating loop that is already below 0 dB at the lower end.
        let l = tf(&[1e-6], &[1.0, 0.0]);
        assert!(nyquist(&l, &grid).is_err());
    }
}
