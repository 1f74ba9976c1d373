//! `delta-pid step`: the JSON contract, values against closed forms, the CSV file, unstable loops
//! (exit 1) and bad input (exit 2, one line on stderr, nothing on stdout).

mod common;

use approx::assert_relative_eq;
use common::{assert_bad_input, json, run};

#[test]
fn first_order_plant_with_p_control_matches_the_closed_form() {
    // Kp = 1 on 1/(s + 1): T = 1/(s + 2), y = (1 − e^{−2t})/2; load: the same response.
    let v = json(&[
        "step", "--plant", "1/1,1", "--kp", "1", "--ti", "inf", "--td", "0", "--json",
    ]);
    let r = &v["reference"];
    assert_relative_eq!(
        r["final_value"].as_f64().unwrap(),
        0.5,
        max_relative = 1e-14
    );
    assert_relative_eq!(
        r["rise_time_s"].as_f64().unwrap(),
        9f64.ln() / 2.0,
        max_relative = 1e-10
    );
    assert_relative_eq!(
        r["settling_time_s"].as_f64().unwrap(),
        50f64.ln() / 2.0,
        max_relative = 1e-10
    );
    assert_eq!(r["overshoot_percent"].as_f64(), Some(0.0));
    assert_eq!(v["stable"], true);
    let poles = v["closed_loop_poles"].as_array().unwrap();
    assert_eq!(poles.len(), 1);
    assert_relative_eq!(poles[0]["re"].as_f64().unwrap(), -2.0, max_relative = 1e-14);
    let d = &v["load_disturbance"];
    assert_relative_eq!(
        d["final_value"].as_f64().unwrap(),
        0.5,
        max_relative = 1e-14
    );
    assert_eq!(v["plant"]["denominator"], serde_json::json!([1.0, 1.0]));
}

#[test]
fn default_plant_is_the_double_integrator_and_pi_load_ie_is_ti_over_kp() {
    let v = json(&[
        "step", "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413", "--json",
    ]);
    assert_eq!(
        v["plant"]["denominator"],
        serde_json::json!([1.0, 0.0, 0.0])
    );
    assert_eq!(v["closed_loop_poles"].as_array().unwrap().len(), 4);
    // A load step on a loop with integral action: ∫y dt → Ti/Kp.
    let ie = v["load_disturbance"]["integral_error"].as_f64().unwrap();
    assert_relative_eq!(ie, 1073.7 / 1853.4, max_relative = 1e-6);
    // The reference step: final value 1, ∫(y − 1) dt = −∫e dt; for a type-3 loop (double
    // integrator × PID) the integral of the error of a step vanishes.
    let r = &v["reference"];
    assert_relative_eq!(
        r["final_value"].as_f64().unwrap(),
        1.0,
        max_relative = 1e-14
    );
    assert!(r["integral_error"].as_f64().unwrap().abs() < 1e-6);
}

