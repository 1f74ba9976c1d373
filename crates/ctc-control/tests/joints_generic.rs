//! The generic per-joint wrapper [`Joints`] behind `JointPids`, `JointFractionalPids` and
//! `JointAdrcs` steps each joint's scalar law exactly as the hand-written wrappers it replaced
//! did (propose from `θd − θ` or from the observer's inputs, limit, commit the realised output),
//! bit for bit, through the `JointLaw` protocol and through `update`.

use ctc_control::controllers::{FractionalPid, LinearAdrc, OustaloupBand, angel_viola_2018};
use ctc_control::nalgebra::Vector3;
use ctc_control::{
    DiscreteAdrc, DiscreteFractionalPid, DiscretePid, JointAdrcs, JointFractionalPids, JointLaw,
    JointMeasurement, JointPids, JointReference, Joints, OutputLimit, ScalarLaw,
};

const T: f64 = 1e-3;

/// A deterministic, varied sequence of measurements and references.
fn inputs(k: usize) -> (JointMeasurement<3>, JointReference<3>) {
    let t = k as f64 * T;
    let s = |a: f64, w: f64| a * (w * t).sin();
    (
        JointMeasurement {
            position: Vector3::new(s(0.1, 3.0), s(-0.2, 5.0), s(0.05, 7.0)),
            velocity: Vector3::new(s(0.3, 3.0), s(-1.0, 5.0), s(0.35, 7.0)),
        },
        JointReference {
            position: Vector3::new(s(0.12, 3.1), s(-0.18, 4.9), s(0.06, 7.2)),
            velocity: Vector3::new(s(0.37, 3.1), s(-0.9, 4.9), s(0.43, 7.2)),
            acceleration: Vector3::new(s(1.1, 3.1), s(-4.4, 4.9), s(3.1, 7.2)),
        },
    )
}

/// The realised output: a clamp below the laws' own limits now and then, as a torque limit would.
fn realised(u: &Vector3<f64>, k: usize) -> Vector3<f64> {
    if k % 7 == 3 {
        u.map(|x| x.clamp(-5.0, 5.0))
    } else {
        *u
    }
}

/// The wrapper's propose / limit / commit over `ticks` steps against each joint's law stepped by
/// hand with its own scalar API (`propose`, `limit`, `commit`), bit for bit; returns the laws.
fn step_as_by_hand<L, P>(
    joints: &mut Joints<L, 3>,
    ticks: usize,
    propose: impl Fn(&L, usize, &JointMeasurement<3>, &JointReference<3>) -> P,
    limit: impl Fn(&L, &P) -> f64,
    commit: impl Fn(&mut L, &P, f64),
) -> [L; 3]
where
    L: ScalarLaw + PartialEq + core::fmt::Debug,
{
    let mut alone = *joints.laws();
    for k in 0..ticks {
        let (m, r) = inputs(k);
        let proposals = joints.propose(&m, &r);
        let u = joints.limit(&proposals);
        let by_hand: [P; 3] = core::array::from_fn(|i| propose(&alone[i], i, &m, &r));
        for i in 0..3 {
            let expected = limit(&alone[i], &by_hand[i]);
            assert_eq!(
                u[i].to_bits(),
                expected.to_bits(),
                "tick {k}, joint {}",
                i + 1
            );
        }
        let real = realised(&u, k);
        joints.commit(proposals, &real);
        for i in 0..3 {
            commit(&mut alone[i], &by_hand[i], real[i]);
        }
        assert_eq!(joints.laws(), &alone, "tick {k}");
    }
    alone
}

#[test]
fn joint_pids_step_each_pid_as_before() {
    let pid = DiscretePid::new(angel_viola_2018(), T)
        .unwrap()
        .with_output_limit(OutputLimit::symmetric(40.0).unwrap());
    let mut joints = JointPids::<3>::uniform(pid);
    let mut alone = step_as_by_hand(
        &mut joints,
        500,
        |l, i, m, r| l.propose(r.position[i] - m.position[i]),
        |l, p| l.limit(p.output()),
        |l, p, u| l.commit(p, u),
    );
    // `update` is propose, limit, commit of the error.
    let (m, r) = inputs(501);
    let e = r.position - m.position;
    let u = joints.update(&e).unwrap();
    for i in 0..3 {
        assert_eq!(u[i].to_bits(), alone[i].update(e[i]).unwrap().to_bits());
    }
    assert_eq!(joints.pids(), &alone);
    joints.reset();
    assert_eq!(joints.pids(), &[pid; 3]);
}

#[test]
fn joint_fractional_pids_step_each_law_as_before() {
    let c = FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004).unwrap();
    let law = DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, T).unwrap();
    let mut joints = JointFractionalPids::<3>::uniform(law);
    let mut alone = step_as_by_hand(
        &mut joints,
        300,
        |l, i, m, r| l.propose(r.position[i] - m.position[i]),
        |l, p| l.limit(p.output()),
        |l, p, u| l.commit(p, u),
    );
    let (m, r) = inputs(301);
    let e = r.position - m.position;
    let u = joints.update(&e).unwrap();
    for i in 0..3 {
        assert_eq!(u[i].to_bits(), alone[i].update(e[i]).unwrap().to_bits());
    }
}

#[test]
fn joint_adrcs_step_each_observer_as_before() {
    let law = DiscreteAdrc::new(LinearAdrc::new(40.0, 200.0, 1.0).unwrap(), T).unwrap();
    let mut joints = JointAdrcs::<3>::uniform(law);
    let mut alone = step_as_by_hand(
        &mut joints,
        500,
        |l, i, m, r| {
            l.propose(
                m.position[i],
                r.position[i],
                r.velocity[i],
                r.acceleration[i],
            )
        },
        |l, p| l.limit(p.output()),
        |l, p, u| l.commit(p, u),
    );
    let (m, r) = inputs(501);
    let u = joints.update(&m, &r).unwrap();
    for i in 0..3 {
        let v = alone[i]
            .update(
                m.position[i],
                r.position[i],
                r.velocity[i],
                r.acceleration[i],
            )
            .unwrap();
        assert_eq!(u[i].to_bits(), v.to_bits());
    }
}
