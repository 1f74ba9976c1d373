//! The paper's frequency-domain tuning pipeline (sections 3.2–3.3 and 4.1): the robust PID of
//! eq. 22 for the CTC-linearised joint, tuned by PSO, DE or PSO-DE.
//!
//! # The problem
//!
//! With computed-torque control every joint becomes the double integrator G(s) = 1/s² (eq. 20);
//! it is closed by the standard-form filtered PID of eq. 22,
//! C(s) = Kp (1 + 1/(Ti s) + Td s)/(Tf s + 1), with Tf = min(Ti, Td)/10 (eq. 23; PAPER-NOTES
//! point 8). The gains x = (Kp, Ti, Td) solve eq. 29:
//!
//! * minimise the flat-phase cost (24), J = ∫ (φ(ω) − (φm − π))² dω over the band of 0.25 decade
//!   centred on ωcg on a log scale, φ the continuous phase of L = CG in rad, linear dω,
//!   φm = 45° (PAPER-NOTES point 11; after Monje et al., "Tuning and auto-tuning of fractional
//!   order controllers for industry applications", Control Eng. Pract. 16(7), 798–812, 2008,
//!   doi:10.1016/j.conengprac.2007.08.006);
//! * subject to (25)–(28), i.e. specs (a)–(e) of section 4.1: PM ≥ 45°, ωcg ∈ [50, 150] rad/s,
//!   sup over ω ≥ 350 rad/s of |T(jω)| ≤ −15 dB, sup over ω ≤ 10 rad/s of |S(jω)| ≤ −15 dB — the
//!   suprema over the half-lines, not the values at ωt and ωs (PAPER-NOTES point 12) — plus
//!   closed-loop stability, which a phase margin presupposes;
//! * within the box Kp ∈ [1, 5000], Ti ∈ [0.01, 5000] s, Td ∈ [0.001, 1] s, which the paper does
//!   not give (PAPER-NOTES point 13; [`GainBounds::paper`]).
//!
//! [`TuningProblem`] is this problem as a [`swarm_opt::Problem`]: the
//! objective is J and each spec's margin becomes one constraint g(x) ≤ 0 (see its docs for the
//! normalisation). One evaluation uses `freqspec`'s closed-form fast path and does not allocate.
//!
//! # The generic problem
//!
//! [`TuningProblem<P, O>`](TuningProblem) is one [`swarm_opt::Problem`] for any controller
//! [`Parameterisation`] `P` (the box, a [`SearchScale`] per variable, x → controller) and any
//! [`TuningObjective`] `O` (cost and constraints of a controller, and its report); a point that
//! does not decode or cannot be analysed ranks last ([`unanalysable`]). Eq. 29 is the instance
//! [`Eq23Pid`] × [`FlatPhase`] ([`TuningProblem::paper`]); [`GeneralFlatPhase`] is eq. 24 under
//! a [`LoopSpec`] for any plant. [`tune_problem`] solves any instance.
//!
//! ```
//! use delta_pid::freqspec::LoopSpec;
//! use delta_pid::swarm_opt::Problem;
//! use delta_pid::tuning::{
//!     BEST_KNOWN, Eq23Pid, FlatPhase, GainBounds, NUM_CONSTRAINTS, SearchScale, TuningProblem,
//! };
//!
//! // Eq. 29 searched on (ln Kp, ln Ti, ln Td).
//! let p = TuningProblem::with(
//!     Eq23Pid::new(GainBounds::paper(), SearchScale::Logarithmic),
//!     FlatPhase::new(LoopSpec::paper()),
//! );
//! let x = BEST_KNOWN.as_array().map(f64::ln);
//! let mut g = [0.0; NUM_CONSTRAINTS];
//! let cost = p.evaluate(&x, &mut g);
//! assert!(g.iter().all(|&v| v <= 0.0)); // every spec holds with margin
//! assert!((cost - 0.0906129).abs() < 1e-6);
//! assert_eq!(p.report(&x)?.cost, cost);
//! # Ok::<(), delta_pid::Error>(())
//! ```
//!
//! # The optimizers
//!
//! PSO with the Clerc–Kennedy constriction (eqs. 30–31), DE/rand/1/bin, and the PSO-DE hybrid of
//! M. G. Epitropakis, V. P. Plagianakos and M. N. Vrahatis, "Evolving cognitive and social
//! experience in Particle Swarm Optimization through Differential Evolution: A hybrid approach",
//! Information Sciences 216, 50–92 (2012), doi:10.1016/j.ins.2012.05.017, as the paper's steps
//! 1–17 (PAPER-NOTES point 15), all with Table II's parameters: NP = 50, 50 generations,
//! χ = 0.72984, c1 = c2 = 2.05, F = 0.5, CR = 0.9. [`TuningConfig`] chooses the algorithm, seed,
//! population, generations, bounds, spec, constraint handling (Deb's feasibility rules by
//! default, or the paper's resample-until-feasible of steps 2, 6 and 13) and search scale
//! ([`SearchScale`]); [`tune`] runs it and
//! returns a [`TuningOutcome`] with Kp, Ti, Td, Tf, the cost, every spec's value, feasibility,
//! the evaluations used and the per-generation history.
//!
//! # Feasibility
//!
//! A candidate counts as feasible only when every spec holds with margin ≥
//! [`FEASIBILITY_MARGIN`] (1e-9 in the spec's unit): the optimum lies on two constraint
//! boundaries, where a point with margin 1e-14 could flip under a one-ulp change of a gain. Every
//! returned controller is re-checked from its gains alone with `freqspec`'s general analysis
//! ([`analyse`]) in the tests.
//!
//! # Eq. 32 is not the optimum
//!
//! The paper presents Eq. 32 ([`ROBUST_PID_EQ32`](crate::controllers::ROBUST_PID_EQ32), J = 1.2371) as the optimum. PAPER-NOTES point 14
//! asks us to check: [`BEST_KNOWN`] (J = 0.090613, ωcg at its lower bound 50 rad/s, sup |S| at
//! −15 dB) is the best controller of the stated problem within the default bounds that a 160³
//! grid scan, 240 long runs of the three algorithms and a local [`polish`] found — every route
//! ends there. [`success_study`] measures how often each algorithm gets within 1% of its cost at
//! the paper's budget (Fig. 5 made quantitative): on the paper's variables none of PSO-DE, PSO,
//! DE does in 50 seeds (they stop at a local family 2.8% above); searching the logarithms of the
//! gains instead ([`SearchScale::Logarithmic`], not the paper's method) 26–80% of the runs do.
//! The numbers and the commands that reproduce them are in `docs/tuning.md`.
//!
//! # Example
//! ```
//! use delta_pid::controllers::ROBUST_PID_EQ32;
//! use delta_pid::tuning::analyse;
//! use delta_pid::freqspec::LoopSpec;
//!
//! // Eq. 32 against specs (a)-(e), with the general (grid-and-refine) analysis.
//! let r = analyse(&ROBUST_PID_EQ32, &LoopSpec::paper())?;
//! assert!(r.feasible());
//! assert!((r.phase_margin_deg - 54.9).abs() < 0.05); // Fig. 6
//! // Fig. 6 prints 76.6 rad/s; with eq. 23's Tf = 0.00413 it is 76.549 (the paper rounds).
//! assert!((r.gain_crossover - 76.549).abs() < 0.001);
//! assert!((r.t_at_wt_db + 17.1).abs() < 0.05); // Fig. 7
//! assert!((r.s_at_ws_db + 25.6).abs() < 0.05); // Fig. 8
//! # Ok::<(), delta_pid::Error>(())
//! ```

