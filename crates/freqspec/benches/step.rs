//! Benchmark: the reference and load-disturbance step responses (with metrics) of a PID on the
//! third-order plant 1/(s + 1)³, and the same with a 0.5 s delay as Padé(6).
#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use criterion::{Criterion, criterion_group, criterion_main};
use freqspec::{StepOptions, TransferFunction, load_disturbance_step, reference_step};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // MATLAB's pidtune example plant; Kp = 2, Ki = 1, Kd = 1, Tf = 0.05.
    let plant = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let pid = TransferFunction::new(&[1.0, 2.0, 1.0], &[0.05, 1.0, 0.0]).unwrap();
    let delayed = plant.with_pade_delay(0.5, 6).unwrap();
    let opts = StepOptions::new();
    let mut g = c.benchmark_group("step_response");
    g.bench_function("reference_3rd_order_pid", |b| {
        b.iter(|| {
            reference_step(black_box(&pid), black_box(&plant), &opts)
                .unwrap()
                .metrics()
                .unwrap()
        })
    });
    g.bench_function("load_disturbance_3rd_order_pid", |b| {
        b.iter(|| {
            load_disturbance_step(black_box(&pid), black_box(&plant), &opts)
                .unwrap()
                .metrics()
                .unwrap()
        })
    });
    g.bench_function("reference_3rd_order_pid_delay_pade6", |b| {
        b.iter(|| {
            reference_step(black_box(&pid), black_box(&delayed), &opts)
                .unwrap()
                .metrics()
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
