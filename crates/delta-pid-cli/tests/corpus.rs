//! The hostile-user corpus of issue #14: families of adversarial inputs, each run through the
//! built binary, each checked against the CLI's contract:
//!
//! * exit 0 with valid output (one JSON object with `--json`), or
//! * exit 2 with one line on stderr naming the parameter as the user wrote it, nothing on stdout;
//! * exit 1 only for a failure while running (a diverging simulation, an I/O error of the system),
//!   also one line and nothing on stdout, and only where a family allows it;
//! * never a panic (101), an abort (134), a signal, or a hang (every run has a time-out);
//! * never more memory than stated: every run is under `ulimit -v` of
//!   [`MEMORY_LIMIT_KB`] (the CLI's 1 GiB estimate cap plus headroom; `MALLOC_ARENA_MAX=2` keeps
//!   the per-thread malloc arenas from inflating the virtual size);
//! * never partial output: a failed or concurrent `reproduce` leaves the previous folder as it was
//!   or replaces it whole; a failed `simulate --csv` leaves no file.
//!
//! The families: huge and tiny integers and floats for every numeric flag and for every numeric
//! field of the configuration file (walked from `config --print-default`), malformed, oversized
//! and special files (FIFO, devices, folders, symlinks), unwritable, foreign and racing output
//! folders, a late write failure (`ulimit -f`), closed pipes and full disks on stdout.
//!
//! Unix only (it drives the binary through `bash`, `ulimit`, `mkfifo`).

#![cfg(unix)]

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_delta-pid");
/// Virtual memory of every run, KiB: the CLI's estimate cap (1 GiB) plus 384 MiB for the
/// program, its threads and what the estimates round away.
const MEMORY_LIMIT_KB: u64 = 1024 * 1024 + 384 * 1024;
/// Seconds before a run counts as hung.
const TIMEOUT_S: u32 = 120;

/// A folder of this test's own, removed first.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("delta-pid-corpus-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `delta-pid args` under the memory limit and the time-out; `shell` is put before the
/// `exec` (e.g. `ulimit -f 64;`), `redirect` after it (e.g. `>/dev/full`).
fn run_with(args: &[&str], shell: &str, redirect: &str) -> Output {
    common::run_limited(args, MEMORY_LIMIT_KB, TIMEOUT_S, shell, redirect)
}

fn run(args: &[&str]) -> Output {
    run_with(args, "", "")
}

/// What a case may do besides exiting 0 or 2.
#[derive(Clone, Copy, PartialEq)]
enum Allow {
    /// 0 or 2 only.
    Input,
    /// Also 1: a failure while running (a diverging simulation).
    RunFailure,
}

/// The contract; `needles`: one of them must appear in the error line (the parameter as written).
fn contract(args: &[&str], out: &Output, needles: &[&str], allow: Allow) -> Result<i32, String> {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let what = format!("{args:?}");
    let Some(code) = out.status.code() else {
        return Err(format!("{what}: killed by a signal; stderr: {stderr}"));
    };
    let one_line =
        |stderr: &str| stderr.trim_end().lines().count() == 1 && stderr.starts_with("error: ");
    match code {
        0 => {
            if !out.stderr.is_empty() {
                return Err(format!("{what}: exit 0 with stderr {stderr}"));
            }
            if args.contains(&"--json") {
                if stdout.trim_end().lines().count() != 1 {
                    return Err(format!("{what}: not one JSON line: {stdout}"));
                }
                if serde_json::from_str::<serde_json::Value>(&stdout).is_err() {
                    return Err(format!("{what}: invalid JSON: {stdout}"));
                }
                if stdout.contains("NaN") || stdout.contains("null,") && args[0] == "simulate" {
                    return Err(format!("{what}: NaN in the output: {stdout}"));
                }
            } else if stdout.trim().is_empty() {
                return Err(format!("{what}: exit 0 without output"));
            }
        }
        2 => {
            if !out.stdout.is_empty() {
                return Err(format!("{what}: exit 2 with stdout {stdout}"));
            }
            if !one_line(&stderr) {
                return Err(format!("{what}: exit 2 without one error line: {stderr}"));
            }
            if !needles.is_empty() && !needles.iter().any(|n| stderr.contains(n)) {
                return Err(format!(
                    "{what}: the error names none of {needles:?}: {stderr}"
                ));
            }
        }
        1 if allow == Allow::RunFailure => {
            if !out.stdout.is_empty() || !one_line(&stderr) {
                return Err(format!(
                    "{what}: exit 1 without one line or with stdout: {stderr}"
                ));
            }
        }
        _ => {
            return Err(format!("{what}: exit {code}; stderr: {stderr}"));
        }
    }
    Ok(code)
}

