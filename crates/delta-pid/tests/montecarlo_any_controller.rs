//! The Monte-Carlo study over any controller of the study (PID, FOPID, ADRC): each run is the
//! scenario's own run of that law on the drawn plant, adding a controller leaves the others'
//! results unchanged bit for bit (common random numbers), the parallel study is the serial one,
//! and the reproduction's robustness plan takes more controllers.

use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand, StandardPid};
use delta_pid::reproduction::RobustnessPlan;
use delta_pid::robustness::{MonteCarlo, RunOutcome, StudyController, Uncertainty};
use delta_pid::simulation::{Controller, JointController};

fn fopid() -> JointController {
    JointController::Fopid {
        gains: FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004).unwrap(),
        band: OustaloupBand::DELTA_1KHZ,
    }
}

fn adrc() -> JointController {
    JointController::Adrc {
        design: LinearAdrc::new(40.0, 200.0, 1.0).unwrap(),
        reference: AdrcReference::Position,
    }
}

#[test]
fn each_run_is_the_scenarios_run_of_the_law_on_its_draw() {
    // Rigid plants (no backlash) so that every law completes.
    let u = Uncertainty {
        backlash_deg: None,
        ..Uncertainty::default()
    };
    let mc = MonteCarlo::new(u, 2, 3).unwrap().with_parallel(false);
    let controllers = [
        StudyController::new("f", fopid()),
        StudyController::new("a", adrc()),
    ];
    let study = mc.run(&controllers).unwrap();
    for (c, controller) in controllers.iter().enumerate() {
        for i in 0..2u64 {
            let run = &study.runs[c * 2 + i as usize];
            assert_eq!(run.controller, controller.label());
            let sample = mc.sample(i).unwrap();
            let scenario = mc
                .scenario()
                .clone()
                .with_plant_parameters(sample.plant)
                .with_plant_geometry(Some(sample.geometry))
                .with_friction(sample.friction)
                .with_seed(sample.noise_seed);
            let direct = scenario
                .run_joint_controller(controller.controller())
                .unwrap();
            match &run.outcome {
                RunOutcome::Completed(m) => {
                    assert_eq!(
                        format!("{:?}", m.rms_position_mm),
                        format!("{:?}", direct.metrics.rms_position_mm)
                    );
                }
                other => panic!("{other:?}"),
            }
        }
    }
}

#[test]
fn adding_controllers_leaves_the_others_bit_for_bit() {
    let mc = MonteCarlo::new(Uncertainty::default(), 3, 17).unwrap();
    let alone = mc
        .run(&[Controller::RobustPid, Controller::AngelViola])
        .unwrap();
    let tuned = StandardPid::with_eq23_filter(2712.16, 0.02919, 0.02889).unwrap();
    let more = mc
        .run(&[
            StudyController::from(Controller::RobustPid),
            StudyController::from(Controller::AngelViola),
            StudyController::new("tracking-tuned-pid", Controller::Standard(tuned)),
            StudyController::from(fopid()),
            StudyController::from(adrc()),
        ])
        .unwrap();
    assert_eq!(
        format!("{:?}", alone.runs),
        format!("{:?}", &more.runs[..6])
    );
    assert_eq!(
        format!("{:?}", alone.summaries),
        format!("{:?}", &more.summaries[..2])
    );
    let labels: Vec<&str> = more
        .summaries
        .iter()
        .map(|s| s.controller.as_str())
        .collect();
    assert_eq!(
        labels,
        [
            "robust-pid",
            "angel-viola",
            "tracking-tuned-pid",
            "fopid",
            "adrc"
        ]
    );
    #[cfg(feature = "rayon")]
    {
        let serial = mc
            .clone()
            .with_parallel(false)
            .run(&[
                StudyController::from(fopid()),
                StudyController::from(adrc()),
            ])
            .unwrap();
        assert_eq!(
            format!("{:?}", serial.runs),
            format!("{:?}", &more.runs[9..])
        );
    }
}

#[test]
fn the_robustness_plan_takes_more_controllers() {
    let tuned = StandardPid::with_eq23_filter(2712.16, 0.02919, 0.02889).unwrap();
    let plan = RobustnessPlan::paper_sized().with_runs(2).unwrap();
    let base = plan.run().unwrap();
    let more = plan
        .clone()
        .with_controllers(vec![StudyController::new(
            "tracking-tuned-pid",
            Controller::Standard(tuned),
        )])
        .run()
        .unwrap();
    assert_eq!(more.study.summaries.len(), 3);
    assert_eq!(
        format!("{:?}", base.study.summaries),
        format!("{:?}", &more.study.summaries[..2])
    );
    assert_eq!(base.table_vii, more.table_vii);
    // A label already taken is refused.
    let clash = plan
        .with_controllers(vec![StudyController::new(
            "robust-pid",
            Controller::Standard(tuned),
        )])
        .run();
    assert!(clash.is_err());
}
