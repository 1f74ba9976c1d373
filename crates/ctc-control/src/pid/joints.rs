//! One [`DiscretePid`] per joint, stepped together: the paper's [`JointLaw`](crate::JointLaw), a
//! [`Joints`] of PIDs.

use nalgebra::SVector;

use super::discrete::{DiscretePid, PidProposal};
use crate::CtcError;
use crate::joints::{Joints, ScalarLaw};

/// `N` independent single-loop PIDs, one per joint, as a fixed-size array (no allocation): the
/// [`Joints`] of [`DiscretePid`]s.
///
/// # Example
/// ```
/// use ctc_control::{nalgebra::Vector3, DiscretePid, JointPids};
/// let pid = DiscretePid::new(ctc_control::controllers::angel_viola_2018(), 1e-3)?;
/// let mut pids = JointPids::<3>::uniform(pid);
/// let u = pids.update(&Vector3::new(1e-3, 0.0, -1e-3))?;
/// assert!(u[0] > 0.0 && u[1] == 0.0 && u[2] < 0.0);
/// # Ok::<(), ctc_control::CtcError>(())
/// ```
pub type JointPids<const N: usize> = Joints<DiscretePid, N>;

impl ScalarLaw for DiscretePid {
    type Proposal = PidProposal;

    /// The PID's proposal for the error `r − y`.
    #[inline]
    fn propose_joint(&self, y: f64, r: f64, _: f64, _: f64) -> PidProposal {
        self.propose(r - y)
    }

    #[inline]
    fn proposal_output(proposal: &PidProposal) -> f64 {
        proposal.output()
    }

    #[inline]
    fn limit_output(&self, output: f64) -> f64 {
        self.limit(output)
    }

    #[inline]
    fn commit_output(&mut self, proposal: &PidProposal, realised: f64) {
        self.commit(proposal, realised);
    }

    fn reset_state(&mut self) {
        DiscretePid::reset(self);
    }
}

impl<const N: usize> Joints<DiscretePid, N> {
    /// The controllers.
    #[must_use]
    pub fn pids(&self) -> &[DiscretePid; N] {
        self.laws()
    }

    /// One step of every joint's controller (each with its own output limit and anti-windup).
    ///
    /// # Errors
    /// [`CtcError::NonFiniteInput`] naming the first non-finite joint error (numbered from 1);
    /// then no state changes.
    pub fn update(&mut self, error: &SVector<f64, N>) -> Result<SVector<f64, N>, CtcError> {
        self.update_errors(error)
    }
}
