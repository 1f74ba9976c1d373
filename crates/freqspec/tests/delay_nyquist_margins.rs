//! Issue 11, frequency-domain half: published margins, the exact delay, Nyquist against Routh
//! (exact roots) on random rational loops and against a Padé(6) approximant on delayed loops.

use approx::assert_relative_eq;
use freqspec::{
    ClosedLoopStability, Delay, FrequencyGrid, FrequencyResponse, MarginOptions, ParallelPid,
    Series, Stability, TransferFunction, all_margins, nyquist, nyquist_stability,
};
use proptest::prelude::*;

fn tf(n: &[f64], d: &[f64]) -> TransferFunction {
    TransferFunction::new(n, d).unwrap()
}

fn margins<L: FrequencyResponse + ClosedLoopStability>(l: &L) -> freqspec::LoopMargins {
    all_margins(l, &FrequencyGrid::default(), MarginOptions::default()).unwrap()
}

#[test]
fn classic_example_one() {
    // 1/(s³ + 2s² + s): GM 2.0 at 1 rad/s, PM 21.386° at 0.68233 rad/s (PAPER-NOTES).
    let m = margins(&tf(&[1.0], &[1.0, 2.0, 1.0, 0.0]));
    assert_eq!(m.gain_margins.len(), 1);
    assert_relative_eq!(m.gain_margins[0].gain_margin(), 2.0, max_relative = 1e-9);
    assert_relative_eq!(m.gain_margins[0].omega, 1.0, max_relative = 1e-9);
    assert_eq!(m.phase_margins.len(), 1);
    assert!((m.phase_margins[0].phase_margin_deg() - 21.386).abs() < 5e-4);
    assert!((m.phase_margins[0].omega - 0.68233).abs() < 5e-6);
    assert!(m.stability.is_stable());
}

#[test]
fn classic_example_two() {
    // 25/(s³ + 10s² + 10s + 10): GM 3.6 at 3.1623, PM 29.11° at 1.7844.
    let m = margins(&tf(&[25.0], &[1.0, 10.0, 10.0, 10.0]));
    assert_eq!(m.gain_margins.len(), 1);
    assert_relative_eq!(m.gain_margins[0].gain_margin(), 3.6, max_relative = 1e-9);
    assert_relative_eq!(m.gain_margins[0].omega, 10f64.sqrt(), max_relative = 1e-9);
    assert!((m.phase_margins[0].phase_margin_deg() - 29.11).abs() < 5e-3);
    assert!((m.phase_margins[0].omega - 1.7844).abs() < 5e-5);
    assert!(m.stability.is_stable());
}

#[test]
fn matlab_pidtune_pi_example() {
    // MATLAB's pidtune documentation: PI Kp = 1.14, Ki = 0.454 on 1/(s + 1)³, PM ≈ 60° at ≈ 0.52.
    let c = ParallelPid::new(1.14, 0.454, 0.0, 0.0).unwrap();
    let l = Series::new(c, tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]));
    let m = margins(&l);
    assert_eq!(m.phase_margins.len(), 1);
    assert!((m.phase_margins[0].phase_margin_deg() - 60.0).abs() < 0.05);
    assert!((m.phase_margins[0].omega - 0.52).abs() < 0.005);
    assert!(m.stability.is_stable());
    // The peaks are consistent with the margins: 1/Ms ≤ min |1 + L| at the crossovers.
    for c in &m.phase_margins {
        let d = (1.0 + l.response(c.omega)).norm();
        assert!(m.stability_margin() <= d + 1e-12);
    }
}

