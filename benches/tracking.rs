//! Speed of the closed-loop tracking simulator (issue 4, "Speed"): the 12 s Table III scenario,
//! 1 kHz control, one RK4 step of 1 ms per period, single-threaded (target ≤ 12 ms, i.e.
//! ≥ 1000× real time; 2000× is the aim). No allocation per step (tests/no_allocation.rs).
//!
//! `cargo bench -p delta-pid-benches --bench tracking -- --warm-up-time 1 --measurement-time 3`
//!
//! * `tracking/run/*`: one [`Scenario::run`] of a prepared scenario (the reference is sampled once
//!   per scenario and shared by its runs) — the closed loop itself;
//! * `tracking/setup/table_iii`: preparing a scenario (validating Table III every 1 ms and
//!   sampling the reference at 1 kHz), paid once per scenario.

#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand};
use delta_pid::simulation::{Controller, JointController, Scenario, Timing};

fn run(c: &mut Criterion) {
    let mut group = c.benchmark_group("tracking/run");
    let cases = [
        (
            "nominal_robust_pid",
            Scenario::nominal(),
            Controller::RobustPid,
        ),
        (
            "nominal_angel_viola",
            Scenario::nominal(),
            Controller::AngelViola,
        ),
        (
            "robustness_robust_pid",
            Scenario::robustness(),
            Controller::RobustPid,
        ),
        (
            "nominal_robust_pid_with_series",
            Scenario::nominal().with_series(true),
            Controller::RobustPid,
        ),
        (
            "nominal_robust_pid_rk4_2_substeps",
            Scenario::nominal()
                .with_timing(Timing::new(1000.0, 2).expect("valid timing"))
                .expect("valid timing"),
            Controller::RobustPid,
        ),
    ];
    for (name, scenario, controller) in cases {
        group.bench_function(name, |b| {
            b.iter(|| black_box(scenario.run(black_box(&controller))).map(|r| r.metrics))
        });
    }
    group.finish();
}

/// Issue 12: the same nominal run with the FOPID and the ADRC per joint, against the PID through
/// the same entry point (`Scenario::run_joint_controller`). Target: within 2x of the PID.
fn beyond_pid(c: &mut Criterion) {
    let mut group = c.benchmark_group("tracking/beyond_pid");
    let scenario = Scenario::nominal();
    let cases = [
        ("pid_eq32", JointController::Pid(Controller::RobustPid)),
        (
            "fopid",
            JointController::Fopid {
                gains: FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004)
                    .expect("valid FOPID"),
                band: OustaloupBand::DELTA_1KHZ,
            },
        ),
        (
            "adrc",
            JointController::Adrc {
                design: LinearAdrc::new(40.0, 200.0, 1.0).expect("valid ADRC"),
                reference: AdrcReference::Derivatives,
            },
        ),
    ];
    for (name, controller) in cases {
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(scenario.run_joint_controller(black_box(&controller))).map(|r| r.metrics)
            })
        });
    }
    let design = LinearAdrc::new(40.0, 200.0, 1.0).expect("valid ADRC");
    group.bench_function("adrc_without_ctc", |b| {
        b.iter(|| {
            black_box(scenario.run_plain_adrc(black_box(design), AdrcReference::Derivatives, None))
                .map(|r| r.metrics)
        })
    });
    group.finish();
}

fn setup(c: &mut Criterion) {
    let mut group = c.benchmark_group("tracking/setup");
    group.bench_function("table_iii", |b| b.iter(|| black_box(Scenario::nominal())));
    group.finish();
}

criterion_group!(benches, run, beyond_pid, setup);
criterion_main!(benches);
