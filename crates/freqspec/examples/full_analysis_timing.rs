//! Repeats one analysis N times, for CPU-time measurement on a shared machine
//! (`perf stat -e task-clock`; criterion measures wall-clock time, which the load inflates):
//!
//! ```text
//! cargo build --release -p freqspec --example full_analysis_timing
//! perf stat -e task-clock target/release/examples/full_analysis_timing all_margins 5000
//! perf stat -e task-clock target/release/examples/full_analysis_timing general 5000
//! perf stat -e task-clock target/release/examples/full_analysis_timing fast 500000
//! valgrind --tool=callgrind target/release/examples/full_analysis_timing step_ref 10
//! ```
//!
//! `all_margins`: the full analysis of a PID on 1/(s + 1)³ e^{−0.5 s} over the default grid;
//! `workspace`: the same into one reused [`freqspec::MarginWorkspace`]; `general`: the general path of Eq. 32 (`LoopSpec::evaluate`); `fast`: the Eq. 29 fast path;
//! `step_ref`, `step_load`, `step_pade6`: the step benchmark's responses with metrics (a PID
//! (s² + 2s + 1)/(0.05 s² + s) on 1/(s + 1)³, reference and load step, and the reference step
//! with the 0.5 s delay as Padé(6)). Subtract a run with N = 0 (the set-up) for per-call counts.

use freqspec::{
    DoubleIntegrator, FrequencyGrid, LoopSpec, MarginOptions, MarginWorkspace, ParallelPid,
    PidLoop, Series, StandardPid, StepOptions, TransferFunction, all_margins,
    load_disturbance_step, reference_step,
};
use std::hint::black_box;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (what, n) = match args.as_slice() {
        [_, w, n] => (w.as_str(), n.parse::<usize>()?),
        _ => {
            return Err(
                "usage: full_analysis_timing all_margins|workspace|general|fast|step_ref|step_load|step_pade6 N"
                    .into(),
            );
        }
    };
    let plant = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0])?.with_delay(0.5)?;
    let delayed = Series::new(ParallelPid::new(1.2, 0.45, 0.6, 0.06)?, plant);
    let (grid, opts, spec) = (
        FrequencyGrid::default(),
        MarginOptions::default(),
        LoopSpec::paper(),
    );
    let pid = StandardPid::with_eq23_filter(1853.4, 1073.7, 0.0413)?;
    let fast = PidLoop::from_standard(&pid)?;
    let general = Series::new(pid, DoubleIntegrator);
    let third = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0])?;
    let step_pid = TransferFunction::new(&[1.0, 2.0, 1.0], &[0.05, 1.0, 0.0])?;
    let pade6 = third.with_pade_delay(0.5, 6)?;
    let step = StepOptions::new();
    let mut ws = MarginWorkspace::new();
    let start = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += match what {
            "all_margins" => all_margins(black_box(&delayed), &grid, opts)?.ms.magnitude,
            "workspace" => ws.analyze(black_box(&delayed), &grid, opts)?.ms.magnitude,
            "general" => spec.evaluate(black_box(&general))?.cost,
            "fast" => spec.evaluate_pid_loop(black_box(&fast))?.cost,
            "step_ref" => {
                reference_step(black_box(&step_pid), &third, &step)?
                    .metrics()?
                    .iae
            }
            "step_load" => {
                load_disturbance_step(black_box(&step_pid), &third, &step)?
                    .metrics()?
                    .iae
            }
            "step_pade6" => {
                reference_step(black_box(&step_pid), &pade6, &step)?
                    .metrics()?
                    .iae
            }
            _ => return Err(format!("unknown analysis {what}").into()),
        };
    }
    let per = start.elapsed().as_secs_f64() * 1e6 / n as f64;
    println!("{what}: {per:.3} us per call (wall clock), checksum {acc}");
    Ok(())
}
