//! Limits: every size the user controls, and the work, memory and output of a whole command,
//! checked **before anything is allocated** (issue #14, items 1 and 2).
//!
//! # The caps
//!
//! | what | cap | why |
//! |---|---|---|
//! | population NP | [`MAX_POPULATION`] = 100 000 | 2 000 × Table II's 50 |
//! | generations g_max | [`MAX_GENERATIONS`] = 1 000 000 | history is one row per generation |
//! | seeds of the Fig. 5 study | [`MAX_SEEDS`] = 100 000 | one tuning run per seed and algorithm |
//! | RK4 substeps per controller tick | [`MAX_SUBSTEPS`] = 10 000 | |
//! | controller ticks of one run | [`MIN_TICKS`] = 101 … [`MAX_TICKS`] = 2 000 001 | fewer than 101 samples mean nothing; the reference holds 104 B per tick |
//! | controller ticks of `simulate` | [`MIN_TICKS`] … [`MAX_STREAMED_TICKS`] = 100 000 001 | streamed: reference, metrics and CSV tick by tick, no memory per tick; bounded by the RK4 steps (and the CSV by the output cap) |
//! | cost evaluations of a command | [`MAX_EVALUATIONS`] = 10⁸ | about 25 min at 15 µs each |
//! | RK4 steps of a command | [`MAX_RK4_STEPS`] = 10⁸ | about 13 min at 7.5 µs each |
//! | tracking runs of a command (tracking tuning, Pareto fronts, Monte-Carlo studies), counted in paper-sized runs (12 001 ticks of one RK4 step) | [`MAX_TRACKING_RUNS`] = 10⁶ | about 4.7 h of CPU at 17 ms a run (release); `montecarlo` with 10 controllers at [`MAX_MC_RUNS`] |
//! | memory estimate of a command | [`MAX_MEMORY_BYTES`] = 1 GiB | |
//! | bytes a command writes | [`MAX_OUTPUT_BYTES`] = 1 GiB | |
//! | frequency grid of the specs | [`MAX_GRID_POINTS`] = 100 000 | 250 × the paper's 400; every evaluation sweeps it |
//! | Monte-Carlo runs per controller | [`MAX_MC_RUNS`] = 100 000 | about 30 min of CPU at 17 ms a run; every run's metrics are kept |
//! | a configuration file | [`MAX_CONFIG_BYTES`] = 1 MiB | read only from a regular file |
//!
//! A size past its cap, or a command whose [`Estimate`] passes a cap, is bad input (exit 2) with
//! one line naming the parameter as the user wrote it (`--population`, or the file's
//! `optimizer.pso_de.population` with its line), the value and the rule. There is no override
//! flag: every cap is orders of magnitude above the paper's settings, and what lies beyond them
//! either cannot be held in memory or runs for hours.
//!
//! The per-unit costs behind the estimates ([`REFERENCE_BYTES_PER_TICK`], ...) are the sizes of
//! the library's types; the time figures were measured with the debug-profile binary (`delta-pid
//! simulate`: 12 001 ticks in 0.09 s; `delta-pid tune`: 2 550 evaluations in 0.04 s).
//!
//! # How a command declares its caps
//!
//! At the top of its `run`, before it builds anything that grows with the user's numbers:
//!
//! 1. check each size with [`count`] (or [`ticks`] for a simulation), naming the parameter as the
//!    user wrote it ([`Name::flag`] for a flag, [`Name::field`] for a value from the file);
//! 2. add up the command's [`Estimate`] (e.g. [`Estimate::tuning`] per optimizer run, times the
//!    runs, plus [`Estimate::tracking`] per simulation) and call [`Estimate::check`], which names
//!    the parameters that drive the total.
//!
//! Values read from the configuration file are checked by `Config::validate` with the same
//! functions, so `config --check` refuses what a run would refuse.

use std::fmt;

