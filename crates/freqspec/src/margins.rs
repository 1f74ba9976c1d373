//! Every stability margin of a loop, in the sense of MATLAB's `allmargin`: all gain crossovers
//! with their phase and delay margins, all phase crossovers with their gain margins, the peak
//! sensitivities Ms = sup |S| and Mt = sup |T| over all ω, the stability margin 1/Ms, the
//! symmetric disk margin, and closed-loop stability.
//!
//! References: K. J. Åström and R. M. Murray, *Feedback Systems*, 2nd ed. (2021), §10.3
//! (gain, phase, delay and stability margins, Ms and Mt); P. Seiler, A. Packard and P. Gahinet,
//! "An introduction to disk margins", IEEE Control Syst. Mag. 40(5), 78–95 (2020) (the symmetric
//! disk margin α = 1/‖(S − T)/2‖∞, eqs. 8–11). These are the field's peak sensitivities; the
//! paper's specs (d) and (e) ([`crate::LoopSpec`]) are half-line suprema and keep their names.
//!
//! Method ([`MarginWorkspace::analyze`]; [`all_margins`] wraps it): L is sampled once on the
//! grid's points, and everything is derived from those samples. The crossings are found by the
//! method of [`crate::analysis`] (the same crossings, bit for bit, tested) but without a
//! capacity (a delayed loop has infinitely many phase crossovers: those where |L| stays below
//! [`MarginOptions::magnitude_floor`] over a grid step are not listed — their gain margins are
//! larger than 1/floor); the continuous phase is evaluated at the ends of chains of up to 16
//! grid steps and derived inside them from the arguments of the ratios of successive samples,
//! where every step turns by less than π/2 and the chain's derived end agrees with the
//! evaluated one (`fill_phases`), and evaluated wherever a crossing level is near. The peaks are taken from the same samples:
//! every grid-local maximum within 2 % of the largest sample is refined by Brent's method in
//! ln ω (so the many near-equal ripples of a delayed loop's tail are not each refined; a peak
//! narrower than a grid step whose samples are more than 2 % below the largest can be missed —
//! raise the grid's density for very lightly damped loops). Loops checked by the Nyquist
//! criterion wind along the same samples
//! ([`ClosedLoopStability::closed_loop_stability_sampled`], [`crate::nyquist()`]).

use crate::analysis::{Crossing, FrequencyGrid, Peak, brent_max, golden_max, illinois};
use crate::error::{FreqSpecError, Result};
use crate::response::{ClosedLoopStability, FrequencyResponse, Stability};
use core::f64::consts::PI;
use num_complex::Complex64;

/// Options of [`all_margins`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MarginOptions {
    /// Phase crossovers are not searched in grid steps where |L| < this at both ends (their gain
    /// margins exceed 1/floor). Default 1e-4 (80 dB). 0 lists them all (do not use with a delay
    /// over a wide grid: a delay of L s crosses −180° about ω_max·L/(2π) times).
    pub magnitude_floor: f64,
}

impl Default for MarginOptions {
    fn default() -> Self {
        Self {
            magnitude_floor: 1e-4,
        }
    }
}

/// The symmetric (σ = 0) disk margin of Seiler, Packard & Gahinet (2020).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DiskMargin {
    /// α = 1/sup |(S − T)/2| = 2/sup |(1 − L)/(1 + L)|.
    pub alpha: f64,
    /// Where the supremum is attained (rad/s).
    pub omega: f64,
    /// Simultaneous gain variation tolerated: [(2 − α)/(2 + α), (2 + α)/(2 − α)] (upper end ∞ for
    /// α ≥ 2).
    pub gain_range: [f64; 2],
    /// Simultaneous phase variation tolerated: ±2 atan(α/2), degrees.
    pub phase_deg: f64,
}

impl DiskMargin {
    fn from_peak(p: Peak) -> Self {
        let alpha = 2.0 / p.magnitude;
        let low = (2.0 - alpha) / (2.0 + alpha);
        let high = if alpha < 2.0 {
            (2.0 + alpha) / (2.0 - alpha)
        } else {
            f64::INFINITY
        };
        Self {
            alpha,
            omega: p.omega,
            gain_range: [low.max(0.0), high],
            phase_deg: 2.0 * (alpha / 2.0).atan().to_degrees(),
        }
    }
}

