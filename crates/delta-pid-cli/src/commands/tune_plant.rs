//! `tune --plant NUM/DEN [--delay L] --form p|pi|pd|pid --spec LIST --objective ...` (flat-phase,
//! load-iae, step-iae, load-itae, step-itae): a P, PI, PD or PID for any SISO plant
//! G(s) = N(s)/D(s)·e^{−sL} under specs chosen from a menu (`delta_pid::tuning::plant_problem`,
//! issue 11).
//!
//! The spec syntax (`--spec`, comma-separated, each item at most once):
//!
//! | item | meaning |
//! | --- | --- |
//! | `pm>=DEG` | phase margin ≥ DEG degrees at every gain crossover |
//! | `gm>=DB` | gain margin ≥ DB dB at every phase crossover |
//! | `wc=LO..HI` | every gain crossover in [LO, HI] rad/s |
//! | `ms<=M` | peak sensitivity sup \|S\| ≤ M |
//! | `mt<=M` | peak complementary sensitivity sup \|T\| ≤ M |
//! | `t@W<=DB` | the paper's (d): sup over ω ≥ W of \|T\| ≤ DB dB |
//! | `s@W<=DB` | the paper's (e): sup over ω ≤ W of \|S\| ≤ DB dB |
//! | `flat@DEC<=DEG` | phase within ±DEG degrees of its value at ωc over DEC decades centred on ωc |

use clap::ValueEnum;
use delta_pid::freqspec::{Crossing, Stability, TransferFunction};
use delta_pid::swarm_opt::AnyAlgorithm;
use delta_pid::tuning::{
    Budget, FilterRule, PidBox, PidForm, PlantObjective, PlantReport, PlantSpec, SpecOutcome,
    TuningPlant, plant_problem, tune_problem_within,
};
use serde::Serialize;

use crate::Output;
use crate::args::parse_plant;
use crate::commands::tune::{ObjectiveChoice, TuneArgs};
use crate::error::CliError;

/// `tune --form`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum FormChoice {
    /// Proportional only.
    P,
    /// Proportional-integral.
    Pi,
    /// Proportional-derivative (with the series filter Tf = Td/10).
    Pd,
    /// PID with the series filter Tf = min(Ti, Td)/10 (eq. 23).
    Pid,
}

impl FormChoice {
    fn form(self) -> PidForm {
        match self {
            Self::P => PidForm::P,
            Self::Pi => PidForm::Pi,
            Self::Pd => PidForm::Pd,
            Self::Pid => PidForm::Pid,
        }
    }
}

/// Parses one number of a spec item.
fn number(item: &str, what: &str, s: &str) -> Result<f64, CliError> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| CliError::Usage(format!("--spec: '{item}': {what} '{s}' is not a number")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CliError::Usage(format!(
            "--spec: '{item}': {what} '{s}' is not finite"
        )))
    }
}

/// Parses `--spec pm>=60,ms<=1.4,...` (see the module docs).
pub(crate) fn parse_specs(list: &str) -> Result<Vec<PlantSpec>, CliError> {
    let expected =
        "expected pm>=DEG, gm>=DB, wc=LO..HI, ms<=M, mt<=M, t@W<=DB, s@W<=DB or flat@DEC<=DEG";
    list.split(',')
        .map(str::trim)
        .filter(|item| !item.is_empty())
        .map(|item| {
            let unknown = || CliError::Usage(format!("--spec: '{item}': {expected}"));
            if let Some((name, v)) = item.split_once(">=") {
                let x = number(item, "the bound", v)?;
                return match name.trim() {
                    "pm" => Ok(PlantSpec::PhaseMargin { min_deg: x }),
                    "gm" => Ok(PlantSpec::GainMargin { min_db: x }),
                    _ => Err(unknown()),
                };
            }
            if let Some((name, v)) = item.split_once("<=") {
                let x = number(item, "the bound", v)?;
                let name = name.trim();
                if let Some((kind, w)) = name.split_once('@') {
                    let w = number(item, "the frequency or width", w)?;
                    return match kind {
                        "t" => Ok(PlantSpec::NoiseAttenuation {
                            omega_t: w,
                            max_db: x,
                        }),
                        "s" => Ok(PlantSpec::DisturbanceRejection {
                            omega_s: w,
                            max_db: x,
                        }),
                        "flat" => Ok(PlantSpec::FlatPhase {
                            decades: w,
                            max_deviation_deg: x,
                        }),
                        _ => Err(unknown()),
                    };
                }
                return match name {
                    "ms" => Ok(PlantSpec::PeakSensitivity { max: x }),
                    "mt" => Ok(PlantSpec::PeakComplementary { max: x }),
                    _ => Err(unknown()),
                };
            }
            if let Some(("wc", range)) = item.split_once('=') {
                let (lo, hi) = range.split_once("..").ok_or_else(unknown)?;
                return Ok(PlantSpec::Crossover {
                    low: number(item, "the low end", lo)?,
                    high: number(item, "the high end", hi)?,
                });
            }
            Err(unknown())
        })
        .collect()
}

