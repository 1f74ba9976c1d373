//! `reproduce`: the whole paper end to end, and `config`: the configuration file.

use std::path::PathBuf;

use clap::Args;
use delta_pid::reproduction::Stage;
use indicatif::{ProgressBar, ProgressStyle};

use crate::Output;
use crate::config::Config;
use crate::error::CliError;
use crate::report::write_report;

/// The tuning seed of `--beyond-pid` (the one `docs/beyond-pid.md` reports).
const BEYOND_PID_SEED: u64 = 1;

/// The seed of the tracking-tuned runs (the tracking section's, and `--beyond-pid`'s).
const TRACKING_SEED: u64 = 0;

/// Arguments of `reproduce`.
#[derive(Debug, Args)]
pub(crate) struct ReproduceArgs {
    /// Output folder for report.md, results.json, SVG figures and CSV series.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub(crate) out: PathBuf,
    /// Tuning seeds per algorithm for the Fig. 5 study (default: the config's, 20).
    #[arg(long, value_name = "N")]
    pub(crate) seeds: Option<u64>,
    /// TOML configuration (robot, specs, bounds, optimizer, scenarios); absent fields take the
    /// paper's values. `delta-pid config --print-default` writes the default file.
    #[arg(long, value_name = "FILE")]
    pub(crate) config: Option<PathBuf>,
    /// No progress on stderr.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Also compare the PIDs with the linear ADRC and the FOPID (not in the paper), each tuned
    /// by flat phase (seed 1) and for tracking (seed 0, best of 4 runs, as the PID of the
    /// tracking section): a section of report.md, three SVG figures and beyond-pid.json.
    /// Opt-in: about ten more tuning runs (docs/beyond-pid.md gives the cost).
    #[arg(long)]
    pub(crate) beyond_pid: bool,
    /// Runs per controller of the Monte-Carlo section (default: the config's
    /// `robustness.monte_carlo_runs`, 1000; 0 skips the section).
    #[arg(long, value_name = "N")]
    pub(crate) mc_runs: Option<u64>,
}

/// Arguments of `config`.
#[derive(Debug, Args)]
pub(crate) struct ConfigArgs {
    /// Print the default configuration (the paper's values) as TOML on stdout.
    #[arg(long, conflicts_with = "check")]
    pub(crate) print_default: bool,
    /// Check a configuration file: exit 0 if valid, 2 with the field and line if not.
    #[arg(long, value_name = "FILE")]
    pub(crate) check: Option<PathBuf>,
}

