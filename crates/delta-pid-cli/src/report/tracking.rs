//! Beyond the paper: tuning for tracking (issue 9) — the Pareto figure and CSV (`pareto` and
//! `reproduce`) and `reproduce`'s section "Beyond the paper: tuning for tracking" with its files.
//! Every number comes from the facade's [`TrackingStudy`] / [`ParetoFront`]; nothing is computed
//! here.

use std::fmt::Write as _;
use std::path::Path;

use delta_pid::controllers::StandardPid;
use delta_pid::freqspec::{ConstraintKind, SpecReport};
use delta_pid::reproduction::tracking::{ParetoFront, TrackingStudy};
use delta_pid::simulation::SeriesRow;

use super::figure::{Figure, Panel, Series};
use crate::error::CliError;

/// A controller placed on the Pareto figure.
#[derive(Debug, Clone)]
pub(crate) struct Mark {
    /// Key in JSON (`robust_pid`, ...).
    pub(crate) key: &'static str,
    /// Legend label.
    pub(crate) label: &'static str,
    /// The gains.
    pub(crate) gains: StandardPid,
    /// J of eq. 24.
    pub(crate) cost: f64,
    /// The tracking objective (mm), full simulation.
    pub(crate) rms_mm: f64,
    /// Whether specs (a)–(e) hold.
    pub(crate) feasible: bool,
    /// `{scenario: [x, y, z]}` (mm).
    pub(crate) rms_position_mm: serde_json::Value,
}

/// `pareto.csv`: one row per front point, by increasing J; RMS per scenario and axis (mm).
pub(crate) fn pareto_csv(front: &ParetoFront) -> String {
    let mut out = String::from("kp,ti_s,td_s,tf_s,cost_j,rms_mm,feasible");
    for label in &front.scenarios {
        for axis in ["x", "y", "z"] {
            let _ = write!(out, ",rms_{axis}_mm_{label}");
        }
    }
    out.push('\n');
    for p in &front.points {
        let _ = write!(
            out,
            "{},{},{},{},{},{},{}",
            p.gains.kp(),
            p.gains.ti(),
            p.gains.td(),
            p.gains.tf(),
            p.cost,
            p.rms_mm,
            p.feasible
        );
        for k in 0..front.scenarios.len() {
            match p.rms_position_mm.get(k) {
                Some([x, y, z]) => {
                    let _ = write!(out, ",{x},{y},{z}");
                }
                None => out.push_str(",,,"),
            }
        }
        out.push('\n');
    }
    out
}

/// The front (J, RMS) on log–log axes with the marked controllers.
pub(crate) fn pareto_figure(front: &ParetoFront, marks: &[Mark]) -> Figure {
    let points: Vec<(f64, f64)> = front
        .points
        .iter()
        .filter(|p| p.feasible)
        .map(|p| (p.cost, p.rms_mm))
        .collect();
    let mut panel = Panel::new(
        "Pareto front under specs (a)-(e): flat-phase cost J vs RMS tracking error (NSGA-II)",
        "J of eq. 24 (log)",
        "RMS Cartesian error (mm, log)",
    )
    .log_x()
    .log_y()
    .with(Series::new("Pareto front (feasible)", 0, points.clone()))
    .with(Series::new("", 0, points).markers());
    for (k, m) in marks.iter().enumerate() {
        let label = if m.feasible {
            m.label.to_owned()
        } else {
            format!("{} (violates specs)", m.label)
        };
        panel = panel.with(Series::new(label, k + 1, vec![(m.cost, m.rms_mm)]).markers());
    }
    Figure::new(vec![panel])
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "**no**" }
}

fn holds(r: &SpecReport, kinds: &[ConstraintKind]) -> &'static str {
    if kinds
        .iter()
        .all(|&k| r.constraint(k).is_some_and(|c| c.satisfied()))
    {
        "ok"
    } else {
        "**violated**"
    }
}