/// The flags of the PID path that `--plant` does not take, and the `--plant` flags that need it.
pub(crate) fn check_flags(args: &TuneArgs) -> Result<(), CliError> {
    let plant_only = [
        ("--delay", args.delay.is_some()),
        ("--form", args.form.is_some()),
        ("--spec", args.spec.is_some()),
        (
            "--objective load-iae|step-iae|load-itae|step-itae",
            matches!(
                args.objective,
                ObjectiveChoice::LoadIae
                    | ObjectiveChoice::StepIae
                    | ObjectiveChoice::LoadItae
                    | ObjectiveChoice::StepItae
            ),
        ),
    ];
    if args.plant.is_none() {
        if let Some((flag, _)) = plant_only.iter().find(|(_, given)| *given) {
            return Err(CliError::Usage(format!("{flag} needs --plant NUM/DEN")));
        }
        return Ok(());
    }
    let not_with_plant = [
        ("--scale", args.scale.is_some()),
        ("--scenarios", args.scenarios.is_some()),
        ("--aggregate", args.aggregate.is_some()),
        ("--restarts", args.restarts.is_some()),
        (
            "--objective tracking",
            args.objective == ObjectiveChoice::Tracking,
        ),
        (
            "--controller fopid|adrc",
            args.family.family != crate::commands::controller_choice::Family::Pid,
        ),
    ];
    if let Some((flag, _)) = not_with_plant.iter().find(|(_, given)| *given) {
        return Err(CliError::Usage(format!(
            "{flag} does not apply with --plant (the PID of --form on a log-scale box)"
        )));
    }
    Ok(())
}

/// A crossing in the JSON.
#[derive(Debug, Serialize)]
struct CrossingJson {
    value: f64,
    omega: f64,
}

/// A spec in the JSON.
#[derive(Debug, Serialize)]
struct SpecJson<'a> {
    name: &'static str,
    #[serde(flatten)]
    spec: &'a PlantSpec,
    value: Option<f64>,
    margin: f64,
    satisfied: bool,
}

impl<'a> From<&'a SpecOutcome> for SpecJson<'a> {
    fn from(s: &'a SpecOutcome) -> Self {
        Self {
            name: s.spec.name(),
            spec: &s.spec,
            value: s.value,
            margin: s.margin,
            satisfied: s.satisfied,
        }
    }
}

/// The objective in the JSON.
#[derive(Debug, Serialize)]
struct ObjectiveJson {
    name: &'static str,
    value: f64,
}

/// The plant in the JSON.
#[derive(Debug, Serialize)]
struct PlantJson<'a> {
    numerator: &'a [f64],
    denominator: &'a [f64],
    delay_s: f64,
}

/// `tune --plant --json`.
#[derive(Debug, Serialize)]
struct TunePlantJson<'a> {
    plant: PlantJson<'a>,
    form: &'static str,
    kp: f64,
    /// `null` for ∞ (no integral action).
    ti: Option<f64>,
    td: f64,
    tf: f64,
    objective: ObjectiveJson,
    specs: Vec<SpecJson<'a>>,
    feasible: bool,
    stable: bool,
    stability: &'a Stability,
    gain_margins_db: Vec<CrossingJson>,
    phase_margins_deg: Vec<CrossingJson>,
    ms: CrossingJson,
    mt: CrossingJson,
    delay_margin_s: Option<f64>,
    load_iae: Option<f64>,
    step_iae: Option<f64>,
    pade_order: usize,
    box_kp: (f64, f64),
    box_ti: Option<(f64, f64)>,
    box_td: Option<(f64, f64)>,
    algorithm: &'static str,
    seed: u64,
    population: Option<usize>,
    generations: usize,
    evaluations: usize,
    history: Vec<serde_json::Value>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// `delta-pid tune --plant ...` with the already configured `algorithm`.
