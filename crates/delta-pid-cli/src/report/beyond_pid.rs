//! `reproduce --beyond-pid`: the comparison of the PIDs, the linear ADRC and the FOPID
//! (`delta_pid::reproduction::beyond_pid`, issue 12) as `beyond-pid.md` and `beyond-pid.json`.
//! Nothing here computes a number; the rows come from the facade.

use std::fmt::Write as _;
use std::path::Path;

use delta_pid::reproduction::beyond_pid::{BeyondPidRow, HEAVY_LOAD_KG};

use crate::error::CliError;

/// The rows as a Markdown section.
pub(crate) fn markdown(rows: &[BeyondPidRow]) -> String {
    let mut out = String::from(
        "# Beyond PID: linear ADRC and FOPID (not in the paper)\n\n\
         Same specs (a)-(e), same cost J (eq. 24), same scenarios. The PIDs run without \
         feed-forward (the paper's tables); the ADRC rows marked r, r', r'' feed the reference \
         derivatives through their own law. The FOPID's loop is not rational: its closed-loop \
         stability is decided by the Nyquist criterion.\n\n",
    );
    let _ = writeln!(
        out,
        "| controller | parameters | J | PM (deg) | wcg (rad/s) | sup T (dB) | sup S (dB) | feasible | RMS nominal (mm) | RMS Table VI (mm) | RMS {HEAVY_LOAD_KG} kg (mm) |"
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    let f = |v: [f64; 3]| format!("{:.4}, {:.4}, {:.4}", v[0], v[1], v[2]);
    for r in rows {
        let params: Vec<String> = r
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} {v:.6}"))
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {:.6} | {:.2} | {:.2} | {:.2} | {:.2} | {}{} | {} | {} | {} |",
            r.label,
            params.join(", "),
            r.report.cost,
            r.report.phase_margin_deg,
            r.report.gain_crossover,
            r.report.t_max_db,
            r.report.s_max_db,
            if r.report.feasible() { "yes" } else { "no" },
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
    out
}

/// Writes `beyond-pid.md` and `beyond-pid.json` into `out_dir`; returns their names.
///
/// # Errors
/// [`CliError::Io`] if a file cannot be written.
pub(crate) fn write(rows: &[BeyondPidRow], out_dir: &Path) -> Result<Vec<String>, CliError> {
    let md = out_dir.join("beyond-pid.md");
    std::fs::write(&md, markdown(rows)).map_err(CliError::io(&md))?;
    let json = out_dir.join("beyond-pid.json");
    let text = serde_json::to_string_pretty(rows).map_err(|e| CliError::Io {
        path: json.clone(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(&json, text).map_err(CliError::io(&json))?;
    Ok(vec!["beyond-pid.md".into(), "beyond-pid.json".into()])
}

#[cfg(test)]
mod tests {
    use delta_pid::freqspec::LoopSpec;
    use delta_pid::swarm_opt::{AnyAlgorithm, PsoDe};

    #[test]
    fn the_section_has_one_line_per_row() {
        let algorithm: AnyAlgorithm = PsoDe::default().into();
        let rows =
            delta_pid::reproduction::beyond_pid::beyond_pid(&LoopSpec::paper(), algorithm, 1, 5)
                .unwrap();
        let md = super::markdown(&rows);
        let table: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
        assert_eq!(table.len(), rows.len() + 2);
        assert!(md.contains("FOPID"));
        let dir = std::env::temp_dir().join(format!("beyond-pid-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = super::write(&rows, &dir).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(&files[1])).unwrap()).unwrap();
        assert_eq!(json.as_array().unwrap().len(), rows.len());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
