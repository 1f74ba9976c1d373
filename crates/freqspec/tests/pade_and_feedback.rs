//! Padé approximants of e^{−sL} against their known coefficients, the exact delay phase −ωL and the
//! theoretical low-frequency phase error; the feedback algebra against G/(1 + GH) evaluated
//! pointwise; closed-loop poles against an independent Routh–Hurwitz count on random polynomials;
//! bad input gives structured errors.

use approx::assert_relative_eq;
use core::f64::consts::PI;
use freqspec::{
    Complex64, FreqSpecError, FrequencyResponse, MAX_PADE_ORDER, TransferFunction, feedback,
    polynomial_roots,
};
use proptest::prelude::*;

fn factorial(n: usize) -> f64 {
    (1..=n).map(|k| k as f64).product()
}

#[test]
fn known_coefficients() {
    // L = 1, order 2 (MATLAB `pade(1, 2)`): (s² − 6s + 12)/(s² + 6s + 12), here scaled so that the
    // constant terms are 1: (s²/12 − s/2 + 1)/(s²/12 + s/2 + 1).
    let p = TransferFunction::pade(1.0, 2).unwrap();
    let expect_den = [1.0 / 12.0, 0.5, 1.0];
    let expect_num = [1.0 / 12.0, -0.5, 1.0];
    for k in 0..3 {
        assert_relative_eq!(p.denominator()[k], expect_den[k], max_relative = 1e-15);
        assert_relative_eq!(p.numerator()[k], expect_num[k], max_relative = 1e-15);
    }
    // L = 0.5, order 3: c = 1, 1/2, 1/10, 1/120 times L^k.
    let p = TransferFunction::pade(0.5, 3).unwrap();
    let den = [0.125 / 120.0, 0.25 / 10.0, 0.25, 1.0];
    let num = [-0.125 / 120.0, 0.25 / 10.0, -0.25, 1.0];
    for k in 0..4 {
        assert_relative_eq!(p.denominator()[k], den[k], max_relative = 1e-15);
        assert_relative_eq!(p.numerator()[k], num[k], max_relative = 1e-15);
    }
    // Order 0 or no delay: 1.
    for p in [
        TransferFunction::pade(0.7, 0).unwrap(),
        TransferFunction::pade(0.0, 5).unwrap(),
    ] {
        assert_eq!((p.numerator(), p.denominator()), (&[1.0][..], &[1.0][..]));
    }
}

#[test]
fn all_pass_with_the_delay_phase_at_low_frequency() {
    let delay = 0.8;
    for n in 1..=8 {
        let p = TransferFunction::pade(delay, n).unwrap();
        for i in 0..200 {
            let w = 10f64.powf(-3.0 + 6.0 * f64::from(i) / 199.0);
            assert_relative_eq!(p.magnitude(w), 1.0, epsilon = 1e-12);
        }
        // Phase error (n!)²/((2n)!(2n+1)!) x^{2n+1}, x = ωL, to leading order, with a relative
        // correction of order x² (< x²/4 for these orders); x is chosen large enough for the
        // predicted error (≥ 1e-9 rad) to stand well above rounding.
        let lead = factorial(n).powi(2) / (factorial(2 * n) * factorial(2 * n + 1));
        let x = (1e-9 / lead).powf(1.0 / (2 * n + 1) as f64).max(0.1);
        let w = x / delay;
        let ratio = (p.phase(w) + w * delay) / (lead * x.powi(2 * n as i32 + 1));
        assert!(
            ratio <= 1.0 + 1e-4 && ratio >= (1.0 - 0.25 * x * x).max(0.0),
            "n = {n}, x = {x}: ratio {ratio}"
        );
        // The phase stays within 1e-6 rad of −ωL up to ωL = 1 from order 4 on.
        if n >= 4 {
            for i in 0..100 {
                let w = f64::from(i + 1) / 100.0 / delay;
                assert!((p.phase(w) + w * delay).abs() < 1e-6, "n = {n}, w = {w}");
            }
        }
        // Continuous phase: n poles and n mirrored zeros each turn by π/2 → −nπ at ω → ∞.
        assert_relative_eq!(p.phase(1e9), -(n as f64) * PI, epsilon = 1e-6);
    }
}

#[test]
fn bad_delays_and_orders_are_errors() {
    for l in [-0.1, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            TransferFunction::pade(l, 3),
            Err(FreqSpecError::InvalidParameter { name: "delay", .. })
        ));
    }
    assert!(matches!(
        TransferFunction::pade(1.0, MAX_PADE_ORDER + 1),
        Err(FreqSpecError::InvalidParameter { name: "order", .. })
    ));
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    assert!(g.with_pade_delay(-1.0, 2).is_err());
    // Polynomials: empty, all-zero, non-finite.
    for bad in [
        &[][..],
        &[0.0, 0.0][..],
        &[1.0, f64::NAN][..],
        &[f64::INFINITY][..],
    ] {
        assert!(matches!(
            TransferFunction::new(&[1.0], bad),
            Err(FreqSpecError::InvalidPolynomial {
                which: "denominator",
                ..
            })
        ));
        assert!(matches!(
            polynomial_roots(bad),
            Err(FreqSpecError::InvalidPolynomial {
                which: "polynomial",
                ..
            })
        ));
    }
    assert!(matches!(
        TransferFunction::new(&[1.0, 0.0, 0.0], &[1.0, 1.0]),
        Err(FreqSpecError::ImproperTransferFunction { .. })
    ));
}

