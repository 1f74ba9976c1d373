//! One evaluation of the tracking objective (issue 9) allocates nothing: specs (a)–(e), the
//! linear surrogate of the nominal scenario, and the full nonlinear simulations of the robustness
//! and load scenarios (the scenarios are prepared once, in `Tracking::new`), and a run that
//! diverges. Counted with an
//! instrumented global allocator; runs without the libtest harness (`harness = false`), so no
//! other thread's allocations are counted; it fails by panicking.

use std::alloc::System;

use delta_pid::control::AdrcReference;
use delta_pid::controllers::{
    FractionalPid, LinearAdrc, OustaloupBand, ROBUST_PID_EQ32, StandardPid,
};
use delta_pid::freqspec::LoopSpec;
use delta_pid::simulation::JointController;
use delta_pid::tuning::{
    Aggregate, BEST_KNOWN, NUM_CONSTRAINTS, Tracking, TrackingScenario, TuningObjective,
};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    // The counter works.
    let probe = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(probe.change().allocations >= 1 && v.len() == 16);

    let objective = Tracking::new(
        LoopSpec::paper(),
        &[
            TrackingScenario::Nominal,
            TrackingScenario::Robustness,
            TrackingScenario::Load { kg: 0.3 },
        ],
        Aggregate::Worst,
    )
    .expect("three scenarios");
    let full = objective.clone().with_surrogate(false);
    let controllers = [
        ROBUST_PID_EQ32,
        BEST_KNOWN,
        StandardPid::with_eq23_filter(2712.16, 0.029193, 0.028888).expect("valid gains"),
        // Infeasible (not simulated) and diverging-if-simulated points.
        StandardPid::with_eq23_filter(1.0, 5000.0, 0.001).expect("valid gains"),
        StandardPid::with_eq23_filter(5000.0, 0.01, 0.001).expect("valid gains"),
    ];
    let mut g = [0.0; NUM_CONSTRAINTS];
    let region = Region::new(GLOBAL);
    for (i, c) in controllers.iter().enumerate() {
        std::hint::black_box(objective.evaluate(c, &mut g));
        std::hint::black_box(full.evaluate(c, &mut g));
        // The full simulations, feasible or not, outside `evaluate`'s feasibility gate; not the
        // tiny gain of index 3, whose run leaves the workspace in one scenario and builds
        // robot-sim's error value (one allocation per failed run, never on a run that succeeds).
        if i != 3 {
            std::hint::black_box(full.tracking_cost(c));
        }
    }
    let change = region.change();
    assert_eq!(
        (change.allocations, change.reallocations),
        (0, 0),
        "the tracking objective allocated"
    );

    // Issue 12: the FOPID's and the ADRC's tracking cost (surrogate and full simulations)
    // allocates nothing either. (Their constraints come from freqspec's general analysis, whose
    // grids allocate; the PID's closed form does not.)
    let joint = [
        JointController::Fopid {
            gains: FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004).expect("valid"),
            band: OustaloupBand::DELTA_1KHZ,
        },
        JointController::Adrc {
            design: LinearAdrc::new(178.332, 24.4074, 1.0).expect("valid"),
            reference: AdrcReference::Derivatives,
        },
        JointController::Adrc {
            design: LinearAdrc::new(40.0, 200.0, 1.0).expect("valid"),
            reference: AdrcReference::Position,
        },
    ];
    let region = Region::new(GLOBAL);
    for c in &joint {
        std::hint::black_box(objective.joint_tracking_cost(c));
        std::hint::black_box(full.joint_tracking_cost(c));
    }
    let change = region.change();
    assert_eq!(
        (change.allocations, change.reallocations),
        (0, 0),
        "the FOPID/ADRC tracking cost allocated"
    );
    println!(
        "tracking_no_allocation: 0 allocations in {} evaluations and {} FOPID/ADRC costs",
        3 * controllers.len(),
        2 * joint.len()
    );
}