#[test]
fn delay_and_csv() {
    let dir = std::env::temp_dir().join(format!("delta-pid-step-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("step.csv");
    let v = json(&[
        "step",
        "--plant",
        "1/1,1",
        "--delay",
        "0.5",
        "--pade",
        "6",
        "--kp",
        "1",
        "--ti",
        "1",
        "--td",
        "0",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    // 1 (plant) + 1 (PI) + 6 (Padé) closed-loop poles.
    assert_eq!(v["closed_loop_poles"].as_array().unwrap().len(), 8);
    assert_eq!(v["plant"]["pade_order"], 6);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,y_reference,y_load_disturbance"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), v["samples"].as_u64().unwrap() as usize + 1);
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
    assert_relative_eq!(
        rows[rows.len() - 1][0],
        v["horizon_s"].as_f64().unwrap(),
        max_relative = 1e-12
    );
    // The output stays near 0 during the delay (Padé: not exactly 0).
    assert!(
        rows.iter()
            .filter(|r| r[0] < 0.3)
            .all(|r| r[1].abs() < 0.05)
    );
    // The load column is the disturbance response at the same times: its largest value is the
    // reported peak (to the grid's resolution).
    let top = rows.iter().map(|r| r[2]).fold(f64::NEG_INFINITY, f64::max);
    let peak = v["load_disturbance"]["peak"].as_f64().unwrap();
    assert!(top <= peak + 1e-12 && top > 0.99 * peak, "{top} vs {peak}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn table_names_both_responses() {
    let out = run(&[
        "step",
        "--plant",
        "1/1,3,3,1",
        "--kp",
        "1.14",
        "--ti",
        "2.511",
        "--td",
        "0",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("reference step") && text.contains("load step"));
    assert!(text.contains("overshoot (%)") && text.contains("IAE"));
}

#[test]
fn unstable_loop_fails_with_exit_one() {
    // Gain margin of 1/(s + 1)³ is 8.
    let out = run(&[
        "step",
        "--plant",
        "1/1,3,3,1",
        "--kp",
        "10",
        "--ti",
        "inf",
        "--td",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1);
    assert!(err.contains("unstable"), "{err}");
}

#[test]
fn bad_input_exits_two_naming_the_flag() {
    let base = ["--kp", "1", "--ti", "inf", "--td", "0"];
    let cases: &[(&[&str], &str)] = &[
        (&["--plant", "1/0,0"], "--plant"),
        (&["--plant", "1/"], "--plant"),
        (&["--plant", "/1,1"], "--plant"),
        (&["--plant", "1,2,3/1,1"], "--plant"),
        (&["--plant", "1/1,nan"], "--plant"),
        (&["--plant", "1/1,inf"], "--plant"),
        (&["--plant", "1;1"], "--plant"),
        (&["--plant", "1/1,1", "--delay", "-0.1"], "--delay"),
        (&["--plant", "1/1,1", "--delay", "nan"], "--delay"),
        (
            &["--plant", "1/1,1", "--delay", "1", "--pade", "13"],
            "--pade",
        ),
        (&["--plant", "1/1,1", "--horizon", "0"], "--horizon"),
        (&["--plant", "1/1,1", "--horizon", "-1"], "--horizon"),
        (&["--plant", "1/1,1", "--horizon", "1e300"], "--horizon"),
    ];
    for (flags, flag) in cases {
        let mut args = vec!["step"];
        args.extend_from_slice(flags);
        args.extend_from_slice(&base);
        let line = assert_bad_input(&args);
        assert!(
            line.starts_with(&format!("error: {flag}: ")),
            "{flags:?}: {line}"
        );
    }
    // The controller flags go through the shared parser: the same refusals as `freq`.
    let line = assert_bad_input(&["step", "--kp", "1", "--ti", "0", "--td", "0"]);
    assert!(line.starts_with("error: --ti: "), "{line}");
    let line = assert_bad_input(&["step", "--kp", "1", "--ti", "1", "--td", "0.1", "--tf", "0"]);
    assert!(line.starts_with("error: --tf: "), "{line}");
}

#[test]
fn long_horizon_keeps_the_load_response_resolved() {
    // Regression: with --horizon 1e6 the load response was sampled on the reference's grid
    // (1000 s steps after the fast modes had expired) and came out as 1e-16 everywhere.
    // PI Kp = 1, Ti = 1 on 1/(s + 1): load response s/(s + 1)² · 1/s, y = t e^{−t}, peak 1/e at 1 s.
    let v = json(&[
        "step",
        "--plant",
        "1/1,1",
        "--kp",
        "1",
        "--ti",
        "1",
        "--td",
        "0",
        "--horizon",
        "1e6",
        "--json",
    ]);
    let d = &v["load_disturbance"];
    assert_relative_eq!(
        d["peak"].as_f64().unwrap(),
        (-1f64).exp(),
        max_relative = 1e-10
    );
    assert_relative_eq!(d["peak_time_s"].as_f64().unwrap(), 1.0, max_relative = 1e-8);
}
