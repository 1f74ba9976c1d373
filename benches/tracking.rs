//! Speed of the closed-loop tracking simulator (issue 4, "Speed"): the 12 s Table III scenario,
//! 1 kHz control, one RK4 step of 1 ms per period, single-threaded (target ≤ 12 ms, i.e.
//! ≥ 1000× real time; 2000× is the aim). No allocation per step (tests/no_allocation.rs).
//!
//! `cargo bench -p delta-pid-benches --bench tracking -- --warm-up-time 1 --measurement-time 3`
//!
//! * `tracking/run/*`: one [`Scenario::run`] of a prepared scenario (the reference is sampled once
//!   per scenario and shared by its runs) — the closed loop itself;
//! * `tracking/run/robustness_robust_pid_plant_effects`: Table VI inputs plus gear backlash
//!   ([`GearedJoint::ASSUMED`]), joint friction and a 16-bit encoder — every plant effect but the
//!   computation delay and the torque rate limit, which that geared loop does not survive;
//! * `tracking/run/robustness_robust_pid_every_effect`: every effect on — backlash with a motor
//!   inertia of 0.03 kg·m² (instead of [`GearedJoint::ASSUMED`]'s 0.01), friction, a 16-bit
//!   encoder, one period of computation delay and a 20 kN·m/s torque rate limit. Why 0.03: with
//!   the delay the assumed gear's loop diverges (t ≈ 1.13 s), and so does the same gear without
//!   play (1.13 s): it is the two-inertia drive's resonance (√(k(1/Jm + 1/JL)) ≈ 300 rad/s with
//!   Jm = 0.01, where the delay costs ωT ≈ 17° more phase), not the dead zone and not a bug — the
//!   rigid plant with the same delay tracks (0.89 mm RMS x), and scaling Eq. 32's gains down to
//!   0.5 does not save it; Jm = 0.015 diverges, 0.02 barely holds (125 mm RMS z), 0.03 tracks
//!   (1.27, 1.02, 1.85 mm). A rate limit below the geared loop's own slew (28.9 kN·m/s peak
//!   under Table VI, 12.8 for the rigid plant) makes the Jm = 0.01 loop diverge (20 kN·m/s at
//!   8.5 s) while the rigid one tracks even at 2 kN·m/s. Measured with
//!   `cargo run -p delta-pid --example geared_stability`;
//! * `tracking/montecarlo/one_run`: one run of a Monte-Carlo study over the default uncertainty
//!   (drawing the plant, building its scenario, the run with backlash and friction), serial;
//! * `tracking/setup/table_iii`: preparing a scenario (validating Table III every 1 ms and
//!   sampling the reference at 1 kHz), paid once per scenario.

#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand};
use delta_pid::robustness::{MonteCarlo, Uncertainty};
use delta_pid::simulation::{
    Controller, EncoderQuantisation, GearBacklash, GearedJoint, JointController, JointFriction,
    Scenario, StribeckFriction, Timing, TorqueRateLimit,
};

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
        (
            "robustness_robust_pid_plant_effects",
            Scenario::robustness()
                .with_backlash(Some(GearedJoint::ASSUMED))
                .with_friction(Some(JointFriction::uniform(
                    StribeckFriction::ASSUMED_SERVO,
                )))
                .with_encoder(Some(EncoderQuantisation::new(1 << 16).expect("valid"))),
            Controller::RobustPid,
        ),
        (
            "robustness_robust_pid_every_effect",
            Scenario::robustness()
                .with_backlash(Some(GearedJoint {
                    gear: GearBacklash::ASSUMED_GEARHEAD,
                    motor_inertia: 0.03,
                }))
                .with_friction(Some(JointFriction::uniform(
                    StribeckFriction::ASSUMED_SERVO,
                )))
                .with_encoder(Some(EncoderQuantisation::new(1 << 16).expect("valid")))
                .with_computation_delay(true)
                .with_torque_rate_limit(Some(TorqueRateLimit::uniform(2e4).expect("valid"))),
            Controller::RobustPid,
        ),
    ];
    for (name, scenario, controller) in cases {
        // A bench of a failing run would time its early stop.
        scenario
            .run(&controller)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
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

fn montecarlo(c: &mut Criterion) {
    let mut group = c.benchmark_group("tracking/montecarlo");
    let mc = MonteCarlo::new(Uncertainty::default(), 1, 2023)
        .expect("valid study")
        .with_parallel(false);
    group.bench_function("one_run", |b| {
        b.iter(|| black_box(mc.run(black_box(&[Controller::RobustPid]))).map(|s| s.runs.len()))
    });
    group.finish();
}

fn setup(c: &mut Criterion) {
    let mut group = c.benchmark_group("tracking/setup");
    group.bench_function("table_iii", |b| b.iter(|| black_box(Scenario::nominal())));
    group.finish();
}

criterion_group!(benches, run, beyond_pid, montecarlo, setup);
criterion_main!(benches);
