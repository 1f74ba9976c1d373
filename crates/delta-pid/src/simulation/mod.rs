//! Closed-loop trajectory-tracking simulation of the Delta robot (paper sections 3.1 and 4.2,
//! Tables III, IV and VI): the paper's choices on top of the generic simulator of `robot-sim`.
//!
//! The engine (RK4 plant, zero-order-hold loop, inputs, metrics, time series) is
//! [`robot_sim`], generic over the plant and the control law; this module supplies the Delta
//! robot to it ([`DeltaPlant`], [`PlatformPosition`], the Table III reference via
//! [`sample_reference`]) and the paper's set-ups ([`Scenario`], [`Controller`], the Table VI
//! inputs, [`published_rms`]). The generic types appear here at the Delta robot's sizes (3 joints,
//! a 3-D task space) under their own names.
//!
//! # The loop
//! * **Plant**: the rigid-body model `M(θ)θ̈ + C(θ, θ̇)θ̇ + N(θ) = τ + τd` (eqs. 14–17), a
//!   [`DeltaPlant`] ([`DeltaDynamics`] with its own [`DeltaParameters`] — which may differ from
//!   the controller's: mass mismatch), or any [`DynamicsModel<3>`](crate::dynamics::DynamicsModel)
//!   through [`ModelPlant`]. Integrated with classic RK4, [`Timing::substeps`] steps per
//!   controller period (default one 1 ms step).
//! * **Controller**: the computed-torque law `τ = M̂(θ)u + Ĉ(θ, θ̇)θ̇ + N̂(θ)` (eq. 18) with the
//!   controller's own model, which makes each joint the double integrator `θ̈ = u` of eqs. 19–20
//!   when the model is exact; `u = [θ̈d] + C(s)e`, `e = θd − θ` (eq. 21) with the filtered PID of
//!   eq. 22 per joint, Tustin-discretised at the controller rate (default 1 kHz), torque held
//!   (zero-order hold) until the next tick. The feed-forward `θ̈d` is **off** in the
//!   reproduction (PAPER-NOTES point 10: with it and an exact model the error vanishes) and can
//!   be switched on ([`FeedForward`]). Gains: [`Controller`] — eq. 32 in standard form with
//!   `Tf = 0.00413` (PAPER-NOTES point 8), ref. \[2\] in parallel form (point 9), or any; or any
//!   other per-joint [`JointLaw`](crate::control::JointLaw) ([`Scenario::run_with`]), or a
//!   complete [`ControlLaw`] of your own ([`Scenario::run_control`]).
//! * **Reference**: Table III, straight segments with the modified-trapezoid law, joint space by
//!   IK, `θ̇d = J⁻¹Ẋd`, `θ̈d = J⁻¹(Ẍd − J̇θ̇d)` (PAPER-NOTES point 16), from the `traj-plan` crate.
//! * **Inputs** ([`MeasurementNoise`], [`TorqueDisturbance`]): Table VI's i.i.d. uniform ±0.1°
//!   noise per measured angle, held one controller period, seeded ChaCha8 ([`table_vi_noise`]),
//!   and `0.5 sin(10t), 0.5 sin(15t), 0.5 sin(20t)` N·m on joints 1–3 for `4 s ≤ t ≤ 8 s`
//!   ([`table_vi_disturbance`]; PAPER-NOTES point 18). The controller sees the noisy angles and
//!   the true rates.
//! * **Start and metrics** (PAPER-NOTES point 17): at rest at IK(waypoint 1), zero controller
//!   states; RMS and maximum of `Xd − FK(θ)` (mm) and `θd − θ` (true angle, degrees) over the
//!   12 001 controller ticks of [0, 12] s ([`TrackingMetrics`]); optionally the time series
//!   (t, θd, θ, e, τ, Xd, X) as [`TimeSeries`], CSV-exportable ([`TimeSeries::write_csv`] into a
//!   writer; columns [`CSV_HEADER`]).
//!
//! * **Plant effects** (not in the paper; all off by default, and off they change no bit):
//!   joint friction ([`Scenario::with_friction`]), encoder quantisation
//!   ([`Scenario::with_encoder`]), a torque rate limit ([`Scenario::with_torque_rate_limit`]), one
//!   period of computation delay ([`Scenario::with_computation_delay`]), gear backlash with the
//!   motor side measured ([`Scenario::with_backlash`], [`GearedJoint`]), a plant geometry with
//!   manufacturing errors ([`Scenario::with_plant_geometry`]); a geometry with joint
//!   limits stops the run when a joint leaves them. Models and equations: `robot-sim`'s README.
//!
//! A diverging run, or one that reaches a state without forward kinematics, is an
//! [`Error::Simulation`](crate::Error::Simulation) naming the simulated time
//! ([`SimError::Diverged`], [`SimError::InvalidState`]), never NaN metrics.
//!
//! # Scenarios
//! [`Scenario::nominal`] (Table IV), [`Scenario::robustness`] (Table VI: noise and disturbance,
//! nominal plant masses as PAPER-NOTES point 18 says) and [`Scenario::mass_mismatch`] (a labelled
//! study with the Table VI inputs and the user's plant masses). The paper's printed rows are
//! [`published_rms`]; how ours compare is in `docs/tracking.md` (PAPER-NOTES point 19).
//!
//! # Example
//! ```
//! use delta_pid::simulation::{Controller, Scenario};
//! let run = Scenario::robustness().with_series(true).run(&Controller::RobustPid)?;
//! let m = run.metrics;
//! assert_eq!(m.samples, 12_001);
//! // Sub-millimetre RMS tracking in every axis under noise and disturbance.
//! assert!(m.rms_position_mm.iter().all(|&e| e > 0.0 && e < 1.0));
//! let series = run.series.expect("recorded");
//! assert_eq!(series.len(), 12_001);
//! assert!((series.rows()[12_000].time - 12.0).abs() < 1e-12);
//! # Ok::<(), delta_pid::Error>(())
//! ```
//!
//! [`DeltaDynamics`]: crate::dynamics::DeltaDynamics
//! [`DeltaParameters`]: crate::dynamics::DeltaParameters
//! [`FeedForward`]: crate::control::FeedForward

