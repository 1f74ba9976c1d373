//! Beyond the paper: tuning for tracking (issue 9). The paper tunes eq. 29 (the flat-phase cost
//! J of eq. 24 under specs (a)–(e)) and then simulates (section 4.2); here the same specs
//! constrain a search for the controller that *tracks* best (the [`Tracking`] objective: RMS
//! Cartesian error of the Table III trajectory through the nonlinear robot), and NSGA-II draws
//! the trade-off between the two costs ([`pareto_front`]).
//!
//! [`TrackingStudyPlan::run`] computes, with no I/O:
//! 1. the tracking-tuned controller ([`tune_best_of`] of the nominal [`Tracking`] objective,
//!    PSO-DE with Table II's settings on the log scale, best of 4 seeded runs);
//! 2. the Pareto front of (J, nominal RMS) under (a)–(e) ([`pareto_front`], NSGA-II);
//! 3. for Eq. 32, the method of \[2\], the eq.-29 optimum ([`BEST_KNOWN`]) and the tracking-tuned
//!    controller: gains, every spec, J, and the full nonlinear simulation in the nominal (Table
//!    IV), robustness (Table VI) and 0.3 kg load scenarios, with the time series of the first two
//!    (for the error plots of Figs. 11–14).
//!
//! Every RMS value here comes from the full nonlinear simulation (the search's surrogate only
//! ranks candidates; see [`Tracking`]).

use crate::Error;
use crate::controllers::{ROBUST_PID_EQ32, StandardPid, angel_viola_2018};
use crate::freqspec::{LoopSpec, SpecReport};
use crate::simulation::{Scenario, TimeSeries, TrackingMetrics};
use crate::swarm_opt::indicators::hypervolume;
use crate::swarm_opt::{AnyAlgorithm, FrontRecord, MultiRunner, Nsga2, PsoDe};
use crate::tuning::{
    Aggregate, BEST_KNOWN, Eq23Pid, GainBounds, SearchScale, Tracking, TrackingPareto,
    TrackingReport, TuningOutcome, TuningProblem, analyse, rms_position, tune_best_of,
};

/// The load mass of the study's load scenario (kg): the heavier load of the paper's
/// experiments (Table VII).
pub const STUDY_LOAD_KG: f64 = 0.3;

/// One point of a [`ParetoFront`], re-simulated in full.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ParetoPoint {
    /// The controller (standard form, Tf from eq. 23).
    pub gains: StandardPid,
    /// J of eq. 24.
    pub cost: f64,
    /// The tracking objective (aggregated RMS over the scenarios, mm), full simulation.
    pub rms_mm: f64,
    /// RMS x, y, z (mm) per scenario, in the objective's order, full simulation.
    pub rms_position_mm: Vec<[f64; 3]>,
    /// Whether specs (a)–(e) hold.
    pub feasible: bool,
}

/// The front of (J, tracking RMS) under specs (a)–(e) found by NSGA-II.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ParetoFront {
    /// The scenarios' labels (the order of [`ParetoPoint::rms_position_mm`]).
    pub scenarios: Vec<String>,
    /// The front, by increasing J, each point once.
    pub points: Vec<ParetoPoint>,
    /// The hypervolume of the feasible points' (J, RMS) from the full simulation, w.r.t.
    /// [`ParetoFront::reference_point`].
    pub hypervolume: f64,
    /// The reference point (J, RMS mm).
    pub reference_point: [f64; 2],
    /// NSGA-II's population.
    pub population: usize,
    /// Evaluations used by the search.
    pub evaluations: usize,
    /// Generations completed.
    pub generations: usize,
    /// Per generation: front size, feasible fraction and hypervolume as the search saw it.
    pub history: Vec<FrontRecord>,
}

impl ParetoFront {
    /// The feasible points that beat `gains` in both J and RMS (`rms` its RMS, mm).
    pub fn dominating(&self, cost: f64, rms: f64) -> impl Iterator<Item = &ParetoPoint> {
        self.points
            .iter()
            .filter(move |p| p.feasible && p.cost < cost && p.rms_mm < rms)
    }
}

