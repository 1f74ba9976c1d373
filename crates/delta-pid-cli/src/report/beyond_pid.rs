//! `reproduce --beyond-pid`: the comparison of the PIDs, the linear ADRC and the FOPID
//! (`delta_pid::reproduction::beyond_pid`, issue 12) as a section of `report.md`, its figures
//! (`beyond_pid_bode.svg`, `beyond_pid_sensitivities.svg`, `beyond_pid_errors.svg`) and
//! `beyond-pid.json`. Nothing here computes a number; the rows, their frequency responses and
//! error curves come from the facade; the findings are comparisons of those numbers.

use std::fmt::Write as _;
use std::path::Path;

use delta_pid::reproduction::beyond_pid::{BeyondPidRow, HEAVY_LOAD_KG};

use crate::error::CliError;
use crate::report::figure::{Figure, Panel, Reference, Series};

/// The quadratic mean of x, y, z RMS (mm).
fn q(v: [f64; 3]) -> f64 {
    ((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / 3.0).sqrt()
}

/// The three scenarios' RMS of a row, quadratic means (mm).
fn rms3(r: &BeyondPidRow) -> [f64; 3] {
    [
        q(r.nominal_rms_mm),
        q(r.robustness_rms_mm),
        q(r.heavy_load_rms_mm),
    ]
}

const SCENARIOS: [&str; 3] = ["nominal", "Table VI", "0.3 kg load"];

/// The findings: the best feasible row per measure, and each tracking-tuned FOPID/ADRC against
/// the tracking-tuned PID, better or not, scenario by scenario.
fn findings(rows: &[BeyondPidRow], out: &mut String) {
    let feasible: Vec<&BeyondPidRow> = rows.iter().filter(|r| r.report.feasible()).collect();
    let best = |key: &dyn Fn(&BeyondPidRow) -> f64| {
        feasible
            .iter()
            .copied()
            .min_by(|a, b| key(a).total_cmp(&key(b)))
    };
    if let Some(r) = best(&|r| r.report.cost) {
        let _ = writeln!(
            out,
            "* Lowest J among the feasible rows: **{}**, J = {:.6}.",
            r.label, r.report.cost
        );
    }
    for (k, name) in SCENARIOS.iter().enumerate() {
        if let Some(r) = best(&|r| rms3(r)[k]) {
            let _ = writeln!(
                out,
                "* Lowest RMS ({name}) among the feasible rows: **{}**, {:.4} mm.",
                r.label,
                rms3(r)[k]
            );
        }
    }
    let infeasible: Vec<&str> = rows
        .iter()
        .filter(|r| !r.report.feasible())
        .map(|r| r.label)
        .collect();
    if !infeasible.is_empty() {
        let _ = writeln!(
            out,
            "* Violating a spec (a)–(e): {}.",
            infeasible.join("; ")
        );
    }
    let pid = rows.iter().find(|r| r.label == "PID tracking-tuned");
    if let Some(pid) = pid {
        let p = rms3(pid);
        for r in rows
            .iter()
            .filter(|r| r.tuned_by == "tracking" && r.label != pid.label)
        {
            let v = rms3(r);
            let parts: Vec<String> = (0..3)
                .map(|k| {
                    let verdict = if v[k] < p[k] {
                        "better"
                    } else {
                        "**not better**"
                    };
                    format!("{} {:.4} vs {:.4} mm ({verdict})", SCENARIOS[k], v[k], p[k])
                })
                .collect();
            let _ = writeln!(
                out,
                "* {} against the tracking-tuned PID: {}; J {:.6} vs {:.6}.",
                r.label,
                parts.join(", "),
                r.report.cost,
                pid.report.cost
            );
        }
    }
}

/// The rows as a Markdown section of `report.md`.
pub(crate) fn markdown(rows: &[BeyondPidRow]) -> String {
    let mut out = format!(
        "\n## Beyond PID: linear ADRC and FOPID (not in the paper)\n\n\
         The paper's conclusion proposes FOPID and ADRC as future work (issue 12). Same specs \
         (a)-(e), same cost J (eq. 24), same simulator and scenarios for every row. `tuned by`: \
         `paper` (Eq. 32, [2]), `flat-phase` (eq. 24 under (a)-(e); the best known PID of eq. 29, \
         the ADRC over (wc, wo), the FOPID over (Kp, Ki, Kd, lambda, mu)), `hand-picked`, or \
         `tracking` (the nominal RMS Cartesian error under (a)-(e), best of several PSO-DE runs, \
         as the PID of the tracking section; its value in the last column). The PIDs run without \
         feed-forward (the paper's tables); the ADRC rows marked r, r', r'' feed the reference \
         derivatives through their own law, a 2-DOF structure the PIDs do not have, which is why \
         their nominal error nearly vanishes. The FOPID's closed-loop stability is decided by the \
         Nyquist criterion, the ADRC's by Routh-Hurwitz. RMS columns: x, y, z (mm); the {HEAVY_LOAD_KG} \
         kg column is the Table VI inputs (noise, disturbance) with that load on the plant, the \
         controller's model keeping 0.1 kg.\n\n",
    );
    let _ = writeln!(
        out,
        "| controller | tuned by | parameters | J | PM (deg) | wcg (rad/s) | sup T (dB) | sup S (dB) | feasible | RMS nominal (mm) | RMS Table VI (mm) | RMS {HEAVY_LOAD_KG} kg (mm) | tracking objective (mm) |"
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let f = |v: [f64; 3]| format!("{:.4}, {:.4}, {:.4}", v[0], v[1], v[2]);
    for r in rows {
        let params: Vec<String> = r
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} {v:.6}"))
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.6} | {:.2} | {:.2} | {:.2} | {:.2} | {}{} | {} | {} | {} | {} |",
            r.label,
            r.tuned_by,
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
            r.tracking_rms_mm
                .map_or_else(|| "-".to_owned(), |v| format!("{v:.4}")),
        );
    }
    out.push_str("\n### What the numbers say\n\n");
    findings(rows, &mut out);
    out.push_str(
        "\n![Bode diagram of L, all controllers](beyond_pid_bode.svg)\n\n\
         ![|S| and |T|, all controllers](beyond_pid_sensitivities.svg)\n\n\
         ![Cartesian tracking error over time, all controllers](beyond_pid_errors.svg)\n\n\
         Data: `beyond-pid.json`. The loop L does not depend on the ADRC's reference terms: \
         the two reference variants of one (wc, wo) share their frequency-domain curves.\n",
    );
    out
}

