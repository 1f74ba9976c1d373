//! Regression (issue 11, "no fixed capacity that fails on ordinary plants"): a first-order plant
//! with dead time under a PID, analysed on the default grid [1e-4, 1e6] rad/s, crosses −180°
//! about 1e6·L/(2π) ≈ 80 000 times. `FrequencyGrid::margins` and `phase_crossovers` returned
//! `TooManyCrossings` (a fixed capacity of 16); they now list or stream every crossing, and
//! agree with the capacity-free `all_margins`.

use approx::assert_relative_eq;
use core::f64::consts::PI;
use freqspec::{
    FrequencyGrid, FrequencyResponse, INLINE_CROSSINGS, LoopSpec, MarginOptions, Series,
    StandardPid, TransferFunction, all_margins,
};

/// 1/(s + 1)·e^{−0.5 s} under the PID Kp = 1, Ti = 1 s, Td = 0.1 s, Tf = 0.01 s.
fn fopdt_loop() -> Series<StandardPid, freqspec::DelayedPlant> {
    let plant = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .with_delay(0.5)
        .unwrap();
    Series::new(StandardPid::new(1.0, 1.0, 0.1, 0.01).unwrap(), plant)
}

#[test]
fn fopdt_with_a_pid_on_the_default_grid() {
    let l = fopdt_loop();
    let grid = FrequencyGrid::default();

    let pc = grid.phase_crossovers(&l).unwrap();
    assert!(pc.len() > 1000 * INLINE_CROSSINGS, "{}", pc.len());
    let s = pc.as_slice();
    assert!(s.windows(2).all(|w| w[0].omega < w[1].omega));
    // Each at a level −π + 2πk, to the refinement's ~1e-13 in ln ω (the phase turns by ωL per
    // unit of ln ω, so the level is met to ~1e-12 relative to the phase).
    for c in s {
        let k = ((c.phase + PI) / (2.0 * PI)).round();
        let tol = 1e-12 * c.phase.abs().max(1.0);
        assert!((c.phase + PI - 2.0 * PI * k).abs() < tol, "{c:?}");
    }
    // At least one crossing per level between the phases at the grid's ends.
    let level = |w: f64| ((l.phase(w) + PI) / (2.0 * PI)).floor();
    let levels = (level(grid.omega_max()) - level(grid.omega_min())).abs() as usize;
    assert!(
        pc.len() >= levels && levels > 70_000,
        "{} {levels}",
        pc.len()
    );

    let m = grid.margins(&l).unwrap();
    let gm = m.gain_margin.expect("a phase crossover");
    let pm = m.phase_margin.expect("a gain crossover");
    // The streamed worst crossings are the listed ones'.
    assert_eq!(Some(gm), pc.worst_gain_margin());
    assert_eq!(
        Some(pm),
        grid.gain_crossovers(&l).unwrap().worst_phase_margin()
    );

    // allmargin-like analysis (tail below |L| = 1e-4 skipped) finds the same worst crossings.
    let all = all_margins(&l, &grid, MarginOptions::default()).unwrap();
    assert!(all.stability.is_stable());
    let worst_gm = all
        .gain_margins
        .iter()
        .min_by(|a, b| a.magnitude.ln().abs().total_cmp(&b.magnitude.ln().abs()))
        .unwrap();
    assert_relative_eq!(worst_gm.omega, gm.omega, max_relative = 1e-10);
    assert_relative_eq!(worst_gm.magnitude, gm.magnitude, max_relative = 1e-10);
    assert_relative_eq!(all.phase_margins[0].omega, pm.omega, max_relative = 1e-10);
    // A stable loop: GM > 1 at the first phase crossover, a positive PM.
    assert!(
        gm.gain_margin() > 1.0 && pm.phase_margin_deg() > 0.0,
        "{gm:?} {pm:?}"
    );

    // The spec evaluation of the same loop needs only its gain crossovers, and succeeds.
    let r = LoopSpec::paper().evaluate(&l).unwrap();
    assert!(r.stability.is_stable());
    assert_relative_eq!(r.gain_crossover, pm.omega, max_relative = 1e-10);
}
