//! `reproduce`'s files: `report.md`, `results.json`, SVG figures and CSV series, all written from
//! one [`Reproduction`] (the facade's typed results; nothing here computes a paper number).
//!
//! Figures follow the paper's: blue is the robust PID, orange the baseline of \[2\].

pub(crate) mod beyond_pid;
pub(crate) mod figure;
mod markdown;
pub(crate) mod robustness;
pub(crate) mod tracking;

use std::path::Path;

use delta_pid::freqspec::LogSpace;
use delta_pid::reproduction::{ControllerKey, FrequencyCheck, Reproduction};
use delta_pid::simulation::{ScenarioKind, SeriesRow, TimeSeries};
use delta_pid::tuning::ConvergencePoint;

use self::figure::{Figure, Panel, Reference, Series};
use crate::error::CliError;

/// Writes every file of the report into `out_dir` (created if needed) and returns their names,
/// relative to `out_dir`, in the order written.
///
/// # Errors
/// [`CliError::Io`] or [`CliError::Figure`] if an output cannot be written;
/// [`CliError::Failed`] if a frequency response cannot be evaluated.
pub(crate) fn write_report(r: &Reproduction, out_dir: &Path) -> Result<Vec<String>, CliError> {
    std::fs::create_dir_all(out_dir).map_err(CliError::io(out_dir))?;
    let mut files = Vec::new();
    write_frequency_outputs(out_dir, r, &mut files)?;
    write_convergence_outputs(out_dir, r, &mut files)?;
    write_tracking_outputs(out_dir, r, &mut files)?;

    let results_path = out_dir.join("results.json");
    let text = serde_json::to_string_pretty(r).map_err(|e| CliError::Io {
        path: results_path.clone(),
        source: std::io::Error::other(e),
    })?;
    write(&results_path, text)?;
    files.push("results.json".into());

    write(&out_dir.join("report.md"), markdown::report(r, &files))?;
    files.push("report.md".into());
    Ok(files)
}

/// A tracking time series as a CSV file (the columns of `delta_pid::simulation::CSV_HEADER`);
/// `simulate --csv` and the reproduction's tracking CSVs.
pub(crate) fn save_csv(series: &TimeSeries, path: &Path) -> Result<(), CliError> {
    let file = std::fs::File::create(path).map_err(CliError::io(path))?;
    series
        .write_csv(std::io::BufWriter::new(file))
        .map_err(CliError::io(path))
}

fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), CliError> {
    std::fs::write(path, contents).map_err(CliError::io(path))
}

