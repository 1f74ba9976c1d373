//! End-to-end tests of `delta-pid simulate`: JSON shape, agreement with the library, the CSV
//! export, and the bad-input contract (exit code 2, one line on stderr, nothing on stdout).

mod common;

use common::{assert_bad_input, custom_simulate, json, run};

use delta_pid::controllers::{ROBUST_PID_EQ32, angel_viola_2018};
use delta_pid::simulation::{CSV_HEADER, Controller, Scenario};

fn triple(v: &serde_json::Value, key: &str) -> [f64; 3] {
    let a = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array"));
    assert_eq!(a.len(), 3, "{key}");
    [0, 1, 2].map(|i| a[i].as_f64().expect("a number"))
}

const KEYS: [&str; 4] = [
    "rms_position_mm",
    "rms_joint_deg",
    "max_position_mm",
    "max_joint_deg",
];

#[test]
fn json_has_the_four_triples_and_matches_the_library() {
    let v = json(&["simulate", "--json"]);
    let obj = v.as_object().unwrap();
    assert_eq!(obj.len(), 4);
    let m = Scenario::nominal()
        .run(&Controller::RobustPid)
        .unwrap()
        .metrics;
    let expected = [
        m.rms_position_mm,
        m.rms_joint_deg,
        m.max_position_mm,
        m.max_joint_deg,
    ];
    for (key, e) in KEYS.iter().zip(expected) {
        // serde_json prints shortest round-trip decimals, but its default parser may be off by
        // one unit in the last place.
        let got = triple(&v, key);
        for i in 0..3 {
            approx::assert_relative_eq!(got[i], e[i], max_relative = 4.0 * f64::EPSILON);
        }
    }
}

#[test]
fn custom_gains_in_both_forms_equal_the_named_controllers() {
    let named = json(&["simulate", "--controller", "angel-viola", "--json"]);
    let g = angel_viola_2018();
    let list = format!("{},{},{},{}", g.kp(), g.ki(), g.kd(), g.tf());
    let custom = json(&[
        "simulate",
        "--controller",
        "custom",
        "--parallel-gains",
        &list,
        "--json",
    ]);
    assert_eq!(named, custom);
    // Standard form with Tf from eq. 23 is the robust PID of eq. 32.
    let s = ROBUST_PID_EQ32;
    let (kp, ti, td) = (s.kp().to_string(), s.ti().to_string(), s.td().to_string());
    let custom = json(&custom_simulate(&kp, &ti, &td, &["--json"]));
    assert_eq!(json(&["simulate", "--json"]), custom);
}

#[test]
fn robustness_is_seeded_and_feedforward_cuts_the_error() {
    let a = json(&[
        "simulate",
        "--scenario",
        "robustness",
        "--seed",
        "5",
        "--json",
    ]);
    let b = json(&[
        "simulate",
        "--scenario",
        "robustness",
        "--seed",
        "5",
        "--json",
    ]);
    let c = json(&[
        "simulate",
        "--scenario",
        "robustness",
        "--seed",
        "6",
        "--json",
    ]);
    assert_eq!(a, b);
    assert_ne!(a, c);
    // The scenario switches compose: no noise and no disturbance is the nominal scenario.
    let quiet = json(&[
        "simulate",
        "--scenario",
        "robustness",
        "--noise-deg",
        "0",
        "--no-disturbance",
        "--json",
    ]);
    assert_eq!(quiet, json(&["simulate", "--json"]));
    let fine = json(&["simulate", "--substeps", "2", "--json"]);
    for key in KEYS {
        for (a, b) in triple(&fine, key).iter().zip(triple(&quiet, key)) {
            assert!(((a - b) / b).abs() < 1e-6, "{key}: {a} vs {b}");
        }
    }
    let ff = json(&["simulate", "--feedforward", "--json"]);
    let plain = json(&["simulate", "--json"]);
    for i in 0..3 {
        assert!(triple(&ff, "rms_joint_deg")[i] < 0.01 * triple(&plain, "rms_joint_deg")[i]);
    }
    let heavy = json(&[
        "simulate",
        "--scenario",
        "robustness",
        "--plant-load-mass",
        "0.5",
        "--json",
    ]);
    assert!(triple(&heavy, "rms_position_mm")[2] > triple(&a, "rms_position_mm")[2]);
}

