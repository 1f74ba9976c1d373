//! PI and PID tuning for a first-order-plus-dead-time plant G(s) = K e^{−Ls}/(T s + 1), K = 1,
//! T = 1 s, L = 0.5 s (L/T = 0.5, a balanced process): minimise the IAE of the unit
//! load-disturbance step (added at the plant input) under a bound on the peak sensitivity
//! Ms = sup |1/(1 + C G)|, and compare with two tuning rules at **equal Ms** (the bound is each
//! rule's own Ms):
//!
//! * SIMC, S. Skogestad, "Simple analytic rules for model reduction and PID controller tuning",
//!   *J. Process Control* 13 (2003) 291–309, with τc = θ = L: Kc = T/(K(τc + θ)),
//!   τI = min(T, 4(τc + θ)) (a PI for a first-order plant);
//! * AMIGO, K. J. Åström and T. Hägglund, "Revisiting the Ziegler–Nichols step response method for
//!   PID control", *J. Process Control* 14 (2004) 635–650: PI Kp = 0.15/K + (0.35 − LT/(L + T)²)
//!   T/(K L), Ti = 0.35 L + 13 L T²/(T² + 12 L T + 7 L²); PID Kp = (0.2 + 0.45 T/L)/K,
//!   Ti = (0.4 L + 0.8 T) L/(L + 0.1 T), Td = 0.5 L T/(0.3 L + T).
//!
//! The PID carries the derivative filter of eq. 23 (Tf = min(Ti, Td)/10) in the rule's PID and
//! in the tuned one alike. Ms uses the exact delay e^{−jωL} on a 4000-point log grid over
//! [10⁻³, 10³] rad/s refined by golden section; the IAE uses Padé(8) for the delay (time
//! responses need a rational loop; for the SIMC PI, Padé(6) → (8) moves the load IAE by 8.6e-4
//! relative, see freqspec's `tests/step_response.rs`), computed exactly by `freqspec`'s step response; stability is that of the
//! Padé loop's poles. The optimizer is PSO-DE (Table II settings, 60 generations, seed 2023)
//! started from the rule's gains, then a Nelder–Mead polish.
//!
//! Run: `cargo run -p delta-pid --example fopdt_tuning` (about 2 min of CPU in the dev profile;
//! add `--release` for speed).

use delta_pid::freqspec::{
    Complex64, FrequencyResponse, StandardPid, StepOptions, TransferFunction,
    load_disturbance_step, reference_step,
};
use delta_pid::swarm_opt::{NelderMead, Problem, PsoDe, Runner};

const K: f64 = 1.0;
const T: f64 = 1.0;
const L: f64 = 0.5;
const PADE_ORDER: usize = 8;

/// The plant's rational part K/(T s + 1).
fn rational_plant() -> TransferFunction {
    TransferFunction::new(&[K], &[T, 1.0]).expect("valid plant")
}

/// The controller for gains (Kp, Ti, Td): PI when Td = 0, PID with the eq. 23 filter otherwise.
fn controller(kp: f64, ti: f64, td: f64) -> Option<StandardPid> {
    StandardPid::with_eq23_filter(kp, ti, td).ok()
}

/// Ms = sup_ω |1/(1 + C(jω) G(jω) e^{−jωL})| with the exact delay.
fn peak_sensitivity(c: &StandardPid, g: &TransferFunction) -> f64 {
    let s_mag = |w: f64| {
        let l = c.response(w) * g.response(w) * Complex64::from_polar(1.0, -w * L);
        1.0 / (1.0 + l).norm()
    };
    let n = 4000;
    let grid = |k: usize| 10f64.powf(-3.0 + 6.0 * k as f64 / (n - 1) as f64);
    let best = (0..n)
        .max_by(|&a, &b| s_mag(grid(a)).total_cmp(&s_mag(grid(b))))
        .unwrap_or(0);
    let (mut a, mut b) = (grid(best.saturating_sub(1)), grid((best + 1).min(n - 1)));
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c1, c2) = (b - r * (b - a), a + r * (b - a));
        if s_mag(c1) > s_mag(c2) {
            b = c2;
        } else {
            a = c1;
        }
    }
    s_mag(0.5 * (a + b)).max(s_mag(grid(best)))
}

/// Load-step IAE, reference-step IAE and overshoot of the Padé loop; `None` if unstable.
fn time_metrics(c: &StandardPid, delayed: &TransferFunction) -> Option<(f64, f64, f64)> {
    let ctf = TransferFunction::from_pid(*c).ok()?;
    let load = load_disturbance_step(&ctf, delayed, &StepOptions::new())
        .ok()?
        .metrics()
        .ok()?;
    let reference = reference_step(&ctf, delayed, &StepOptions::new())
        .ok()?
        .metrics()
        .ok()?;
    Some((load.iae, reference.iae, reference.overshoot_percent?))
}

