//! Issue 11: `StepWorkspace` (allocation-free step metrics) gives the bits of the convenience
//! API (`reference_step` / `load_disturbance_step` / `TransferFunction::step_response`, then
//! `StepResponse::metrics`), whatever the workspace computed before, and visits exactly the
//! samples of `StepResponse::time`/`output`.

use freqspec::{
    FreqSpecError, StepInput, StepOptions, StepWorkspace, TransferFunction, load_disturbance_step,
    reference_step,
};

fn tf(n: &[f64], d: &[f64]) -> TransferFunction {
    TransferFunction::new(n, d).unwrap()
}

#[test]
fn workspace_metrics_are_the_convenience_metrics_bit_for_bit() {
    let third = tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
    let first = tf(&[1.0], &[1.0, 1.0]);
    let plants = [
        third.clone(),
        third.with_pade_delay(0.5, 6).unwrap(),
        first.with_pade_delay(0.5, 8).unwrap(),
        first,
        tf(&[1.0], &[1.0, 2.0, 0.0]),
        tf(&[1.0], &[1.0, 0.0, 0.0]),
        tf(&[2.0, 1.0], &[1.0, 0.4, 4.0]),
    ];
    let controllers = [
        tf(&[1.0, 2.0, 1.0], &[0.05, 1.0, 0.0]),
        tf(&[1.0, 1.0], &[1.0, 0.0]),
        tf(&[0.3, 1.5, 0.4], &[0.03, 1.0, 0.0]),
        tf(&[4.0], &[1.0]),
        tf(&[0.5, 2.0, 0.0], &[0.1, 1.0, 0.0]), // PD written with a common s
        tf(&[30.0, 90.0, 60.0], &[0.01, 1.0, 0.0]), // unstable on the third-order plant
    ];
    let options = [
        StepOptions::new(),
        StepOptions::new().horizon(7.5).unwrap(),
        StepOptions::new()
            .horizon(40.0)
            .unwrap()
            .samples(333)
            .unwrap(),
    ];
    // One workspace for everything, smaller than needed at first: its history must not matter.
    let mut ws = StepWorkspace::new();
    let (mut compared, mut errors) = (0, 0);
    for g in &plants {
        for c in &controllers {
            for opts in &options {
                for input in [StepInput::Reference, StepInput::LoadDisturbance] {
                    let expected = match input {
                        StepInput::Reference => reference_step(c, g, opts),
                        StepInput::LoadDisturbance => load_disturbance_step(c, g, opts),
                    };
                    let mut seen = Vec::new();
                    let got = ws.loop_step(
                        input,
                        [c.numerator(), c.denominator()],
                        [g.numerator(), g.denominator()],
                        opts,
                        |t, y| seen.push((t, y)),
                    );
                    match expected.and_then(|r| Ok((r.metrics()?, r))) {
                        Ok((m, r)) => {
                            assert_eq!(got.unwrap(), m, "{c:?} {g:?} {opts:?} {input:?}");
                            let samples: Vec<(f64, f64)> = r
                                .time()
                                .iter()
                                .copied()
                                .zip(r.output().iter().copied())
                                .collect();
                            assert_eq!(seen, samples);
                            compared += 1;
                        }
                        Err(e) => {
                            let got = got.unwrap_err();
                            assert_eq!(got, e, "{c:?} {g:?} {opts:?} {input:?}");
                            assert!(matches!(got, FreqSpecError::UnstableLoop { .. }), "{got}");
                            errors += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(compared > 200 && errors > 0, "{compared} {errors}");
}

#[test]
fn metrics_of_a_system_are_its_step_responses() {
    let mut ws = StepWorkspace::with_order(2);
    for g in [
        tf(&[1.0], &[1.0, 1.0]),
        tf(&[4.0], &[1.0, 2.0, 4.0]),
        tf(&[3.0], &[2.0]),
        tf(&[1.0, -1.0], &[1.0, 3.0, 2.0]),
    ] {
        let expected = g
            .step_response(&StepOptions::new())
            .unwrap()
            .metrics()
            .unwrap();
        assert_eq!(ws.metrics(&g, &StepOptions::new()).unwrap(), expected);
    }
}

#[test]
fn bad_loops_are_the_convenience_errors() {
    let mut ws = StepWorkspace::new();
    let opts = StepOptions::new();
    let g = [&[1.0][..], &[1.0, 1.0][..]];
    let bad: [[&[f64]; 2]; 4] = [
        [&[], &[1.0]],
        [&[1.0], &[0.0, 0.0]],
        [&[f64::NAN], &[1.0]],
        [&[1.0, 0.0, 0.0], &[1.0, 1.0]],
    ];
    for c in bad {
        let expected = TransferFunction::new(c[0], c[1]).unwrap_err();
        for input in [StepInput::Reference, StepInput::LoadDisturbance] {
            assert_eq!(
                ws.loop_step(input, c, g, &opts, |_, _| {}).unwrap_err(),
                expected
            );
            assert_eq!(
                ws.loop_step(input, g, c, &opts, |_, _| {}).unwrap_err(),
                expected
            );
        }
    }
}