/// Everything [`all_margins`] measures. The margins are meaningful only when
/// [`LoopMargins::stability`] is verified stable.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LoopMargins {
    /// Every phase crossover (φ = −180° mod 360°) by increasing ω; its gain margin is
    /// [`Crossing::gain_margin`] (1/|L|).
    pub gain_margins: Vec<Crossing>,
    /// Every gain crossover (|L| = 1) by increasing ω; its phase margin is
    /// [`Crossing::phase_margin_deg`].
    pub phase_margins: Vec<Crossing>,
    /// The delay margin of each gain crossover, s: (PM mod 360°) in rad / ωc.
    pub delay_margins: Vec<f64>,
    /// The smallest delay margin (s); `None` without a gain crossover.
    pub delay_margin: Option<f64>,
    /// Ms = sup over the grid of |S(jω)|, with its frequency.
    pub ms: Peak,
    /// Mt = sup over the grid of |T(jω)|, with its frequency.
    pub mt: Peak,
    /// The symmetric disk margin.
    pub disk_margin: DiskMargin,
    /// Closed-loop stability as the loop type checks it (on this grid).
    pub stability: Stability,
}

impl LoopMargins {
    /// The stability margin sm = 1/Ms = min |1 + L(jω)|, the distance of the Nyquist curve to −1.
    #[must_use]
    pub fn stability_margin(&self) -> f64 {
        1.0 / self.ms.magnitude
    }

    /// The gain margin of every phase crossover in dB (with its frequency, rad/s).
    pub fn gain_margins_db(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.gain_margins
            .iter()
            .map(|c| (-20.0 * c.magnitude.log10(), c.omega))
    }

    /// The phase margin of every gain crossover in degrees (with its frequency, rad/s).
    pub fn phase_margins_deg(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.phase_margins
            .iter()
            .map(|c| (c.phase_margin_deg(), c.omega))
    }
}

/// The delay margin of a gain crossover: the extra dead time that brings its phase to −180°,
/// (PM wrapped into [0°, 360°)) / ωc, seconds.
#[must_use]
pub fn delay_margin(gain_crossover: &Crossing) -> f64 {
    (gain_crossover.phase + PI).rem_euclid(2.0 * PI) / gain_crossover.omega
}

/// All margins, the peaks and stability of the loop `l` on `grid` (module docs). Allocates the
/// result lists (a thin wrapper over [`MarginWorkspace::analyze`], which reuses its storage and
/// does not allocate once warm).
///
/// # Errors
/// [`FreqSpecError::NonFinite`] if L is NaN on the grid; [`FreqSpecError::InvalidParameter`] for
/// a negative or non-finite [`MarginOptions::magnitude_floor`].
///
/// ```
/// use freqspec::{FrequencyGrid, MarginOptions, TransferFunction, all_margins};
/// // 1/(s³ + 2s² + s): GM 2 at 1 rad/s, PM 21.386° at 0.68233 rad/s.
/// let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 1.0, 0.0])?;
/// let m = all_margins(&l, &FrequencyGrid::default(), MarginOptions::default())?;
/// assert!((m.gain_margins[0].gain_margin() - 2.0).abs() < 1e-9);
/// assert!((m.phase_margins[0].phase_margin_deg() - 21.386).abs() < 1e-3);
/// assert!(m.stability.is_stable());
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
pub fn all_margins<L: FrequencyResponse + ClosedLoopStability + ?Sized>(
    l: &L,
    grid: &FrequencyGrid,
    options: MarginOptions,
) -> Result<LoopMargins> {
    let mut ws = MarginWorkspace::new();
    ws.analyze(l, grid, options)?;
    Ok(ws.margins)
}

/// Reusable storage of the full analysis ([`MarginWorkspace::analyze`]): the samples of L on the
/// grid and the result lists. Once it has analysed a loop on a grid, analysing loops on grids of
/// no more points with no more crossings allocates nothing.
///
/// ```
/// use freqspec::{FrequencyGrid, MarginOptions, MarginWorkspace, ParallelPid, Series, TransferFunction};
/// let plant = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0])?.with_delay(0.5)?;
/// let grid = FrequencyGrid::default();
/// let mut ws = MarginWorkspace::new();
/// for kp in [0.8, 1.0, 1.2] {
///     let l = Series::new(ParallelPid::new(kp, 0.45, 0.6, 0.06)?, plant.clone());
///     let m = ws.analyze(&l, &grid, MarginOptions::default())?;
///     assert!(m.stability.is_stable() && m.ms.magnitude > 1.0);
/// }
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
#[derive(Debug, Clone)]
pub struct MarginWorkspace {
    samples: GridSamples,
    margins: LoopMargins,
}

impl Default for MarginWorkspace {
    fn default() -> Self {
        Self::new()
    }
}