fn write_frequency_outputs(
    out: &Path,
    r: &Reproduction,
    files: &mut Vec<String>,
) -> Result<(), CliError> {
    let spec = &r.spec;
    let rows: [&FrequencyCheck; 4] = r.frequency.all();
    let grid: Vec<f64> = LogSpace::new(0.0, 4.0, 801)
        .map_err(CliError::failed)?
        .collect();
    let mut csv = String::from("controller,omega_rad_s,l_mag_db,l_phase_deg,t_mag_db,s_mag_db\n");
    let mut curves: Vec<Vec<[f64; 4]>> = Vec::new();
    for c in rows {
        let key = c.key.key();
        let mut pts = Vec::with_capacity(grid.len());
        for &w in &grid {
            let p = c.response(w).map_err(CliError::failed)?;
            let v = [p.l_mag_db, p.l_phase_deg, p.t_mag_db, p.s_mag_db];
            csv.push_str(&format!("{key},{w},{},{},{},{}\n", v[0], v[1], v[2], v[3]));
            pts.push(v);
        }
        curves.push(pts);
    }
    write(&out.join("frequency.csv"), csv)?;
    files.push("frequency.csv".into());

    let (wt, mt) = spec.noise_attenuation();
    let (ws, ms) = spec.disturbance_rejection();
    let series = |k: usize| -> Vec<Series> {
        rows.iter()
            .enumerate()
            .map(|(i, c)| {
                Series::new(
                    c.key.label(),
                    i,
                    grid.iter()
                        .zip(&curves[i])
                        .map(|(&w, v)| (w, v[k]))
                        .collect(),
                )
            })
            .collect()
    };
    // Fig. 6: Bode diagram of L with ωcg and PM marked for Eq. 32.
    let eq32 = &r.frequency.robust_pid.report;
    let mut mag = Panel::new(
        "Fig. 6 — open loop L = C(s)/s²: magnitude",
        "ω (rad/s)",
        "|L(jω)| (dB)",
    )
    .log_x();
    let mut phase = Panel::new(
        format!(
            "Fig. 6 — phase (Eq. 32: PM = {:.1}°, ωcg = {:.1} rad/s)",
            eq32.phase_margin_deg, eq32.gain_crossover
        ),
        "ω (rad/s)",
        "phase of L(jω) (deg)",
    )
    .log_x();
    for s in series(0) {
        mag = mag.with(s);
    }
    for s in series(1) {
        phase = phase.with(s);
    }
    mag = mag
        .reference(Reference::Horizontal {
            label: "0 dB".into(),
            y: 0.0,
            x_from: 1.0,
            x_to: 1e4,
        })
        .reference(Reference::Point {
            label: format!("ωcg (Eq. 32) = {:.1} rad/s", eq32.gain_crossover),
            x: eq32.gain_crossover,
            y: 0.0,
        });
    let pm_target = spec.phase_margin_deg() - 180.0;
    phase = phase
        .reference(Reference::Horizontal {
            label: format!("−180° + φm = {pm_target:.0}° (spec a)"),
            y: pm_target,
            x_from: 1.0,
            x_to: 1e4,
        })
        .reference(Reference::Point {
            label: format!("PM (Eq. 32) = {:.1}°", eq32.phase_margin_deg),
            x: eq32.gain_crossover,
            y: eq32.phase_margin_deg - 180.0,
        });
    let [lo, hi] = spec.crossover_range();
    phase = phase
        .reference(Reference::Vertical {
            label: format!("spec (b): ωcg ∈ [{lo:.0}, {hi:.0}] rad/s"),
            x: lo,
        })
        .reference(Reference::Vertical {
            label: String::new(),
            x: hi,
        });
    Figure::new(vec![mag, phase]).write_svg(&out.join("fig06_bode.svg"))?;
    files.push("fig06_bode.svg".into());

    // Fig. 7: |T| with the noise-attenuation bound.
    let mut t = Panel::new(
        format!(
            "Fig. 7 — complementary sensitivity (Eq. 32: |T(j{wt:.0})| = {:.1} dB)",
            eq32.t_at_wt_db
        ),
        "ω (rad/s)",
        "|T(jω)| (dB)",
    )
    .log_x()
    .legend_at(plotters::chart::SeriesLabelPosition::LowerLeft);
    for s in series(2) {
        t = t.with(s);
    }
    t = t.reference(Reference::Horizontal {
        label: format!("spec (d): |T| ≤ {mt:.0} dB for ω ≥ {wt:.0} rad/s"),
        y: mt,
        x_from: wt,
        x_to: 1e4,
    });
    Figure::new(vec![t]).write_svg(&out.join("fig07_complementary_sensitivity.svg"))?;
    files.push("fig07_complementary_sensitivity.svg".into());

    // Fig. 8: |S| with the disturbance-rejection bound.
    let mut s = Panel::new(
        format!(
            "Fig. 8 — sensitivity (Eq. 32: |S(j{ws:.0})| = {:.1} dB)",
            eq32.s_at_ws_db
        ),
        "ω (rad/s)",
        "|S(jω)| (dB)",
    )
    .log_x()
    .legend_at(plotters::chart::SeriesLabelPosition::LowerRight);
    for sr in series(3) {
        s = s.with(sr);
    }
    s = s.reference(Reference::Horizontal {
        label: format!("spec (e): |S| ≤ {ms:.0} dB for ω ≤ {ws:.0} rad/s"),
        y: ms,
        x_from: 1.0,
        x_to: ws,
    });
    Figure::new(vec![s]).write_svg(&out.join("fig08_sensitivity.svg"))?;
    files.push("fig08_sensitivity.svg".into());
    Ok(())
}

fn write_convergence_outputs(
    out: &Path,
    r: &Reproduction,
    files: &mut Vec<String>,
) -> Result<(), CliError> {
    let study = &r.tuning.study;
    let mut csv = String::from(
        "algorithm,generation,best_cost_q1,best_cost_median,best_cost_q3,median_evaluations,success_fraction\n",
    );
    let mut panel = Panel::new(
        format!(
            "Fig. 5 — convergence over {} seeds (median, quartiles light); NP = {}",
            study.algorithms.first().map_or(0, |a| a.runs.len()),
            study.population()
        ),
        "generation",
        "best feasible cost J (rad²·rad/s)",
    )
    .log_y();
    for (i, a) in study.algorithms.iter().enumerate() {
        for p in &a.convergence {
            csv.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                a.algorithm.key(),
                p.generation,
                p.best_cost.q1,
                p.best_cost.median,
                p.best_cost.q3,
                p.median_evaluations,
                p.success_fraction
            ));
        }
        let curve = |f: fn(&ConvergencePoint) -> f64| -> Vec<(f64, f64)> {
            a.convergence
                .iter()
                .map(|p| (p.generation as f64, f(p)))
                .collect()
        };
        panel = panel
            .with(Series::new(
                format!("{} median", a.algorithm.key().to_uppercase()),
                i,
                curve(|p| p.best_cost.median),
            ))
            .with(Series::new("", i, curve(|p| p.best_cost.q1)).light())
            .with(Series::new("", i, curve(|p| p.best_cost.q3)).light());
    }
    panel = panel.reference(Reference::Horizontal {
        label: format!("best known J* = {:.5}", study.reference_cost),
        y: study.reference_cost,
        x_from: 0.0,
        x_to: study.config.generation_budget() as f64,
    });
    write(&out.join("convergence.csv"), csv)?;
    files.push("convergence.csv".into());
    Figure::new(vec![panel]).write_svg(&out.join("fig05_convergence.svg"))?;
    files.push("fig05_convergence.svg".into());
    Ok(())
}

