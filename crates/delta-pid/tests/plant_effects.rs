//! The plant effects in the Delta scenarios: every effect explicitly off is the bare engine run
//! bit for bit (Table VI inputs included); the effects change the tracking without breaking it;
//! a geometry with joint limits stops a run that leaves them; backlash and plant geometry errors
//! act as they should.

use delta_pid::Error;
use delta_pid::control::{ComputedTorque, DiscretePid, JointPids};
use delta_pid::controllers::ROBUST_PID_EQ32;
use delta_pid::dynamics::DeltaDynamics;
use delta_pid::kinematics::{DeltaGeometry, JointLimits};
use delta_pid::simulation::{
    Controller, DEFAULT_NOISE_SEED, DeltaPlant, EncoderQuantisation, GearedJoint, JointFriction,
    Scenario, SimError, Simulation, SimulationResult, StribeckFriction, TorqueRateLimit,
    table_vi_disturbance, table_vi_noise,
};

fn bits(run: &SimulationResult) -> Vec<u64> {
    let m = &run.metrics;
    let mut v: Vec<f64> = [
        m.rms_position_mm,
        m.rms_joint_deg,
        m.max_position_mm,
        m.max_joint_deg,
    ]
    .concat();
    for row in run.series.as_ref().expect("recorded").rows() {
        v.extend(
            row.theta
                .iter()
                .chain(row.torque.iter())
                .chain(row.position.iter()),
        );
    }
    v.into_iter().map(f64::to_bits).collect()
}

fn all_effects(scenario: Scenario) -> Scenario {
    scenario
        .with_friction(Some(JointFriction::uniform(
            StribeckFriction::ASSUMED_SERVO,
        )))
        .with_encoder(Some(EncoderQuantisation::new(1 << 16).unwrap()))
        .with_torque_rate_limit(Some(TorqueRateLimit::uniform(2000.0).unwrap()))
        .with_computation_delay(true)
}

#[test]
fn every_effect_off_is_the_bare_engine_bit_for_bit() {
    let scenario = Scenario::robustness().with_series(true);
    let off = scenario
        .clone()
        .with_friction(None)
        .with_encoder(None)
        .with_torque_rate_limit(None)
        .with_computation_delay(false)
        .with_backlash(None)
        .with_plant_geometry(None);
    assert!(off.loop_effects().is_none() && off.friction().is_none());
    assert!(off.backlash().is_none() && off.plant_geometry().is_none());
    let pid = DiscretePid::new(ROBUST_PID_EQ32, 1e-3).unwrap();
    let mut ctc = ComputedTorque::new(DeltaDynamics::paper(), JointPids::uniform(pid));
    // The engine as it ran before the effects existed: bare plant, bare law, Table VI inputs.
    let bare = Simulation::new(DeltaPlant(DeltaDynamics::paper()), scenario.reference())
        .with_noise(table_vi_noise(DEFAULT_NOISE_SEED))
        .with_disturbance(table_vi_disturbance())
        .with_series(true)
        .run(&mut ctc)
        .unwrap();
    let default = scenario.run(&Controller::RobustPid).unwrap();
    assert_eq!(bits(&off.run(&Controller::RobustPid).unwrap()), bits(&bare));
    assert_eq!(bits(&default), bits(&bare));
    // A plant geometry equal to the nominal one is the nominal plant, bit for bit.
    let same = scenario
        .clone()
        .with_plant_geometry(Some(DeltaGeometry::paper()));
    assert_eq!(
        bits(&same.run(&Controller::RobustPid).unwrap()),
        bits(&bare)
    );
}

#[test]
fn effects_change_the_tracking_without_breaking_it() {
    let ideal = Scenario::nominal()
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    let real = all_effects(Scenario::nominal())
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    for i in 0..3 {
        assert!(real.rms_position_mm[i].is_finite());
        assert!(
            (real.rms_position_mm[i] - ideal.rms_position_mm[i]).abs()
                > 1e-3 * ideal.rms_position_mm[i]
        );
        // Still millimetre tracking.
        assert!(real.rms_position_mm[i] < 5.0, "{real:?}");
    }
    // Friction alone: the PID's integrator compensates most of it, but not all.
    let friction = Scenario::nominal()
        .with_friction(Some(JointFriction::uniform(
            StribeckFriction::ASSUMED_SERVO,
        )))
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    assert!((0..3).any(|i| friction.rms_joint_deg[i] > ideal.rms_joint_deg[i]));
}

