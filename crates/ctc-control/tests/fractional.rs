//! The discrete fractional-order PID against the exact fractional operators: frequency response
//! (from z = e^{jωT}), the step response of s^(−0.5), agreement with the integer PID at
//! λ = μ = 1, the stepped law against its own transfer function, anti-windup and bad input.

use ctc_control::controllers::{FractionalPid, OustaloupBand, ParallelPid, ROBUST_PID_EQ32};
use ctc_control::{
    AntiWindup, CtcError, DEFAULT_SAMPLE_PERIOD, DiscreteFractionalPid, DiscretePid, OutputLimit,
};
use freqspec::FrequencyResponse;
use num_complex::Complex64;

const T: f64 = DEFAULT_SAMPLE_PERIOD;
const NYQUIST: f64 = core::f64::consts::PI / T;

/// Max |dB| and |degrees| of discrete / exact over [lo, hi] (300 log-spaced points).
fn worst(
    d: &DiscreteFractionalPid,
    exact: impl Fn(f64) -> Complex64,
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    let (mut db, mut deg) = (0.0f64, 0.0f64);
    for i in 0..=300 {
        let w = lo * (hi / lo).powf(f64::from(i) / 300.0);
        let h = d.frequency_response(w);
        let q = Complex64::new(h.re, h.im) / exact(w);
        db = db.max((20.0 * q.norm().log10()).abs());
        deg = deg.max(q.arg().to_degrees().abs());
    }
    (db, deg)
}

fn assert_within(
    d: &DiscreteFractionalPid,
    exact: impl Fn(f64) -> Complex64,
    (lo, hi): (f64, f64),
    (max_db, max_deg): (f64, f64),
    what: &str,
) {
    let (db, deg) = worst(d, exact, lo, hi);
    assert!(
        db <= max_db && deg <= max_deg,
        "{what} on [{lo}, {hi}]: {db} dB, {deg}° (bounds {max_db} dB, {max_deg}°)"
    );
}

/// The loop's band (crossover 50–150, the flat-phase band ⊂ [37.5, 200], ωt = 350) and
/// 0.2·Nyquist (628 rad/s).
const LOOP: (f64, f64) = (1.0, 200.0);
const OMEGA_T: (f64, f64) = (1.0, 350.0);
const FIFTH_OF_NYQUIST: (f64, f64) = (1.0, 0.2 * NYQUIST);

#[test]
fn discrete_half_integrator_matches_the_fractional_power() {
    // Measured: 0.011 dB / 0.58° on [1, 200]; 0.053 dB / 0.94° on [1, 350];
    // 0.148 dB / 1.79° up to 0.2·Nyquist (Oustaloup's edge error plus Tustin's warping).
    let half = FractionalPid::new(0.0, 1.0, 0.0, 0.5, 1.0, 0.0).unwrap();
    let d = DiscreteFractionalPid::new(half, OustaloupBand::DELTA_1KHZ, T).unwrap();
    let exact = |w: f64| Complex64::from_polar(w.powf(-0.5), -core::f64::consts::FRAC_PI_4);
    assert_within(&d, exact, LOOP, (0.012, 0.6), "s^-0.5");
    assert_within(&d, exact, OMEGA_T, (0.055, 0.95), "s^-0.5");
    assert_within(&d, exact, FIFTH_OF_NYQUIST, (0.15, 1.8), "s^-0.5");
    // A narrower band is measurably worse in the loop's band: the test can tell them apart.
    let narrow = OustaloupBand::new(5, 1e-2, 1e3).unwrap();
    let d = DiscreteFractionalPid::new(half, narrow, T).unwrap();
    assert!(worst(&d, exact, LOOP.0, LOOP.1).1 > 2.0);
}

