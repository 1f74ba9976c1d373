//! Step responses against closed forms (first order 1 − e^{−t/τ}; underdamped second order with
//! its overshoot e^{−ζπ/√(1−ζ²)} and peak time π/ωd) and against an independent RK4 simulation of
//! a PID loop on 1/(s + 1)³ written as differential equations (no transfer-function algebra).

use approx::assert_relative_eq;
use core::f64::consts::PI;
use freqspec::{
    FreqSpecError, ParallelPid, StepOptions, TransferFunction, load_disturbance_step,
    reference_step,
};

#[test]
fn first_order_matches_the_closed_form() {
    let tau = 0.7;
    let g = TransferFunction::new(&[1.0], &[tau, 1.0]).unwrap();
    let r = g.step_response(&StepOptions::new()).unwrap();
    for (&t, &y) in r.time().iter().zip(r.output()) {
        assert!((y - (1.0 - (-t / tau).exp())).abs() < 1e-13, "t = {t}");
    }
    let m = r.metrics().unwrap();
    assert_relative_eq!(m.final_value, 1.0, epsilon = 1e-15);
    assert_relative_eq!(m.rise_time.unwrap(), tau * 9f64.ln(), max_relative = 1e-12);
    assert_relative_eq!(
        m.settling_time.unwrap(),
        tau * 50f64.ln(),
        max_relative = 1e-12
    );
    // ∫₀^T e^{−t/τ} dt = τ (1 − e^{−T/τ}).
    let iae = tau * (1.0 - (-m.horizon / tau).exp());
    assert_relative_eq!(m.iae, iae, max_relative = 1e-12);
    assert_eq!(m.overshoot_percent, Some(0.0));
    assert!(m.horizon >= 20.0 * tau * 0.999);
}

fn second_order(wn: f64, zeta: f64, t: f64) -> f64 {
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let k = zeta / (1.0 - zeta * zeta).sqrt();
    1.0 - (-zeta * wn * t).exp() * ((wd * t).cos() + k * (wd * t).sin())
}

#[test]
fn underdamped_second_order_matches_the_closed_form() {
    let wn = 3.0;
    for zeta in [0.05, 0.2, 0.5, 0.7, 0.9] {
        let g = TransferFunction::new(&[wn * wn], &[1.0, 2.0 * zeta * wn, wn * wn]).unwrap();
        let r = g.step_response(&StepOptions::new()).unwrap();
        for (&t, &y) in r.time().iter().zip(r.output()) {
            assert!(
                (y - second_order(wn, zeta, t)).abs() < 1e-12,
                "ζ = {zeta}, t = {t}"
            );
        }
        let m = r.metrics().unwrap();
        let s = (1.0 - zeta * zeta).sqrt();
        let overshoot = 100.0 * (-zeta * PI / s).exp();
        let peak_time = PI / (wn * s);
        assert!(
            (m.overshoot_percent.unwrap() - overshoot).abs() < 1e-9,
            "ζ = {zeta}: {:?} vs {overshoot}, peak time {} vs {peak_time}, dt {}",
            m.overshoot_percent,
            m.peak_time,
            r.time()[1]
        );
        assert_relative_eq!(m.peak_time, peak_time, max_relative = 1e-9);
        assert_relative_eq!(m.peak, 1.0 + overshoot / 100.0, max_relative = 1e-12);

        // Rise and settling times, IAE: from the closed form on a 100× finer grid, with the
        // crossings found by bisection.
        let fine = 100 * (r.time().len() - 1);
        let dt = m.horizon / fine as f64;
        let bisect = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
            for _ in 0..100 {
                let c = 0.5 * (a + b);
                if (f(a) < 0.0) == (f(c) < 0.0) {
                    a = c;
                } else {
                    b = c;
                }
            }
            0.5 * (a + b)
        };
        let y = |t: f64| second_order(wn, zeta, t);
        let first = |level: f64| {
            let k = (0..fine)
                .find(|&k| y((k + 1) as f64 * dt) >= level)
                .unwrap();
            bisect(&|t| y(t) - level, k as f64 * dt, (k + 1) as f64 * dt)
        };
        assert_relative_eq!(
            m.rise_time.unwrap(),
            first(0.9) - first(0.1),
            max_relative = 1e-10
        );
        let out = |t: f64| (y(t) - 1.0).abs() - 0.02;
        let k = (0..fine).rev().find(|&k| out(k as f64 * dt) > 0.0).unwrap();
        let ts = bisect(&out, k as f64 * dt, (k + 1) as f64 * dt);
        assert_relative_eq!(m.settling_time.unwrap(), ts, max_relative = 1e-10);
        let iae: f64 = (0..fine)
            .map(|k| {
                let t = (k as f64 + 0.5) * dt;
                (y(t) - 1.0).abs() * dt
            })
            .sum();
        // The midpoint reference itself is accurate to about (ω dt)²/24 ≈ 1e-8 relative.
        assert_relative_eq!(m.iae, iae, max_relative = 1e-7);
    }
}

