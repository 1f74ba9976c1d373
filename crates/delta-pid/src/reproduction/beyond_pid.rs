//! A comparison beyond the paper (issue 12): the PIDs of the paper, the linear ADRC and the
//! fractional-order PID under the same specs (a)–(e), the same flat-phase cost J (eq. 24) and
//! the same tracking scenarios (Table IV nominal, Table VI robustness, and a 0.3 kg load on the
//! plant with the controller's model kept at Table I's 0.1 kg).
//!
//! Rows ([`beyond_pid`]): Eq. 32; the best known PID of eq. 29 ([`BEST_KNOWN`]); the baseline of
//! ref. \[2\]; the ADRC tuned by flat phase ([`AdrcBandwidths`] × [`adrc_flat_phase`]) with each
//! reference variant; a hand-picked ADRC (ωc = 40, ωo = 200 rad/s, reference derivatives); the
//! FOPID tuned by flat phase ([`FopidGains`] × [`fopid_flat_phase`]). With [`TrackingTuning`]
//! ([`beyond_pid_study`]) four more: the PID tuned for tracking (given, or tuned here on
//! [`Eq23Pid`]), the ADRC tuned for tracking with each reference variant ([`JointAdrc`]) and the
//! FOPID tuned for tracking ([`JointFopid`]), each by [`tune_best_of`] of the nominal
//! [`Tracking`] objective under specs (a)–(e) (the PID's set-up of `reproduction::tracking`).
//! Every row also carries its loop's frequency response and its Cartesian error over time
//! (nominal and Table VI), for the figures. Caveats the numbers carry:
//!
//! * the PIDs run as in the paper, without feed-forward ([`FeedForward::None`]); the ADRC's
//!   [`AdrcReference::Derivatives`] variant feeds θ̇d and θ̈d through its own law, which is why
//!   its nominal error nearly vanishes — compare it with the PIDs under noise, disturbance and
//!   load rather than nominally;
//! * the FOPID's closed-loop stability is decided by `freqspec`'s Nyquist criterion (the loop is
//!   not rational); its row is marked `verified` when that criterion reached a verdict (a
//!   [`Stability::Unknown`](crate::freqspec::Stability::Unknown) would count as a violation).
//!
//! [`FeedForward::None`]: crate::control::FeedForward::None

use crate::Error;
use crate::control::AdrcReference;
use crate::controllers::{LinearAdrc, OustaloupBand, StandardPid, angel_viola_2018};
use crate::dynamics::DeltaParameters;
use crate::freqspec::{
    DoubleIntegrator, FrequencyResponse, LogSpace, LoopPoint, LoopSpec, Series, SpecReport,
};
use crate::simulation::{Controller, JointController, Scenario, SimulationResult};
use crate::swarm_opt::AnyAlgorithm;
use crate::tuning::{
    AdrcBandwidths, Aggregate, BEST_KNOWN, Eq23Pid, FopidGains, GainBounds, JointAdrc, JointFopid,
    SearchScale, Tracking, TrackingScenario, TuningProblem, adrc_flat_phase, fopid_flat_phase,
    tune_best_of, tune_problem,
};

/// The plant's load mass of the heavy-load column (kg; the controller's model keeps 0.1 kg).
pub const HEAVY_LOAD_KG: f64 = 0.3;

/// One controller of the comparison.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BeyondPidRow {
    /// A short label.
    pub label: &'static str,
    /// The controller's parameters, by name (`kp`, `ti`, …; `wc`, `wo`, `b0`; `lambda`, `mu`).
    pub parameters: Vec<(&'static str, f64)>,
    /// Specs (a)–(e) and J of the loop with 1/s² (general analysis).
    pub report: SpecReport,
    /// Whether closed-loop stability was verified (Routh–Hurwitz for the rational loops, the
    /// Nyquist criterion for the FOPID).
    pub verified: bool,
    /// RMS of Xd − X (mm, x y z), Table IV scenario.
    pub nominal_rms_mm: [f64; 3],
    /// RMS (mm), Table VI scenario (noise and disturbance).
    pub robustness_rms_mm: [f64; 3],
    /// RMS (mm), Table VI inputs with a [`HEAVY_LOAD_KG`] load on the plant.
    pub heavy_load_rms_mm: [f64; 3],
    /// How the row was obtained: `paper`, `flat-phase`, `hand-picked` or `tracking`.
    pub tuned_by: &'static str,
    /// For a row tuned for tracking: the tracking objective's value, the nominal RMS Cartesian
    /// error √((e_x² + e_y² + e_z²)/3) (mm) of the full simulation.
    pub tracking_rms_mm: Option<f64>,
    /// The controller (for the figures).
    #[serde(skip)]
    pub controller: JointController,
    /// Its loop with 1/s² on [`FREQUENCY_GRID`]: (ω rad/s, |L| dB, phase of L deg, |S| dB,
    /// |T| dB).
    #[serde(skip)]
    pub frequency: Vec<[f64; 5]>,
    /// |Xd − X| (mm) over time (s) every [`ERROR_STRIDE`] ticks, nominal then Table VI.
    #[serde(skip)]
    pub error_mm: [Vec<(f64, f64)>; 2],
}

