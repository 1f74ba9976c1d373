//! Issue 11, speed: the full analysis (`MarginWorkspace::analyze`, which `all_margins` wraps)
//! samples L once and derives crossings, peaks and the Nyquist winding from those samples. These
//! tests compare it with the independent paths on random PID loops with and without dead time:
//! the grid's own crossover search, the separate Nyquist walk (`nyquist`), and dense sweeps
//! (ten and twenty-five times the grid's density) for the phase crossovers and the peaks.

use freqspec::{
    FrequencyGrid, FrequencyResponse, MarginOptions, MarginWorkspace, ParallelPid, Series,
    TransferFunction, all_margins, nyquist_stability,
};
use proptest::prelude::*;

fn plant(taus: &[f64], gain: f64) -> TransferFunction {
    let mut den = vec![1.0];
    for &t in taus {
        let mut next = vec![0.0; den.len() + 1];
        for (i, c) in den.iter().enumerate() {
            next[i] += c * t;
            next[i + 1] += c;
        }
        den = next;
    }
    TransferFunction::new(&[gain], &den).unwrap()
}

/// ω on a logarithmic sweep of `per_decade` points per decade over the grid.
fn sweep(grid: &FrequencyGrid, per_decade: usize) -> impl Iterator<Item = f64> {
    let (lo, hi) = (grid.omega_min().log10(), grid.omega_max().log10());
    let n = ((hi - lo) * per_decade as f64).ceil() as usize;
    (0..=n).map(move |i| 10f64.powf(lo + (hi - lo) * i as f64 / n as f64))
}

/// The phase crossovers with |L| ≥ floor on a dense sweep: (ω_a, ω_b) brackets.
fn dense_phase_crossings<L: FrequencyResponse>(
    l: &L,
    grid: &FrequencyGrid,
    floor: f64,
) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64, f64)> = sweep(grid, 400)
        .map(|w| {
            (
                w,
                (l.phase(w) + std::f64::consts::PI) / (2.0 * std::f64::consts::PI),
                l.magnitude(w),
            )
        })
        .collect();
    let mut out = Vec::new();
    for p in pts.windows(2) {
        let (a, b) = (p[0], p[1]);
        let (ka, kb) = (a.1.floor() as i64, b.1.floor() as i64);
        for _ in 0..(ka - kb).abs() {
            // Only brackets clearly above the floor (the fast path's floor test is on the
            // crossing itself).
            if a.2.min(b.2) >= floor * 1.01 {
                out.push((a.0, b.0));
            }
        }
    }
    out
}

