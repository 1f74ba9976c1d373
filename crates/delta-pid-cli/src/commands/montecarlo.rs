//! `montecarlo`: the distribution of the tracking errors over an uncertainty set of plants
//! (`delta_pid::robustness`), per controller; CSV of every run and SVG box plots with `--out`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use delta_pid::robustness::{
    ControllerSummary, FrictionUncertainty, Interval, MonteCarlo, RunOutcome, Stats, Study,
    Uncertainty,
};
use delta_pid::simulation::Controller;
use serde::Deserialize;
use serde_json::json;

use crate::Output;
use crate::config::{field_at, line_of_offset, offset_of_field};
use crate::error::CliError;
use crate::report::figure::{Figure, Panel, Reference, Series};

/// A controller of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum StudyController {
    /// The robust PID of eq. 32.
    RobustPid,
    /// The baseline of ref. [2].
    AngelViola,
}

impl StudyController {
    fn controller(self) -> Controller {
        match self {
            Self::RobustPid => Controller::RobustPid,
            Self::AngelViola => Controller::AngelViola,
        }
    }
}

/// Arguments of `montecarlo`.
#[derive(Debug, Args)]
pub(crate) struct MonteCarloArgs {
    /// The controllers, comma-separated; every one runs on the same draws.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "robust-pid,angel-viola"
    )]
    pub(crate) controller: Vec<StudyController>,
    /// Runs per controller.
    #[arg(long, default_value_t = 1000)]
    pub(crate) runs: u64,
    /// Seed of the study (run i draws from ChaCha8 seeded with it, stream i).
    #[arg(long, default_value_t = 2023)]
    pub(crate) seed: u64,
    /// The uncertainty set (TOML; absent fields take the defaults, see the README). Without it:
    /// masses and motor inertia ±10 %, load 0.1-0.3 kg, friction, backlash 0.1-0.3°, ±0.5 mm.
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) uncertainty: Option<PathBuf>,
    /// Run serially (the default runs on every core; the results are the same bits).
    #[arg(long)]
    pub(crate) serial: bool,
    /// Print one JSON object (the uncertainty set and one summary per controller).
    #[arg(long)]
    pub(crate) json: bool,
    /// Write montecarlo.csv (every run) and SVG box plots (montecarlo_rms.svg,
    /// montecarlo_max.svg) into DIR.
    #[arg(long, value_name = "DIR")]
    pub(crate) out: Option<PathBuf>,
}

/// The uncertainty file: flat keys, each with its unit in the name.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct UncertaintyFile {
    mass_percent: f64,
    inertia_percent: f64,
    load_mass_kg: [f64; 2],
    friction: bool,
    friction_coulomb_nm: [f64; 2],
    friction_viscous_nms: [f64; 2],
    backlash: bool,
    backlash_deg: [f64; 2],
    geometry_mm: f64,
}

impl Default for UncertaintyFile {
    fn default() -> Self {
        let u = Uncertainty::default();
        let f = u.friction.expect("friction on by default");
        let b = u.backlash_deg.expect("backlash on by default");
        Self {
            mass_percent: u.mass_percent,
            inertia_percent: u.inertia_percent,
            load_mass_kg: [u.load_mass.min, u.load_mass.max],
            friction: true,
            friction_coulomb_nm: [f.coulomb.min, f.coulomb.max],
            friction_viscous_nms: [f.viscous.min, f.viscous.max],
            backlash: true,
            backlash_deg: [b.min, b.max],
            geometry_mm: u.geometry_mm,
        }
    }
}

impl UncertaintyFile {
    fn uncertainty(&self) -> Uncertainty {
        let interval = |[a, b]: [f64; 2]| Interval::new(a, b);
        Uncertainty {
            mass_percent: self.mass_percent,
            inertia_percent: self.inertia_percent,
            load_mass: interval(self.load_mass_kg),
            friction: self.friction.then(|| FrictionUncertainty {
                coulomb: interval(self.friction_coulomb_nm),
                viscous: interval(self.friction_viscous_nms),
            }),
            backlash_deg: self.backlash.then(|| interval(self.backlash_deg)),
            geometry_mm: self.geometry_mm,
        }
    }
}

/// The file's key for a field the library names.
fn file_field(library: &str) -> &'static str {
    match library {
        "mass_percent" => "mass_percent",
        "inertia_percent" => "inertia_percent",
        "load_mass" => "load_mass_kg",
        "friction.coulomb" => "friction_coulomb_nm",
        "friction.viscous" => "friction_viscous_nms",
        "backlash_deg" => "backlash_deg",
        "geometry_mm" => "geometry_mm",
        _ => "",
    }
}