#[test]
fn feedback_is_g_over_one_plus_gh_pointwise() {
    let g = TransferFunction::new(&[2.0, 1.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let h = TransferFunction::new(&[0.5, 1.0, 0.2], &[0.05, 1.0, 0.0]).unwrap();
    let cl = feedback(&g, &h).unwrap();
    for i in 0..50 {
        let w = 10f64.powf(-2.0 + 4.0 * f64::from(i) / 49.0);
        let (gw, hw) = (g.response(w), h.response(w));
        let expect = gw / (1.0 + gw * hw);
        assert!((cl.response(w) - expect).norm() < 1e-12 * expect.norm());
    }
    // The closed loop's poles are the roots of Dg Dh + Ng Nh.
    let s = Complex64::new(-0.3, 0.8);
    let l = g.series(&h).unwrap();
    assert!(
        (l.closed_loop().unwrap().evaluate(s) - l.evaluate(s) / (1.0 + l.evaluate(s))).norm()
            < 1e-12
    );
    for p in l.closed_loop_poles().unwrap() {
        assert!((1.0 + l.evaluate(p)).norm() < 1e-8 * (1.0 + l.evaluate(p).norm()));
    }
}

#[test]
fn pd_controller_adds_no_pole_at_the_origin() {
    // Kp = 1, Ti = ∞, Td = 0.5, Tf = 0.05 as a rational PID: (0.5 s² + s)/(0.05 s² + s).
    let c = TransferFunction::from_pid(
        freqspec::StandardPid::new(1.0, f64::INFINITY, 0.5, 0.05).unwrap(),
    )
    .unwrap();
    let g = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let poles = c.series(&g).unwrap().closed_loop_poles().unwrap();
    assert_eq!(poles.len(), 4);
    assert!(poles.iter().all(|p| p.norm() > 0.1), "{poles:?}");
    assert_relative_eq!(feedback(&g, &c).unwrap().dc_gain(), 0.5, epsilon = 1e-15);
}

/// Number of roots in the open right half plane by the Routh array (first-column sign changes),
/// or `None` if a first-column entry is (nearly) zero (the special cases Routh needs extra rules
/// for, left out of the comparison).
fn routh_rhp_count(p: &[f64]) -> Option<usize> {
    let n = p.len() - 1;
    let mut rows: Vec<Vec<f64>> = vec![
        p.iter().step_by(2).copied().collect(),
        p.iter().skip(1).step_by(2).copied().collect(),
    ];
    let width = rows[0].len();
    for r in &mut rows {
        r.resize(width + 1, 0.0);
    }
    let scale = p.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    while rows.len() < n + 1 {
        let a = &rows[rows.len() - 2];
        let b = &rows[rows.len() - 1];
        if b[0].abs() < 1e-6 * scale {
            return None;
        }
        let next: Vec<f64> = (0..width)
            .map(|j| (b[0] * a[j + 1] - a[0] * b[j + 1]) / b[0])
            .chain(core::iter::once(0.0))
            .collect();
        rows.push(next);
    }
    if rows[n][0].abs() < 1e-6 * scale {
        return None;
    }
    Some(
        rows.windows(2)
            .filter(|w| (w[0][0] < 0.0) != (w[1][0] < 0.0))
            .count(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn roots_agree_with_routh_hurwitz(
        coeffs in prop::collection::vec(-5.0f64..5.0, 2..=9),
    ) {
        prop_assume!(coeffs[0].abs() > 0.1 && coeffs[coeffs.len() - 1].abs() > 0.1);
        let routh = routh_rhp_count(&coeffs);
        prop_assume!(routh.is_some());
        let roots = polynomial_roots(&coeffs).unwrap();
        prop_assert_eq!(roots.len(), coeffs.len() - 1);
        // Roots within 1e-6 of the imaginary axis are where the two tests may honestly differ.
        prop_assume!(roots.iter().all(|r| r.re.abs() > 1e-6 * r.norm().max(1.0)));
        let rhp = roots.iter().filter(|r| r.re > 0.0).count();
        prop_assert_eq!(Some(rhp), routh, "{:?}: roots {:?}", coeffs, roots);
    }

    #[test]
    fn closed_loop_poles_are_zeros_of_one_plus_l(
        num in prop::collection::vec(-3.0f64..3.0, 1..=3),
        den in prop::collection::vec(-3.0f64..3.0, 4..=6),
    ) {
        prop_assume!(num[0].abs() > 0.1 && den[0].abs() > 0.1);
        let l = TransferFunction::new(&num, &den).unwrap();
        let poles = l.closed_loop_poles().unwrap();
        for p in poles {
            // 1 + L(p) = (D + N)(p)/D(p): compare with the polynomial directly.
            let dn = l.closed_loop().unwrap();
            let v = dn.denominator().iter().fold(Complex64::new(0.0, 0.0), |acc, &c| acc * p + c);
            let scale = dn.denominator().iter().enumerate().fold(0.0, |acc, (k, c)| {
                acc + c.abs() * p.norm().powi((dn.denominator().len() - 1 - k) as i32)
            });
            prop_assert!(v.norm() <= 1e-9 * scale, "p = {p}, |D+N| = {}", v.norm());
        }
    }
}
