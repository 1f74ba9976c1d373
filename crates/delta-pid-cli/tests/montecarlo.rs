//! `delta-pid montecarlo`: the JSON summary matches the library's study (and `--serial` the
//! parallel run), `--out` writes one CSV row per run and the box plots, and bad uncertainty files
//! exit 2 with the field and line named.

mod common;

use common::{assert_bad_input, json, run};
use delta_pid::robustness::{MonteCarlo, Uncertainty};
use delta_pid::simulation::Controller;

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("delta-pid-mc-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn json_summary_is_the_librarys_and_serial_is_parallel() {
    let args = ["montecarlo", "--runs", "3", "--seed", "9", "--json"];
    let parallel = json(&args);
    let serial = json(&[&args[..], &["--serial"]].concat());
    assert_eq!(parallel, serial);
    let study = MonteCarlo::new(Uncertainty::default(), 3, 9)
        .unwrap()
        .run(&[Controller::RobustPid, Controller::AngelViola])
        .unwrap();
    let summaries = parallel["summaries"].as_array().unwrap();
    assert_eq!(summaries.len(), 2);
    for (s, lib) in summaries.iter().zip(&study.summaries) {
        assert_eq!(s["controller"], lib.controller);
        assert_eq!(s["completed"], 3);
        for axis in 0..3 {
            let got = s["rms_position_mm"][axis]["median"].as_f64().unwrap();
            assert_eq!(got.to_bits(), lib.rms_position_mm[axis].median.to_bits());
        }
    }
    assert_eq!(parallel["runs_per_controller"], 3);
    assert_eq!(parallel["uncertainty"]["mass_percent"], 10.0);
}

#[test]
fn out_writes_every_run_and_the_box_plots() {
    let base = temp_dir("out");
    let file = base.join("u.toml");
    let dir = base.join("study");
    std::fs::write(
        &file,
        "# fixed load, no backlash\nload_mass_kg = [0.3, 0.3]\nbacklash = false\n",
    )
    .unwrap();
    let out = run(&[
        "montecarlo",
        "--controller",
        "robust-pid",
        "--runs",
        "2",
        "--uncertainty",
        file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("robust-pid: 2 completed"), "{text}");
    let csv = std::fs::read_to_string(dir.join("montecarlo.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "header + one row per run");
    let header: Vec<&str> = lines[0].split(',').collect();
    for row in &lines[1..] {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), header.len());
        assert_eq!(cells[2], "completed");
        assert_eq!(cells[5], "0.3"); // the fixed load
        assert_eq!(cells[6], ""); // no backlash
    }
    for svg in ["montecarlo_rms.svg", "montecarlo_max.svg"] {
        let s = std::fs::read_to_string(dir.join(svg)).unwrap();
        assert!(s.contains("<svg") && s.contains("robust-pid"), "{svg}");
    }
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn bad_uncertainty_files_exit_2_naming_field_and_line() {
    let dir = temp_dir("bad");
    for (name, body, expect) in [
        (
            "percent",
            "geometry_mm = 0.1\nmass_percent = 100\n",
            "mass_percent (line 2)",
        ),
        (
            "negative",
            "backlash_deg = [-0.1, 0.2]\n",
            "backlash_deg (line 1)",
        ),
        (
            "nan",
            "# c\n\ninertia_percent = nan\n",
            "inertia_percent (line 3)",
        ),
        (
            "order",
            "load_mass_kg = [0.3, 0.1]\n",
            "load_mass_kg (line 1)",
        ),
        ("geometry", "geometry_mm = -1\n", "geometry_mm (line 1)"),
        ("unknown", "\nmass_prcent = 5\n", "line 2"),
        ("type", "friction = 3\n", "friction (line 1)"),
    ] {
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, body).unwrap();
        let err = assert_bad_input(&[
            "montecarlo",
            "--runs",
            "1",
            "--uncertainty",
            file.to_str().unwrap(),
        ]);
        assert!(err.contains(expect), "{name}: {err}");
    }
    let missing = dir.join("missing.toml");
    assert_bad_input(&["montecarlo", "--uncertainty", missing.to_str().unwrap()]);
    assert_bad_input(&["montecarlo", "--runs", "0"]);
    assert_bad_input(&["montecarlo", "--controller", "pid"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Files beside `dir` that a staged write would leave behind (`.NAME.partial-…`, `.NAME.old-…`).
fn leftovers(dir: &std::path::Path) -> Vec<String> {
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    std::fs::read_dir(dir.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n.starts_with(&format!(".{name}.partial")) || n.starts_with(&format!(".{name}.old"))
        })
        .collect()
}

#[test]
fn out_folder_is_written_whole_replaced_whole_or_refused() {
    let base = temp_dir("atomic");
    let dir = base.join("study");
    let args = |d: &std::path::Path| {
        run(&[
            "montecarlo",
            "--controller",
            "robust-pid",
            "--runs",
            "1",
            "--out",
            d.to_str().unwrap(),
        ])
    };
    // A new folder: created whole, nothing left beside it.
    let out = args(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("montecarlo.csv").is_file());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // A previous study is replaced as a whole (a file of the old one that the new one does not
    // write is gone).
    std::fs::write(dir.join("stale.csv"), "old\n").unwrap();
    let out = args(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("montecarlo_rms.svg").is_file());
    assert!(
        !dir.join("stale.csv").exists(),
        "the previous study was merged into, not replaced"
    );
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // A folder of other files, or files without a previous study: refused before any work,
    // untouched.
    for (name, file) in [("notes", "notes.txt"), ("other", "other.csv")] {
        let d = base.join(name);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join(file), "mine\n").unwrap();
        let message = common::assert_bad_output(&args(&d), name);
        assert!(message.contains("--out"), "{message}");
        assert_eq!(std::fs::read_to_string(d.join(file)).unwrap(), "mine\n");
        assert!(!d.join("montecarlo.csv").exists());
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
    }
    std::fs::remove_dir_all(&base).unwrap();
}
