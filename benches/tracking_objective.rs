//! Speed of the tracking objective (issue 9, "Speed"): one cost-plus-constraints evaluation of
//! [`Tracking`] — specs (a)–(e) by the flat-phase closed form, then the nominal scenario on the
//! exact-model linear surrogate (what the search runs), or the full nonlinear simulation (what
//! reports run, and what the search runs for the other scenarios); single-threaded.
//!
//! The FOPID and the ADRC (issue 12) as [`JointController`]s: their whole evaluation (specs
//! (a)–(e) by `freqspec`'s general analysis — the FOPID's Nyquist check — then the surrogate) and
//! the tracking cost alone, beside the PID's.
//!
//! `cargo bench -p delta-pid-benches --bench tracking_objective -- --warm-up-time 1 --measurement-time 3`

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta_pid::control::AdrcReference;
use delta_pid::controllers::{
    FractionalPid, LinearAdrc, OustaloupBand, ROBUST_PID_EQ32, StandardPid,
};
use delta_pid::freqspec::LoopSpec;
use delta_pid::simulation::{Controller, JointController};
use delta_pid::tuning::{Aggregate, NUM_CONSTRAINTS, Tracking, TrackingScenario, TuningObjective};

fn evaluation(c: &mut Criterion) {
    let tracking_tuned =
        StandardPid::with_eq23_filter(2712.16, 0.029193, 0.028888).expect("valid gains");
    let nominal = Tracking::new(
        LoopSpec::paper(),
        &[TrackingScenario::Nominal],
        Aggregate::Mean,
    )
    .expect("nominal scenario");
    let full = nominal.clone().with_surrogate(false);
    let three = Tracking::new(
        LoopSpec::paper(),
        &[
            TrackingScenario::Nominal,
            TrackingScenario::Robustness,
            TrackingScenario::Load { kg: 0.3 },
        ],
        Aggregate::Mean,
    )
    .expect("three scenarios");
    let mut group = c.benchmark_group("tracking_objective/evaluation");
    for (name, gains) in [
        ("eq32", ROBUST_PID_EQ32),
        ("tracking_tuned", tracking_tuned),
    ] {
        let mut g = [0.0; NUM_CONSTRAINTS];
        for (objective_name, objective) in [
            ("nominal_surrogate", &nominal),
            ("nominal_full", &full),
            ("three_scenarios", &three),
        ] {
            group.bench_function(format!("{objective_name}/{name}"), |b| {
                b.iter(|| black_box(objective.evaluate(black_box(&gains), black_box(&mut g))));
            });
        }
    }
    group.finish();
}

fn joint_laws(c: &mut Criterion) {
    let nominal = Tracking::new(
        LoopSpec::paper(),
        &[TrackingScenario::Nominal],
        Aggregate::Mean,
    )
    .expect("nominal scenario");
    let laws = [
        (
            "pid_eq32",
            JointController::Pid(Controller::Standard(ROBUST_PID_EQ32)),
        ),
        (
            "fopid",
            JointController::Fopid {
                gains: FractionalPid::new(1480.76, 35867.45, 119.84, 0.675, 0.9622, 0.0041284)
                    .expect("valid FOPID"),
                band: OustaloupBand::DELTA_1KHZ,
            },
        ),
        (
            "adrc",
            JointController::Adrc {
                design: LinearAdrc::new(178.332, 24.4074, 1.0).expect("valid ADRC"),
                reference: AdrcReference::Derivatives,
            },
        ),
    ];
    let mut group = c.benchmark_group("tracking_objective/joint");
    let mut g = [0.0; NUM_CONSTRAINTS];
    for (name, law) in laws {
        group.bench_function(format!("evaluate/{name}"), |b| {
            b.iter(|| black_box(nominal.evaluate(black_box(&law), black_box(&mut g))));
        });
        group.bench_function(format!("surrogate_cost/{name}"), |b| {
            b.iter(|| black_box(nominal.joint_tracking_cost(black_box(&law))));
        });
    }
    group.finish();
}

criterion_group!(benches, evaluation, joint_laws);
criterion_main!(benches);
