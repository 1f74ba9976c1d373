//! The paper end to end as one computation: the tuning study, the frequency-domain checks and the
//! tracking scenarios, returned as one typed [`Reproduction`] — no files, no plotting.
//!
//! What [`ReproductionPlan::run`] computes (every setting in the plan, [`ReproductionPlan::paper`]
//! being the paper's):
//! 1. **Frequency domain** (Figs. 6–8): specs (a)–(e) of Eq. 32 (standard form, Tf from eq. 23,
//!    PAPER-NOTES point 8), of the baseline of \[2\] (parallel form, point 9), of the best known
//!    solution of eq. 29 ([`BEST_KNOWN`], point 14) and of the gains tuned in step 2, each with
//!    the general analysis of `freqspec` ([`analyse`]).
//! 2. **Tuning study** (Fig. 5): PSO, DE and PSO-DE at the configured budget (Table II: NP = 50,
//!    50 generations) over seeds `0..seeds`; success = feasible and within 1 % of the best known
//!    cost ([`success_study`]). The lowest-cost PSO-DE run gives the *tuned* gains. Beyond the
//!    paper, jDE, L-SHADE, CMA-ES and Nelder–Mead on the same problem and seeds at the same
//!    evaluation budget ([`BeyondPaperRow`]).
//! 3. **Tracking** (Tables IV and VI, Figs. 9–14): the nominal and robustness scenarios for the
//!    robust PID, the baseline of \[2\] and the tuned gains, with the time series.
//!
//! [`Reproduction`] holds every number the application's report prints, and serializes (serde)
//! to the layout of `results.json`; the series the figures need are in it too
//! ([`TrackingRun::series`], [`StudyOutcome`]'s convergence) or computed from it
//! ([`FrequencyCheck::response`]).
//!
//! ```
//! use delta_pid::reproduction::{ControllerKey, ReproductionPlan};
//! use delta_pid::simulation::ScenarioKind;
//!
//! let plan = ReproductionPlan::paper().with_seeds(2)?;
//! let r = plan.run(&mut |_stage| {})?;
//! assert!(r.frequency.robust_pid.report.feasible());
//! assert!(!r.frequency.angel_viola.report.feasible());
//! // Fig. 5 beyond the paper: jDE, L-SHADE, CMA-ES, Nelder–Mead at the paper's 2 550 evaluations.
//! let beyond = &r.tuning.beyond_the_paper;
//! assert_eq!(beyond.iter().map(|b| b.algorithm.key()).collect::<Vec<_>>(), ["jde", "lshade", "cmaes", "nelder-mead"]);
//! assert!(beyond.iter().all(|b| b.budget == 2550 && b.runs == 2 && b.median_evaluations < 2650.0));
//! let run = r.tracking_run(ScenarioKind::Nominal, ControllerKey::RobustPid).unwrap();
//! assert!(run.metrics.rms_position_mm[0] < 1.0);
//! # Ok::<(), delta_pid::Error>(())
//! ```

pub mod beyond_pid;
mod robustness;
mod serialize;
pub mod tracking;

pub use robustness::{
    BeyondThePaper, DEFAULT_MONTE_CARLO_RUNS, DEFAULT_MONTE_CARLO_SEED, RobustnessPlan,
    TABLE_VII_EMULATION, TABLE_VII_LOAD_100G, TABLE_VII_LOAD_300G, TableViiRow,
};

use crate::Error;
use crate::controllers::{
    ANGEL_VIOLA_2018_PRINTED, ParallelPid, ROBUST_PID_EQ32, StandardPid, angel_viola_2018,
};
use crate::freqspec::{DoubleIntegrator, LoopPoint, LoopSpec, Series as Loop, SpecReport};
use crate::simulation::{
    Controller, PublishedRms, Scenario, ScenarioKind, TimeSeries, TrackingMetrics, published_rms,
};
use crate::swarm_opt::{AnyAlgorithm, Jde, Runner};
use crate::tuning::{
    BEST_KNOWN, Quartiles, SUCCESS_TOLERANCE, StudyOutcome, TuningConfig, TuningReport, analyse,
    success_study,
};

