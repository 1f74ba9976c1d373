//! The filtered PID of eq. 22, discretised with Tustin's (bilinear) method, with output limit
//! and anti-windup.
//!
//! # Method
//! The whole continuous controller `C(s) = (Kp + Ki/s + Kd s)/(Tf s + 1)` is discretised by the
//! bilinear substitution `s ← (2/T)(z − 1)/(z + 1)` at the sample period `T` (default
//! [`DEFAULT_SAMPLE_PERIOD`], 1 kHz). Tustin maps the stable half-plane onto the unit disc, so the
//! discrete controller is stable for every `T > 0`, and its frequency response is exactly the
//! continuous one on a warped axis: `C_d(e^{jωT}) = C(j (2/T) tan(ωT/2))`.
//!
//! To keep the integrator separate (for anti-windup), `C(s)` is realised as the partial-fraction
//! sum
//!
//! ```text
//! C(s) = Kd/Tf  +  Ki/s  +  g/(Tf s + 1),      g = Kp − Kd/Tf − Ki Tf,
//! ```
//!
//! and each term is discretised by the same substitution. The substitution is linear in the
//! transfer function, so the sum of the three Tustin terms is exactly the Tustin transform of the
//! whole `C(s)` (no approximation is added by the splitting). With `α = 2Tf/T`,
//! `p = (α − 1)/(α + 1)`:
//!
//! ```text
//! integrator:  x_I[k] = x_I[k−1] + (Ki T/2)(e[k] + e[k−1])
//! lag:         x_L[k] = p x_L[k−1] + g/(1 + α) (e[k] + e[k−1])
//! output:      u[k]   = (Kd/Tf) e[k] + x_I[k] + x_L[k]
//! ```
//!
//! [`DiscretePid::z_transfer_function`] returns the same controller as one second-order
//! transfer function in `z⁻¹`.
//!
//! # Saturation and anti-windup
//! A [`DiscretePid`] may carry its own [`OutputLimit`] on `u`, in the units of its output. In the
//! computed-torque loop `u` is an *acceleration* and the physical limit is on the *torque*
//! `τ = M̂u + Ĉθ̇ + N̂`, so the torque limit lives in [`ComputedTorque`](crate::ComputedTorque); it
//! tells each joint's PID which output was actually realised and the PID's anti-windup acts on
//! that. [`AntiWindup`] offers conditional integration (the default) and back-calculation; both
//! only ever change the integrator state `x_I`, never the stable lag `x_L`.

use nalgebra::Complex;

use crate::CtcError;

/// The default sample period, 1 ms (1 kHz), as in the paper's simulations (PAPER-NOTES point 17).
pub const DEFAULT_SAMPLE_PERIOD: f64 = 1e-3;

use controllers::ParallelPid;

/// Bounds `lower < upper` on a controller output (validated on deserialization too).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "OutputLimitRepr", into = "OutputLimitRepr")
)]
pub struct OutputLimit {
    lower: f64,
    upper: f64,
}

impl OutputLimit {
    /// The interval `[lower, upper]`; either end may be infinite.
    ///
    /// # Errors
    /// [`CtcError::InvalidLimit`] unless `lower < upper` (NaN fails).
    pub fn new(lower: f64, upper: f64) -> Result<Self, CtcError> {
        if lower < upper {
            Ok(Self { lower, upper })
        } else {
            Err(CtcError::InvalidLimit { lower, upper })
        }
    }

    /// The symmetric interval `[−max, max]`.
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] unless `max > 0` (`+inf` allowed, meaning no limit).
    pub fn symmetric(max: f64) -> Result<Self, CtcError> {
        if max > 0.0 {
            Ok(Self {
                lower: -max,
                upper: max,
            })
        } else {
            Err(CtcError::InvalidParameter {
                name: "max",
                value: max,
                expected: "> 0",
            })
        }
    }

    /// Lower bound.
    #[must_use]
    pub fn lower(&self) -> f64 {
        self.lower
    }
    /// Upper bound.
    #[must_use]
    pub fn upper(&self) -> f64 {
        self.upper
    }
    /// `value` clamped into the interval.
    #[must_use]
    pub fn clamp(&self, value: f64) -> f64 {
        value.clamp(self.lower, self.upper)
    }
}