/// Minimise the load-step IAE subject to Ms ≤ bound (and closed-loop stability).
struct Tuning {
    bounds: Vec<(f64, f64)>,
    ms_bound: f64,
    plant: TransferFunction,
    delayed: TransferFunction,
}

impl Tuning {
    fn gains(&self, x: &[f64]) -> Option<StandardPid> {
        controller(x[0], x[1], x.get(2).copied().unwrap_or(0.0))
    }
}

impl Problem for Tuning {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let mut g = [0.0; 2];
        self.evaluate(x, &mut g)
    }
    fn evaluate(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let Some(c) = self.gains(x) else {
            g.fill(1.0);
            return f64::INFINITY;
        };
        match time_metrics(&c, &self.delayed) {
            Some((iae, _, _)) => {
                g[0] = peak_sensitivity(&c, &self.plant) - self.ms_bound;
                g[1] = -1.0;
                iae
            }
            None => {
                g[0] = 1.0;
                g[1] = 1.0;
                f64::INFINITY
            }
        }
    }
}

struct Row {
    name: String,
    kp: f64,
    ti: f64,
    td: f64,
    ms: f64,
    iae_load: f64,
    iae_ref: f64,
    overshoot: f64,
}

fn row(name: &str, c: &StandardPid, plant: &TransferFunction, delayed: &TransferFunction) -> Row {
    let (iae_load, iae_ref, overshoot) = time_metrics(c, delayed).expect("a stable loop");
    Row {
        name: name.into(),
        kp: c.kp(),
        ti: c.ti(),
        td: c.td(),
        ms: peak_sensitivity(c, plant),
        iae_load,
        iae_ref,
        overshoot,
    }
}

fn main() -> Result<(), delta_pid::Error> {
    let plant = rational_plant();
    let delayed = plant.with_pade_delay(L, PADE_ORDER)?;

    // SIMC PI, τc = θ.
    let tau_c = L;
    let simc = StandardPid::with_eq23_filter(T / (K * (tau_c + L)), T.min(4.0 * (tau_c + L)), 0.0)?;
    // AMIGO PI and PID.
    let amigo_pi = StandardPid::with_eq23_filter(
        0.15 / K + (0.35 - L * T / (L + T).powi(2)) * T / (K * L),
        0.35 * L + 13.0 * L * T * T / (T * T + 12.0 * L * T + 7.0 * L * L),
        0.0,
    )?;
    let amigo_pid = StandardPid::with_eq23_filter(
        (0.2 + 0.45 * T / L) / K,
        (0.4 * L + 0.8 * T) * L / (L + 0.1 * T),
        0.5 * L * T / (0.3 * L + T),
    )?;

    let mut rows = Vec::new();
    for (name, rule, pid) in [
        ("SIMC PI (tau_c = theta)", simc, false),
        ("AMIGO PI", amigo_pi, false),
        ("AMIGO PID", amigo_pid, true),
    ] {
        let reference = row(name, &rule, &plant, &delayed);
        let mut bounds = vec![(0.05, 5.0), (0.05, 5.0)];
        let mut start = vec![rule.kp(), rule.ti()];
        if pid {
            bounds.push((0.0, 2.0));
            start.push(rule.td());
        }
        let problem = Tuning {
            bounds,
            ms_bound: reference.ms,
            plant: plant.clone(),
            delayed: delayed.clone(),
        };
        let report = Runner::new(problem, PsoDe::default())
            .seed(2023)
            .max_generations(60)
            .starts(&start)
            .polish(NelderMead::default())
            .run()?;
        let x = &report.x;
        let tuned = controller(x[0], x[1], x.get(2).copied().unwrap_or(0.0))
            .expect("the optimum is a valid controller");
        let label = format!(
            "IAE-optimal {} at Ms <= {:.4}{}",
            if pid { "PID" } else { "PI" },
            reference.ms,
            if report.feasible { "" } else { " (INFEASIBLE)" }
        );
        rows.push(reference);
        rows.push(row(&label, &tuned, &plant, &delayed));
    }

    println!(
        "FOPDT plant K = {K}, T = {T} s, L = {L} s; load step at the plant input; Padé({PADE_ORDER}) in the time domain, exact delay in Ms"
    );
    println!(
        "| controller | Kp | Ti (s) | Td (s) | Ms | IAE load step | IAE reference step | overshoot (%) |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for r in &rows {
        println!(
            "| {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.2} |",
            r.name, r.kp, r.ti, r.td, r.ms, r.iae_load, r.iae_ref, r.overshoot
        );
    }
    Ok(())
}