/// The paper, as `results.json` cites it.
pub const PAPER_CITATION: &str =
    "Pak, Kong & Ri, Robotica 41, 1159-1178 (2023), doi:10.1017/S0263574722001606";

/// The paper's printed frequency-domain values of Eq. 32 (Figs. 6–8).
pub const PAPER_EQ32_FREQUENCY: PaperFrequencyValues = PaperFrequencyValues {
    phase_margin_deg: 54.9,
    gain_crossover_rad_s: 76.6,
    t_at_wt_db: -17.1,
    s_at_ws_db: -25.6,
};

/// Frequency-domain values as the paper prints them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PaperFrequencyValues {
    /// Phase margin (Fig. 6), degrees.
    pub phase_margin_deg: f64,
    /// Gain crossover (Fig. 6), rad/s.
    pub gain_crossover_rad_s: f64,
    /// |T(jωt)| (Fig. 7), dB.
    pub t_at_wt_db: f64,
    /// |S(jωs)| (Fig. 8), dB.
    pub s_at_ws_db: f64,
}

/// A stage of [`ReproductionPlan::run`], reported to the progress callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Frequency-domain checks of the fixed controllers.
    Frequency,
    /// The tuning study (all algorithms, all seeds).
    Tuning,
    /// One tracking simulation (`done` of `total`).
    Tracking {
        /// Simulations finished.
        done: usize,
        /// Simulations in all.
        total: usize,
    },
}

/// The controllers of the comparison, each with its `results.json` key and its label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ControllerKey {
    /// The robust PID of Eq. 32.
    RobustPid,
    /// The method of \[2\] (Angel & Viola 2018).
    AngelViola,
    /// The best known solution of eq. 29 ([`BEST_KNOWN`]).
    BestKnown,
    /// The gains tuned in this run (best PSO-DE seed).
    Tuned,
}

impl ControllerKey {
    /// The key in `results.json` and in file names: `robust_pid`, `angel_viola`, `best_known`,
    /// `tuned`.
    ///
    /// ```
    /// use delta_pid::reproduction::ControllerKey;
    /// assert_eq!(ControllerKey::AngelViola.key(), "angel_viola");
    /// assert_eq!(ControllerKey::AngelViola.label(), "method of [2]");
    /// ```
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::RobustPid => "robust_pid",
            Self::AngelViola => "angel_viola",
            Self::BestKnown => "best_known",
            Self::Tuned => "tuned",
        }
    }

    /// The label in tables and legends.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::RobustPid => "robust PID (Eq. 32)",
            Self::AngelViola => "method of [2]",
            Self::BestKnown => "best known (eq. 29)",
            Self::Tuned => "tuned here (PSO-DE)",
        }
    }
}

/// A controller of the frequency-domain checks, C(s) in either form, on the joint 1/s².
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum LoopController {
    /// Standard form Kp (1 + 1/(Ti s) + Td s)/(Tf s + 1).
    Standard(StandardPid),
    /// Parallel form (Kp + Ki/s + Kd s)/(Tf s + 1).
    Parallel(ParallelPid),
}

/// One point of the loop's frequency response (Figs. 6–8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopResponse {
    /// |L(jω)| (dB).
    pub l_mag_db: f64,
    /// The continuous phase of L(jω) (degrees).
    pub l_phase_deg: f64,
    /// |T(jω)| = |L/(1 + L)| (dB).
    pub t_mag_db: f64,
    /// |S(jω)| = |1/(1 + L)| (dB).
    pub s_mag_db: f64,
}

impl LoopController {
    /// The filter time constant Tf (s).
    #[must_use]
    pub fn tf(&self) -> f64 {
        match self {
            Self::Standard(g) => g.tf(),
            Self::Parallel(c) => c.tf(),
        }
    }