/// Parses an uncertainty file's text; errors name the field and its line.
fn parse_uncertainty(text: &str, path: &Path) -> Result<Uncertainty, CliError> {
    let doc = toml_edit::ImDocument::parse(text).ok();
    let fail =
        |field: Option<String>, offset: Option<usize>, message: String| CliError::Uncertainty {
            path: path.to_path_buf(),
            field,
            line: offset.map(|o| line_of_offset(text, o)),
            message,
        };
    let file: UncertaintyFile = toml::from_str(text).map_err(|e| {
        let offset = e.span().map(|s| s.start);
        let field = match (&doc, offset) {
            (Some(doc), Some(o)) => field_at(doc.as_table(), o, ""),
            _ => None,
        };
        let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
        fail(field, offset, message)
    })?;
    let uncertainty = file.uncertainty();
    uncertainty.validate().map_err(|e| {
        let field = match &e {
            delta_pid::Error::InvalidParameter { name, .. } => file_field(name),
            _ => "",
        };
        let offset = doc
            .as_ref()
            .and_then(|d| offset_of_field(d.as_table(), field));
        fail(
            (!field.is_empty()).then(|| field.to_owned()),
            offset,
            e.to_string(),
        )
    })?;
    Ok(uncertainty)
}

/// Reads `--uncertainty FILE`, or the default set.
fn load_uncertainty(path: Option<&Path>) -> Result<Uncertainty, CliError> {
    match path {
        None => Ok(Uncertainty::default()),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| CliError::Uncertainty {
                path: p.to_path_buf(),
                field: None,
                line: None,
                message: e.to_string(),
            })?;
            parse_uncertainty(&text, p)
        }
    }
}

/// `delta-pid montecarlo`.
pub(crate) fn run(args: &MonteCarloArgs) -> Output {
    crate::limits::count(
        crate::limits::Name::flag("--runs"),
        args.runs,
        1,
        crate::limits::MAX_MC_RUNS,
    )?;
    let uncertainty = load_uncertainty(args.uncertainty.as_deref())?;
    let mc = MonteCarlo::new(uncertainty, args.runs, args.seed)
        .map_err(|e| CliError::Flag {
            flag: "--runs".into(),
            source: e,
        })?
        .with_parallel(!args.serial);
    let controllers: Vec<Controller> = args.controller.iter().map(|c| c.controller()).collect();
    if controllers.is_empty() {
        return Err(CliError::Usage("--controller needs at least one".into()));
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(CliError::io(dir))?;
    }
    let started = std::time::Instant::now();
    let study = mc.run(&controllers).map_err(CliError::failed)?;
    let wall = started.elapsed().as_secs_f64();
    let mut written = Vec::new();
    if let Some(dir) = &args.out {
        written = write_outputs(&study, dir)?;
    }
    if args.json {
        let value = json!({
            "runs_per_controller": study.runs_per_controller,
            "seed": study.seed,
            "uncertainty": study.uncertainty,
            "summaries": study.summaries,
            "files": written,
        });
        return Ok(format!("{value}\n"));
    }
    Ok(text_report(&study, wall, &written))
}

/// Writes the CSV and the box plots; returns the file names.
pub(crate) fn write_outputs(study: &Study, dir: &Path) -> Result<Vec<String>, CliError> {
    let csv = dir.join("montecarlo.csv");
    std::fs::write(&csv, runs_csv(study)).map_err(CliError::io(&csv))?;
    let names: Vec<&str> = study
        .summaries
        .iter()
        .map(|s| s.controller.as_str())
        .collect();
    box_plot_figure(study, &names, Metric::Rms).write_svg(&dir.join("montecarlo_rms.svg"))?;
    box_plot_figure(study, &names, Metric::Max).write_svg(&dir.join("montecarlo_max.svg"))?;
    Ok(vec![
        "montecarlo.csv".into(),
        "montecarlo_rms.svg".into(),
        "montecarlo_max.svg".into(),
    ])
}

/// One row per run: controller, draw, how it ended, its errors (empty when it did not complete).
pub(crate) fn runs_csv(study: &Study) -> String {
    let mut out = String::from(
        "controller,index,status,time_s,joint,load_mass_kg,backlash_deg,noise_seed,\
         rms_x_mm,rms_y_mm,rms_z_mm,max_x_mm,max_y_mm,max_z_mm,\
         rms_theta1_deg,rms_theta2_deg,rms_theta3_deg,max_theta1_deg,max_theta2_deg,max_theta3_deg\n",
    );
    for r in &study.runs {
        let backlash = r.backlash_deg.map_or_else(String::new, |b| b.to_string());
        let (status, time, joint, metrics) = match &r.outcome {
            RunOutcome::Completed(m) => ("completed", String::new(), String::new(), Some(m)),
            RunOutcome::Diverged { time } => ("diverged", time.to_string(), String::new(), None),
            RunOutcome::JointLimit { time, joint } => {
                ("joint-limit", time.to_string(), joint.to_string(), None)
            }
            RunOutcome::Failed { .. } => ("failed", String::new(), String::new(), None),
        };
        let _ = write!(
            out,
            "{},{},{status},{time},{joint},{},{backlash},{}",
            r.controller, r.index, r.load_mass_kg, r.noise_seed
        );
        match metrics {
            Some(m) => {
                for v in m
                    .rms_position_mm
                    .iter()
                    .chain(&m.max_position_mm)
                    .chain(&m.rms_joint_deg)
                    .chain(&m.max_joint_deg)
                {
                    let _ = write!(out, ",{v}");
                }
            }
            None => out.push_str(&",".repeat(12)),
        }
        out.push('\n');
    }
    out
}