impl MarginWorkspace {
    /// An empty workspace (allocates on first use).
    #[must_use]
    pub fn new() -> Self {
        let none = Peak {
            omega: 0.0,
            magnitude: 0.0,
        };
        Self {
            samples: GridSamples::default(),
            margins: LoopMargins {
                gain_margins: Vec::new(),
                phase_margins: Vec::new(),
                delay_margins: Vec::new(),
                delay_margin: None,
                ms: none,
                mt: none,
                disk_margin: DiskMargin::from_peak(Peak {
                    omega: 0.0,
                    magnitude: 1.0,
                }),
                stability: Stability::Unknown,
            },
        }
    }

    /// Makes room for analysing loops on `grid` without allocating: its samples, and one
    /// crossing of each kind per grid step (a loop with more crossings than grid steps is not
    /// resolved by the grid anyway). Allocates only when the workspace is smaller.
    ///
    /// ```
    /// use freqspec::{FrequencyGrid, MarginOptions, MarginWorkspace, TransferFunction};
    /// let grid = FrequencyGrid::default();
    /// let mut ws = MarginWorkspace::new();
    /// ws.reserve(&grid);
    /// let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 1.0, 0.0])?;
    /// assert_eq!(ws.analyze(&l, &grid, MarginOptions::default())?.gain_margins.len(), 1);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn reserve(&mut self, grid: &FrequencyGrid) {
        let steps = grid.steps(grid.omega_min(), grid.omega_max());
        let reserve = |v: &mut Vec<Crossing>| v.reserve(steps.saturating_sub(v.len()));
        self.samples
            .items
            .reserve((steps + 1).saturating_sub(self.samples.items.len()));
        reserve(&mut self.margins.gain_margins);
        reserve(&mut self.margins.phase_margins);
        self.margins
            .delay_margins
            .reserve(steps.saturating_sub(self.margins.delay_margins.len()));
    }

    /// Everything [`all_margins`] measures, into this workspace's storage: L is evaluated once
    /// on the grid's points; the crossings, the peaks and — for loops checked by the Nyquist
    /// criterion — the winding number are derived from those samples, with fresh evaluations
    /// only to refine a crossing or a peak (Illinois, Brent) and to bisect a grid step where
    /// arg(1 + L) turns fast (module docs, [`crate::nyquist()`]).
    ///
    /// # Errors
    /// As [`all_margins`].
    pub fn analyze<L: FrequencyResponse + ClosedLoopStability + ?Sized>(
        &mut self,
        l: &L,
        grid: &FrequencyGrid,
        options: MarginOptions,
    ) -> Result<&LoopMargins> {
        let floor = options.magnitude_floor;
        if !(floor.is_finite() && floor >= 0.0) {
            return Err(FreqSpecError::InvalidParameter {
                name: "magnitude_floor",
                value: floor,
                requirement: "finite and >= 0",
            });
        }
        let m = &mut self.margins;
        let samples = &mut self.samples;
        sample(l, grid, samples)?;
        m.phase_margins.clear();
        gain_crossovers(l, &samples.items, &mut m.phase_margins);
        m.gain_margins.clear();
        phase_crossovers(l, &mut samples.items, floor, &mut m.gain_margins)?;
        m.delay_margins.clear();
        m.delay_margins
            .extend(m.phase_margins.iter().map(delay_margin));
        m.delay_margin = m.delay_margins.iter().copied().reduce(f64::min);
        let [ms, mt, dm] = peaks(l, &samples.items, &m.gain_margins);
        m.ms = ms;
        m.mt = mt;
        m.disk_margin = DiskMargin::from_peak(dm);
        m.stability = l.closed_loop_stability_sampled(samples);
        Ok(&self.margins)
    }

    /// The result of the last successful [`MarginWorkspace::analyze`] (placeholder values before
    /// the first).
    #[must_use]
    pub fn margins(&self) -> &LoopMargins {
        &self.margins
    }
}

/// |S|, |T| and |(1 − L)/(1 + L)| from L.
#[inline]
fn peak_quantities(l: Complex64) -> [f64; 3] {
    peak_quantities_with(l, fast_norm(1.0 + l))
}

/// [`peak_quantities`] given |1 + L| = `dn` (`fast_norm(1.0 + l)`).
#[inline]
fn peak_quantities_with(l: Complex64, dn: f64) -> [f64; 3] {
    [1.0 / dn, fast_norm(l) / dn, fast_norm(1.0 - l) / dn]
}