/// The rows whose loops differ (the ADRC's reference variants share one loop), with the labels
/// of the rows that share it joined.
fn distinct_loops(rows: &[BeyondPidRow]) -> Vec<(String, &BeyondPidRow)> {
    let mut out: Vec<(String, &BeyondPidRow)> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|(_, o)| o.frequency == r.frequency) {
            Some((label, _)) => {
                label.push_str(" = ");
                label.push_str(r.label);
            }
            None => out.push((r.label.to_owned(), r)),
        }
    }
    out
}

fn frequency_panel(
    loops: &[(String, &BeyondPidRow)],
    column: usize,
    title: &str,
    y_label: &str,
) -> Panel {
    let mut panel = Panel::new(title, "ω (rad/s)", y_label).log_x();
    for (i, (label, r)) in loops.iter().enumerate() {
        let pts = r.frequency.iter().map(|p| (p[0], p[column])).collect();
        panel = panel.with(Series::new(label.clone(), i, pts));
    }
    panel
}

/// The three figures.
fn write_figures(rows: &[BeyondPidRow], out_dir: &Path) -> Result<Vec<String>, CliError> {
    let loops = distinct_loops(rows);
    let mag = frequency_panel(
        &loops,
        1,
        "Beyond PID — open loop L = C(s)/s²: magnitude",
        "|L(jω)| (dB)",
    )
    .reference(Reference::Horizontal {
        label: "0 dB".into(),
        y: 0.0,
        x_from: 0.1,
        x_to: 1e4,
    });
    let phase = frequency_panel(&loops, 2, "phase", "phase of L(jω) (deg)").reference(
        Reference::Horizontal {
            label: "−135° (PM 45°, spec a)".into(),
            y: -135.0,
            x_from: 0.1,
            x_to: 1e4,
        },
    );
    Figure::new(vec![mag, phase]).write_svg(&out_dir.join("beyond_pid_bode.svg"))?;
    let s = frequency_panel(&loops, 3, "Beyond PID — sensitivity", "|S(jω)| (dB)")
        .legend_at(plotters::chart::SeriesLabelPosition::LowerRight);
    let t = frequency_panel(
        &loops,
        4,
        "Beyond PID — complementary sensitivity",
        "|T(jω)| (dB)",
    )
    .legend_at(plotters::chart::SeriesLabelPosition::LowerLeft);
    Figure::new(vec![s, t]).write_svg(&out_dir.join("beyond_pid_sensitivities.svg"))?;
    let mut panels = Vec::with_capacity(2);
    for (k, name) in ["nominal (Table IV)", "noise and disturbance (Table VI)"]
        .iter()
        .enumerate()
    {
        let mut p = Panel::new(
            format!("Beyond PID — |Xd − X|, {name} (log scale)"),
            "t (s)",
            "|Xd − X| (mm)",
        )
        .log_y()
        .legend_at(plotters::chart::SeriesLabelPosition::LowerRight);
        for (i, r) in rows.iter().enumerate() {
            p = p.with(Series::new(r.label, i, r.error_mm[k].clone()));
        }
        panels.push(p);
    }
    Figure::new(panels).write_svg(&out_dir.join("beyond_pid_errors.svg"))?;
    Ok(vec![
        "beyond_pid_bode.svg".into(),
        "beyond_pid_sensitivities.svg".into(),
        "beyond_pid_errors.svg".into(),
    ])
}