fn write_tracking_outputs(
    out: &Path,
    rep: &Reproduction,
    files: &mut Vec<String>,
) -> Result<(), CliError> {
    for r in &rep.tracking {
        if let Some(series) = &r.series {
            let name = format!("tracking_{}_{}.csv", r.scenario.name(), r.controller.key());
            save_csv(series, &out.join(&name))?;
            files.push(name);
        }
    }
    let rows_of = |kind: ScenarioKind, key: ControllerKey| {
        rep.tracking_run(kind, key)
            .and_then(|r| r.series.as_ref())
            .map(|s| s.rows())
    };
    // Figs. 9–10: the desired trajectory (same in every run).
    if let Some(rows) = rows_of(ScenarioKind::Nominal, ControllerKey::RobustPid) {
        let axis = ["x", "y", "z"];
        let mut cart = Panel::new(
            "Fig. 9 — desired trajectory in Cartesian space (Table III, modified trapezoid)",
            "t (s)",
            "position (m)",
        );
        let mut joint = Panel::new(
            "Fig. 10 — desired trajectory in joint space (IK)",
            "t (s)",
            "θd (deg)",
        );
        for (k, name) in axis.iter().enumerate() {
            cart = cart.with(Series::new(
                format!("{name} desired"),
                k,
                rows.iter()
                    .map(|r| (r.time, r.position_desired[k]))
                    .collect(),
            ));
            joint = joint.with(Series::new(
                format!("θ{} desired", k + 1),
                k,
                rows.iter()
                    .map(|r| (r.time, r.theta_desired[k].to_degrees()))
                    .collect(),
            ));
        }
        Figure::new(vec![cart]).write_svg(&out.join("fig09_desired_cartesian.svg"))?;
        Figure::new(vec![joint]).write_svg(&out.join("fig10_desired_joint.svg"))?;
        files.push("fig09_desired_cartesian.svg".into());
        files.push("fig10_desired_joint.svg".into());
    }
    // Figs. 11–14: tracking errors, robust PID (blue) vs [2] (orange).
    let figs = [
        (
            ScenarioKind::Nominal,
            false,
            "fig11_error_cartesian_nominal.svg",
            "Fig. 11 — tracking error in Cartesian space",
        ),
        (
            ScenarioKind::Nominal,
            true,
            "fig12_error_joint_nominal.svg",
            "Fig. 12 — tracking error in joint space",
        ),
        (
            ScenarioKind::Robustness,
            false,
            "fig13_error_cartesian_robustness.svg",
            "Fig. 13 — Cartesian tracking error, robustness scenario",
        ),
        (
            ScenarioKind::Robustness,
            true,
            "fig14_error_joint_robustness.svg",
            "Fig. 14 — joint tracking error, robustness scenario",
        ),
    ];
    for (kind, joint_space, file, title) in figs {
        let (Some(robust), Some(base)) = (
            rows_of(kind, ControllerKey::RobustPid),
            rows_of(kind, ControllerKey::AngelViola),
        ) else {
            continue;
        };
        let mut panels = Vec::new();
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
            let pick = |rows: &[SeriesRow]| -> Vec<(f64, f64)> {
                rows.iter()
                    .map(|r| {
                        let v = if joint_space {
                            r.joint_error[k].to_degrees()
                        } else {
                            r.position_error()[k] * 1e3
                        };
                        (r.time, v)
                    })
                    .collect()
            };
            panels.push(
                Panel::new(format!("{title}: {name}"), "t (s)", unit)
                    .with(Series::new("robust PID (Eq. 32)", 0, pick(robust)))
                    .with(Series::new("method of [2]", 1, pick(base))),
            );
        }
        let mut fig = Figure::new(panels);
        fig.panel_height = 300;
        fig.write_svg(&out.join(file))?;
        files.push(file.into());
    }
    Ok(())
}
