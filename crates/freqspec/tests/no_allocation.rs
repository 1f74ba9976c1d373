//! The hot paths never touch the heap: a spec evaluation (fast and general) with its mapping to
//! an optimizer's constraint values, each analysis, every response evaluation and the
//! frequency-response data written into caller storage, counted with a counting global allocator. The counter is
//! process-wide, so this test runs without the libtest harness (`harness = false`): no other
//! thread can allocate meanwhile.

use freqspec::analysis::flat_phase_cost;
use freqspec::{
    DoubleIntegrator, FrequencyGrid, FrequencyResponse, LogSpace, LoopPoint, LoopSpec, PidLoop,
    Series, StandardPid, TransferFunction, loop_response,
};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;
use std::hint::black_box;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    evaluations_do_not_allocate();
    println!("no_allocation: 1 passed, 0 failed");
}

fn evaluations_do_not_allocate() {
    let spec = LoopSpec::paper();
    let pid = StandardPid::with_eq23_filter(1853.4, 1073.7, 0.0413).unwrap();
    let general = Series::new(pid, DoubleIntegrator);
    let tf = TransferFunction::from_pid(pid)
        .unwrap()
        .series(&TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap())
        .unwrap();
    let grid = FrequencyGrid::default();
    let plant = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let pi = freqspec::ParallelPid::new(1.14, 0.454, 0.0, 0.0).unwrap();
    let rational = Series::new(pi, plant.clone());
    let delayed = Series::new(pi, plant.clone().with_delay(0.5).unwrap());
    let fopid = Series::new(
        freqspec::FractionalPid::from(pid.to_parallel()),
        DoubleIntegrator,
    );
    let mut g = [0.0; 6];
    let mut points = [None; 801];
    // Sanity check that the counter works at all.
    let region = Region::new(GLOBAL);
    black_box(vec![1.0_f64; 4]);
    assert!(region.change().allocations >= 1);

    // The full analysis into a warm workspace (issue 11): the delayed PID loop (Nyquist along
    // the samples) and a rational one (Routh).
    let mut ws = freqspec::MarginWorkspace::new();
    let opts = freqspec::MarginOptions::default();
    let pid = freqspec::ParallelPid::new(1.2, 0.45, 0.6, 0.06).unwrap();
    let delayed_pid = Series::new(pid, plant.clone().with_delay(0.5).unwrap());
    ws.analyze(&delayed_pid, &grid, opts).unwrap();
    ws.analyze(&rational, &grid, opts).unwrap();

    let region = Region::new(GLOBAL);
    {
        for _ in 0..2 {
            let m = ws.analyze(black_box(&delayed_pid), &grid, opts).unwrap();
            assert!(m.stability.is_stable());
            black_box(ws.analyze(black_box(&rational), &grid, opts).unwrap());
        }
        // Many gains, including ones with three crossovers and unstable loops.
        for (kp, ti, td) in [
            (1853.4, 1073.7, 0.0413),
            (552.8076, 0.0150272, 0.125234),
            (95.2, 1.0, 0.0023),
        ] {
            let l =
                PidLoop::from_standard_eq23(black_box(kp), black_box(ti), black_box(td)).unwrap();
            let r = spec.evaluate_pid_loop(&l).unwrap();
            r.write_constraint_values(black_box(1e-9), &mut g).unwrap();
            black_box(&g);
        }
        black_box(spec.evaluate(&general).unwrap());
        let adrc = Series::new(
            freqspec::LinearAdrc::new(black_box(40.0), 200.0, 1.0).unwrap(),
            DoubleIntegrator,
        );
        black_box(spec.evaluate(&adrc).unwrap());
        black_box(spec.evaluate(&tf).unwrap());
        // Issue 11: Routh on PID x rational plant, Nyquist on delayed and FOPID loops.
        use freqspec::ClosedLoopStability;
        black_box(rational.closed_loop_stability());
        black_box(freqspec::nyquist(&delayed, &grid).unwrap());
        black_box(delayed.closed_loop_stability_on(&grid));
        black_box(spec.evaluate(&fopid).unwrap());
        black_box(grid.margins(&tf).unwrap());
        black_box(grid.sup_sensitivity(&general, 10.0).unwrap());
        black_box(flat_phase_cost(&tf, 50.0, 90.0, -2.0).unwrap());
        black_box(tf.response(3.0) + tf.phase(3.0));
        for (slot, p) in points.iter_mut().zip(loop_response(
            &general,
            LogSpace::new(0.0, 4.0, 801).unwrap(),
        )) {
            *slot = Some(p.unwrap());
        }
        black_box(&points);
        black_box(LoopPoint::at(&tf, 76.5).unwrap().sensitivity_db());
    }
    let stats = region.change();
    assert_eq!(stats.allocations + stats.reallocations, 0, "{stats:?}");

    step_metrics_do_not_allocate(&plant);
    delayed_margins_do_not_allocate();
}

/// Issue 11: the step-response metrics of a loop in a `StepWorkspace` sized for its order, for
/// controllers whose responses need very different numbers of samples (no sample is stored),
/// a Padé(8) delay, both inputs and an unstable loop (an error, not an allocation).
fn step_metrics_do_not_allocate(plant: &TransferFunction) {
    use freqspec::{StepInput, StepOptions, StepWorkspace};
    let pade = plant.with_pade_delay(0.5, 8).unwrap();
    let opts = StepOptions::new();
    let mut ws = StepWorkspace::with_order(pade.denominator().len() + 1);
    let controllers: [([f64; 3], [f64; 3]); 4] = [
        ([1.0, 2.0, 1.0], [0.05, 1.0, 0.0]),
        ([0.0, 1.0, 0.4], [0.0, 1.0, 0.0]),
        ([0.3, 1.5, 0.4], [0.003, 1.0, 0.0]),
        ([2.0, 9.0, 6.0], [0.05, 1.0, 0.0]), // unstable
    ];
    let region = Region::new(GLOBAL);
    let mut samples = 0usize;
    for g in [plant, &pade] {
        for (num, den) in &controllers {
            for input in [StepInput::Reference, StepInput::LoadDisturbance] {
                let r = ws.loop_step(
                    input,
                    [black_box(num), den],
                    [g.numerator(), g.denominator()],
                    &opts,
                    |t, y| {
                        black_box((t, y));
                        samples += 1;
                    },
                );
                black_box(r.ok());
            }
        }
    }
    let stats = region.change();
    assert_eq!(stats.allocations + stats.reallocations, 0, "{stats:?}");
    assert!(samples > 10_000, "{samples}");
}

/// Issue 11: worst margins of a delayed loop on the default grid (80 000 phase crossovers,
/// streamed) allocate nothing.
fn delayed_margins_do_not_allocate() {
    let plant = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .with_delay(0.5)
        .unwrap();
    let l = Series::new(StandardPid::new(1.0, 1.0, 0.1, 0.01).unwrap(), plant);
    let grid = FrequencyGrid::default();
    let region = Region::new(GLOBAL);
    let m = grid.margins(black_box(&l)).unwrap();
    let stats = region.change();
    assert_eq!(stats.allocations + stats.reallocations, 0, "{stats:?}");
    assert!(m.gain_margin.is_some() && m.phase_margin.is_some());
}
