//! Beyond the paper: tuning for tracking (issue 9). The [`Tracking`] objective is the RMS
//! Cartesian tracking error of the closed loop on the Table III trajectory (section 4.2),
//! simulated through the nonlinear robot model (eqs. 14–17) with the discrete computed-torque
//! PID (eqs. 18–23, [`Scenario::run_with`]), over a set of [`TrackingScenario`]s aggregated by
//! [`Aggregate`]. Specs (a)–(e) stay the constraints: they are [`FlatPhase`]'s (constraints
//! (25)–(28), evaluated by it, not here). [`TrackingPareto`] is the two-objective problem
//! (J of eq. 24, tracking RMS) under the same constraints, for NSGA-II.
//!
//! Beyond the PID (issue 12), the same objective takes any [`JointController`]
//! (`TuningObjective<JointController>`): the FOPID (Oustaloup + Tustin) and the linear ADRC
//! (discrete ESO, with or without the reference derivatives), decoded by
//! [`JointFopid`](super::JointFopid) and [`JointAdrc`](super::JointAdrc); their constraints are
//! specs (a)–(e) of their loop with 1/s² (general analysis: Nyquist for the FOPID,
//! Routh–Hurwitz for the ADRC) and the surrogate runs their discrete laws through
//! [`JointLaw`]. The PID's own path (`TuningObjective<StandardPid>`) is unchanged.
//!
//! # The cost
//! For one scenario the error is the quadratic mean of the x, y and z RMS errors (mm),
//! √((e_x² + e_y² + e_z²)/3), over the 12 001 controller ticks of [0, 12] s
//! ([`TrackingMetrics`]); over the scenarios, their mean or the worst.
//!
//! * A candidate that violates a spec is not simulated: Deb's rules and NSGA-II's constrained
//!   domination rank infeasible points by their violation alone, so its tracking cost is +∞.
//! * A simulation that diverges or fails costs +∞ (ranked last among the feasible); the run
//!   goes on.
//!
//! # The surrogate
//! With the exact model, no noise, no disturbance and no feed-forward (the nominal scenario
//! without plant effects), computed torque makes each joint the double integrator θ̈ = u
//! (eqs. 19–20), so each joint's error is the linear loop of the discrete PID and a
//! zero-order-held double integrator driven by the reference θd, and the Cartesian error is
//! J(θd)·e to first order (J = ∂X/∂θ, eq. 15). [`Tracking`] evaluates such a scenario this way
//! during the search ([`Tracking::with_surrogate`]; on by default): the residual is the variation
//! of M(θ), C and N within one 1 ms period and the second-order term of the kinematics. It is
//! trusted while every joint error stays within [`SURROGATE_MAX_ERROR`]; beyond, the objective
//! runs the full simulation. The tests bound its difference from the full simulation. Every number in a [`TrackingReport`] comes from
//! the full nonlinear simulation.
//!
//! ```
//! use delta_pid::freqspec::LoopSpec;
//! use delta_pid::tuning::{Aggregate, BEST_KNOWN, Tracking, TrackingScenario, TuningObjective};
//! use delta_pid::controllers::ROBUST_PID_EQ32;
//!
//! let objective = Tracking::new(LoopSpec::paper(), &[TrackingScenario::Nominal], Aggregate::Mean)?;
//! let eq32 = objective.report(&ROBUST_PID_EQ32)?;
//! let eq29 = objective.report(&BEST_KNOWN)?;
//! // The optimum of eq. 29 tracks about 4x worse than Eq. 32 (issue 9).
//! assert!((eq32.cost - 0.746).abs() < 1e-3 && (eq29.cost - 2.95).abs() < 0.01);
//! assert!(eq32.spec.feasible() && eq29.spec.feasible());
//! # Ok::<(), delta_pid::Error>(())
//! ```

use core::fmt;
use core::str::FromStr;

use crate::Error;
use crate::control::{
    DiscreteAdrc, DiscreteFractionalPid, DiscretePid, FeedForward, JointAdrcs, JointFractionalPids,
    JointLaw, JointMeasurement, JointPids, JointReference,
};
use crate::controllers::{ParallelPid, StandardPid};
use crate::freqspec::{DoubleIntegrator, LoopSpec, Series, SpecReport};
use crate::nalgebra::{Matrix3, SVector};
use crate::simulation::{Controller, JointController, Scenario, SimulationResult, TrackingMetrics};
use crate::swarm_opt::{AnyAlgorithm, MultiProblem};
use crate::tuning::config::{Budget, TuningOutcome, tune_problem_within};
use crate::tuning::generic::{
    Eq23Pid, FlatPhase, GeneralFlatPhase, Parameterisation, TuningObjective, TuningProblem,
    TuningReport,
};
use crate::tuning::parameterisations::{adrc_flat_phase, fopid_flat_phase};
use crate::tuning::problem::UNANALYSABLE_VIOLATION;

