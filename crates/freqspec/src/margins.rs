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
//! Method: L is sampled once on the grid's points; the crossings are found from the samples by
//! the method of [`crate::analysis`] (the same crossings, bit for bit, tested) but without a
//! capacity (a delayed
//! loop has infinitely many phase crossovers: those where |L| stays below
//! [`MarginOptions::magnitude_floor`] over a grid step are not listed — their gain margins are
//! larger than 1/floor). The peaks are taken from one sampling of the grid: every grid-local
//! maximum within 2 % of the largest sample is refined by golden-section search in ln ω (so the
//! many near-equal ripples of a delayed loop's tail are not each refined; a peak narrower than a
//! grid step whose samples are more than 2 % below the largest can be missed — raise the grid's
//! density for very lightly damped loops).

use crate::analysis::{Crossing, FrequencyGrid, Peak, golden_max, illinois};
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
/// result lists (an analysis, not a hot path).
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
    let floor = options.magnitude_floor;
    if !(floor.is_finite() && floor >= 0.0) {
        return Err(FreqSpecError::InvalidParameter {
            name: "magnitude_floor",
            value: floor,
            requirement: "finite and >= 0",
        });
    }
    let mut samples = sample(l, grid)?;
    let phase_margins = gain_crossovers(l, &samples);
    let gain_margins = phase_crossovers(l, &mut samples, floor)?;
    let delay_margins: Vec<f64> = phase_margins.iter().map(delay_margin).collect();
    let delay_margin = delay_margins.iter().copied().reduce(f64::min);
    let [ms, mt, dm] = peaks(l, &samples);
    Ok(LoopMargins {
        gain_margins,
        phase_margins,
        delay_margins,
        delay_margin,
        ms,
        mt,
        disk_margin: DiskMargin::from_peak(dm),
        stability: l.closed_loop_stability_on(grid),
    })
}

/// |S|, |T| and |(1 − L)/(1 + L)| from L.
#[inline]
fn peak_quantities(l: Complex64) -> [f64; 3] {
    let d = 1.0 + l;
    let dn = d.norm();
    [1.0 / dn, l.norm() / dn, (1.0 - l).norm() / dn]
}

/// One grid sample: ln ω, L, ln|L| and (lazily) q = (φ + π)/2π.
struct Sample {
    u: f64,
    l: Complex64,
    g: f64,
    q: Option<f64>,
}

/// L on every grid point (the points of [`FrequencyGrid`]'s walk), once.
fn sample<L: FrequencyResponse + ?Sized>(l: &L, grid: &FrequencyGrid) -> Result<Vec<Sample>> {
    let mut out = Vec::new();
    let mut push = |u: f64| -> Result<()> {
        let w = u.exp();
        let v = l.response(w);
        if v.re.is_nan() || v.im.is_nan() {
            return Err(FreqSpecError::NonFinite {
                quantity: "L",
                omega: w,
            });
        }
        out.push(Sample {
            u,
            l: v,
            g: v.norm().ln(),
            q: None,
        });
        Ok(())
    };
    push(grid.omega_min().ln())?;
    grid.walk(grid.omega_min(), grid.omega_max(), |_, b| push(b))?;
    Ok(out)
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
fn gain_crossovers<L: FrequencyResponse + ?Sized>(l: &L, s: &[Sample]) -> Vec<Crossing> {
    let g = |u: f64| l.magnitude(u.exp()).ln();
    let mut out = Vec::new();
    for i in 1..s.len() {
        let (a, b) = (&s[i - 1], &s[i]);
        if (a.g < 0.0) != (b.g < 0.0) {
            out.push(crossing(l, illinois(g, a.u, b.u, a.g, b.g)));
        } else if i >= 2 {
            let z = &s[i - 2];
            let same_sign = (z.g < 0.0) == (a.g < 0.0);
            if same_sign && a.g.abs() < z.g.abs() && a.g.abs() < b.g.abs() {
                let sg = if a.g > 0.0 { -1.0 } else { 1.0 };
                let (ue, ve) = golden_max(|u| sg * g(u), z.u, b.u);
                let ge = sg * ve;
                if ge.is_finite() && (ge < 0.0) != (a.g < 0.0) {
                    out.push(crossing(l, illinois(g, z.u, ue, z.g, ge)));
                    out.push(crossing(l, illinois(g, ue, b.u, ge, b.g)));
                }
            }
        }
    }
    out
}

/// The phase crossovers from the samples, by the method of [`FrequencyGrid::phase_crossovers`];
/// the phase is evaluated only at samples next to a step where |L| ≥ `floor`, and crossings where
/// |L| < `floor` are not listed.
fn phase_crossovers<L: FrequencyResponse + ?Sized>(
    l: &L,
    s: &mut [Sample],
    floor: f64,
) -> Result<Vec<Crossing>> {
    let q = |u: f64| (l.phase(u.exp()) + PI) / (2.0 * PI);
    let mut out = Vec::new();
    let ln_floor = if floor > 0.0 {
        floor.ln()
    } else {
        f64::NEG_INFINITY
    };
    for i in 1..s.len() {
        if s[i - 1].g < ln_floor && s[i].g < ln_floor {
            continue;
        }
        for j in [i - 1, i] {
            if s[j].q.is_none() {
                let v = q(s[j].u);
                if v.is_nan() {
                    return Err(FreqSpecError::NonFinite {
                        quantity: "phase",
                        omega: s[j].u.exp(),
                    });
                }
                s[j].q = Some(v);
            }
        }
        let (ua, ub) = (s[i - 1].u, s[i].u);
        let (qa, qb) = (s[i - 1].q.unwrap_or(0.0), s[i].q.unwrap_or(0.0));
        let (ka, kb) = (qa.floor() as i64, qb.floor() as i64);
        if ka == kb {
            continue;
        }
        let (lo_k, hi_k) = if ka < kb { (ka + 1, kb) } else { (kb + 1, ka) };
        for k in lo_k..=hi_k {
            let k = k as f64;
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
    Ok(out)
}

/// Ms, Mt and sup |(1 − L)/(1 + L)| over the samples, refined (module docs).
fn peaks<L: FrequencyResponse + ?Sized>(l: &L, samples: &[Sample]) -> [Peak; 3] {
    let mut out = [Peak {
        omega: 0.0,
        magnitude: 0.0,
    }; 3];
    let values: Vec<[f64; 3]> = samples.iter().map(|s| peak_quantities(s.l)).collect();
    for (k, peak) in out.iter_mut().enumerate() {
        let (mut best_u, mut best) = (samples[0].u, values[0][k]);
        for (s, v) in samples.iter().zip(&values) {
            if v[k] > best {
                (best_u, best) = (s.u, v[k]);
            }
        }
        let threshold = best * 0.98;
        let n = samples.len();
        let f = |u: f64| peak_quantities(l.response(u.exp()))[k];
        let mut refined = (best_u, best);
        for i in 0..n {
            let v = values[i][k];
            let left = if i > 0 {
                values[i - 1][k]
            } else {
                f64::NEG_INFINITY
            };
            let right = if i + 1 < n {
                values[i + 1][k]
            } else {
                f64::NEG_INFINITY
            };
            if v >= threshold && v >= left && v >= right {
                let a = samples[i.saturating_sub(1)].u;
                let b = samples[(i + 1).min(n - 1)].u;
                let (u, m) = golden_max(f, a, b);
                if m > refined.1 {
                    refined = (u, m);
                }
            }
        }
        *peak = Peak {
            omega: refined.0.exp(),
            magnitude: refined.1,
        };
    }
    out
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