/// The Pareto design of issue 9: NSGA-II (`nsga2`, from `seed`, `generations` generations) on
/// (J, `tracking`'s cost) over the box `bounds` searched on the log scale, under specs (a)–(e).
/// Each front point is then re-simulated in full ([`TuningObjective::report`]).
///
/// # Errors
/// [`Error::Optimizer`] for a bad NSGA-II setting; a simulation error for a front point that
/// cannot be re-simulated (a feasible front point always can).
///
/// [`TuningObjective::report`]: crate::tuning::TuningObjective::report
pub fn pareto_front(
    tracking: &Tracking,
    bounds: GainBounds,
    nsga2: Nsga2,
    seed: u64,
    generations: usize,
) -> Result<ParetoFront, Error> {
    use crate::tuning::TuningObjective as _;
    let problem = TrackingPareto::new(
        Eq23Pid::new(bounds, SearchScale::Logarithmic),
        tracking.clone(),
    );
    let reference = TrackingPareto::<Eq23Pid>::REFERENCE_POINT;
    let report = MultiRunner::new(&problem, nsga2)
        .seed(seed)
        .max_generations(generations)
        .reference_point(&reference)?
        .run()?;
    let mut points: Vec<ParetoPoint> = Vec::with_capacity(report.front.len());
    for p in &report.front {
        let gains = problem
            .parameterisation()
            .to_gains([p.x[0], p.x[1], p.x[2]]);
        // NSGA-II's front may hold copies of one point: keep one.
        let bits = gains.map(f64::to_bits);
        if points
            .iter()
            .any(|q| q.gains.as_array().map(f64::to_bits) == bits)
        {
            continue;
        }
        let gains = StandardPid::with_eq23_filter(gains[0], gains[1], gains[2])?;
        let feasible = p.violation <= 0.0;
        let (rms_mm, rms_position_mm) = if feasible {
            let r = tracking.report(&gains)?;
            let per = r.scenarios.iter().map(|s| s.rms_position_mm).collect();
            (r.cost, per)
        } else {
            (f64::INFINITY, Vec::new())
        };
        points.push(ParetoPoint {
            gains,
            cost: p.objectives[0],
            rms_mm,
            rms_position_mm,
            feasible,
        });
    }
    points.sort_by(|a, b| {
        a.cost
            .total_cmp(&b.cost)
            .then(a.rms_mm.total_cmp(&b.rms_mm))
    });
    let flat: Vec<f64> = points
        .iter()
        .filter(|p| p.feasible && p.cost.is_finite() && p.rms_mm.is_finite())
        .flat_map(|p| [p.cost, p.rms_mm])
        .collect();
    let hv = if flat.is_empty() {
        0.0
    } else {
        hypervolume(&flat, &reference)?
    };
    Ok(ParetoFront {
        scenarios: tracking.labels().map(str::to_owned).collect(),
        points,
        hypervolume: hv,
        reference_point: reference,
        population: nsga2.population(),
        evaluations: report.evaluations,
        generations: report.generations,
        history: report.history,
    })
}

/// One controller of the study's comparison.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ComparedController {
    /// Key in `results` files: `robust_pid`, `angel_viola`, `best_known`, `tracking_tuned`.
    pub key: &'static str,
    /// Label in tables and legends.
    pub label: &'static str,
    /// The gains in standard form.
    pub gains: StandardPid,
    /// Specs (a)–(e) and J (general analysis).
    pub spec: SpecReport,
    /// Table IV's scenario.
    #[serde(serialize_with = "metrics")]
    pub nominal: TrackingMetrics,
    /// Table VI's scenario.
    #[serde(serialize_with = "metrics")]
    pub robustness: TrackingMetrics,
    /// The nominal scenario with the plant's load mass at [`TrackingStudy::load_kg`].
    #[serde(serialize_with = "metrics")]
    pub load: TrackingMetrics,
}

