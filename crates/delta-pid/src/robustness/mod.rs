//! Monte-Carlo robustness of the tracking controllers (not in the paper): the distribution of
//! the tracking errors over an uncertainty set of plants, instead of the paper's one noise seed
//! and one guessed mass set (its Table V is missing; PAPER-NOTES point 18).
//!
//! * [`Uncertainty`]: what varies — link masses and motor inertia (±%), the load mass, friction
//!   coefficients, backlash width, geometry errors (mm), the noise seed. Run `i` of a study with
//!   seed `s` draws from a ChaCha8 generator seeded with `s` on stream `i` ([`Uncertainty::sample`]):
//!   runs are independent of each other and of the order they run in.
//! * [`MonteCarlo`]: a base [`Scenario`] (trajectory, inputs, timing, the controller's nominal
//!   model; by default Table VI's noise and disturbance), the uncertainty, the number of runs and
//!   the seed. [`MonteCarlo::run`] runs every controller on the same draws (common random
//!   numbers: the controllers are compared on the same plants), in parallel with the feature
//!   `rayon` — bit-identical to the serial run, which the tests check.
//! * [`StudyController`]: any law of the study ([`JointController`]: the paper's PIDs or any
//!   PID, a FOPID, an ADRC, inside the computed-torque loop) with the label its runs and summary
//!   carry; labels are the caller's, and must be distinct within a study. A [`Controller`] or a
//!   [`JointController`] is labelled with its name ([`JointController::name`]).
//! * [`Study`]: every run's metrics or failure ([`RunOutcome`]: diverged, a joint limit hit,
//!   another failure — counted, never dropped) and per controller a [`ControllerSummary`]:
//!   mean, median, 5th, 25th, 75th and 95th percentiles and the worst case of the RMS and maximum errors per
//!   axis, over the completed runs. Percentiles interpolate linearly between order statistics
//!   (definition 7 of Hyndman & Fan, "Sample quantiles in statistical packages", The American
//!   Statistician 50(4), 1996, 361–365; NumPy's and R's default).
//!
//! ```
//! use delta_pid::robustness::{MonteCarlo, Uncertainty};
//! use delta_pid::simulation::Controller;
//! let study = MonteCarlo::new(Uncertainty::default(), 4, 11)?
//!     .run(&[Controller::RobustPid, Controller::AngelViola])?;
//! assert_eq!(study.runs.len(), 2 * 4);
//! let robust = &study.summaries[0];
//! assert_eq!(robust.controller, "robust-pid");
//! assert_eq!(robust.completed + robust.diverged + robust.joint_limit + robust.failed, 4);
//! let x = &robust.rms_position_mm[0];
//! assert!(x.p5 <= x.median && x.median <= x.p95 && x.p95 <= x.worst);
//! # Ok::<(), delta_pid::Error>(())
//! ```
//!
//! Any controller, labelled by the caller:
//!
//! ```
//! use delta_pid::control::AdrcReference;
//! use delta_pid::controllers::{LinearAdrc, StandardPid};
//! use delta_pid::robustness::{MonteCarlo, StudyController, Uncertainty};
//! use delta_pid::simulation::{Controller, JointController};
//! let adrc = JointController::Adrc {
//!     design: LinearAdrc::new(40.0, 200.0, 1.0)?,
//!     reference: AdrcReference::Derivatives,
//! };
//! let soft = Controller::Standard(StandardPid::with_eq23_filter(1000.0, 1073.7, 0.05)?);
//! let study = MonteCarlo::new(Uncertainty::default(), 2, 11)?.run(&[
//!     StudyController::from(Controller::RobustPid),
//!     StudyController::new("adrc 40/200", adrc),
//!     StudyController::new("soft pid", soft),
//! ])?;
//! let labels: Vec<&str> = study.summaries.iter().map(|s| s.controller.as_str()).collect();
//! assert_eq!(labels, ["robust-pid", "adrc 40/200", "soft pid"]);
//! // Two controllers with the same label would make the summary ambiguous: refused.
//! let twice = [StudyController::new("pid", soft), StudyController::new("pid", Controller::RobustPid)];
//! assert!(MonteCarlo::new(Uncertainty::default(), 2, 11)?.run(&twice).is_err());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod uncertainty;

use serde::Serialize;

use crate::Error;
use crate::robot_sim::SimError;
use crate::simulation::{Controller, JointController, Scenario, TrackingMetrics};

pub use uncertainty::{FrictionUncertainty, Interval, STATIC_TO_COULOMB, Sample, Uncertainty};

/// A Monte-Carlo study: a base scenario, an uncertainty set, a number of runs and a seed.
#[derive(Debug, Clone)]
pub struct MonteCarlo {
    scenario: Scenario,
    uncertainty: Uncertainty,
    runs: u64,
    seed: u64,
    parallel: bool,
}