#[test]
fn discrete_fractional_terms_match_over_all_orders() {
    // Each term alone, orders across (0, 2), against the exact continuous term (the D term with
    // its filter Tf = 2 ms). Measured worst over the orders: [1, 200]: 0.055 dB / 1.10°;
    // [1, 350]: 0.163 dB / 2.07°; [1, 0.2·Nyquist]: 0.54 dB / 4.25°. The error is largest for
    // orders near 0 and 2 (remainders |α| → 1).
    let band = OustaloupBand::DELTA_1KHZ;
    for order in [0.1, 0.5, 0.9, 1.1, 1.5, 1.9] {
        let i = FractionalPid::new(0.0, 1.0, 0.0, order, 1.0, 0.0).unwrap();
        let d = FractionalPid::new(0.0, 0.0, 1.0, 1.0, order, 0.002).unwrap();
        for c in [i, d] {
            let law = DiscreteFractionalPid::new(c, band, T).unwrap();
            let what = format!("{c:?}");
            assert_within(&law, |w| c.response(w), LOOP, (0.06, 1.15), &what);
            assert_within(&law, |w| c.response(w), OMEGA_T, (0.17, 2.1), &what);
            assert_within(
                &law,
                |w| c.response(w),
                FIFTH_OF_NYQUIST,
                (0.55, 4.3),
                &what,
            );
        }
    }
}

#[test]
fn discrete_fopid_matches_the_exact_controller() {
    // Measured: 0.023 dB / 0.20° on [1, 200]; 0.038 dB / 0.44° on [1, 350]; 0.071 dB / 0.97°
    // up to 0.2·Nyquist.
    let c = FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004).unwrap();
    let d = DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, T).unwrap();
    assert_within(&d, |w| c.response(w), LOOP, (0.025, 0.21), "FOPID");
    assert_within(&d, |w| c.response(w), OMEGA_T, (0.04, 0.45), "FOPID");
    assert_within(
        &d,
        |w| c.response(w),
        FIFTH_OF_NYQUIST,
        (0.075, 1.0),
        "FOPID",
    );
}

#[test]
fn half_integrator_step_response_is_two_sqrt_t_over_pi() {
    // The step response of s^(−1/2) is t^(1/2)/Γ(3/2) = 2√(t/π). Measured worst relative error
    // 1.58% over [0.02, 5] s and 0.66% over [0.05, 2] s; outside, the band edges show (6% at
    // 20 s, where 1/t approaches ωb).
    let half = FractionalPid::new(0.0, 1.0, 0.0, 0.5, 1.0, 0.0).unwrap();
    let mut d = DiscreteFractionalPid::new(half, OustaloupBand::DELTA_1KHZ, T).unwrap();
    let y: Vec<f64> = (0..=5000).map(|_| d.update(1.0).unwrap()).collect();
    let worst = |lo: f64, hi: f64| {
        y.iter()
            .enumerate()
            .map(|(k, &v)| (k as f64 * T, v))
            .filter(|&(t, _)| t >= lo && t <= hi)
            .map(|(t, v)| (v / (2.0 * (t / core::f64::consts::PI).sqrt()) - 1.0).abs())
            .fold(0.0f64, f64::max)
    };
    assert!(worst(0.02, 5.0) <= 0.016, "{}", worst(0.02, 5.0));
    assert!(worst(0.05, 2.0) <= 0.007, "{}", worst(0.05, 2.0));
}

