//! Issue 11, sampled loops: the specs and margins of the loop as implemented at a rate fs
//! (Tustin controller, ZOH plant), checked against a closed form written out here; convergence
//! to the continuous loop as fs → ∞; bad input; `Unknown` stability never satisfied.

use freqspec::{
    ClosedLoopStability, ConstraintKind, DoubleIntegrator, FreqSpecError, FrequencyGrid,
    FrequencyResponse, LoopMargins, LoopSpec, MarginOptions, ParallelPid, ROBUST_PID_EQ32, Series,
    Stability, TransferFunction, Tustin, Unchecked, ZohPlant, all_margins, nyquist_grid,
};
use num_complex::Complex64;

fn sampled_eq32(fs: f64) -> Series<Tustin<freqspec::StandardPid>, ZohPlant> {
    let plant = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap();
    Series::new(
        Tustin::new(ROBUST_PID_EQ32, fs).unwrap(),
        ZohPlant::new(&plant, fs, 0.0).unwrap(),
    )
}

/// Every margin of a sampled loop on its Nyquist grid [1e-4, π fs], 40 points per decade.
fn sampled_margins<L: FrequencyResponse + ClosedLoopStability>(l: &L, fs: f64) -> LoopMargins {
    all_margins(
        l,
        &nyquist_grid(fs, 1e-4, 40).unwrap(),
        MarginOptions::default(),
    )
    .unwrap()
}

/// L(e^{jωT}) of Eq. 32 at rate fs by hand: C(s) at s = (2/T)(z − 1)/(z + 1) times the ZOH
/// equivalent of 1/s², T²(z + 1)/(2(z − 1)²).
fn closed_form(fs: f64, w: f64) -> Complex64 {
    let t = 1.0 / fs;
    let z = Complex64::from_polar(1.0, w * t);
    let s = 2.0 / t * (z - 1.0) / (z + 1.0);
    let p = ROBUST_PID_EQ32;
    let c = p.kp() * (1.0 + 1.0 / (p.ti() * s) + p.td() * s) / (p.tf() * s + 1.0);
    c * t * t * (z + 1.0) / (2.0 * (z - 1.0) * (z - 1.0))
}

#[test]
fn eq32_phase_margin_at_1_khz_against_the_closed_form() {
    let fs = 1000.0;
    // Gain crossover of the closed form by bisection in ln ω on [50, 150] rad/s.
    let (mut a, mut b) = (50f64.ln(), 150f64.ln());
    assert!(closed_form(fs, a.exp()).norm() > 1.0 && closed_form(fs, b.exp()).norm() < 1.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if closed_form(fs, m.exp()).norm() > 1.0 {
            a = m;
        } else {
            b = m;
        }
    }
    let wc = (0.5 * (a + b)).exp();
    let pm_exact = 180.0 + closed_form(fs, wc).arg().to_degrees();
    // 52.71°, against 54.90° continuous: 2.19° lost, ≈ ωc·T/2 = 2.19° (the hold's half sample).
    assert!((pm_exact - 52.71).abs() < 0.005, "{pm_exact}");
    let l = sampled_eq32(fs);
    let m = sampled_margins(&l, fs);
    assert_eq!(m.phase_margins.len(), 1);
    assert!((m.phase_margins[0].phase_margin_deg() - pm_exact).abs() < 1e-8);
    assert!((m.phase_margins[0].omega - wc).abs() < 1e-9 * wc);
    let r = LoopSpec::paper().evaluate_sampled(&l, fs).unwrap();
    assert!((r.phase_margin_deg - pm_exact).abs() < 1e-8);
    assert!((r.gain_crossover - wc).abs() < 1e-9 * wc);
    assert!(r.stability.is_stable());
    // sup |T| over [ωt, π fs] by a dense sweep of the closed form.
    let dense = (0..=200_000)
        .map(|i| {
            let w = 350.0 * (1000.0 * std::f64::consts::PI / 350.0).powf(f64::from(i) / 200_000.0);
            let v = closed_form(fs, w);
            (v / (1.0 + v)).norm()
        })
        .fold(0.0_f64, f64::max);
    assert!(
        (r.t_max_db - 20.0 * dense.log10()).abs() < 1e-6,
        "{} {}",
        r.t_max_db,
        dense
    );
}

#[test]
fn sampled_margins_converge_to_the_continuous_ones() {
    let continuous = all_margins(
        &Series::new(ROBUST_PID_EQ32, DoubleIntegrator),
        &FrequencyGrid::default(),
        MarginOptions::default(),
    )
    .unwrap();
    let pm_c = continuous.phase_margins[0].phase_margin_deg();
    let wc = continuous.phase_margins[0].omega;
    let spec = LoopSpec::paper();
    let mut last = (f64::INFINITY, f64::INFINITY);
    for fs in [1e3, 1e4, 1e5, 1e6] {
        let l = sampled_eq32(fs);
        let r = spec.evaluate_sampled(&l, fs).unwrap();
        let m = sampled_margins(&l, fs);
        let dpm = pm_c - r.phase_margin_deg;
        let dms = (m.ms.magnitude - continuous.ms.magnitude).abs();
        // The loss is the hold's half sample at the crossover, ωc T/2, to 2 %.
        let half_sample = (0.5 * wc / fs).to_degrees();
        assert!(
            (dpm - half_sample).abs() < 0.02 * half_sample,
            "{fs}: {dpm} {half_sample}"
        );
        assert!(dpm < last.0 && dms < last.1, "{fs}: {dpm} {dms} {last:?}");
        last = (dpm, dms);
        assert!(r.stability.is_stable() && m.stability.is_stable());
    }
    assert!(last.0 < 3e-3 && last.1 < 1e-4, "{last:?}");
}

