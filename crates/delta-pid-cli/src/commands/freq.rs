//! `freq`: specs (a)–(e) of a given controller on the CTC-linearised joint 1/s² (default) or on
//! any plant `--plant NUM/DEN [--delay L]`, with every margin (`allmargin`-like), the peak
//! sensitivities Ms, Mt, the delay margin and closed-loop stability; `--sampled-at HZ` analyses
//! the loop as implemented (Tustin controller, zero-order-hold plant): its specs (a)–(e) through
//! `LoopSpec::evaluate_sampled` and its margins and peaks, on the grid cut at π·fs.

use clap::Args;
use delta_pid::controllers::StandardPid;
use delta_pid::freqspec::{
    ClosedLoopStability, ConstraintKind, Delay, DoubleIntegrator, FreqSpecError, FrequencyGrid,
    FrequencyResponse, LoopMargins, LoopSpec, MarginOptions, Series, SpecReport, Stability,
    TransferFunction, Tustin, ZohPlant, all_margins, nyquist_grid,
};
use delta_pid::tuning::analyse;
use serde_json::json;

use crate::Output;
use crate::args::{ConfigArg, parse_plant, standard_pid};
use crate::commands::controller_choice::{self, BeyondPidArgs, FamilyArg};
use crate::error::CliError;
use crate::limits::show;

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
    /// The plant NUM/DEN as coefficient lists, highest power first (e.g. 1/1,3,3,1 for
    /// 1/(s+1)^3); default the joint 1/s^2.
    #[arg(long, value_name = "NUM/DEN", allow_hyphen_values = true)]
    pub(crate) plant: Option<String>,
    /// Dead time of the plant in seconds (>= 0), exact e^(-sL) (whole samples with --sampled-at).
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub(crate) delay: Option<f64>,
    /// Analyse the sampled loop at this rate (Hz): Tustin controller, zero-order-hold plant; the
    /// specs (a)-(e), margins and peaks of the sampled loop up to the Nyquist frequency.
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub(crate) sampled_at: Option<f64>,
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

/// What `freq` measured: the spec report (absent for a loop without a gain crossover on the
/// grid) and all margins.
struct Analysis {
    report: Option<SpecReport>,
    /// Why there is no report.
    unevaluated: Option<&'static str>,
    margins: LoopMargins,
}

fn flag_error(flag: &str, e: FreqSpecError) -> CliError {
    CliError::Flag {
        flag: flag.into(),
        source: e.into(),
    }
}

/// The spec report of a general loop; `None` when it has no gain crossover on the spec's grid.
fn spec_report<L: FrequencyResponse + ClosedLoopStability>(
    spec: &LoopSpec,
    l: &L,
) -> Result<Option<SpecReport>, CliError> {
    match spec.evaluate(l) {
        Ok(r) => Ok(Some(r)),
        Err(FreqSpecError::NoGainCrossover { .. }) => Ok(None),
        Err(e) => Err(CliError::invalid(e)),
    }
}

fn margins_of<L: FrequencyResponse + ClosedLoopStability>(
    l: &L,
    grid: &FrequencyGrid,
) -> Result<LoopMargins, CliError> {
    all_margins(l, grid, MarginOptions::default()).map_err(CliError::invalid)
}