impl MonteCarlo {
    /// `runs` runs with seed `seed` over `uncertainty`, on [`Scenario::robustness`] (Table VI's
    /// noise and disturbance, the paper's trajectory and timing).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for 0 runs or a bad uncertainty ([`Uncertainty::validate`]).
    pub fn new(uncertainty: Uncertainty, runs: u64, seed: u64) -> Result<Self, Error> {
        uncertainty.validate()?;
        if runs == 0 {
            return Err(Error::InvalidParameter {
                name: "runs",
                value: 0.0,
                reason: "need at least one run",
            });
        }
        Ok(Self {
            scenario: Scenario::robustness(),
            uncertainty,
            runs,
            seed,
            parallel: true,
        })
    }

    /// Another base scenario (its plant parameters and geometry are the nominal values the
    /// uncertainty is drawn around; its noise amplitude, disturbance, timing and effects apply
    /// to every run; its noise seed is replaced by each run's).
    #[must_use]
    pub fn with_scenario(mut self, scenario: Scenario) -> Self {
        self.scenario = scenario;
        self
    }

    /// Run on rayon's thread pool (the default) or serially. Without the feature `rayon` the
    /// study always runs serially. The results are the same bits either way.
    #[must_use]
    pub fn with_parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// The base scenario.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// The uncertainty set.
    #[must_use]
    pub fn uncertainty(&self) -> &Uncertainty {
        &self.uncertainty
    }
    /// The number of runs per controller.
    #[must_use]
    pub fn runs(&self) -> u64 {
        self.runs
    }
    /// The seed.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The draw of run `index`.
    ///
    /// # Errors
    /// As [`Uncertainty::sample_around`].
    pub fn sample(&self, index: u64) -> Result<Sample, Error> {
        self.uncertainty.sample_around(
            self.scenario.plant_parameters(),
            self.scenario.trajectory().geometry(),
            self.seed,
            index,
        )
    }

    /// The scenario of one draw.
    fn scenario_of(&self, sample: &Sample) -> Scenario {
        let nominal = self.scenario.trajectory().geometry();
        self.scenario
            .clone()
            .with_plant_parameters(sample.plant)
            .with_plant_geometry((sample.geometry != *nominal).then_some(sample.geometry))
            .with_friction(sample.friction.or(self.scenario.friction().copied()))
            .with_backlash(sample.backlash.or(self.scenario.backlash().copied()))
            .with_seed(sample.noise_seed)
    }

    /// One run: the draw `index` with `controller`.
    fn run_one(&self, controller: &StudyController, index: u64) -> Result<RunRecord, Error> {
        let sample = self.sample(index)?;
        let scenario = self.scenario_of(&sample);
        // The PIDs through `Scenario::run` (the same bits as before any other law was possible).
        let outcome = RunOutcome::from(match &controller.controller {
            JointController::Pid(pid) => scenario.run(pid),
            other => scenario.run_joint_controller(other),
        });
        Ok(RunRecord {
            controller: controller.label.clone(),
            index,
            load_mass_kg: sample.plant.load_mass(),
            backlash_deg: sample.backlash.map(|b| b.gear.width().to_degrees()),
            noise_seed: sample.noise_seed,
            outcome,
        })
    }

    /// Runs every controller on the same `runs` draws: [`Controller`]s, [`JointController`]s
    /// (each labelled with its name) or [`StudyController`]s (labelled by the caller).
    ///
    /// # Errors
    /// A bad draw (see [`MonteCarlo::sample`]), no controller, an empty label or two controllers
    /// with the same label ([`Error::InvalidParameter`] `"controllers"`, the value the index of
    /// the second). A failing *run* is not an error: it is recorded in its [`RunOutcome`] and the
    /// study goes on.
    pub fn run<C: Clone + Into<StudyController>>(&self, controllers: &[C]) -> Result<Study, Error> {
        let controllers: Vec<StudyController> =
            controllers.iter().cloned().map(Into::into).collect();
        if controllers.is_empty() {
            return Err(Error::InvalidParameter {
                name: "controllers",
                value: 0.0,
                reason: "need at least one controller",
            });
        }
        for (i, c) in controllers.iter().enumerate() {
            if c.label.trim().is_empty() {
                return Err(Error::InvalidParameter {
                    name: "controllers",
                    value: i as f64,
                    reason: "a controller's label is empty",
                });
            }
            if controllers[..i].iter().any(|d| d.label == c.label) {
                return Err(Error::InvalidParameter {
                    name: "controllers",
                    value: i as f64,
                    reason: "two controllers have the same label (label them apart)",
                });
            }
        }
        let jobs: Vec<(usize, u64)> = (0..controllers.len())
            .flat_map(|c| (0..self.runs).map(move |i| (c, i)))
            .collect();
        let job = |&(c, i): &(usize, u64)| self.run_one(&controllers[c], i);
        let runs: Vec<RunRecord> = self.map_jobs(&jobs, job)?;
        let summaries = controllers
            .iter()
            .enumerate()
            .map(|(c, controller)| {
                let start = c * self.runs as usize;
                ControllerSummary::of(&controller.label, &runs[start..start + self.runs as usize])
            })
            .collect();
        Ok(Study {
            runs_per_controller: self.runs,
            seed: self.seed,
            uncertainty: self.uncertainty,
            runs,
            summaries,
        })
    }