/// Fails with every broken case listed.
fn report(family: &str, failures: &[String], cases: usize) {
    assert!(
        failures.is_empty(),
        "{family}: {} of {cases} cases break the contract:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(cases > 0, "{family}: no cases ran");
}

const HUGE_AND_TINY_INTEGERS: &[&str] = &[
    "18446744073709551615",
    "18446744073709551616",
    "4294967296",
    "4294967295",
    "1000000000",
    "10000000",
    "-1",
    "0",
    "1.5",
    "1e3",
    "",
    "abc",
    "0x10",
];

// 9e6 rather than the 8e6: `simulate` streams now (no memory per tick), so
// `--control-rate 8000000` (96 000 001 ticks, 9.6e7 RK4 steps) is accepted and runs for about
// 13 min; 9e6 passes the RK4 cap (1e8) and is refused up front.
const HUGE_AND_TINY_FLOATS: &[&str] = &[
    "1e309", "1e308", "-1e308", "1e-320", "-1e-320", "0", "-0", "-1", "nan", "NaN", "inf", "-inf",
    "1e-9", "9000000", "abc", "",
];

/// Every integer flag, with the others at values that keep an accepted run short.
#[test]
fn integer_flags() {
    let out_dir = scratch("int-out");
    let never = out_dir.join("never");
    let never = never.to_str().unwrap();
    let mc_out = out_dir.join("mc");
    let mc_out = mc_out.to_str().unwrap();
    let mut failures = Vec::new();
    let mut cases = 0;
    for v in HUGE_AND_TINY_INTEGERS {
        let runs: Vec<(Vec<&str>, &str, Allow)> = vec![
            (
                vec!["tune", "--population", v, "--generations", "1", "--json"],
                "--population",
                Allow::Input,
            ),
            (
                vec!["tune", "--generations", v, "--population", "4", "--json"],
                "--generations",
                Allow::Input,
            ),
            (
                vec![
                    "tune",
                    "--seed",
                    v,
                    "--generations",
                    "1",
                    "--population",
                    "4",
                    "--json",
                ],
                "--seed",
                Allow::Input,
            ),
            (
                vec!["reproduce", "--seeds", v, "--out", never, "--quiet"],
                "--seeds",
                Allow::Input,
            ),
            (
                vec!["montecarlo", "--runs", v, "--json"],
                "--runs",
                Allow::Input,
            ),
            (
                vec![
                    "reproduce",
                    "--mc-runs",
                    v,
                    "--seeds",
                    "1",
                    "--out",
                    mc_out,
                    "--quiet",
                ],
                "--mc-runs",
                Allow::Input,
            ),
            (
                vec![
                    "pareto",
                    "--population",
                    v,
                    "--generations",
                    "1",
                    "--out",
                    never,
                    "--json",
                ],
                "--population",
                Allow::Input,
            ),
            (
                vec!["simulate", "--substeps", v, "--json"],
                "--substeps",
                Allow::RunFailure,
            ),
            (
                vec![
                    "simulate",
                    "--scenario",
                    "robustness",
                    "--seed",
                    v,
                    "--json",
                ],
                "--seed",
                Allow::RunFailure,
            ),
        ];
        for (args, flag, allow) in runs {
            cases += 1;
            let out = run(&args);
            if let Err(e) = contract(&args, &out, &[flag], allow) {
                failures.push(e);
            }
        }
    }
    // `reproduce` and `pareto` only ever refused here: no folder was made.
    if Path::new(never).exists() {
        failures.push(format!("{never} was created by a refused run"));
    }
    report("integer flags", &failures, cases);
    std::fs::remove_dir_all(&out_dir).unwrap();
}

/// Every float flag of `simulate` and `freq`, and the triples of `ik`, `fk`, `dynamics`.
#[test]
fn float_flags() {
    let mut failures = Vec::new();
    let mut cases = 0;
    let pid = ["--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413"];
    for v in HUGE_AND_TINY_FLOATS {
        let gains = format!("{v},3012.1,40.5073,0.0069");
        let triple = format!("{v},0,-0.6");
        let mut runs: Vec<(Vec<String>, &str, Allow)> = Vec::new();
        let s = |a: &[&str]| a.iter().map(|x| (*x).to_owned()).collect::<Vec<_>>();
        runs.push((
            s(&["simulate", "--control-rate", v, "--json"]),
            "--control-rate",
            Allow::RunFailure,
        ));
        for flag in ["--noise-deg", "--plant-load-mass"] {
            runs.push((
                s(&["simulate", "--scenario", "robustness", flag, v, "--json"]),
                flag,
                Allow::RunFailure,
            ));
        }
        for (i, flag) in ["--kp", "--ti", "--td", "--tf"].iter().enumerate() {
            let mut sim = s(&["simulate", "--controller", "custom", "--json"]);
            let mut freq = s(&["freq", "--json"]);
            for k in 0..3 {
                if k != i {
                    sim.extend(s(&[pid[2 * k], pid[2 * k + 1]]));
                    freq.extend(s(&[pid[2 * k], pid[2 * k + 1]]));
                }
            }
            sim.extend(s(&[flag, v]));
            freq.extend(s(&[flag, v]));
            runs.push((sim, flag, Allow::RunFailure));
            // freq may find no gain crossover for an extreme gain: bad input naming the loop.
            runs.push((freq, flag, Allow::Input));
        }
        runs.push((
            s(&[
                "simulate",
                "--controller",
                "custom",
                "--parallel-gains",
                &gains,
                "--json",
            ]),
            "--parallel-gains",
            Allow::RunFailure,
        ));
        runs.push((
            s(&["ik", "--xyz", &triple, "--json"]),
            "--xyz",
            Allow::Input,
        ));
        runs.push((
            s(&["fk", "--theta", &triple, "--json"]),
            "--theta",
            Allow::Input,
        ));
        runs.push((
            s(&["dynamics", "--theta", &triple, "--json"]),
            "--theta",
            Allow::Input,
        ));
        runs.push((
            s(&[
                "dynamics",
                "--theta",
                "0.1,0.2,0.3",
                "--dtheta",
                &triple,
                "--json",
            ]),
            "--dtheta",
            Allow::Input,
        ));
        for (args, flag, allow) in runs {
            cases += 1;
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let out = run(&args);
            // Library refusals of a whole controller or pose name what they refuse.
            let needles = [
                flag,
                flag.trim_start_matches('-'),
                "gain crossover",
                "reach",
                "singular",
                "theta",
                "point",
            ];
            if let Err(e) = contract(&args, &out, &needles, allow) {
                failures.push(e);
            }
        }
    }
    for bad in ["1,2", "1,2,3,4", "", ",,", "1,,2"] {
        for (cmd, flag) in [("ik", "--xyz"), ("fk", "--theta"), ("dynamics", "--theta")] {
            cases += 1;
            let args = [cmd, flag, bad, "--json"];
            if let Err(e) = contract(&args, &run(&args), &[flag], Allow::Input) {
                failures.push(e);
            }
        }
    }
    report("float flags", &failures, cases);
}

/// The numeric leaves of the default configuration: `(section path, key, is an array)`.
fn numeric_fields(default: &str) -> Vec<(String, String, bool)> {
    let doc: toml::Table = toml::from_str(default).unwrap();
    let mut out = Vec::new();
    fn walk(t: &toml::Table, prefix: &str, out: &mut Vec<(String, String, bool)>) {
        for (k, v) in t {
            match v {
                toml::Value::Table(inner) => {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(inner, &p, out);
                }
                toml::Value::Integer(_) | toml::Value::Float(_) => {
                    out.push((prefix.to_owned(), k.clone(), false));
                }
                toml::Value::Array(a)
                    if a.iter()
                        .all(|x| matches!(x, toml::Value::Float(_) | toml::Value::Integer(_))) =>
                {
                    out.push((prefix.to_owned(), k.clone(), true));
                }
                _ => {}
            }
        }
    }
    walk(&doc, "", &mut out);
    out
}

const FIELD_VALUES: &[&str] = &[
    "9223372036854775807",
    "1000000000",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-1",
    "nan",
    "inf",
    "\"zz\"",
];

/// `f` over `items` on two threads (the CI machine's cores), results in order.
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let half = items.len().div_ceil(2);
    std::thread::scope(|scope| {
        let (a, b) = items.split_at(half);
        let f = &f;
        let left = scope.spawn(move || a.iter().map(f).collect::<Vec<_>>());
        let mut right: Vec<R> = b.iter().map(f).collect();
        let mut out = left.join().unwrap();
        out.append(&mut right);
        out
    })
}

