//! End-to-end tests of `delta-pid freq` and `delta-pid tune`: Eq. 32's published specs (Figs. 6–8,
//! PAPER-NOTES point 8), determinism and feasibility of a seeded tuning run (re-checked through
//! `freq`), and the bad-input contract (exit code 2, one line on stderr, nothing on stdout).

mod common;

use common::{assert_bad_input, json, run};

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

/// `x` printed with `digits` decimals, as the paper prints it.
fn printed(x: f64, digits: usize) -> String {
    format!("{x:.digits$}")
}

#[test]
fn freq_reproduces_figs_6_to_8_at_eq32() {
    let v = json(&[
        "freq", "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413", "--json",
    ]);
    assert_eq!(printed(num(&v, "phase_margin_deg"), 1), "54.9");
    // ωcg = 76.5487 rad/s with Tf from eq. 23: the paper's "76.6" is 0.05 off, its rounding
    // (with the printed, rounded Tf = 0.0041 it is 76.59; see the next test).
    assert!((num(&v, "gain_crossover_rad_s") - 76.6).abs() < 0.06);
    assert_eq!(printed(num(&v, "gain_crossover_rad_s"), 2), "76.55");
    assert_eq!(printed(num(&v, "t_at_wt_db"), 1), "-17.1");
    assert_eq!(printed(num(&v, "s_at_ws_db"), 1), "-25.6");
    // Tf from eq. 23 and the suprema (d), (e): at Eq. 32 they sit at ωt and ωs.
    approx::assert_relative_eq!(num(&v, "tf"), 0.00413, max_relative = 1e-12);
    approx::assert_abs_diff_eq!(num(&v, "t_max_db"), num(&v, "t_at_wt_db"), epsilon = 1e-6);
    approx::assert_abs_diff_eq!(num(&v, "s_max_db"), num(&v, "s_at_ws_db"), epsilon = 1e-6);
    assert!(num(&v, "cost") > 0.0);
    assert_eq!(v["feasible"], serde_json::json!(true));
    for key in [
        "gain_crossover_rad_s",
        "phase_margin_deg",
        "t_at_wt_db",
        "s_at_ws_db",
        "t_max_db",
        "s_max_db",
        "cost",
        "feasible",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn freq_with_an_explicit_filter_and_a_violating_controller() {
    // The printed, rounded Tf = 0.0041 moves the figures in their last digit: ωcg prints as the
    // paper's 76.6, but PM as 55.0 instead of 54.9 (PAPER-NOTES point 8 uses eq. 23's Tf).
    let v = json(&[
        "freq", "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413", "--tf", "0.0041", "--json",
    ]);
    approx::assert_relative_eq!(num(&v, "tf"), 0.0041, max_relative = 1e-12);
    assert_eq!(printed(num(&v, "gain_crossover_rad_s"), 1), "76.6");
    assert_eq!(printed(num(&v, "phase_margin_deg"), 1), "55.0");
    assert_eq!(printed(num(&v, "t_at_wt_db"), 1), "-17.1");
    assert_eq!(printed(num(&v, "s_at_ws_db"), 1), "-25.6");
    // A tenth of Eq. 32's gain: crossover below 50 rad/s, spec (b) violated.
    let v = json(&[
        "freq", "--kp", "185.34", "--ti", "1073.7", "--td", "0.0413", "--json",
    ]);
    assert!(num(&v, "gain_crossover_rad_s") < 50.0);
    assert_eq!(v["feasible"], serde_json::json!(false));
}

#[test]
fn tune_is_deterministic_and_feasible_when_rechecked() {
    let args = [
        "tune",
        "--algorithm",
        "pso-de",
        "--seed",
        "11",
        "--generations",
        "30",
        "--json",
    ];
    let a = run(&args);
    let b = run(&args);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout, "same seed, same bytes");
    let v = json(&args);
    assert_eq!(v["feasible"], serde_json::json!(true));
    let history = v["history"].as_array().unwrap();
    assert_eq!(history.len(), 31);
    let mut last = f64::INFINITY;
    let mut last_evals = 0.0;
    for (g, h) in history.iter().enumerate() {
        approx::assert_relative_eq!(num(h, "generation"), g as f64);
        let e = num(h, "evaluations");
        assert!(e > last_evals);
        last_evals = e;
        if num(h, "best_violation") <= 0.0 {
            // Once feasible, the best cost never increases.
            let c = num(h, "best_cost");
            assert!(c <= last, "generation {g}: {c} > {last}");
            last = c;
        }
    }
    // The reported cost is the optimizer's best, the last history entry.
    approx::assert_relative_eq!(last, num(&v, "cost"), max_relative = 1e-15);
    approx::assert_relative_eq!(last_evals, num(&v, "evaluations"));
    // Re-check the returned gains through `freq` (JSON floats round-trip exactly).
    let f = |k: &str| serde_json::to_string(&v[k]).unwrap();
    let (kp, ti, td, tf) = (f("kp"), f("ti"), f("td"), f("tf"));
    let r = json(&[
        "freq", "--kp", &kp, "--ti", &ti, "--td", &td, "--tf", &tf, "--json",
    ]);
    assert_eq!(r["feasible"], serde_json::json!(true));
    assert!(num(&r, "phase_margin_deg") >= 45.0);
    let wcg = num(&r, "gain_crossover_rad_s");
    assert!((50.0..=150.0).contains(&wcg));
    assert!(num(&r, "t_max_db") <= -15.0 && num(&r, "s_max_db") <= -15.0);
    approx::assert_relative_eq!(num(&r, "cost"), num(&v, "cost"), max_relative = 1e-9);
    // Another seed gives another run.
    let c = run(&["tune", "--seed", "12", "--generations", "30", "--json"]);
    assert_ne!(a.stdout, c.stdout);
}

#[test]
fn tune_runs_every_algorithm_and_the_table_form() {
    for algo in ["pso", "de", "pso-de"] {
        let v = json(&[
            "tune",
            "--algorithm",
            algo,
            "--population",
            "12",
            "--generations",
            "5",
            "--json",
        ]);
        assert_eq!(v["algorithm"], serde_json::json!(algo));
        assert_eq!(v["history"].as_array().unwrap().len(), 6);
        assert!(num(&v, "evaluations") >= 12.0 * 6.0);
    }
    let v = json(&[
        "tune",
        "--scale",
        "log",
        "--constraints",
        "resample",
        "--generations",
        "10",
        "--json",
    ]);
    assert_eq!(v["scale"], serde_json::json!("log"));
    assert_eq!(v["feasible"], serde_json::json!(true));
    let out = run(&["tune", "--generations", "2"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("phase margin") && text.contains("generation"));
}

/// The most evaluations one generation can spend with the default config (three variables):
/// NP = 50 for PSO and DE, 100 for jDE, 2·NP for PSO-DE (its DE step on each improved personal
/// best), L-SHADE's initial 18·3 = 54, CMA-ES's λ (at most twice the last generation's: a
/// restart doubles it), Nelder–Mead's 2·3 + 2.
fn generation_bound(algorithm: &str, last_generation: f64) -> f64 {
    match algorithm {
        "pso" | "de" => 50.0,
        "jde" => 100.0,
        "pso-de" => 100.0,
        "lshade" => 54.0,
        "cmaes" => 2.0 * last_generation,
        "nelder-mead" => 8.0,
        other => panic!("no bound for {other}"),
    }
}

/// `evaluations`, checked against the history, and the last generation's evaluations.
fn spent(v: &serde_json::Value) -> (f64, f64) {
    let evals: Vec<f64> = v["history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| num(h, "evaluations"))
        .collect();
    assert!(evals.len() >= 2, "at least one generation: {evals:?}");
    assert!(evals.windows(2).all(|w| w[0] <= w[1]), "{evals:?}");
    let last = evals[evals.len() - 1];
    approx::assert_relative_eq!(last, num(v, "evaluations"));
    (last, last - evals[evals.len() - 2])
}

#[test]
fn tune_spends_at_most_the_evaluation_budget_within_one_generation_of_it() {
    for algo in [
        "pso",
        "de",
        "pso-de",
        "jde",
        "lshade",
        "cmaes",
        "nelder-mead",
    ] {
        let v = json(&[
            "tune",
            "--algorithm",
            algo,
            "--evaluations",
            "400",
            "--json",
        ]);
        let (e, last) = spent(&v);
        assert!(e <= 400.0, "{algo}: {e} evaluations > the budget 400");
        assert!(
            400.0 - e < generation_bound(algo, last),
            "{algo}: stopped at {e}, more than one generation before the budget 400"
        );
        assert_eq!(
            v["budget"],
            serde_json::json!({"evaluations": 400, "generations": null})
        );
    }
    // With --generations too, the first reached.
    let v = json(&[
        "tune",
        "--algorithm",
        "cmaes",
        "--evaluations",
        "100000",
        "--generations",
        "5",
        "--json",
    ]);
    assert_eq!(v["history"].as_array().unwrap().len(), 6);
}

#[test]
fn tune_without_a_budget_gives_every_algorithm_the_papers_evaluations() {
    // CMA-ES (λ = 7) gets NP × (G + 1) = 50 × 51 evaluations, not 50 generations (351).
    let v = json(&["tune", "--algorithm", "cmaes", "--json"]);
    let (e, last) = spent(&v);
    assert!(
        e <= 2550.0 && 2550.0 - e < generation_bound("cmaes", last),
        "{e}"
    );
    assert_eq!(
        v["budget"],
        serde_json::json!({"evaluations": 2550, "generations": null})
    );
    // The paper's algorithms keep the paper's 50 generations: 2 550 evaluations for PSO.
    let v = json(&["tune", "--algorithm", "pso", "--json"]);
    assert_eq!(v["history"].as_array().unwrap().len(), 51);
    approx::assert_relative_eq!(num(&v, "evaluations"), 2550.0);
    assert_eq!(
        v["budget"],
        serde_json::json!({"evaluations": null, "generations": 50})
    );
}

#[test]
fn bad_input_exits_with_code_2() {
    assert_bad_input(&[
        "freq", "--kp", "-1853.4", "--ti", "1073.7", "--td", "0.0413",
    ]);
    assert_bad_input(&["freq", "--kp", "NaN", "--ti", "1073.7", "--td", "0.0413"]);
    assert_bad_input(&["freq", "--kp", "1853.4", "--ti", "0", "--td", "0.0413"]);
    assert_bad_input(&["freq", "--kp", "1853.4", "--ti", "1073.7", "--td", "inf"]);
    assert_bad_input(&[
        "freq", "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413", "--tf", "-0.1",
    ]);
    assert_bad_input(&["freq", "--kp", "abc", "--ti", "1", "--td", "1"]);
    assert_bad_input(&["freq", "--ti", "1", "--td", "1"]);
    assert_bad_input(&["tune", "--population", "0"]);
    assert_bad_input(&["tune", "--algorithm", "de", "--population", "3"]);
    assert_bad_input(&["tune", "--algorithm", "genetic"]);
    assert_bad_input(&["tune", "--seed", "-1"]);
    assert_bad_input(&["tune", "--constraints", "penalty"]);
    assert_bad_input(&["tune", "--scale", "sqrt"]);
    assert_bad_input(&["tune", "--evaluations", "0"]);
    assert_bad_input(&["tune", "--evaluations", "-5"]);
    assert_bad_input(&["tune", "--evaluations", "1000000000000"]);
    // Below what PSO's initial population (NP = 50) spends.
    assert_bad_input(&["tune", "--algorithm", "pso", "--evaluations", "49"]);
}