/// RMS and maximum errors, and the quadratic mean of the RMS, as `results` files carry them.
fn metrics<S: serde::Serializer>(m: &TrackingMetrics, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct as _;
    let mut st = s.serialize_struct("TrackingMetrics", 5)?;
    st.serialize_field("rms_mm", &rms_position(m))?;
    st.serialize_field("rms_position_mm", &m.rms_position_mm)?;
    st.serialize_field("rms_joint_deg", &m.rms_joint_deg)?;
    st.serialize_field("max_position_mm", &m.max_position_mm)?;
    st.serialize_field("max_joint_deg", &m.max_joint_deg)?;
    st.end()
}

impl ComparedController {
    /// The quadratic means of the x, y, z RMS (mm): nominal, robustness, load.
    #[must_use]
    pub fn rms_mm(&self) -> [f64; 3] {
        [
            rms_position(&self.nominal),
            rms_position(&self.robustness),
            rms_position(&self.load),
        ]
    }
}

/// The study's time series: one scenario and controller.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySeries {
    /// `nominal` or `robustness`.
    pub scenario: &'static str,
    /// The controller's [`ComparedController::key`].
    pub key: &'static str,
    /// The controller's label.
    pub label: &'static str,
    /// The series (t, θd, θ, e, τ, Xd, X).
    pub series: TimeSeries,
}

/// What [`TrackingStudyPlan::run`] computed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackingStudy {
    /// The load scenario's plant load mass (kg).
    pub load_kg: f64,
    /// The tracking-tuned run (its report from the full simulation).
    pub tuned: TuningOutcome<StandardPid, TrackingReport>,
    /// Restarts of the tracking-tuned run.
    pub restarts: usize,
    /// Eq. 32, \[2\], the eq.-29 optimum and the tracking-tuned controller.
    pub controllers: Vec<ComparedController>,
    /// The Pareto front of (J, nominal RMS).
    pub pareto: ParetoFront,
    /// Nominal and robustness series of every compared controller.
    #[serde(skip)]
    pub series: Vec<StudySeries>,
}

impl TrackingStudy {
    /// The compared controller with `key`.
    #[must_use]
    pub fn controller(&self, key: &str) -> Option<&ComparedController> {
        self.controllers.iter().find(|c| c.key == key)
    }
}

/// The settings of the study (see the module docs); [`TrackingStudyPlan::paper`] is the default.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingStudyPlan {
    spec: LoopSpec,
    bounds: GainBounds,
    nominal: Scenario,
    robustness: Scenario,
    load: Scenario,
    load_kg: f64,
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
    restarts: usize,
    nsga2: Nsga2,
    pareto_generations: usize,
}

impl TrackingStudyPlan {
    /// Specs (a)–(e), the paper's box and robot, PSO-DE (Table II) for 50 generations × 4
    /// restarts from seed 0, NSGA-II with population 100 for 100 generations from seed 0, load
    /// 0.3 kg.
    ///
    /// # Errors
    /// Never for the paper's values (a `Result` for symmetry with the setters).
    pub fn paper() -> Result<Self, Error> {
        let nominal = Scenario::nominal();
        let load_plant = nominal.model_parameters().with_load_mass(STUDY_LOAD_KG)?;
        Ok(Self {
            spec: LoopSpec::paper(),
            bounds: GainBounds::paper(),
            load: nominal.clone().with_plant_parameters(load_plant),
            nominal,
            robustness: Scenario::robustness(),
            load_kg: STUDY_LOAD_KG,
            algorithm: PsoDe::TABLE_II.into(),
            seed: 0,
            generations: 50,
            restarts: 4,
            nsga2: Nsga2::default().with_population(100)?,
            pareto_generations: 100,
        })
    }

    /// Another specification and box.
    #[must_use]
    pub fn with_spec(mut self, spec: LoopSpec, bounds: GainBounds) -> Self {
        self.spec = spec;
        self.bounds = bounds;
        self
    }

    /// Other scenarios: nominal, robustness, and the load scenario with its plant load mass.
    #[must_use]
    pub fn with_scenarios(
        mut self,
        nominal: Scenario,
        robustness: Scenario,
        load: Scenario,
        load_kg: f64,
    ) -> Self {
        self.nominal = nominal;
        self.robustness = robustness;
        self.load = load;
        self.load_kg = load_kg;
        self
    }

