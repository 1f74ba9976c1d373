//! `delta-pid montecarlo` with any controller of the study: custom PIDs, the FOPID and the ADRC
//! from the same flags as `simulate`, several labelled ones from a `--config` file, each summary
//! the library's bit for bit; bad gains and bad files exit 2 naming the flag, or the field and
//! its line.

mod common;

use common::{ADRC, FOPID, FOPID_TF, args, assert_bad_input, json, montecarlo};
use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand, StandardPid};
use delta_pid::robustness::{MonteCarlo, StudyController, Uncertainty};
use delta_pid::simulation::{Controller, JointController};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("delta-pid-mcc-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The JSON summaries' labels and RMS medians, against the library's study of `controllers`.
fn assert_same(value: &serde_json::Value, controllers: &[StudyController], runs: u64, seed: u64) {
    let study = MonteCarlo::new(Uncertainty::default(), runs, seed)
        .unwrap()
        .run(controllers)
        .unwrap();
    let summaries = value["summaries"].as_array().unwrap();
    assert_eq!(summaries.len(), controllers.len());
    for (s, lib) in summaries.iter().zip(&study.summaries) {
        assert_eq!(s["controller"], lib.controller);
        assert_eq!(s["completed"], lib.completed);
        for axis in 0..3 {
            for key in ["median", "worst"] {
                let want = match key {
                    "median" => lib.rms_position_mm[axis].median,
                    _ => lib.rms_position_mm[axis].worst,
                };
                // No run completed: NaN, written as null.
                let Some(got) = s["rms_position_mm"][axis][key].as_f64() else {
                    assert!(want.is_nan() && s["rms_position_mm"][axis][key].is_null());
                    continue;
                };
                // The same number up to serde_json's parser of the test side, which may round
                // the last bit (its feature float_roundtrip is off).
                let ulps = got.to_bits().abs_diff(want.to_bits());
                assert!(ulps <= 1, "{} {key}: {got} vs {want}", lib.controller);
            }
        }
    }
    let listed = value["controllers"].as_array().unwrap();
    assert_eq!(listed.len(), controllers.len());
}

#[test]
fn flags_give_custom_fopid_and_adrc_as_simulate_does() {
    let custom = json(&montecarlo(
        "2",
        &[
            "--controller",
            "robust-pid,custom",
            "--kp",
            "1500",
            "--ti",
            "1073.7",
            "--td",
            "0.045",
            "--seed",
            "5",
            "--json",
        ],
    ));
    let pid = StandardPid::with_eq23_filter(1500.0, 1073.7, 0.045).unwrap();
    assert_same(
        &custom,
        &[
            StudyController::from(Controller::RobustPid),
            StudyController::new("custom", Controller::Standard(pid)),
        ],
        2,
        5,
    );
    let beyond = json(&montecarlo(
        "2",
        &args(&[
            &["--controller", "fopid,adrc"],
            &FOPID,
            &FOPID_TF,
            &ADRC,
            &["--adrc-reference", "derivatives", "--seed", "5", "--json"],
        ]),
    ));
    let fopid = JointController::Fopid {
        gains: FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004).unwrap(),
        band: OustaloupBand::DELTA_1KHZ,
    };
    let adrc = JointController::Adrc {
        design: LinearAdrc::new(40.0, 200.0, 1.0).unwrap(),
        reference: AdrcReference::Derivatives,
    };
    assert_same(&beyond, &[fopid.into(), adrc.into()], 2, 5);
    assert_eq!(beyond["summaries"][0]["controller"], "fopid");
    assert_eq!(beyond["summaries"][1]["controller"], "adrc");
}

