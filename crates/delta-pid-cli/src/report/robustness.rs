//! `reproduce`'s section "Robustness beyond the paper": the Monte-Carlo study of Eq. 32, [2], the
//! tracking-tuned PID and (with `--beyond-pid`) the flat-phase FOPID and ADRC (CSV of every run,
//! SVG box plots, JSON) and the Table VII emulation, as markdown appended to
//! `report.md`. Nothing here computes a number: they come from `delta_pid::reproduction`'s
//! [`BeyondThePaper`].

use std::fmt::Write as _;
use std::path::Path;

use delta_pid::control::AdrcReference;
use delta_pid::controllers::{FractionalPid, LinearAdrc, OustaloupBand};
use delta_pid::reproduction::beyond_pid::BeyondPidRow;
use delta_pid::reproduction::{BeyondThePaper, RobustnessPlan};
use delta_pid::robustness::{ControllerSummary, Stats, StudyController};
use delta_pid::simulation::JointController;

use crate::commands::montecarlo::{Metric, box_plot_figure, runs_csv};
use crate::error::CliError;

/// Runs the section (`runs` Monte-Carlo runs per controller: Eq. 32, [2], then `extra`, each
/// described in `described` by label), writes its files into `out` and appends it to
/// `out/report.md` with `note` after the controllers' list; returns the names of the files
/// written.
pub(crate) fn append(
    out: &Path,
    runs: u64,
    extra: Vec<StudyController>,
    described: &[(String, String)],
    note: &str,
) -> Result<Vec<String>, CliError> {
    let plan = RobustnessPlan::paper_sized()
        .with_runs(runs)
        .map_err(CliError::invalid)?
        .with_controllers(extra);
    let b = plan.run().map_err(CliError::failed)?;
    let (files, mut markdown) = write_robustness(&b, out)?;
    // The controllers' parameters and the note, after the section's first paragraph.
    let mut list = String::from("Controllers (label: parameters):\n\n");
    for (label, d) in described {
        let _ = writeln!(list, "- `{label}`: {d}");
    }
    if !note.is_empty() {
        let _ = writeln!(list, "\n{note}");
    }
    list.push('\n');
    if let Some(at) = markdown.find("| controller | runs completed") {
        markdown.insert_str(at, &list);
    }
    let report = out.join("report.md");
    let mut text = std::fs::read_to_string(&report).map_err(CliError::io(&report))?;
    text.push_str(&markdown);
    std::fs::write(&report, text).map_err(CliError::io(&report))?;
    Ok(files)
}

/// The FOPID and ADRC rows of the beyond-PID comparison (`reproduce --beyond-pid`) that join the
/// Monte-Carlo study: the flat-phase and the tracking-tuned FOPID, the flat-phase ADRC (reference
/// through kp r only) and the tracking-tuned ADRC with the reference derivatives, found by their
/// row labels and rebuilt from the rows' parameters; a row that is missing is left out.
pub(crate) fn beyond_pid_controllers(rows: &[BeyondPidRow]) -> Vec<StudyController> {
    const PICKS: [(&str, &str); 4] = [
        ("FOPID flat-phase", "fopid-flat-phase"),
        ("FOPID tracking-tuned", "fopid-tracking-tuned"),
        ("ADRC flat-phase, r only", "adrc-flat-phase"),
        ("ADRC tracking-tuned, r, r', r''", "adrc-tracking-tuned"),
    ];
    let param =
        |r: &BeyondPidRow, k: &str| r.parameters.iter().find(|(n, _)| *n == k).map(|(_, v)| *v);
    let law = |r: &BeyondPidRow| -> Option<JointController> {
        if r.label.starts_with("FOPID") {
            let gains = FractionalPid::new(
                param(r, "kp")?,
                param(r, "ki")?,
                param(r, "kd")?,
                param(r, "lambda")?,
                param(r, "mu")?,
                param(r, "tf")?,
            )
            .ok()?;
            Some(JointController::Fopid {
                gains,
                band: OustaloupBand::DELTA_1KHZ,
            })
        } else {
            let design = LinearAdrc::new(param(r, "wc")?, param(r, "wo")?, param(r, "b0")?).ok()?;
            let reference = if r.label.contains("r''") {
                AdrcReference::Derivatives
            } else {
                AdrcReference::Position
            };
            Some(JointController::Adrc { design, reference })
        }
    };
    PICKS
        .iter()
        .filter_map(|(row, label)| {
            let r = rows.iter().find(|r| r.label == *row)?;
            law(r).map(|c| StudyController::new(*label, c))
        })
        .collect()
}

