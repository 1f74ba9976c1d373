//! End-to-end tests of tuning for tracking (issue 9, beyond the paper): `tune --objective
//! tracking` reaches its target and reports full-simulation numbers that `simulate` reproduces,
//! `pareto` writes its front, and bad input exits 2 with one line on stderr and nothing on
//! stdout.

mod common;

use common::{assert_bad_input, json};

/// Eq. 32's nominal RMS, the quadratic mean of (0.888, 0.696, 0.630) mm (Table IV, ours).
const EQ32_NOMINAL_RMS_MM: f64 = 0.746;

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

fn quadratic_mean(v: &serde_json::Value) -> f64 {
    let a: Vec<f64> = v
        .as_array()
        .expect("three numbers")
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(a.len(), 3);
    (a.iter().map(|x| x * x).sum::<f64>() / 3.0).sqrt()
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("delta-pid-tracking-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn the_default_tracking_tune_beats_eq32_by_the_target_and_simulate_agrees() {
    let v = json(&["tune", "--objective", "tracking", "--json"]);
    assert_eq!(v["feasible"], serde_json::json!(true));
    assert_eq!(v["objective"]["name"], "tracking");
    let rms = v["objective"]["value"].as_f64().unwrap();
    assert!(
        rms <= 0.27 * EQ32_NOMINAL_RMS_MM,
        "nominal RMS {rms} mm against the target {}",
        0.27 * EQ32_NOMINAL_RMS_MM
    );
    let nominal = &v["rms_position_mm"]["nominal"];
    approx::assert_relative_eq!(quadratic_mean(nominal), rms, max_relative = 1e-12);
    for key in ["kp", "ti", "td", "tf", "cost", "evaluations", "history"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // The reported RMS is the full nonlinear simulation's: `simulate` gives the same bits.
    let (kp, ti, td) = (num(&v, "kp"), num(&v, "ti"), num(&v, "td"));
    let (kp, ti, td) = (kp.to_string(), ti.to_string(), td.to_string());
    let sim = json(&[
        "simulate",
        "--controller",
        "custom",
        "--kp",
        &kp,
        "--ti",
        &ti,
        "--td",
        &td,
        "--json",
    ]);
    assert_eq!(sim["rms_position_mm"], *nominal);
    // And specs (a)-(e) hold under `freq`'s general analysis, with the J `tune` reported.
    let f = json(&["freq", "--kp", &kp, "--ti", &ti, "--td", &td, "--json"]);
    assert_eq!(f["feasible"], serde_json::json!(true));
    approx::assert_relative_eq!(num(&f, "cost"), num(&v, "cost"), max_relative = 1e-9);
}

#[test]
fn scenarios_aggregate_by_worst_and_a_seed_repeats_its_bits() {
    let args = [
        "tune",
        "--objective",
        "tracking",
        "--scenarios",
        "nominal,load=0.3",
        "--aggregate",
        "worst",
        "--population",
        "8",
        "--generations",
        "3",
        "--restarts",
        "1",
        "--seed",
        "5",
        "--json",
    ];
    let a = json(&args);
    let b = json(&args);
    assert_eq!(a, b);
    let per = &a["rms_position_mm"];
    let worst = quadratic_mean(&per["nominal"]).max(quadratic_mean(&per["load=0.3"]));
    approx::assert_relative_eq!(
        a["objective"]["value"].as_f64().unwrap(),
        worst,
        max_relative = 1e-12
    );
    assert_eq!(a["objective"]["aggregate"], "worst");
    assert_eq!(a["restarts"], serde_json::json!(1));
}

#[test]
fn flat_phase_reports_its_objective() {
    let v = json(&["tune", "--population", "8", "--generations", "2", "--json"]);
    assert_eq!(v["objective"]["name"], "flat-phase");
    assert_eq!(v["objective"]["value"], v["cost"]);
    assert!(v.get("rms_position_mm").is_none());
}

#[test]
fn pareto_writes_its_front_and_it_dominates_eq32() {
    let dir = temp("pareto");
    let out = dir.to_str().unwrap();
    let v = json(&[
        "pareto",
        "--population",
        "24",
        "--generations",
        "15",
        "--out",
        out,
        "--json",
    ]);
    let front = v["front"].as_array().unwrap();
    assert!(!front.is_empty());
    for p in front {
        for key in [
            "kp",
            "ti",
            "td",
            "tf",
            "cost",
            "rms_position_mm",
            "feasible",
        ] {
            assert!(p.get(key).is_some(), "missing {key} in {p}");
        }
    }
    assert!(num(&v, "hypervolume") > 0.0);
    assert_eq!(v["evaluations"], serde_json::json!(24 * 16));
    let eq32 = &v["marked"]["robust_pid"];
    let (j, rms) = (num(eq32, "cost"), num(eq32, "rms_mm"));
    approx::assert_relative_eq!(rms, EQ32_NOMINAL_RMS_MM, max_relative = 1e-3);
    let dominating = front
        .iter()
        .filter(|p| p["feasible"] == serde_json::json!(true))
        .filter(|p| num(p, "cost") < j && num(p, "rms_mm") < rms)
        .count();
    assert!(dominating > 0);
    assert_eq!(v["dominating_eq32"], serde_json::json!(dominating));
    assert_eq!(
        v["marked"]["angel_viola"]["feasible"],
        serde_json::json!(false)
    );
    let csv = std::fs::read_to_string(dir.join("pareto.csv")).unwrap();
    assert!(csv.starts_with("kp,ti_s,td_s,tf_s,cost_j,rms_mm,feasible,rms_x_mm_nominal"));
    assert_eq!(csv.lines().count(), front.len() + 1);
    let svg = std::fs::read_to_string(dir.join("pareto.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("tuned for tracking"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pareto_refuses_a_folder_of_other_files_before_any_work() {
    let dir = temp("pareto-foreign");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine\n").unwrap();
    let message = assert_bad_input(&["pareto", "--out", dir.to_str().unwrap()]);
    assert!(
        message.contains("--out") && message.contains("notes.txt"),
        "{message}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine\n"
    );
    assert!(!dir.join("pareto.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_tracking_input_exits_2_with_one_line() {
    let tracking = ["tune", "--objective", "tracking"];
    for (extra, needle) in [
        (&["--scenarios", "bogus"][..], "bogus"),
        (&["--scenarios", "load=0"][..], "load"),
        (&["--scenarios", "load=-1"][..], "load"),
        (&["--scenarios", "load=inf"][..], "load"),
        (&["--scenarios", "load=NaN"][..], "load"),
        (&["--scenarios", "nominal,"][..], "scenario"),
        (&["--aggregate", "max"][..], "max"),
        (&["--restarts", "0"][..], "restarts"),
    ] {
        let args: Vec<&str> = tracking.iter().chain(extra).copied().collect();
        let line = assert_bad_input(&args);
        assert!(line.contains(needle), "{args:?}: {line}");
    }
    let line = assert_bad_input(&["tune", "--objective", "speed"]);
    assert!(line.contains("speed"), "{line}");
    let line = assert_bad_input(&["tune", "--scenarios", "nominal"]);
    assert!(line.contains("--objective tracking"), "{line}");
    for (args, needle) in [
        (&["pareto", "--population", "2"][..], "--population"),
        (&["pareto", "--population", "0"][..], "--population"),
        (&["pareto", "--generations", "0"][..], "generations"),
        (&["pareto", "--scenarios", "load=0"][..], "load"),
        (&["pareto", "--aggregate", "median"][..], "median"),
    ] {
        let dir = temp("bad");
        let out = dir.to_str().unwrap();
        let args: Vec<&str> = args.iter().copied().chain(["--out", out]).collect();
        let line = assert_bad_input(&args);
        assert!(line.contains(needle), "{args:?}: {line}");
        assert!(!dir.exists(), "{args:?}: bad input wrote {out}");
    }
}

/// Nelder–Mead starts infeasible on this problem and stays there: the answer is an infeasible
/// controller, reported as such with its full-simulation errors (it used to exit 1 when the
/// final report's simulation diverged).
#[test]
fn an_infeasible_outcome_is_reported_not_an_error() {
    let v = json(&[
        "tune",
        "--objective",
        "tracking",
        "--algorithm",
        "nelder-mead",
        "--json",
    ]);
    assert_eq!(v["feasible"], false);
    assert_eq!(v["objective"]["name"], "tracking");
    assert!(v["rms_position_mm"]["nominal"].is_array(), "{v}");
}