use delta_pid::trajectory::Waypoint;
use delta_pid::trajectory::joint::JointTrajectory;

/// Largest population NP.
pub(crate) const MAX_POPULATION: u64 = 100_000;
/// Largest number of generations (or Nelder–Mead iterations).
pub(crate) const MAX_GENERATIONS: u64 = 1_000_000;
/// Largest number of seeds of the success-rate study.
pub(crate) const MAX_SEEDS: u64 = 100_000;
/// Largest number of RK4 steps per controller period.
pub(crate) const MAX_SUBSTEPS: u64 = 10_000;
/// Fewest controller ticks of a tracking run (below it the RMS of the tables means nothing).
pub(crate) const MIN_TICKS: u64 = 101;
/// Most controller ticks of a tracking run (about 167 kHz over the 12 s of Table III).
pub(crate) const MAX_TICKS: u64 = 2_000_001;
/// Most controller ticks of a streamed run (`simulate`, which holds nothing per tick): the
/// [`MAX_RK4_STEPS`] of one substep per tick.
pub(crate) const MAX_STREAMED_TICKS: u64 = 100_000_001;
/// Most cost evaluations of one command.
pub(crate) const MAX_EVALUATIONS: f64 = 1e8;
/// Most RK4 steps of one command.
pub(crate) const MAX_RK4_STEPS: f64 = 1e8;
/// Most tracking runs of one command, in paper-sized runs ([`PAPER_RUN_RK4_STEPS`] RK4 steps).
pub(crate) const MAX_TRACKING_RUNS: f64 = 1e6;
/// RK4 steps of the paper's tracking run (12 001 ticks of one step at 1 kHz).
pub(crate) const PAPER_RUN_RK4_STEPS: f64 = 12_001.0;
/// Largest memory estimate of one command.
pub(crate) const MAX_MEMORY_BYTES: f64 = 1024.0 * 1024.0 * 1024.0;
/// Most bytes one command writes.
pub(crate) const MAX_OUTPUT_BYTES: f64 = 1024.0 * 1024.0 * 1024.0;
/// Most points of the frequency grid of the specs (`spec.grid`), swept by every cost evaluation.
pub(crate) const MAX_GRID_POINTS: u64 = 100_000;
/// The paper's grid: 10 decades at 40 points (an evaluation's cost is measured there).
pub(crate) const PAPER_GRID_POINTS: f64 = 400.0;
/// Monte-Carlo runs per controller (`montecarlo --runs`, `reproduce --mc-runs`,
/// `robustness.monte_carlo_runs`).
pub(crate) const MAX_MC_RUNS: u64 = 100_000;
/// Largest configuration file.
pub(crate) const MAX_CONFIG_BYTES: u64 = 1024 * 1024;

/// Reference point per tick (time, θd, θ̇d, θ̈d, Xd: 13 f64). Sampling it peaks at twice that (the
/// points are collected, then moved into their shared slice): measured 415 MB peak RSS for
/// `simulate --control-rate 166666` (2 000 001 ticks) when it held its reference; streamed, the
/// same run peaks at 10.1 MB (`/usr/bin/time -v delta-pid simulate --control-rate 166666
/// --json`, debug profile).
pub(crate) const REFERENCE_BYTES_PER_TICK: f64 = 104.0;
/// Time-series row per tick (time and six 3-vectors: 19 f64).
pub(crate) const SERIES_BYTES_PER_TICK: f64 = 152.0;
/// CSV row per tick (measured: 4.3 MB for 12 001 rows; rounded up).
pub(crate) const CSV_BYTES_PER_TICK: f64 = 400.0;
/// SVG bytes per tick of one tracking figure (measured: 0.63 MB for 12 001 ticks; rounded up).
pub(crate) const SVG_BYTES_PER_TICK: f64 = 64.0;
/// One individual of a population algorithm (position, velocity, personal best, trial; generous).
pub(crate) const BYTES_PER_INDIVIDUAL: f64 = 512.0;
/// One row of a convergence history.
pub(crate) const BYTES_PER_GENERATION: f64 = 64.0;
/// Fixed overhead of a command (program, tables, frequency grids).
pub(crate) const BASE_BYTES: f64 = 32.0 * 1024.0 * 1024.0;

