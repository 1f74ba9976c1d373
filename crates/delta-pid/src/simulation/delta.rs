//! The Delta robot as a plant of the generic simulator (`robot-sim`): the lean RK4 path of
//! eqs. 14–17, the platform position `X = FK(θ)` as the task space, and the sharing of one
//! kinematic evaluation between plant and controller model.

use std::cell::Cell;

use delta_dynamics::{DeltaDynamics, DynamicsError, DynamicsModel, DynamicsTerms};
use delta_kinematics::{DeltaGeometry, KinematicState};
use nalgebra::Vector3;
use robot_sim::{Plant, PlantEvaluation, TaskMap};

/// The Delta robot's dynamics as a [`Plant`]: one FK + J + J̇ evaluation per controller tick gives
/// the platform position and the terms of eqs. 15–17; the RK4 stages use the lean path of
/// [`DeltaDynamics::mass_and_bias`] (no J⁻¹, no matrices J̇ and C).
///
/// ```
/// use delta_pid::dynamics::DeltaDynamics;
/// use delta_pid::nalgebra::Vector3;
/// use delta_pid::simulation::{DeltaPlant, Plant};
/// let plant = DeltaPlant(DeltaDynamics::paper());
/// let theta = DeltaDynamics::paper().geometry().inverse(&Vector3::new(0.0, 0.0, -0.508))?;
/// let here = plant.evaluate(&theta, &Vector3::zeros())?;
/// assert!((here.position - Vector3::new(0.0, 0.0, -0.508)).norm() < 1e-12);
/// // At rest without torque the platform falls: gravity accelerates every joint.
/// let a = plant.acceleration(&theta, &Vector3::zeros(), &Vector3::zeros())?;
/// assert!(a.iter().all(|x| x.abs() > 1.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaPlant(pub DeltaDynamics);

impl DeltaPlant {
    /// The evaluation and the kinematic state it came from.
    #[inline]
    fn evaluate_with_state(
        &self,
        theta: &Vector3<f64>,
        dtheta: &Vector3<f64>,
    ) -> Result<(PlantEvaluation<3, 3>, KinematicState), DynamicsError> {
        let state = self.0.geometry().state(theta, dtheta)?;
        let terms = self.0.terms_from_state(&state);
        Ok((
            PlantEvaluation {
                position: state.position,
                terms,
            },
            state,
        ))
    }
}

impl Plant<3, 3> for DeltaPlant {
    #[inline]
    fn evaluate(
        &self,
        theta: &Vector3<f64>,
        dtheta: &Vector3<f64>,
    ) -> Result<PlantEvaluation<3, 3>, DynamicsError> {
        Ok(self.evaluate_with_state(theta, dtheta)?.0)
    }

    #[inline]
    fn acceleration(
        &self,
        theta: &Vector3<f64>,
        dtheta: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        // The lean path of `forward_dynamics` (FK, J, J̇θ̇ and M, Cθ̇ + N; no J⁻¹, no matrices J̇
        // and C): it refuses exactly the states `evaluate` refuses (no FK solution, parallel
        // singularity, non-finite), with the same errors. A non-finite `tau` gives a non-finite
        // acceleration, which `acceleration` rejects.
        self.0.mass_and_bias(theta, dtheta)?.acceleration(tau)
    }
}

/// The Delta robot's task space: the platform centre `X = FK(θ)` (eqs. 7–13), for a
/// [`ModelPlant`](robot_sim::ModelPlant) whose dynamics are some other `DynamicsModel<3>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformPosition(pub DeltaGeometry);

impl TaskMap<3, 3> for PlatformPosition {
    #[inline]
    fn position(&self, theta: &Vector3<f64>) -> Result<Vector3<f64>, DynamicsError> {
        Ok(self.0.forward(theta)?)
    }
}

/// The kinematic state the plant evaluated at the true `(θ, θ̇)` of the current tick.
pub(crate) type SharedState = Cell<Option<KinematicState>>;

/// A [`DeltaPlant`] that hands each tick's kinematic state to a [`SharedKinematics`] model.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SharingPlant<'c> {
    pub(crate) plant: DeltaPlant,
    pub(crate) shared: &'c SharedState,
    /// Whether to hand the state on (the model's geometry is the plant's).
    pub(crate) share: bool,
}