pub(crate) fn run(args: &TuneArgs, algorithm: AnyAlgorithm, budget: Budget) -> Output {
    let plant_flag = args.plant.as_deref().unwrap_or_default();
    let rational: TransferFunction = parse_plant("--plant", plant_flag)?;
    let delay = args.delay.unwrap_or(0.0);
    let plant = TuningPlant::new(rational, delay).map_err(|e| CliError::Flag {
        flag: if args.delay.is_some() && matches!(e, delta_pid::Error::Spec(_)) {
            "--delay".into()
        } else {
            "--plant".into()
        },
        source: e,
    })?;
    let form = args.form.unwrap_or(FormChoice::Pid).form();
    let specs = match &args.spec {
        Some(list) => parse_specs(list)?,
        None => Vec::new(),
    };
    let objective = match args.objective {
        ObjectiveChoice::LoadIae => PlantObjective::LoadIae,
        ObjectiveChoice::StepIae => PlantObjective::StepIae,
        ObjectiveChoice::LoadItae => PlantObjective::LoadItae,
        ObjectiveChoice::StepItae => PlantObjective::StepItae,
        ObjectiveChoice::FlatPhase | ObjectiveChoice::Tracking => PlantObjective::FlatPhase,
    };
    let bounds = PidBox::for_plant(&plant);
    let filter = match form {
        PidForm::Pd => FilterRule::TdOver { n: 10.0 },
        _ => FilterRule::Eq23,
    };
    let grid = plant.default_grid().map_err(CliError::invalid)?;
    let problem =
        plant_problem(plant, form, bounds, filter, &specs, objective, grid).map_err(|e| {
            let flag = match e {
                delta_pid::Error::UnboundedTuning { .. } => "--objective",
                delta_pid::Error::InvalidSpec { .. } | delta_pid::Error::MissingSpec { .. } => {
                    "--spec"
                }
                _ => "--plant",
            };
            CliError::Flag {
                flag: flag.into(),
                source: e,
            }
        })?;
    let outcome = tune_problem_within(&problem, algorithm, args.seed, budget)
        .map_err(crate::commands::tune::budget_error)?;
    let r: &PlantReport = &outcome.report;
    let c = outcome.gains;
    if args.json {
        let m = &r.margins;
        let tuning = problem.objective();
        let crossing = |v: f64, omega: f64| CrossingJson { value: v, omega };
        let out = TunePlantJson {
            plant: PlantJson {
                numerator: tuning.plant().rational().numerator(),
                denominator: tuning.plant().rational().denominator(),
                delay_s: tuning.plant().delay(),
            },
            form: form.name(),
            kp: c.kp(),
            ti: finite(c.ti()),
            td: c.td(),
            tf: c.tf(),
            objective: ObjectiveJson {
                name: objective.name(),
                value: r.cost,
            },
            specs: r.specs.iter().map(SpecJson::from).collect(),
            feasible: outcome.feasible,
            stable: r.stability.is_stable(),
            stability: &r.stability,
            gain_margins_db: m.gain_margins_db().map(|(db, w)| crossing(db, w)).collect(),
            phase_margins_deg: m
                .phase_margins
                .iter()
                .map(|c: &Crossing| crossing(c.phase_margin_deg(), c.omega))
                .collect(),
            ms: crossing(m.ms.magnitude, m.ms.omega),
            mt: crossing(m.mt.magnitude, m.mt.omega),
            delay_margin_s: m.delay_margin,
            load_iae: r.load_iae,
            step_iae: r.step_iae,
            pade_order: tuning.pade_order(),
            box_kp: bounds.kp,
            box_ti: form.has_integral().then_some(bounds.ti),
            box_td: form.has_derivative().then_some(bounds.td),
            algorithm: algorithm.key(),
            seed: args.seed,
            population: algorithm.population(),
            generations: outcome.generations,
            evaluations: outcome.evaluations,
            history: crate::commands::tune::history_json(&outcome.history),
        };
        let text = serde_json::to_string(&out)
            .map_err(|e| CliError::Usage(format!("the result cannot be written as JSON: {e}")))?;
        return Ok(format!("{text}\n"));
    }
    let mut out = format!(
        "{} with NP = {}, {} generations, seed {}: {} evaluations\n\
         {} for {} (delay {} s): Kp = {:.6}, Ti = {}, Td = {:.6}, Tf = {:.6}\n\
         objective {} = {:.6}; {}\n",
        algorithm.key(),
        algorithm
            .population()
            .map_or_else(|| "-".to_owned(), |p| p.to_string()),
        outcome.generations,
        args.seed,
        outcome.evaluations,
        form.name().to_uppercase(),
        plant_flag,
        delay,
        c.kp(),
        if c.ti().is_finite() {
            format!("{:.6}", c.ti())
        } else {
            "inf".to_owned()
        },
        c.td(),
        c.tf(),
        objective.name(),
        r.cost,
        if outcome.feasible {
            "feasible"
        } else {
            "INFEASIBLE"
        },
    );
    out.push_str("spec                        value       margin  holds\n");
    for s in &r.specs {
        out.push_str(&format!(
            "{:<24} {:>9} {:>12.6}  {}\n",
            spec_text(&s.spec),
            s.value
                .map_or_else(|| "none".to_owned(), |v| format!("{v:.4}")),
            s.margin,
            if s.satisfied { "yes" } else { "NO" }
        ));
    }
    let m = &r.margins;
    out.push_str(&format!(
        "closed loop: {}\nMs = {:.4} at {:.4} rad/s, Mt = {:.4} at {:.4} rad/s, delay margin {}\n",
        if r.stability.is_stable() {
            "stable"
        } else {
            "NOT verified stable"
        },
        m.ms.magnitude,
        m.ms.omega,
        m.mt.magnitude,
        m.mt.omega,
        m.delay_margin
            .map_or_else(|| "none".to_owned(), |d| format!("{d:.6} s")),
    ));
    if let (Some(l), Some(s)) = (r.load_iae, r.step_iae) {
        out.push_str(&format!(
            "IAE load step {l:.6}, IAE setpoint step {s:.6} (Pade({}) for the delay)\n",
            problem.objective().pade_order()
        ));
    }
    Ok(out)
}

