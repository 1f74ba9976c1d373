//! PI and PID tuning for two classic process plants with the library's any-plant tuning problem
//! (`delta_pid::tuning::plant_problem`, issue 11): minimise the IAE of a unit load-disturbance
//! step (added at the plant input) under a bound on the peak sensitivity
//! Ms = sup |1/(1 + C G)|, and compare with two tuning rules at **equal Ms** (the bound is each
//! rule's own Ms, 1e-6 relative above it so that the rule satisfies it with the optimizer's
//! margin):
//!
//! * SIMC, S. Skogestad, "Simple analytic rules for model reduction and PID controller tuning",
//!   *J. Process Control* 13 (2003) 291–309, with τc = θ: Kc = T/(K(τc + θ)),
//!   τI = min(T, 4(τc + θ)) (a PI for a first-order model);
//! * AMIGO, K. J. Åström and T. Hägglund, "Revisiting the Ziegler–Nichols step response method for
//!   PID control", *J. Process Control* 14 (2004) 635–650: PI Kp = 0.15/K + (0.35 − LT/(L + T)²)
//!   T/(K L), Ti = 0.35 L + 13 L T²/(T² + 12 L T + 7 L²); PID Kp = (0.2 + 0.45 T/L)/K,
//!   Ti = (0.4 L + 0.8 T) L/(L + 0.1 T), Td = 0.5 L T/(0.3 L + T).
//!
//! The plants: G₁ = e^{−0.5 s}/(s + 1) (K = 1, T = 1 s, L = 0.5 s), and G₂ = 1/(s + 1)³, for which
//! both rules use the first-order-plus-dead-time model of Skogestad's half rule (K = 1,
//! T = 1.5 s, L = 1.5 s); the tuned controllers and every number in the table use the true G₂.
//! The PID carries the filter of eq. 23 (Tf = min(Ti, Td)/10) in the rule's PID and in the tuned
//! one alike. Ms uses the exact delay; the IAEs are freqspec's exact step responses of the loop
//! with the delay replaced by Padé(8) (`DEFAULT_PADE_ORDER`). The optimizer is PSO-DE (Table II
//! settings, 60 generations, seed 2023) started from the rule's gains, then a Nelder–Mead polish;
//! the rule's gains lie inside the search box (checked), so the optimum is no worse than the
//! rule (`tests/plant_tuning.rs` checks this for SIMC).
//!
//! Run: `cargo run -p delta-pid --example fopdt_tuning` (a few minutes of CPU in the dev
//! profile; add `--release` for speed).

use delta_pid::freqspec::{FrequencyGrid, TransferFunction};
use delta_pid::swarm_opt::{NelderMead, PsoDe, Runner};
use delta_pid::tuning::{
    FilterRule, PidBox, PidForm, PidParameterisation, PlantObjective, PlantReport, PlantSpec,
    TuningPlant, plant_problem,
};

const BOX: PidBox = PidBox {
    kp: (0.01, 20.0),
    ti: (0.01, 20.0),
    td: (0.001, 5.0),
};

/// (name, plant numerator, denominator, delay, FOPDT model (K, T, L) for the rules).
type Case = (
    &'static str,
    &'static [f64],
    &'static [f64],
    f64,
    (f64, f64, f64),
);

const CASES: [Case; 2] = [
    ("e^{-0.5s}/(s+1)", &[1.0], &[1.0, 1.0], 0.5, (1.0, 1.0, 0.5)),
    (
        "1/(s+1)^3",
        &[1.0],
        &[1.0, 3.0, 3.0, 1.0],
        0.0,
        (1.0, 1.5, 1.5),
    ),
];

fn grid() -> FrequencyGrid {
    FrequencyGrid::new(1e-3, 1e3, 40).expect("a valid grid")
}

/// The rules' gains (Kp, Ti, Td) for the FOPDT model (K, T, L).
fn rules((k, t, l): (f64, f64, f64)) -> [(&'static str, PidForm, [f64; 3]); 3] {
    let tau_c = l;
    [
        (
            "SIMC PI (tau_c = theta)",
            PidForm::Pi,
            [t / (k * (tau_c + l)), t.min(4.0 * (tau_c + l)), 0.0],
        ),
        (
            "AMIGO PI",
            PidForm::Pi,
            [
                0.15 / k + (0.35 - l * t / (l + t).powi(2)) * t / (k * l),
                0.35 * l + 13.0 * l * t * t / (t * t + 12.0 * l * t + 7.0 * l * l),
                0.0,
            ],
        ),
        (
            "AMIGO PID",
            PidForm::Pid,
            [
                (0.2 + 0.45 * t / l) / k,
                (0.4 * l + 0.8 * t) * l / (l + 0.1 * t),
                0.5 * l * t / (0.3 * l + t),
            ],
        ),
    ]
}

fn row(plant: &str, name: &str, r: &PlantReport) {
    let c = r.controller;
    let ms = r.spec("ms").and_then(|s| s.value).unwrap_or(f64::NAN);
    println!(
        "| {plant} | {name} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
        c.kp(),
        c.ti(),
        c.td(),
        ms,
        r.load_iae.unwrap_or(f64::NAN),
        r.step_iae.unwrap_or(f64::NAN),
    );
}

fn main() -> Result<(), delta_pid::Error> {
    println!(
        "| plant | controller | Kp | Ti (s) | Td (s) | Ms | IAE load step | IAE setpoint step |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (plant_name, num, den, delay, model) in CASES {
        let plant = TuningPlant::new(TransferFunction::new(num, den)?, delay)?;
        for (rule_name, form, [kp, ti, td]) in rules(model) {
            let pz = PidParameterisation::new(form, BOX, FilterRule::Eq23)?;
            let rule = pz.controller(kp, ti, td)?;
            assert!(pz.contains(&rule), "{rule_name} lies inside the search box");
            // The rule's Ms (any loose bound: only the value is read).
            let probe = plant_problem(
                plant.clone(),
                form,
                BOX,
                FilterRule::Eq23,
                &[PlantSpec::PeakSensitivity { max: 100.0 }],
                PlantObjective::LoadIae,
                grid(),
            )?;
            let x0 = pz.encode(&rule);
            let rule_report = probe.report(&x0)?;
            let ms = rule_report
                .spec("ms")
                .and_then(|s| s.value)
                .expect("the rule's Ms");
            let bound = ms * (1.0 + 1e-6);
            let problem = plant_problem(
                plant.clone(),
                form,
                BOX,
                FilterRule::Eq23,
                &[PlantSpec::PeakSensitivity { max: bound }],
                PlantObjective::LoadIae,
                grid(),
            )?;
            let run = Runner::new(&problem, PsoDe::default())
                .seed(2023)
                .max_generations(60)
                .starts(&x0)
                .polish(NelderMead::default())
                .run()?;
            let tuned = problem.report(&run.x)?;
            row(plant_name, rule_name, &rule_report);
            let label = format!(
                "IAE-optimal {} at Ms <= {:.4}{}",
                form.name().to_uppercase(),
                ms,
                if tuned.feasible() {
                    ""
                } else {
                    " (INFEASIBLE)"
                }
            );
            row(plant_name, &label, &tuned);
        }
    }
    Ok(())
}