/// One simulated set-up of the [`Tracking`] objective.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrackingScenario {
    /// Table IV: exact model, no noise, no disturbance ([`Scenario::nominal`]).
    Nominal,
    /// Table VI: ±0.1° measurement noise and the sinusoidal torque disturbance
    /// ([`Scenario::robustness`]).
    Robustness,
    /// The nominal inputs with a plant whose load mass m4 is `kg` while the controller's model
    /// keeps Table I's 0.1 kg (the loads of the paper's experiments, Table VII: 0.1 and 0.3 kg).
    Load {
        /// The plant's load mass m4 (kg, finite, > 0).
        kg: f64,
    },
}

impl TrackingScenario {
    /// [`TrackingScenario::Load`] with a checked mass.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `kg` is finite and > 0.
    pub fn load(kg: f64) -> Result<Self, Error> {
        if kg.is_finite() && kg > 0.0 {
            Ok(Self::Load { kg })
        } else {
            Err(Error::InvalidParameter {
                name: "load",
                value: kg,
                reason: "a load mass must be finite and > 0 (kg)",
            })
        }
    }

    /// The simulation of this set-up, on the paper's robot (Table I).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad load mass.
    pub fn scenario(&self) -> Result<Scenario, Error> {
        match *self {
            Self::Nominal => Ok(Scenario::nominal()),
            Self::Robustness => Ok(Scenario::robustness()),
            Self::Load { kg } => {
                Self::load(kg)?;
                let nominal = Scenario::nominal();
                let plant = nominal.model_parameters().with_load_mass(kg)?;
                Ok(nominal.with_plant_parameters(plant))
            }
        }
    }
}

impl fmt::Display for TrackingScenario {
    /// `nominal`, `robustness` or `load=KG` (the CLI's `--scenarios` items).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Nominal => f.write_str("nominal"),
            Self::Robustness => f.write_str("robustness"),
            Self::Load { kg } => write!(f, "load={kg}"),
        }
    }
}

impl FromStr for TrackingScenario {
    type Err = Error;

    /// Parses `nominal`, `robustness` or `load=KG`.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim() {
            "nominal" => Ok(Self::Nominal),
            "robustness" => Ok(Self::Robustness),
            other => match other.strip_prefix("load=") {
                Some(kg) => {
                    let kg: f64 = kg.trim().parse().map_err(|_| Error::UnknownName {
                        what: "load mass",
                        name: kg.to_owned(),
                        expected: "a number of kg, e.g. load=0.3",
                    })?;
                    Self::load(kg)
                }
                None => Err(Error::UnknownName {
                    what: "scenario",
                    name: other.to_owned(),
                    expected: "nominal, robustness or load=KG",
                }),
            },
        }
    }
}

/// How the [`Tracking`] objective combines its scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Aggregate {
    /// The mean of the scenarios' RMS errors.
    #[default]
    Mean,
    /// The largest of them.
    Worst,
}

impl Aggregate {
    /// `mean` or `worst`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Mean => "mean",
            Self::Worst => "worst",
        }
    }

    fn combine(&self, values: impl Iterator<Item = f64>) -> f64 {
        let (mut n, mut sum, mut worst) = (0usize, 0.0, f64::NEG_INFINITY);
        for v in values {
            n += 1;
            sum += v;
            worst = worst.max(v);
        }
        match self {
            Self::Mean => sum / n.max(1) as f64,
            Self::Worst => worst,
        }
    }
}

impl FromStr for Aggregate {
    type Err = Error;

    /// Parses `mean` or `worst`.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim() {
            "mean" => Ok(Self::Mean),
            "worst" => Ok(Self::Worst),
            other => Err(Error::UnknownName {
                what: "aggregate",
                name: other.to_owned(),
                expected: "mean or worst",
            }),
        }
    }
}

/// The quadratic mean of the x, y, z RMS errors of `metrics` (mm).
#[must_use]
pub fn rms_position(metrics: &TrackingMetrics) -> f64 {
    let [x, y, z] = metrics.rms_position_mm;
    ((x * x + y * y + z * z) / 3.0).sqrt()
}

/// The largest joint error (rad, about 2.9°) at which the linear surrogate is trusted: beyond
/// it (a poorly damped or diverging loop) the objective runs the full simulation instead. The
/// eq.-29 optimum, the worst tracker of the paper's feasible controllers we know, peaks at 1.55°.
pub const SURROGATE_MAX_ERROR: f64 = 0.05;

/// The linear model of the exact-model nominal loop (see the module docs): the reference and
/// J(θd) at each tick, computed once.
#[derive(Debug, Clone, PartialEq)]
struct LinearSurrogate {
    period: f64,
    /// θd per tick (rad).
    theta: Vec<[f64; 3]>,
    /// θ̇d and θ̈d per tick (rad/s, rad/s²), for the laws that use them (FOPID, ADRC).
    rates: Vec<([f64; 3], [f64; 3])>,
    /// J(θd) per tick (m/rad).
    jacobian: Vec<Matrix3<f64>>,
}

