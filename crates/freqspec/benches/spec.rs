//! Benchmarks: one spec evaluation (fast and general paths) and the individual analyses.
#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use criterion::{Criterion, criterion_group, criterion_main};
use freqspec::{DoubleIntegrator, FrequencyGrid, LoopSpec, PidLoop, Series, StandardPid};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let spec = LoopSpec::paper();
    let pid = StandardPid::with_eq23_filter(1853.4, 1073.7, 0.0413).unwrap();
    let fast = PidLoop::from_standard(&pid).unwrap();
    let general = Series::new(pid, DoubleIntegrator);
    let grid = FrequencyGrid::default();

    let mut g = c.benchmark_group("spec_evaluation");
    g.bench_function("fast_pid_loop_from_gains", |b| {
        b.iter(|| {
            let l = PidLoop::from_standard_eq23(
                black_box(1853.4),
                black_box(1073.7),
                black_box(0.0413),
            )
            .unwrap();
            spec.evaluate_pid_loop(&l).unwrap()
        })
    });
    g.bench_function("fast_pid_loop_prebuilt", |b| {
        b.iter(|| spec.evaluate_pid_loop(black_box(&fast)).unwrap())
    });
    g.bench_function("fast_pid_loop_random_box", |b| {
        // A fixed set of gains spread over the default search box (PAPER-NOTES point 13).
        let gains: Vec<(f64, f64, f64)> = (0..64)
            .map(|i| {
                let t = f64::from(i) / 64.0;
                (
                    10f64.powf(3.699 * ((t * 7.3).fract())),
                    10f64.powf(-2.0 + 5.699 * ((t * 3.1).fract())),
                    10f64.powf(-3.0 * ((t * 5.7).fract())),
                )
            })
            .collect();
        let mut k = 0;
        b.iter(|| {
            let (kp, ti, td) = gains[k % gains.len()];
            k += 1;
            let l =
                PidLoop::from_standard_eq23(black_box(kp), black_box(ti), black_box(td)).unwrap();
            spec.evaluate_pid_loop(&l).unwrap()
        })
    });
    g.bench_function("general_series", |b| {
        b.iter(|| spec.evaluate(black_box(&general)).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("fast_analyses");
    g.bench_function("gain_crossovers", |b| {
        b.iter(|| black_box(&fast).gain_crossovers())
    });
    g.bench_function("sup_t", |b| {
        b.iter(|| {
            black_box(&fast)
                .sup_complementary_sensitivity(350.0)
                .unwrap()
        })
    });
    g.bench_function("sup_s", |b| {
        b.iter(|| black_box(&fast).sup_sensitivity(10.0).unwrap())
    });
    g.bench_function("flat_phase_cost", |b| {
        b.iter(|| {
            black_box(&fast)
                .flat_phase_cost(&spec, 76.548_738_537)
                .unwrap()
        })
    });
    g.finish();

    let mut g = c.benchmark_group("general_analyses");
    g.bench_function("gain_crossovers", |b| {
        b.iter(|| grid.gain_crossovers(black_box(&general)).unwrap())
    });
    g.bench_function("sup_t", |b| {
        b.iter(|| {
            grid.sup_complementary_sensitivity(black_box(&general), 350.0)
                .unwrap()
        })
    });
    g.bench_function("sup_s", |b| {
        b.iter(|| grid.sup_sensitivity(black_box(&general), 10.0).unwrap())
    });
    g.bench_function("flat_phase_cost", |b| {
        b.iter(|| {
            freqspec::analysis::flat_phase_cost(black_box(&general), 57.4, 102.1, -2.356).unwrap()
        })
    });
    g.finish();

    // Issue 11: the full analysis (all margins, Ms, Mt, disk margin, Nyquist stability) of a PID
    // on a 3rd-order plant with a dead time, 1/(s + 1)³ e^{−0.5 s}.
    let plant = freqspec::TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0])
        .unwrap()
        .with_delay(0.5)
        .unwrap();
    let pid = freqspec::ParallelPid::new(1.2, 0.45, 0.6, 0.06).unwrap();
    let delayed = Series::new(pid, plant);
    let narrow = FrequencyGrid::new(1e-3, 1e3, 40).unwrap();
    let opts = freqspec::MarginOptions::default();
    let mut g = c.benchmark_group("delayed_loop");
    g.bench_function("all_margins_default_grid", |b| {
        b.iter(|| freqspec::all_margins(black_box(&delayed), &grid, opts).unwrap())
    });
    let mut ws = freqspec::MarginWorkspace::new();
    g.bench_function("workspace_default_grid", |b| {
        b.iter(|| {
            ws.analyze(black_box(&delayed), &grid, opts)
                .unwrap()
                .stability
        })
    });
    g.bench_function("all_margins_1e-3_1e3", |b| {
        b.iter(|| freqspec::all_margins(black_box(&delayed), &narrow, opts).unwrap())
    });
    g.bench_function("nyquist_default_grid", |b| {
        b.iter(|| freqspec::nyquist(black_box(&delayed), &grid).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
