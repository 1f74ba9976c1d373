//! The reference of the closed loop, sampled once at the controller ticks.

use std::sync::Arc;

use nalgebra::SVector;

use crate::SimError;

/// The desired state at one controller tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePoint<const N: usize, const D: usize> {
    /// Time (s).
    pub time: f64,
    /// Desired joint coordinates `qd` (rad).
    pub theta: SVector<f64, N>,
    /// Desired joint rates `q̇d` (rad/s).
    pub theta_dot: SVector<f64, N>,
    /// Desired joint accelerations `q̈d` (rad/s²), used only with feed-forward.
    pub theta_ddot: SVector<f64, N>,
    /// Desired task-space position `Xd` (m), the reference of the Cartesian metrics.
    pub position: SVector<f64, D>,
}

/// A joint-space reference sampled at the controller ticks `t_k = t₀ + k/rate`.
///
/// The reference does not depend on the controller, so it is computed once and shared, cheaply
/// cloned (an `Arc`), by every run on it. Its rate is the controller rate of the loop.
///
/// ```
/// use robot_sim::{ReferencePoint, ReferenceTrack};
/// use robot_sim::nalgebra::{Vector1, Vector2};
/// // A 1-DOF reference θd = sin t at 100 Hz over [0, 1] s, with the tip of a 1 m pendulum.
/// let points = (0..=100).map(|k| {
///     let t = k as f64 / 100.0;
///     ReferencePoint {
///         time: t,
///         theta: Vector1::new(t.sin()),
///         theta_dot: Vector1::new(t.cos()),
///         theta_ddot: Vector1::new(-t.sin()),
///         position: Vector2::new(t.sin().sin(), -t.sin().cos()),
///     }
/// });
/// let reference = ReferenceTrack::new(100.0, points.collect::<Vec<_>>())?;
/// assert_eq!(reference.points().len(), 101);
/// assert!(ReferenceTrack::<1, 2>::new(100.0, Vec::new()).is_err());
/// # Ok::<(), robot_sim::SimError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceTrack<const N: usize, const D: usize> {
    rate: f64,
    points: Arc<[ReferencePoint<N, D>]>,
}

impl<const N: usize, const D: usize> ReferenceTrack<N, D> {
    /// The reference `points` at `rate` Hz (the controller rate).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a rate that is not finite and > 0 (`"control_rate"`), no
    /// points, a non-finite entry, or ticks that are not `1/rate` apart (`"reference"`, with the
    /// offending time).
    pub fn new(
        rate: f64,
        points: impl Into<Arc<[ReferencePoint<N, D>]>>,
    ) -> Result<Self, SimError> {
        SimError::check_positive("control_rate", rate, "must be finite and > 0 (Hz)")?;
        let points = points.into();
        let bad = |time, reason| SimError::InvalidParameter {
            name: "reference",
            value: time,
            reason,
        };
        if points.is_empty() {
            return Err(bad(0.0, "has no samples"));
        }
        for p in points.iter() {
            check_point(p)?;
        }
        for w in points.windows(2) {
            check_spacing(&w[0], &w[1], rate)?;
        }
        Ok(Self { rate, points })
    }

    /// The samples, in time order.
    #[must_use]
    pub fn points(&self) -> &[ReferencePoint<N, D>] {
        &self.points
    }

    /// The controller rate the reference was sampled at (Hz).
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }
}

/// `Err` unless every entry of `p` is finite.
pub(crate) fn check_point<const N: usize, const D: usize>(
    p: &ReferencePoint<N, D>,
) -> Result<(), SimError> {
    let finite = p.time.is_finite()
        && p.theta.iter().all(|x| x.is_finite())
        && p.theta_dot.iter().all(|x| x.is_finite())
        && p.theta_ddot.iter().all(|x| x.is_finite())
        && p.position.iter().all(|x| x.is_finite());
    if finite {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name: "reference",
            value: p.time,
            reason: "has a non-finite entry at this time",
        })
    }
}

/// `Err` unless `next` is `1/rate` after `prev`, to a relative 1e-6 of the period (the
/// zero-order hold and the integrator step assume it).
pub(crate) fn check_spacing<const N: usize, const D: usize>(
    prev: &ReferencePoint<N, D>,
    next: &ReferencePoint<N, D>,
    rate: f64,
) -> Result<(), SimError> {
    if ((next.time - prev.time) * rate - 1.0).abs() > 1e-6 {
        Err(SimError::InvalidParameter {
            name: "reference",
            value: next.time,
            reason: "ticks must be 1/rate apart",
        })
    } else {
        Ok(())
    }
}

/// A reference produced tick by tick instead of held: the input of
/// [`Simulation::run_streaming`](crate::Simulation::run_streaming), so that a run of any number
/// of ticks holds no reference in memory (a [`ReferenceTrack`] holds 13 numbers per tick). Each
/// point is checked as it comes, as [`ReferenceTrack::new`] checks them all (finite, `1/rate`
/// apart); an empty source is refused.
///
/// ```
/// use robot_sim::{ReferencePoint, ReferenceSource};
/// use robot_sim::nalgebra::{SVector, Vector1};
/// /// θd = 0 at `rate` Hz over [0, 1] s, computed on demand.
/// struct Rest { rate: f64 }
/// impl ReferenceSource<1, 0> for Rest {
///     type Error = std::convert::Infallible;
///     fn rate(&self) -> f64 { self.rate }
///     fn points(&self) -> impl Iterator<Item = Result<ReferencePoint<1, 0>, Self::Error>> + '_ {
///         (0..=self.rate as u64).map(move |k| Ok(ReferencePoint {
///             time: k as f64 / self.rate, theta: Vector1::zeros(), theta_dot: Vector1::zeros(),
///             theta_ddot: Vector1::zeros(), position: SVector::zeros(),
///         }))
///     }
/// }
/// assert_eq!(Rest { rate: 100.0 }.points().count(), 101);
/// ```
pub trait ReferenceSource<const N: usize, const D: usize> {
    /// What a point that cannot be produced reports (the run stops with
    /// [`SimError::ReferenceFailed`]).
    type Error: std::error::Error + Send + Sync + 'static;

    /// The controller rate of the ticks (Hz, finite and > 0).
    fn rate(&self) -> f64;

    /// The points, in time order, from the first tick; a fresh iterator each call.
    fn points(&self) -> impl Iterator<Item = Result<ReferencePoint<N, D>, Self::Error>> + '_;
}

impl<const N: usize, const D: usize> ReferenceSource<N, D> for ReferenceTrack<N, D> {
    type Error = core::convert::Infallible;

    fn rate(&self) -> f64 {
        self.rate
    }

    fn points(&self) -> impl Iterator<Item = Result<ReferencePoint<N, D>, Self::Error>> + '_ {
        self.points.iter().copied().map(Ok)
    }
}