    /// `job` over `jobs` in order, on rayon's pool when enabled (an indexed parallel iterator
    /// keeps the order: the same vector as the serial map).
    fn map_jobs<F>(&self, jobs: &[(usize, u64)], job: F) -> Result<Vec<RunRecord>, Error>
    where
        F: Fn(&(usize, u64)) -> Result<RunRecord, Error> + Sync + Send,
    {
        #[cfg(feature = "rayon")]
        if self.parallel {
            use rayon::prelude::*;
            return jobs.par_iter().map(job).collect();
        }
        jobs.iter().map(job).collect()
    }
}

/// A controller of a study and its label (what its runs and summary are called).
///
/// ```
/// use delta_pid::robustness::StudyController;
/// use delta_pid::simulation::Controller;
/// assert_eq!(StudyController::from(Controller::AngelViola).label(), "angel-viola");
/// let tuned = StudyController::new("tracking-tuned", Controller::RobustPid);
/// assert_eq!(tuned.label(), "tracking-tuned");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StudyController {
    label: String,
    controller: JointController,
}

impl StudyController {
    /// `controller` (a [`Controller`] or any [`JointController`]) labelled `label`.
    #[must_use]
    pub fn new(label: impl Into<String>, controller: impl Into<JointController>) -> Self {
        Self {
            label: label.into(),
            controller: controller.into(),
        }
    }

    /// The label.
    #[must_use]
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The controller.
    #[must_use]
    pub fn controller(&self) -> &JointController {
        &self.controller
    }
}

impl From<JointController> for StudyController {
    fn from(controller: JointController) -> Self {
        Self::new(controller.name(), controller)
    }
}

impl From<Controller> for StudyController {
    fn from(controller: Controller) -> Self {
        Self::new(controller.name(), controller)
    }
}

/// How one run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum RunOutcome {
    /// The run reached the end of the trajectory.
    Completed(RunMetrics),
    /// The state left its bounds, became non-finite or reached a configuration without forward
    /// kinematics.
    Diverged {
        /// Simulated time (s).
        time: f64,
    },
    /// A joint left the geometry's limits.
    JointLimit {
        /// Simulated time (s).
        time: f64,
        /// The joint, numbered from 1.
        joint: usize,
    },
    /// Another failure (a controller step, a bad setting), with its message.
    Failed {
        /// What failed.
        message: String,
    },
}

impl From<Result<crate::simulation::SimulationResult, Error>> for RunOutcome {
    fn from(result: Result<crate::simulation::SimulationResult, Error>) -> Self {
        match result {
            Ok(run) => Self::Completed(RunMetrics::from(&run.metrics)),
            Err(Error::Simulation(
                SimError::Diverged { time, .. } | SimError::InvalidState { time, .. },
            )) => Self::Diverged { time },
            Err(Error::Simulation(SimError::JointLimit { time, joint, .. })) => {
                Self::JointLimit { time, joint }
            }
            Err(e) => Self::Failed {
                message: e.to_string(),
            },
        }
    }
}

/// The tracking errors of a completed run (as [`TrackingMetrics`], without the sample count).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunMetrics {
    /// RMS position error x, y, z (mm).
    pub rms_position_mm: [f64; 3],
    /// Maximum absolute position error x, y, z (mm).
    pub max_position_mm: [f64; 3],
    /// RMS joint error θ1, θ2, θ3 (deg).
    pub rms_joint_deg: [f64; 3],
    /// Maximum absolute joint error (deg).
    pub max_joint_deg: [f64; 3],
}

impl From<&TrackingMetrics> for RunMetrics {
    fn from(m: &TrackingMetrics) -> Self {
        Self {
            rms_position_mm: m.rms_position_mm,
            max_position_mm: m.max_position_mm,
            rms_joint_deg: m.rms_joint_deg,
            max_joint_deg: m.max_joint_deg,
        }
    }
}

