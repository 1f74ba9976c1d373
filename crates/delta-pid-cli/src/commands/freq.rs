//! `freq`: specs (a)–(e) of a given controller on the CTC-linearised joint 1/s².

use clap::Args;
use delta_pid::controllers::StandardPid;
use delta_pid::freqspec::{ConstraintKind, LoopSpec, SpecReport};
use delta_pid::tuning::analyse;
use serde_json::json;

use crate::Output;
use crate::args::{ConfigArg, standard_pid};
use crate::commands::controller_choice::{self, BeyondPidArgs, FamilyArg};
use crate::error::CliError;

/// Arguments of `freq`.
#[derive(Debug, Args)]
pub(crate) struct FreqArgs {
    /// Proportional gain Kp (> 0; PID and FOPID).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) kp: Option<f64>,
    /// Integral time Ti in seconds (> 0; `inf` for no integral action; PID).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) ti: Option<f64>,
    /// Derivative time Td in seconds (>= 0; 0 for no derivative action; PID).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) td: Option<f64>,
    /// Output filter time constant Tf in seconds (>= 0, 0 only with --td 0); default
    /// min(Ti, Td)/10 (eq. 23).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) tf: Option<f64>,
    /// Print one JSON object {"gain_crossover_rad_s", "phase_margin_deg", "t_at_wt_db",
    /// "s_at_ws_db", "t_max_db", "s_max_db", "cost", "feasible", ...} instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
    /// The specs (a)-(e) to check against (`[spec]`).
    #[command(flatten)]
    pub(crate) config: ConfigArg,
    /// `--controller pid|fopid|adrc`.
    #[command(flatten)]
    pub(crate) family: FamilyArg,
    /// The FOPID's and the ADRC's parameters.
    #[command(flatten)]
    pub(crate) beyond: BeyondPidArgs,
}

/// `delta-pid freq`.
pub(crate) fn run(args: &FreqArgs) -> Output {
    if let Some(out) = controller_choice::freq(args)? {
        return Ok(out);
    }
    let (Some(kp), Some(ti), Some(td)) = (args.kp, args.ti, args.td) else {
        return Err(CliError::Usage("the PID needs --kp, --ti and --td".into()));
    };
    let gains = standard_pid(kp, ti, td, args.tf)?;
    let spec = args.config.load()?.spec;
    let r = analyse(&gains, &spec).map_err(CliError::invalid)?;
    if args.json {
        return Ok(format!("{}\n", report_json(&gains, &r)));
    }
    Ok(report_table(&gains, &r, &spec))
}

/// The JSON object shared by `freq` and `tune`.
pub(crate) fn report_json(gains: &StandardPid, r: &SpecReport) -> serde_json::Value {
    json!({
        "kp": gains.kp(),
        "ti": gains.ti(),
        "td": gains.td(),
        "tf": gains.tf(),
        "gain_crossover_rad_s": r.gain_crossover,
        "phase_margin_deg": r.phase_margin_deg,
        "t_at_wt_db": r.t_at_wt_db,
        "s_at_ws_db": r.s_at_ws_db,
        "t_max_db": r.t_max_db,
        "t_max_rad_s": r.t_max_omega,
        "s_max_db": r.s_max_db,
        "s_max_rad_s": r.s_max_omega,
        "cost": r.cost,
        "feasible": r.feasible(),
    })
}

/// The readable table shared by `freq` and `tune`.
pub(crate) fn report_table(gains: &StandardPid, r: &SpecReport, spec: &LoopSpec) -> String {
    let [wl, wh] = spec.crossover_range();
    let (wt, mt) = spec.noise_attenuation();
    let (ws, ms) = spec.disturbance_rejection();
    let ok = |b: bool| if b { "ok" } else { "VIOLATED" };
    // By kind, not by position: the report's constraint list is open to more kinds.
    let holds = |kind| r.constraint(kind).is_some_and(|c| c.satisfied());
    let mut out = format!(
        "controller C(s) = Kp (1 + 1/(Ti s) + Td s)/(Tf s + 1), plant 1/s^2\n  \
         Kp = {}, Ti = {} s, Td = {} s, Tf = {} s\n",
        gains.kp(),
        gains.ti(),
        gains.td(),
        gains.tf()
    );
    let mut line = |label: String, value: String, check: String| {
        out.push_str(format!("{label:<36} {value:>12} {check}").trim_end());
        out.push('\n');
    };
    line(
        "flat-phase cost J (eq. 24)".into(),
        format!("{:.6}", r.cost),
        String::new(),
    );
    line(
        "(a) phase margin (deg)".into(),
        format!("{:.3}", r.phase_margin_deg),
        format!(
            "  >= {} {}",
            spec.phase_margin_deg(),
            ok(holds(ConstraintKind::PhaseMargin))
        ),
    );
    line(
        "(b) gain crossover (rad/s)".into(),
        format!("{:.3}", r.gain_crossover),
        format!(
            "  in [{wl}, {wh}] {}",
            ok(holds(ConstraintKind::GainCrossoverLow) && holds(ConstraintKind::GainCrossoverHigh))
        ),
    );
    line(
        format!("(d) |T(j{wt})| (dB)"),
        format!("{:.3}", r.t_at_wt_db),
        String::new(),
    );
    line(
        format!("    sup |T| over w >= {wt} (dB)"),
        format!("{:.3}", r.t_max_db),
        format!("  <= {mt} {}", ok(holds(ConstraintKind::NoiseAttenuation))),
    );
    line(
        format!("(e) |S(j{ws})| (dB)"),
        format!("{:.3}", r.s_at_ws_db),
        String::new(),
    );
    line(
        format!("    sup |S| over w <= {ws} (dB)"),
        format!("{:.3}", r.s_max_db),
        format!(
            "  <= {ms} {}",
            ok(holds(ConstraintKind::DisturbanceRejection))
        ),
    );
    line(
        "closed-loop stability margin".into(),
        format!("{:.6}", r.stability.constraint_margin()),
        format!("  > 0 {}", ok(holds(ConstraintKind::ClosedLoopStability))),
    );
    out.push_str(&format!(
        "feasible: {}\n",
        if r.feasible() { "yes" } else { "no" }
    ));
    out
}