/// |z| by √(re² + im²) (no `hypot`), falling back to [`Complex64::norm`] where the square
/// under- or overflows.
#[inline]
fn fast_norm(z: Complex64) -> f64 {
    let s = z.norm_sqr();
    // Finite and above 1e-280 (NaN fails both comparisons).
    if s > 1e-280 && s < f64::INFINITY {
        s.sqrt()
    } else {
        z.norm()
    }
}

/// One grid sample of a loop: ln ω, ω, L, |L| and (once computed) the continuous phase.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GridSample {
    pub(crate) u: f64,
    pub(crate) w: f64,
    pub(crate) l: Complex64,
    /// |L| (`fast_norm`).
    pub(crate) mag: f64,
    pub(crate) phase: f64,
    pub(crate) has_phase: bool,
    /// |S|, |T|, |(1 − L)/(1 + L)|.
    pub(crate) peaks: [f64; 3],
    /// |1 + L| (`fast_norm`), the distance of the Nyquist curve to −1.
    pub(crate) dist: f64,
    /// `phase` was derived from the neighbours' (see `fill_phases`), not evaluated.
    pub(crate) derived: bool,
}

impl GridSample {
    /// The continuous phase of `l` here, computed once.
    #[inline]
    pub(crate) fn phase_of<L: FrequencyResponse + ?Sized>(&mut self, l: &L) -> f64 {
        if !self.has_phase {
            self.phase = l.phase(self.w);
            self.has_phase = true;
        }
        self.phase
    }

    /// The phase evaluated (replacing a derived one).
    #[inline]
    fn exact_phase<L: FrequencyResponse + ?Sized>(&mut self, l: &L) -> f64 {
        if self.derived {
            self.has_phase = false;
            self.derived = false;
        }
        self.phase_of(l)
    }
}

/// The samples of a loop L on the points of a [`FrequencyGrid`] that [`MarginWorkspace::analyze`]
/// has taken, handed to [`ClosedLoopStability::closed_loop_stability_sampled`] so that a
/// Nyquist check need not sample the grid again. Opaque: only this crate creates and reads it.
#[derive(Debug, Clone, Default)]
pub struct GridSamples {
    pub(crate) grid: Option<FrequencyGrid>,
    pub(crate) items: Vec<GridSample>,
}

impl GridSamples {
    /// The grid the samples were taken on (`None` before the first analysis).
    #[must_use]
    pub fn grid(&self) -> Option<FrequencyGrid> {
        self.grid
    }
}

/// L on every grid point (the points of [`FrequencyGrid`]'s walk), once, into `out`. When `out`
/// holds the samples of an analysis on the same grid, their ln ω and ω (the same bits) are
/// reused instead of walking the grid again.
fn sample<L: FrequencyResponse + ?Sized>(
    l: &L,
    grid: &FrequencyGrid,
    out: &mut GridSamples,
) -> Result<()> {
    let evaluate = |u: f64, w: f64| -> Result<GridSample> {
        let v = l.response(w);
        if v.re.is_nan() || v.im.is_nan() {
            return Err(FreqSpecError::NonFinite {
                quantity: "L",
                omega: w,
            });
        }
        let dist = fast_norm(1.0 + v);
        Ok(GridSample {
            u,
            w,
            l: v,
            mag: fast_norm(v),
            phase: 0.0,
            has_phase: false,
            peaks: peak_quantities_with(v, dist),
            dist,
            derived: false,
        })
    };
    if out.grid.as_ref() == Some(grid) {
        out.grid = None;
        for x in &mut out.items {
            *x = evaluate(x.u, x.w)?;
        }
        out.grid = Some(*grid);
        return Ok(());
    }
    out.grid = None;
    out.items.clear();
    out.items
        .reserve(grid.steps(grid.omega_min(), grid.omega_max()) + 1);
    let items = &mut out.items;
    let mut push = |u: f64| -> Result<()> {
        items.push(evaluate(u, u.exp())?);
        Ok(())
    };
    push(grid.omega_min().ln())?;
    grid.walk(grid.omega_min(), grid.omega_max(), |_, b| push(b))?;
    out.grid = Some(*grid);
    Ok(())
}

fn crossing<L: FrequencyResponse + ?Sized>(l: &L, u: f64) -> Crossing {
    let omega = u.exp();
    Crossing {
        omega,
        magnitude: l.magnitude(omega),
        phase: l.phase(omega),
    }
}