impl LinearSurrogate {
    /// The surrogate of `scenario`, or `None` when the linear model is not exact for it (noise,
    /// disturbance, mass mismatch, feed-forward, friction, loop effects or joint limits).
    fn of(scenario: &Scenario) -> Option<Self> {
        let geometry = scenario.trajectory().geometry();
        let exact = scenario.noise_amplitude() == 0.0
            && scenario.disturbance().is_none()
            && !scenario.has_mass_mismatch()
            && scenario.feed_forward() == FeedForward::None
            && scenario.friction().is_none()
            && scenario.loop_effects().is_none()
            && geometry.joint_limits().is_none();
        if !exact {
            return None;
        }
        let points = scenario.reference().points();
        let mut theta = Vec::with_capacity(points.len());
        let mut jacobian = Vec::with_capacity(points.len());
        let mut rates = Vec::with_capacity(points.len());
        for p in points {
            theta.push([p.theta[0], p.theta[1], p.theta[2]]);
            rates.push((p.theta_dot.into(), p.theta_ddot.into()));
            jacobian.push(geometry.jacobian(&p.theta).ok()?);
        }
        Some(Self {
            period: scenario.timing().control_period(),
            theta,
            rates,
            jacobian,
        })
    }

    /// The quadratic mean of the x, y, z RMS errors (mm) of `controller` on the linear model, or
    /// `None` if the discrete PID cannot be built, fails, or a joint error leaves the surrogate's
    /// domain ([`SURROGATE_MAX_ERROR`]). No allocation.
    fn rms_position(&self, pid: DiscretePid) -> Option<f64> {
        let h = self.period;
        let mut pids = [pid, pid, pid];
        // At rest at θd(0), as the simulator starts (PAPER-NOTES point 17).
        let mut q = self.theta[0];
        let mut dq = [0.0; 3];
        let mut sum = [0.0; 3];
        let last = self.theta.len() - 1;
        for (k, (qd, jac)) in self.theta.iter().zip(&self.jacobian).enumerate() {
            let e = [qd[0] - q[0], qd[1] - q[1], qd[2] - q[2]];
            // A NaN error fails the test too.
            if !e.iter().all(|v| v.abs() <= SURROGATE_MAX_ERROR) {
                return None;
            }
            for (i, s) in sum.iter_mut().enumerate() {
                let x = jac[(i, 0)] * e[0] + jac[(i, 1)] * e[1] + jac[(i, 2)] * e[2];
                *s += x * x;
            }
            if k == last {
                break;
            }
            for j in 0..3 {
                let u = pids[j].update(e[j]).ok()?;
                // The double integrator under a zero-order-held u, exactly.
                q[j] += h * dq[j] + 0.5 * h * h * u;
                dq[j] += h * u;
            }
        }
        let n = self.theta.len() as f64;
        let rms = sum.map(|s| (s / n).sqrt() * 1e3);
        Some(((rms[0] * rms[0] + rms[1] * rms[1] + rms[2] * rms[2]) / 3.0).sqrt())
    }

    /// [`LinearSurrogate::rms_position`] for any joint law (FOPID, ADRC, or a PID through
    /// [`JointLaw`]): each tick the law sees the exact state (θ, θ̇) and the reference (θd, θ̇d,
    /// θ̈d), and its limited output u is realised whole, as in the computed-torque loop without a
    /// torque limit. `None` as there, or for a non-finite u. No allocation.
    fn rms_law<L: JointLaw<3>>(&self, mut law: L) -> Option<f64> {
        let h = self.period;
        law.reset();
        let mut q = self.theta[0];
        let mut dq = [0.0; 3];
        let mut sum = [0.0; 3];
        let last = self.theta.len() - 1;
        for (k, ((qd, jac), (vd, ad))) in self
            .theta
            .iter()
            .zip(&self.jacobian)
            .zip(&self.rates)
            .enumerate()
        {
            let e = [qd[0] - q[0], qd[1] - q[1], qd[2] - q[2]];
            if !e.iter().all(|v| v.abs() <= SURROGATE_MAX_ERROR) {
                return None;
            }
            for (i, s) in sum.iter_mut().enumerate() {
                let x = jac[(i, 0)] * e[0] + jac[(i, 1)] * e[1] + jac[(i, 2)] * e[2];
                *s += x * x;
            }
            if k == last {
                break;
            }
            let measured = JointMeasurement {
                position: SVector::from(q),
                velocity: SVector::from(dq),
            };
            let reference = JointReference {
                position: SVector::from(*qd),
                velocity: SVector::from(*vd),
                acceleration: SVector::from(*ad),
            };
            let proposal = law.propose(&measured, &reference);
            let u = law.limit(&proposal);
            if !u.iter().all(|v| v.is_finite()) {
                return None;
            }
            law.commit(proposal, &u);
            for j in 0..3 {
                q[j] += h * dq[j] + 0.5 * h * h * u[j];
                dq[j] += h * u[j];
            }
        }
        let n = self.theta.len() as f64;
        let rms = sum.map(|s| (s / n).sqrt() * 1e3);
        Some(((rms[0] * rms[0] + rms[1] * rms[1] + rms[2] * rms[2]) / 3.0).sqrt())
    }
}