/// One run of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRecord {
    /// The controller's label ([`StudyController::label`]).
    pub controller: String,
    /// The draw's index.
    pub index: u64,
    /// The drawn load mass (kg).
    pub load_mass_kg: f64,
    /// The drawn total play of the gears (deg), if backlash was on.
    pub backlash_deg: Option<f64>,
    /// The run's noise seed.
    pub noise_seed: u64,
    /// How it ended.
    pub outcome: RunOutcome,
}

/// Order statistics of one error over the completed runs. All NaN when no run completed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (the 50th percentile).
    pub median: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 25th percentile (first quartile).
    pub p25: f64,
    /// 75th percentile (third quartile).
    pub p75: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value: the worst case.
    pub worst: f64,
}

impl Stats {
    /// The statistics of `values` (any order).
    ///
    /// ```
    /// use delta_pid::robustness::Stats;
    /// let s = Stats::of(&[3.0, 1.0, 2.0, 4.0, 5.0]);
    /// assert_eq!((s.mean, s.median, s.worst), (3.0, 3.0, 5.0));
    /// assert!((s.p5 - 1.2).abs() < 1e-12 && (s.p95 - 4.8).abs() < 1e-12);
    /// assert_eq!((s.p25, s.p75), (2.0, 4.0));
    /// assert!(Stats::of(&[]).mean.is_nan());
    /// ```
    #[must_use]
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self {
                mean: f64::NAN,
                median: f64::NAN,
                p5: f64::NAN,
                p25: f64::NAN,
                p75: f64::NAN,
                p95: f64::NAN,
                worst: f64::NAN,
            };
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        // Hyndman & Fan definition 7: h = (n − 1)p, linear between the neighbours.
        let quantile = |p: f64| {
            let h = (n - 1) as f64 * p;
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        };
        Self {
            mean: sorted.iter().sum::<f64>() / n as f64,
            median: quantile(0.5),
            p5: quantile(0.05),
            p25: quantile(0.25),
            p75: quantile(0.75),
            p95: quantile(0.95),
            worst: sorted[n - 1],
        }
    }
}

/// The summary of one controller's runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerSummary {
    /// The controller's label ([`StudyController::label`]).
    pub controller: String,
    /// Runs that reached the end.
    pub completed: usize,
    /// Runs that diverged (or reached a state without forward kinematics).
    pub diverged: usize,
    /// Runs stopped at a joint limit.
    pub joint_limit: usize,
    /// Runs that failed otherwise.
    pub failed: usize,
    /// RMS position error per axis x, y, z (mm), over the completed runs.
    pub rms_position_mm: [Stats; 3],
    /// Maximum position error per axis (mm).
    pub max_position_mm: [Stats; 3],
    /// RMS joint error per joint (deg).
    pub rms_joint_deg: [Stats; 3],
    /// Maximum joint error per joint (deg).
    pub max_joint_deg: [Stats; 3],
}

impl ControllerSummary {
    /// The summary of `runs` (all of one controller).
    #[must_use]
    pub fn of(controller: &str, runs: &[RunRecord]) -> Self {
        let completed: Vec<&RunMetrics> = runs
            .iter()
            .filter_map(|r| match &r.outcome {
                RunOutcome::Completed(m) => Some(m),
                _ => None,
            })
            .collect();
        let count = |f: fn(&RunOutcome) -> bool| runs.iter().filter(|r| f(&r.outcome)).count();
        let stats = |pick: fn(&RunMetrics) -> [f64; 3]| {
            core::array::from_fn(|i| {
                let v: Vec<f64> = completed.iter().map(|m| pick(m)[i]).collect();
                Stats::of(&v)
            })
        };
        Self {
            controller: controller.to_owned(),
            completed: completed.len(),
            diverged: count(|o| matches!(o, RunOutcome::Diverged { .. })),
            joint_limit: count(|o| matches!(o, RunOutcome::JointLimit { .. })),
            failed: count(|o| matches!(o, RunOutcome::Failed { .. })),
            rms_position_mm: stats(|m| m.rms_position_mm),
            max_position_mm: stats(|m| m.max_position_mm),
            rms_joint_deg: stats(|m| m.rms_joint_deg),
            max_joint_deg: stats(|m| m.max_joint_deg),
        }
    }
}

/// The result of [`MonteCarlo::run`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Study {
    /// Runs per controller.
    pub runs_per_controller: u64,
    /// The study's seed.
    pub seed: u64,
    /// The uncertainty set.
    pub uncertainty: Uncertainty,
    /// Every run, controller by controller, each in draw order.
    pub runs: Vec<RunRecord>,
    /// One summary per controller, in the order given.
    pub summaries: Vec<ControllerSummary>,
}