/// How the integrator reacts when the realised output differs from the computed one (saturation).
/// Deserialization validates the tracking time as [`DiscretePid::with_anti_windup`] does.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "AntiWindupRepr", into = "AntiWindupRepr")
)]
#[non_exhaustive]
pub enum AntiWindup {
    /// No anti-windup: the integrator always integrates (it winds up under saturation).
    None,
    /// Conditional integration (clamping): a step's integrator increment is discarded when the
    /// output is saturated and the increment would push it further into saturation. The default.
    #[default]
    ConditionalIntegration,
    /// Back-calculation: after each step the integrator is corrected by
    /// `(T/Tt)(u_realised − u_computed)`, with tracking time `Tt > 0` (s). `Tt = T` removes the
    /// whole excess in one step; a common choice is `Tt ≈ √(Ti Td)`.
    BackCalculation {
        /// Tracking time constant `Tt` in seconds.
        tracking_time: f64,
    },
}

impl AntiWindup {
    /// `self` if its parameters are valid (a back-calculation tracking time finite and `> 0`).
    pub(crate) fn validated(self) -> Result<Self, CtcError> {
        if let AntiWindup::BackCalculation { tracking_time } = self {
            if !(tracking_time.is_finite() && tracking_time > 0.0) {
                return Err(CtcError::InvalidParameter {
                    name: "tracking_time",
                    value: tracking_time,
                    expected: "finite and > 0",
                });
            }
        }
        Ok(self)
    }
}

/// Serialized form of [`OutputLimit`], validated on deserialization.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputLimitRepr {
    lower: f64,
    upper: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<OutputLimitRepr> for OutputLimit {
    type Error = CtcError;
    fn try_from(v: OutputLimitRepr) -> Result<Self, CtcError> {
        Self::new(v.lower, v.upper)
    }
}

#[cfg(feature = "serde")]
impl From<OutputLimit> for OutputLimitRepr {
    fn from(v: OutputLimit) -> Self {
        Self {
            lower: v.lower,
            upper: v.upper,
        }
    }
}

/// Serialized form of [`AntiWindup`] (the same variants), validated on deserialization.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
enum AntiWindupRepr {
    None,
    ConditionalIntegration,
    BackCalculation { tracking_time: f64 },
}

#[cfg(feature = "serde")]
impl TryFrom<AntiWindupRepr> for AntiWindup {
    type Error = CtcError;
    fn try_from(v: AntiWindupRepr) -> Result<Self, CtcError> {
        match v {
            AntiWindupRepr::None => Self::None,
            AntiWindupRepr::ConditionalIntegration => Self::ConditionalIntegration,
            AntiWindupRepr::BackCalculation { tracking_time } => {
                Self::BackCalculation { tracking_time }
            }
        }
        .validated()
    }
}

#[cfg(feature = "serde")]
impl From<AntiWindup> for AntiWindupRepr {
    fn from(v: AntiWindup) -> Self {
        match v {
            AntiWindup::None => Self::None,
            AntiWindup::ConditionalIntegration => Self::ConditionalIntegration,
            AntiWindup::BackCalculation { tracking_time } => {
                Self::BackCalculation { tracking_time }
            }
        }
    }
}

/// The discrete second-order transfer function of a [`DiscretePid`] in powers of `z⁻¹`:
/// `C_d(z) = (n0 + n1 z⁻¹ + n2 z⁻²)/(1 + d1 z⁻¹ + d2 z⁻²)`, i.e. the difference equation
/// `u[k] = n0 e[k] + n1 e[k−1] + n2 e[k−2] − d1 u[k−1] − d2 u[k−2]` (without saturation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZTransferFunction {
    /// `[n0, n1, n2]`.
    pub numerator: [f64; 3],
    /// `[1, d1, d2]`.
    pub denominator: [f64; 3],
}