/// Every numeric field of the configuration file: `config --check` refuses with the field (and
/// exit 2), or accepts, and then the commands accept the file too (never exit 2 after a passed
/// check, never exit 1 from `reproduce`).
#[test]
fn config_fields() {
    let dir = scratch("fields");
    let default = String::from_utf8(run(&["config", "--print-default"]).stdout).unwrap();
    let fields = numeric_fields(&default);
    assert!(fields.len() >= 30, "{} numeric fields", fields.len());
    let mut failures = Vec::new();
    let mut files = Vec::new();
    for (n, (section, key, is_array)) in fields.iter().enumerate() {
        let mut values: Vec<String> = FIELD_VALUES.iter().map(|v| (*v).to_owned()).collect();
        if *is_array {
            // Exact lengths: a longer array with junk elements, a shorter one.
            values.push("[10.0, 15.0, 20.0, \"zz\", {a=1}]".into());
            values.push("[1.0, 5000.0, 7.0, 9.0]".into());
            values.push("[1.0]".into());
            values.push("[1e308, 1e-320, 1e308]".into());
        }
        for (m, v) in values.iter().enumerate() {
            let text = format!("# corpus\n[{section}]\n{key} = {v}\n");
            let path = dir.join(format!("f{n}-{m}.toml"));
            std::fs::write(&path, &text).unwrap();
            files.push((path, text, section.clone(), format!("{section}.{key}")));
        }
    }
    let mut cases = files.len();
    let checked = par_map(&files, |(path, text, section, dotted)| {
        let args = ["config", "--check", path.to_str().unwrap()];
        let out = run(&args);
        // The field as written, or (for a table a library type refuses as a whole) its
        // section with the key the library names; always the line for a value error.
        let needles = [dotted.as_str(), section.as_str()];
        match contract(&args, &out, &needles, Allow::Input) {
            Ok(0) => Ok(None),
            Ok(_) => {
                let err = String::from_utf8_lossy(&out.stderr).into_owned();
                if err.contains("line") {
                    Ok(Some(err))
                } else {
                    Err(format!("{text:?}: no line in: {err}"))
                }
            }
            Err(e) => Err(format!("{text:?}: {e}")),
        }
    });
    let mut accepted: Vec<(PathBuf, String)> = Vec::new();
    let mut refused: Vec<(PathBuf, String)> = Vec::new();
    for (r, (path, _, _, dotted)) in checked.into_iter().zip(&files) {
        match r {
            Ok(None) => accepted.push((path.clone(), dotted.clone())),
            Ok(Some(err)) => refused.push((path.clone(), err)),
            Err(e) => failures.push(e),
        }
    }
    // What the check refuses, every command that takes the file refuses before any work, with
    // the same line (exit 2, never a run failure): each refused file through one command in
    // turn; a robot refused for its model or its trial runs through all of them.
    let never = dir.join("never");
    let never_s = never.to_str().unwrap().to_owned();
    let commands = |p: &str| -> Vec<Vec<String>> {
        let s = |a: &[&str]| a.iter().map(|x| (*x).to_owned()).collect::<Vec<String>>();
        vec![
            s(&["simulate", "--config", p, "--json"]),
            s(&["tune", "--config", p, "--generations", "1", "--json"]),
            s(&[
                "pareto",
                "--config",
                p,
                "--population",
                "4",
                "--generations",
                "1",
                "--out",
                &never_s,
                "--json",
            ]),
            s(&[
                "freq", "--config", p, "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413",
                "--json",
            ]),
            s(&["ik", "--config", p, "--xyz", "0,0,-0.6", "--json"]),
            s(&["fk", "--config", p, "--theta", "0.1,0.2,0.3", "--json"]),
            s(&[
                "dynamics",
                "--config",
                p,
                "--theta",
                "0.1,0.2,0.3",
                "--json",
            ]),
            s(&[
                "reproduce",
                "--config",
                p,
                "--seeds",
                "1",
                "--mc-runs",
                "0",
                "--out",
                &never_s,
                "--quiet",
            ]),
        ]
    };
    let mut physical = 0;
    let mut refused_runs = Vec::new();
    for (i, (path, err)) in refused.iter().enumerate() {
        let all = commands(path.to_str().unwrap());
        let n = all.len();
        let by_model = err.contains("mass matrix") || err.contains("fails in the");
        if by_model {
            physical += 1;
        }
        for (k, args) in all.into_iter().enumerate() {
            if k == i % n || (by_model && physical <= 2) {
                refused_runs.push((args, err.clone()));
            }
        }
    }
    assert!(
        physical > 0,
        "no file refused for its robot's model or runs"
    );
    cases += refused_runs.len();
    let results = par_map(&refused_runs, |(args, check_err)| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run(&args);
        match contract(&args, &out, &[], Allow::Input) {
            Ok(2) if String::from_utf8_lossy(&out.stderr) == *check_err => None,
            Ok(c) => Some(format!(
                "config --check refused {} with {check_err} but {} gave exit {c}: {}",
                args[2],
                args[0],
                String::from_utf8_lossy(&out.stderr)
            )),
            Err(e) => Some(e),
        }
    });
    failures.extend(results.into_iter().flatten());
    if never.exists() {
        failures.push("a refused pareto or reproduce created its --out folder".into());
    }
    // What the check accepts, the commands that read the field accept.
    let mut runs_all = Vec::new();
    for (i, (path, field)) in accepted.iter().enumerate() {
        let p = path.to_str().unwrap().to_owned();
        let s = |a: &[&str]| a.iter().map(|x| (*x).to_owned()).collect::<Vec<String>>();
        let mut runs = Vec::new();
        if ["robot", "simulation", "robustness"]
            .iter()
            .any(|sec| field.starts_with(sec))
        {
            // The check's trial runs are simulate's default run: it never fails after them
            // (every other file: each run is now three tracking runs with the trial runs).
            if i % 2 == 0 {
                runs.push((s(&["simulate", "--config", &p, "--json"]), Allow::Input));
            }
        } else {
            runs.push((
                s(&["tune", "--config", &p, "--generations", "2", "--json"]),
                Allow::Input,
            ));
        }
        if field.starts_with("spec") || field.starts_with("robot.geometry") {
            runs.push((
                s(&[
                    "freq", "--config", &p, "--kp", "1853.4", "--ti", "1073.7", "--td", "0.0413",
                    "--json",
                ]),
                Allow::Input,
            ));
        }
        let out_dir = dir.join(format!("out{i}"));
        let out_s = out_dir.to_str().unwrap().to_owned();
        // `reproduce` takes a second or two: every eighth accepted file.
        if i % 8 == 0 {
            runs.push((
                s(&[
                    "reproduce",
                    "--config",
                    &p,
                    "--seeds",
                    "1",
                    "--mc-runs",
                    "0",
                    "--out",
                    &out_s,
                    "--quiet",
                ]),
                Allow::Input,
            ));
        }
        for (args, allow) in runs {
            runs_all.push((args, allow, field.clone()));
        }
    }
    cases += runs_all.len();
    let results = par_map(&runs_all, |(args, allow, field)| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run(&args);
        let p = args[2];
        match contract(&args, &out, &[], *allow) {
            // Only running can tell that no controller meets the spec or that the tracking of
            // the file's robot diverges; those refusals name what failed.
            Ok(2)
                if args[0] == "reproduce"
                    && ["no tuning run", "tracking of Table III"]
                        .iter()
                        .any(|m| String::from_utf8_lossy(&out.stderr).contains(m)) =>
            {
                None
            }
            Ok(2) => Some(format!(
                "{field}: config --check accepted {p} but {} refused it: {}",
                args[0],
                String::from_utf8_lossy(&out.stderr)
            )),
            Ok(_) => None,
            Err(e) => Some(format!("{field}: {e}")),
        }
    });
    failures.extend(results.into_iter().flatten());
    report("configuration fields", &failures, cases);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Malformed, oversized and special files given as `--config` / `--check`.
