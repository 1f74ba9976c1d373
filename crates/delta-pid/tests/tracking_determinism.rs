//! Same seed, same bits, serial and parallel (issue 9): a tuning run of the tracking objective
//! and an NSGA-II run of the Pareto problem, each through `swarm_opt::Parallel` and without.
//! With `--features rayon` the batches really run on rayon's pool
//! (`cargo test -p delta-pid --features rayon --test tracking_determinism`); without it
//! `Parallel` is the serial path and the test checks that two runs repeat their bits.

use delta_pid::freqspec::LoopSpec;
use delta_pid::swarm_opt::{AnyAlgorithm, MultiRunner, Nsga2, Parallel, PsoDe, Runner};
use delta_pid::tuning::{
    Aggregate, Eq23Pid, GainBounds, SearchScale, Tracking, TrackingPareto, TrackingScenario,
    TuningProblem,
};

fn objective() -> Tracking {
    Tracking::new(
        LoopSpec::paper(),
        &[
            TrackingScenario::Nominal,
            TrackingScenario::Load { kg: 0.3 },
        ],
        Aggregate::Worst,
    )
    .expect("two scenarios")
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn a_tracking_tune_is_bit_identical_serial_and_parallel() {
    let problem = TuningProblem::with(
        Eq23Pid::new(GainBounds::paper(), SearchScale::Logarithmic),
        objective(),
    );
    let algorithm = AnyAlgorithm::from(PsoDe::TABLE_II)
        .with_population(10)
        .expect("NP 10");
    let serial = Runner::new(&problem, algorithm)
        .seed(11)
        .max_generations(4)
        .run()
        .expect("runs");
    let parallel = Runner::new(Parallel(&problem), algorithm)
        .seed(11)
        .max_generations(4)
        .run()
        .expect("runs");
    assert_eq!(bits(&serial.x), bits(&parallel.x));
    assert_eq!(serial.objective.to_bits(), parallel.objective.to_bits());
    assert_eq!(serial.evaluations, parallel.evaluations);
    assert_eq!(serial.history, parallel.history);
}

#[test]
fn a_pareto_run_is_bit_identical_serial_and_parallel() {
    let problem = TrackingPareto::new(
        Eq23Pid::new(GainBounds::paper(), SearchScale::Logarithmic),
        objective(),
    );
    let nsga2 = Nsga2::default().with_population(12).expect("population 12");
    let serial = MultiRunner::new(&problem, nsga2)
        .seed(3)
        .max_generations(3)
        .run()
        .expect("runs");
    let parallel = MultiRunner::new(Parallel(&problem), nsga2)
        .seed(3)
        .max_generations(3)
        .run()
        .expect("runs");
    assert_eq!(serial.front.len(), parallel.front.len());
    for (a, b) in serial.front.iter().zip(&parallel.front) {
        assert_eq!(bits(&a.x), bits(&b.x));
        assert_eq!(bits(&a.objectives), bits(&b.objectives));
    }
    assert_eq!(serial.history, parallel.history);
}
