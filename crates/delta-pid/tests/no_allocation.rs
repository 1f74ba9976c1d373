//! A simulation run allocates nothing per step: without a time series it allocates nothing at all,
//! and with one it allocates the row buffer once, whatever the number of steps.
//!
//! The runs are kept short (the first three waypoints of Table III, 1 401 steps) so that the test
//! harness never prints its "running for over 60 seconds" note (an allocation of its own) in
//! debug builds on a loaded machine; the count does not depend on the number of steps.

use std::alloc::System;

use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand};
use delta_pid::simulation::{Controller, JointController, Scenario, Timing};
use delta_pid::trajectory::TABLE_III;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn allocations(scenario: &Scenario, samples: usize) -> (usize, usize) {
    let region = Region::new(GLOBAL);
    let run = scenario.run(&Controller::RobustPid).unwrap();
    let change = region.change();
    assert_eq!(run.metrics.samples, samples);
    drop(run);
    (change.allocations, change.reallocations)
}

#[test]
fn runs_allocate_nothing_per_step() {
    // The counter works.
    let probe = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(probe.change().allocations >= 1 && v.len() == 16);

    let nominal = Scenario::nominal()
        .with_waypoints(TABLE_III[..3].to_vec())
        .unwrap();
    assert_eq!(allocations(&nominal, 1401), (0, 0));
    // Noise, disturbance and RK4 substeps.
    let robustness = Scenario::robustness()
        .with_waypoints(TABLE_III[..3].to_vec())
        .unwrap()
        .with_timing(Timing::new(1000.0, 2).unwrap())
        .unwrap();
    assert_eq!(allocations(&robustness, 1401), (0, 0));
    // Recording: one buffer of rows reserved up front, never grown.
    assert_eq!(allocations(&nominal.with_series(true), 1401), (1, 0));
    // Beyond the PID (issue 12): the FOPID, the ADRC in the CTC loop and the plain ADRC.
    let fopid = JointController::Fopid {
        gains: FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004).unwrap(),
        band: OustaloupBand::DELTA_1KHZ,
    };
    let adrc = LinearAdrc::new(40.0, 200.0, 1.0).unwrap();
    let in_ctc = JointController::Adrc {
        design: adrc,
        reference: AdrcReference::Derivatives,
    };
    for c in [fopid, in_ctc] {
        let region = Region::new(GLOBAL);
        let run = robustness.run_joint_controller(&c).unwrap();
        let change = region.change();
        assert_eq!(run.metrics.samples, 1401);
        drop(run);
        assert_eq!(
            (change.allocations, change.reallocations),
            (0, 0),
            "{}",
            c.name()
        );
    }
    let region = Region::new(GLOBAL);
    let run = robustness
        .run_plain_adrc(adrc, AdrcReference::Derivatives, None)
        .unwrap();
    let change = region.change();
    drop(run);
    assert_eq!(
        (change.allocations, change.reallocations),
        (0, 0),
        "plain ADRC"
    );
    streamed_runs_allocate_nothing_at_all();
}

/// Part of the one test above: the counter is global, a second test would run in parallel.
fn streamed_runs_allocate_nothing_at_all() {
    // Streamed (issue 14): the reference is sampled tick by tick and the rows go to the sink,
    // so not even the reference or the row buffer is allocated, at any rate.
    let pid = JointController::Pid(Controller::RobustPid);
    for rate in [1000.0, 10_000.0] {
        let scenario = Scenario::robustness()
            .with_waypoints(TABLE_III[..3].to_vec())
            .unwrap()
            .with_streamed_timing(Timing::new(rate, 1).unwrap())
            .unwrap();
        let region = Region::new(GLOBAL);
        let metrics = scenario
            .run_joint_controller_streaming(&pid, &mut ())
            .unwrap();
        let change = region.change();
        assert_eq!(metrics.samples, (1.4 * rate) as usize + 1);
        assert_eq!(
            (change.allocations, change.reallocations),
            (0, 0),
            "{rate} Hz"
        );
    }
}