/// The gain crossovers from the samples, by the method of [`FrequencyGrid::gain_crossovers`]
/// (sign changes of ln|L|, and pairs hidden between two samples next to a local extremum).
fn gain_crossovers<L: FrequencyResponse + ?Sized>(
    l: &L,
    s: &[GridSample],
    out: &mut Vec<Crossing>,
) {
    let g = |u: f64| l.magnitude(u.exp()).ln();
    // ln|L| of a sample as the grid's search computes it (|L| by `magnitude`, which may differ
    // from |response| in the last bits), so that the crossings are the grid's bit for bit.
    let ln = |x: &GridSample| l.magnitude(x.w).ln();
    for i in 1..s.len() {
        let (a, b) = (&s[i - 1], &s[i]);
        let (above_a, above_b) = (a.mag >= 1.0, b.mag >= 1.0);
        if above_a != above_b {
            let (ga, gb) = (ln(a), ln(b));
            if (ga < 0.0) != (gb < 0.0) {
                out.push(crossing(l, illinois(g, a.u, b.u, ga, gb)));
                continue;
            }
        }
        if i >= 2 {
            let z = &s[i - 2];
            // |ln|L|| has a local minimum at `a` with the three samples on one side of 1.
            let above_z = z.mag >= 1.0;
            let extremum = if above_a {
                a.mag < z.mag && a.mag < b.mag
            } else {
                a.mag > z.mag && a.mag > b.mag
            };
            if above_z == above_a && above_a == above_b && extremum {
                let (gz, ga, gb) = (ln(z), ln(a), ln(b));
                let same_sign = (gz < 0.0) == (ga < 0.0);
                if same_sign && ga.abs() < gz.abs() && ga.abs() < gb.abs() {
                    let sg = if ga > 0.0 { -1.0 } else { 1.0 };
                    let (ue, ve) = golden_max(|u| sg * g(u), z.u, b.u);
                    let ge = sg * ve;
                    if ge.is_finite() && (ge < 0.0) != (ga < 0.0) {
                        out.push(crossing(l, illinois(g, z.u, ue, gz, ge)));
                        out.push(crossing(l, illinois(g, ue, b.u, ge, gb)));
                    }
                }
            }
        }
    }
}

/// The phase crossovers from the samples, by the method of [`FrequencyGrid::phase_crossovers`];
/// the phase is evaluated only at samples next to a step where |L| ≥ `floor`, and crossings where
/// |L| < `floor` are not listed.
fn phase_crossovers<L: FrequencyResponse + ?Sized>(
    l: &L,
    s: &mut [GridSample],
    floor: f64,
    out: &mut Vec<Crossing>,
) -> Result<()> {
    let q = |u: f64| (l.phase(u.exp()) + PI) / (2.0 * PI);
    fill_phases(l, s, floor);
    let level = |x: &GridSample| (x.phase + PI) / (2.0 * PI);
    // A step whose levels differ, or with a derived phase within 1e-7 of a level (it differs
    // from the evaluated phase by rounding, and by the error of the roots a rational factor's
    // phase is computed from), gets its phases evaluated before the search below, so that it
    // sees evaluated phases at every crossing of the evaluated phase.
    // A sample's level index and whether it is a derived phase near a level.
    let info = |x: &GridSample| {
        let q = level(x);
        (fast_floor(q), x.derived && near_integer(q, 1e-7))
    };
    // `info` of s[i − 1] from the previous step, if its phase has not changed since.
    let mut carried = None;
    for i in 1..s.len() {
        if s[i - 1].mag < floor && s[i].mag < floor {
            carried = None;
            continue;
        }
        for j in [i - 1, i] {
            let v = s[j].phase_of(l);
            if v.is_nan() {
                return Err(FreqSpecError::NonFinite {
                    quantity: "phase",
                    omega: s[j].w,
                });
            }
        }
        let (ka, near_a) = carried.unwrap_or_else(|| info(&s[i - 1]));
        let (kb, near_b) = info(&s[i]);
        carried = Some((kb, near_b));
        if ka.to_bits() == kb.to_bits() && !near_a && !near_b {
            continue;
        }
        carried = None;
        // A crossing (or possibly one): refine from evaluated phases, as the grid's search.
        for j in [i - 1, i] {
            if s[j].exact_phase(l).is_nan() {
                return Err(FreqSpecError::NonFinite {
                    quantity: "phase",
                    omega: s[j].w,
                });
            }
        }
        let (ua, ub) = (s[i - 1].u, s[i].u);
        let (qa, qb) = (level(&s[i - 1]), level(&s[i]));
        let (ka, kb) = (fast_floor(qa) as i64, fast_floor(qb) as i64);
        if ka == kb {
            continue;
        }
        let (lo_k, hi_k) = if ka < kb { (ka + 1, kb) } else { (kb + 1, ka) };
        // By increasing ω: up the levels for a rising phase, down them for a falling one.
        for i in 0..=hi_k - lo_k {
            let k = (if ka < kb { lo_k + i } else { hi_k - i }) as f64;
            let (ha, hb) = (qa - k, qb - k);
            let u = if hb == 0.0 {
                ub
            } else if ha == 0.0 {
                ua
            } else {
                illinois(|u| q(u) - k, ua, ub, ha, hb)
            };
            let c = crossing(l, u);
            if c.magnitude >= floor {
                out.push(c);
            }
        }
    }
    Ok(())
}