#[test]
fn sampled_specs_reject_bad_rates_and_frequencies_beyond_nyquist() {
    let spec = LoopSpec::paper();
    let l = sampled_eq32(1000.0);
    for bad in [0.0, -1000.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            spec.evaluate_sampled(&l, bad),
            Err(FreqSpecError::InvalidParameter {
                name: "sample_rate_hz",
                ..
            })
        ));
        assert!(Tustin::new(ROBUST_PID_EQ32, bad).is_err());
        assert!(nyquist_grid(bad, 1e-4, 40).is_err());
    }
    // ωt = 350 rad/s is beyond π·100.
    assert!(matches!(
        spec.evaluate_sampled(&sampled_eq32(100.0), 100.0),
        Err(FreqSpecError::InvalidParameter {
            name: "omega_t",
            ..
        })
    ));
    // ωs beyond Nyquist.
    let low = LoopSpec::builder()
        .noise_attenuation(5.0, -15.0)
        .unwrap()
        .disturbance_rejection(400.0, -15.0)
        .unwrap()
        .build();
    assert!(matches!(
        low.evaluate_sampled(&l, 100.0),
        Err(FreqSpecError::InvalidParameter {
            name: "omega_s",
            ..
        })
    ));
    // A crossover whose flat-phase band reaches past the Nyquist frequency: Eq. 32 at 1 kHz
    // crosses at 76.5 rad/s, its band ends at 102 rad/s; evaluated with a claimed rate of 30 Hz
    // (π·30 = 94 rad/s) the grid still holds the crossover.
    let narrow = LoopSpec::builder()
        .noise_attenuation(50.0, -15.0)
        .unwrap()
        .disturbance_rejection(5.0, -15.0)
        .unwrap()
        .build();
    assert!(matches!(
        narrow.evaluate_sampled(&l, 30.0),
        Err(FreqSpecError::InvalidParameter {
            name: "gain_crossover",
            ..
        })
    ));
    // A grid whose lower end is past the Nyquist frequency.
    let high = LoopSpec::builder()
        .grid(FrequencyGrid::new(500.0, 1e6, 40).unwrap())
        .noise_attenuation(50.0, -15.0)
        .unwrap()
        .disturbance_rejection(5.0, -15.0)
        .unwrap()
        .build();
    assert!(matches!(
        high.evaluate_sampled(&l, 100.0),
        Err(FreqSpecError::InvalidRange { .. })
    ));
}

#[test]
fn unknown_stability_is_never_satisfied() {
    let spec = LoopSpec::paper();
    let eq32 = Series::new(ROBUST_PID_EQ32, DoubleIntegrator);
    // An unchecked loop: the report says Unknown and is infeasible although every other spec
    // holds; the optimizer's value for stability is > 0 (violated).
    let r = spec.evaluate(&Unchecked(eq32)).unwrap();
    assert_eq!(r.stability, Stability::Unknown);
    let stab = r.constraint(ConstraintKind::ClosedLoopStability).unwrap();
    assert!(!stab.satisfied());
    assert!(!r.feasible() && r.total_violation() > 0.0);
    assert!(r.constraints.iter().filter(|c| !c.satisfied()).count() == 1);
    let mut g = [0.0; 6];
    r.write_constraint_values(0.0, &mut g).unwrap();
    assert!(g[5] > 0.0);
    // The same loop checked: feasible.
    assert!(spec.evaluate(&eq32).unwrap().feasible());
    // The full analysis reports Unknown and not stable.
    let m = all_margins(
        &Unchecked(eq32),
        &FrequencyGrid::default(),
        MarginOptions::default(),
    )
    .unwrap();
    assert_eq!(m.stability, Stability::Unknown);
    assert!(!m.stability.is_stable());
    // A delayed loop whose grid cannot resolve it for the Nyquist criterion (the grid's lower
    // end, 0.01 rad/s, is above the PI's integral corner 0.0005 rad/s, so L does not show its
    // asymptote K0/s there): Unknown, so the report is infeasible.
    let plant = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .with_delay(0.1)
        .unwrap();
    let l = Series::new(ParallelPid::new(2.0, 0.001, 0.0, 0.0).unwrap(), plant);
    let short = FrequencyGrid::new(1e-2, 1e3, 40).unwrap();
    assert_eq!(l.closed_loop_stability_on(&short), Stability::Unknown);
    assert!(matches!(
        freqspec::nyquist(&l, &short),
        Err(FreqSpecError::UnresolvedLoop { .. })
    ));
    let m = all_margins(&l, &short, MarginOptions::default()).unwrap();
    assert_eq!(m.stability, Stability::Unknown);
    let r = LoopSpec::builder()
        .grid(short)
        .crossover_range(0.1, 10.0)
        .unwrap()
        .noise_attenuation(50.0, 20.0)
        .unwrap()
        .disturbance_rejection(0.05, 20.0)
        .unwrap()
        .phase_margin_deg(1.0)
        .unwrap()
        .build()
        .evaluate(&l);
    let r = r.unwrap();
    assert_eq!(r.stability, Stability::Unknown);
    assert!(!r.feasible());
}