#[test]
fn config_files() {
    let dir = scratch("files");
    let w = |name: &str, bytes: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p.to_str().unwrap().to_owned()
    };
    let mut files: Vec<String> = vec![
        w("garbage.toml", &[0xff, 0xfe, 0x00, 0x01, b'[', 0x80]),
        w("binary.toml", &(0..=255u8).collect::<Vec<_>>()),
        w("oversized.toml", &vec![b'#'; 2 * 1024 * 1024]),
        w("just-over.toml", &vec![b'\n'; 1024 * 1024 + 1]),
        w(
            "nested.toml",
            format!("a = {}", "[".repeat(100_000)).as_bytes(),
        ),
        w("unclosed.toml", b"[robot\n"),
        w("types.toml", b"[optimizer]\ngenerations = \"many\"\n"),
        w("unknown.toml", b"[robot.wheels]\ncount = 4\n"),
        w("dup.toml", b"[spec]\n[spec]\n"),
        "/dev/zero".into(),
        "/dev/null".into(),
        "/dev/urandom".into(),
        dir.to_str().unwrap().to_owned(),
        dir.join("missing.toml").to_str().unwrap().to_owned(),
    ];
    let fifo = dir.join("fifo.toml");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    files.push(fifo.to_str().unwrap().to_owned());
    let link = dir.join("link-to-zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    files.push(link.to_str().unwrap().to_owned());
    let out_dir = dir.join("never");
    let out_s = out_dir.to_str().unwrap();
    let mut failures = Vec::new();
    let mut cases = 0;
    for f in &files {
        for args in [
            vec!["config", "--check", f],
            vec!["simulate", "--config", f, "--json"],
            vec!["tune", "--config", f, "--json"],
            vec!["reproduce", "--config", f, "--out", out_s, "--quiet"],
            vec!["montecarlo", "--config", f, "--runs", "1", "--json"],
            vec!["montecarlo", "--uncertainty", f, "--runs", "1", "--json"],
        ] {
            cases += 1;
            let out = run(&args);
            let name = Path::new(f)
                .file_name()
                .map_or(f.as_str(), |n| n.to_str().unwrap_or(f));
            match contract(&args, &out, &[name, "configuration"], Allow::Input) {
                Ok(2) => {}
                Ok(c) => failures.push(format!("{args:?}: exit {c}, expected a refusal")),
                Err(e) => failures.push(e),
            }
        }
    }
    // A symlink to a good file is a good file.
    let good = w("good.toml", b"[robot.masses]\nload_mass = 0.2\n");
    let link = dir.join("link-to-good.toml");
    std::os::unix::fs::symlink(&good, &link).unwrap();
    cases += 1;
    let args = ["config", "--check", link.to_str().unwrap()];
    if let Err(e) = contract(&args, &run(&args), &[], Allow::Input).and_then(|c| {
        if c == 0 {
            Ok(0)
        } else {
            Err(format!("{args:?}: exit {c}"))
        }
    }) {
        failures.push(e);
    }
    if out_dir.exists() {
        failures.push("a refused reproduce created its --out folder".into());
    }
    report("configuration files", &failures, cases);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every file of a folder with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// A complete, consistent report: the files report.md lists are exactly those present, every
/// CSV has one column count, results.json parses.
fn assert_whole_report(dir: &Path) {
    let files = snapshot(dir);
    let report = String::from_utf8(files["report.md"].clone()).unwrap();
    for name in files.keys() {
        if name != "report.md" {
            assert!(report.contains(name.as_str()), "{name} not in report.md");
        }
    }
    assert!(files.len() >= 18, "{} files", files.len());
    serde_json::from_slice::<serde_json::Value>(&files["results.json"]).unwrap();
    for (name, bytes) in &files {
        if name.ends_with(".csv") {
            let text = String::from_utf8(bytes.clone()).unwrap();
            let mut cols = text.lines().map(|l| l.split(',').count());
            let first = cols.next().unwrap();
            assert!(cols.all(|c| c == first), "{name}: torn CSV");
        }
    }
}

/// Nothing staged or moved aside left beside `target`.
fn assert_no_leftovers(parent: &Path) {
    for e in std::fs::read_dir(parent).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !name.contains(".partial-") && !name.contains(".old-"),
            "left over: {name}"
        );
    }
}

