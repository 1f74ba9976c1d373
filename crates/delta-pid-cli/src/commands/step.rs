//! `step`: closed-loop reference and load-disturbance step responses of a PID on any rational
//! plant (a delay through its Padé approximant): rise time, overshoot, settling time, IAE, peak,
//! final value, closed-loop poles; optionally the time series as CSV.

use std::fmt::Write as _;

use clap::Args;
use delta_pid::controllers::StandardPid;
use delta_pid::freqspec::{
    FreqSpecError, StepMetrics, StepOptions, StepResponse, TransferFunction, load_disturbance_step,
    reference_step,
};
use serde_json::{Value, json};

use crate::Output;
use crate::args::standard_pid;
use crate::error::CliError;

/// Arguments of `step`.
#[derive(Debug, Args)]
pub(crate) struct StepArgs {
    /// Plant G(s) = NUM/DEN, coefficient lists highest power first, comma-separated
    /// (`--plant 1/1,3,3,1` is 1/(s+1)^3); default 1/s^2 (the paper's joint, eq. 20).
    #[arg(long, default_value = "1/1,0,0", value_name = "NUM/DEN")]
    pub(crate) plant: String,
    /// Input delay L in seconds (>= 0): G(s) e^{-sL}, with e^{-sL} replaced by its Padé
    /// approximant of order --pade.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub(crate) delay: f64,
    /// Order of the Padé approximant of the delay (0-12).
    #[arg(long, default_value_t = 6)]
    pub(crate) pade: usize,
    /// Proportional gain Kp (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) kp: f64,
    /// Integral time Ti in seconds (> 0; `inf` for no integral action).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) ti: f64,
    /// Derivative time Td in seconds (>= 0; 0 for no derivative action).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) td: f64,
    /// Output filter time constant Tf in seconds (>= 0, 0 only with --td 0); default
    /// min(Ti, Td)/10 (eq. 23).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) tf: Option<f64>,
    /// Simulated time in seconds (> 0); default 20/sigma (sigma the slowest closed-loop decay
    /// rate), extended until the reference response has settled.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) horizon: Option<f64>,
    /// Write the time series (t_s, y_reference, y_load_disturbance) as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) csv: Option<std::path::PathBuf>,
    /// Print one JSON object {"plant", "controller", "stable", "closed_loop_poles", "horizon_s",
    /// "reference", "load_disturbance"} instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

/// `delta-pid step`.
pub(crate) fn run(args: &StepArgs) -> Output {
    let plant = crate::args::parse_plant("--plant", &args.plant)?;
    let flag = |name: &str| {
        let name = name.to_owned();
        move |e: FreqSpecError| CliError::Flag {
            flag: name,
            source: e.into(),
        }
    };
    let pade = TransferFunction::pade(args.delay, args.pade).map_err(|e| match e {
        FreqSpecError::InvalidParameter { name: "order", .. } => flag("--pade")(e),
        _ => flag("--delay")(e),
    })?;
    let delayed = plant.series(&pade).map_err(CliError::invalid)?;
    let gains = standard_pid(args.kp, args.ti, args.td, args.tf)?;
    let controller = TransferFunction::from_pid(gains).map_err(CliError::invalid)?;
    let mut options = StepOptions::new();
    if let Some(h) = args.horizon {
        options = options.horizon(h).map_err(flag("--horizon"))?;
    }
    // A stable loop whose discretisation overflows: the horizon is to blame (bad input).
    let failed = |e: FreqSpecError| match e {
        FreqSpecError::InvalidParameter {
            name: "horizon", ..
        } => flag("--horizon")(e),
        _ => CliError::failed(e),
    };
    let reference = reference_step(&controller, &delayed, &options).map_err(failed)?;
    // The same horizon for both responses (each on its own grid; the CSV evaluates the
    // disturbance response exactly at the reference's sample times).
    let same_horizon = StepOptions::new()
        .horizon(reference.horizon())
        .map_err(CliError::failed)?;
    let disturbance =
        load_disturbance_step(&controller, &delayed, &same_horizon).map_err(failed)?;
    let (mr, md) = (
        reference.metrics().map_err(CliError::failed)?,
        disturbance.metrics().map_err(CliError::failed)?,
    );
    if let Some(path) = &args.csv {
        write_csv(path, &reference, &disturbance)?;
    }
    if args.json {
        let poles: Vec<Value> = reference
            .poles()
            .iter()
            .map(|p| json!({"re": p.re, "im": p.im}))
            .collect();
        let out = json!({
            "plant": {
                "numerator": plant.numerator(),
                "denominator": plant.denominator(),
                "delay_s": args.delay,
                "pade_order": args.pade,
            },
            "controller": controller_json(&gains),
            "stable": reference.is_stable(),
            "closed_loop_poles": poles,
            "horizon_s": reference.horizon(),
            "samples": reference.time().len() - 1,
            "load_disturbance_samples": disturbance.time().len() - 1,
            "reference": metrics_json(&mr),
            "load_disturbance": metrics_json(&md),
        });
        return Ok(format!("{out}\n"));
    }
    Ok(table(args, &plant, &gains, &reference, &mr, &md))
}

fn controller_json(g: &StandardPid) -> Value {
    json!({"kp": g.kp(), "ti": g.ti(), "td": g.td(), "tf": g.tf()})
}

fn metrics_json(m: &StepMetrics) -> Value {
    json!({
        "final_value": m.final_value,
        "peak": m.peak,
        "peak_time_s": m.peak_time,
        "rise_time_s": m.rise_time,
        "overshoot_percent": m.overshoot_percent,
        "settling_time_s": m.settling_time,
        "iae": m.iae,
        "integral_error": m.integral_error,
    })
}

fn write_csv(
    path: &std::path::Path,
    reference: &StepResponse,
    disturbance: &StepResponse,
) -> Result<(), CliError> {
    let mut csv = String::from("t_s,y_reference,y_load_disturbance\n");
    for (t, yr) in reference.time().iter().zip(reference.output()) {
        let _ = writeln!(csv, "{t},{yr},{}", disturbance.output_at(*t));
    }
    std::fs::write(path, csv).map_err(CliError::io(path))
}

fn table(
    args: &StepArgs,
    plant: &TransferFunction,
    g: &StandardPid,
    reference: &StepResponse,
    mr: &StepMetrics,
    md: &StepMetrics,
) -> String {
    let list = |p: &[f64]| {
        p.iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = format!(
        "plant G(s) = [{}]/[{}] (highest power first)",
        list(plant.numerator()),
        list(plant.denominator())
    );
    if args.delay > 0.0 {
        let _ = write!(out, " * exp(-{} s), Pade order {}", args.delay, args.pade);
    }
    let _ = writeln!(
        out,
        "\ncontroller C(s) = Kp (1 + 1/(Ti s) + Td s)/(Tf s + 1)\n  Kp = {}, Ti = {} s, Td = {} s, Tf = {} s",
        g.kp(),
        g.ti(),
        g.td(),
        g.tf()
    );
    let max_re = reference.max_real_part();
    let _ = writeln!(
        out,
        "closed loop: {} poles, stable (largest real part {max_re:.6}), horizon {:.4} s",
        reference.poles().len(),
        reference.horizon()
    );
    let opt = |v: Option<f64>, digits: usize| match v {
        Some(x) => format!("{x:.digits$}"),
        None => "-".into(),
    };
    let _ = writeln!(
        out,
        "{:<28} {:>16} {:>16}",
        "", "reference step", "load step"
    );
    let mut row = |label: &str, a: String, b: String| {
        let _ = writeln!(out, "{label:<28} {a:>16} {b:>16}");
    };
    row(
        "rise time 10-90% (s)",
        opt(mr.rise_time, 5),
        opt(md.rise_time, 5),
    );
    row(
        "overshoot (%)",
        opt(mr.overshoot_percent, 4),
        opt(md.overshoot_percent, 4),
    );
    row(
        "settling time 2% (s)",
        opt(mr.settling_time, 5),
        opt(md.settling_time, 5),
    );
    row("peak", format!("{:.6}", mr.peak), format!("{:.6}", md.peak));
    row(
        "peak time (s)",
        format!("{:.5}", mr.peak_time),
        format!("{:.5}", md.peak_time),
    );
    row(
        "final value",
        format!("{:.6}", mr.final_value),
        format!("{:.6}", md.final_value),
    );
    row(
        "IAE (about the final value)",
        format!("{:.6}", mr.iae),
        format!("{:.6}", md.iae),
    );
    out
}
