//! A controller whose simulation stops early (here: a PID whose integral action is far too
//! strong for the double integrator) is reported as such by the tracking objective: +∞ errors and the reason, never an
//! error of the report and never a finite cost.

use delta_pid::controllers::StandardPid;
use delta_pid::freqspec::LoopSpec;
use delta_pid::tuning::{Aggregate, Tracking, TrackingScenario, TuningObjective};

#[test]
fn a_diverging_controller_is_a_reported_outcome() {
    let objective = Tracking::new(
        LoopSpec::paper(),
        &[TrackingScenario::Nominal],
        Aggregate::Mean,
    )
    .unwrap();
    // Characteristic polynomial Tf s^4 + s^3 + Kp Td s^2 + Kp s + Kp/Ti = 0.001 s^4 + s^3 + 10 s^2
    // + 1000 s + 1e6: Routh's third entry (9 * 1000 - 1e6)/9 < 0, unstable.
    let pid = StandardPid::new(1000.0, 0.001, 0.01, 0.001).unwrap();
    let report = objective.report(&pid).unwrap();
    assert!(!report.spec.feasible());
    let s = &report.scenarios[0];
    let why = s.failure.as_deref().expect("the run stops early");
    assert!(!why.is_empty());
    assert!(s.rms_mm.is_infinite() && s.rms_position_mm.iter().all(|v| v.is_infinite()));
    assert!(report.cost.is_infinite());
    // The search value agrees: +inf, ranked last.
    assert!(objective.tracking_cost(&pid).is_infinite());

    // Eq. 32 completes: no failure, finite errors.
    let eq32 = objective
        .report(&delta_pid::controllers::ROBUST_PID_EQ32)
        .unwrap();
    assert!(eq32.scenarios[0].failure.is_none());
    assert!(eq32.cost.is_finite());
}
