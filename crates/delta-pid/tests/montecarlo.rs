//! The Monte-Carlo study: seeded and order-free (each run its own generator stream), rayon's
//! parallel run bit-identical to the serial one (feature `rayon`), failing runs counted and the
//! study going on, bad uncertainty sets refused by name.

use delta_pid::Error;
use delta_pid::kinematics::{DeltaGeometry, JointLimits};
use delta_pid::robustness::{Interval, MonteCarlo, RunOutcome, Study, Uncertainty};
use delta_pid::simulation::{Controller, GearedJoint, Scenario};

const CONTROLLERS: [Controller; 2] = [Controller::RobustPid, Controller::AngelViola];

/// Every number of a study, as bits (Debug prints an f64 so that it parses back to the same bits).
fn fingerprint(study: &Study) -> String {
    format!("{study:?}")
}

#[test]
fn the_same_seed_gives_the_same_study_and_each_run_is_its_own() {
    let mc = MonteCarlo::new(Uncertainty::default(), 3, 42)
        .unwrap()
        .with_parallel(false);
    let a = mc.run(&CONTROLLERS).unwrap();
    let b = mc.run(&CONTROLLERS).unwrap();
    assert_eq!(fingerprint(&a), fingerprint(&b));
    assert_eq!(a.runs.len(), 6);
    // Both controllers see the same plants, run by run.
    for i in 0..3 {
        let (r, v) = (&a.runs[i], &a.runs[3 + i]);
        assert_eq!(
            (r.controller.as_str(), v.controller.as_str()),
            ("robust-pid", "angel-viola")
        );
        assert_eq!((r.index, r.noise_seed), (v.index, v.noise_seed));
        assert_eq!(r.load_mass_kg.to_bits(), v.load_mass_kg.to_bits());
    }
    // A longer study starts with the same runs: run i depends on (seed, i) only.
    let longer = MonteCarlo::new(Uncertainty::default(), 4, 42)
        .unwrap()
        .run(&CONTROLLERS[..1])
        .unwrap();
    assert_eq!(
        format!("{:?}", &longer.runs[..3]),
        format!("{:?}", &a.runs[..3])
    );
    // Another seed, other plants.
    let other = MonteCarlo::new(Uncertainty::default(), 3, 43)
        .unwrap()
        .run(&CONTROLLERS[..1])
        .unwrap();
    assert_ne!(other.runs[0].noise_seed, a.runs[0].noise_seed);
    assert_ne!(other.runs[0].outcome, a.runs[0].outcome);
    // The draws stay inside the set.
    for r in &a.runs {
        assert!((0.1..=0.3).contains(&r.load_mass_kg));
        let w = r.backlash_deg.expect("backlash on by default");
        assert!((0.1..=0.3).contains(&w), "{w}");
        assert!(matches!(r.outcome, RunOutcome::Completed(_)), "{r:?}");
    }
    let s = &a.summaries[0];
    assert_eq!(s.completed, 3);
    for axis in &s.rms_position_mm {
        assert!(axis.p5 <= axis.median && axis.median <= axis.p95 && axis.p95 <= axis.worst);
        assert!(axis.mean > 0.0 && axis.worst.is_finite());
    }
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_is_serial_bit_for_bit() {
    let mc = MonteCarlo::new(Uncertainty::default(), 6, 7).unwrap();
    let serial = mc.clone().with_parallel(false).run(&CONTROLLERS).unwrap();
    let parallel = mc.with_parallel(true).run(&CONTROLLERS).unwrap();
    assert_eq!(fingerprint(&serial), fingerprint(&parallel));
}

#[test]
fn diverging_and_limited_runs_are_counted_and_the_study_goes_on() {
    // Backlash with one period of computation delay: the eq. 32 loop loses too much phase and the
    // motor runs away (measured on the nominal plant: diverges after ≈ 1.1 s).
    let unstable = Scenario::robustness()
        .with_backlash(Some(GearedJoint::ASSUMED))
        .with_computation_delay(true);
    let study = MonteCarlo::new(
        Uncertainty {
            backlash_deg: None,
            ..Uncertainty::default()
        },
        2,
        1,
    )
    .unwrap()
    .with_scenario(unstable)
    .run(&CONTROLLERS[..1])
    .unwrap();
    let s = &study.summaries[0];
    assert_eq!(
        (s.completed, s.diverged, s.joint_limit, s.failed),
        (0, 2, 0, 0)
    );
    assert!(
        s.rms_position_mm[0].mean.is_nan(),
        "no completed run, no statistics"
    );
    for r in &study.runs {
        match r.outcome {
            RunOutcome::Diverged { time } => assert!(time > 0.0 && time < 12.0),
            ref other => panic!("{other:?}"),
        }
    }

    // Joint limits just around the nominal reference's range: a perturbed plant leaves them.
    let scenario = Scenario::robustness();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in scenario.reference().points() {
        for i in 0..3 {
            lo[i] = lo[i].min(p.theta[i]);
            hi[i] = hi[i].max(p.theta[i]);
        }
    }
    let limits = JointLimits::new(lo.map(|x| x - 1e-3), hi.map(|x| x + 1e-3)).unwrap();
    let limited = scenario
        .with_geometry(DeltaGeometry::paper().with_joint_limits(limits))
        .unwrap();
    let study = MonteCarlo::new(Uncertainty::default(), 3, 5)
        .unwrap()
        .with_scenario(limited)
        .run(&CONTROLLERS[..1])
        .unwrap();
    let s = &study.summaries[0];
    assert_eq!(s.completed + s.diverged + s.joint_limit + s.failed, 3);
    assert!(s.joint_limit > 0, "{s:?}");
}

#[test]
fn bad_uncertainty_sets_are_refused_by_name() {
    let u = Uncertainty::default();
    let cases = [
        (
            Uncertainty {
                mass_percent: 100.0,
                ..u
            },
            "mass_percent",
        ),
        (
            Uncertainty {
                mass_percent: -1.0,
                ..u
            },
            "mass_percent",
        ),
        (
            Uncertainty {
                inertia_percent: f64::NAN,
                ..u
            },
            "inertia_percent",
        ),
        (
            Uncertainty {
                load_mass: Interval::new(0.3, 0.1),
                ..u
            },
            "load_mass",
        ),
        (
            Uncertainty {
                load_mass: Interval::new(-0.1, 0.1),
                ..u
            },
            "load_mass",
        ),
        (
            Uncertainty {
                backlash_deg: Some(Interval::new(0.1, f64::NAN)),
                ..u
            },
            "backlash_deg",
        ),
        (
            Uncertainty {
                geometry_mm: -0.5,
                ..u
            },
            "geometry_mm",
        ),
    ];
    for (bad, field) in cases {
        match MonteCarlo::new(bad, 10, 0) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    assert!(matches!(
        MonteCarlo::new(u, 0, 0),
        Err(Error::InvalidParameter { name: "runs", .. })
    ));
    assert!(
        MonteCarlo::new(u, 1, 0)
            .unwrap()
            .run::<Controller>(&[])
            .is_err()
    );
}