/// A controller the [`Tracking`] objective simulates: the paper's [`StandardPid`] (its own path,
/// unchanged) or any [`JointController`] (PID, FOPID, ADRC).
trait Simulated {
    /// Its cost on the linear surrogate, `None` where the surrogate does not answer.
    fn surrogate(&self, s: &LinearSurrogate) -> Option<f64>;
    /// The full simulation: the outer error if the law cannot be discretised, the inner one if
    /// the run stops early.
    fn run(&self, scenario: &Scenario) -> Result<Result<SimulationResult, Error>, Error>;
}

impl Simulated for StandardPid {
    fn surrogate(&self, s: &LinearSurrogate) -> Option<f64> {
        s.rms_position(DiscretePid::new(*self, s.period).ok()?)
    }

    fn run(&self, scenario: &Scenario) -> Result<Result<SimulationResult, Error>, Error> {
        let pid = DiscretePid::new(*self, scenario.timing().control_period())?;
        Ok(scenario.run_with(JointPids::uniform(pid)))
    }
}

impl Simulated for JointController {
    fn surrogate(&self, s: &LinearSurrogate) -> Option<f64> {
        let h = s.period;
        match *self {
            Self::Pid(c) => s.rms_position(DiscretePid::new(c.gains(), h).ok()?),
            Self::Fopid { gains, band } => s.rms_law(JointFractionalPids::<3>::uniform(
                DiscreteFractionalPid::new(gains, band, h).ok()?,
            )),
            Self::Adrc { design, reference } => s.rms_law(JointAdrcs::<3>::uniform(
                DiscreteAdrc::new(design, h).ok()?.with_reference(reference),
            )),
        }
    }

    fn run(&self, scenario: &Scenario) -> Result<Result<SimulationResult, Error>, Error> {
        // What `Scenario::run_joint_controller` runs, with its two kinds of error apart.
        let t = scenario.timing().control_period();
        Ok(match *self {
            Self::Pid(c) => {
                scenario.run_with(JointPids::<3>::uniform(DiscretePid::new(c.gains(), t)?))
            }
            Self::Fopid { gains, band } => scenario.run_with(JointFractionalPids::<3>::uniform(
                DiscreteFractionalPid::new(gains, band, t)?,
            )),
            Self::Adrc { design, reference } => scenario.run_with(JointAdrcs::<3>::uniform(
                DiscreteAdrc::new(design, t)?.with_reference(reference),
            )),
        })
    }
}

/// The loop of a parallel-form PID with 1/s², for the general analysis.
fn parallel_loop(c: &ParallelPid) -> Series<ParallelPid, DoubleIntegrator> {
    Series::new(*c, DoubleIntegrator)
}

/// One scenario of a [`Tracking`] objective, prepared once.
#[derive(Debug, Clone, PartialEq)]
struct Case {
    label: String,
    scenario: Scenario,
    surrogate: Option<LinearSurrogate>,
}

/// The tracking objective (see the module docs): cost = the scenarios' aggregated RMS Cartesian
/// error (mm) of the closed loop through the nonlinear robot model; constraints = specs (a)–(e)
/// of [`FlatPhase`].
///
/// The scenarios are prepared once (reference sampled, surrogate built); an evaluation runs
/// the simulations on them without allocating (`tests/tracking_no_allocation.rs`; a simulation
/// that fails with an invalid state builds its error value, one allocation per failed run).
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    flat: FlatPhase,
    cases: Vec<Case>,
    aggregate: Aggregate,
    use_surrogate: bool,
}

/// The full analysis of one controller by [`Tracking`]: its specs and J, and the full nonlinear
/// simulation of every scenario.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackingReport {
    /// The aggregated RMS Cartesian error (mm) over the scenarios.
    pub cost: f64,
    /// Specs (a)–(e) and the flat-phase cost J of eq. 24 (`spec.cost`).
    pub spec: SpecReport,
    /// The aggregate used.
    #[serde(serialize_with = "serialize_aggregate")]
    pub aggregate: Aggregate,
    /// One entry per scenario, in the objective's order.
    pub scenarios: Vec<ScenarioTracking>,
}

fn serialize_aggregate<S: serde::Serializer>(a: &Aggregate, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(a.name())
}

/// The full simulation of one scenario in a [`TrackingReport`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScenarioTracking {
    /// The scenario's label (`nominal`, `robustness`, `load=0.3`, or the caller's).
    pub label: String,
    /// The quadratic mean of the x, y, z RMS errors (mm).
    pub rms_mm: f64,
    /// RMS x, y, z errors (mm).
    pub rms_position_mm: [f64; 3],
    /// RMS joint errors (deg).
    pub rms_joint_deg: [f64; 3],
    /// Maximum |x|, |y|, |z| errors (mm).
    pub max_position_mm: [f64; 3],
    /// Why the simulation stopped before the end (it diverged, hit a joint limit, left the
    /// workspace), when it did; every error above is then +∞ (`null` in JSON).
    pub failure: Option<String>,
}

impl TuningReport for TrackingReport {
    fn cost(&self) -> f64 {
        self.cost
    }
    fn feasible(&self) -> bool {
        self.spec.feasible()
    }
}