    /// L, T and S of C(s)·1/s² at `omega` (rad/s), from `freqspec`'s [`LoopPoint`].
    ///
    /// ```
    /// use delta_pid::controllers::ROBUST_PID_EQ32;
    /// use delta_pid::reproduction::LoopController;
    /// // Fig. 7: |T(j350)| of Eq. 32 is -17.1 dB.
    /// let p = LoopController::Standard(ROBUST_PID_EQ32).response(350.0)?;
    /// assert!((p.t_mag_db + 17.1).abs() < 0.05);
    /// assert!(p.s_mag_db > p.t_mag_db);
    /// # Ok::<(), delta_pid::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Spec`] for a frequency `freqspec` refuses (not finite and positive).
    pub fn response(&self, omega: f64) -> Result<LoopResponse, Error> {
        let p = match self {
            Self::Standard(g) => LoopPoint::at(&Loop::new(*g, DoubleIntegrator), omega)?,
            Self::Parallel(c) => LoopPoint::at(&Loop::new(*c, DoubleIntegrator), omega)?,
        };
        Ok(LoopResponse {
            l_mag_db: p.magnitude_db(),
            l_phase_deg: p.phase_deg(),
            t_mag_db: p.complementary_sensitivity_db(),
            s_mag_db: p.sensitivity_db(),
        })
    }
}

/// Specs (a)–(e) of one controller (one entry of `results.json`'s `frequency`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyCheck {
    /// Which controller.
    pub key: ControllerKey,
    /// Its gains.
    pub controller: LoopController,
    /// The general analysis of its loop.
    pub report: SpecReport,
}

impl FrequencyCheck {
    /// L, T and S of this controller's loop at `omega` (rad/s) (see [`LoopController::response`]).
    ///
    /// # Errors
    /// As [`LoopController::response`].
    pub fn response(&self, omega: f64) -> Result<LoopResponse, Error> {
        self.controller.response(omega)
    }
}

/// The four frequency-domain checks (Figs. 6–8), and \[2\] with its printed Tf.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyChecks {
    /// Eq. 32.
    pub robust_pid: FrequencyCheck,
    /// The baseline of \[2\] with the unrounded Tf = (Kd/Kp)/10 used in the simulations.
    pub angel_viola: FrequencyCheck,
    /// The best known solution of eq. 29.
    pub best_known: FrequencyCheck,
    /// The gains tuned in this run.
    pub tuned: FrequencyCheck,
    /// \[2\] with the printed Tf = 0.0069 ([`ANGEL_VIOLA_2018_PRINTED`]; not in `results.json`).
    pub angel_viola_printed: FrequencyCheck,
}

impl FrequencyChecks {
    /// The four checks in the order of the figures and of `results.json`: Eq. 32, \[2\], best
    /// known, tuned.
    #[must_use]
    pub fn all(&self) -> [&FrequencyCheck; 4] {
        [
            &self.robust_pid,
            &self.angel_viola,
            &self.best_known,
            &self.tuned,
        ]
    }
}

/// The tuning study of Fig. 5 and what the reproduction takes from it.
#[derive(Debug, Clone, PartialEq)]
pub struct TuningStudy {
    /// Every run of every algorithm.
    pub study: StudyOutcome,
    /// The lowest feasible cost any run reached (+∞ if none was feasible).
    pub lowest_cost_found: f64,
    /// The lowest-cost feasible PSO-DE run (or, if none, of any algorithm).
    pub tuned_gains: StandardPid,
    /// Beyond the paper: the other algorithms of `swarm-opt` on the same problem and seeds at the
    /// study's evaluation budget ([`ReproductionPlan::with_beyond_the_paper`]); not part of
    /// [`TuningStudy::lowest_cost_found`] nor of the tuned gains.
    pub beyond_the_paper: Vec<BeyondPaperRow>,
}

/// One row of the Fig. 5 table beyond the paper: an algorithm run from seeds `0..seeds` on the
/// study's problem with an evaluation budget equal to the paper's, NP × (generations + 1) of
/// the study's first algorithm (2 550 for Table II), checked between generations (a run may
/// overshoot by less than one generation; an algorithm may stop earlier on its own criterion).
/// Success as in the study: feasible and within [`SUCCESS_TOLERANCE`] of the best known cost.
#[derive(Debug, Clone, PartialEq)]
pub struct BeyondPaperRow {
    /// The algorithm, with its settings.
    pub algorithm: AnyAlgorithm,
    /// The evaluation budget each run had.
    pub budget: usize,
    /// Number of runs (seeds).
    pub runs: usize,
    /// Number of successful runs.
    pub successes: usize,
    /// Fraction of runs returning a feasible controller.
    pub feasible_rate: f64,
    /// Quartiles of the final cost (+∞ for an infeasible run).
    pub cost: Quartiles,
    /// Median evaluations per run.
    pub median_evaluations: f64,
}