/// The plant of the RK4 comparisons, 1/(s + 1)³ (MATLAB's `pidtune` example).
fn third_order() -> TransferFunction {
    TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0]).unwrap()
}

/// Classical RK4 of x' = f(x) from x = 0 over `times` (`substeps` steps per interval), returning
/// the state `out` at every time.
fn rk4<const N: usize>(
    f: impl Fn(&[f64; N]) -> [f64; N],
    out: usize,
    times: &[f64],
    substeps: usize,
) -> Vec<f64> {
    let mut x = [0.0; N];
    let mut y = vec![x[out]];
    let add = |a: &[f64; N], b: &[f64; N], s: f64| core::array::from_fn(|i| a[i] + s * b[i]);
    for w in times.windows(2) {
        let h = (w[1] - w[0]) / substeps as f64;
        for _ in 0..substeps {
            let k1 = f(&x);
            let k2 = f(&add(&x, &k1, h / 2.0));
            let k3 = f(&add(&x, &k2, h / 2.0));
            let k4 = f(&add(&x, &k3, h));
            x = core::array::from_fn(|i| {
                x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        y.push(x[out]);
    }
    y
}

/// The loop of a parallel PID (Kp + Ki/s + Kd s)/(Tf s + 1) and the plant 1/(s + 1)³ as
/// differential equations: states x₁…x₃ (plant chain), q (filtered error, Tf q' = e − q) and its
/// integral; u = Kp q + Ki ∫q + Kd q'. Reference r, load disturbance d at the plant input.
fn rk4_loop(pid: &ParallelPid, r: f64, d: f64, times: &[f64], substeps: usize) -> Vec<f64> {
    let (kp, ki, kd, tf) = (pid.kp(), pid.ki(), pid.kd(), pid.tf());
    let f = |x: &[f64; 5]| -> [f64; 5] {
        let e = r - x[2];
        let dq = (e - x[3]) / tf;
        let u = kp * x[3] + ki * x[4] + kd * dq + d;
        [-x[0] + u, -x[1] + x[0], -x[2] + x[1], dq, x[3]]
    };
    rk4(f, 2, times, substeps)
}

#[test]
fn pid_loop_matches_an_independent_rk4_simulation() {
    let plant = third_order();
    for pid in [
        ParallelPid::new(2.0, 1.0, 1.0, 0.05).unwrap(),
        ParallelPid::new(1.14, 0.454, 0.0, 0.0).unwrap(), // MATLAB's pidtune PI for this plant
        ParallelPid::new(1.5, 0.0, 0.8, 0.1).unwrap(),    // PD: a steady-state error
    ] {
        let c = TransferFunction::from_pid(pid).unwrap();
        let tf = if pid.tf() > 0.0 { pid.tf() } else { 1.0 };
        let pid_rk = ParallelPid::new(pid.kp(), pid.ki(), pid.kd(), tf).unwrap();
        let reference = reference_step(&c, &plant, &StepOptions::new()).unwrap();
        let disturbance = load_disturbance_step(&c, &plant, &StepOptions::new()).unwrap();
        let (yr, yd) = if pid.tf() > 0.0 {
            (
                rk4_loop(&pid_rk, 1.0, 0.0, reference.time(), 8),
                rk4_loop(&pid_rk, 0.0, 1.0, disturbance.time(), 8),
            )
        } else {
            (
                rk4_pi(&pid, 1.0, 0.0, reference.time(), 8),
                rk4_pi(&pid, 0.0, 1.0, disturbance.time(), 8),
            )
        };
        let worst = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0_f64, f64::max)
        };
        assert!(
            worst(reference.output(), &yr) < 1e-9,
            "{pid:?}: {}",
            worst(reference.output(), &yr)
        );
        assert!(
            worst(disturbance.output(), &yd) < 1e-9,
            "{pid:?}: {}",
            worst(disturbance.output(), &yd)
        );
        // Final values: 1 and 0 with integral action; Kp/(1 + Kp) and 1/(1 + Kp) without.
        let (mr, md) = (reference.metrics().unwrap(), disturbance.metrics().unwrap());
        if pid.ki() > 0.0 {
            assert_relative_eq!(mr.final_value, 1.0, epsilon = 1e-15);
            assert!(md.final_value.abs() < 1e-15);
            assert!(md.rise_time.is_none() && md.overshoot_percent.is_none());
        } else {
            assert_relative_eq!(
                mr.final_value,
                pid.kp() / (1.0 + pid.kp()),
                max_relative = 1e-14
            );
            assert_relative_eq!(md.final_value, 1.0 / (1.0 + pid.kp()), max_relative = 1e-14);
        }
        // The last samples have settled onto the exact final value.
        let last = |r: &freqspec::StepResponse| r.output()[r.output().len() - 1];
        assert!((last(&reference) - mr.final_value).abs() < 0.02 * mr.final_value.abs());
        assert!(mr.settling_time.is_some() && md.settling_time.is_some());
    }
}

/// The PI (Tf = 0) loop: u = Kp e + Ki ∫e.
fn rk4_pi(pid: &ParallelPid, r: f64, d: f64, times: &[f64], substeps: usize) -> Vec<f64> {
    let (kp, ki) = (pid.kp(), pid.ki());
    let f = |x: &[f64; 4]| -> [f64; 4] {
        let e = r - x[2];
        let u = kp * e + ki * x[3] + d;
        [-x[0] + u, -x[1] + x[0], -x[2] + x[1], e]
    };
    rk4(f, 2, times, substeps)
}

#[test]
fn unstable_loops_are_errors_not_panics() {
    // 1/(s + 1)³ has a gain margin of 8: Kp = 10 is unstable.
    let plant = third_order();
    let c = TransferFunction::new(&[10.0], &[1.0]).unwrap();
    let err = reference_step(&c, &plant, &StepOptions::new()).unwrap_err();
    assert!(
        matches!(err, FreqSpecError::UnstableLoop { max_real_part } if max_real_part > 0.0),
        "{err}"
    );
    // Kp = 8: poles ±j√3, marginal, also refused.
    let c = TransferFunction::new(&[8.0], &[1.0]).unwrap();
    assert!(matches!(
        load_disturbance_step(&c, &plant, &StepOptions::new()),
        Err(FreqSpecError::UnstableLoop { .. })
    ));
    // The paper's plant 1/s² with a P controller: undamped, refused.
    let c = TransferFunction::new(&[4.0], &[1.0]).unwrap();
    let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap();
    assert!(reference_step(&c, &g, &StepOptions::new()).is_err());
}

#[test]
fn delayed_loop_converges_with_the_pade_order() {
    // SIMC PI (Kp = 1, Ti = 1) on e^{−0.5 s}/(s + 1), unit load step at the plant input.
    let c = TransferFunction::new(&[1.0, 1.0], &[1.0, 0.0]).unwrap();
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    let metrics = |n| {
        let plant = g.with_pade_delay(0.5, n).unwrap();
        load_disturbance_step(&c, &plant, &StepOptions::new())
            .unwrap()
            .metrics()
            .unwrap()
    };
    let m: Vec<_> = [2, 4, 6, 8].into_iter().map(metrics).collect();
    for mk in &m {
        // IE = Ti/Kp = 1 whatever the plant (the integral term ends at u = −1), to the horizon's
        // truncation (e^{−20}).
        assert!(
            (mk.integral_error - 1.0).abs() < 1e-7,
            "{}",
            mk.integral_error
        );
        // IAE ≥ |IE|.
        assert!(mk.iae >= 1.0 - 1e-7);
    }
    // The IAE changes less and less with the order (measured: 1.00447, 1.00239, 1.00153 for
    // orders 4, 6, 8).
    let d: Vec<f64> = m.windows(2).map(|w| (w[1].iae - w[0].iae).abs()).collect();
    assert!(d[1] < d[0] && d[2] < d[1], "{d:?}");
    assert!(d[2] < 1e-3 * m[3].iae, "{d:?}");
}
