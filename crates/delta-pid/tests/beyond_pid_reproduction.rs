//! The "beyond PID" comparison (issue 12): every row analysed and simulated; the numbers it
//! prints (`cargo test -p delta-pid --test beyond_pid_reproduction -- --nocapture`) are the ones
//! in `docs/beyond-pid.md`.

use delta_pid::freqspec::LoopSpec;
use delta_pid::reproduction::beyond_pid::beyond_pid;
use delta_pid::swarm_opt::{AnyAlgorithm, PsoDe};

#[test]
fn comparison_rows_and_what_they_say() {
    let algorithm: AnyAlgorithm = PsoDe::default().into();
    let rows = beyond_pid(&LoopSpec::paper(), algorithm, 1, 50).unwrap();
    println!(
        "| controller | parameters | J | PM (deg) | wcg (rad/s) | sup T (dB) | sup S (dB) | feasible | RMS nominal (mm) | RMS Table VI (mm) | RMS 0.3 kg (mm) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let f = |v: [f64; 3]| format!("{:.4}, {:.4}, {:.4}", v[0], v[1], v[2]);
    for r in &rows {
        let params: Vec<String> = r
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} {v:.6}"))
            .collect();
        println!(
            "| {} | {} | {:.6} | {:.2} | {:.2} | {:.2} | {:.2} | {}{} | {} | {} | {} |",
            r.label,
            params.join(", "),
            r.report.cost,
            r.report.phase_margin_deg,
            r.report.gain_crossover,
            r.report.t_max_db,
            r.report.s_max_db,
            r.report.feasible(),
            if r.verified {
                ""
            } else {
                " (stability unverified)"
            },
            f(r.nominal_rms_mm),
            f(r.robustness_rms_mm),
            f(r.heavy_load_rms_mm),
        );
    }
    assert_eq!(rows.len(), 7);
    let best_pid = &rows[1];
    let adrc = &rows[3];
    assert!(best_pid.report.feasible() && adrc.report.feasible());
    // The flat-phase ADRC reaches a lower J than the best PID under the same specs.
    assert!(adrc.report.cost < best_pid.report.cost);
    // The FOPID's stability is decided by the Nyquist criterion, and under the same specs its
    // flat-phase optimum reaches a lower J than the best PID (issue 12's target).
    assert!(rows[6].verified && rows[6].report.feasible());
    assert!(rows[6].report.cost < best_pid.report.cost);
}