/// The default algorithms beyond the paper in the Fig. 5 table, each with its crate defaults
/// except jDE's population (50, the study's NP, instead of Brest et al.'s 100, which leaves
/// only 25 generations at this budget): jDE, L-SHADE (18·D → 4 over the budget), CMA-ES (IPOP)
/// and the restarted Nelder–Mead simplex.
#[must_use]
pub fn beyond_the_paper_algorithms() -> Vec<AnyAlgorithm> {
    // 50 ≥ jDE's minimum of 4, so the default is never taken.
    let jde: Jde = Jde::default().with_population(50).unwrap_or_default();
    let mut algorithms = vec![AnyAlgorithm::from(jde)];
    algorithms.extend(
        ["lshade", "cmaes", "nelder-mead"]
            .iter()
            .filter_map(|k| k.parse::<AnyAlgorithm>().ok()),
    );
    algorithms
}

/// The paper's row for a tracking run and the ratios ours/paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperComparison {
    /// The row the paper printed (Table IV or VI).
    pub published: PublishedRms,
    /// Our RMS position error over the paper's, per axis.
    pub rms_position_ratio: [f64; 3],
    /// Our RMS joint error over the paper's, per joint.
    pub rms_joint_ratio: [f64; 3],
}

impl PaperComparison {
    /// The comparison of `ours` with `published`.
    ///
    /// ```
    /// use delta_pid::reproduction::PaperComparison;
    /// use delta_pid::simulation::{TABLE_IV_ROBUST_PID, TrackingMetrics};
    /// let ours = TrackingMetrics {
    ///     rms_position_mm: [1.078, 0.423, 0.185],
    ///     rms_joint_deg: [0.095, 0.180, 0.092],
    ///     max_position_mm: [2.0; 3],
    ///     max_joint_deg: [0.3; 3],
    ///     samples: 12_001,
    /// };
    /// let c = PaperComparison::new(&ours, TABLE_IV_ROBUST_PID);
    /// assert!((c.rms_position_ratio[0] - 2.0).abs() < 1e-12);
    /// assert!((c.rms_joint_ratio[1] - 2.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn new(ours: &TrackingMetrics, published: PublishedRms) -> Self {
        Self {
            published,
            rms_position_ratio: ratios(&ours.rms_position_mm, &published.rms_position_mm),
            rms_joint_ratio: ratios(&ours.rms_joint_deg, &published.rms_joint_deg),
        }
    }
}

/// One tracking simulation of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingRun {
    /// The scenario (nominal or robustness).
    pub scenario: ScenarioKind,
    /// The controller.
    pub controller: ControllerKey,
    /// RMS and maximum errors.
    pub metrics: TrackingMetrics,
    /// The time series (Figs. 9–14 and the tracking CSVs).
    pub series: Option<TimeSeries>,
    /// The paper's row, when it printed one and the plan compares with the paper.
    pub paper: Option<PaperComparison>,
}

/// Everything the reproduction computed: the content of `results.json`, `report.md`, the figures
/// and the CSV series.
#[derive(Debug, Clone, PartialEq)]
pub struct Reproduction {
    /// Tuning seeds per algorithm.
    pub seeds: u64,
    /// The specs (a)–(e) every check used.
    pub spec: LoopSpec,
    /// Figs. 6–8.
    pub frequency: FrequencyChecks,
    /// Fig. 5.
    pub tuning: TuningStudy,
    /// Tables IV and VI, Figs. 9–14: scenarios × controllers, nominal first.
    pub tracking: Vec<TrackingRun>,
    /// Whether the robot, simulation and robustness settings are the paper's, so that its tables
    /// are comparable (else no [`TrackingRun::paper`] is filled).
    pub compared_with_paper: bool,
}

impl Reproduction {
    /// The run of one scenario and controller.
    #[must_use]
    pub fn tracking_run(&self, scenario: ScenarioKind, key: ControllerKey) -> Option<&TrackingRun> {
        self.tracking
            .iter()
            .find(|r| r.scenario == scenario && r.controller == key)
    }