mod controller;
mod delta;
mod inputs;
mod joint_controller;
mod reference;
mod scenario;

pub use controller::Controller;
pub use delta::{DeltaPlant, PlatformPosition};
pub use inputs::{
    DEFAULT_NOISE_SEED, TABLE_VI_NOISE_AMPLITUDE, table_vi_disturbance, table_vi_noise,
};
pub use joint_controller::{JointController, PlainAdrc};
pub use reference::{StreamedReference, sample_reference};
pub use robot_sim::{
    BacklashDrive, ControlLaw, DIVERGENCE_ANGLE, DIVERGENCE_RATE, DigitalLaw, EncoderQuantisation,
    FnDisturbance, FnNoise, FrictionPlant, GearBacklash, JointFriction, LoopEffects,
    MeasurementNoise, ModelPlant, NoDisturbance, NoNoise, Plant, ReferenceSource, SeriesSink,
    SimError, Simulation, StribeckFriction, TaskMap, Timing, TorqueDisturbance, TorqueRateLimit,
};
pub use scenario::{
    GearedJoint, PublishedRms, Scenario, ScenarioKind, TABLE_IV_ANGEL_VIOLA, TABLE_IV_ROBUST_PID,
    TABLE_VI_ANGEL_VIOLA, TABLE_VI_ROBUST_PID, published_rms,
};

/// [`robot_sim::TrackingMetrics`] of the Delta robot: per axis x, y, z (mm) and per joint (deg).
pub type TrackingMetrics = robot_sim::TrackingMetrics<3, 3>;
/// [`robot_sim::SimulationResult`] of the Delta robot.
pub type SimulationResult = robot_sim::SimulationResult<3, 3>;
/// [`robot_sim::TimeSeries`] of the Delta robot.
pub type TimeSeries = robot_sim::TimeSeries<3, 3>;
/// [`robot_sim::SeriesRow`] of the Delta robot: θ in rad, X in m.
pub type SeriesRow = robot_sim::SeriesRow<3, 3>;
/// [`robot_sim::ReferenceTrack`] of the Delta robot (see [`sample_reference`]).
pub type ReferenceTrack = robot_sim::ReferenceTrack<3, 3>;
/// [`robot_sim::ReferencePoint`] of the Delta robot.
pub type ReferencePoint = robot_sim::ReferencePoint<3, 3>;
/// [`robot_sim::PlantEvaluation`] of the Delta robot.
pub type PlantEvaluation = robot_sim::PlantEvaluation<3, 3>;
/// [`robot_sim::UniformNoise`] on the three joint angles.
pub type UniformNoise<R = rand_chacha::ChaCha8Rng> = robot_sim::UniformNoise<3, R>;
/// [`robot_sim::SinusoidalDisturbance`] on the three joints.
pub type SinusoidalDisturbance = robot_sim::SinusoidalDisturbance<3>;

/// The CSV header of the Delta robot's [`TimeSeries::write_csv`], names with units: time, θd, θ,
/// e = θd − θ (rad), τ (N·m), Xd, X (m).
pub const CSV_HEADER: &str = "t_s,theta_d1_rad,theta_d2_rad,theta_d3_rad,theta1_rad,theta2_rad,theta3_rad,\
e1_rad,e2_rad,e3_rad,tau1_Nm,tau2_Nm,tau3_Nm,xd_m,yd_m,zd_m,x_m,y_m,z_m";

#[cfg(test)]
mod tests {
    #[test]
    fn csv_header_is_the_generic_one() {
        assert_eq!(super::TimeSeries::csv_header(), super::CSV_HEADER);
    }
}