    /// The tracking-tuned run: algorithm, seed, generations, restarts.
    #[must_use]
    pub fn with_tuning(
        mut self,
        algorithm: AnyAlgorithm,
        seed: u64,
        generations: usize,
        restarts: usize,
    ) -> Self {
        self.algorithm = algorithm;
        self.seed = seed;
        self.generations = generations;
        self.restarts = restarts;
        self
    }

    /// The Pareto search: NSGA-II settings and generations (seed: the tuning seed).
    #[must_use]
    pub fn with_pareto(mut self, nsga2: Nsga2, generations: usize) -> Self {
        self.nsga2 = nsga2;
        self.pareto_generations = generations;
        self
    }

    /// Runs the study.
    ///
    /// # Errors
    /// Any pipeline error.
    pub fn run(&self) -> Result<TrackingStudy, Error> {
        let objective = Tracking::with_scenarios(
            self.spec,
            vec![("nominal".to_owned(), self.nominal.clone())],
            Aggregate::Mean,
        )?;
        let problem = TuningProblem::with(
            Eq23Pid::new(self.bounds, SearchScale::Logarithmic),
            objective.clone(),
        );
        let tuned = tune_best_of(
            &problem,
            self.algorithm,
            self.seed,
            self.generations,
            self.restarts,
        )?;
        let pareto = pareto_front(
            &objective,
            self.bounds,
            self.nsga2,
            self.seed,
            self.pareto_generations,
        )?;

        let contenders: [(&'static str, &'static str, StandardPid); 4] = [
            ("robust_pid", "robust PID (Eq. 32)", ROBUST_PID_EQ32),
            (
                "angel_viola",
                "method of [2]",
                angel_viola_2018().to_standard(),
            ),
            ("best_known", "eq.-29 optimum (best known)", BEST_KNOWN),
            ("tracking_tuned", "tuned for tracking", tuned.gains),
        ];
        let nominal = self.nominal.clone().with_series(true);
        let robustness = self.robustness.clone().with_series(true);
        let load = self.load.clone().with_series(false);
        let mut controllers = Vec::with_capacity(contenders.len());
        let mut series = Vec::with_capacity(2 * contenders.len());
        for (key, label, gains) in contenders {
            let controller = gains.into();
            let n = nominal.run(&controller)?;
            let r = robustness.run(&controller)?;
            let l = load.run(&controller)?;
            controllers.push(ComparedController {
                key,
                label,
                gains,
                spec: analyse(&gains, &self.spec)?,
                nominal: n.metrics,
                robustness: r.metrics,
                load: l.metrics,
            });
            for (scenario, run) in [("nominal", n), ("robustness", r)] {
                if let Some(s) = run.series {
                    series.push(StudySeries {
                        scenario,
                        key,
                        label,
                        series: s,
                    });
                }
            }
        }
        Ok(TrackingStudy {
            load_kg: self.load_kg,
            tuned,
            restarts: self.restarts,
            controllers,
            pareto,
            series,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_front_is_re_simulated_and_sorted() {
        let t = Tracking::new(
            LoopSpec::paper(),
            &[crate::tuning::TrackingScenario::Nominal],
            Aggregate::Mean,
        )
        .unwrap();
        let front = pareto_front(
            &t,
            GainBounds::paper(),
            Nsga2::default().with_population(16).unwrap(),
            1,
            5,
        )
        .unwrap();
        assert!(!front.points.is_empty());
        assert!(front.points.windows(2).all(|w| w[0].cost <= w[1].cost));
        for p in front.points.iter().filter(|p| p.feasible) {
            use crate::tuning::TuningObjective as _;
            assert_eq!(
                p.rms_mm.to_bits(),
                t.report(&p.gains).unwrap().cost.to_bits()
            );
        }
        assert_eq!(front.evaluations, 16 * 6);
        for (i, a) in front.points.iter().enumerate() {
            assert!(front.points[..i].iter().all(|b| b.gains != a.gains));
        }
    }
}