/// A parameter as the user wrote it: a flag, or a field of the configuration file with its line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Name(String);

impl Name {
    /// A command-line flag, e.g. `--population`.
    pub(crate) fn flag(flag: &str) -> Self {
        Self(flag.to_owned())
    }

    /// A field of the configuration file, e.g. `optimizer.generations`.
    pub(crate) fn field(field: &str) -> Self {
        Self(field.to_owned())
    }

    /// `flag` if the user gave it, else the file's `field`.
    pub(crate) fn either(given: bool, flag: &str, field: &str) -> Self {
        if given {
            Self::flag(flag)
        } else {
            Self::field(field)
        }
    }

    /// The name as written.
    pub(crate) fn as_str(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// A value past a limit: the parameter, its value and the rule (always bad input, exit 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value}: {rule}")]
pub(crate) struct LimitError {
    /// The parameter as the user wrote it (for a total: the parameters that drive it).
    pub(crate) name: Name,
    /// The value, as given (or the estimated total).
    pub(crate) value: String,
    /// The rule, with the cap.
    pub(crate) rule: String,
}

/// `Err` unless `min ≤ value ≤ max`.
///
/// # Errors
/// [`LimitError`] naming `name`, the value and the range.
pub(crate) fn count(name: Name, value: u64, min: u64, max: u64) -> Result<u64, LimitError> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(LimitError {
            name,
            value: value.to_string(),
            rule: format!("must be in [{min}, {max}] (the limits of delta-pid; see its limits)"),
        })
    }
}

/// The number of controller ticks of a run over `trajectory` at `rate` Hz
/// (`⌊duration·rate⌋ + 1`, as the facade samples it), checked against [`MIN_TICKS`] and [`MAX_TICKS`] without sampling
/// anything.
///
/// # Errors
/// [`LimitError`] naming `name` (the rate as the user wrote it) if the rate is not finite and
/// positive or gives too few or too many ticks.
pub(crate) fn ticks(
    name: Name,
    rate: f64,
    trajectory: &JointTrajectory<Vec<Waypoint>>,
) -> Result<u64, LimitError> {
    let (path, _) = trajectory.clone().into_parts();
    ticks_over(name, rate, path.duration())
}

/// [`ticks`] over `duration` seconds.
///
/// # Errors
/// As [`ticks`].
pub(crate) fn ticks_over(name: Name, rate: f64, duration: f64) -> Result<u64, LimitError> {
    ticks_within(name, rate, duration, MAX_TICKS)
}

/// [`ticks_over`] with `max` ticks at most.
fn ticks_within(name: Name, rate: f64, duration: f64, max: u64) -> Result<u64, LimitError> {
    let fail = |rule: String| LimitError {
        name: name.clone(),
        value: show(rate),
        rule,
    };
    if !(rate.is_finite() && rate > 0.0) {
        return Err(fail("must be finite and > 0 (Hz)".into()));
    }
    let n = (duration * rate + 1e-9).floor() + 1.0;
    let lo = (MIN_TICKS - 1) as f64 / duration;
    let hi = (max - 1) as f64 / duration;
    if n < MIN_TICKS as f64 {
        return Err(fail(format!(
            "gives {n} controller ticks over the {duration} s trajectory, fewer than {MIN_TICKS} \
             (a rate of at least {} Hz)",
            show(lo)
        )));
    }
    if n > max as f64 {
        return Err(fail(format!(
            "gives {} controller ticks over the {duration} s trajectory, more than {max} \
             (a rate of at most {} Hz)",
            show(n),
            show(hi)
        )));
    }
    Ok(n as u64)
}