impl Plant<3, 3> for SharingPlant<'_> {
    #[inline]
    fn evaluate(
        &self,
        theta: &Vector3<f64>,
        dtheta: &Vector3<f64>,
    ) -> Result<PlantEvaluation<3, 3>, DynamicsError> {
        let (evaluation, state) = self.plant.evaluate_with_state(theta, dtheta)?;
        if self.share {
            self.shared.set(Some(state));
        }
        Ok(evaluation)
    }

    #[inline]
    fn acceleration(
        &self,
        theta: &Vector3<f64>,
        dtheta: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        self.plant.acceleration(theta, dtheta, tau)
    }
}

/// The controller's Delta model, reusing the plant's kinematic state (FK, J, J̇) when the
/// controller evaluates it at exactly the plant's true `(θ, θ̇)` — i.e. without measurement noise.
/// Plant and controller share the geometry, so the kinematics are the same; only the masses may
/// differ. The result is bit-identical to evaluating [`DeltaDynamics`] afresh.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SharedKinematics<'c> {
    pub(crate) dynamics: DeltaDynamics,
    pub(crate) shared: &'c SharedState,
}

fn same_bits(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}

impl DynamicsModel<3> for SharedKinematics<'_> {
    fn terms(
        &self,
        q: &Vector3<f64>,
        dq: &Vector3<f64>,
    ) -> Result<DynamicsTerms<3>, DynamicsError> {
        if let Some(state) = self.shared.get() {
            if same_bits(&state.theta, q) && same_bits(&state.dtheta, dq) {
                return Ok(self.dynamics.terms_from_state(&state));
            }
        }
        self.dynamics.terms(q, dq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_kinematics_gives_the_models_own_terms() {
        let heavy = delta_dynamics::DeltaParameters::paper()
            .with_load_mass(0.4)
            .unwrap();
        let shared = SharedState::new(None);
        let plant = SharingPlant {
            plant: DeltaPlant(DeltaDynamics::new(DeltaGeometry::paper(), heavy)),
            shared: &shared,
            share: true,
        };
        let model = DeltaDynamics::paper();
        let cached = SharedKinematics {
            dynamics: model,
            shared: &shared,
        };
        let (q, dq) = (Vector3::new(0.3, 0.5, 0.2), Vector3::new(1.0, -2.0, 0.5));
        let here = plant.evaluate(&q, &dq).unwrap();
        assert!(shared.get().is_some());
        // Hit: the model's masses on the plant's kinematics, bit for bit as evaluated afresh.
        assert_eq!(
            cached.terms(&q, &dq).unwrap(),
            model.terms(&q, &dq).unwrap()
        );
        assert_ne!(cached.terms(&q, &dq).unwrap(), here.terms);
        assert_eq!(here.terms, plant.plant.0.terms(&q, &dq).unwrap());
        // Miss: another state is evaluated afresh.
        let q2 = q + Vector3::new(1e-9, 0.0, 0.0);
        assert_eq!(
            cached.terms(&q2, &dq).unwrap(),
            model.terms(&q2, &dq).unwrap()
        );
        shared.set(None);
        assert_eq!(
            cached.terms(&q, &dq).unwrap(),
            model.terms(&q, &dq).unwrap()
        );
        // The lean acceleration path agrees with the full terms.
        let tau = Vector3::new(0.5, -1.0, 2.0);
        let lean = plant.acceleration(&q, &dq, &tau).unwrap();
        let full = here.terms.acceleration(&dq, &tau).unwrap();
        assert!((lean - full).amax() < 1e-9 * full.amax());
    }

    #[test]
    fn platform_position_is_forward_kinematics() {
        let g = DeltaGeometry::paper();
        let theta = g.inverse(&Vector3::new(0.05, -0.02, -0.55)).unwrap();
        let x = PlatformPosition(g).position(&theta).unwrap();
        assert!((x - Vector3::new(0.05, -0.02, -0.55)).norm() < 1e-12);
        assert!(
            PlatformPosition(g)
                .position(&Vector3::new(f64::NAN, 0.0, 0.0))
                .is_err()
        );
    }
}