/// `x.floor()` without the library call (the x86-64 baseline has no rounding instruction, and
/// the phase-crossover search floors every sample's level): exact for |x| < 2⁵², where the
/// truncation `x as i64` is; the library otherwise. (−0.0 comes out as +0.0; a level
/// (φ + π)/2π is never −0.0.)
#[inline]
fn fast_floor(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        if t > x { t - 1.0 } else { t }
    } else {
        x.floor()
    }
}

/// |x − round(x)| < `tol` (for `tol` < 0.5), without the library's `round`.
#[inline]
fn near_integer(x: f64, tol: f64) -> bool {
    let f = fast_floor(x);
    x - f < tol || f + 1.0 - x < tol
}

/// Longest run of samples whose phases [`fill_phases`] derives between two evaluated ones.
const PHASE_CHAIN: usize = 16;

/// How far (rad) the phase derived along a chain may end from the evaluated one: the derived
/// phases are kept only when they agree with the evaluation at the chain's end to this (a turn
/// of the phase missed by the principal arguments would show as a multiple of 2π), well inside
/// the 1e-7 (of a turn) of `phase_crossovers`' re-evaluation next to a crossing level.
const PHASE_CHAIN_TOLERANCE: f64 = 1e-7;

/// The continuous phase at every sample a phase-crossover search needs (next to a step where
/// |L| ≥ `floor`), evaluating it only at the ends of chains of up to [`PHASE_CHAIN`] steps:
/// inside a chain, where L turns by less than π/2 in every step (Re(L_{k+1}·conj L_k) > 0), the
/// phase at k + 1 is φ_k + arg(L_{k+1}·conj L_k) (one `atan` of the ratio instead of the
/// loop's phase); the chain's derived phases are kept only if the one at its end agrees with the
/// evaluated phase there to [`PHASE_CHAIN_TOLERANCE`], otherwise the chain is halved at an
/// evaluated middle sample and each half checked in the same way (`settle_chain`). This is
/// exact unless the phase turns a full circle forward and back within the chain (the grid's own
/// assumption, a few steps wider). Samples next to a crossing get their phase evaluated before
/// refinement (`phase_crossovers`). Evaluation failures are left to the callers' checks.
fn fill_phases<L: FrequencyResponse + ?Sized>(l: &L, s: &mut [GridSample], floor: f64) {
    let n = s.len();
    if n < 2 {
        return;
    }
    let low = |x: &GridSample| x.mag < floor;
    // Next to a step with |L| ≥ floor at one end.
    let needed = |s: &[GridSample], k: usize| {
        !low(&s[k]) || (k > 0 && !low(&s[k - 1])) || (k + 1 < n && !low(&s[k + 1]))
    };
    let mut k = 0;
    while k < n {
        if !needed(s, k) {
            k += 1;
            continue;
        }
        let start = s[k].phase_of(l);
        // Derive forward from k while the steps are resolved, up to the chain's length.
        let (mut j, mut acc) = (k, start);
        let last = (k + PHASE_CHAIN).min(n - 1);
        while j < last && !s[j + 1].has_phase && needed(s, j + 1) {
            let r = s[j + 1].l * s[j].l.conj();
            if !(r.re > 0.0 && r.re.is_finite() && r.im.is_finite()) {
                break;
            }
            acc += (r.im / r.re).atan();
            s[j + 1].phase = acc;
            j += 1;
        }
        if j > k {
            // The chain's end evaluated: it checks the chain and is the next chain's start.
            s[j].phase_of(l);
            settle_chain(l, &mut s[k..=j], acc);
            k = j;
        } else {
            k += 1;
        }
    }
}