fn check_loop<L>(
    l: &L,
    ws: &mut MarginWorkspace,
    nyquist_checked: bool,
) -> Result<(), TestCaseError>
where
    L: FrequencyResponse + freqspec::ClosedLoopStability + freqspec::OpenLoopPoles,
{
    let grid = FrequencyGrid::default();
    let opts = MarginOptions::default();
    let Ok(m) = ws.analyze(l, &grid, opts) else {
        return Ok(());
    };
    let m = m.clone();
    // Same result as a fresh `all_margins` (no state leaks through the reused storage).
    prop_assert_eq!(&m, &all_margins(l, &grid, opts).unwrap());
    // Stability: the walk along the samples and the separate Nyquist walk agree (same verdict,
    // the same smallest |1 + L| up to the last bits of the grid's points).
    if nyquist_checked {
        let separate = nyquist_stability(l, &grid);
        prop_assert_eq!(
            m.stability.is_stable(),
            separate.is_stable(),
            "{:?} {:?}",
            m.stability,
            separate
        );
        prop_assert_eq!(m.stability.margin().is_some(), separate.margin().is_some());
        if let (Some(a), Some(b)) = (m.stability.margin(), separate.margin()) {
            prop_assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-300), "{} {}", a, b);
        }
    }
    // Gain crossovers: bit for bit those of the grid's search.
    if let Ok(c) = grid.gain_crossovers(l) {
        prop_assert_eq!(m.phase_margins.as_slice(), c.as_slice());
    }
    // Phase crossovers: every dense bracket clearly above the floor holds one of the fast path's
    // crossings.
    for (a, b) in dense_phase_crossings(l, &grid, opts.magnitude_floor) {
        prop_assert!(
            m.gain_margins
                .iter()
                .any(|c| c.omega >= a * (1.0 - 1e-12) && c.omega <= b * (1.0 + 1e-12)),
            "no phase crossover in [{}, {}]: {:?}",
            a,
            b,
            m.gain_margins
        );
    }
    for c in &m.gain_margins {
        let q = (c.phase + std::f64::consts::PI) / (2.0 * std::f64::consts::PI);
        // Refined to ~1e-14 in ln ω: q to 1e-9 of its size (a delay's phase reaches 1e5 rad).
        prop_assert!((q - q.round()).abs() < 1e-9 * q.abs().max(1.0), "{:?}", c);
    }
    // Peaks: against the dense sweep, each of its local maxima within 5 % of its largest
    // sample refined by golden-section search (a sharp peak of a nearly unstable loop falls
    // between even dense samples).
    let ws_: Vec<f64> = sweep(&grid, 1000).collect();
    let quantity = |w: f64, k: usize| {
        let v = l.response(w);
        let d = (1.0 + v).norm();
        [1.0 / d, v.norm() / d, (1.0 - v).norm() / d][k]
    };
    let fast = [m.ms.magnitude, m.mt.magnitude, 2.0 / m.disk_margin.alpha];
    for (k, &fast_k) in fast.iter().enumerate() {
        let vals: Vec<f64> = ws_.iter().map(|&w| quantity(w, k)).collect();
        let top = vals.iter().copied().fold(0.0_f64, f64::max);
        let mut reference = top;
        for i in 0..vals.len() {
            let left = if i > 0 {
                vals[i - 1]
            } else {
                f64::NEG_INFINITY
            };
            let right = vals.get(i + 1).copied().unwrap_or(f64::NEG_INFINITY);
            if vals[i] >= 0.95 * top && vals[i] >= left && vals[i] >= right {
                let (mut a, mut b) = (
                    ws_[i.saturating_sub(1)].ln(),
                    ws_[(i + 1).min(vals.len() - 1)].ln(),
                );
                let g = 0.618_033_988_749_894_8;
                for _ in 0..80 {
                    let (c, d) = (b - g * (b - a), a + g * (b - a));
                    if quantity(c.exp(), k) > quantity(d.exp(), k) {
                        b = d
                    } else {
                        a = c
                    }
                }
                reference = reference.max(quantity((0.5 * (a + b)).exp(), k));
            }
        }
        prop_assert!(
            (fast_k - reference).abs() <= 1e-9 * reference,
            "peak {}: fast {} vs dense and refined {}",
            k,
            fast_k,
            reference
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// PID on (K e^{−sL})/Π(τᵢ s + 1), 2–3 lags, with and without dead time, and PID on one lag.
    /// (With one lag and a delay, |L| ∝ 1/ω stays above the magnitude floor over the whole grid
    /// and the 1e6 rad/s grid holds ~10⁵ phase crossovers: correct, listed, but slow to test.)
    #[test]
    fn fast_analysis_matches_the_independent_paths(
        kp in 0.2f64..5.0,
        ki in 0.05f64..3.0,
        kd in 0.0f64..2.0,
        tf in 0.01f64..0.3,
        taus in prop::collection::vec(0.1f64..5.0, 2..4),
        gain in 0.3f64..3.0,
        delay in prop_oneof![Just(0.0), 0.01f64..1.5],
    ) {
        let mut ws = MarginWorkspace::new();
        let c = ParallelPid::new(kp, ki, kd, tf).unwrap();
        let g = plant(&taus, gain);
        check_loop(&Series::new(c, g.clone().with_delay(delay).unwrap()), &mut ws, true)?;
        // The same workspace, reused on the rational loop (Routh) and on it checked by Nyquist.
        check_loop(&Series::new(c, g.clone()), &mut ws, false)?;
        check_loop(&freqspec::NyquistChecked::new(Series::new(c, g)), &mut ws, true)?;
        check_loop(&Series::new(c, plant(&taus[..1], gain)), &mut ws, false)?;
    }
}
