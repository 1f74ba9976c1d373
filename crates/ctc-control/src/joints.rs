//! One scalar law per joint, stepped together: the [`JointLaw`] of [`JointPids`](crate::JointPids)
//! (the paper's eq. 22 per joint), [`JointFractionalPids`](crate::JointFractionalPids) and
//! [`JointAdrcs`](crate::JointAdrcs), which are [`Joints`] of [`DiscretePid`](crate::DiscretePid),
//! [`DiscreteFractionalPid`](crate::DiscreteFractionalPid) and
//! [`DiscreteAdrc`](crate::DiscreteAdrc). Each joint's law limits its own output and commits the
//! output realised at its joint (the propose / limit / commit protocol of [`crate::law`]).

use nalgebra::SVector;

use crate::CtcError;
use crate::law::{JointLaw, JointMeasurement, JointReference};

/// A single-loop discrete law that [`Joints`] runs on every joint: the scalar form of the
/// propose / limit / commit / reset protocol of [`JointLaw`]. Implementations must not allocate
/// and must not change any state in `propose_joint` or `limit_output`.
pub trait ScalarLaw: Copy {
    /// One step's pending result.
    type Proposal;

    /// The joint's proposal from its measured angle `y` and its reference `r`, `ṙ`, `r̈` (a
    /// PID uses the error `r − y` only); no state changes.
    fn propose_joint(&self, y: f64, r: f64, rd: f64, rdd: f64) -> Self::Proposal;

    /// The proposal's unlimited output.
    fn proposal_output(proposal: &Self::Proposal) -> f64;

    /// The law's own output limit applied to `output`.
    fn limit_output(&self, output: f64) -> f64;

    /// Commits `proposal` with the output actually realised at the joint.
    fn commit_output(&mut self, proposal: &Self::Proposal, realised: f64);

    /// Back to the initial state.
    fn reset_state(&mut self);
}

/// `N` independent scalar laws, one per joint, as a fixed-size array (no allocation): a
/// [`JointLaw`] for [`ComputedTorque`](crate::ComputedTorque).
///
/// ```
/// use ctc_control::{nalgebra::Vector3, DiscretePid, JointLaw, JointMeasurement, JointPids, JointReference};
/// let pid = DiscretePid::new(ctc_control::controllers::angel_viola_2018(), 1e-3)?;
/// let joints = JointPids::<3>::uniform(pid);
/// let m = JointMeasurement { position: Vector3::zeros(), velocity: Vector3::zeros() };
/// let r = JointReference {
///     position: Vector3::new(1e-3, 0.0, -1e-3),
///     velocity: Vector3::zeros(),
///     acceleration: Vector3::zeros(),
/// };
/// let u = joints.limit(&joints.propose(&m, &r));
/// assert!(u[0] > 0.0 && u[1] == 0.0 && u[2] < 0.0);
/// # Ok::<(), ctc_control::CtcError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Joints<L, const N: usize> {
    laws: [L; N],
}

impl<L: ScalarLaw, const N: usize> Joints<L, N> {
    /// One law per joint, as given.
    #[must_use]
    pub fn new(laws: [L; N]) -> Self {
        Self { laws }
    }

    /// The same law (copied, with its state) on every joint.
    #[must_use]
    pub fn uniform(law: L) -> Self {
        Self { laws: [law; N] }
    }

    /// The laws.
    #[must_use]
    pub fn laws(&self) -> &[L; N] {
        &self.laws
    }

    /// Clears every law's state.
    pub fn reset(&mut self) {
        for law in &mut self.laws {
            law.reset_state();
        }
    }

    /// One step of every joint's law: propose with `propose(law, joint index)`, limit, commit.
    pub(crate) fn step_each(
        &mut self,
        propose: impl Fn(&L, usize) -> L::Proposal,
    ) -> SVector<f64, N> {
        SVector::from_fn(|i, _| {
            let law = &mut self.laws[i];
            let proposal = propose(law, i);
            let applied = law.limit_output(L::proposal_output(&proposal));
            law.commit_output(&proposal, applied);
            applied
        })
    }

    /// One step of every joint's law for the joint errors `error = θd − θ` (a law that uses
    /// only the error, such as a PID).
    pub(crate) fn update_errors(
        &mut self,
        error: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, CtcError> {
        check_finite("error", error)?;
        Ok(self.step_each(|law, i| law.propose_joint(0.0, error[i], 0.0, 0.0)))
    }
}

impl<L: ScalarLaw, const N: usize> JointLaw<N> for Joints<L, N> {
    /// Each joint's pending step.
    type Proposal = [L::Proposal; N];

    /// Each joint's proposal from its measured angle and its reference.
    fn propose(
        &self,
        measured: &JointMeasurement<N>,
        reference: &JointReference<N>,
    ) -> [L::Proposal; N] {
        core::array::from_fn(|i| {
            self.laws[i].propose_joint(
                measured.position[i],
                reference.position[i],
                reference.velocity[i],
                reference.acceleration[i],
            )
        })
    }

    /// Each joint's own output limit applied to its proposal.
    fn limit(&self, proposals: &[L::Proposal; N]) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.laws[i].limit_output(L::proposal_output(&proposals[i])))
    }

    /// Commits each proposal with the output actually realised at that joint.
    fn commit(&mut self, proposals: [L::Proposal; N], realised: &SVector<f64, N>) {
        for (i, law) in self.laws.iter_mut().enumerate() {
            law.commit_output(&proposals[i], realised[i]);
        }
    }

    fn reset(&mut self) {
        Joints::reset(self);
    }
}

/// `Err(NonFiniteInput)` naming the first non-finite entry of `v` (joints numbered from 1).
pub(crate) fn check_finite<const N: usize>(
    quantity: &'static str,
    v: &SVector<f64, N>,
) -> Result<(), CtcError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(CtcError::NonFiniteInput {
            quantity,
            joint: i + 1,
            value: v[i],
        }),
        None => Ok(()),
    }
}