/// The caps of one **streamed** tracking run (`simulate`: the reference sampled tick by tick,
/// metrics on the fly, CSV rows written as they come; nothing held per tick) of `scenario` at
/// `rate` Hz with `substeps` RK4 steps per tick, writing the CSV with `csv`: the ticks (up to
/// [`MAX_STREAMED_TICKS`]), the substeps, and the run's work and output. Its memory does not
/// grow with the ticks.
///
/// # Errors
/// [`LimitError`] naming the rate or the substeps as the user wrote them.
pub(crate) fn check_simulation(
    scenario: &delta_pid::simulation::Scenario,
    (rate_name, rate): (Name, f64),
    (substeps_name, substeps): (Name, u32),
    csv: bool,
) -> Result<(), LimitError> {
    let (path, _) = scenario.trajectory().clone().into_parts();
    let n = ticks_within(rate_name.clone(), rate, path.duration(), MAX_STREAMED_TICKS)?;
    count(substeps_name.clone(), u64::from(substeps), 1, MAX_SUBSTEPS)?;
    let csv = if csv { CSV_BYTES_PER_TICK } else { 0.0 };
    Estimate::streamed_tracking(n, substeps)
        .writes(n as f64 * csv)
        .driven_by([rate_name, substeps_name])
        .check()
}

/// The points of a frequency grid over [`omega_min`, `omega_max`] at `points_per_decade`,
/// checked against [`MAX_GRID_POINTS`].
///
/// # Errors
/// [`LimitError`] naming `name` (the grid as the user wrote it).
pub(crate) fn grid_points(
    name: Name,
    omega_min: f64,
    omega_max: f64,
    points_per_decade: u32,
) -> Result<u64, LimitError> {
    // log10 of each end (not of the ratio, which overflows for 1e308 / 1e-4).
    let n = (omega_max.log10() - omega_min.log10()) * f64::from(points_per_decade) + 1.0;
    if n.is_finite() && n <= MAX_GRID_POINTS as f64 {
        Ok(n.ceil() as u64)
    } else {
        Err(LimitError {
            name,
            value: format!(
                "[{}, {}] rad/s at {points_per_decade} points per decade",
                show(omega_min),
                show(omega_max)
            ),
            rule: format!(
                "gives {} frequency points, more than {MAX_GRID_POINTS}",
                show(n)
            ),
        })
    }
}

/// RK4 substeps per controller period from an integration step: `round(1/(rate·step))`, at least
/// 1, checked against [`MAX_SUBSTEPS`].
///
/// # Errors
/// [`LimitError`] naming `name` (the step as the user wrote it).
pub(crate) fn substeps_of_step(name: Name, rate: f64, step: f64) -> Result<u32, LimitError> {
    let n = (1.0 / (rate * step)).round().max(1.0);
    if n.is_finite() && n <= MAX_SUBSTEPS as f64 {
        Ok(n as u32)
    } else {
        Err(LimitError {
            name,
            value: show(step),
            rule: format!(
                "gives {n:e} RK4 steps per controller period at {rate} Hz, more than \
                 {MAX_SUBSTEPS}"
            ),
        })
    }
}

/// The work, memory and output of a command, estimated before it runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Estimate {
    /// Cost evaluations.
    pub(crate) evaluations: f64,
    /// RK4 steps of the plant (of one streamed or held run, or a few).
    pub(crate) rk4_steps: f64,
    /// Tracking runs of a study (tracking tuning, Pareto front, Monte Carlo), counted in
    /// paper-sized runs.
    pub(crate) tracking_runs: f64,
    /// Peak memory (bytes).
    pub(crate) memory_bytes: f64,
    /// Bytes written to files or stdout.
    pub(crate) output_bytes: f64,
    /// The parameters that drive the evaluations (for the message), as the user wrote them.
    pub(crate) tuning_by: Vec<Name>,
    /// The parameters that drive the RK4 steps and the output.
    pub(crate) tracking_by: Vec<Name>,
}

