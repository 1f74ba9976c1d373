//! The computed-torque law of the paper's eq. 18 around a per-joint law (eqs. 21–22).
//!
//! ```text
//! τ = M̂(θ) u + Ĉ(θ, θ̇) θ̇ + N̂(θ),        u = [θ̈d] + C(s) e,   e = θd − θ,
//! ```
//!
//! where `M̂, Ĉ, N̂` come from the controller's own model `M: DynamicsModel<N>`, which may differ
//! from the plant, and the outer law is any [`JointLaw`] `L` — in the paper `C(s)` is a
//! [`DiscretePid`](crate::DiscretePid) per joint ([`JointPids`](crate::JointPids)). With an exact
//! model the plant seen by each loop is the double integrator `θ̈ = u` (eqs. 19–20).
//!
//! **Feed-forward** (PAPER-NOTES point 10). Eq. 21 includes `θ̈d` in `u`. With an exact model and
//! that feed-forward the tracking error is identically zero, so the paper's Tables IV and VI
//! cannot come from it: they correspond to `u = C(s) e`. [`FeedForward::None`] is therefore the
//! default and the paper-reproduction configuration; [`FeedForward::DesiredAcceleration`] gives
//! eq. 21 as printed.
//!
//! **Saturation.** An optional [`TorqueLimit`] clamps each joint's torque to `|τi| ≤ τmax,i`.
//! The PIDs output accelerations, so the limit lives here, at the torque level, not in the PIDs.
//! When a torque is clamped, the acceleration actually realised by the model is
//! `u' = u + M̂⁻¹(τ_sat − τ)` (`M̂` is factorised by Cholesky only then), and each joint's PID is
//! told its realised share `c' = c + (u' − u)` (the law's [`JointLaw::commit`]) so that its
//! [`AntiWindup`](crate::AntiWindup) acts on the true excess. A PID may in addition carry its own
//! [`OutputLimit`](crate::OutputLimit) on `c` (an acceleration limit, the law's
//! [`JointLaw::limit`]), applied before the torque is computed.
//!
//! A step that fails (non-finite input, model error) returns an error and leaves every
//! controller state unchanged.

use delta_dynamics::DynamicsModel;
use nalgebra::{Cholesky, SVector};

use crate::CtcError;
use crate::joints::check_finite;
use crate::law::{JointLaw, JointMeasurement, JointReference};

/// Whether the reference acceleration `θ̈d` is fed forward in `u` (PAPER-NOTES point 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FeedForward {
    /// `u = C(s) e`: the paper-reproduction configuration (Tables IV and VI). The default.
    #[default]
    None,
    /// `u = θ̈d + C(s) e`: eq. 21 as printed.
    DesiredAcceleration,
}

/// Per-joint torque bounds `|τi| ≤ max_i` (N·m), validated on deserialization too.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "TorqueLimitRepr<N>", into = "TorqueLimitRepr<N>")
)]
pub struct TorqueLimit<const N: usize> {
    max: SVector<f64, N>,
}

/// Serialized form of [`TorqueLimit`], validated on deserialization.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct TorqueLimitRepr<const N: usize> {
    max: SVector<f64, N>,
}

#[cfg(feature = "serde")]
impl<const N: usize> TryFrom<TorqueLimitRepr<N>> for TorqueLimit<N> {
    type Error = CtcError;
    fn try_from(v: TorqueLimitRepr<N>) -> Result<Self, CtcError> {
        Self::new(v.max)
    }
}

#[cfg(feature = "serde")]
impl<const N: usize> From<TorqueLimit<N>> for TorqueLimitRepr<N> {
    fn from(v: TorqueLimit<N>) -> Self {
        Self { max: v.max }
    }
}

impl<const N: usize> TorqueLimit<N> {
    /// Bounds `|τi| ≤ max[i]`.
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] (`"torque_limit"`) unless every entry is `> 0` (`+inf`
    /// allowed: that joint is unlimited).
    pub fn new(max: SVector<f64, N>) -> Result<Self, CtcError> {
        match max.iter().find(|m| m.is_nan() || **m <= 0.0) {
            Some(&value) => Err(CtcError::InvalidParameter {
                name: "torque_limit",
                value,
                expected: "> 0",
            }),
            None => Ok(Self { max }),
        }
    }

    /// The same bound `max` on every joint.
    ///
    /// # Errors
    /// As [`TorqueLimit::new`].
    pub fn uniform(max: f64) -> Result<Self, CtcError> {
        Self::new(SVector::repeat(max))
    }

    /// The bounds.
    #[must_use]
    pub fn max(&self) -> &SVector<f64, N> {
        &self.max
    }
}