/// The figures' frequencies: 250 points from 10⁻¹ to 10⁴ rad/s, log-spaced.
pub const FREQUENCY_GRID: (f64, f64, usize) = (-1.0, 4.0, 250);

/// The error curves keep one tick in this many (10 ms at 1 kHz).
pub const ERROR_STRIDE: usize = 10;

/// The tracking-tuned rows of [`beyond_pid_study`]: [`tune_best_of`] of the nominal [`Tracking`]
/// objective (surrogate on; every reported RMS from the full simulation) from `seed`, `restarts`
/// runs of `generations` generations each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingTuning {
    /// The first run's seed.
    pub seed: u64,
    /// Generations per run.
    pub generations: usize,
    /// Independent runs, the best kept.
    pub restarts: usize,
    /// The PID tuned for tracking, when the caller has it (`reproduce`'s tracking section);
    /// `None` tunes it here ([`Eq23Pid`] on the paper's box, log scale).
    pub pid: Option<StandardPid>,
}

fn loop_points<L: FrequencyResponse>(l: &L) -> Vec<[f64; 5]> {
    let (lo, hi, n) = FREQUENCY_GRID;
    LogSpace::new(lo, hi, n)
        .map(|grid| {
            grid.filter_map(|w| LoopPoint::at(l, w).ok())
                .map(|p| {
                    [
                        p.omega,
                        p.magnitude_db(),
                        p.phase_deg(),
                        p.sensitivity_db(),
                        p.complementary_sensitivity_db(),
                    ]
                })
                .collect()
        })
        .unwrap_or_default()
}

/// The loop of `c` with 1/s² on [`FREQUENCY_GRID`] (see [`BeyondPidRow::frequency`]).
#[must_use]
pub fn frequency_response(c: &JointController) -> Vec<[f64; 5]> {
    match *c {
        JointController::Pid(p) => loop_points(&Series::new(p.gains(), DoubleIntegrator)),
        JointController::Fopid { gains, .. } => loop_points(&Series::new(gains, DoubleIntegrator)),
        JointController::Adrc { design, .. } => loop_points(&Series::new(design, DoubleIntegrator)),
    }
}

fn error_curve(run: &SimulationResult) -> Vec<(f64, f64)> {
    run.series.as_ref().map_or_else(Vec::new, |s| {
        s.rows()
            .iter()
            .step_by(ERROR_STRIDE)
            .map(|r| (r.time, r.position_error().norm() * 1e3))
            .collect()
    })
}

/// The comparison under `spec`, the ADRC and FOPID tuned by `algorithm` with `seed` over
/// `generations` generations (flat phase only: [`beyond_pid_study`] without tracking rows).
///
/// # Errors
/// A tuning, analysis or simulation error.
pub fn beyond_pid(
    spec: &LoopSpec,
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
) -> Result<Vec<BeyondPidRow>, Error> {
    beyond_pid_study(spec, algorithm, seed, generations, None)
}

/// The loop's spec report and whether its stability was verified (a verdict reached).
fn analysed(spec: &LoopSpec, c: &JointController) -> Result<(SpecReport, bool), Error> {
    let report = match *c {
        JointController::Pid(p) => spec.evaluate(&Series::new(p.gains(), DoubleIntegrator))?,
        JointController::Fopid { gains, .. } => {
            spec.evaluate(&Series::new(gains, DoubleIntegrator))?
        }
        JointController::Adrc { design, .. } => {
            spec.evaluate(&Series::new(design, DoubleIntegrator))?
        }
    };
    let verified = !matches!(report.stability, crate::freqspec::Stability::Unknown);
    Ok((report, verified))
}

fn parameters(c: &JointController) -> Vec<(&'static str, f64)> {
    match *c {
        JointController::Pid(p) => {
            let g = p.gains();
            vec![
                ("kp", g.kp()),
                ("ki", g.ki()),
                ("kd", g.kd()),
                ("tf", g.tf()),
            ]
        }
        JointController::Fopid { gains: c, .. } => vec![
            ("kp", c.kp()),
            ("ki", c.ki()),
            ("kd", c.kd()),
            ("lambda", c.lambda()),
            ("mu", c.mu()),
            ("tf", c.tf()),
        ],
        JointController::Adrc { design: a, .. } => {
            vec![("wc", a.omega_c()), ("wo", a.omega_o()), ("b0", a.b0())]
        }
    }
}