/// A spec as the `--spec` syntax writes it.
fn spec_text(s: &PlantSpec) -> String {
    match *s {
        PlantSpec::PhaseMargin { min_deg } => format!("pm>={min_deg}"),
        PlantSpec::GainMargin { min_db } => format!("gm>={min_db}"),
        PlantSpec::Crossover { low, high } => format!("wc={low}..{high}"),
        PlantSpec::PeakSensitivity { max } => format!("ms<={max}"),
        PlantSpec::PeakComplementary { max } => format!("mt<={max}"),
        PlantSpec::NoiseAttenuation { omega_t, max_db } => format!("t@{omega_t}<={max_db}"),
        PlantSpec::DisturbanceRejection { omega_s, max_db } => format!("s@{omega_s}<={max_db}"),
        PlantSpec::FlatPhase {
            decades,
            max_deviation_deg,
        } => format!("flat@{decades}<={max_deviation_deg}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spec_syntax_round_trips() {
        let list = "pm>=60,gm>=6,wc=0.1..10,ms<=1.4,mt<=1.3,t@350<=-15,s@10<=-15,flat@0.25<=5";
        let specs = parse_specs(list).unwrap();
        assert_eq!(specs.len(), 8);
        let back: Vec<String> = specs.iter().map(spec_text).collect();
        assert_eq!(back.join(","), list);
        for bad in ["pm>60", "ms<=x", "wc=1", "q@1<=2", "pm>=inf", "zz"] {
            let e = parse_specs(bad).unwrap_err().to_string();
            assert!(e.starts_with("--spec: '"), "{bad}: {e}");
            assert!(e.contains(bad), "{bad}: {e}");
        }
    }
}
