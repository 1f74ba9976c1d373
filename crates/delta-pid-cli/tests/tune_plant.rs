//! `delta-pid tune --plant`: tuning any plant (issue 11). The JSON contract (gains, every spec
//! with value and margin, the objective, the margins, stability), that the reported values are
//! those of the returned gains, the same seed giving the same bits, and bad specs or flags
//! (exit 2, one line on stderr naming the spec or flag, nothing on stdout).

mod common;

use common::{assert_bad_input, json};

const FOPDT: [&str; 4] = ["--plant", "1/1,1", "--delay", "0.5"];

fn tune(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["tune"];
    args.extend_from_slice(&FOPDT);
    args.extend_from_slice(&[
        "--population",
        "8",
        "--generations",
        "4",
        "--seed",
        "3",
        "--json",
    ]);
    args.extend_from_slice(extra);
    json(&args)
}

#[test]
fn a_load_iae_tune_reports_every_spec_margins_and_stability() {
    let v = tune(&[
        "--form",
        "pi",
        "--spec",
        "ms<=1.6,pm>=45,gm>=6,mt<=1.3",
        "--objective",
        "load-iae",
    ]);
    assert_eq!(v["form"], "pi");
    assert!(v["ti"].as_f64().unwrap() > 0.0 && v["td"] == 0.0);
    assert_eq!(v["objective"]["name"], "load-iae");
    assert_eq!(v["objective"]["value"], v["load_iae"]);
    let specs = v["specs"].as_array().unwrap();
    let names: Vec<&str> = specs.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["ms", "pm", "gm", "mt"]);
    for s in specs {
        let (value, margin) = (s["value"].as_f64().unwrap(), s["margin"].as_f64().unwrap());
        assert_eq!(s["satisfied"], margin >= 1e-9, "{s}");
        match s["name"].as_str().unwrap() {
            "ms" => assert!((margin - (1.6 - value)).abs() < 1e-12),
            "pm" => assert!((margin - (value - 45.0)).abs() < 1e-12),
            _ => {}
        }
    }
    // The spec values are the margins' analysis of the same loop.
    let ms = specs[0]["value"].as_f64().unwrap();
    assert!((v["ms"]["value"].as_f64().unwrap() - ms).abs() < 1e-9);
    let pm = specs[1]["value"].as_f64().unwrap();
    let pm_list = v["phase_margins_deg"].as_array().unwrap();
    let pm_min = pm_list
        .iter()
        .map(|c| c["value"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!((pm_min - pm).abs() < 1e-9, "{pm_min} {pm}");
    assert!(!v["gain_margins_db"].as_array().unwrap().is_empty());
    assert!(v["delay_margin_s"].as_f64().unwrap() > 0.0);
    assert_eq!(v["stable"], true);
    assert_eq!(v["feasible"], true);
    assert_eq!(v["pade_order"], 8);
    assert_eq!(v["plant"]["delay_s"], 0.5);
    // Same seed, same bits.
    let again = tune(&[
        "--form",
        "pi",
        "--spec",
        "ms<=1.6,pm>=45,gm>=6,mt<=1.3",
        "--objective",
        "load-iae",
    ]);
    assert_eq!(v, again);
}

#[test]
fn a_flat_phase_pid_for_a_rational_plant() {
    let v = json(&[
        "tune",
        "--plant",
        "1/1,3,3,1",
        "--spec",
        "pm>=50,wc=0.2..2,flat@0.25<=10",
        "--population",
        "8",
        "--generations",
        "4",
        "--json",
    ]);
    assert_eq!(v["form"], "pid");
    assert_eq!(v["objective"]["name"], "flat-phase");
    assert!(v["td"].as_f64().unwrap() > 0.0);
    let tf = v["tf"].as_f64().unwrap();
    let (ti, td) = (v["ti"].as_f64().unwrap(), v["td"].as_f64().unwrap());
    assert!((tf - ti.min(td) / 10.0).abs() <= 1e-15 * tf.max(1.0));
    assert_eq!(v["plant"]["delay_s"], 0.0);
    assert_eq!(v["specs"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_specs_and_flags_are_named() {
    let base = ["tune", "--plant", "1/1,1", "--delay", "0.5", "--form", "pi"];
    let bad = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        assert_bad_input(&args)
    };
    for (spec, named) in [
        ("pm>60", "'pm>60'"),
        ("ms<=x", "'ms<=x'"),
        ("wc=1", "'wc=1'"),
        ("zz<=1", "'zz<=1'"),
        ("ms<=0.9", "spec ms"),
        ("pm>=200", "spec pm"),
        ("wc=2..1", "spec wc"),
        ("ms<=1.4,ms<=1.5", "spec ms"),
    ] {
        let e = bad(&["--spec", spec, "--objective", "load-iae"]);
        assert!(e.contains("--spec") && e.contains(named), "{spec}: {e}");
    }
    let e = bad(&["--objective", "load-iae"]);
    assert!(e.contains("--objective") && e.contains("load-iae"), "{e}");
    let e = bad(&["--spec", "ms<=1.4"]); // flat-phase needs pm
    assert!(e.contains("spec pm"), "{e}");
    let e = assert_bad_input(&[
        "tune", "--plant", "1/1,1", "--delay", "-1", "--spec", "pm>=50",
    ]);
    assert!(e.contains("--delay"), "{e}");
    let e = assert_bad_input(&["tune", "--plant", "1,0,0/1,1", "--spec", "pm>=50"]);
    assert!(e.contains("--plant"), "{e}");
    let e = assert_bad_input(&["tune", "--spec", "pm>=50"]);
    assert!(e.contains("--spec needs --plant"), "{e}");
    for objective in ["load-iae", "step-iae", "load-itae", "step-itae"] {
        let e = assert_bad_input(&["tune", "--objective", objective]);
        assert!(e.contains("needs --plant"), "{e}");
    }
    let e = assert_bad_input(&[
        "tune", "--plant", "1/1,1", "--spec", "pm>=50", "--scale", "log",
    ]);
    assert!(e.contains("--scale"), "{e}");
    let e = assert_bad_input(&[
        "tune",
        "--plant",
        "1/1,1",
        "--form",
        "pd",
        "--spec",
        "ms<=1.4",
        "--objective",
        "step-iae",
    ]);
    assert!(e.contains("integral action"), "{e}");
}

#[test]
fn an_itae_tune_names_its_objective() {
    let v = tune(&[
        "--form",
        "pi",
        "--spec",
        "ms<=1.5",
        "--objective",
        "step-itae",
    ]);
    assert_eq!(v["objective"]["name"], "step-itae");
    assert!(v["objective"]["value"].as_f64().unwrap() > 0.0);
    assert_eq!(v["feasible"], true);
}