impl Tracking {
    /// The objective over the paper's robot in `scenarios`, specs `spec`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no scenario or a bad load mass.
    pub fn new(
        spec: LoopSpec,
        scenarios: &[TrackingScenario],
        aggregate: Aggregate,
    ) -> Result<Self, Error> {
        let cases = scenarios
            .iter()
            .map(|s| Ok((s.to_string(), s.scenario()?)))
            .collect::<Result<Vec<_>, Error>>()?;
        Self::with_scenarios(spec, cases, aggregate)
    }

    /// The objective over any labelled simulations (e.g. a configured robot or trajectory).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an empty list.
    pub fn with_scenarios(
        spec: LoopSpec,
        scenarios: Vec<(String, Scenario)>,
        aggregate: Aggregate,
    ) -> Result<Self, Error> {
        if scenarios.is_empty() {
            return Err(Error::InvalidParameter {
                name: "scenarios",
                value: 0.0,
                reason: "the tracking objective needs at least one scenario",
            });
        }
        let cases = scenarios
            .into_iter()
            .map(|(label, scenario)| Case {
                label,
                surrogate: LinearSurrogate::of(&scenario),
                scenario: scenario.with_series(false),
            })
            .collect();
        Ok(Self {
            flat: FlatPhase::new(spec),
            cases,
            aggregate,
            use_surrogate: true,
        })
    }

    /// Whether the search evaluates the exact-model nominal scenarios on the linear model (see
    /// the module docs; default `true`). Reports always simulate.
    #[must_use]
    pub fn with_surrogate(mut self, on: bool) -> Self {
        self.use_surrogate = on;
        self
    }

    /// The specification (a)–(e).
    #[must_use]
    pub fn spec(&self) -> &LoopSpec {
        self.flat.spec()
    }

    /// The aggregate.
    #[must_use]
    pub fn aggregate(&self) -> Aggregate {
        self.aggregate
    }

    /// The number of constraints g ≤ 0 (those of [`FlatPhase`]), whichever controller type the
    /// objective is used with.
    #[must_use]
    pub fn num_constraints(&self) -> usize {
        self.flat.num_constraints()
    }

    /// The scenarios' labels, in order.
    pub fn labels(&self) -> impl Iterator<Item = &str> {
        self.cases.iter().map(|c| c.label.as_str())
    }

    /// The aggregated tracking cost of `controller` as the search sees it (surrogate where it
    /// applies and is enabled), +∞ for a failing simulation. No allocation.
    #[must_use]
    pub fn tracking_cost(&self, controller: &StandardPid) -> f64 {
        self.cost_of(controller)
    }

    /// [`Tracking::tracking_cost`] for any [`JointController`] (PID, FOPID, ADRC; issue 12):
    /// the FOPID's and the ADRC's discrete laws on the surrogate (where it applies) or in the
    /// full simulation. No allocation.
    #[must_use]
    pub fn joint_tracking_cost(&self, controller: &JointController) -> f64 {
        self.cost_of(controller)
    }

    fn cost_of<C: Simulated>(&self, controller: &C) -> f64 {
        self.aggregate.combine(self.cases.iter().map(|case| {
            let fast = match (&case.surrogate, self.use_surrogate) {
                (Some(s), true) => controller.surrogate(s),
                _ => None,
            };
            // Outside the surrogate's domain, or without one: the full simulation.
            let value = fast.or_else(|| match controller.run(&case.scenario) {
                Ok(Ok(r)) => Some(rms_position(&r.metrics)),
                _ => None,
            });
            match value {
                Some(v) if v.is_finite() => v,
                _ => f64::INFINITY,
            }
        }))
    }

    /// J of eq. 24 and the aggregated tracking cost, with the constraints in `g`: the
    /// tracking cost is +∞ for an infeasible (not simulated) or failing candidate.
    fn both(&self, controller: &StandardPid, g: &mut [f64]) -> (f64, f64) {
        let j = self.flat.evaluate(controller, g);
        self.gated(j, g, controller)
    }

    fn gated<C: Simulated>(&self, j: f64, g: &[f64], controller: &C) -> (f64, f64) {
        if !j.is_finite() || g.iter().any(|&v| v > 0.0) {
            return (j, f64::INFINITY);
        }
        (j, self.cost_of(controller))
    }

    /// J and the constraints (a)–(e) of a [`JointController`]'s loop with 1/s²: the closed form
    /// of [`FlatPhase`] for a standard-form PID, `freqspec`'s general analysis otherwise (the
    /// FOPID's stability by Nyquist, the ADRC's by Routh–Hurwitz; that analysis allocates).
    fn joint_flat_phase(&self, controller: &JointController, g: &mut [f64]) -> f64 {
        let spec = *self.flat.spec();
        match controller {
            JointController::Pid(Controller::Standard(c)) => self.flat.evaluate(c, g),
            JointController::Pid(c) => {
                GeneralFlatPhase::new(spec, parallel_loop).evaluate(&c.gains(), g)
            }
            JointController::Fopid { gains, .. } => fopid_flat_phase(spec).evaluate(gains, g),
            JointController::Adrc { design, .. } => adrc_flat_phase(spec).evaluate(design, g),
        }
    }

