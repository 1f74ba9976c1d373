//! `freq`, `simulate` and `tune` with `--controller fopid|adrc` (issue 12): the JSON keys, the
//! PID path unchanged, and bad input (orders outside (0, 2), non-positive bandwidths, an
//! Oustaloup band without the crossover) → exit 2 naming the parameter.

mod common;

use common::{ADRC, FOPID, FOPID_TF, args, assert_bad_output, json, run};

#[test]
fn freq_reports_the_adrc_and_the_fopid_with_their_own_keys() {
    let v = json(&args(&[
        &["freq", "--controller", "adrc"],
        &ADRC,
        &["--json"],
    ]));
    assert_eq!(v["controller"], "adrc");
    assert_eq!(v["wc"], 40.0);
    assert_eq!(v["wo"], 200.0);
    assert_eq!(v["b0"], 1.0);
    assert!(v.get("ti").is_none());
    // PM depends on wo/wc only: 41.2 deg at wo = 5 wc (measured), so (a) fails.
    assert!((v["phase_margin_deg"].as_f64().unwrap() - 41.235).abs() < 1e-3);
    assert_eq!(v["feasible"], false);

    let v = json(&args(&[
        &["freq", "--controller", "fopid"],
        &FOPID,
        &FOPID_TF,
        &["--json"],
    ]));
    for k in [
        "kp",
        "ki",
        "kd",
        "lambda",
        "mu",
        "tf",
        "cost",
        "phase_margin_deg",
    ] {
        assert!(v[k].is_number(), "{k}: {v}");
    }
    // Stable by the Nyquist criterion, but spec (d) fails: sup |T| = -13.8 dB (measured).
    assert_eq!(v["feasible"], false);
    assert!((v["t_max_db"].as_f64().unwrap() + 13.846).abs() < 1e-3);

    // The PID path is unchanged.
    let v = json(&[
        "freq", "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413", "--json",
    ]);
    assert_eq!(v["feasible"], true);
    assert!((v["cost"].as_f64().unwrap() - 1.23714).abs() < 1e-4);
}

#[test]
fn bad_parameters_exit_2_naming_the_flag() {
    let simulate_fopid = args(&[&["simulate", "--controller", "fopid"], &FOPID, &FOPID_TF]);
    let cases: &[(&[&str], &str)] = &[
        (
            &["freq", "--controller", "adrc", "--wc", "0", "--wo", "200"],
            "--wc",
        ),
        (
            &["freq", "--controller", "adrc", "--wc", "40", "--wo", "-1"],
            "--wo",
        ),
        (
            &[
                "freq",
                "--controller",
                "adrc",
                "--wc",
                "40",
                "--wo",
                "200",
                "--b0",
                "0",
            ],
            "--b0",
        ),
        (
            &["freq", "--controller", "adrc", "--wc", "nan", "--wo", "200"],
            "--wc",
        ),
        (
            &[
                "freq",
                "--controller",
                "fopid",
                "--kp",
                "1",
                "--ki",
                "1",
                "--kd",
                "0",
                "--lambda",
                "2",
                "--mu",
                "1",
            ],
            "--lambda",
        ),
        (
            &[
                "freq",
                "--controller",
                "fopid",
                "--kp",
                "1",
                "--ki",
                "1",
                "--kd",
                "1",
                "--lambda",
                "1",
                "--mu",
                "0",
                "--tf",
                "0.01",
            ],
            "--mu",
        ),
        (
            &args(&[&simulate_fopid, &["--oustaloup-band", "1000,10000"]])[..],
            "--oustaloup-band",
        ),
        (
            &[
                "simulate",
                "--controller",
                "adrc",
                "--wc",
                "-3",
                "--wo",
                "200",
            ],
            "--wc",
        ),
        (&["freq", "--controller", "adrc", "--wc", "40"], "--wo"),
        (&["simulate", "--wc", "40"], "--controller"),
    ];
    for (args, flag) in cases {
        let line = assert_bad_output(&run(args), &format!("{args:?}"));
        assert!(line.contains(flag), "{args:?}: {line}");
    }
}