    /// The paper's claim for one scenario: the RMS ratios \[2\] / robust PID (position, joints)
    /// of our runs, and of the paper's rows when compared.
    #[must_use]
    pub fn baseline_over_robust(&self, scenario: ScenarioKind) -> Option<BaselineRatios> {
        let robust = self.tracking_run(scenario, ControllerKey::RobustPid)?;
        let base = self.tracking_run(scenario, ControllerKey::AngelViola)?;
        let ours = (
            ratios(
                &base.metrics.rms_position_mm,
                &robust.metrics.rms_position_mm,
            ),
            ratios(&base.metrics.rms_joint_deg, &robust.metrics.rms_joint_deg),
        );
        let paper = match (robust.paper, base.paper) {
            (Some(r), Some(b)) => Some((
                ratios(&b.published.rms_position_mm, &r.published.rms_position_mm),
                ratios(&b.published.rms_joint_deg, &r.published.rms_joint_deg),
            )),
            _ => None,
        };
        Some(BaselineRatios { ours, paper })
    }
}

/// RMS ratios \[2\] / robust PID (the paper's claim), as (position x, y, z; joints 1, 2, 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaselineRatios {
    /// Of our runs.
    pub ours: ([f64; 3], [f64; 3]),
    /// Of the paper's rows, when compared.
    pub paper: Option<([f64; 3], [f64; 3])>,
}

/// Componentwise a / b.
///
/// ```
/// assert_eq!(delta_pid::reproduction::ratios(&[2.0, 3.0, 4.0], &[1.0, 2.0, 8.0]), [2.0, 1.5, 0.5]);
/// ```
#[must_use]
pub fn ratios(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] / b[0], a[1] / b[1], a[2] / b[2]]
}

/// What to run: the tuning settings (with the spec), the two tracking scenarios and the size of
/// the seed study.
#[derive(Debug, Clone, PartialEq)]
pub struct ReproductionPlan {
    tuning: TuningConfig,
    algorithms: Vec<AnyAlgorithm>,
    beyond_the_paper: Vec<AnyAlgorithm>,
    nominal: Scenario,
    robustness: Scenario,
    seeds: u64,
    compare_with_paper: bool,
}