/// Writes the section's files into `out` (Pareto CSV and SVG, error figures with the
/// tracking-tuned controller, `tracking_study.json`) and returns the section's markdown.
///
/// # Errors
/// [`CliError::Io`] or [`CliError::Figure`] for an output that cannot be written.
pub(crate) fn write_section(
    study: &TrackingStudy,
    out: &Path,
    files: &mut Vec<String>,
) -> Result<String, CliError> {
    let write = |name: &str, text: String| -> Result<(), CliError> {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(CliError::io(&path))
    };
    write("pareto.csv", pareto_csv(&study.pareto))?;
    files.push("pareto.csv".into());
    let marks: Vec<Mark> = study
        .controllers
        .iter()
        .map(|c| Mark {
            key: c.key,
            label: c.label,
            gains: c.gains,
            cost: c.spec.cost,
            rms_mm: c.rms_mm()[0],
            feasible: c.spec.feasible(),
            rms_position_mm: serde_json::Value::Null,
        })
        .collect();
    pareto_figure(&study.pareto, &marks).write_svg(&out.join("pareto.svg"))?;
    files.push("pareto.svg".into());
    write_error_figures(study, out, files)?;
    let json = serde_json::to_string_pretty(study).map_err(|e| CliError::Io {
        path: out.join("tracking_study.json"),
        source: std::io::Error::other(e),
    })?;
    write("tracking_study.json", json)?;
    files.push("tracking_study.json".into());
    Ok(markdown(study, &marks))
}

/// Figs. 11–14 again, with the tracking-tuned controller beside Eq. 32 and [2].
fn write_error_figures(
    study: &TrackingStudy,
    out: &Path,
    files: &mut Vec<String>,
) -> Result<(), CliError> {
    let shown = ["robust_pid", "angel_viola", "tracking_tuned"];
    let figs = [
        (
            "nominal",
            false,
            "tracking_fig11_error_cartesian_nominal.svg",
            "Fig. 11",
        ),
        (
            "nominal",
            true,
            "tracking_fig12_error_joint_nominal.svg",
            "Fig. 12",
        ),
        (
            "robustness",
            false,
            "tracking_fig13_error_cartesian_robustness.svg",
            "Fig. 13",
        ),
        (
            "robustness",
            true,
            "tracking_fig14_error_joint_robustness.svg",
            "Fig. 14",
        ),
    ];
    for (scenario, joint_space, file, fig) in figs {
        let mut panels = Vec::with_capacity(3);
        for k in 0..3 {
            let (name, unit) = if joint_space {
                (
                    format!("e{} = θd{} − θ{}", k + 1, k + 1, k + 1),
                    "error (deg)",
                )
            } else {
                (
                    format!("{} error = Xd − FK(θ)", ["x", "y", "z"][k]),
                    "error (mm)",
                )
            };
            let mut panel = Panel::new(
                format!("{fig} with the tracking-tuned PID ({scenario}) — {name}"),
                "t (s)",
                unit,
            );
            for (color, key) in shown.iter().enumerate() {
                let Some(s) = study
                    .series
                    .iter()
                    .find(|s| s.scenario == scenario && s.key == *key)
                else {
                    continue;
                };
                let pick = |r: &SeriesRow| {
                    if joint_space {
                        (r.time, r.joint_error[k].to_degrees())
                    } else {
                        (r.time, (r.position_desired[k] - r.position[k]) * 1e3)
                    }
                };
                // Every 5th sample: 2 401 points per curve keep the SVG small.
                let points = s.series.rows().iter().step_by(5).map(pick).collect();
                panel = panel.with(Series::new(s.label, color, points));
            }
            panels.push(panel);
        }
        Figure::new(panels).write_svg(&out.join(file))?;
        files.push(file.into());
    }
    Ok(())
}

