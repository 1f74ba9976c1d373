//! Fixtures shared by the any-plant tuning tests (`plant_tuning.rs`,
//! `plant_tuning_no_allocation.rs`).

use delta_pid::tuning::PlantSpec;

/// Every spec of the menu once, loose enough that good PIDs on the test plants meet them.
pub(crate) const ALL_SPECS: [PlantSpec; 8] = [
    PlantSpec::PhaseMargin { min_deg: 45.0 },
    PlantSpec::GainMargin { min_db: 6.0 },
    PlantSpec::Crossover {
        low: 0.1,
        high: 10.0,
    },
    PlantSpec::PeakSensitivity { max: 1.7 },
    PlantSpec::PeakComplementary { max: 1.3 },
    PlantSpec::NoiseAttenuation {
        omega_t: 20.0,
        max_db: -20.0,
    },
    PlantSpec::DisturbanceRejection {
        omega_s: 0.05,
        max_db: -20.0,
    },
    PlantSpec::FlatPhase {
        decades: 0.25,
        max_deviation_deg: 20.0,
    },
];