/// Unwritable, foreign and racing output folders, and a late write failure.
#[test]
fn output_folders() {
    let dir = scratch("out");
    let target = dir.join("results");
    let t = target.to_str().unwrap();
    let quick = |out: &str, seeds: &str| {
        vec![
            "reproduce".to_owned(),
            "--out".into(),
            out.into(),
            "--seeds".into(),
            seeds.into(),
            "--quiet".into(),
            // The Monte-Carlo section (2 x 1000 runs by default) is not what this test is about.
            "--mc-runs".into(),
            "0".into(),
        ]
    };
    // Refused before any work: a file, a folder of other files, an unwritable place.
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let foreign = dir.join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    for (out, code) in [
        (file.to_str().unwrap(), 2),
        (foreign.to_str().unwrap(), 2),
        ("/proc/delta-pid-corpus/results", 1),
        ("/dev/full/results", 1),
    ] {
        let args = quick(out, "1");
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let started = std::time::Instant::now();
        let r = run(&args);
        let got = contract(&args, &r, &["--out", out], Allow::RunFailure).unwrap();
        assert_eq!(got, code, "{out}: {}", String::from_utf8_lossy(&r.stderr));
        assert!(started.elapsed().as_secs() < 10, "{out}: refused late");
    }
    assert_eq!(std::fs::read(foreign.join("notes.txt")).unwrap(), b"mine");
    assert_eq!(std::fs::read_dir(&foreign).unwrap().count(), 1);

    // Two runs racing into one new folder: both succeed, the folder is one whole report.
    let spawn = |seeds: &str| {
        Command::new(BIN)
            .args([
                "reproduce",
                "--out",
                t,
                "--seeds",
                seeds,
                "--mc-runs",
                "0",
                "--quiet",
            ])
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    let (mut a, mut b) = (spawn("1"), spawn("2"));
    assert!(a.wait().unwrap().success());
    assert!(b.wait().unwrap().success());
    assert_whole_report(&target);
    assert_no_leftovers(&dir);
    let report = String::from_utf8(std::fs::read(target.join("report.md")).unwrap()).unwrap();
    assert!(
        report.contains("(1 tuning seeds") || report.contains("(2 tuning seeds"),
        "one run's report"
    );

    // A late write failure (files past 1 MiB fail with EFBIG: the tracking CSVs, written after
    // the frequency and convergence files): exit 1, the previous report intact, nothing left.
    let before = snapshot(&target);
    let args = quick(t, "1");
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = run_with(&args, "trap '' XFSZ; ulimit -f 1024;", "");
    assert_eq!(
        contract(&args, &r, &[], Allow::RunFailure).unwrap(),
        1,
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(String::from_utf8_lossy(&r.stderr).contains("too large"));
    assert_eq!(snapshot(&target), before, "the previous report changed");
    assert_no_leftovers(&dir);

    // The same for a new folder: no folder at all after the failure.
    let fresh = dir.join("fresh");
    let args = quick(fresh.to_str().unwrap(), "1");
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = run_with(&args, "trap '' XFSZ; ulimit -f 1024;", "");
    assert_eq!(r.status.code(), Some(1));
    assert!(!fresh.exists(), "a failed run left a folder");
    assert_no_leftovers(&dir);

    // simulate --csv: a late failure leaves no file and keeps an old one.
    let csv = dir.join("series.csv");
    let c = csv.to_str().unwrap();
    let args = ["simulate", "--csv", c, "--json"];
    let r = run_with(&args, "trap '' XFSZ; ulimit -f 64;", "");
    assert_eq!(contract(&args, &r, &[], Allow::RunFailure).unwrap(), 1);
    assert!(!csv.exists());
    std::fs::write(&csv, "old").unwrap();
    let r = run_with(&args, "trap '' XFSZ; ulimit -f 64;", "");
    assert_eq!(r.status.code(), Some(1));
    assert_eq!(std::fs::read(&csv).unwrap(), b"old");
    assert_no_leftovers(&dir);
    // And a good run replaces it whole.
    assert_eq!(contract(&args, &run(&args), &[], Allow::Input).unwrap(), 0);
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().count(),
        12_002
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// stdout closed early, full, or closed; stderr closed; no arguments.
#[test]
fn pipes_and_streams() {
    let commands: [&[&str]; 4] = [
        &["simulate", "--json"],
        &["tune", "--generations", "2"],
        &["config", "--print-default"],
        &["ik", "--xyz", "0,0,-0.6"],
    ];
    for args in commands {
        // The reader is gone before the program writes: a quiet, successful end.
        let script = format!(
            "ulimit -v {MEMORY_LIMIT_KB}; (sleep 0.3; exec \"$0\" \"$@\") | true; \
             exit ${{PIPESTATUS[0]}}"
        );
        let r = Command::new("bash")
            .arg("-c")
            .arg(script)
            .arg(BIN)
            .args(args)
            .output()
            .unwrap();
        assert_eq!(r.status.code(), Some(0), "{args:?} | true: {r:?}");
        assert!(r.stderr.is_empty(), "{args:?} | true: {r:?}");
        // A full disk: one error line naming stdout, exit 1.
        let r = run_with(args, "", ">/dev/full");
        assert_eq!(r.status.code(), Some(1), "{args:?} >/dev/full: {r:?}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.starts_with("error: stdout"), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        // A closed stdout is a closed pipe: quiet, exit 0.
        let r = run_with(args, "", ">&-");
        assert_eq!(r.status.code(), Some(0), "{args:?} >&-: {r:?}");
        assert!(r.stderr.is_empty(), "{args:?} >&-: {r:?}");
    }
    // Bad input with stderr closed: still exit 2, no panic.
    let r = run_with(&["tune", "--population", "0"], "", "2>&-");
    assert_eq!(r.status.code(), Some(2));
    // No arguments: a short usage line, exit 2.
    let r = run(&[]);
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stdout.is_empty());
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("delta-pid <"), "{err}");
}

/// Work that grows with several numbers at once: each refused before any work, naming the
/// numbers that drive it (tracking tuning × restarts, Pareto fronts, Monte-Carlo studies of many
/// controllers, a reproduction whose tracking sections would run for days).
#[test]
fn work_of_studies() {
    let dir = scratch("work");
    let never = dir.join("never");
    let never = never.to_str().unwrap();
    let controllers = dir.join("controllers.toml");
    let entry = "[[controller]]\nkind = \"custom\"\nkp = 1000\nti = 1073.7\ntd = 0.05\n";
    let file: String = (0..11)
        .map(|i| format!("{entry}label = \"c{i}\"\n\n"))
        .collect();
    std::fs::write(&controllers, file).unwrap();
    let c = controllers.to_str().unwrap();
    let generations = dir.join("generations.toml");
    std::fs::write(&generations, "[optimizer]\ngenerations = 10000\n").unwrap();
    let g = generations.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "tune",
                "--objective",
                "tracking",
                "--restarts",
                "1000",
                "--json",
            ],
            "--restarts",
        ),
        (
            vec![
                "tune",
                "--controller",
                "fopid",
                "--objective",
                "tracking",
                "--restarts",
                "1000",
                "--json",
            ],
            "--restarts",
        ),
        (
            vec![
                "tune",
                "--objective",
                "tracking",
                "--scenarios",
                "nominal,robustness,load=0.2,load=0.3",
                "--generations",
                "100000",
                "--json",
            ],
            "--generations",
        ),
        (
            vec![
                "pareto",
                "--population",
                "100000",
                "--generations",
                "100000",
                "--out",
                never,
                "--json",
            ],
            "--population",
        ),
        (
            vec!["montecarlo", "--config", c, "--runs", "100000", "--json"],
            "--runs",
        ),
        (
            vec![
                "reproduce",
                "--config",
                g,
                "--seeds",
                "1",
                "--out",
                never,
                "--quiet",
            ],
            "optimizer.generations",
        ),
    ];
    let mut failures = Vec::new();
    for (args, needle) in &cases {
        let started = std::time::Instant::now();
        let out = run(args);
        match contract(args, &out, &[needle], Allow::Input) {
            Ok(2) if started.elapsed().as_secs() < 30 => {}
            Ok(c) => failures.push(format!(
                "{args:?}: exit {c} after {:?}, expected a refusal up front",
                started.elapsed()
            )),
            Err(e) => failures.push(e),
        }
    }
    if Path::new(never).exists() {
        failures.push("a refused run created its --out folder".into());
    }
    report("work of studies", &failures, cases.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `simulate --config` at the file's highest rates streams its reference as `--control-rate`
/// does (issue #14, item 2): at 25 kHz (300 001 ticks) it runs in 48 MiB of virtual memory,
/// where holding the reference would take 62 MB more (measured peak RSS 10.9 MB, as at 1 kHz).
#[test]
fn simulate_streams_the_files_rate() {
    let dir = scratch("stream");
    let file = dir.join("fast.toml");
    std::fs::write(
        &file,
        "[simulation]\ncontrol_rate_hz = 25000.0\nintegration_step_s = 4e-5\n",
    )
    .unwrap();
    let args = ["simulate", "--config", file.to_str().unwrap(), "--json"];
    let out = common::run_limited(&args, 48 * 1024, TIMEOUT_S, "", "");
    assert_eq!(
        contract(&args, &out, &[], Allow::Input),
        Ok(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