    fn joint_spec_report(&self, controller: &JointController) -> Result<SpecReport, Error> {
        let spec = *self.flat.spec();
        match controller {
            JointController::Pid(Controller::Standard(c)) => self.flat.report(c),
            JointController::Pid(c) => {
                GeneralFlatPhase::new(spec, parallel_loop).report(&c.gains())
            }
            JointController::Fopid { gains, .. } => fopid_flat_phase(spec).report(gains),
            JointController::Adrc { design, .. } => adrc_flat_phase(spec).report(design),
        }
    }

    /// The full report of `controller` with its spec report `spec`.
    fn report_of<C: Simulated>(
        &self,
        spec: SpecReport,
        controller: &C,
    ) -> Result<TrackingReport, Error> {
        let scenarios = self
            .cases
            .iter()
            .map(|case| {
                // A run that stops early is an outcome of this controller, reported as such.
                Ok(match controller.run(&case.scenario)? {
                    Ok(r) => {
                        let m = r.metrics;
                        ScenarioTracking {
                            label: case.label.clone(),
                            rms_mm: rms_position(&m),
                            rms_position_mm: m.rms_position_mm,
                            rms_joint_deg: m.rms_joint_deg,
                            max_position_mm: m.max_position_mm,
                            failure: None,
                        }
                    }
                    Err(e) => ScenarioTracking {
                        label: case.label.clone(),
                        rms_mm: f64::INFINITY,
                        rms_position_mm: [f64::INFINITY; 3],
                        rms_joint_deg: [f64::INFINITY; 3],
                        max_position_mm: [f64::INFINITY; 3],
                        failure: Some(e.to_string()),
                    },
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(TrackingReport {
            cost: self.aggregate.combine(scenarios.iter().map(|s| s.rms_mm)),
            spec,
            aggregate: self.aggregate,
            scenarios,
        })
    }
}

impl TuningObjective<StandardPid> for Tracking {
    type Report = TrackingReport;

    fn num_constraints(&self) -> usize {
        self.flat.num_constraints()
    }

    fn evaluate(&self, controller: &StandardPid, g: &mut [f64]) -> f64 {
        self.both(controller, g).1
    }

    fn report(&self, controller: &StandardPid) -> Result<TrackingReport, Error> {
        let spec = self.flat.report(controller)?;
        self.report_of(spec, controller)
    }
}

/// The tracking objective for the laws beyond the PID (issue 12): the FOPID and the ADRC (and
/// the PID) as [`JointController`]s, decoded by [`JointFopid`](super::JointFopid) or
/// [`JointAdrc`](super::JointAdrc). The constraints are specs (a)–(e) of the controller's loop
/// with 1/s² (general analysis: the FOPID's closed-loop stability by the Nyquist criterion, the
/// ADRC's by Routh–Hurwitz); the cost is [`Tracking::joint_tracking_cost`]. For
/// `JointController::Pid(Controller::Standard(c))` both are [`FlatPhase`]'s and
/// [`Tracking::tracking_cost`]'s of `c`, bit for bit.
///
/// ```
/// use delta_pid::control::AdrcReference;
/// use delta_pid::controllers::LinearAdrc;
/// use delta_pid::freqspec::LoopSpec;
/// use delta_pid::simulation::JointController;
/// use delta_pid::tuning::{Aggregate, NUM_CONSTRAINTS, Tracking, TrackingScenario, TuningObjective};
/// let objective = Tracking::new(LoopSpec::paper(), &[TrackingScenario::Nominal], Aggregate::Mean)?;
/// let adrc = JointController::Adrc {
///     design: LinearAdrc::new(178.332, 24.4074, 1.0)?,
///     reference: AdrcReference::Derivatives,
/// };
/// let mut g = [0.0; NUM_CONSTRAINTS];
/// let cost = objective.evaluate(&adrc, &mut g);
/// // Feasible (specs (a)-(e) hold) and, with the reference derivatives, tracking to microns.
/// assert!(g.iter().all(|&v| v <= 0.0) && cost < 0.01);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
impl TuningObjective<JointController> for Tracking {
    type Report = TrackingReport;

    fn num_constraints(&self) -> usize {
        self.flat.num_constraints()
    }

    fn evaluate(&self, controller: &JointController, g: &mut [f64]) -> f64 {
        let j = self.joint_flat_phase(controller, g);
        self.gated(j, g, controller).1
    }

    fn report(&self, controller: &JointController) -> Result<TrackingReport, Error> {
        let spec = self.joint_spec_report(controller)?;
        self.report_of(spec, controller)
    }
}

/// The Pareto design of issue 9: minimise (J of eq. 24, the [`Tracking`] cost) over the
/// controllers of `P` (default [`Eq23Pid`]) under specs (a)–(e), as a [`MultiProblem`] for
/// [`Nsga2`](crate::swarm_opt::Nsga2). A point that does not decode costs (+∞, +∞) with every
/// g_k = [`UNANALYSABLE_VIOLATION`]; an infeasible one (J, +∞).
///
/// ```
/// use delta_pid::freqspec::LoopSpec;
/// use delta_pid::swarm_opt::{MultiRunner, Nsga2};
/// use delta_pid::tuning::{
///     Aggregate, Eq23Pid, GainBounds, SearchScale, Tracking, TrackingPareto, TrackingScenario,
/// };
/// let tracking = Tracking::new(LoopSpec::paper(), &[TrackingScenario::Nominal], Aggregate::Mean)?;
/// let problem =
///     TrackingPareto::new(Eq23Pid::new(GainBounds::paper(), SearchScale::Logarithmic), tracking);
/// let report = MultiRunner::new(&problem, Nsga2::default().with_population(12)?)
///     .max_generations(3)
///     .reference_point(&TrackingPareto::<Eq23Pid>::REFERENCE_POINT)?
///     .run()?;
/// assert!(!report.front.is_empty());
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingPareto<P = Eq23Pid> {
    parameterisation: P,
    tracking: Tracking,
}

impl<P> TrackingPareto<P> {
    /// The hypervolume reference point of the CLI and the report: J = 2 (Eq. 32 has 1.24),
    /// RMS = 4 mm (the eq.-29 optimum tracks at 2.95 mm).
    pub const REFERENCE_POINT: [f64; 2] = [2.0, 4.0];

    /// The problem over `parameterisation` with the objective `tracking`.
    #[must_use]
    pub fn new(parameterisation: P, tracking: Tracking) -> Self {
        Self {
            parameterisation,
            tracking,
        }
    }

    /// The parameterisation.
    #[must_use]
    pub fn parameterisation(&self) -> &P {
        &self.parameterisation
    }

    /// The tracking objective.
    #[must_use]
    pub fn tracking(&self) -> &Tracking {
        &self.tracking
    }
}

impl<P: Parameterisation<Controller = StandardPid>> MultiProblem for TrackingPareto<P> {
    fn bounds(&self) -> &[(f64, f64)] {
        self.parameterisation.bounds()
    }

    fn num_objectives(&self) -> usize {
        2
    }

    fn num_constraints(&self) -> usize {
        self.tracking.num_constraints()
    }

    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        let (j, rms) = match self.parameterisation.decode(x) {
            Ok(c) => self.tracking.both(&c, g),
            Err(_) => {
                g.fill(UNANALYSABLE_VIOLATION);
                (f64::INFINITY, f64::INFINITY)
            }
        };
        f[0] = j;
        f[1] = rms;
    }
}

/// The seed of restart `k` of [`tune_best_of`] from `seed` (restart 0 is `seed` itself).
#[must_use]
pub fn restart_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// [`tune_problem`](crate::tuning::tune_problem) from `restarts` seeds ([`restart_seed`]), keeping the best outcome by Deb's
/// rules (feasible first, then the lower cost; ties to the earlier restart), with the
/// evaluations of every restart summed. A multimodal objective such as [`Tracking`] (a PD family
/// with Ti → ∞ and a PID family with Ti ≈ Td attract the swarm; `docs/tuning.md`) makes single
/// runs land in either; independent restarts make the better one near certain. `restarts = 1`
/// is [`tune_problem`](crate::tuning::tune_problem). [`tune_best_of_within`] with [`Budget::generations`].
///
/// # Errors
/// [`Error::InvalidParameter`] for `restarts == 0`; otherwise as [`tune_problem`](crate::tuning::tune_problem).
pub fn tune_best_of<P, O>(
    problem: &TuningProblem<P, O>,
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
    restarts: usize,
) -> Result<TuningOutcome<P::Controller, O::Report>, Error>
where
    P: Parameterisation + Sync,
    O: TuningObjective<P::Controller> + Sync,
    O::Report: TuningReport,
{
    tune_best_of_within(
        problem,
        algorithm,
        seed,
        Budget::generations(generations),
        restarts,
    )
}

/// [`tune_best_of`] with each restart's run within `budget` ([`tune_problem_within`]; the
/// reported evaluations are the sum over the restarts, at most `restarts` times the budget).
///
/// # Errors
/// [`Error::InvalidParameter`] for `restarts == 0`; otherwise as [`tune_problem_within`].
pub fn tune_best_of_within<P, O>(
    problem: &TuningProblem<P, O>,
    algorithm: AnyAlgorithm,
    seed: u64,
    budget: Budget,
    restarts: usize,
) -> Result<TuningOutcome<P::Controller, O::Report>, Error>
where
    P: Parameterisation + Sync,
    O: TuningObjective<P::Controller> + Sync,
    O::Report: TuningReport,
{
    if restarts == 0 {
        return Err(Error::InvalidParameter {
            name: "restarts",
            value: 0.0,
            reason: "at least one run is needed",
        });
    }
    let mut best: Option<TuningOutcome<P::Controller, O::Report>> = None;
    let mut evaluations = 0;
    for k in 0..restarts {
        let outcome = tune_problem_within(problem, algorithm, restart_seed(seed, k), budget)?;
        evaluations += outcome.evaluations;
        let better = best.as_ref().is_none_or(|b| {
            (outcome.feasible && !b.feasible)
                || (outcome.feasible == b.feasible && outcome.cost < b.cost)
        });
        if better {
            best = Some(outcome);
        }
    }
    let mut best = best.expect("restarts >= 1");
    best.evaluations = evaluations;
    best.seed = seed;
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::ROBUST_PID_EQ32;
    use crate::tuning::{BEST_KNOWN, NUM_CONSTRAINTS};

    fn nominal() -> Tracking {
        Tracking::new(
            LoopSpec::paper(),
            &[TrackingScenario::Nominal],
            Aggregate::Mean,
        )
        .unwrap()
    }

    #[test]
    fn the_surrogate_is_close_to_the_full_simulation() {
        let t = nominal();
        let tight = StandardPid::with_eq23_filter(2200.0, 0.05, 0.03).unwrap();
        for c in [ROBUST_PID_EQ32, BEST_KNOWN, tight] {
            let fast = t.tracking_cost(&c);
            let full = t.report(&c).unwrap().cost;
            let slow = t.clone().with_surrogate(false).tracking_cost(&c);
            assert_eq!(slow.to_bits(), full.to_bits());
            // Measured: at most 1.24e-3 relative (the eq.-29 optimum, the largest errors).
            assert!(
                (fast - full).abs() <= 2e-3 * full,
                "{c:?}: surrogate {fast}, full {full}"
            );
        }
    }

    #[test]
    fn the_constraints_are_flat_phase_and_infeasible_points_are_not_simulated() {
        let t = nominal();
        let flat = FlatPhase::new(LoopSpec::paper());
        let (mut g1, mut g2) = ([0.0; NUM_CONSTRAINTS], [0.0; NUM_CONSTRAINTS]);
        let cost = t.evaluate(&ROBUST_PID_EQ32, &mut g1);
        let _ = flat.evaluate(&ROBUST_PID_EQ32, &mut g2);
        assert_eq!(g1.map(f64::to_bits), g2.map(f64::to_bits));
        assert!(cost.is_finite());
        // Spec (b) violated: a tiny gain.
        let slow = StandardPid::with_eq23_filter(1.0, 5000.0, 0.001).unwrap();
        assert!(t.evaluate(&slow, &mut g1).is_infinite());
        assert!(g1.iter().any(|&v| v > 0.0));
    }

    #[test]
    fn a_diverging_simulation_costs_infinity_and_does_not_panic() {
        // A loop that meets no spec is not simulated; ask the simulation directly through a
        // feasible-looking objective with no surrogate, on a destabilising controller.
        let t = nominal().with_surrogate(false);
        let wild = StandardPid::with_eq23_filter(5000.0, 0.01, 0.001).unwrap();
        assert!(t.tracking_cost(&wild).is_infinite());
        // The report says so: +inf errors and the reason, not an error of the report.
        let r = t.report(&wild).unwrap();
        assert!(r.cost.is_infinite() && r.scenarios[0].failure.is_some());
        let s = nominal();
        assert!(s.tracking_cost(&wild).is_infinite());
    }

    #[test]
    fn scenarios_parse_and_bad_ones_are_errors() {
        assert_eq!(
            "load=0.3".parse::<TrackingScenario>().unwrap(),
            TrackingScenario::Load { kg: 0.3 }
        );
        assert_eq!(TrackingScenario::Load { kg: 0.3 }.to_string(), "load=0.3");
        for bad in [
            "load=0", "load=-1", "load=inf", "load=NaN", "load=x", "other",
        ] {
            assert!(bad.parse::<TrackingScenario>().is_err(), "{bad}");
        }
        assert!("max".parse::<Aggregate>().is_err());
        assert_eq!("worst".parse::<Aggregate>().unwrap(), Aggregate::Worst);
        assert!(Tracking::with_scenarios(LoopSpec::paper(), vec![], Aggregate::Mean).is_err());
        assert!(TrackingScenario::Load { kg: -1.0 }.scenario().is_err());
    }

    #[test]
    fn mean_and_worst_aggregate_the_scenarios() {
        let sc = [
            TrackingScenario::Nominal,
            TrackingScenario::Load { kg: 0.3 },
        ];
        let mean = Tracking::new(LoopSpec::paper(), &sc, Aggregate::Mean).unwrap();
        let worst = Tracking::new(LoopSpec::paper(), &sc, Aggregate::Worst).unwrap();
        let r = mean.report(&ROBUST_PID_EQ32).unwrap();
        let (a, b) = (r.scenarios[0].rms_mm, r.scenarios[1].rms_mm);
        assert!((a - b).abs() > 1e-3, "{a} {b}");
        approx::assert_relative_eq!(r.cost, 0.5 * (a + b), max_relative = 1e-15);
        approx::assert_relative_eq!(
            worst.report(&ROBUST_PID_EQ32).unwrap().cost,
            a.max(b),
            max_relative = 1e-15
        );
        // Only the nominal case has a surrogate.
        assert!(mean.cases[0].surrogate.is_some() && mean.cases[1].surrogate.is_none());
    }
}