/// One step's computed (unsaturated) output and the states it would commit
/// ([`DiscretePid::propose`]); commit it with [`DiscretePid::commit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidProposal {
    error: f64,
    integrator: f64,
    lag: f64,
    output: f64,
}

impl PidProposal {
    /// The computed output, before any output limit.
    #[must_use]
    pub fn output(&self) -> f64 {
        self.output
    }
}

/// A single-loop filtered PID (eq. 22), Tustin-discretised, with optional output limit and
/// anti-windup. No allocation; `Copy`.
///
/// # Example
/// ```
/// use ctc_control::{DiscretePid, StandardPid, DEFAULT_SAMPLE_PERIOD};
/// let mut pid = DiscretePid::new(ctc_control::controllers::ROBUST_PID_EQ32, DEFAULT_SAMPLE_PERIOD)?;
/// let u0 = pid.update(1e-3)?; // a 1 mrad error
/// // The first output of a Tustin PID to a step: n0 · e, dominated by the filtered derivative.
/// let n0 = pid.z_transfer_function().numerator[0];
/// assert!((u0 - n0 * 1e-3).abs() < 1e-12);
/// # Ok::<(), ctc_control::CtcError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscretePid {
    gains: ParallelPid,
    sample_period: f64,
    limit: Option<OutputLimit>,
    anti_windup: AntiWindup,
    // Coefficients of the parallel realisation (see the module docs).
    direct: f64,
    integrator_gain: f64,
    lag_pole: f64,
    lag_gain: f64,
    // States.
    previous_error: f64,
    integrator: f64,
    lag: f64,
}

