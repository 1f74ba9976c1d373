//! Beyond the paper: the Monte-Carlo robustness of Eq. 32, of \[2\] and of any other controller
//! given ([`RobustnessPlan::with_controllers`]: the reproduction adds the tracking-tuned PID and,
//! when computed, the FOPID and the ADRC of the beyond-PID comparison) over an uncertainty set of
//! plants, and an emulation of the experiments of Table VII (a plant with gear backlash and
//! friction, 0.1 and 0.3 kg loads) beside the paper's measured numbers.
//!
//! The emulation is **not** a reproduction: the paper gives no gear, friction or sensor data, so
//! the plant effects are our stated assumptions ([`GearedJoint::ASSUMED`],
//! [`StribeckFriction::ASSUMED_SERVO`]); what it shows is whether plausible backlash and friction
//! account for the gap between the paper's simulations (Table IV) and its experiments (Table VII),
//! as the paper's conclusion says they do.

use serde::Serialize;

use crate::Error;
use crate::dynamics::DeltaParameters;
use crate::robot_sim::{JointFriction, StribeckFriction};
use crate::robustness::{MonteCarlo, RunMetrics, Study, StudyController, Uncertainty};
use crate::simulation::{Controller, GearedJoint, PublishedRms, Scenario};

/// Table VII, experiment with a 0.1 kg load (RMS position x, y, z in mm; joints in degrees).
pub const TABLE_VII_LOAD_100G: PublishedRms = PublishedRms {
    rms_position_mm: [0.951, 0.770, 1.648],
    rms_joint_deg: [0.210, 0.338, 0.244],
};

/// Table VII, experiment with a 0.3 kg load.
pub const TABLE_VII_LOAD_300G: PublishedRms = PublishedRms {
    rms_position_mm: [1.172, 0.940, 1.760],
    rms_joint_deg: [0.245, 0.343, 0.259],
};

/// Runs per controller of [`RobustnessPlan::paper_sized`].
pub const DEFAULT_MONTE_CARLO_RUNS: u64 = 1000;

/// The seed of [`RobustnessPlan::paper_sized`].
pub const DEFAULT_MONTE_CARLO_SEED: u64 = 2023;

/// What [`RobustnessPlan::run`] computes: the Monte-Carlo study and the Table VII emulation.
#[derive(Debug, Clone)]
pub struct RobustnessPlan {
    runs: u64,
    seed: u64,
    uncertainty: Uncertainty,
    extra: Vec<StudyController>,
}

/// One row of the Table VII emulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableViiRow {
    /// The plant's load mass (kg; the controller's model keeps Table I's 0.1 kg).
    pub load_mass_kg: f64,
    /// Our emulated run of Eq. 32, or why it failed.
    pub emulated: Result<RunMetrics, String>,
    /// The paper's experiment.
    pub paper: PublishedRms,
}

/// The results of [`RobustnessPlan::run`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeyondThePaper {
    /// Eq. 32, \[2\] and the plan's other controllers, on the same draws.
    pub study: Study,
    /// 0.1 and 0.3 kg with backlash and friction, beside Table VII.
    pub table_vii: Vec<TableViiRow>,
    /// What the emulation's plant is, in words.
    pub emulation: &'static str,
}

/// The emulation's plant, as the report states it.
pub const TABLE_VII_EMULATION: &str = "Emulation, not a reproduction: Eq. 32 on the nominal \
scenario (no injected noise or disturbance), plant load 0.1 or 0.3 kg (controller model: Table I, \
0.1 kg), gear backlash GearedJoint::ASSUMED (play 0.2 deg, 700 N m/rad, 0.5 N m s/rad, motor-side \
inertia 0.01 kg m^2, the motor measured) and joint friction StribeckFriction::ASSUMED_SERVO \
(Fc 0.1, Fs 0.15 N m, vs 0.05 rad/s, Fv 0.05 N m s/rad): assumed values, not the robot's";