impl Estimate {
    /// One optimizer run: `population × (generations + 1)` evaluations (NP 1 for a population-free
    /// algorithm such as Nelder–Mead, whose iterations cost a few evaluations each), the
    /// population and the history in memory.
    pub(crate) fn tuning(population: Option<u64>, generations: u64) -> Self {
        let np = population.unwrap_or(4) as f64;
        let g = generations as f64;
        Self {
            evaluations: np * (g + 1.0),
            memory_bytes: np * BYTES_PER_INDIVIDUAL + g * BYTES_PER_GENERATION,
            ..Self::default()
        }
    }

    /// One tracking run of `ticks` ticks with `substeps` RK4 steps each; with `series` the time
    /// series is held (and, for CSV, written).
    pub(crate) fn tracking(ticks: u64, substeps: u32, series: bool) -> Self {
        let n = ticks as f64;
        Self {
            rk4_steps: n * f64::from(substeps),
            // The reference, plus its copy while it is sampled or the series, whichever is more
            // (measured: 255 MB peak RSS with --csv at 1 000 001 ticks, 415 MB without at 2 000 001).
            memory_bytes: n
                * (REFERENCE_BYTES_PER_TICK
                    + if series {
                        SERIES_BYTES_PER_TICK
                    } else {
                        REFERENCE_BYTES_PER_TICK
                    }),
            ..Self::default()
        }
    }

    /// `runs` tracking runs of `ticks` ticks with `substeps` RK4 steps each, for a study (their
    /// metrics kept, not their series), in paper-sized runs.
    pub(crate) fn study_runs(runs: f64, ticks: u64, substeps: u32) -> Self {
        Self {
            tracking_runs: runs * ticks as f64 * f64::from(substeps) / PAPER_RUN_RK4_STEPS,
            // Each run's metrics and status (generous).
            memory_bytes: runs * 256.0,
            ..Self::default()
        }
    }

    /// One streamed tracking run (see [`check_simulation`]): `ticks × substeps` RK4 steps, no
    /// memory per tick.
    pub(crate) fn streamed_tracking(ticks: u64, substeps: u32) -> Self {
        Self {
            rk4_steps: ticks as f64 * f64::from(substeps),
            ..Self::default()
        }
    }

    /// `self` repeated `times` times (all kept: memory adds up too).
    #[must_use]
    pub(crate) fn times(mut self, times: f64) -> Self {
        self.evaluations *= times;
        self.rk4_steps *= times;
        self.tracking_runs *= times;
        self.memory_bytes *= times;
        self.output_bytes *= times;
        self
    }

    /// `self` plus `other`.
    #[must_use]
    pub(crate) fn plus(mut self, other: Self) -> Self {
        self.evaluations += other.evaluations;
        self.rk4_steps += other.rk4_steps;
        self.tracking_runs += other.tracking_runs;
        self.memory_bytes += other.memory_bytes;
        self.output_bytes += other.output_bytes;
        add_names(&mut self.tuning_by, other.tuning_by);
        add_names(&mut self.tracking_by, other.tracking_by);
        self
    }

    /// Adds `bytes` written.
    #[must_use]
    pub(crate) fn writes(mut self, bytes: f64) -> Self {
        self.output_bytes += bytes;
        self
    }

    /// Names the parameters that drive the totals so far (for the message): the evaluations'
    /// if there are any, the RK4 steps' and output's if there are any.
    #[must_use]
    pub(crate) fn driven_by(mut self, names: impl IntoIterator<Item = Name> + Clone) -> Self {
        if self.evaluations > 0.0 || self.tracking_runs > 0.0 {
            add_names(&mut self.tuning_by, names.clone());
        }
        if self.rk4_steps > 0.0 || self.output_bytes > 0.0 {
            add_names(&mut self.tracking_by, names);
        }
        self
    }