fn analyse_any(
    args: &FreqArgs,
    gains: &StandardPid,
    spec: &LoopSpec,
) -> Result<Analysis, CliError> {
    let grid = spec.grid();
    let delay = match args.delay {
        Some(d) => Delay::new(d)
            .map_err(|e| flag_error("--delay", e))?
            .seconds(),
        None => 0.0,
    };
    let plant = match &args.plant {
        Some(p) => Some(parse_plant("--plant", p)?),
        None => None,
    };
    if let Some(fs) = args.sampled_at {
        let g = match plant {
            Some(g) => g,
            None => TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).map_err(CliError::invalid)?,
        };
        let c = Tustin::new(*gains, fs).map_err(|e| flag_error("--sampled-at", e))?;
        let g = ZohPlant::new(&g, fs, delay).map_err(|e| {
            let flag = if matches!(e, FreqSpecError::InvalidParameter { name: "delay", .. }) {
                "--delay"
            } else {
                "--sampled-at"
            };
            flag_error(flag, e)
        })?;
        let grid = nyquist_grid(fs, grid.omega_min(), grid.points_per_decade())
            .map_err(|e| flag_error("--sampled-at", e))?;
        let l = Series::new(c, g);
        let (report, unevaluated) = match spec.evaluate_sampled(&l, fs) {
            Ok(r) => (Some(r), None),
            Err(FreqSpecError::NoGainCrossover { .. }) => {
                (None, Some("no gain crossover below the Nyquist frequency"))
            }
            // The rate is too low for the spec's frequencies (ωt or ωs at or above π·fs).
            Err(
                e @ FreqSpecError::InvalidParameter {
                    name: "omega_t" | "omega_s",
                    ..
                },
            ) => return Err(flag_error("--sampled-at", e)),
            // The flat-phase band around the crossover reaches beyond the Nyquist frequency.
            Err(FreqSpecError::InvalidParameter {
                name: "gain_crossover",
                ..
            }) => (
                None,
                Some("the flat-phase band around the gain crossover reaches the Nyquist frequency"),
            ),
            Err(e) => return Err(CliError::invalid(e)),
        };
        return Ok(Analysis {
            report,
            unevaluated,
            margins: margins_of(&l, &grid)?,
        });
    }
    match plant {
        None if args.delay.is_none() => {
            let report = analyse(gains, spec).map_err(crate::args::flag_error(&format!(
                "the controller --kp {} --ti {} --td {} --tf {}",
                show(gains.kp()),
                show(gains.ti()),
                show(gains.td()),
                args.tf.map_or_else(|| "(eq. 23)".to_owned(), show)
            )))?;
            let l = Series::new(*gains, DoubleIntegrator);
            Ok(Analysis {
                report: Some(report),
                unevaluated: None,
                margins: margins_of(&l, &grid)?,
            })
        }
        plant => {
            let g = match plant {
                Some(g) => g,
                None => {
                    TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).map_err(CliError::invalid)?
                }
            };
            if delay > 0.0 {
                let l = Series::new(*gains, g.with_delay(delay).map_err(CliError::invalid)?);
                Ok(Analysis {
                    report: spec_report(spec, &l)?,
                    unevaluated: Some("no gain crossover on the grid"),
                    margins: margins_of(&l, &grid)?,
                })
            } else {
                let l = Series::new(*gains, g);
                Ok(Analysis {
                    report: spec_report(spec, &l)?,
                    unevaluated: Some("no gain crossover on the grid"),
                    margins: margins_of(&l, &grid)?,
                })
            }
        }
    }
}

/// The margin keys of `freq --json`.
fn margins_json(m: &LoopMargins) -> serde_json::Value {
    let finite = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
    json!({
        "gain_margins_db": m
            .gain_margins_db()
            .map(|(db, w)| json!({"db": db, "rad_s": w}))
            .collect::<Vec<_>>(),
        "phase_margins_deg": m
            .phase_margins_deg()
            .map(|(deg, w)| json!({"deg": deg, "rad_s": w}))
            .collect::<Vec<_>>(),
        "delay_margin_s": m.delay_margin.map_or(json!(null), finite),
        "ms": m.ms.magnitude,
        "ms_rad_s": m.ms.omega,
        "mt": m.mt.magnitude,
        "mt_rad_s": m.mt.omega,
        "stability_margin": m.stability_margin(),
        "disk_margin": {
            "alpha": m.disk_margin.alpha,
            "rad_s": m.disk_margin.omega,
            "gain_low": m.disk_margin.gain_range[0],
            "gain_high": finite(m.disk_margin.gain_range[1]),
            "phase_deg": m.disk_margin.phase_deg,
        },
        "stable": m.stability.is_stable(),
        "stability_checked": !matches!(m.stability, Stability::Unknown),
    })
}