/// Which error a box plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Metric {
    /// RMS position error per axis.
    Rms,
    /// Maximum position error per axis.
    Max,
}

/// One panel per axis x, y, z; per controller a box (quartiles), the median, whiskers from the
/// 5th to the 95th percentile and the worst case as a point.
pub(crate) fn box_plot_figure(study: &Study, names: &[&str], metric: Metric) -> Figure {
    let what = match metric {
        Metric::Rms => "RMS",
        Metric::Max => "maximum",
    };
    let legend = names
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{} = {n}", i + 1))
        .collect::<Vec<_>>()
        .join(", ");
    let panels = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(axis, a)| {
            let mut panel = Panel::new(
                format!(
                    "{what} position error in {a} over {} runs (box: quartiles, whiskers: 5-95 %)",
                    study.runs_per_controller
                ),
                format!("controller ({legend})"),
                format!("{what} error {a} (mm)"),
            );
            for (c, s) in study.summaries.iter().enumerate() {
                let stats = match metric {
                    Metric::Rms => s.rms_position_mm[axis],
                    Metric::Max => s.max_position_mm[axis],
                };
                panel = box_of(panel, c, &stats, &summary_label(s));
            }
            panel
        })
        .collect();
    Figure::new(panels)
}

fn summary_label(s: &ControllerSummary) -> String {
    let failed = s.diverged + s.joint_limit + s.failed;
    if failed == 0 {
        s.controller.clone()
    } else {
        format!("{} ({failed} not completed)", s.controller)
    }
}

/// The box of controller number `c` (drawn at x = c + 1) into `panel`.
fn box_of(panel: Panel, c: usize, s: &Stats, label: &str) -> Panel {
    let x = (c + 1) as f64;
    let (l, r) = (x - 0.25, x + 0.25);
    let frame = vec![(l, s.p25), (r, s.p25), (r, s.p75), (l, s.p75), (l, s.p25)];
    panel
        .with(Series::new(label, c, frame))
        .with(Series::new("", c, vec![(l, s.median), (r, s.median)]))
        .with(Series::new("", c, vec![(x, s.p75), (x, s.p95)]).light())
        .with(Series::new("", c, vec![(x, s.p25), (x, s.p5)]).light())
        .with(Series::new("", c, vec![(x - 0.1, s.p95), (x + 0.1, s.p95)]).light())
        .with(Series::new("", c, vec![(x - 0.1, s.p5), (x + 0.1, s.p5)]).light())
        .reference(Reference::Point {
            label: format!("worst case, {}", c + 1),
            x,
            y: s.worst,
        })
}

/// The readable table.
fn text_report(study: &Study, wall: f64, written: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Monte-Carlo study: {} runs per controller, seed {} ({wall:.2} s wall)",
        study.runs_per_controller, study.seed
    );
    for s in &study.summaries {
        let _ = writeln!(
            out,
            "\n{}: {} completed, {} diverged, {} hit a joint limit, {} failed",
            s.controller, s.completed, s.diverged, s.joint_limit, s.failed
        );
        let _ = writeln!(
            out,
            "  {:<14} {:>8} {:>8} {:>8} {:>8} {:>8}",
            "error (mm)", "mean", "median", "p5", "p95", "worst"
        );
        for (name, stats) in [("RMS", &s.rms_position_mm), ("max", &s.max_position_mm)] {
            for (axis, st) in ["x", "y", "z"].iter().zip(stats) {
                let _ = writeln!(
                    out,
                    "  {:<14} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3}",
                    format!("{name} {axis}"),
                    st.mean,
                    st.median,
                    st.p5,
                    st.p95,
                    st.worst
                );
            }
        }
    }
    if !written.is_empty() {
        let _ = writeln!(out, "\nwrote {}", written.join(", "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_errors_name_the_field_and_line() {
        let p = Path::new("u.toml");
        let err = parse_uncertainty("geometry_mm = 0.2\nmass_percent = 100\n", p).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("mass_percent") && msg.contains("line 2"),
            "{msg}"
        );
        let err = parse_uncertainty("backlash_deg = [-0.1, 0.3]\n", p).unwrap_err();
        assert!(err.to_string().contains("backlash_deg (line 1)"), "{err}");
        let err = parse_uncertainty("\n\ninertia_percent = nan\n", p).unwrap_err();
        assert!(
            err.to_string().contains("inertia_percent (line 3)"),
            "{err}"
        );
        let err = parse_uncertainty("mass_percnt = 1\n", p).unwrap_err();
        assert!(err.to_string().contains("line 1"), "{err}");
        let ok = parse_uncertainty("friction = false\nload_mass_kg = [0.2, 0.2]\n", p).unwrap();
        assert!(ok.friction.is_none());
        assert_eq!(ok.load_mass, Interval::fixed(0.2));
        assert_eq!(ok.backlash_deg, Uncertainty::default().backlash_deg);
    }
}