/// Keeps the derived phases inside the chain `c` (its ends evaluated, its inside derived from
/// `c[0]`, `derived_end` the phase derived for its last sample) if the derived end agrees with
/// the evaluated one to [`PHASE_CHAIN_TOLERANCE`]; otherwise evaluates the middle sample and
/// settles the two halves (the second's derived phases moved onto the evaluated middle).
fn settle_chain<L: FrequencyResponse + ?Sized>(l: &L, c: &mut [GridSample], derived_end: f64) {
    let last = c.len() - 1;
    if last < 2 {
        return;
    }
    if (c[last].phase - derived_end).abs() <= PHASE_CHAIN_TOLERANCE {
        for x in &mut c[1..last] {
            x.has_phase = true;
            x.derived = true;
        }
        return;
    }
    let mid = last / 2;
    let derived_mid = c[mid].phase;
    let shift = c[mid].phase_of(l) - derived_mid;
    settle_chain(l, &mut c[..=mid], derived_mid);
    for x in &mut c[mid + 1..last] {
        x.phase += shift;
    }
    settle_chain(l, &mut c[mid..], derived_end + shift);
}

/// Ms, Mt and sup |(1 − L)/(1 + L)| over the samples, refined (module docs); also refined from
/// each phase crossover, where the Nyquist curve is nearest −1 on its way round: a sharp peak
/// of a nearly unstable loop (a delay turning L fast) can fall between two samples that both sit
/// well below it.
fn peaks<L: FrequencyResponse + ?Sized>(
    l: &L,
    samples: &[GridSample],
    phase_crossovers: &[Crossing],
) -> [Peak; 3] {
    let n = samples.len();
    let f = |k: usize| move |u: f64| peak_quantities(l.response(u.exp()))[k];
    // The largest sample of each quantity (the first, on ties).
    let mut best = [0, 1, 2].map(|k| (samples[0].u, samples[0].peaks[k]));
    for s in samples {
        for (k, b) in best.iter_mut().enumerate() {
            if s.peaks[k] > b.1 {
                *b = (s.u, s.peaks[k]);
            }
        }
    }
    let threshold = best.map(|b| b.1 * 0.98);
    let mut refined = best;
    // Grid-local maxima within 2 % of the largest sample, refined by Brent's method.
    for i in 0..n {
        for k in 0..3 {
            let v = samples[i].peaks[k];
            if v >= threshold[k] {
                let left = if i > 0 {
                    samples[i - 1].peaks[k]
                } else {
                    f64::NEG_INFINITY
                };
                let right = if i + 1 < n {
                    samples[i + 1].peaks[k]
                } else {
                    f64::NEG_INFINITY
                };
                if v >= left && v >= right {
                    let a = samples[i.saturating_sub(1)].u;
                    let b = samples[(i + 1).min(n - 1)].u;
                    let (u, m) = brent_max(f(k), a, b, samples[i].u, v);
                    if m > refined[k].1 {
                        refined[k] = (u, m);
                    }
                }
            }
        }
    }
    // From each phase crossover (L evaluated there once for the three quantities).
    for c in phase_crossovers {
        let u0 = c.omega.ln();
        let at = peak_quantities(l.response(u0.exp()));
        for (k, r) in refined.iter_mut().enumerate() {
            let v0 = at[k];
            if v0 > r.1 {
                let j = samples.partition_point(|s| s.u < u0);
                let a = samples[j.saturating_sub(1).min(n - 1)].u.min(u0);
                let b = samples[j.min(n - 1)].u.max(u0);
                let (u, m) = brent_max(f(k), a, b, u0, v0);
                *r = if m > v0 { (u, m) } else { (u0, v0) };
            }
        }
    }
    refined.map(|(u, m)| Peak {
        omega: u.exp(),
        magnitude: m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TransferFunction;
    use approx::assert_relative_eq;

    #[test]
    fn integrator_loop_closed_forms() {
        // L = k/s: PM 90° at k, no phase crossover, Ms = 1 (at ω → ∞), Mt = 1 (ω → 0),
        // delay margin (π/2)/k.
        let k = 3.0;
        let l = TransferFunction::new(&[k], &[1.0, 0.0]).unwrap();
        let m = all_margins(&l, &FrequencyGrid::default(), MarginOptions::default()).unwrap();
        assert!(m.gain_margins.is_empty());
        assert_eq!(m.phase_margins.len(), 1);
        assert_relative_eq!(m.delay_margin.unwrap(), PI / 2.0 / k, max_relative = 1e-10);
        assert_relative_eq!(m.ms.magnitude, 1.0, epsilon = 1e-6);
        assert_relative_eq!(m.mt.magnitude, 1.0, epsilon = 1e-6);
        // |(1 − L)/(1 + L)| = 1 for L = k/(jω): α = 2, phase ±90°, gains [0, ∞).
        assert_relative_eq!(m.disk_margin.alpha, 2.0, epsilon = 1e-9);
        assert_relative_eq!(m.disk_margin.phase_deg, 90.0, epsilon = 1e-7);
    }

    #[test]
    fn second_order_resonance_peak() {
        // T of wn²/(s(s + 2ζwn)) has the peak 1/(2ζ sqrt(1 − ζ²)).
        let (wn, zeta) = (2.0_f64, 0.2_f64);
        let l = TransferFunction::new(&[wn * wn], &[1.0, 2.0 * zeta * wn, 0.0]).unwrap();
        let m = all_margins(&l, &FrequencyGrid::default(), MarginOptions::default()).unwrap();
        assert_relative_eq!(
            m.mt.magnitude,
            1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt()),
            max_relative = 1e-9
        );
        // Ms against a dense sweep.
        let dense = (0..200_000)
            .map(|i| {
                let w = 10f64.powf(-2.0 + 4.0 * f64::from(i) / 199_999.0);
                crate::analysis::sensitivity(&l, w).norm()
            })
            .fold(0.0_f64, f64::max);
        assert_relative_eq!(m.ms.magnitude, dense, max_relative = 1e-8);
    }

    #[test]
    fn crossings_are_the_grids() {
        // The sample-based search gives the crossings of FrequencyGrid's (bit for bit).
        let grid = FrequencyGrid::default();
        for l in [
            TransferFunction::new(&[1.0], &[1.0, 2.0, 1.0, 0.0]).unwrap(),
            TransferFunction::new(&[25.0], &[1.0, 10.0, 10.0, 10.0]).unwrap(),
            TransferFunction::new(&[3.0, 0.5, 4.0], &[1.0, 0.2, 3.0, 0.1, 0.0]).unwrap(),
        ] {
            let m = all_margins(
                &l,
                &grid,
                MarginOptions {
                    magnitude_floor: 0.0,
                },
            )
            .unwrap();
            assert_eq!(
                m.phase_margins,
                grid.gain_crossovers(&l).unwrap().as_slice()
            );
            assert_eq!(
                m.gain_margins,
                grid.phase_crossovers(&l).unwrap().as_slice()
            );
            assert!(!m.phase_margins.is_empty());
        }
    }

    #[test]
    fn derived_phases_are_the_evaluated_ones() {
        // Most samples' phases are derived along chains from the evaluated ones at the chains'
        // ends (fill_phases): they equal the evaluated phase, on loops with lags, resonances,
        // integrators and delays.
        let pid = crate::ParallelPid::new(1.2, 0.45, 0.6, 0.06).unwrap();
        // Simple poles and zeros: the evaluated phase (a sum over the roots) is then accurate to
        // rounding. (With a multiple root, e.g. (s + 1)³, the computed roots carry an error
        // ~ε^(1/3) that shows in the evaluated phase as ~1e-8 rad, while the derived phase
        // follows the response.)
        let plants = [
            TransferFunction::new(&[6.0], &[1.0, 6.0, 11.0, 6.0]).unwrap(),
            TransferFunction::new(&[4.0], &[1.0, 0.1, 4.0]).unwrap(),
            TransferFunction::new(&[3.0, 0.5, 4.0], &[1.0, 0.2, 3.0, 0.1, 0.0]).unwrap(),
        ];
        let mut ws = MarginWorkspace::new();
        let mut derived = 0;
        for g in plants {
            for delay in [0.0, 0.05, 0.5, 2.0] {
                let l = crate::NyquistChecked::new(crate::Series::new(
                    pid,
                    g.clone().with_delay(delay).unwrap(),
                ));
                for floor in [0.0, 1e-4] {
                    ws.analyze(
                        &l,
                        &FrequencyGrid::default(),
                        MarginOptions {
                            magnitude_floor: floor,
                        },
                    )
                    .unwrap();
                    for x in ws.samples.items.iter().filter(|x| x.derived) {
                        let exact = l.phase(x.w);
                        assert!(
                            (x.phase - exact).abs() <= 1e-11 * exact.abs().max(1.0),
                            "{} {} {exact}",
                            x.w,
                            x.phase
                        );
                        derived += 1;
                    }
                }
            }
        }
        assert!(derived > 1000, "{derived}");
    }

    #[test]
    fn bad_floor_is_rejected() {
        let l = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
        for bad in [-1.0, f64::NAN] {
            assert!(
                all_margins(
                    &l,
                    &FrequencyGrid::default(),
                    MarginOptions {
                        magnitude_floor: bad
                    }
                )
                .is_err()
            );
        }
    }
}