#[test]
fn leaving_the_geometrys_joint_limits_stops_the_run() {
    // Limits that just contain the reference's joint range: the tracking error takes the plant
    // out of them.
    let scenario = Scenario::nominal();
    let points = scenario.reference().points();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in points {
        for i in 0..3 {
            lo[i] = lo[i].min(p.theta[i]);
            hi[i] = hi[i].max(p.theta[i]);
        }
    }
    let margin = 1e-6;
    let limits = JointLimits::new(lo.map(|x| x - margin), hi.map(|x| x + margin)).unwrap();
    let limited = scenario
        .clone()
        .with_geometry(DeltaGeometry::paper().with_joint_limits(limits))
        .unwrap();
    match limited.run(&Controller::RobustPid) {
        Err(Error::Simulation(SimError::JointLimit {
            time,
            joint,
            angle,
            min,
            max,
        })) => {
            assert!((1..=3).contains(&joint));
            assert!(time > 0.0 && time <= 12.0);
            assert!(angle < min || angle > max);
            assert_eq!(
                (min, max),
                (limits.min()[joint - 1], limits.max()[joint - 1])
            );
        }
        other => panic!("{other:?}"),
    }
    // Wide limits change nothing.
    let wide = JointLimits::uniform(-1.0, 2.0).unwrap();
    let free = scenario
        .clone()
        .with_geometry(DeltaGeometry::paper().with_joint_limits(wide))
        .unwrap()
        .run(&Controller::RobustPid)
        .unwrap();
    assert_eq!(
        free.metrics,
        scenario.run(&Controller::RobustPid).unwrap().metrics
    );
}

#[test]
fn plant_geometry_errors_move_the_platform_off_the_reference() {
    // The plant's lower arms 1 mm longer than the controller's and the reference's: the joint
    // loop still tracks the nominal angles, so the joint errors barely change while the platform
    // lands elsewhere.
    let nominal = Scenario::nominal()
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    let longer = DeltaGeometry::new(0.155, 0.045, 0.3, 0.651).unwrap();
    let off = Scenario::nominal()
        .with_plant_geometry(Some(longer))
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    assert!(
        off.rms_position_mm[2] > nominal.rms_position_mm[2] + 0.5,
        "{off:?}"
    );
    for i in 0..3 {
        let ratio = off.rms_joint_deg[i] / nominal.rms_joint_deg[i];
        assert!((0.8..1.25).contains(&ratio), "{ratio}");
    }
}

#[test]
fn backlash_with_friction_and_encoder_tracks_worse_but_tracks() {
    let ideal = Scenario::nominal()
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    let geared = Scenario::nominal()
        .with_backlash(Some(GearedJoint::ASSUMED))
        .with_friction(Some(JointFriction::uniform(
            StribeckFriction::ASSUMED_SERVO,
        )))
        .with_encoder(Some(EncoderQuantisation::new(1 << 16).unwrap()))
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    for i in 0..3 {
        // The link hangs behind the measured motor by the half play (0.1°) and more.
        assert!(
            geared.rms_joint_deg[i] > ideal.rms_joint_deg[i] + 0.1,
            "{geared:?}"
        );
        assert!(geared.rms_position_mm[i] < 5.0, "{geared:?}");
    }
}

#[test]
fn a_geared_joint_without_motor_inertia_is_refused() {
    let bad = GearedJoint {
        motor_inertia: 0.0,
        ..GearedJoint::ASSUMED
    };
    match Scenario::nominal()
        .with_backlash(Some(bad))
        .run(&Controller::RobustPid)
    {
        Err(Error::Simulation(SimError::InvalidParameter { name, .. })) => {
            assert_eq!(name, "motor_inertia");
        }
        other => panic!("{other:?}"),
    }
}