#[test]
fn csv_is_written_with_a_header_and_one_row_per_tick() {
    let dir = std::env::temp_dir().join(format!("delta-pid-cli-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("series.csv");
    let p = path.to_str().unwrap();
    let out = run(&["simulate", "--controller", "angel-viola", "--csv", p]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8(out.stdout).unwrap().contains("RMS (mm)"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    assert_eq!(lines.clone().count(), 12_001);
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last.len(), 19);
    approx::assert_relative_eq!(last[0], 12.0, epsilon = 1e-12);
    std::fs::remove_dir_all(&dir).unwrap();
    // A file in a folder that does not exist is the user's input, refused before the run:
    // exit 2, one line naming --csv, nothing on stdout.
    let out = run(&["simulate", "--csv", "/nonexistent-dir/x/series.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8(out.stderr)
            .unwrap()
            .trim_end()
            .lines()
            .count(),
        1
    );
}

/// Issue #14, item 2: a long run streams. At 25 kHz over the 12 s of Table III (300 001 ticks)
/// a held run needs at least 300 001 × (2 × 104 + 152) B ≈ 108 MB (the reference, twice while it
/// is sampled, and the series); the streamed run stays under a 32 MiB virtual-memory limit
/// (the program itself needs about 20 MiB), writes every row and its CSV is the library's series
/// byte for byte.
#[cfg(unix)]
#[test]
fn a_long_run_streams_in_bounded_memory() {
    const LIMIT_KB: u64 = 32 * 1024;
    let dir = std::env::temp_dir().join(format!("delta-pid-cli-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("long.csv");
    let p = path.to_str().unwrap();
    let args = ["simulate", "--control-rate", "25000", "--csv", p, "--json"];
    let out = common::run_limited(&args, LIMIT_KB, 300, "", "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 1 + 300_001);
    let last = text.lines().last().unwrap();
    approx::assert_relative_eq!(
        last.split(',').next().unwrap().parse::<f64>().unwrap(),
        12.0,
        epsilon = 1e-12
    );
    assert!(
        triple(&m, "rms_joint_deg")
            .iter()
            .all(|x| x.is_finite() && *x > 0.0)
    );
    std::fs::remove_dir_all(&dir).unwrap();

    // At the paper's rate the streamed CSV and metrics are the library's held run byte for byte.
    let path = std::env::temp_dir().join(format!("delta-pid-cli-paper-{}.csv", std::process::id()));
    let p = path.to_str().unwrap();
    let cli = run(&["simulate", "--scenario", "robustness", "--csv", p, "--json"]);
    let cli = String::from_utf8(cli.stdout).unwrap();
    let lib = Scenario::robustness()
        .with_series(true)
        .run(&Controller::RobustPid)
        .unwrap();
    let mut expected = Vec::new();
    lib.series.unwrap().write_csv(&mut expected).unwrap();
    assert!(std::fs::read(&path).unwrap() == expected, "CSV differs");
    // (The JSON numbers are the shortest round-trip text; serde_json's default parser may read
    // them back one ulp off, so the metrics are compared as text.)
    for (key, lib) in [
        ("rms_joint_deg", lib.metrics.rms_joint_deg),
        ("max_position_mm", lib.metrics.max_position_mm),
    ] {
        let text = format!("\"{key}\":{}", serde_json::json!(lib));
        assert!(cli.contains(&text), "{text} not in {cli}");
    }
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_bad_input(&["simulate", "--controller", "pid"]);
    assert_bad_input(&["simulate", "--scenario", "windy"]);
    assert_bad_input(&["simulate", "--controller", "custom"]);
    assert_bad_input(&[
        "simulate",
        "--controller",
        "custom",
        "--kp",
        "10",
        "--ti",
        "1",
    ]);
    assert_bad_input(&[
        "simulate",
        "--controller",
        "custom",
        "--parallel-gains",
        "1,2,3",
    ]);
    assert_bad_input(&[
        "simulate",
        "--controller",
        "custom",
        "--parallel-gains",
        "1,2,x,4",
    ]);
    assert_bad_input(&[
        "simulate",
        "--controller",
        "custom",
        "--parallel-gains",
        "-1,2,3,4",
    ]);
    assert_bad_input(&custom_simulate("1", "1", "1", &["--tf", "0"]));
    assert_bad_input(&custom_simulate(
        "1",
        "1",
        "1",
        &["--parallel-gains", "1,2,3,4"],
    ));
    assert_bad_input(&["simulate", "--kp", "1000"]);
    assert_bad_input(&["simulate", "--plant-load-mass", "-0.1"]);
    assert_bad_input(&["simulate", "--seed", "-3"]);
    assert_bad_input(&["simulate", "--kp"]);
    assert_bad_input(&["simulate", "--control-rate", "0"]);
    assert_bad_input(&["simulate", "--substeps", "0"]);
    assert_bad_input(&["simulate", "--noise-deg", "-0.1"]);
    assert_bad_input(&["simulate", "--control-rate", "1e12"]);
}
