//! One evaluation of the any-plant tuning problem (issue 11) with every objective (flat-phase,
//! load- and setpoint-step IAE and ITAE) and every spec of the menu allocates nothing once the
//! thread's scratch is warm, for a delayed plant (Nyquist stability, Padé(8) in the time domain)
//! and a rational one (Routh), feasible, infeasible and unstable points alike — the warm-up uses
//! other points than the counted ones, whose step responses need other numbers of samples.
//! Counted with an instrumented global allocator, without the libtest harness (no other thread
//! runs); it fails by panicking.

mod plant_fixtures;

use std::alloc::System;

use delta_pid::freqspec::{FrequencyGrid, TransferFunction};
use delta_pid::swarm_opt::Problem;
use delta_pid::tuning::{FilterRule, PidBox, PidForm, PlantObjective, TuningPlant, plant_problem};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    let probe = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(probe.change().allocations >= 1 && v.len() == 16);

    let specs = plant_fixtures::ALL_SPECS;
    let grid = FrequencyGrid::new(1e-3, 1e3, 40).expect("grid");
    let bounds = PidBox::around(1.0, 1.0);
    let mut evaluations = 0;
    for objective in [
        PlantObjective::FlatPhase,
        PlantObjective::LoadIae,
        PlantObjective::StepIae,
        PlantObjective::LoadItae,
        PlantObjective::StepItae,
    ] {
        for (num, den, delay) in [
            (&[1.0][..], &[1.0, 1.0][..], 0.5),
            (&[1.0][..], &[1.0, 3.0, 3.0, 1.0][..], 0.0),
        ] {
            let plant = TuningPlant::new(TransferFunction::new(num, den).expect("tf"), delay)
                .expect("plant");
            let p = plant_problem(
                plant,
                PidForm::Pid,
                bounds,
                FilterRule::Eq23,
                &specs,
                objective,
                grid,
            )
            .expect("problem");
            let mut g = [0.0; 9];
            // Warm the thread's scratch (and the problem) on one point.
            std::hint::black_box(p.evaluate(&[0.1, 0.2, -2.5], &mut g));
            let points = [
                [0.0, 0.0, -2.0],  // Kp = 1, Ti = 1, Td = 0.135
                [2.0, -1.0, -1.0], // large gain: unstable
                [-4.0, 3.0, -6.0], // tiny gain: no crossover, a slow step response
                [0.5, 0.7, -1.5],
                [-1.0, 2.0, -4.0], // slow integral action: a long horizon
            ];
            let region = Region::new(GLOBAL);
            let mut finite = 0;
            for x in &points {
                let f = std::hint::black_box(p.evaluate(x, &mut g));
                finite += usize::from(f.is_finite());
                evaluations += 1;
            }
            let change = region.change();
            assert_eq!(
                (change.allocations, change.reallocations),
                (0, 0),
                "the plant tuning objective {objective:?} allocated (plant {den:?}, delay {delay})"
            );
            // The time-domain objectives computed real step responses.
            assert!(finite >= 3, "{objective:?}: {finite}");
        }
    }
    println!("plant_tuning_no_allocation: 0 allocations in {evaluations} evaluations");
}