    /// `Err` if a total passes its cap.
    ///
    /// # Errors
    /// [`LimitError`] naming the driving parameters, the total and the cap.
    pub(crate) fn check(&self) -> Result<(), LimitError> {
        let memory = self.memory_bytes + BASE_BYTES;
        let mut both = self.tuning_by.clone();
        add_names(&mut both, self.tracking_by.clone());
        let over = [
            (
                "cost evaluations",
                self.evaluations,
                MAX_EVALUATIONS,
                &self.tuning_by,
            ),
            (
                "RK4 steps",
                self.rk4_steps,
                MAX_RK4_STEPS,
                &self.tracking_by,
            ),
            (
                "paper-sized tracking runs",
                self.tracking_runs,
                MAX_TRACKING_RUNS,
                &self.tuning_by,
            ),
            ("bytes of memory", memory, MAX_MEMORY_BYTES, &both),
            (
                "bytes of output",
                self.output_bytes,
                MAX_OUTPUT_BYTES,
                &self.tracking_by,
            ),
        ]
        .into_iter()
        .find(|(_, v, cap, _)| v.is_nan() || v > cap);
        let Some((what, value, cap, drivers)) = over else {
            return Ok(());
        };
        let names: Vec<&str> = drivers.iter().map(Name::as_str).collect();
        let name = if names.is_empty() {
            "the settings".to_owned()
        } else {
            names.join(" x ")
        };
        Err(LimitError {
            name: Name(name),
            value: format!("{value:.3e} {what}"),
            rule: format!(
                "the command is refused past {cap:.3e} {what} (estimated before it runs)"
            ),
        })
    }
}

fn add_names(to: &mut Vec<Name>, names: impl IntoIterator<Item = Name>) {
    for n in names {
        if !to.contains(&n) {
            to.push(n);
        }
    }
}

/// A number as a user reads it: plain in the usual range, in exponent form otherwise
/// (`1e-320`, not 320 zeros).
pub(crate) fn show(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_name_the_parameter_and_the_range() {
        let e = count(Name::flag("--population"), u64::MAX, 1, MAX_POPULATION).unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("--population = 18446744073709551615: must be in [1, 100000]"));
        assert_eq!(count(Name::flag("--seeds"), 20, 1, MAX_SEEDS).unwrap(), 20);
    }

    #[test]
    fn ticks_are_counted_without_sampling() {
        assert_eq!(
            ticks_over(Name::flag("--control-rate"), 1000.0, 12.0).unwrap(),
            12_001
        );
        for rate in [8e6, 1e-320, 0.001, 0.0, f64::NAN, f64::INFINITY] {
            let e = ticks_over(Name::flag("--control-rate"), rate, 12.0).unwrap_err();
            assert!(e.to_string().starts_with("--control-rate = "), "{e}");
        }
        assert!(ticks_over(Name::flag("--control-rate"), 8.34, 12.0).is_ok());
    }

    #[test]
    fn estimates_refuse_past_a_cap_and_name_the_drivers() {
        let ok = Estimate::tuning(Some(50), 50);
        assert!(ok.check().is_ok());
        let e = Estimate::tuning(Some(100_000), 1_000_000)
            .driven_by([Name::flag("--population"), Name::flag("--generations")])
            .check()
            .unwrap_err();
        assert!(
            e.to_string().starts_with("--population x --generations = "),
            "{e}"
        );
        let paper = Estimate::tracking(12_001, 1, true).times(6.0);
        assert!(paper.check().is_ok());
        assert!(Estimate::tracking(MAX_TICKS, 1000, false).check().is_err());
        let nan = Estimate {
            memory_bytes: f64::NAN,
            ..Estimate::default()
        };
        assert!(
            nan.check().is_err(),
            "a NaN estimate is refused, not waved through"
        );
    }
}
