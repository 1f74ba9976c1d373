//! Every command with settings reads `--config FILE`, and its flags override the file: one test
//! per command, each comparing a run with the file, with the file and an override, and without.

mod common;

use common::{assert_bad_input, json};

/// A configuration file in the temp folder, removed on drop.
struct TempConfig(std::path::PathBuf);

impl TempConfig {
    fn new(name: &str, text: &str) -> Self {
        let p = std::env::temp_dir().join(format!(
            "delta-pid-cli-config-{name}-{}.toml",
            std::process::id()
        ));
        std::fs::write(&p, text).unwrap();
        Self(p)
    }

    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TempConfig {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

#[test]
fn kinematics_and_dynamics_use_the_configured_robot() {
    let file = TempConfig::new(
        "robot",
        "[robot.geometry]\nupper_arm = 0.35\n[robot.masses]\nload_mass = 0.3\n",
    );
    let paper = json(&["ik", "--xyz", "0,0,-0.6", "--json"]);
    let longer = json(&["ik", "--xyz", "0,0,-0.6", "--json", "--config", file.path()]);
    assert_ne!(
        paper["theta"], longer["theta"],
        "a longer upper arm moves the joints"
    );
    let theta = longer["theta"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap().to_string())
        .collect::<Vec<_>>()
        .join(",");
    let back = json(&["fk", "--theta", &theta, "--json", "--config", file.path()]);
    for (x, want) in back["xyz"].as_array().unwrap().iter().zip([0.0, 0.0, -0.6]) {
        assert!((x.as_f64().unwrap() - want).abs() < 1e-9, "{back}");
    }
    let g0 = json(&["dynamics", "--theta", "0.1,0.1,0.1", "--json"]);
    let g1 = json(&[
        "dynamics",
        "--theta",
        "0.1,0.1,0.1",
        "--json",
        "--config",
        file.path(),
    ]);
    assert_ne!(g0["gravity"], g1["gravity"], "a heavier load changes N(θ)");
}

#[test]
fn freq_checks_against_the_configured_specs() {
    let eq32 = [
        "freq", "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413", "--json",
    ];
    assert_eq!(json(&eq32)["feasible"], true);
    // Eq. 32 has PM = 54.9°: a 60° requirement fails it.
    let file = TempConfig::new("spec", "[spec]\nphase_margin_deg = 60.0\n");
    let mut args = eq32.to_vec();
    args.extend(["--config", file.path()]);
    let v = json(&args);
    assert_eq!(v["feasible"], false);
    assert_eq!(v["phase_margin_deg"], json(&eq32)["phase_margin_deg"]);
}

#[test]
fn tune_takes_the_file_and_the_flags_override_it() {
    let file = TempConfig::new(
        "optimizer",
        "[optimizer]\ngenerations = 2\nscale = \"log\"\n[optimizer.pso_de]\npopulation = 8\n",
    );
    let from_file = json(&["tune", "--json", "--config", file.path()]);
    assert_eq!(from_file["population"], 8);
    assert_eq!(from_file["generations"], 2);
    assert_eq!(from_file["scale"], "log");
    let overridden = json(&[
        "tune",
        "--json",
        "--config",
        file.path(),
        "--population",
        "10",
        "--scale",
        "linear",
    ]);
    assert_eq!(overridden["population"], 10);
    assert_eq!(overridden["generations"], 2, "not overridden: the file's");
    assert_eq!(overridden["scale"], "linear");
    // The same run from flags alone gives the same result.
    let flags = json(&["tune", "--json", "--population", "10", "--generations", "2"]);
    assert_eq!(flags, overridden);
    // A file the study cannot use names its field.
    let bad = TempConfig::new("bad-pop", "[optimizer.pso_de]\npopulation = 2\n");
    let line = assert_bad_input(&["tune", "--config", bad.path()]);
    assert!(
        line.contains("optimizer.pso_de.population (line 2)"),
        "{line}"
    );
}

#[test]
fn simulate_takes_the_file_and_the_flags_override_it() {
    let paper = json(&["simulate", "--json"]);
    let file = TempConfig::new(
        "simulation",
        "[simulation]\ncontrol_rate_hz = 500.0\nintegration_step_s = 0.002\n",
    );
    let slow = json(&["simulate", "--json", "--config", file.path()]);
    assert_ne!(slow, paper, "a 500 Hz controller tracks differently");
    let overridden = json(&[
        "simulate",
        "--json",
        "--config",
        file.path(),
        "--control-rate",
        "1000",
    ]);
    assert_eq!(overridden, paper, "--control-rate overrides the file");
    // The robustness section: no noise and no disturbance is the nominal run.
    let quiet = TempConfig::new(
        "robustness",
        "[robustness]\nnoise_deg = 0.0\ndisturbance_amplitude_nm = 0.0\n",
    );
    let robust = json(&[
        "simulate",
        "--json",
        "--scenario",
        "robustness",
        "--config",
        quiet.path(),
    ]);
    assert_eq!(robust, paper);
    let noisy = json(&[
        "simulate",
        "--json",
        "--scenario",
        "robustness",
        "--config",
        quiet.path(),
        "--noise-deg",
        "0.1",
    ]);
    assert_ne!(noisy, paper, "--noise-deg overrides the file");
}

/// Issue #14, item 4: `config --check` runs what `reproduce` runs first, so a file that
/// `reproduce` refuses is refused by the check, with the same field named, one family each:
/// masses, geometry, integration step, disturbance window, array lengths, seeds, and tracking
/// runs that fail (a disturbance or gravity the paper's PID cannot hold).
#[test]
fn config_check_refuses_what_reproduce_refuses() {
    let families = [
        (
            "zero-masses",
            "[robot.masses]\nupper_arm_mass = 0.0\nelbow_mass = 0.0\nlower_arm_mass = 0.0\n\
             platform_mass = 0.0\nload_mass = 0.0\nmotor_inertia = 0.0\n",
            "robot.masses",
        ),
        (
            "unreachable",
            "[robot.geometry]\nlower_arm = 0.4\n",
            "robot.geometry",
        ),
        (
            "tiny-step",
            "[simulation]\nintegration_step_s = 1e-12\n",
            "simulation.integration_step_s",
        ),
        (
            "endless-disturbance",
            "[robustness]\ndisturbance_end_s = inf\n",
            "robustness.disturbance_end_s",
        ),
        (
            "junk-array",
            "[robustness]\ndisturbance_frequencies_rad_s = [10.0, 15.0, 20.0, \"zz\", {a=1}]\n",
            "robustness.disturbance_frequencies_rad_s",
        ),
        (
            "long-bounds",
            "[bounds]\nkp = [1.0, 5000.0, 7.0]\n",
            "bounds.kp",
        ),
        (
            "many-seeds",
            "[optimizer]\nseeds = 1000000000\n",
            "optimizer.seeds",
        ),
        (
            "strong-disturbance",
            "[robustness]\ndisturbance_amplitude_nm = 1e6\n",
            "robustness",
        ),
        (
            "heavy-gravity",
            "[robot.masses]\ngravity = 1e6\n",
            "robot.masses",
        ),
    ];
    let out = std::env::temp_dir().join(format!("delta-pid-cli-never-{}", std::process::id()));
    let out = out.to_str().unwrap();
    for (name, text, field) in families {
        let file = TempConfig::new(name, text);
        let check = assert_bad_input(&["config", "--check", file.path()]);
        assert!(
            check.contains(field),
            "{name}: check names not {field}: {check}"
        );
        let reproduce = assert_bad_input(&[
            "reproduce",
            "--config",
            file.path(),
            "--seeds",
            "1",
            "--mc-runs",
            "0",
            "--out",
            out,
            "--quiet",
        ]);
        assert_eq!(reproduce, check, "{name}: reproduce and the check differ");
        assert!(
            !std::path::Path::new(out).exists(),
            "{name}: no output folder"
        );
    }
}
