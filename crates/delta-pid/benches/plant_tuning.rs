//! Benchmarks: one evaluation of the any-plant tuning problem (issue 11) for the FOPDT plant
//! e^{−0.5 s}/(s + 1) and the rational 1/(s + 1)³, PI at SIMC's gains, with the flat-phase
//! objective (frequency domain only) and with the load-step IAE (freqspec's step code, Padé(8)).
#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use criterion::{Criterion, criterion_group, criterion_main};
use delta_pid::freqspec::{FrequencyGrid, TransferFunction};
use delta_pid::swarm_opt::Problem;
use delta_pid::tuning::{
    FilterRule, PidBox, PidForm, PlantObjective, PlantSpec, TuningPlant, plant_problem,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let grid = FrequencyGrid::new(1e-3, 1e3, 40).unwrap();
    let specs = [
        PlantSpec::PhaseMargin { min_deg: 45.0 },
        PlantSpec::GainMargin { min_db: 6.0 },
        PlantSpec::PeakSensitivity { max: 1.6 },
    ];
    let mut group = c.benchmark_group("plant_evaluation");
    for (name, den, delay, x) in [
        ("fopdt", &[1.0, 1.0][..], 0.5, [0.0, 0.0]),
        (
            "third_order",
            &[1.0, 3.0, 3.0, 1.0][..],
            0.0,
            [0.5f64.ln(), 1.5f64.ln()],
        ),
    ] {
        for (objective, label) in [
            (PlantObjective::FlatPhase, "flat_phase_pm_gm_ms"),
            (PlantObjective::LoadIae, "load_iae_pm_gm_ms"),
        ] {
            let plant =
                TuningPlant::new(TransferFunction::new(&[1.0], den).unwrap(), delay).unwrap();
            let p = plant_problem(
                plant,
                PidForm::Pi,
                PidBox::around(1.0, 1.0),
                FilterRule::Eq23,
                &specs,
                objective,
                grid,
            )
            .unwrap();
            let mut g = [0.0; 4];
            group.bench_function(format!("{name}/{label}"), |b| {
                b.iter(|| p.evaluate(black_box(&x), &mut g))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