#[test]
fn delayed_loop_has_many_gain_margins_and_the_delay_margin_is_exact() {
    // Adding the delay margin to the loop's dead time puts it on the stability boundary.
    let g = tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
    let c = ParallelPid::new(1.14, 0.454, 0.0, 0.0).unwrap();
    let l = Series::new(c, g.clone().with_delay(0.5).unwrap());
    let m = margins(&l);
    assert!(m.gain_margins.len() >= 2, "{:?}", m.gain_margins);
    assert!(m.stability.is_stable());
    let dm = m.delay_margin.unwrap();
    // PM 60.01° at 0.52145 without delay: the 0.5 s delay takes 0.5 s of its 2.0086 s.
    assert_relative_eq!(dm, 2.008_605_293 - 0.5, max_relative = 1e-6);
    let grid = FrequencyGrid::default();
    for (extra, stable) in [(0.99, true), (1.01, false)] {
        let l = Series::new(c, g.clone().with_delay(0.5 + extra * dm).unwrap());
        assert_eq!(nyquist_stability(&l, &grid).is_stable(), stable, "{extra}");
    }
}

#[test]
fn pure_delay_phase() {
    let d = Delay::new(2.5).unwrap();
    for w in [1e-3, 0.7, 3.0, 1e3] {
        assert_eq!(d.phase(w).to_bits(), (-w * 2.5).to_bits());
    }
}