impl RobustnessPlan {
    /// [`DEFAULT_MONTE_CARLO_RUNS`] runs per controller with seed [`DEFAULT_MONTE_CARLO_SEED`]
    /// over [`Uncertainty::default`].
    #[must_use]
    pub fn paper_sized() -> Self {
        Self {
            runs: DEFAULT_MONTE_CARLO_RUNS,
            seed: DEFAULT_MONTE_CARLO_SEED,
            uncertainty: Uncertainty::default(),
            extra: Vec::new(),
        }
    }

    /// Another number of runs per controller.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`"runs"`) for 0.
    pub fn with_runs(mut self, runs: u64) -> Result<Self, Error> {
        if runs == 0 {
            return Err(Error::InvalidParameter {
                name: "runs",
                value: 0.0,
                reason: "need at least one run",
            });
        }
        self.runs = runs;
        Ok(self)
    }

    /// Another seed.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Another uncertainty set.
    #[must_use]
    pub fn with_uncertainty(mut self, uncertainty: Uncertainty) -> Self {
        self.uncertainty = uncertainty;
        self
    }

    /// Runs per controller.
    #[must_use]
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// More controllers in the Monte-Carlo study, after Eq. 32 and \[2\] (labels distinct from
    /// `robust-pid`, `angel-viola` and each other, or [`RobustnessPlan::run`] refuses them).
    #[must_use]
    pub fn with_controllers(mut self, controllers: Vec<StudyController>) -> Self {
        self.extra = controllers;
        self
    }

    /// Every controller of the study, in order.
    #[must_use]
    pub fn controllers(&self) -> Vec<StudyController> {
        let mut all = vec![
            StudyController::from(Controller::RobustPid),
            StudyController::from(Controller::AngelViola),
        ];
        all.extend(self.extra.iter().cloned());
        all
    }

    /// The Monte-Carlo study of [`RobustnessPlan::controllers`] (on rayon's pool with the feature
    /// `rayon`) and the Table VII emulation (Eq. 32).
    ///
    /// ```
    /// use delta_pid::reproduction::RobustnessPlan;
    /// let r = RobustnessPlan::paper_sized().with_runs(2)?.run()?;
    /// assert_eq!(r.study.summaries.len(), 2);
    /// assert_eq!(r.table_vii.len(), 2);
    /// let light = r.table_vii[0].emulated.as_ref().unwrap();
    /// // Backlash and friction put the emulated errors in the millimetre range of Table VII.
    /// assert!(light.rms_position_mm.iter().all(|&e| e > 0.5 && e < 3.0));
    /// # Ok::<(), delta_pid::Error>(())
    /// ```
    ///
    /// # Errors
    /// A bad uncertainty set or two controllers with the same label; failing runs are recorded,
    /// not errors.
    pub fn run(&self) -> Result<BeyondThePaper, Error> {
        let study =
            MonteCarlo::new(self.uncertainty, self.runs, self.seed)?.run(&self.controllers())?;
        let mut table_vii = Vec::new();
        for (load, paper) in [(0.1, TABLE_VII_LOAD_100G), (0.3, TABLE_VII_LOAD_300G)] {
            let scenario = Scenario::nominal()
                .with_plant_parameters(DeltaParameters::paper().with_load_mass(load)?)
                .with_backlash(Some(GearedJoint::ASSUMED))
                .with_friction(Some(JointFriction::uniform(
                    StribeckFriction::ASSUMED_SERVO,
                )));
            let emulated = scenario
                .run(&Controller::RobustPid)
                .map(|r| RunMetrics::from(&r.metrics))
                .map_err(|e| e.to_string());
            table_vii.push(TableViiRow {
                load_mass_kg: load,
                emulated,
                paper,
            });
        }
        Ok(BeyondThePaper {
            study,
            table_vii,
            emulation: TABLE_VII_EMULATION,
        })
    }
}