#[test]
fn a_config_file_labels_several_controllers_apart() {
    let dir = temp_dir("file");
    let file = dir.join("controllers.toml");
    std::fs::write(
        &file,
        "# two custom PIDs and an ADRC\n\
         [[controller]]\nkind = \"custom\"\nlabel = \"soft\"\nkp = 1000\nti = 1073.7\ntd = 0.05\n\n\
         [[controller]]\nkind = \"custom\"\nlabel = \"parallel\"\nparallel_gains = [583.42, 3012.1, 40.5073, 0.006943]\n\n\
         [[controller]]\nkind = \"adrc\"\nwc = 40\nwo = 200\n",
    )
    .unwrap();
    let path = file.to_str().unwrap();
    let value = json(&montecarlo(
        "2",
        &["--controller", "robust-pid", "--config", path, "--json"],
    ));
    let soft = StandardPid::with_eq23_filter(1000.0, 1073.7, 0.05).unwrap();
    let parallel =
        delta_pid::controllers::ParallelPid::new(583.42, 3012.1, 40.5073, 0.006943).unwrap();
    let adrc = JointController::Adrc {
        design: LinearAdrc::new(40.0, 200.0, 1.0).unwrap(),
        reference: AdrcReference::Position,
    };
    assert_same(
        &value,
        &[
            Controller::RobustPid.into(),
            StudyController::new("soft", Controller::Standard(soft)),
            StudyController::new("parallel", Controller::Parallel(parallel)),
            StudyController::new("adrc", adrc),
        ],
        2,
        2023,
    );
    // The file alone replaces the default pair.
    let alone = json(&montecarlo("1", &["--config", path, "--json"]));
    assert_eq!(alone["summaries"].as_array().unwrap().len(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_gains_exit_2_naming_the_flag() {
    for (flags, expect) in [
        (&["--controller", "custom"][..], "--kp"),
        (
            &[
                "--controller",
                "custom",
                "--kp",
                "-5",
                "--ti",
                "1",
                "--td",
                "0.01",
            ][..],
            "--kp",
        ),
        (
            &[
                "--controller",
                "custom",
                "--kp",
                "5",
                "--ti",
                "nan",
                "--td",
                "0.01",
            ][..],
            "--ti",
        ),
        (
            &["--controller", "custom", "--parallel-gains", "1,2,3"][..],
            "--parallel-gains",
        ),
        (&["--controller", "robust-pid", "--kp", "5"][..], "--kp"),
        (
            &args(&[&["--controller", "fopid"], &FOPID[..8]])[..],
            "--mu",
        ),
        (
            &args(&[
                &["--controller", "fopid"],
                &FOPID[..6],
                &["--lambda", "2.5", "--mu", "1.1"],
            ])[..],
            "--lambda",
        ),
        (&["--controller", "adrc", "--wc", "40"][..], "--wo"),
        (
            &["--controller", "adrc", "--wc", "-40", "--wo", "200"][..],
            "--wc",
        ),
        (
            &args(&[&["--controller", "adrc"], &ADRC, &["--no-ctc"]])[..],
            "--no-ctc",
        ),
        (
            &["--controller", "custom,fopid", "--kp", "1"][..],
            "--config",
        ),
        (&["--controller", "robust-pid,robust-pid"][..], "twice"),
        (&["--controller", "robust-pid", "--wc", "40"][..], "--wc"),
    ] {
        let err = assert_bad_input(&montecarlo("1", flags));
        assert!(err.contains(expect), "{flags:?}: {err}");
    }
}

#[test]
fn bad_config_files_exit_2_naming_field_and_line() {
    let dir = temp_dir("bad");
    let head = "[[controller]]\nkind = \"robust-pid\"\n\n";
    for (name, body, expect) in [
        (
            "kind",
            "[[controller]]\nkind = \"lqr\"\n",
            "controller[1].kind (line 2)",
        ),
        (
            "negative",
            &format!("{head}[[controller]]\nkind = \"custom\"\nkp = 100\nti = 1\ntd = -0.1\n")
                as &str,
            "controller[2].td (line 8)",
        ),
        (
            "nan",
            &format!("{head}[[controller]]\nkind = \"adrc\"\nwc = nan\nwo = 200\n"),
            "controller[2].wc (line 6)",
        ),
        (
            "foreign",
            "[[controller]]\nkind = \"adrc\"\nwc = 40\nwo = 200\nkp = 3\n",
            "controller[1].kp (line 5)",
        ),
        (
            "missing",
            "[[controller]]\nkind = \"fopid\"\nkp = 1\nki = 1\nkd = 1\nmu = 1\n",
            "controller[1] (line 2): kind fopid needs lambda",
        ),
        (
            "label",
            &format!(
                "{head}[[controller]]\nkind = \"custom\"\nlabel = \"robust-pid\"\nkp = 100\nti = 1\ntd = 0.1\n"
            ),
            "controller[2].label (line 6)",
        ),
        (
            "unknown",
            "[[controller]]\nkind = \"adrc\"\nomega = 3\n",
            "line 3",
        ),
        (
            "type",
            "[[controller]]\nkind = \"adrc\"\nwc = \"fast\"\nwo = 200\n",
            "controller[1].wc",
        ),
        (
            "band",
            "[[controller]]\nkind = \"fopid\"\nkp = 1500\nki = 400\nkd = 60\nlambda = 0.9\nmu = 1.1\noustaloup_band = [1000, 10000]\n",
            "oustaloup_band (line 8)",
        ),
        ("empty", "# nothing\n", "no [[controller]]"),
    ] {
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, body).unwrap();
        let err = assert_bad_input(&montecarlo("1", &["--config", file.to_str().unwrap()]));
        assert!(err.contains(expect), "{name}: {err}");
    }
    let missing = dir.join("missing.toml");
    assert_bad_input(&["montecarlo", "--config", missing.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The wiring of `reproduce --beyond-pid` end to end at a small budget (2 generations per
/// tuning run, 1 Monte-Carlo run per controller): its controllers reach the Monte-Carlo section.
/// The labels and the rows picked are checked at the paper's population by the unit test
/// `beyond_pid_puts_the_fopids_and_the_adrcs_into_the_monte_carlo_section`; this run took about
/// 100 s of CI with the paper's 50 generations.
#[test]
fn reproduce_beyond_pid_adds_the_fopid_and_the_adrc_to_the_study() {
    let dir = temp_dir("reproduce");
    let out = dir.join("out");
    let small = dir.join("small.toml");
    std::fs::write(&small, "[optimizer]\ngenerations = 2\n").unwrap();
    let run = common::run(&[
        "reproduce",
        "--beyond-pid",
        "--config",
        small.to_str().unwrap(),
        "--seeds",
        "1",
        "--mc-runs",
        "1",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(out.join("robustness.json")).unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let labels: Vec<&str> = value["summaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["controller"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels,
        [
            "robust-pid",
            "angel-viola",
            "tracking-tuned-pid",
            "fopid-flat-phase",
            "fopid-tracking-tuned",
            "adrc-flat-phase",
            "adrc-tracking-tuned"
        ]
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("- `fopid-flat-phase`: FOPID Kp = "),
        "{report}"
    );
    assert!(report.contains("the section \"Beyond PID\""));
    std::fs::remove_dir_all(&dir).unwrap();
}
