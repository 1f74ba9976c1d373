//! Helpers shared by the CLI tests: run the built `delta-pid` binary and check the output
//! contract (one JSON object on stdout; bad input: exit code 2, one line on stderr, nothing on
//! stdout).

#![allow(dead_code)] // Each test file uses its own subset.

use std::process::{Command, Output};

/// Runs `delta-pid args` through `bash` under `ulimit -v limit_kb` and a time-out of
/// `timeout_s`: `shell` goes before the `exec` (e.g. `ulimit -f 64;`), `redirect` after it (e.g.
/// `>/dev/full`). `MALLOC_ARENA_MAX=2` keeps the per-thread malloc arenas from inflating the
/// virtual size. Unix only.
pub(crate) fn run_limited(
    args: &[&str],
    limit_kb: u64,
    timeout_s: u32,
    shell: &str,
    redirect: &str,
) -> Output {
    let script =
        format!("ulimit -v {limit_kb}; {shell} exec timeout {timeout_s} \"$0\" \"$@\" {redirect}");
    Command::new("bash")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_delta-pid"))
        .args(args)
        .env("MALLOC_ARENA_MAX", "2")
        .output()
        .expect("bash runs")
}

/// The arguments `simulate --controller custom --kp KP --ti TI --td TD`, then `rest`.
pub(crate) fn custom_simulate<'a>(
    kp: &'a str,
    ti: &'a str,
    td: &'a str,
    rest: &[&'a str],
) -> Vec<&'a str> {
    let mut args = vec![
        "simulate",
        "--controller",
        "custom",
        "--kp",
        kp,
        "--ti",
        ti,
        "--td",
        td,
    ];
    args.extend_from_slice(rest);
    args
}

/// Runs `delta-pid` with `args`.
pub(crate) fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_delta-pid"))
        .args(args)
        .output()
        .expect("the delta-pid binary runs")
}

/// Runs `delta-pid`, expects success, empty stderr and exactly one JSON object on one line.
pub(crate) fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "one JSON object: {text}"
    );
    serde_json::from_str(&text).expect("stdout is one JSON object")
}

/// Checks the bad-input contract on an output and returns its stderr line.
pub(crate) fn assert_bad_output(out: &Output, what: &str) -> String {
    assert_eq!(out.status.code(), Some(2), "{what}");
    assert!(out.stdout.is_empty(), "{what}: stdout not empty");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(stderr.trim_end().lines().count(), 1, "{what}: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    stderr
}

/// Runs `delta-pid` with `args` and checks the bad-input contract.
pub(crate) fn assert_bad_input(args: &[&str]) -> String {
    assert_bad_output(&run(args), &format!("{args:?}"))
}

/// The FOPID the tests use (issue 12): `--kp 1500 --ki 400 --kd 60 --lambda 0.9 --mu 1.1`; add
/// [`FOPID_TF`] for its filter.
pub(crate) const FOPID: [&str; 10] = [
    "--kp", "1500", "--ki", "400", "--kd", "60", "--lambda", "0.9", "--mu", "1.1",
];
/// The FOPID's filter time constant `--tf 0.004`.
pub(crate) const FOPID_TF: [&str; 2] = ["--tf", "0.004"];
/// The ADRC the tests use: `--wc 40 --wo 200`.
pub(crate) const ADRC: [&str; 4] = ["--wc", "40", "--wo", "200"];

/// `parts` joined into one argument list, e.g. `args(&[&["freq", "--controller", "fopid"],
/// &FOPID, &FOPID_TF, &["--json"]])`.
pub(crate) fn args<'a>(parts: &[&[&'a str]]) -> Vec<&'a str> {
    parts.concat()
}

/// `montecarlo --runs RUNS`, then `rest`.
pub(crate) fn montecarlo<'a>(runs: &'a str, rest: &[&'a str]) -> Vec<&'a str> {
    args(&[&["montecarlo", "--runs", runs], rest])
}
