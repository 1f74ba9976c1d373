//! The Delta robot's reference: a `traj-plan` joint trajectory (Table III by default) sampled at
//! the controller ticks, with the platform position as the task-space reference.

use robot_sim::ReferenceSource;
use traj_plan::joint::{JointSample, JointSamples, JointTrajectory};
use traj_plan::{MotionLaw, TrajectoryError, Waypoint};

use super::{ReferencePoint, ReferenceTrack};
use crate::Error;

/// Samples `trajectory` at the controller ticks `t_k = t₀ + k/rate`,
/// `k = 0, …, ⌊duration·rate + 10⁻⁹⌋` (12 001 ticks of [0, 12] s at 1 kHz for Table III): one IK
/// and two Jacobian evaluations per tick, `θ̇d = J⁻¹Ẋd`, `θ̈d = J⁻¹(Ẍd − J̇θ̇d)` (PAPER-NOTES
/// point 16), and `Xd` as the task-space reference.
///
/// ```
/// use delta_pid::simulation::sample_reference;
/// use delta_pid::trajectory::{joint::JointTrajectory, table_iii};
/// let traj = JointTrajectory::new(table_iii(), delta_pid::kinematics::DeltaGeometry::paper())?;
/// let reference = sample_reference(&traj, 1000.0)?;
/// assert_eq!(reference.points().len(), 12_001);
/// assert!((reference.points()[700].time - 0.7).abs() < 1e-15);
/// # Ok::<(), delta_pid::Error>(())
/// ```
///
/// # Errors
/// [`Error::Trajectory`] for a bad rate or a point that cannot be mapped to joint space;
/// [`Error::InvalidParameter`] (`"control_rate"`) for more than 10⁸ ticks.
pub fn sample_reference<W, L>(
    trajectory: &JointTrajectory<W, L>,
    rate: f64,
) -> Result<ReferenceTrack, Error>
where
    W: AsRef<[Waypoint]>,
    L: MotionLaw,
{
    let samples = trajectory.samples(rate)?;
    if samples.len() > 100_000_000 {
        return Err(Error::InvalidParameter {
            name: "control_rate",
            value: rate,
            reason: "gives more than 1e8 controller ticks over the trajectory",
        });
    }
    let points = samples
        .map(|s| s.map(|s| point(&s)))
        .collect::<Result<std::sync::Arc<[_]>, _>>()?;
    Ok(ReferenceTrack::new(rate, points)?)
}

/// The reference point of one joint sample: `θd, θ̇d, θ̈d` and `Xd`.
fn point(s: &JointSample) -> ReferencePoint {
    ReferencePoint {
        time: s.time(),
        theta: s.theta,
        theta_dot: s.theta_dot,
        theta_ddot: s.theta_ddot,
        position: s.cartesian.position,
    }
}

/// A joint trajectory sampled at the controller ticks **on demand** (the points of
/// [`sample_reference`], bit for bit, computed tick by tick instead of held): the reference of
/// the `Scenario::run_*_streaming` runs, so that their memory does not grow with the number of
/// ticks.
///
/// ```
/// use delta_pid::simulation::{StreamedReference, sample_reference};
/// use delta_pid::robot_sim::ReferenceSource;
/// use delta_pid::trajectory::{joint::JointTrajectory, table_iii};
/// let traj = JointTrajectory::new(table_iii(), delta_pid::kinematics::DeltaGeometry::paper())?;
/// let streamed = StreamedReference::new(&traj, 1000.0)?;
/// let held = sample_reference(&traj, 1000.0)?;
/// assert!(streamed.points().zip(held.points()).all(|(a, b)| a.unwrap() == *b));
/// assert_eq!(streamed.points().count(), 12_001);
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct StreamedReference<'a, W, L> {
    samples: JointSamples<'a, W, L>,
    rate: f64,
}

impl<'a, W: AsRef<[Waypoint]>, L: MotionLaw> StreamedReference<'a, W, L> {
    /// `trajectory` at `rate` Hz (nothing is sampled yet).
    ///
    /// # Errors
    /// [`Error::Trajectory`] for a bad rate.
    pub fn new(trajectory: &'a JointTrajectory<W, L>, rate: f64) -> Result<Self, Error> {
        Ok(Self {
            samples: trajectory.samples(rate)?,
            rate,
        })
    }
}

impl<W: AsRef<[Waypoint]> + Clone, L: MotionLaw + Clone> ReferenceSource<3, 3>
    for StreamedReference<'_, W, L>
{
    type Error = TrajectoryError;

    fn rate(&self) -> f64 {
        self.rate
    }

    fn points(&self) -> impl Iterator<Item = Result<ReferencePoint, TrajectoryError>> + '_ {
        self.samples.clone().map(|s| s.map(|s| point(&s)))
    }
}
