//! `delta-pid reproduce` and `delta-pid config` end to end: files written, progress only on
//! stderr, the default configuration round-trips, bad configuration files exit 2 naming the line.

mod common;

use std::process::Output;

use common::{assert_bad_output, run};

fn assert_bad_input(out: &Output, needle: &str) {
    let stderr = assert_bad_output(out, needle);
    assert!(stderr.contains(needle), "{stderr} lacks {needle}");
}

fn temp(name: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("delta-pid-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

#[test]
fn reproduce_writes_the_report_quietly() {
    let dir = temp("reproduce");
    let out = run(&[
        "reproduce",
        "--out",
        dir.to_str().unwrap(),
        "--seeds",
        "1",
        "--quiet",
        "--mc-runs",
        "3",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "--quiet prints nothing on stderr");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("report.md"));
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("1 tuning seeds per algorithm"));
    // Fig. 5: the paper's three rows, then swarm-opt's other algorithms marked beyond the paper.
    for row in ["| PSO-DE | ", "| PSO | ", "| DE | "] {
        assert!(report.contains(row), "{row} missing");
    }
    for name in ["JDE", "LSHADE", "CMAES", "NELDER-MEAD"] {
        assert!(
            report.contains(&format!("| {name} (beyond the paper) | ")),
            "{name} row missing"
        );
    }
    assert!(report.contains("each with a budget of 2550 evaluations"));
    // The Monte-Carlo section with its runs, figures and the Table VII emulation.
    assert!(report.contains("## Robustness beyond the paper"));
    assert!(report.contains("### Table VII, emulated") && report.contains("not a reproduction"));
    assert!(report.contains("| 0.3 kg |") && report.contains("1.172, 0.940, 1.760"));
    let runs = std::fs::read_to_string(dir.join("robustness_runs.csv")).unwrap();
    assert_eq!(
        runs.lines().count(),
        1 + 3 * 3,
        "header + 3 runs of each controller: Eq. 32, [2], the tracking-tuned PID"
    );
    assert!(runs.contains("\ntracking-tuned-pid,0,"), "{runs}");
    assert!(report.contains("- `tracking-tuned-pid`: PID parallel Kp = "));
    assert!(report.contains("computed only with `reproduce --beyond-pid`"));
    assert!(dir.join("robustness_rms.svg").exists() && dir.join("robustness.json").exists());
    for f in [
        "report.md",
        "results.json",
        "frequency.csv",
        "convergence.csv",
        "fig05_convergence.svg",
        "fig06_bode.svg",
        "fig07_complementary_sensitivity.svg",
        "fig08_sensitivity.svg",
        "fig09_desired_cartesian.svg",
        "fig10_desired_joint.svg",
        "fig11_error_cartesian_nominal.svg",
        "fig12_error_joint_nominal.svg",
        "fig13_error_cartesian_robustness.svg",
        "fig14_error_joint_robustness.svg",
        "tracking_nominal_robust_pid.csv",
        "tracking_robustness_angel_viola.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
        assert!(stdout.contains(&format!("  {f}\n")), "{f} not listed");
    }

    // results.json: the numbers behind the report, re-read from disk.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let eq32 = &json["frequency"]["robust_pid"];
    approx::assert_abs_diff_eq!(
        eq32["phase_margin_deg"].as_f64().unwrap(),
        54.9,
        epsilon = 0.05
    );
    approx::assert_abs_diff_eq!(eq32["t_at_wt_db"].as_f64().unwrap(), -17.1, epsilon = 0.05);
    approx::assert_abs_diff_eq!(eq32["s_at_ws_db"].as_f64().unwrap(), -25.6, epsilon = 0.05);
    assert_eq!(eq32["feasible"], true);
    assert_eq!(json["frequency"]["angel_viola"]["feasible"], false);
    assert_eq!(json["tuning"]["algorithms"].as_array().unwrap().len(), 3);
    let tracking = json["tracking"].as_array().unwrap();
    assert_eq!(tracking.len(), 6);
    for t in tracking {
        let rms = t["ours"]["rms_position_mm"].as_array().unwrap();
        assert!(
            rms.iter()
                .all(|v| v.as_f64().is_some_and(|v| v.is_finite() && v > 0.0)),
            "{t}"
        );
    }

    // report.md: each paper number beside ours.
    for needle in [
        "54.9",
        "76.6",
        "-17.1",
        "-25.6",
        "0.539",
        "1.662",
        "0.518",
        "1.739",
        "ratio [2]/robust",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }

    // Figures: axis labels with units, legends, spec bounds.
    let svg = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let bode = svg("fig06_bode.svg");
    assert!(
        bode.contains("ω (rad/s)") && bode.contains("|L(jω)| (dB)") && bode.contains("PM (Eq. 32)")
    );
    assert!(svg("fig07_complementary_sensitivity.svg").contains("spec (d)"));
    assert!(svg("fig08_sensitivity.svg").contains("spec (e)"));
    let err = svg("fig11_error_cartesian_nominal.svg");
    assert!(err.contains("error (mm)") && err.contains("method of [2]") && err.contains("t (s)"));
    assert!(svg("fig05_convergence.svg").contains("best known"));

    // Beyond the paper (issue 9): the section comes after the paper's, with its files.
    let paper_end = report
        .find("## Beyond the paper: tuning for tracking")
        .expect("the tracking section");
    assert!(report[..paper_end].contains("ratio [2]/robust"));
    for f in [
        "pareto.csv",
        "pareto.svg",
        "tracking_study.json",
        "tracking_fig11_error_cartesian_nominal.svg",
        "tracking_fig14_error_joint_robustness.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
        assert!(stdout.contains(&format!("  {f}\n")), "{f} not listed");
    }
    let study: serde_json::Value = serde_json::from_str(&svg("tracking_study.json")).unwrap();
    let rms = |key: &str| {
        let c = study["controllers"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["key"] == key)
            .unwrap();
        c["nominal"]["rms_mm"].as_f64().unwrap()
    };
    assert!(rms("tracking_tuned") <= 0.27 * rms("robust_pid"));
    assert!(svg("tracking_fig11_error_cartesian_nominal.svg").contains("tuned for tracking"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn reproduce_refuses_an_unwritable_output_before_any_work() {
    let file = temp("not-a-folder");
    std::fs::write(&file, "not a folder").unwrap();
    let out = run(&["reproduce", "--out", file.to_str().unwrap(), "--quiet"]);
    // A file where the folder should be is the user's input (exit 2), refused before any work.
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains(file.to_str().unwrap()), "{stderr}");
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn a_changed_robot_leaves_the_paper_tables_out() {
    let dir = temp("reproduce-heavy");
    let file = temp("heavy.toml");
    std::fs::write(&file, "[robustness]\nplant_mass_scale = 1.2\n").unwrap();
    let out = run(&[
        "reproduce",
        "--out",
        dir.to_str().unwrap(),
        "--seeds",
        "1",
        "--quiet",
        "--mc-runs",
        "0",
        "--config",
        file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    for t in json["tracking"].as_array().unwrap() {
        assert!(t.get("paper").is_none(), "{t}");
    }
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("tables are not shown beside these runs"));
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn default_config_round_trips_and_is_accepted() {
    let out = run(&["config", "--print-default"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("[robot.masses]") && text.contains("load_mass = 0.1"));
    let file = temp("default.toml");
    std::fs::write(&file, &text).unwrap();
    let out = run(&["config", "--check", file.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn bad_configuration_files_exit_2_naming_field_and_line() {
    let file = temp("bad.toml");
    // Validated by swarm-opt's own rules on deserialisation; the error names the key swarm-opt's
    // message is about, at its line.
    std::fs::write(&file, "[optimizer]\n\n[optimizer.de]\npopulation = 1\n").unwrap();
    let path = file.to_str().unwrap();
    assert_bad_input(
        &run(&["config", "--check", path]),
        "optimizer.de.population (line 4): population 1 is too small: DE needs at least 4",
    );
    assert_bad_input(&run(&["reproduce", "--config", path, "--quiet"]), "line 4");
    std::fs::write(&file, "[robot]\nupper_arm = 0.3 0.4\n").unwrap();
    assert_bad_input(&run(&["config", "--check", path]), "line 2");
    std::fs::write(&file, "[robot]\nwheels = 4\n").unwrap();
    assert_bad_input(&run(&["config", "--check", path]), "wheels");
    std::fs::remove_file(&file).unwrap();
    assert_bad_input(
        &run(&["config", "--check", "/no/such/file.toml"]),
        "/no/such/file.toml",
    );
    assert_bad_input(&run(&["reproduce", "--seeds", "0", "--quiet"]), "--seeds");
    assert_bad_input(&run(&["config"]), "--print-default");
}