#[test]
fn lambda_mu_one_is_the_integer_discrete_pid() {
    let limit = OutputLimit::symmetric(200.0).unwrap();
    for aw in [
        AntiWindup::None,
        AntiWindup::ConditionalIntegration,
        AntiWindup::BackCalculation {
            tracking_time: 0.02,
        },
    ] {
        for g in [
            ROBUST_PID_EQ32.to_parallel(),
            ctc_control::controllers::angel_viola_2018(),
            ParallelPid::new(3.0, 20.0, 0.0, 0.0).unwrap(),
        ] {
            let mut f = DiscreteFractionalPid::new(g, OustaloupBand::DELTA_1KHZ, T)
                .unwrap()
                .with_output_limit(limit)
                .with_anti_windup(aw)
                .unwrap();
            let mut p = DiscretePid::new(g, T)
                .unwrap()
                .with_output_limit(limit)
                .with_anti_windup(aw)
                .unwrap();
            let mut scale = 1.0f64;
            for k in 0..3000 {
                let e = 0.05 * (0.01 * f64::from(k)).sin() + if k < 500 { 0.02 } else { 0.0 };
                let (a, b) = (f.update(e).unwrap(), p.update(e).unwrap());
                scale = scale.max(b.abs());
                assert!((a - b).abs() <= 1e-12 * scale, "{k}: {a} {b}");
            }
            assert!((f.integrator() - p.integrator()).abs() <= 1e-12 * scale);
            for w in [0.5, 10.0, 76.5, 350.0, 2000.0] {
                let (a, b) = (f.frequency_response(w), p.frequency_response(w));
                assert!((a - b).norm() <= 1e-12 * b.norm(), "{w}: {a} {b}");
            }
        }
    }
}

#[test]
fn stepped_law_has_the_stated_transfer_function() {
    // Without the integrator (Ki = 0) and with a band starting at 1 rad/s the impulse response
    // decays within 25 s; its DTFT must equal frequency_response.
    let c = FractionalPid::new(2.0, 0.0, 0.05, 1.0, 1.4, 0.003).unwrap();
    let band = OustaloupBand::new(5, 1.0, 1e4).unwrap();
    let mut d = DiscreteFractionalPid::new(c, band, T).unwrap();
    let h: Vec<f64> = (0..25_000)
        .map(|k| d.update(if k == 0 { 1.0 } else { 0.0 }).unwrap())
        .collect();
    assert!(h[h.len() - 1].abs() < 1e-12);
    for w in [3.0, 50.0, 400.0, 2500.0] {
        let dtft: Complex64 = h
            .iter()
            .enumerate()
            .map(|(k, &v)| Complex64::from_polar(v, -w * T * k as f64))
            .sum();
        let r = d.frequency_response(w);
        let r = Complex64::new(r.re, r.im);
        assert!((dtft - r).norm() <= 1e-9 * r.norm(), "{w}: {dtft} {r}");
    }
}

#[test]
fn anti_windup_bounds_the_fractional_integrator() {
    let c = FractionalPid::new(2.0, 50.0, 0.01, 0.7, 0.9, 0.005).unwrap();
    let law = |aw| {
        DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, T)
            .unwrap()
            .with_output_limit(OutputLimit::symmetric(1.0).unwrap())
            .with_anti_windup(aw)
            .unwrap()
    };
    let integrator_after = |mut d: DiscreteFractionalPid, steps: usize| {
        for _ in 0..steps {
            assert!(d.update(0.1).unwrap().abs() <= 1.0);
        }
        d.integrator()
    };
    let none = law(AntiWindup::None);
    assert!(integrator_after(none, 20_000) > 5.0 * integrator_after(none, 2_000));
    let clamp = law(AntiWindup::ConditionalIntegration);
    let (a, b) = (
        integrator_after(clamp, 5_000),
        integrator_after(clamp, 50_000),
    );
    assert!((a - b).abs() <= 1e-12 * a.abs() && a.abs() < 2.0, "{a} {b}");
    // Recovery after saturation: steps until the output leaves the limit once the error reverses.
    let recovery = |aw| {
        let mut d = law(aw);
        for _ in 0..2_000 {
            d.update(1.0).unwrap();
        }
        (1..=100_000)
            .find(|_| d.update(-0.1).unwrap() < 1.0)
            .unwrap_or(usize::MAX)
    };
    assert!(recovery(AntiWindup::None) > 1_000);
    assert!(recovery(AntiWindup::ConditionalIntegration) <= 20);
    assert!(
        recovery(AntiWindup::BackCalculation {
            tracking_time: 0.02
        }) <= 20
    );
}