impl DiscretePid {
    /// The PID with `gains` (standard or parallel form) at sample period `sample_period` (s),
    /// without output limit and with [`AntiWindup::ConditionalIntegration`]; zero initial state.
    /// Every controller the `controllers` rule admits is accepted: P, PI (also unfiltered,
    /// Tf = 0), PD and PID.
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] (`"sample_period"`) unless `sample_period` is finite and `> 0`.
    pub fn new(gains: impl Into<ParallelPid>, sample_period: f64) -> Result<Self, CtcError> {
        let gains = gains.into();
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(CtcError::InvalidParameter {
                name: "sample_period",
                value: sample_period,
                expected: "finite and > 0",
            });
        }
        let t = sample_period;
        let (kp, ki, kd, tf) = (gains.kp(), gains.ki(), gains.kd(), gains.tf());
        let (direct, lag_pole, lag_gain) = if tf > 0.0 {
            let alpha = 2.0 * tf / t;
            let g = kp - kd / tf - ki * tf;
            (kd / tf, (alpha - 1.0) / (alpha + 1.0), g / (1.0 + alpha))
        } else {
            // No filter (the controller rule allows Tf = 0 only with Kd = 0): C(s) = Kp + Ki/s,
            // the direct term is Kp and there is no lag.
            (kp, 0.0, 0.0)
        };
        let pid = Self {
            gains,
            sample_period,
            limit: None,
            anti_windup: AntiWindup::default(),
            direct,
            integrator_gain: ki * t / 2.0,
            lag_pole,
            lag_gain,
            previous_error: 0.0,
            integrator: 0.0,
            lag: 0.0,
        };
        let coefficients = [pid.direct, pid.integrator_gain, pid.lag_pole, pid.lag_gain];
        if let Some(&value) = coefficients.iter().find(|c| !c.is_finite()) {
            return Err(CtcError::InvalidParameter {
                name: "gains",
                value,
                expected: "gains and sample period whose discrete coefficients are finite",
            });
        }
        Ok(pid)
    }

    /// The same PID with an output limit (in the output's units).
    #[must_use]
    pub fn with_output_limit(mut self, limit: OutputLimit) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The same PID with another anti-windup scheme.
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] (`"tracking_time"`) if a back-calculation tracking time is
    /// not finite and `> 0`.
    pub fn with_anti_windup(mut self, anti_windup: AntiWindup) -> Result<Self, CtcError> {
        self.anti_windup = anti_windup.validated()?;
        Ok(self)
    }

    /// One controller step: the output for the error `error` (e = reference − measurement),
    /// clamped to the output limit if one is set, with anti-windup.
    ///
    /// # Errors
    /// [`CtcError::NonFiniteInput`] if `error` is NaN or infinite; the state is then unchanged.
    pub fn update(&mut self, error: f64) -> Result<f64, CtcError> {
        if !error.is_finite() {
            return Err(CtcError::NonFiniteInput {
                quantity: "error",
                joint: 1,
                value: error,
            });
        }
        let proposal = self.propose(error);
        let applied = self.limit(proposal.output());
        self.commit(&proposal, applied);
        Ok(applied)
    }

    /// Clears the states (integrator, filter, previous error) to zero.
    pub fn reset(&mut self) {
        self.previous_error = 0.0;
        self.integrator = 0.0;
        self.lag = 0.0;
    }

    /// The continuous gains, in parallel form.
    #[must_use]
    pub fn gains(&self) -> ParallelPid {
        self.gains
    }
    /// The sample period in seconds.
    #[must_use]
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }
    /// The output limit, if any.
    #[must_use]
    pub fn output_limit(&self) -> Option<OutputLimit> {
        self.limit
    }
    /// The anti-windup scheme.
    #[must_use]
    pub fn anti_windup(&self) -> AntiWindup {
        self.anti_windup
    }
    /// The integrator state `x_I` (the `Ki/s` part of the output), in output units.
    #[must_use]
    pub fn integrator(&self) -> f64 {
        self.integrator
    }

    /// The controller as one transfer function in `z⁻¹` (see [`ZTransferFunction`]): with
    /// `D = Kd/Tf`, `a = Ki T/2`, `b = g/(1+α)` and the lag pole `p`,
    /// `C_d = D + a(1+z⁻¹)/(1−z⁻¹) + b(1+z⁻¹)/(1−p z⁻¹)` over the common denominator
    /// `(1 − z⁻¹)(1 − p z⁻¹)`.
    #[must_use]
    pub fn z_transfer_function(&self) -> ZTransferFunction {
        let (d, a, b, p) = (
            self.direct,
            self.integrator_gain,
            self.lag_gain,
            self.lag_pole,
        );
        ZTransferFunction {
            numerator: [d + a + b, -d * (1.0 + p) + a * (1.0 - p), d * p - a * p - b],
            denominator: [1.0, -(1.0 + p), p],
        }
    }

    /// The frequency response `C_d(e^{jωT})` of the (unsaturated) discrete controller at
    /// `omega` (rad/s), for `0 < ω < π/T`, evaluated from the parallel realisation in a form that
    /// stays accurate near `z = 1` (`(1 + z⁻¹)/(1 − z⁻¹) = −j cot(ωT/2)`), where the expanded
    /// [`ZTransferFunction`] loses digits. Tustin's warping makes it equal to the continuous
    /// `C(jω_c)` at `ω_c = (2/T) tan(ωT/2)`. At `ω = 0` the integrator makes it infinite.
    ///
    /// # Example
    /// ```
    /// use ctc_control::{DiscretePid, ParallelPid};
    /// let g = ctc_control::controllers::angel_viola_2018();
    /// let t = 1e-3;
    /// let pid = DiscretePid::new(g, t)?;
    /// let omega = 1000.0;
    /// let w = 2.0 / t * (omega * t / 2.0f64).tan(); // warped frequency
    /// let s = ctc_control::nalgebra::Complex::new(0.0, w);
    /// let c = (g.kp() + g.ki() / s + g.kd() * s) / (g.tf() * s + 1.0);
    /// assert!((pid.frequency_response(omega) - c).norm() < 1e-9 * c.norm());
    /// # Ok::<(), ctc_control::CtcError>(())
    /// ```
    #[must_use]
    pub fn frequency_response(&self, omega: f64) -> Complex<f64> {
        let half = 0.5 * omega * self.sample_period;
        let (sin_half, cos_half) = (libm::sin(half), libm::cos(half));
        let sin_full = 2.0 * sin_half * cos_half;
        // Integrator: a (1 + z⁻¹)/(1 − z⁻¹) = −j a cot(ωT/2).
        let integrator = Complex::new(0.0, -self.integrator_gain * cos_half / sin_half);
        // Lag: b (1 + z⁻¹)/(1 − p z⁻¹), with 1 − p = 2T/(2Tf + T) computed without cancellation.
        let one_minus_p = 2.0 * self.sample_period / (2.0 * self.gains.tf() + self.sample_period);
        let p = self.lag_pole;
        let num = Complex::new(2.0 * cos_half * cos_half, -sin_full);
        let den = Complex::new(one_minus_p + 2.0 * p * sin_half * sin_half, p * sin_full);
        Complex::new(self.direct, 0.0) + integrator + num / den * self.lag_gain
    }

    /// The output limit applied to `value` (identity without a limit).
    #[must_use]
    pub fn limit(&self, value: f64) -> f64 {
        match self.limit {
            Some(l) => l.clamp(value),
            None => value,
        }
    }

    /// The unsaturated output for `error` and the states it would commit; `self` is unchanged
    /// (the propose step of the [`JointLaw`](crate::JointLaw) protocol, for one loop). `error`
    /// must be finite ([`DiscretePid::update`] checks it).
    #[must_use]
    pub fn propose(&self, error: f64) -> PidProposal {
        let sum = error + self.previous_error;
        let integrator = self.integrator + self.integrator_gain * sum;
        let lag = self.lag_pole * self.lag + self.lag_gain * sum;
        PidProposal {
            error,
            integrator,
            lag,
            output: self.direct * error + integrator + lag,
        }
    }

    /// Commits a proposal, given the output `applied` that was actually realised (anti-windup
    /// acts on the difference to the proposal's output).
    pub fn commit(&mut self, proposal: &PidProposal, applied: f64) {
        self.integrator = self.anti_windup.integrator(
            self.integrator,
            proposal.integrator,
            proposal.output - applied,
            self.sample_period,
        );
        self.previous_error = proposal.error;
        self.lag = proposal.lag;
    }
}

