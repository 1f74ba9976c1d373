//! The stability limit of the geared (backlash) loop of Eq. 32 with a computation delay, which
//! sets the "every effect" bench's settings (`benches/tracking.rs`; the measurements:
//! `cargo run -p delta-pid --example geared_stability`): the two-inertia drive's resonance, not
//! the dead zone, is what the extra period of delay destabilises, and a larger motor inertia
//! (a lower resonance) brings the loop back.

use delta_pid::robustness::RunOutcome;
use delta_pid::simulation::{
    Controller, EncoderQuantisation, GearBacklash, GearedJoint, JointFriction, Scenario,
    StribeckFriction, TorqueRateLimit,
};

fn geared(motor_inertia: f64, width: f64) -> GearedJoint {
    GearedJoint {
        gear: GearBacklash::ASSUMED_GEARHEAD.with_width(width).unwrap(),
        motor_inertia,
    }
}

fn outcome(s: &Scenario) -> RunOutcome {
    RunOutcome::from(s.run(&Controller::RobustPid))
}

#[test]
fn the_delay_destabilises_the_assumed_drive_with_or_without_play() {
    let play = GearBacklash::ASSUMED_GEARHEAD.width();
    let delayed = |g| {
        Scenario::nominal()
            .with_backlash(Some(g))
            .with_computation_delay(true)
    };
    // The rigid plant takes the delay.
    let rigid = Scenario::nominal().with_computation_delay(true);
    assert!(matches!(outcome(&rigid), RunOutcome::Completed(_)));
    // The assumed drive (Jm = 0.01 kg·m²) does not, and neither does the same gear without play.
    for g in [geared(0.01, play), geared(0.01, 0.0)] {
        match outcome(&delayed(g)) {
            RunOutcome::Diverged { time } => assert!(time < 2.0, "{time}"),
            other => panic!("{g:?}: {other:?}"),
        }
        // Without the delay both track.
        let undelayed = Scenario::nominal().with_backlash(Some(g));
        assert!(matches!(outcome(&undelayed), RunOutcome::Completed(_)));
    }
    // A three times larger motor inertia lowers the resonance: the delayed loop tracks.
    match outcome(&delayed(geared(0.03, play))) {
        RunOutcome::Completed(m) => assert!(m.rms_position_mm.iter().all(|e| *e < 3.0), "{m:?}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_effect_on_at_the_benchs_settings_tracks() {
    let every = Scenario::robustness()
        .with_backlash(Some(geared(0.03, GearBacklash::ASSUMED_GEARHEAD.width())))
        .with_friction(Some(JointFriction::uniform(
            StribeckFriction::ASSUMED_SERVO,
        )))
        .with_encoder(Some(EncoderQuantisation::new(1 << 16).unwrap()))
        .with_computation_delay(true)
        .with_torque_rate_limit(Some(TorqueRateLimit::uniform(2e4).unwrap()));
    match outcome(&every) {
        RunOutcome::Completed(m) => assert!(m.rms_position_mm.iter().all(|e| *e < 3.0), "{m:?}"),
        other => panic!("{other:?}"),
    }
    // The assumed drive under the Table VI inputs with a 20 kN·m/s rate limit (below its own
    // peak slew) does not track.
    let limited = Scenario::robustness()
        .with_backlash(Some(GearedJoint::ASSUMED))
        .with_friction(Some(JointFriction::uniform(
            StribeckFriction::ASSUMED_SERVO,
        )))
        .with_torque_rate_limit(Some(TorqueRateLimit::uniform(2e4).unwrap()));
    assert!(
        !matches!(outcome(&limited), RunOutcome::Completed(_)),
        "rate-limited assumed drive"
    );
}
