//! `freq --plant NUM/DEN [--delay L] [--sampled-at HZ]` (issue 11): every margin, Ms, Mt, the
//! delay margin and stability in the JSON; the paper's loop unchanged by default; bad plants,
//! delays and rates are bad input (exit 2, one line on stderr, nothing on stdout).

mod common;

use common::{assert_bad_input, json};

const EQ32: [&str; 6] = ["--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413"];

fn freq(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["freq", "--json"];
    args.extend_from_slice(&EQ32);
    args.extend_from_slice(extra);
    json(&args)
}

#[test]
fn default_plant_keeps_the_paper_values_and_adds_the_margins() {
    let v = freq(&[]);
    assert!((v["phase_margin_deg"].as_f64().unwrap() - 54.903).abs() < 1e-3);
    assert!((v["t_at_wt_db"].as_f64().unwrap() - -17.118).abs() < 1e-3);
    assert_eq!(v["feasible"], true);
    // The margins of the same loop: the PM list holds the spec's PM, bit for bit.
    let pms = v["phase_margins_deg"].as_array().unwrap();
    assert_eq!(pms.len(), 1);
    assert_eq!(pms[0]["deg"], v["phase_margin_deg"]);
    assert_eq!(v["stable"], true);
    let ms = v["ms"].as_f64().unwrap();
    assert!(ms > 1.0 && ms < 1.3, "{ms}");
    // The explicit 1/s² goes through the general path and agrees.
    let w = freq(&["--plant", "1/1,0,0"]);
    assert!(
        (w["phase_margin_deg"].as_f64().unwrap() - v["phase_margin_deg"].as_f64().unwrap()).abs()
            < 1e-9
    );
    assert_eq!(w["stable"], true);
}

#[test]
fn pidtune_example_with_and_without_delay() {
    // PI Kp = 1.14, Ki = 0.454 (Ti = Kp/Ki) on 1/(s + 1)³: PM 60° at 0.52 rad/s.
    let ti = format!("{}", 1.14 / 0.454);
    let base = ["freq", "--json", "--kp", "1.14", "--ti", &ti, "--td", "0"];
    let mut args = base.to_vec();
    args.extend_from_slice(&["--plant", "1/1,3,3,1"]);
    let v = json(&args);
    let pm = &v["phase_margins_deg"][0];
    assert!((pm["deg"].as_f64().unwrap() - 60.0).abs() < 0.05, "{v}");
    assert!((pm["rad_s"].as_f64().unwrap() - 0.52).abs() < 0.005);
    assert_eq!(v["stable"], true);
    let dm = v["delay_margin_s"].as_f64().unwrap();
    // A dead time just below the delay margin keeps the loop stable, just above it does not.
    for (factor, stable) in [(0.98, true), (1.02, false)] {
        let d = format!("{}", factor * dm);
        let mut args = base.to_vec();
        args.extend_from_slice(&["--plant", "1/1,3,3,1", "--delay", &d]);
        let w = json(&args);
        assert_eq!(w["stable"], stable, "{factor}: {w}");
        assert!(!w["gain_margins_db"].as_array().unwrap().is_empty());
    }
}

#[test]
fn sampled_at_one_kilohertz() {
    // Eq. 32 at 1 kHz: PM 52.7099° at 76.5588 rad/s (python-control agrees,
    // crates/freqspec/scripts), against 54.903° continuous.
    let v = freq(&["--sampled-at", "1000"]);
    let pm = v["phase_margins_deg"][0]["deg"].as_f64().unwrap();
    assert!((pm - 52.7099).abs() < 1e-4, "{pm}");
    assert_eq!(v["stable"], true);
    // The specs (a)–(e) of the sampled loop, through LoopSpec::evaluate_sampled: the same
    // crossover as the margins list, bit for bit.
    let spec_pm = v["phase_margin_deg"].as_f64().unwrap();
    assert!((spec_pm - 52.7099).abs() < 1e-4, "{v}");
    assert_eq!(v["phase_margin_deg"], v["phase_margins_deg"][0]["deg"]);
    let wc = v["gain_crossover_rad_s"].as_f64().unwrap();
    assert!((wc - 76.5588).abs() < 1e-4, "{wc}");
    assert_eq!(
        v["gain_crossover_rad_s"],
        v["phase_margins_deg"][0]["rad_s"]
    );
    // (a) PM >= 45°, (b), (d), (e) and stability still hold at 1 kHz.
    assert_eq!(v["feasible"], true, "{v}");
    for key in ["t_at_wt_db", "s_at_ws_db", "t_max_db", "s_max_db", "cost"] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}: {v}");
    }
    assert_eq!(v["plant"]["sampled_at_hz"], 1000.0);
    // The continuous loop's values differ: the report is the sampled loop's.
    let c = freq(&[]);
    assert!((c["phase_margin_deg"].as_f64().unwrap() - spec_pm).abs() > 2.0);
    // The table names the sampled loop and shows its spec lines.
    let mut args = vec!["freq"];
    args.extend_from_slice(&EQ32);
    args.extend_from_slice(&["--sampled-at", "1000"]);
    let out = common::run(&args);
    assert!(out.status.success());
    let out = String::from_utf8(out.stdout).unwrap();
    assert!(out.contains("sampled at 1000 Hz"), "{out}");
    assert!(
        out.contains("(a) phase margin (deg)") && out.contains("52.710"),
        "{out}"
    );
}

#[test]
fn sampled_rate_too_low_for_the_specs_is_bad_input() {
    // The paper's ωt = 350 rad/s is above the Nyquist frequency π·100 of 100 Hz.
    let mut args = vec!["freq", "--json"];
    args.extend_from_slice(&EQ32);
    args.extend_from_slice(&["--sampled-at", "100"]);
    let line = assert_bad_input(&args);
    assert!(
        line.contains("--sampled-at") && line.contains("omega_t"),
        "{line}"
    );
}

#[test]
fn bad_plants_delays_and_rates_are_bad_input() {
    for extra in [
        &["--plant", "1/"][..],
        &["--plant", "/1,1"],
        &["--plant", "1/0,0"],
        &["--plant", "1,0,0/1,1"],
        &["--plant", "1/1,nan"],
        &["--plant", "inf/1,1"],
        &["--plant", "1,1"],
        &["--delay", "-0.1"],
        &["--delay", "nan"],
        &["--sampled-at", "0"],
        &["--sampled-at", "-5"],
        &["--sampled-at", "1000", "--delay", "0.0015"],
    ] {
        let mut args = vec!["freq", "--json"];
        args.extend_from_slice(&EQ32);
        args.extend_from_slice(extra);
        let line = assert_bad_input(&args);
        let flag = extra[extra.len() - 2];
        assert!(line.contains(flag), "{extra:?}: {line}");
    }
}