/// [`beyond_pid`] and, with `tracking`, the four tracking-tuned rows (module docs), in this
/// order: Eq. 32, the best known PID, \[2\], the flat-phase ADRC (r; r, ṙ, r̈), the hand-picked
/// ADRC, the flat-phase FOPID; then the tracking-tuned PID, ADRC (r; r, ṙ, r̈) and FOPID.
///
/// # Errors
/// A tuning, analysis or simulation error.
pub fn beyond_pid_study(
    spec: &LoopSpec,
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
    tracking: Option<TrackingTuning>,
) -> Result<Vec<BeyondPidRow>, Error> {
    let heavy = Scenario::mass_mismatch(DeltaParameters::paper().with_load_mass(HEAVY_LOAD_KG)?);
    let scenarios = [
        Scenario::nominal().with_series(true),
        Scenario::robustness().with_series(true),
        heavy,
    ];
    let row = |label, tuned_by, c: JointController, tracking_rms_mm| {
        let (report, verified) = analysed(spec, &c)?;
        let nominal = scenarios[0].run_joint_controller(&c)?;
        let robustness = scenarios[1].run_joint_controller(&c)?;
        let heavy = scenarios[2].run_joint_controller(&c)?;
        Ok::<_, Error>(BeyondPidRow {
            label,
            parameters: parameters(&c),
            report,
            verified,
            nominal_rms_mm: nominal.metrics.rms_position_mm,
            robustness_rms_mm: robustness.metrics.rms_position_mm,
            heavy_load_rms_mm: heavy.metrics.rms_position_mm,
            tuned_by,
            tracking_rms_mm,
            controller: c,
            frequency: frequency_response(&c),
            error_mm: [error_curve(&nominal), error_curve(&robustness)],
        })
    };
    let adrc_of = |design, reference| JointController::Adrc { design, reference };
    let mut rows = vec![
        row("PID eq. 32", "paper", Controller::RobustPid.into(), None)?,
        row(
            "PID best known (eq. 29)",
            "flat-phase",
            Controller::Standard(BEST_KNOWN).into(),
            None,
        )?,
        row(
            "PID ref. [2]",
            "paper",
            Controller::Parallel(angel_viola_2018()).into(),
            None,
        )?,
    ];
    let adrc = tune_problem(
        &TuningProblem::with(AdrcBandwidths::default(), adrc_flat_phase(*spec)),
        algorithm,
        seed,
        generations,
    )?;
    rows.push(row(
        "ADRC flat-phase, r only",
        "flat-phase",
        adrc_of(adrc.gains, AdrcReference::Position),
        None,
    )?);
    rows.push(row(
        "ADRC flat-phase, r, r', r''",
        "flat-phase",
        adrc_of(adrc.gains, AdrcReference::Derivatives),
        None,
    )?);
    rows.push(row(
        "ADRC wc 40, wo 200, r, r', r''",
        "hand-picked",
        adrc_of(
            LinearAdrc::new(40.0, 200.0, 1.0)?,
            AdrcReference::Derivatives,
        ),
        None,
    )?);
    let fopid = tune_problem(
        &TuningProblem::with(FopidGains::default(), fopid_flat_phase(*spec)),
        algorithm,
        seed,
        generations,
    )?;
    rows.push(row(
        "FOPID flat-phase",
        "flat-phase",
        JointController::Fopid {
            gains: fopid.gains,
            band: OustaloupBand::DELTA_1KHZ,
        },
        None,
    )?);
    let Some(t) = tracking else {
        return Ok(rows);
    };
    let objective = Tracking::new(*spec, &[TrackingScenario::Nominal], Aggregate::Mean)?;
    let tuned = |label, c: JointController, cost| row(label, "tracking", c, Some(cost));
    let pid = match t.pid {
        Some(p) => p,
        None => {
            let p = TuningProblem::with(
                Eq23Pid::new(GainBounds::paper(), SearchScale::Logarithmic),
                objective.clone(),
            );
            tune_best_of(&p, algorithm, t.seed, t.generations, t.restarts)?.gains
        }
    };
    let pid_cost = crate::tuning::TuningObjective::report(&objective, &pid)?.cost;
    rows.push(tuned(
        "PID tracking-tuned",
        Controller::Standard(pid).into(),
        pid_cost,
    )?);
    for (label, reference) in [
        ("ADRC tracking-tuned, r only", AdrcReference::Position),
        (
            "ADRC tracking-tuned, r, r', r''",
            AdrcReference::Derivatives,
        ),
    ] {
        let p = TuningProblem::with(
            JointAdrc::new(AdrcBandwidths::default(), reference),
            objective.clone(),
        );
        let o = tune_best_of(&p, algorithm, t.seed, t.generations, t.restarts)?;
        rows.push(tuned(label, o.gains, o.report.cost)?);
    }
    let p = TuningProblem::with(JointFopid::default(), objective.clone());
    let o = tune_best_of(&p, algorithm, t.seed, t.generations, t.restarts)?;
    rows.push(tuned("FOPID tracking-tuned", o.gains, o.report.cost)?);
    Ok(rows)
}
