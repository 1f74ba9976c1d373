//! `reproduce`: the whole paper end to end, and `config`: the configuration file.

use std::path::PathBuf;

use clap::Args;
use delta_pid::reproduction::Stage;
use indicatif::{ProgressBar, ProgressStyle};

use crate::Output;
use crate::config::Config;
use crate::error::CliError;
use crate::report::write_report;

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
    let config = Config::load(args.config.as_deref())?;
    if args.seeds == Some(0) {
        return Err(CliError::Usage("--seeds must be at least 1".into()));
    }
    let plan = config.plan(args.seeds)?;
    // Refuse an unwritable output before any work.
    std::fs::create_dir_all(&args.out).map_err(CliError::io(&args.out))?;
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
    let result = plan.run(&mut on_stage);
    let written = result
        .map_err(|e| match e {
            // No feasible controller among the seeds: the user's settings.
            e @ delta_pid::Error::InvalidParameter { .. } => CliError::Invalid(e),
            other => CliError::Failed(other),
        })
        .and_then(|r| {
            bar.set_message("writing figures, CSV, results.json, report.md");
            write_report(&r, &args.out)
        });
    let mc_runs = args.mc_runs.unwrap_or(config.robustness.monte_carlo_runs);
    let written = written.and_then(|mut files| {
        if mc_runs > 0 {
            bar.set_message(format!(
                "robustness beyond the paper: 2 x {mc_runs} Monte-Carlo runs, Table VII emulation"
            ));
            files.extend(crate::report::robustness::append(&args.out, mc_runs)?);
        }
        Ok(files)
    });
    bar.finish_and_clear();
    let files = written?;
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

/// `delta-pid config`.
pub(crate) fn config(args: &ConfigArgs) -> Output {
    if let Some(path) = &args.check {
        Config::from_file(path)?;
        return Ok(format!("{}: valid\n", path.display()));
    }
    if args.print_default {
        return Ok(Config::default_toml());
    }
    Err(CliError::Usage(
        "config needs --print-default or --check FILE".into(),
    ))
}
