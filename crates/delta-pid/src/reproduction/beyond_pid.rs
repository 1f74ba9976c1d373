//! A comparison beyond the paper (issue 12): the PIDs of the paper, the linear ADRC and the
//! fractional-order PID under the same specs (a)–(e), the same flat-phase cost J (eq. 24) and
//! the same tracking scenarios (Table IV nominal, Table VI robustness, and a 0.3 kg load on the
//! plant with the controller's model kept at Table I's 0.1 kg).
//!
//! Rows ([`beyond_pid`]): Eq. 32; the best known PID of eq. 29 ([`BEST_KNOWN`]); the baseline of
//! ref. \[2\]; the ADRC tuned by flat phase ([`AdrcBandwidths`] × [`adrc_flat_phase`]) with each
//! reference variant; a hand-picked ADRC (ωc = 40, ωo = 200 rad/s, reference derivatives); the
//! FOPID tuned by flat phase ([`FopidGains`] × [`fopid_flat_phase`]). Caveats the numbers carry:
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
use crate::controllers::{LinearAdrc, OustaloupBand, angel_viola_2018};
use crate::dynamics::DeltaParameters;
use crate::freqspec::{DoubleIntegrator, LoopSpec, Series, SpecReport};
use crate::simulation::{Controller, JointController, Scenario};
use crate::swarm_opt::AnyAlgorithm;
use crate::tuning::{
    AdrcBandwidths, BEST_KNOWN, FopidGains, TuningProblem, adrc_flat_phase, fopid_flat_phase,
    tune_problem,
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
}

/// The comparison under `spec`, the ADRC and FOPID tuned by `algorithm` with `seed` over
/// `generations` generations.
///
/// # Errors
/// A tuning, analysis or simulation error.
pub fn beyond_pid(
    spec: &LoopSpec,
    algorithm: AnyAlgorithm,
    seed: u64,
    generations: usize,
) -> Result<Vec<BeyondPidRow>, Error> {
    let heavy = Scenario::mass_mismatch(DeltaParameters::paper().with_load_mass(HEAVY_LOAD_KG)?);
    let scenarios = [Scenario::nominal(), Scenario::robustness(), heavy];
    let row = |label, parameters, report: SpecReport, verified, c: JointController| {
        let rms = |s: &Scenario| {
            s.run_joint_controller(&c)
                .map(|r| r.metrics.rms_position_mm)
        };
        Ok::<_, Error>(BeyondPidRow {
            label,
            parameters,
            report,
            verified,
            nominal_rms_mm: rms(&scenarios[0])?,
            robustness_rms_mm: rms(&scenarios[1])?,
            heavy_load_rms_mm: rms(&scenarios[2])?,
        })
    };
    let pid = |label, c: Controller| {
        let g = c.gains();
        let report = spec.evaluate(&Series::new(g, DoubleIntegrator))?;
        let params = vec![
            ("kp", g.kp()),
            ("ki", g.ki()),
            ("kd", g.kd()),
            ("tf", g.tf()),
        ];
        row(label, params, report, true, JointController::Pid(c))
    };
    let adrc_row = |label, a: LinearAdrc, reference| {
        let report = spec.evaluate(&Series::new(a, DoubleIntegrator))?;
        let params = vec![("wc", a.omega_c()), ("wo", a.omega_o()), ("b0", a.b0())];
        row(
            label,
            params,
            report,
            true,
            JointController::Adrc {
                design: a,
                reference,
            },
        )
    };
    let mut rows = vec![
        pid("PID eq. 32", Controller::RobustPid)?,
        pid("PID best known (eq. 29)", Controller::Standard(BEST_KNOWN))?,
        pid("PID ref. [2]", Controller::Parallel(angel_viola_2018()))?,
    ];
    let adrc = tune_problem(
        &TuningProblem::with(AdrcBandwidths::default(), adrc_flat_phase(*spec)),
        algorithm,
        seed,
        generations,
    )?;
    rows.push(adrc_row(
        "ADRC flat-phase, r only",
        adrc.gains,
        AdrcReference::Position,
    )?);
    rows.push(adrc_row(
        "ADRC flat-phase, r, r', r''",
        adrc.gains,
        AdrcReference::Derivatives,
    )?);
    rows.push(adrc_row(
        "ADRC wc 40, wo 200, r, r', r''",
        LinearAdrc::new(40.0, 200.0, 1.0)?,
        AdrcReference::Derivatives,
    )?);
    let fopid = tune_problem(
        &TuningProblem::with(FopidGains::default(), fopid_flat_phase(*spec)),
        algorithm,
        seed,
        generations,
    )?;
    let c = fopid.gains;
    let params = vec![
        ("kp", c.kp()),
        ("ki", c.ki()),
        ("kd", c.kd()),
        ("lambda", c.lambda()),
        ("mu", c.mu()),
        ("tf", c.tf()),
    ];
    let verified = !matches!(fopid.report.stability, crate::freqspec::Stability::Unknown);
    rows.push(row(
        "FOPID flat-phase",
        params,
        fopid.report,
        verified,
        JointController::Fopid {
            gains: c,
            band: OustaloupBand::DELTA_1KHZ,
        },
    )?);
    Ok(rows)
}