/// The markdown of the section.
fn markdown(study: &TrackingStudy, marks: &[Mark]) -> String {
    let mut md = String::new();
    let t = &study.tuned;
    let _ = writeln!(md, "\n## Beyond the paper: tuning for tracking\n");
    let _ = writeln!(
        md,
        "Not in the paper (issue 9). The paper minimises the flat-phase cost J of eq. 24 under \
         specs (a)–(e); the eq.-29 optimum it leads to tracks the Table III trajectory worse \
         than Eq. 32. Here the same specs constrain a search for the controller that tracks \
         best: the RMS Cartesian error (quadratic mean of the x, y, z RMS) of the closed loop \
         through the nonlinear robot model with the discrete PID, nominal scenario. \
         Searched by {} on (ln Kp, ln Ti, ln Td), {} generations, best of {} runs from seed {} \
         ({} evaluations; the search ranks candidates on the exact-model linear loop, every \
         number below is from the full nonlinear simulation).\n",
        t.algorithm.key(),
        t.generations,
        study.restarts,
        t.seed,
        t.evaluations
    );
    let _ = writeln!(
        md,
        "| controller | Kp | Ti (s) | Td (s) | Tf (s) | PM (deg) | ωcg (rad/s) | (a) | (b) | (d) | (e) | specs hold | J (eq. 24) | RMS nominal (mm) | RMS Table VI (mm) | RMS load {} kg (mm) |",
        study.load_kg
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for c in &study.controllers {
        let g = c.gains;
        let s = &c.spec;
        let [n, r, l] = c.rms_mm();
        let _ = writeln!(
            md,
            "| {} | {:.4} | {:.5} | {:.5} | {:.6} | {:.2} | {:.2} | {} | {} | {} | {} | {} | {:.5} | {:.4} | {:.4} | {:.4} |",
            c.label,
            g.kp(),
            g.ti(),
            g.td(),
            g.tf(),
            s.phase_margin_deg,
            s.gain_crossover,
            holds(s, &[ConstraintKind::PhaseMargin]),
            holds(
                s,
                &[
                    ConstraintKind::GainCrossoverLow,
                    ConstraintKind::GainCrossoverHigh
                ]
            ),
            holds(s, &[ConstraintKind::NoiseAttenuation]),
            holds(s, &[ConstraintKind::DisturbanceRejection]),
            yes(s.feasible()),
            s.cost,
            n,
            r,
            l
        );
    }
    if let (Some(eq32), Some(tt)) = (
        study.controller("robust_pid"),
        study.controller("tracking_tuned"),
    ) {
        let (a, b) = (eq32.rms_mm(), tt.rms_mm());
        let _ = writeln!(
            md,
            "\nRMS of the tracking-tuned PID over Eq. 32's: nominal {:.3}×, Table VI {:.3}×, load \
             {} kg {:.3}× (per axis, nominal: x {:.3}, y {:.3}, z {:.3} mm).\n",
            b[0] / a[0],
            b[1] / a[1],
            study.load_kg,
            b[2] / a[2],
            tt.nominal.rms_position_mm[0],
            tt.nominal.rms_position_mm[1],
            tt.nominal.rms_position_mm[2],
        );
    }
    let p = &study.pareto;
    let feasible = p.points.iter().filter(|x| x.feasible).count();
    let dominating = marks
        .iter()
        .find(|m| m.key == "robust_pid")
        .map_or(0, |m| p.dominating(m.cost, m.rms_mm).count());
    let _ = writeln!(
        md,
        "**Pareto front** of (J, nominal RMS) under (a)–(e) by NSGA-II (population {}, {} \
         generations, {} evaluations): {} points ({} feasible), hypervolume {:.4} w.r.t. \
         (J, RMS) = ({}, {} mm); **{} of them dominate Eq. 32** (lower J and lower RMS). \
         Points in `pareto.csv`, figure `pareto.svg`.\n",
        p.population,
        p.generations,
        p.evaluations,
        p.points.len(),
        feasible,
        p.hypervolume,
        p.reference_point[0],
        p.reference_point[1],
        dominating,
    );
    let _ = writeln!(md, "![Pareto front](pareto.svg)\n");
    let _ = writeln!(
        md,
        "Tracking errors with the tracking-tuned controller added (blue: Eq. 32, orange: [2], \
         green: tuned for tracking):\n"
    );
    for f in [
        "tracking_fig11_error_cartesian_nominal.svg",
        "tracking_fig12_error_joint_nominal.svg",
        "tracking_fig13_error_cartesian_robustness.svg",
        "tracking_fig14_error_joint_robustness.svg",
    ] {
        let _ = writeln!(md, "![{f}]({f})\n");
    }
    let _ = writeln!(
        md,
        "What this means for a user: J rewards a low crossover and a flat phase; the tracking \
         error rewards high loop gain at low frequency (small Ti/Kp). Under the same specs the \
         front spans both; pick a point on it (`delta-pid pareto`) or tune for tracking directly \
         (`delta-pid tune --objective tracking`). All numbers: `tracking_study.json`."
    );
    md
}