/// Writes the section's files into `out` and returns their names and the markdown section.
pub(crate) fn write_robustness(
    b: &BeyondThePaper,
    out: &Path,
) -> Result<(Vec<String>, String), CliError> {
    let csv = out.join("robustness_runs.csv");
    std::fs::write(&csv, runs_csv(&b.study)).map_err(CliError::io(&csv))?;
    let names: Vec<&str> = b
        .study
        .summaries
        .iter()
        .map(|s| s.controller.as_str())
        .collect();
    box_plot_figure(&b.study, &names, Metric::Rms).write_svg(&out.join("robustness_rms.svg"))?;
    box_plot_figure(&b.study, &names, Metric::Max).write_svg(&out.join("robustness_max.svg"))?;
    let json = out.join("robustness.json");
    let text = serde_json::to_string_pretty(&serde_json::json!({
        "runs_per_controller": b.study.runs_per_controller,
        "seed": b.study.seed,
        "uncertainty": b.study.uncertainty,
        "summaries": b.study.summaries,
        "table_vii": b.table_vii,
        "table_vii_emulation": b.emulation,
    }))
    .map_err(|e| CliError::Io {
        path: json.clone(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(&json, text).map_err(CliError::io(&json))?;
    let files = vec![
        "robustness_runs.csv".to_owned(),
        "robustness_rms.svg".to_owned(),
        "robustness_max.svg".to_owned(),
        "robustness.json".to_owned(),
    ];
    Ok((files, section(b)))
}

fn cell(s: &Stats) -> String {
    if s.median.is_nan() {
        return "— (no run completed)".to_owned();
    }
    format!(
        "{:.3} [{:.3}, {:.3}], {:.3}",
        s.median, s.p5, s.p95, s.worst
    )
}

fn summary_rows(w: &mut String, s: &ControllerSummary) {
    let label = match s.controller.as_str() {
        "robust-pid" => "robust PID (Eq. 32)",
        "angel-viola" => "method of [2]",
        "tracking-tuned-pid" => "tracking-tuned PID",
        other => other,
    };
    for (what, stats) in [("RMS", &s.rms_position_mm), ("max", &s.max_position_mm)] {
        let _ = writeln!(
            w,
            "| {label} | {what} | {} | {} | {} |",
            cell(&stats[0]),
            cell(&stats[1]),
            cell(&stats[2])
        );
    }
}

/// The markdown section.
fn section(b: &BeyondThePaper) -> String {
    let mut w = String::new();
    let st = &b.study;
    let u = &st.uncertainty;
    let _ = writeln!(w, "\n## Robustness beyond the paper\n");
    let _ = writeln!(
        w,
        "Not in the paper: its robustness claim (Table VI) rests on one noise seed and nominal \
         masses (its Table V is missing). Here Eq. 32, the method of [2] and the controllers \
         listed below run on the same {} plants each (seed {}), drawn independently (`delta_pid::robustness`): link masses \
         ±{} %, motor inertia ±{} %, load {}–{} kg, {}, {}, geometry ±{} mm on R, r, L1, L2 (the \
         controller keeps the nominal model and geometry), a fresh Table VI noise seed per run, \
         Table VI disturbance. These ranges are assumptions, not the robot's tolerances. \
         `delta-pid montecarlo` runs the same study (`--controller` and `--config` for other \
         controllers).\n",
        st.runs_per_controller,
        st.seed,
        u.mass_percent,
        u.inertia_percent,
        u.load_mass.min,
        u.load_mass.max,
        u.friction.map_or_else(
            || "no friction".to_owned(),
            |f| format!(
                "friction Fc {}–{} N·m, Fv {}–{} N·m·s/rad",
                f.coulomb.min, f.coulomb.max, f.viscous.min, f.viscous.max
            )
        ),
        u.backlash_deg.map_or_else(
            || "rigid gears".to_owned(),
            |b| format!("gear backlash {}–{}° (motor side measured)", b.min, b.max)
        ),
        u.geometry_mm,
    );
    let _ = writeln!(
        w,
        "| controller | runs completed | diverged | joint limit | failed |"
    );
    let _ = writeln!(w, "| --- | --- | --- | --- | --- |");
    for s in &st.summaries {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} |",
            s.controller, s.completed, s.diverged, s.joint_limit, s.failed
        );
    }
    let _ = writeln!(
        w,
        "\nPosition errors (mm) over the completed runs, per axis: median [5th, 95th percentile], \
         worst case.\n"
    );
    let _ = writeln!(w, "| controller | error | x | y | z |");
    let _ = writeln!(w, "| --- | --- | --- | --- | --- |");
    for s in &st.summaries {
        summary_rows(&mut w, s);
    }
    let _ = writeln!(
        w,
        "\n![RMS errors](robustness_rms.svg)\n\n![maximum errors](robustness_max.svg)\n\n\
         Every run: `robustness_runs.csv`; the summaries: `robustness.json`.\n"
    );
    let _ = writeln!(w, "### Table VII, emulated\n");
    let _ = writeln!(w, "{}.\n", b.emulation);
    let _ = writeln!(
        w,
        "| load | RMS x, y, z (mm), emulated | Table VII (experiment) | RMS θ1, θ2, θ3 (deg), emulated | Table VII |"
    );
    let _ = writeln!(w, "| --- | --- | --- | --- | --- |");
    let triple = |v: &[f64; 3]| format!("{:.3}, {:.3}, {:.3}", v[0], v[1], v[2]);
    for row in &b.table_vii {
        match &row.emulated {
            Ok(m) => {
                let _ = writeln!(
                    w,
                    "| {} kg | {} | {} | {} | {} |",
                    row.load_mass_kg,
                    triple(&m.rms_position_mm),
                    triple(&row.paper.rms_position_mm),
                    triple(&m.rms_joint_deg),
                    triple(&row.paper.rms_joint_deg)
                );
            }
            Err(e) => {
                let _ = writeln!(
                    w,
                    "| {} kg | failed: {e} | {} | — | {} |",
                    row.load_mass_kg,
                    triple(&row.paper.rms_position_mm),
                    triple(&row.paper.rms_joint_deg)
                );
            }
        }
    }
    w
}