/// Padé (n, n) approximant of e^{−sL}: Σ c_k (−sL)^k / Σ c_k (sL)^k,
/// c_k = (2n − k)! n! / ((2n)! k! (n − k)!), highest power first.
fn pade(n: usize, l: f64) -> (Vec<f64>, Vec<f64>) {
    let fact = |m: usize| (1..=m).map(|i| i as f64).product::<f64>();
    let c: Vec<f64> = (0..=n)
        .map(|k| fact(2 * n - k) * fact(n) / (fact(2 * n) * fact(k) * fact(n - k)))
        .collect();
    let num = (0..=n).rev().map(|k| c[k] * (-l).powi(k as i32)).collect();
    let den = (0..=n).rev().map(|k| c[k] * l.powi(k as i32)).collect();
    (num, den)
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The margin of a rational loop's exact (root-based) verdict, and whether it is far from the
/// boundary: every closed-loop root is well off the imaginary axis.
fn exact(l: &TransferFunction) -> Option<bool> {
    match l.closed_loop_stability() {
        Stability::Stable { margin } if margin > 1e-3 => Some(true),
        Stability::Unstable { margin } if margin < -1e-3 => Some(false),
        _ => None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Nyquist agrees with the exact closed-loop roots on random rational loops: strictly proper,
    /// degree 1–5, random (also right-half-plane) poles, integrators 0–2, gains over 4 decades.
    #[test]
    fn nyquist_agrees_with_routh(
        poles in prop::collection::vec((-3.0f64..1.0, 0.0f64..3.0, prop::bool::ANY), 1..4),
        zeros in prop::collection::vec(-4.0f64..2.0, 0..2),
        integrators in 0usize..3,
        log_gain in -2.0f64..2.0,
    ) {
        // Denominator from real poles and complex pairs.
        let mut den = vec![1.0];
        for &(re, im, pair) in &poles {
            if pair && im > 0.1 {
                den = poly_mul(&den, &[1.0, -2.0 * re, re * re + im * im]);
            } else {
                den = poly_mul(&den, &[1.0, -re]);
            }
        }
        for _ in 0..integrators {
            den = poly_mul(&den, &[1.0, 0.0]);
        }
        let mut num = vec![10f64.powf(log_gain)];
        for &z in &zeros {
            num = poly_mul(&num, &[1.0, -z]);
        }
        prop_assume!(num.len() < den.len());
        let l = TransferFunction::new(&num, &den).unwrap();
        // Open-loop poles on the axis other than the integrators are excluded by construction.
        prop_assume!(l.poles().iter().all(|p| p.norm() == 0.0 || p.re.abs() > 1e-3));
        let Some(expected) = exact(&l) else { return Ok(()); };
        let grid = FrequencyGrid::default();
        match nyquist(&l, &grid) {
            Ok(r) => {
                prop_assert_eq!(r.stability().is_stable(), expected, "{:?} {:?}", l, r);
            }
            // The grid may not resolve a loop (e.g. |L| ≤ 1 at 1e-4 rad/s with integrators);
            // then the verdict is Unknown, never "stable".
            Err(e) => {
                prop_assert_eq!(nyquist_stability(&l, &grid), Stability::Unknown, "{}", e);
            }
        }
        // Routh–Hurwitz on the same characteristic polynomial agrees too.
        let mut cl = den.clone();
        let off = den.len() - num.len();
        for (i, c) in num.iter().enumerate() {
            cl[off + i] += c;
        }
        prop_assert_eq!(freqspec::routh_hurwitz(&cl).unwrap().is_stable(), expected);
    }

    /// On delayed loops away from the boundary, Nyquist on the exact delay agrees with the exact
    /// roots of the loop with the delay replaced by its Padé(6) approximant.
    #[test]
    fn nyquist_agrees_with_pade6_on_delayed_loops(
        tau in 0.2f64..3.0,
        delay in 0.01f64..1.0,
        kp in 0.1f64..6.0,
        ti in 0.3f64..10.0,
        order in 1usize..4,
    ) {
        let mut den = vec![1.0];
        for _ in 0..order {
            den = poly_mul(&den, &[tau, 1.0]);
        }
        let c = ParallelPid::new(kp, kp / ti, 0.0, 0.0).unwrap();
        let g = TransferFunction::new(&[1.0], &den).unwrap();
        let delayed = Series::new(c, g.clone().with_delay(delay).unwrap());
        let (pn, pd) = pade(6, delay);
        let rational = TransferFunction::from_pid(c).unwrap().series(&g).unwrap()
            .series(&TransferFunction::new(&pn, &pd).unwrap()).unwrap();
        let Some(expected) = exact(&rational) else { return Ok(()); };
        // Away from the boundary: the Nyquist curve keeps a distance from −1.
        let m = all_margins(&delayed, &FrequencyGrid::default(), MarginOptions::default()).unwrap();
        prop_assume!(m.ms.magnitude < 20.0);
        let r = nyquist(&delayed, &FrequencyGrid::default()).unwrap();
        prop_assert_eq!(r.stability().is_stable(), expected, "{:?}", r);
        prop_assert_eq!(m.stability.is_stable(), expected);
    }
}

#[test]
fn loop_spec_evaluates_pid_on_general_and_delayed_plants() {
    use freqspec::{LoopSpec, StandardPid};
    // A spec for a process loop: PM ≥ 45°, crossover in [0.1, 2] rad/s.
    let spec = LoopSpec::builder()
        .phase_margin_deg(45.0)
        .unwrap()
        .crossover_range(0.1, 2.0)
        .unwrap()
        .noise_attenuation(20.0, -10.0)
        .unwrap()
        .disturbance_rejection(0.01, -20.0)
        .unwrap()
        .build();
    let g = tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
    let c = StandardPid::new(1.14, 1.14 / 0.454, 0.0, 0.0).unwrap();
    let r = spec.evaluate(&Series::new(c, g.clone())).unwrap();
    assert!(r.stability.is_stable());
    assert!((r.phase_margin_deg - 60.01).abs() < 0.01);
    assert!(r.feasible(), "{r:?}");
    // With a dead time the PM drops by ωc·L (ωc unchanged, |e^{-jωL}| = 1).
    let d = spec
        .evaluate(&Series::new(c, g.clone().with_delay(0.5).unwrap()))
        .unwrap();
    assert!((r.gain_crossover - d.gain_crossover).abs() < 1e-12);
    assert_relative_eq!(
        r.phase_margin_deg - d.phase_margin_deg,
        (0.5 * r.gain_crossover).to_degrees(),
        max_relative = 1e-9
    );
    assert!(d.stability.is_stable());
    // Past its delay margin the loop is unstable, and the report infeasible.
    let u = spec
        .evaluate(&Series::new(c, g.with_delay(2.2).unwrap()))
        .unwrap();
    assert!(!u.stability.is_stable());
    assert!(!u.feasible());
}