/// Appends the section to `report.md` in `out_dir`, writes its figures and `beyond-pid.json`;
/// returns the names of the new files.
///
/// # Errors
/// [`CliError::Io`] or [`CliError::Figure`] if a file cannot be written.
pub(crate) fn write(rows: &[BeyondPidRow], out_dir: &Path) -> Result<Vec<String>, CliError> {
    use std::io::Write as _;
    let mut files = write_figures(rows, out_dir)?;
    let report = out_dir.join("report.md");
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(&report)
        .and_then(|mut f| f.write_all(markdown(rows).as_bytes()))
        .map_err(CliError::io(&report))?;
    let json = out_dir.join("beyond-pid.json");
    let text = serde_json::to_string_pretty(rows).map_err(|e| CliError::Io {
        path: json.clone(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(&json, text).map_err(CliError::io(&json))?;
    files.push("beyond-pid.json".into());
    Ok(files)
}

#[cfg(test)]
mod tests {
    use delta_pid::freqspec::LoopSpec;
    use delta_pid::swarm_opt::{AnyAlgorithm, PsoDe};

    #[test]
    fn the_section_has_one_line_per_row_and_its_figures() {
        let algorithm: AnyAlgorithm = PsoDe::default().into();
        let rows =
            delta_pid::reproduction::beyond_pid::beyond_pid(&LoopSpec::paper(), algorithm, 1, 5)
                .unwrap();
        let md = super::markdown(&rows);
        let table: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
        assert_eq!(table.len(), rows.len() + 2);
        assert!(md.contains("FOPID") && md.contains("What the numbers say"));
        // The ADRC's two reference variants share one loop.
        assert_eq!(super::distinct_loops(&rows).len(), rows.len() - 1);
        let dir = std::env::temp_dir().join(format!("beyond-pid-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("report.md"), "# report\n").unwrap();
        let files = super::write(&rows, &dir).unwrap();
        assert_eq!(files.len(), 4);
        for f in &files {
            assert!(dir.join(f).metadata().unwrap().len() > 0, "{f}");
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("beyond-pid.json")).unwrap())
                .unwrap();
        assert_eq!(json.as_array().unwrap().len(), rows.len());
        let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
        assert!(report.starts_with("# report\n") && report.contains("## Beyond PID"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
