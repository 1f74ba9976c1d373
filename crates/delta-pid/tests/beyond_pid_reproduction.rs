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

/// The tracking-tuned rows (issue 12), on a small budget: each is feasible under specs (a)–(e),
/// carries its objective value from the full simulation, its frequency response and its error
/// curves; the PID and the FOPID tuned for tracking track the nominal trajectory better than
/// Eq. 32 and the flat-phase FOPID. `BEYOND_PID_GENERATIONS` / `BEYOND_PID_RESTARTS` (default 10 / 2)
/// set the budget; the numbers of `docs/beyond-pid.md` are `reproduce`'s (50 / 4).
#[test]
fn tracking_tuned_rows() {
    use delta_pid::reproduction::beyond_pid::{TrackingTuning, beyond_pid_study};
    let env = |k: &str, d: usize| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let generations = env("BEYOND_PID_GENERATIONS", 10);
    let restarts = env("BEYOND_PID_RESTARTS", 2);
    let algorithm: AnyAlgorithm = PsoDe::default().into();
    let started = std::time::Instant::now();
    let rows = beyond_pid_study(
        &LoopSpec::paper(),
        algorithm,
        1,
        generations,
        Some(TrackingTuning {
            seed: 0,
            generations,
            restarts,
            pid: None,
        }),
    )
    .unwrap();
    println!(
        "{} rows in {:.1} s",
        rows.len(),
        started.elapsed().as_secs_f64()
    );
    assert_eq!(rows.len(), 11);
    let rms = |r: &delta_pid::reproduction::beyond_pid::BeyondPidRow| {
        let [x, y, z] = r.nominal_rms_mm;
        ((x * x + y * y + z * z) / 3.0).sqrt()
    };
    for r in &rows {
        println!(
            "{}: {:?} J {:.6} feasible {} nominal {:?} VI {:?} load {:?} objective {:?}",
            r.label,
            r.parameters,
            r.report.cost,
            r.report.feasible(),
            r.nominal_rms_mm,
            r.robustness_rms_mm,
            r.heavy_load_rms_mm,
            r.tracking_rms_mm
        );
        assert!(r.frequency.len() > 200 && r.error_mm.iter().all(|e| e.len() == 1201));
    }
    for r in &rows[7..] {
        assert_eq!(r.tuned_by, "tracking");
        assert!(r.report.feasible() && r.verified, "{}", r.label);
        let objective = r.tracking_rms_mm.unwrap();
        approx::assert_relative_eq!(objective, rms(r), max_relative = 1e-12);
    }
    // Tracking-tuned beats flat-phase-tuned for the PID and the FOPID (nominal). Not asserted
    // for the ADRC: on this small budget its tracking runs land far from the flat-phase
    // optimum's (ωo < ωc) region, which tracks better (measured: 22.8 vs 2.4 mm, r only).
    assert!(rms(&rows[7]) < rms(&rows[0]));
    assert!(rms(&rows[10]) < rms(&rows[6]));
}