mod config;
mod gains;
mod generic;
mod parameterisations;
pub mod plant;
mod polish;
mod problem;
mod study;
mod tracking;

pub use config::{Budget, TuningConfig, TuningOutcome, tune, tune_problem, tune_problem_within};
pub use gains::GainBounds;
pub use generic::{
    Eq23Pid, FlatPhase, GeneralFlatPhase, Parameterisation, TuningObjective, TuningProblem,
    TuningReport, unanalysable,
};
pub use parameterisations::{
    AdrcBandwidths, AdrcLoop, FopidGains, FopidLoop, JointAdrc, JointFopid, adrc_flat_phase,
    fopid_flat_phase,
};
pub use plant::{
    DEFAULT_PADE_ORDER, FilterRule, MAX_PLANT_ORDER, PidBox, PidForm, PidParameterisation,
    PlantObjective, PlantReport, PlantSpec, PlantTuning, SpecOutcome, TuningPlant, plant_problem,
};
pub use polish::{Polished, polish};
pub use problem::{FEASIBILITY_MARGIN, NUM_CONSTRAINTS, SearchScale, UNANALYSABLE_VIOLATION};
pub use study::{
    AlgorithmStudy, ConvergencePoint, Quartiles, SUCCESS_TOLERANCE, StudyOutcome, StudyRun,
    success_study,
};
pub use tracking::{
    Aggregate, SURROGATE_MAX_ERROR, ScenarioTracking, Tracking, TrackingPareto, TrackingReport,
    TrackingScenario, restart_seed, rms_position, tune_best_of, tune_best_of_within,
};

use crate::Error;
use crate::controllers::StandardPid;
use crate::freqspec::{DoubleIntegrator, LoopSpec, Series, SpecReport};

/// The best controller of eq. 29 within the default bounds that our long search found
/// (PAPER-NOTES point 14): Kp = 426.107, Ti = 0.311027 s, Td = 0.144747 s, Tf = 0.0144747 s, with
/// J = 0.0906129 against Eq. 32's J = 1.23714. Constraints (b) (ωcg = 50 rad/s, the lower bound)
/// and (e) (sup |S| = −15 dB) are active; PM = 46.17°, sup |T| = −29.04 dB.
///
/// Found by `cargo run --release -p delta-pid-examples --example tune_paper -- --search` (a
/// 160³ log-grid scan of the box, 40 runs each of PSO-DE, PSO and DE with NP = 100 and 500
/// generations, then [`polish`] of the best 60 candidates; every route ends here). See
/// `docs/tuning.md`.
pub const BEST_KNOWN: StandardPid = match StandardPid::with_eq23_filter(
    426.1072703147786,
    0.31102663289590193,
    0.144747229893589,
) {
    Ok(pid) => pid,
    Err(_) => panic!("the best known controller is valid"),
};

/// Specs (a)–(e) of the loop `gains` × 1/s² with `freqspec`'s **general** analysis (grid search
/// with refinement, adaptive quadrature: [`LoopSpec::evaluate`]), independent of the closed-form
/// fast path the optimizer uses. Tf is taken from `gains` as given.
///
/// # Errors
/// [`Error::Spec`] for a loop `freqspec` cannot analyse.
pub fn analyse(gains: &StandardPid, spec: &LoopSpec) -> Result<SpecReport, Error> {
    let loop_ = Series::new(*gains, DoubleIntegrator);
    Ok(spec.evaluate(&loop_)?)
}