/// `delta-pid reproduce`.
pub(crate) fn run(args: &ReproduceArgs) -> Output {
    // The file, and the tracking runs that would fail late tried first (as `config --check`).
    let config = Config::load(args.config.as_deref())?;
    // Limits (crate::limits), before anything grows with the numbers.
    config
        .reproduce_estimate(args.seeds)?
        .plus(config.reproduce_sections_estimate(args.mc_runs, args.beyond_pid)?)
        .check()?;
    let mc_runs = args.mc_runs.unwrap_or(config.robustness.monte_carlo_runs);
    let plan = config.plan(args.seeds)?;
    // Refuse a bad or unwritable output before any work; written whole or not at all.
    let staged =
        crate::atomic::StagedDir::begin("--out", &args.out, &["report.md", "results.json"])?;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        bar
    };
    let seeds = plan.seeds();
    let mut on_stage = |stage: Stage| {
        let msg = match stage {
            Stage::Frequency => "frequency-domain checks (Figs. 6-8)".to_string(),
            Stage::Tuning => format!("tuning study: PSO, DE, PSO-DE x {seeds} seeds (Fig. 5)"),
            Stage::Tracking { done, total } => {
                format!("tracking simulations (Tables IV, VI): {done}/{total}")
            }
            _ => "working".to_string(),
        };
        bar.set_message(msg);
    };
    let started = std::time::Instant::now();
    // What the later sections hand to the Monte-Carlo study.
    let mut tracking_tuned = None;
    let mut beyond_rows = None;
    let result = plan.run(&mut on_stage);
    let written = result
        .map_err(|e| match e {
            // No feasible controller among the seeds: the user's spec and bounds (or too few
            // seeds), named as such.
            delta_pid::Error::InvalidParameter {
                name: "seeds",
                value,
                reason,
            } => CliError::Usage(format!(
                "[spec] with [bounds]: {reason} in {value} seeds per algorithm; the specs may \
                 be infeasible within the bounds (widen [bounds], relax [spec] or give more \
                 --seeds)"
            )),
            e @ delta_pid::Error::InvalidParameter { .. } => CliError::Invalid(e),
            // The tracking of Table III fails only for the file's robot, timing or scenario (the
            // paper's never does): the user's input, not a failure of the program.
            e @ (delta_pid::Error::Simulation(_) | delta_pid::Error::Control(_)) => {
                CliError::Usage(format!(
                    "the tracking of Table III with the configuration's [robot], [simulation] \
                     and [robustness] fails: {e}"
                ))
            }
            other => CliError::Failed(other),
        })
        .and_then(|r| {
            bar.set_message("writing figures, CSV, results.json, report.md");
            write_report(&r, staged.path())
        })
        .and_then(|mut files| {
            bar.set_message("beyond the paper: tuning for tracking, Pareto front");
            let tracked = beyond_the_paper(&config, staged.path(), &mut files)?;
            Ok((files, tracked))
        });
    let written = written.and_then(|(mut files, tracked_pid)| {
        tracking_tuned = Some(tracked_pid);
        if args.beyond_pid {
            bar.set_message("beyond PID: ADRC and FOPID tuning (flat phase, tracking)");
            let algorithm = config.optimizer.chosen()?;
            let tracking = delta_pid::reproduction::beyond_pid::TrackingTuning {
                seed: TRACKING_SEED,
                generations: config.tuning()?.generation_budget(),
                restarts: crate::commands::tune::DEFAULT_RESTARTS as usize,
                pid: Some(tracked_pid),
            };
            let rows = delta_pid::reproduction::beyond_pid::beyond_pid_study(
                &config.spec,
                algorithm,
                BEYOND_PID_SEED,
                config.optimizer.generations,
                Some(tracking),
            )
            .map_err(CliError::failed)?;
            files.extend(crate::report::beyond_pid::write(&rows, staged.path())?);
            beyond_rows = Some(rows);
        }
        Ok(files)
    });
    let written = written.and_then(|mut files| {
        if mc_runs > 0 {
            let (extra, described, note) =
                monte_carlo_controllers(tracking_tuned, beyond_rows.as_deref());
            bar.set_message(format!(
                "robustness beyond the paper: {} x {mc_runs} Monte-Carlo runs, Table VII emulation",
                described.len()
            ));
            files.extend(crate::report::robustness::append(
                staged.path(),
                mc_runs,
                extra,
                &described,
                note,
            )?);
        }
        Ok(files)
    });
    bar.finish_and_clear();
    let files = written.map_err(|e| staged.in_target(e))?;
    staged.commit()?;
    let mut out = format!(
        "wrote {} files to {} in {:.1} s:\n",
        files.len(),
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    for f in &files {
        out.push_str(&format!("  {f}\n"));
    }
    out.push_str(&format!(
        "start with {}\n",
        args.out.join("report.md").display()
    ));
    Ok(out)
}

/// The controllers of the Monte-Carlo section beyond the paper's two (Eq. 32 and [2], which
/// the section always runs first): the tracking-tuned PID when there is one, then the FOPIDs
/// and ADRCs of `--beyond-pid`'s rows; every controller of the section labelled and described
/// (label, parameters) in the order it runs; and the note on where they come from.
fn monte_carlo_controllers(
    tracking_tuned: Option<delta_pid::controllers::StandardPid>,
    beyond_rows: Option<&[delta_pid::reproduction::beyond_pid::BeyondPidRow]>,
) -> (
    Vec<delta_pid::robustness::StudyController>,
    Vec<(String, String)>,
    &'static str,
) {
    use delta_pid::robustness::StudyController;
    use delta_pid::simulation::Controller;
    let mut extra = Vec::new();
    if let Some(gains) = tracking_tuned {
        extra.push(StudyController::new(
            "tracking-tuned-pid",
            Controller::Standard(gains),
        ));
    }
    let note = match beyond_rows {
        Some(rows) => {
            extra.extend(crate::report::robustness::beyond_pid_controllers(rows));
            "The tracking-tuned PID is the section \"Beyond the paper: tuning for tracking\"'s; the FOPIDs \
             (flat-phase, tracking-tuned) and the ADRCs (flat-phase with r only, \
             tracking-tuned with r, r', r'') are those of the section \"Beyond PID\"."
        }
        None => {
            "The tracking-tuned PID is the section \"Beyond the paper: tuning for tracking\"'s. The \
             FOPIDs and ADRCs of the beyond-PID comparison are computed only with \
             `reproduce --beyond-pid`, which adds them to this study."
        }
    };
    let described = [
        StudyController::from(Controller::RobustPid),
        StudyController::from(Controller::AngelViola),
    ]
    .iter()
    .chain(&extra)
    .map(|c| {
        (
            c.label().to_owned(),
            crate::commands::montecarlo::describe(c),
        )
    })
    .collect();
    (extra, described, note)
}

/// `delta-pid config`.
pub(crate) fn config(args: &ConfigArgs) -> Output {
    if let Some(path) = &args.check {
        Config::load(Some(path))?;
        return Ok(format!("{}: valid\n", path.display()));
    }
    if args.print_default {
        return Ok(Config::default_toml());
    }
    Err(CliError::Usage(
        "config needs --print-default or --check FILE".into(),
    ))
}