impl ReproductionPlan {
    /// The paper: Table II tuning over seeds 0..20, Tables IV and VI scenarios.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            tuning: TuningConfig::paper(),
            algorithms: AnyAlgorithm::PAPER.to_vec(),
            beyond_the_paper: beyond_the_paper_algorithms(),
            nominal: Scenario::nominal(),
            robustness: Scenario::robustness(),
            seeds: 20,
            compare_with_paper: true,
        }
    }

    /// The tuning settings and specs (a)–(e) of the study and of every frequency check.
    #[must_use]
    pub fn with_tuning(mut self, tuning: TuningConfig) -> Self {
        self.tuning = tuning;
        self
    }

    /// The algorithms of the study (Fig. 5), each with its settings; default
    /// [`AnyAlgorithm::PAPER`] (PSO-DE, PSO, DE with Table II's). The tuned gains come from the
    /// first PSO-DE among them, or else from the first algorithm with a feasible run.
    #[must_use]
    pub fn with_algorithms(mut self, algorithms: impl IntoIterator<Item = AnyAlgorithm>) -> Self {
        self.algorithms = algorithms.into_iter().collect();
        self
    }

    /// The algorithms beyond the paper added to the Fig. 5 table ([`BeyondPaperRow`]); default
    /// [`beyond_the_paper_algorithms`], none with an empty list. L-SHADE's population reduction
    /// is set to the study's budget.
    #[must_use]
    pub fn with_beyond_the_paper(
        mut self,
        algorithms: impl IntoIterator<Item = AnyAlgorithm>,
    ) -> Self {
        self.beyond_the_paper = algorithms.into_iter().collect();
        self
    }

    /// The tracking scenarios: `nominal` for Table IV, `robustness` for Table VI.
    #[must_use]
    pub fn with_scenarios(mut self, nominal: Scenario, robustness: Scenario) -> Self {
        self.nominal = nominal;
        self.robustness = robustness;
        self
    }

    /// Seeds `0..seeds` of the tuning study.
    ///
    /// ```
    /// use delta_pid::reproduction::ReproductionPlan;
    /// assert_eq!(ReproductionPlan::paper().seeds(), 20);
    /// assert_eq!(ReproductionPlan::paper().with_seeds(3)?.seeds(), 3);
    /// assert!(ReproductionPlan::paper().with_seeds(0).is_err());
    /// # Ok::<(), delta_pid::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for 0.
    pub fn with_seeds(mut self, seeds: u64) -> Result<Self, Error> {
        if seeds == 0 {
            return Err(Error::InvalidParameter {
                name: "seeds",
                value: 0.0,
                reason: "the tuning study needs at least one seed",
            });
        }
        self.seeds = seeds;
        Ok(self)
    }

    /// Whether the paper's tables are set beside the tracking runs (only meaningful for the
    /// paper's robot and scenarios).
    #[must_use]
    pub fn compare_with_paper(mut self, compare: bool) -> Self {
        self.compare_with_paper = compare;
        self
    }

    /// The seeds of the study.
    #[must_use]
    pub fn seeds(&self) -> u64 {
        self.seeds
    }

    /// Runs the frequency checks, the tuning study and the six tracking simulations; `progress`
    /// is called at the start of each stage.
    ///
    /// # Errors
    /// Any pipeline error ([`Error`]); [`Error::InvalidParameter`] named `seeds` if no tuning
    /// run found a feasible controller.
    pub fn run(&self, progress: &mut dyn FnMut(Stage)) -> Result<Reproduction, Error> {
        let spec = *self.tuning.loop_spec();
        let seeds = self.seeds;

        // 1. Frequency domain of the fixed controllers.
        progress(Stage::Frequency);
        let check = |key, controller: LoopController| -> Result<FrequencyCheck, Error> {
            let report = match controller {
                LoopController::Standard(g) => analyse(&g, &spec)?,
                LoopController::Parallel(c) => spec.evaluate(&Loop::new(c, DoubleIntegrator))?,
            };
            Ok(FrequencyCheck {
                key,
                controller,
                report,
            })
        };
        let robust_pid = check(
            ControllerKey::RobustPid,
            LoopController::Standard(ROBUST_PID_EQ32),
        )?;
        let best_known = check(
            ControllerKey::BestKnown,
            LoopController::Standard(BEST_KNOWN),
        )?;
        let angel_viola = check(
            ControllerKey::AngelViola,
            LoopController::Parallel(angel_viola_2018()),
        )?;
        // The same gains with the printed, rounded Tf = 0.0069 (PAPER-NOTES check values use it).
        let angel_viola_printed = check(
            ControllerKey::AngelViola,
            LoopController::Parallel(ANGEL_VIOLA_2018_PRINTED),
        )?;

        // 2. Tuning study.
        progress(Stage::Tuning);
        let seed_list: Vec<u64> = (0..seeds).collect();
        let study = success_study(
            &self.tuning,
            &self.algorithms,
            &seed_list,
            best_known.report.cost,
        )?;
        let tuned_gains = best_run(&study, &AnyAlgorithm::PAPER[0])
            .or_else(|| {
                study
                    .algorithms
                    .iter()
                    .find_map(|a| best_run(&study, &a.algorithm))
            })
            .ok_or(Error::InvalidParameter {
                name: "seeds",
                value: seeds as f64,
                reason: "no tuning run found a feasible controller",
            })?;
        let tuned = check(ControllerKey::Tuned, LoopController::Standard(tuned_gains))?;
        let lowest_cost_found = study
            .algorithms
            .iter()
            .flat_map(|a| a.runs.iter())
            .filter(|r| r.feasible)
            .map(|r| r.cost)
            .fold(f64::INFINITY, f64::min);

        // 2b. Beyond the paper: the same problem and seeds at the study's evaluation budget.
        let budget = study.population().max(1) * (self.tuning.generation_budget() + 1);
        let threshold = best_known.report.cost * (1.0 + SUCCESS_TOLERANCE);
        let problem = self.tuning.problem();
        let mut beyond_the_paper = Vec::with_capacity(self.beyond_the_paper.len());
        for &algorithm in &self.beyond_the_paper {
            let algorithm = match algorithm {
                AnyAlgorithm::Lshade(l) => l.with_max_evaluations(budget)?.into(),
                other => other,
            };
            let (mut costs, mut evaluations) = (Vec::new(), Vec::new());
            let (mut successes, mut feasible) = (0, 0);
            for seed in 0..seeds {
                let report = Runner::new(&problem, algorithm)
                    .seed(seed)
                    .unlimited_generations()
                    .max_evaluations(budget)
                    .run()?;
                let analysis = analyse(&problem.decode(&report.x)?, &spec)?;
                let ok = report.feasible && analysis.feasible();
                let cost = if ok { analysis.cost() } else { f64::INFINITY };
                feasible += usize::from(ok);
                successes += usize::from(ok && cost <= threshold);
                costs.push(cost);
                evaluations.push(report.evaluations as f64);
            }
            beyond_the_paper.push(BeyondPaperRow {
                algorithm,
                budget,
                runs: costs.len(),
                successes,
                feasible_rate: feasible as f64 / costs.len().max(1) as f64,
                cost: Quartiles::of(&mut costs),
                median_evaluations: Quartiles::of(&mut evaluations).median,
            });
        }

        // 3. Tracking.
        let contenders = [
            (ControllerKey::RobustPid, Controller::RobustPid),
            (ControllerKey::AngelViola, Controller::AngelViola),
            (ControllerKey::Tuned, Controller::Standard(tuned_gains)),
        ];
        let scenarios = [
            (ScenarioKind::Nominal, &self.nominal),
            (ScenarioKind::Robustness, &self.robustness),
        ];
        let total = scenarios.len() * contenders.len();
        let mut tracking = Vec::with_capacity(total);
        for (kind, scenario) in scenarios {
            let scenario = scenario.clone().with_series(true);
            for (key, controller) in &contenders {
                progress(Stage::Tracking {
                    done: tracking.len(),
                    total,
                });
                let result = scenario.run(controller)?;
                let paper = published_rms(kind, controller)
                    .filter(|_| self.compare_with_paper)
                    .map(|p| PaperComparison::new(&result.metrics, p));
                tracking.push(TrackingRun {
                    scenario: kind,
                    controller: *key,
                    metrics: result.metrics,
                    series: result.series,
                    paper,
                });
            }
        }

        Ok(Reproduction {
            seeds,
            spec,
            frequency: FrequencyChecks {
                robust_pid,
                angel_viola,
                best_known,
                tuned,
                angel_viola_printed,
            },
            tuning: TuningStudy {
                study,
                lowest_cost_found,
                tuned_gains,
                beyond_the_paper,
            },
            tracking,
            compared_with_paper: self.compare_with_paper,
        })
    }
}