#[test]
fn simulate_and_tune_the_adrc() {
    let v = json(&args(&[
        &["simulate", "--controller", "adrc"],
        &ADRC,
        &[
            "--adrc-reference",
            "derivatives",
            "--scenario",
            "robustness",
            "--json",
        ],
    ]));
    // Measured: [0.176, 0.186, 0.134] mm.
    let rms: Vec<f64> = v["rms_position_mm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(rms.iter().all(|e| *e < 0.3), "{rms:?}");
    let v = json(&["tune", "--controller", "adrc", "--seed", "1", "--json"]);
    assert_eq!(v["feasible"], true);
    assert!(v["cost"].as_f64().unwrap() < 0.0906, "{v}");
    assert!(v["wc"].is_number() && v["wo"].is_number());
}

/// `tune --controller fopid|adrc --objective tracking` (issue 12): the family's own keys, the
/// tracking objective's value and the full simulation's RMS per scenario; a small budget.
#[test]
fn tune_the_fopid_and_the_adrc_for_tracking() {
    let small = [
        "--generations",
        "3",
        "--population",
        "10",
        "--restarts",
        "1",
    ];
    let mut args = vec![
        "tune",
        "--controller",
        "fopid",
        "--objective",
        "tracking",
        "--seed",
        "3",
        "--json",
    ];
    args.extend(small);
    let v = json(&args);
    assert_eq!(v["controller"], "fopid");
    for k in ["kp", "ki", "kd", "lambda", "mu", "tf", "cost"] {
        assert!(v[k].is_number(), "{k}: {v}");
    }
    assert!(v.get("ti").is_none() && v.get("wc").is_none());
    assert_eq!(v["objective"]["name"], "tracking");
    let value = v["objective"]["value"].as_f64().unwrap();
    let rms: Vec<f64> = v["rms_position_mm"]["nominal"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // The objective is the quadratic mean of the nominal x, y, z RMS.
    let q = ((rms[0] * rms[0] + rms[1] * rms[1] + rms[2] * rms[2]) / 3.0).sqrt();
    assert!((value - q).abs() <= 1e-12 * q, "{value} {q}");
    assert_eq!(v["restarts"], 1);

    let mut args = vec![
        "tune",
        "--controller",
        "adrc",
        "--objective",
        "tracking",
        "--adrc-reference",
        "derivatives",
        "--scenarios",
        "nominal,load=0.3",
        "--json",
    ];
    args.extend(small);
    let v = json(&args);
    assert_eq!(v["controller"], "adrc");
    for k in ["wc", "wo", "b0"] {
        assert!(v[k].is_number(), "{k}: {v}");
    }
    assert!(v.get("kp").is_none() && v.get("lambda").is_none());
    assert_eq!(v["adrc_reference"], "derivatives");
    assert!(v["rms_position_mm"]["load=0.3"].is_array());
}

#[test]
fn more_bad_input_exits_2_naming_the_parameter() {
    // The FOPID without its orders (each case gives them).
    let fopid = args(&[
        &["simulate", "--controller", "fopid"],
        &FOPID[..6],
        &FOPID_TF,
    ]);
    let with = |extra: &[&'static str]| args(&[&fopid, extra]);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        // Orders outside (0, 2), or not numbers.
        (with(&["--lambda", "2.5", "--mu", "1"]), "--lambda"),
        (with(&["--lambda", "-0.5", "--mu", "1"]), "--lambda"),
        (with(&["--lambda", "0.9", "--mu", "2"]), "--mu"),
        (with(&["--lambda", "nan", "--mu", "1"]), "--lambda"),
        // Oustaloup bands: reversed, not positive, not two numbers, no crossover inside.
        (
            with(&[
                "--lambda",
                "0.9",
                "--mu",
                "1.1",
                "--oustaloup-band",
                "100,1",
            ]),
            "--oustaloup-band",
        ),
        (
            with(&[
                "--lambda",
                "0.9",
                "--mu",
                "1.1",
                "--oustaloup-band",
                "0,100",
            ]),
            "--oustaloup-band",
        ),
        (
            with(&[
                "--lambda",
                "0.9",
                "--mu",
                "1.1",
                "--oustaloup-band",
                "1,10,100",
            ]),
            "--oustaloup-band",
        ),
        (
            with(&[
                "--lambda",
                "0.9",
                "--mu",
                "1.1",
                "--oustaloup-band",
                "0.01,10",
            ]),
            "--oustaloup-band",
        ),
        // Non-positive bandwidths.
        (
            vec![
                "simulate",
                "--controller",
                "adrc",
                "--wc",
                "40",
                "--wo",
                "0",
            ],
            "--wo",
        ),
        (
            args(&[
                &["simulate", "--controller", "adrc"],
                &ADRC,
                &["--b0", "-1"],
            ]),
            "--b0",
        ),
        (
            vec!["freq", "--controller", "adrc", "--wc", "inf", "--wo", "200"],
            "--wc",
        ),
        // Tuning flags that do not belong together.
        (
            vec![
                "tune",
                "--controller",
                "fopid",
                "--adrc-reference",
                "derivatives",
            ],
            "--adrc-reference",
        ),
        (
            vec!["tune", "--controller", "adrc", "--scenarios", "nominal"],
            "--scenarios",
        ),
        (
            vec![
                "tune",
                "--controller",
                "fopid",
                "--objective",
                "tracking",
                "--scenarios",
                "load=-1",
            ],
            "load",
        ),
    ];
    for (args, flag) in &cases {
        let line = assert_bad_output(&run(args), &format!("{args:?}"));
        assert!(line.contains(flag), "{args:?}: {line}");
    }
}