#[test]
fn bad_input_is_an_error_and_leaves_the_state() {
    let c = FractionalPid::new(2.0, 50.0, 0.01, 0.7, 0.9, 0.005).unwrap();
    let mut d = DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, T).unwrap();
    d.update(0.2).unwrap();
    let before = d;
    for e in [f64::NAN, f64::INFINITY] {
        assert!(matches!(
            d.update(e),
            Err(CtcError::NonFiniteInput {
                quantity: "error",
                ..
            })
        ));
    }
    assert_eq!(d, before);
    // Reset gives the initial response again, bit for bit.
    let mut fresh = DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, T).unwrap();
    d.reset();
    for e in [0.1, -0.3, 0.2] {
        assert_eq!(
            d.update(e).unwrap().to_bits(),
            fresh.update(e).unwrap().to_bits()
        );
    }
    for t in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, t),
            Err(CtcError::InvalidParameter {
                name: "sample_period",
                ..
            })
        ));
    }
    let huge = FractionalPid::new(1.0, 0.0, 1e300, 1.0, 0.5, 1e-300).unwrap();
    assert!(matches!(
        DiscreteFractionalPid::new(huge, OustaloupBand::DELTA_1KHZ, T),
        Err(CtcError::InvalidParameter { name: "gains", .. })
    ));
    assert!(matches!(
        d.with_anti_windup(AntiWindup::BackCalculation {
            tracking_time: -1.0
        }),
        Err(CtcError::InvalidParameter {
            name: "tracking_time",
            ..
        })
    ));
}

#[test]
fn joint_fractional_pids_follow_the_joint_law_protocol() {
    use ctc_control::nalgebra::Vector3;
    use ctc_control::{JointFractionalPids, JointLaw, JointMeasurement, JointPids, JointReference};
    // λ = μ = 1 per joint is JointPids, through the trait, with the realised output clamped
    // further down the chain (as the torque limit does) handed back to commit.
    let g = ROBUST_PID_EQ32;
    let mut f = JointFractionalPids::<3>::uniform(
        DiscreteFractionalPid::new(g, OustaloupBand::DELTA_1KHZ, T).unwrap(),
    );
    let mut p = JointPids::<3>::uniform(DiscretePid::new(g, T).unwrap());
    let fresh = f.clone();
    let reference = JointReference {
        position: Vector3::zeros(),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
    };
    for k in 0..500 {
        let x = 1e-3 * (0.02 * f64::from(k)).sin();
        let m = JointMeasurement {
            position: Vector3::new(x, -x, 0.5 * x),
            velocity: Vector3::zeros(),
        };
        let (pf, pp) = (f.propose(&m, &reference), p.propose(&m, &reference));
        let before = f.clone();
        let (uf, up) = (f.limit(&pf), p.limit(&pp));
        assert_eq!(f, before, "propose and limit change no state");
        for i in 0..3 {
            assert!(
                (uf[i] - up[i]).abs() <= 1e-12 * up[i].abs().max(1.0),
                "{k} {i}: {} {}",
                uf[i],
                up[i]
            );
        }
        // Each law's own output, clamped (conditional integration compares against it exactly).
        f.commit(pf, &uf.map(|u| u.clamp(-20.0, 20.0)));
        p.commit(pp, &up.map(|u| u.clamp(-20.0, 20.0)));
    }
    for i in 0..3 {
        let (a, b) = (f.laws()[i].integrator(), p.pids()[i].integrator());
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} {b}");
    }
    JointLaw::reset(&mut f);
    assert_eq!(f, fresh);
    // A non-finite joint error is refused without a state change.
    let mut g = fresh.clone();
    assert!(matches!(
        g.update(&Vector3::new(0.0, f64::NAN, 0.0)),
        Err(CtcError::NonFiniteInput { joint: 2, .. })
    ));
    assert_eq!(g, fresh);
}