fn best_run(study: &StudyOutcome, kind: &AnyAlgorithm) -> Option<StandardPid> {
    study
        .algorithm(kind)?
        .runs
        .iter()
        .filter(|r| r.feasible)
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .map(|r| r.gains)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bode_points_of_eq32_match_the_spec_report() {
        let l = LoopController::Standard(ROBUST_PID_EQ32);
        let r = analyse(&ROBUST_PID_EQ32, &LoopSpec::paper()).unwrap();
        let v = l.response(r.gain_crossover).unwrap();
        approx::assert_abs_diff_eq!(v.l_mag_db, 0.0, epsilon = 1e-6); // |L| = 0 dB at ωcg
        approx::assert_abs_diff_eq!(v.l_phase_deg + 180.0, r.phase_margin_deg, epsilon = 1e-6);
        let t = l.response(350.0).unwrap();
        approx::assert_abs_diff_eq!(t.t_mag_db, r.t_at_wt_db, epsilon = 1e-9);
        let s = l.response(10.0).unwrap();
        approx::assert_abs_diff_eq!(s.s_mag_db, r.s_at_ws_db, epsilon = 1e-9);
    }

    #[test]
    fn zero_seeds_are_refused() {
        let err = ReproductionPlan::paper().with_seeds(0).unwrap_err();
        assert!(matches!(err, Error::InvalidParameter { name: "seeds", .. }));
    }
}