impl AntiWindup {
    /// The integrator state to commit: `proposed` (the state after this step's increment from
    /// `current`), corrected for the `excess` = computed − realised output, at period `t`.
    pub(crate) fn integrator(&self, current: f64, proposed: f64, excess: f64, t: f64) -> f64 {
        match *self {
            AntiWindup::None => proposed,
            AntiWindup::ConditionalIntegration => {
                let increment = proposed - current;
                if excess != 0.0 && increment * excess > 0.0 {
                    current
                } else {
                    proposed
                }
            }
            AntiWindup::BackCalculation { tracking_time } => proposed - t / tracking_time * excess,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn limited(anti_windup: AntiWindup) -> DiscretePid {
        // A PI-dominated controller (Ki large) so windup is visible quickly.
        DiscretePid::new(ParallelPid::new(2.0, 50.0, 0.01, 0.005).unwrap(), 1e-3)
            .unwrap()
            .with_output_limit(OutputLimit::symmetric(1.0).unwrap())
            .with_anti_windup(anti_windup)
            .unwrap()
    }

    /// Integrator state after `steps` steps of constant error `e`.
    fn integrator_after(mut pid: DiscretePid, e: f64, steps: usize) -> f64 {
        for _ in 0..steps {
            let u = pid.update(e).unwrap();
            assert!(u.abs() <= 1.0);
        }
        pid.integrator()
    }

    #[test]
    fn without_anti_windup_the_integrator_grows_without_bound() {
        let pid = limited(AntiWindup::None);
        let a = integrator_after(pid, 1.0, 1_000);
        let b = integrator_after(pid, 1.0, 10_000);
        // x_I[k] = Ki T (k + 1/2) for a unit step.
        assert_relative_eq!(a, 50.0 * 1e-3 * 999.5, max_relative = 1e-12);
        assert_relative_eq!(b, 50.0 * 1e-3 * 9999.5, max_relative = 1e-12);
    }

    #[test]
    fn conditional_integration_bounds_windup() {
        let pid = limited(AntiWindup::ConditionalIntegration);
        let a = integrator_after(pid, 1.0, 1_000);
        let b = integrator_after(pid, 1.0, 100_000);
        // Frozen once saturated: the unit error saturates at once (u[0] = Kd/Tf + ... > 1), so
        // the integrator never moves.
        assert!(a.abs() <= 0.0 && b.abs() <= 0.0, "{a}, {b}");
        // A small error that saturates only after a while: the integrator stops where the output
        // first saturates, whatever the number of steps.
        let a = integrator_after(pid, 0.1, 5_000);
        let b = integrator_after(pid, 0.1, 50_000);
        assert_relative_eq!(a, b, max_relative = 1e-15);
        // Once the lag has settled the output is (Kd/Tf + g) e + x_I = (Kp − Ki Tf) e + x_I =
        // 0.175 + x_I, so the last unsaturated integrator lies within one increment
        // (Ki T e = 0.005) below 1 − 0.175.
        assert!(a > 0.825 - 0.005 && a <= 0.825 + 1e-12, "{a}");
    }

    #[test]
    fn back_calculation_settles_where_predicted() {
        let tt = 0.02;
        let pid = limited(AntiWindup::BackCalculation { tracking_time: tt });
        let e = 1.0;
        let a = integrator_after(pid, e, 5_000);
        let b = integrator_after(pid, e, 50_000);
        assert_relative_eq!(a, b, max_relative = 1e-12);
        // Fixed point: the increment Ki T e (trapezoid of 2e) balances the correction
        // (T/Tt)(u − u_max), where u is computed with the incremented integrator, so
        // u = u_max + Ki Tt e. The lag has settled to g e and the direct term is (Kd/Tf) e, so
        // u = (Kp − Ki Tf) e + x_I + Ki T e, with x_I the committed state.
        let g = pid.gains();
        let t = pid.sample_period();
        let expected = 1.0 + g.ki() * tt * e - (g.kp() - g.ki() * g.tf()) * e - g.ki() * t * e;
        assert_relative_eq!(a, expected, max_relative = 1e-12);
    }

    #[test]
    fn anti_windup_shortens_recovery() {
        // After 2 s of saturation at e = 1 the error reverses; count the steps until the output
        // leaves the positive limit.
        let recovery = |anti_windup| {
            let mut pid = limited(anti_windup);
            for _ in 0..2_000 {
                pid.update(1.0).unwrap();
            }
            (1..=100_000)
                .find(|_| pid.update(-0.1).unwrap() < 1.0)
                .unwrap_or(usize::MAX)
        };
        let none = recovery(AntiWindup::None);
        let clamp = recovery(AntiWindup::ConditionalIntegration);
        let back = recovery(AntiWindup::BackCalculation {
            tracking_time: 0.02,
        });
        // Without anti-windup the integrator holds ≈ Ki·2 s = 100 to unwind at Ki·0.1 per second.
        assert!(none > 10_000, "{none}");
        assert!(clamp <= 5, "{clamp}");
        assert!(back <= 5, "{back}");
    }

    #[test]
    fn unfiltered_pi_and_p_are_discretised() {
        // Tf = 0 is admissible without derivative action: C(s) = Kp + Ki/s, no lag state.
        let (kp, ki, t) = (3.0, 20.0, 1e-3);
        let mut pi = DiscretePid::new(ParallelPid::new(kp, ki, 0.0, 0.0).unwrap(), t).unwrap();
        // Tustin of Ki/s: x_I[k] = x_I[k−1] + (Ki T/2)(e[k] + e[k−1]); u = Kp e + x_I.
        let u0 = pi.update(1.0).unwrap();
        let u1 = pi.update(1.0).unwrap();
        assert_relative_eq!(u0, kp + ki * t / 2.0, max_relative = 1e-15);
        assert_relative_eq!(u1, kp + ki * t * 1.5, max_relative = 1e-15);
        let z = pi.z_transfer_function();
        assert_relative_eq!(z.numerator[0], kp + ki * t / 2.0, max_relative = 1e-15);
        for omega in [1.0, 100.0, 2000.0] {
            let w = 2.0 / t * libm::tan(omega * t / 2.0);
            let c = Complex::new(kp, -ki / w);
            assert!((pi.frequency_response(omega) - c).norm() <= 1e-12 * c.norm());
        }
        // The standard form with eq. 23 and Td = 0 is the same controller.
        let std = controllers::StandardPid::with_eq23_filter(kp, kp / ki, 0.0).unwrap();
        let same = DiscretePid::new(std, t).unwrap();
        assert_relative_eq!(
            same.z_transfer_function().numerator[0],
            z.numerator[0],
            max_relative = 1e-15
        );
        // P: a pure gain.
        let mut p = DiscretePid::new(ParallelPid::new(kp, 0.0, 0.0, 0.0).unwrap(), t).unwrap();
        for e in [1.0, -2.0, 0.5] {
            assert_relative_eq!(p.update(e).unwrap(), kp * e, max_relative = 1e-15);
        }
    }

    #[test]
    fn reset_restores_the_initial_response() {
        let mut pid =
            DiscretePid::new(controllers::ROBUST_PID_EQ32, DEFAULT_SAMPLE_PERIOD).unwrap();
        let first: [f64; 3] = core::array::from_fn(|k| pid.update(0.1 * k as f64).unwrap());
        for _ in 0..100 {
            pid.update(0.3).unwrap();
        }
        pid.reset();
        let again: [f64; 3] = core::array::from_fn(|k| pid.update(0.1 * k as f64).unwrap());
        assert_eq!(first.map(f64::to_bits), again.map(f64::to_bits));
    }

    #[test]
    fn bad_inputs_are_errors_and_leave_state() {
        let mut pid = limited(AntiWindup::None);
        pid.update(0.2).unwrap();
        let before = pid;
        for e in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(matches!(
                pid.update(e),
                Err(CtcError::NonFiniteInput {
                    quantity: "error",
                    ..
                })
            ));
        }
        assert_eq!(pid, before);
        let g = controllers::angel_viola_2018();
        for t in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                DiscretePid::new(g, t),
                Err(CtcError::InvalidParameter {
                    name: "sample_period",
                    ..
                })
            ));
        }
        assert!(matches!(
            DiscretePid::new(g, 1e-3)
                .unwrap()
                .with_anti_windup(AntiWindup::BackCalculation { tracking_time: 0.0 }),
            Err(CtcError::InvalidParameter {
                name: "tracking_time",
                ..
            })
        ));
        assert!(matches!(
            OutputLimit::new(1.0, 1.0),
            Err(CtcError::InvalidLimit { .. })
        ));
        assert!(matches!(
            OutputLimit::new(f64::NAN, 1.0),
            Err(CtcError::InvalidLimit { .. })
        ));
        assert!(OutputLimit::symmetric(-1.0).is_err());
        // Coefficients overflow: Kd/Tf = 1e300/1e-300.
        assert!(matches!(
            DiscretePid::new(ParallelPid::new(1.0, 0.0, 1e300, 1e-300).unwrap(), 1e-3),
            Err(CtcError::InvalidParameter { name: "gains", .. })
        ));
    }
}