/// The margins section of the table.
fn margins_table(m: &LoopMargins) -> String {
    let mut out = String::new();
    let list = |v: Vec<String>| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    out.push_str(&format!(
        "gain margins (dB @ rad/s): {}\n",
        list(
            m.gain_margins_db()
                .map(|(db, w)| format!("{db:.3} @ {w:.4}"))
                .collect()
        )
    ));
    out.push_str(&format!(
        "phase margins (deg @ rad/s): {}\n",
        list(
            m.phase_margins_deg()
                .map(|(d, w)| format!("{d:.3} @ {w:.4}"))
                .collect()
        )
    ));
    match m.delay_margin {
        Some(d) => out.push_str(&format!("delay margin (s): {d:.6}\n")),
        None => out.push_str("delay margin (s): none (no gain crossover)\n"),
    }
    out.push_str(&format!(
        "Ms = sup|S| = {:.4} at {:.4} rad/s (1/Ms = {:.4}); Mt = sup|T| = {:.4} at {:.4} rad/s\n",
        m.ms.magnitude,
        m.ms.omega,
        m.stability_margin(),
        m.mt.magnitude,
        m.mt.omega
    ));
    out.push_str(&format!(
        "disk margin alpha = {:.4}: gain [{:.4}, {:.4}], phase +/-{:.3} deg\n",
        m.disk_margin.alpha,
        m.disk_margin.gain_range[0],
        m.disk_margin.gain_range[1],
        m.disk_margin.phase_deg
    ));
    out.push_str(&format!(
        "closed loop: {}\n",
        match m.stability {
            Stability::Stable { .. } => "stable",
            Stability::Unstable { .. } => "UNSTABLE",
            Stability::Unknown => "not verified",
        }
    ));
    out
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
    let a = analyse_any(args, &gains, &spec)?;
    let general = args.plant.is_some() || args.delay.is_some() || args.sampled_at.is_some();
    if args.json {
        let mut v = match &a.report {
            Some(r) => report_json(&gains, r),
            None => json!({
                "kp": gains.kp(),
                "ti": gains.ti(),
                "td": gains.td(),
                "tf": gains.tf(),
                "feasible": null,
            }),
        };
        if let (Some(obj), serde_json::Value::Object(extra)) =
            (v.as_object_mut(), margins_json(&a.margins))
        {
            obj.extend(extra);
            if general {
                obj.insert(
                    "plant".into(),
                    json!({
                        "plant": args.plant.as_deref().unwrap_or("1/1,0,0"),
                        "delay_s": args.delay.unwrap_or(0.0),
                        "sampled_at_hz": args.sampled_at,
                    }),
                );
            }
        }
        return Ok(format!("{v}\n"));
    }
    if !general {
        // The paper's loop: today's table.
        return Ok(report_table(
            &gains,
            a.report
                .as_ref()
                .expect("the 1/s^2 loop always has a report"),
            &spec,
        ));
    }
    let mut out = match &a.report {
        Some(r) => report_table(&gains, r, &spec).replacen(
            "plant 1/s^2",
            &format!(
                "plant {}{}{}",
                args.plant.as_deref().unwrap_or("1/1,0,0"),
                args.delay.map_or(String::new(), |d| format!(" e^(-{d} s)")),
                args.sampled_at
                    .map_or(String::new(), |f| format!(", sampled at {f} Hz"))
            ),
            1,
        ),
        None => format!(
            "controller Kp = {}, Ti = {} s, Td = {} s, Tf = {} s; plant {}{}{}\n\
             (specs (a)-(e) not evaluated: {})\n",
            gains.kp(),
            gains.ti(),
            gains.td(),
            gains.tf(),
            args.plant.as_deref().unwrap_or("1/1,0,0"),
            args.delay.map_or(String::new(), |d| format!(" e^(-{d} s)")),
            args.sampled_at
                .map_or(String::new(), |f| format!(", sampled at {f} Hz")),
            a.unevaluated.unwrap_or("no gain crossover on the grid")
        ),
    };
    out.push_str(&margins_table(&a.margins));
    Ok(out)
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