/// The computed-torque controller of eq. 18, generic over the controller's dynamics model `M`
/// and the per-joint law `L` (a [`JointLaw`], e.g. [`JointPids`](crate::JointPids)).
///
/// # Example
/// See the crate README for a complete loop with the Delta model and a PID per joint.
#[derive(Debug, Clone)]
pub struct ComputedTorque<M, L, const N: usize> {
    model: M,
    law: L,
    feed_forward: FeedForward,
    torque_limit: Option<TorqueLimit<N>>,
}

impl<M: DynamicsModel<N>, L: JointLaw<N>, const N: usize> ComputedTorque<M, L, N> {
    /// The controller with model `model` (the controller's `M̂, Ĉ, N̂`) and the per-joint law
    /// `law` (e.g. one PID per joint), without feed-forward ([`FeedForward::None`], the paper's
    /// configuration) and without torque limit.
    #[must_use]
    pub fn new(model: M, law: L) -> Self {
        Self {
            model,
            law,
            feed_forward: FeedForward::None,
            torque_limit: None,
        }
    }

    /// The same controller with another feed-forward choice.
    #[must_use]
    pub fn with_feed_forward(mut self, feed_forward: FeedForward) -> Self {
        self.feed_forward = feed_forward;
        self
    }

    /// The same controller with a torque limit.
    #[must_use]
    pub fn with_torque_limit(mut self, limit: TorqueLimit<N>) -> Self {
        self.torque_limit = Some(limit);
        self
    }

    /// One control step: the joint torques `τ` (N·m) for the measured state and the reference.
    ///
    /// # Errors
    /// * [`CtcError::NonFiniteInput`] if any input entry is NaN or infinite;
    /// * [`CtcError::Dynamics`] if the model fails at the measured state;
    /// * [`CtcError::NonFiniteTorque`] if the model's terms give a non-finite torque;
    /// * [`CtcError::InertiaNotPositiveDefinite`] if a torque saturates and `M̂` cannot be
    ///   factorised to compute the realised acceleration.
    ///
    /// On error no controller state changes (the law's proposal is committed only after the
    /// torque is known to be finite).
    pub fn update(
        &mut self,
        measured: &JointMeasurement<N>,
        reference: &JointReference<N>,
    ) -> Result<SVector<f64, N>, CtcError> {
        check_finite("measured position", &measured.position)?;
        check_finite("measured velocity", &measured.velocity)?;
        check_finite("reference position", &reference.position)?;
        check_finite("reference velocity", &reference.velocity)?;
        check_finite("reference acceleration", &reference.acceleration)?;

        let terms = self.model.terms(&measured.position, &measured.velocity)?;
        let proposal = self.law.propose(measured, reference);
        let control = self.law.limit(&proposal);
        let u = match self.feed_forward {
            FeedForward::None => control,
            FeedForward::DesiredAcceleration => control + reference.acceleration,
        };
        let bias = terms.coriolis * measured.velocity + terms.gravity;
        let torque = terms.mass * u + bias;
        if let Some(i) = torque.iter().position(|t| !t.is_finite()) {
            return Err(CtcError::NonFiniteTorque {
                joint: i + 1,
                value: torque[i],
            });
        }

        let (torque, realised) = match &self.torque_limit {
            None => (torque, control),
            Some(limit) => {
                let clamped =
                    SVector::<f64, N>::from_fn(|i, _| torque[i].clamp(-limit.max[i], limit.max[i]));
                let excess = clamped - torque;
                if excess.iter().all(|x| *x == 0.0) {
                    (torque, control)
                } else {
                    let chol =
                        Cholesky::new(terms.mass).ok_or(CtcError::InertiaNotPositiveDefinite)?;
                    (clamped, control + chol.solve(&excess))
                }
            }
        };
        self.law.commit(proposal, &realised);
        Ok(torque)
    }

    /// Returns the per-joint law to its initial state (for PIDs: integrators, filters and
    /// previous errors cleared).
    pub fn reset(&mut self) {
        self.law.reset();
    }

    /// The controller's dynamics model.
    #[must_use]
    pub fn model(&self) -> &M {
        &self.model
    }
    /// The per-joint law (with its current state), e.g. the PIDs.
    #[must_use]
    pub fn law(&self) -> &L {
        &self.law
    }
    /// The feed-forward choice.
    #[must_use]
    pub fn feed_forward(&self) -> FeedForward {
        self.feed_forward
    }
    /// The torque limit, if any.
    #[must_use]
    pub fn torque_limit(&self) -> Option<&TorqueLimit<N>> {
        self.torque_limit.as_ref()
    }
}