/// The section "Beyond the paper: tuning for tracking" (issue 9): runs the facade's
/// [`TrackingStudyPlan`] with this file's specs, box, robot and optimizer, writes its files and
/// appends its markdown to `report.md` (after the paper's sections, which stay as they are).
/// Returns the tracking-tuned PID (for `--beyond-pid` and the Monte-Carlo section).
fn beyond_the_paper(
    config: &Config,
    out: &std::path::Path,
    files: &mut Vec<String>,
) -> Result<delta_pid::controllers::StandardPid, CliError> {
    use delta_pid::reproduction::tracking::{STUDY_LOAD_KG, TrackingStudyPlan};
    use delta_pid::simulation::ScenarioKind;
    use std::io::Write as _;

    let nominal = config.scenario(ScenarioKind::Nominal)?;
    let plant = config
        .robot
        .masses
        .with_load_mass(STUDY_LOAD_KG)
        .map_err(CliError::invalid)?;
    let load = nominal.clone().with_plant_parameters(plant);
    let tuning = config.tuning()?;
    let plan = TrackingStudyPlan::paper()
        .map_err(CliError::failed)?
        .with_spec(config.spec, config.bounds)
        .with_scenarios(
            nominal,
            config.scenario(ScenarioKind::Robustness)?,
            load,
            STUDY_LOAD_KG,
        )
        .with_tuning(
            tuning.optimizer(),
            TRACKING_SEED,
            tuning.generation_budget(),
            crate::commands::tune::DEFAULT_RESTARTS as usize,
        );
    let study = plan.run().map_err(CliError::failed)?;
    let mut extra = Vec::new();
    let md = crate::report::tracking::write_section(&study, out, &mut extra)?;
    let report = out.join("report.md");
    std::fs::OpenOptions::new()
        .append(true)
        .open(&report)
        .and_then(|mut f| f.write_all(md.as_bytes()))
        .map_err(CliError::io(&report))?;
    files.extend(extra);
    Ok(study.tuned.gains)
}

#[cfg(test)]
mod tests {
    use delta_pid::controllers::ROBUST_PID_EQ32;
    use delta_pid::freqspec::LoopSpec;
    use delta_pid::reproduction::beyond_pid::{TrackingTuning, beyond_pid_study};
    use delta_pid::swarm_opt::{AnyAlgorithm, PsoDe};

    use super::*;

    /// What `reproduce --beyond-pid` hands to the Monte-Carlo section, from the library's real
    /// rows at a small budget (the end-to-end run with the paper's budget took ~100 s of a debug
    /// CI run): the labels in order, the rows picked by their labels, the parameters listed.
    #[test]
    fn beyond_pid_puts_the_fopids_and_the_adrcs_into_the_monte_carlo_section() {
        // Table II's PSO-DE (NP 50) at 5 generations, 1 of tracking: with NP 6 and 2
        // generations one of the rows' controllers diverged in its Table VI run.
        let algorithm: AnyAlgorithm = PsoDe::default().into();
        let tracking = TrackingTuning {
            seed: TRACKING_SEED,
            generations: 1,
            restarts: 1,
            pid: Some(ROBUST_PID_EQ32),
        };
        let rows = beyond_pid_study(
            &LoopSpec::paper(),
            algorithm,
            BEYOND_PID_SEED,
            5,
            Some(tracking),
        )
        .unwrap();
        let (extra, described, note) = monte_carlo_controllers(Some(ROBUST_PID_EQ32), Some(&rows));
        let labels: Vec<&str> = described.iter().map(|(l, _)| l.as_str()).collect();
        assert_eq!(
            labels,
            [
                "robust-pid",
                "angel-viola",
                "tracking-tuned-pid",
                "fopid-flat-phase",
                "fopid-tracking-tuned",
                "adrc-flat-phase",
                "adrc-tracking-tuned"
            ]
        );
        assert_eq!(extra.len(), 5, "the section runs Eq. 32 and [2] itself");
        let fopid = &described[3].1;
        assert!(fopid.starts_with("FOPID Kp = "), "{fopid}");
        assert!(
            described[5].1.starts_with("ADRC wc = "),
            "{}",
            described[5].1
        );
        assert!(note.contains("the section \"Beyond PID\""), "{note}");

        // Without --beyond-pid: the tracking-tuned PID only, and the note says how to add them.
        let (extra, described, note) = monte_carlo_controllers(Some(ROBUST_PID_EQ32), None);
        assert_eq!(extra.len(), 1);
        assert_eq!(described.len(), 3);
        assert!(note.contains("reproduce --beyond-pid"), "{note}");
    }
}
