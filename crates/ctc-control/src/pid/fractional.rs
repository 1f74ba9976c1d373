//! The fractional-order PID, realised for a fixed-rate controller: Oustaloup's approximation of
//! the fractional powers, Tustin-discretised section by section, with the integer PID's output
//! limit and anti-windup.
//!
//! # Method
//! The continuous controller is a [`controllers::FractionalPid`],
//! `C(s) = (Kp + Ki s^(−λ) + Kd s^μ)/(Tf s + 1)` (Podlubny, IEEE TAC 44(1), 1999). Each
//! fractional power is split into an integer power and a fractional remainder of order in
//! (−1, 1), where Oustaloup's approximation ([`controllers::Oustaloup`], Oustaloup et al.,
//! IEEE TCAS-I 47(1), 2000) is accurate:
//!
//! ```text
//! s^(−λ) = (1/s) · s^(1−λ),      s^μ = s · s^(μ−1),
//! w = O_{1−λ}(s) e,   v = O_{μ−1}(s) e        (2N + 1 first-order sections each)
//! ```
//!
//! and, as for the integer PID, the filter is distributed by partial fractions so that a *pure*
//! integrator appears on the output (for anti-windup) and the rest goes through one lag:
//!
//! ```text
//! u = Ki (1/s) w  +  (Kd/Tf) v  +  1/(Tf s + 1) · (Kp e − Ki Tf w − (Kd/Tf) v).
//! ```
//!
//! Every first-order element is discretised by Tustin's substitution `s ← (2/T)(z − 1)/(z + 1)`:
//! an Oustaloup section (s + ω′)/(s + ω) becomes `y[k] = b0 x[k] + b1 x[k−1] − a1 y[k−1]` with
//! `b0 = (c + ω′)/(c + ω)`, `b1 = (ω′ − c)/(c + ω)`, `a1 = (ω − c)/(c + ω)`, `c = 2/T`; the
//! integrator and the lag as in [`DiscretePid`](super::DiscretePid). With λ = μ = 1 both
//! remainders are s⁰, the sections are skipped, and the law is the integer [`DiscretePid`](super::DiscretePid)
//! (the tests check it step by step). Below ωb the fractional integral becomes an integer one, so
//! the integral action at DC (zero steady-state error) is kept.
//!
//! Prewarping is not applied: prewarping each section at its geometric centre was measured to be
//! *less* accurate in the loop's band (e.g. 5.5° against 3.4° phase error on [37.5, 200] rad/s for
//! s^0.9 with ωh = 3·10³ rad/s), because the sections near Nyquist dominate and are then
//! over-corrected.
//!
//! # Accuracy (measured by `tests/fractional.rs`, band [`OustaloupBand::DELTA_1KHZ`], T = 1 ms)
//! Discrete response at z = e^{jωT} against the exact continuous one, worst |dB| / |°|:
//!
//! | law | [1, 200] rad/s (the loop's band) | [1, 350] (to ωt) | [1, 0.2·π/T] |
//! |---|---|---|---|
//! | s^(−0.5) | 0.011 dB / 0.58° | 0.053 dB / 0.94° | 0.15 dB / 1.8° |
//! | each term, λ or μ ∈ {0.1, 0.5, 0.9, 1.1, 1.5, 1.9} | 0.055 dB / 1.10° | 0.16 dB / 2.1° | 0.54 dB / 4.3° |
//! | the FOPID (1500, 400, 60, λ = 0.9, μ = 1.1, Tf = 4 ms) | 0.023 dB / 0.20° | 0.038 dB / 0.44° | 0.071 dB / 0.97° |
//!
//! The step response of the discrete s^(−0.5) is within 1.6% of 2√(t/π) over [0.02, 5] s and
//! 0.7% over [0.05, 2] s. The phase error comes mostly from the band edges (orders near 0 or 2,
//! remainders |α| → 1, are worst); the tests assert these bounds.
//!
//! The state is a few fixed-size arrays ([`OUSTALOUP_MAX_SECTIONS`] + 1 values per fractional
//! term); a step allocates nothing and costs about 4 (2N + 1) multiply–adds per fractional term.

use controllers::{FractionalPid, OUSTALOUP_MAX_SECTIONS, Oustaloup, OustaloupBand};
use nalgebra::{Complex, SVector};

use super::discrete::{AntiWindup, OutputLimit};
use crate::CtcError;
use crate::joints::{Joints, ScalarLaw};

/// A state of a cascade: the previous input and each section's previous output.
type CascadeState = [f64; OUSTALOUP_MAX_SECTIONS + 1];

/// An Oustaloup approximation, Tustin-discretised: `len` first-order sections and a gain.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cascade {
    gain: f64,
    len: usize,
    b0: [f64; OUSTALOUP_MAX_SECTIONS],
    b1: [f64; OUSTALOUP_MAX_SECTIONS],
    a1: [f64; OUSTALOUP_MAX_SECTIONS],
}

impl Cascade {
    /// The identity (s⁰, or a term that is not used).
    const IDENTITY: Self = Self {
        gain: 1.0,
        len: 0,
        b0: [0.0; OUSTALOUP_MAX_SECTIONS],
        b1: [0.0; OUSTALOUP_MAX_SECTIONS],
        a1: [0.0; OUSTALOUP_MAX_SECTIONS],
    };

    fn new(o: &Oustaloup, t: f64) -> Self {
        if o.zeros() == o.poles() {
            // α = 0: every section is 1.
            return Self::IDENTITY;
        }
        let c = 2.0 / t;
        let mut cascade = Self {
            gain: o.gain(),
            len: o.zeros().len(),
            ..Self::IDENTITY
        };
        for (i, (&z, &p)) in o.zeros().iter().zip(o.poles()).enumerate() {
            cascade.b0[i] = (c + z) / (c + p);
            cascade.b1[i] = (z - c) / (c + p);
            cascade.a1[i] = (p - c) / (c + p);
        }
        cascade
    }

    fn coefficients_finite(&self) -> Option<f64> {
        core::iter::once(self.gain)
            .chain(self.b0[..self.len].iter().copied())
            .chain(self.b1[..self.len].iter().copied())
            .chain(self.a1[..self.len].iter().copied())
            .find(|c| !c.is_finite())
    }

    /// One step from `state` with input `x`: writes the next state, returns the output.
    #[inline]
    fn step(&self, state: &CascadeState, x: f64, next: &mut CascadeState) -> f64 {
        next[0] = x;
        let mut v = x;
        for i in 0..self.len {
            let y = self.b0[i] * v + self.b1[i] * state[i] - self.a1[i] * state[i + 1];
            next[i + 1] = y;
            v = y;
        }
        self.gain * v
    }

    /// The response at `z⁻¹`.
    fn response(&self, z_inv: Complex<f64>) -> Complex<f64> {
        (0..self.len).fold(Complex::new(self.gain, 0.0), |h, i| {
            h * (z_inv * self.b1[i] + self.b0[i]) / (z_inv * self.a1[i] + 1.0)
        })
    }
}

/// One step's computed (unsaturated) output and the states it would commit
/// ([`DiscreteFractionalPid::propose`]); commit it with [`DiscreteFractionalPid::commit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FractionalProposal {
    integral_state: CascadeState,
    derivative_state: CascadeState,
    w: f64,
    q: f64,
    integrator: f64,
    lag: f64,
    output: f64,
}

impl FractionalProposal {
    /// The computed output, before any output limit.
    #[must_use]
    pub fn output(&self) -> f64 {
        self.output
    }
}

/// A single-loop fractional-order PID, realised by Oustaloup's approximation and Tustin (module
/// docs), with the optional output limit and anti-windup of [`DiscretePid`](super::DiscretePid)
/// and the same propose / limit / commit / reset protocol. No allocation; `Copy`.
///
/// # Example
/// ```
/// use ctc_control::{DiscreteFractionalPid, DiscretePid, DEFAULT_SAMPLE_PERIOD};
/// use ctc_control::controllers::{FractionalPid, OustaloupBand, ROBUST_PID_EQ32};
/// // λ = μ = 1 is the integer PID.
/// let mut f = DiscreteFractionalPid::new(ROBUST_PID_EQ32, OustaloupBand::DELTA_1KHZ, DEFAULT_SAMPLE_PERIOD)?;
/// let mut p = DiscretePid::new(ROBUST_PID_EQ32, DEFAULT_SAMPLE_PERIOD)?;
/// let (a, b) = (f.update(1e-3)?, p.update(1e-3)?);
/// assert!((a - b).abs() < 1e-12 * b.abs());
/// // A FOPID.
/// let c = FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004)?;
/// let mut f = DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, DEFAULT_SAMPLE_PERIOD)?;
/// assert!(f.update(1e-3)?.is_finite());
/// # Ok::<(), ctc_control::CtcError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteFractionalPid {
    gains: FractionalPid,
    band: OustaloupBand,
    sample_period: f64,
    limit: Option<OutputLimit>,
    anti_windup: AntiWindup,
    // Coefficients (module docs).
    integral: Cascade,
    derivative: Cascade,
    integrator_gain: f64,
    direct_error: f64,
    direct_derivative: f64,
    lag_error: f64,
    lag_integral: f64,
    lag_pole: f64,
    lag_gain: f64,
    // States.
    integral_state: CascadeState,
    derivative_state: CascadeState,
    previous_w: f64,
    previous_q: f64,
    integrator: f64,
    lag: f64,
}

impl DiscreteFractionalPid {
    /// The FOPID `gains` (a [`FractionalPid`], or an integer PID in either form) with its
    /// fractional powers approximated over `band`, at sample period `sample_period` (s); no
    /// output limit, [`AntiWindup::ConditionalIntegration`], zero initial state.
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] (`"sample_period"`) unless `sample_period` is finite and
    /// `> 0`; (`"gains"`) if a discrete coefficient is not finite.
    pub fn new(
        gains: impl Into<FractionalPid>,
        band: OustaloupBand,
        sample_period: f64,
    ) -> Result<Self, CtcError> {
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
        let integral = if ki > 0.0 {
            Cascade::new(&Oustaloup::new(1.0 - gains.lambda(), band)?, t)
        } else {
            Cascade::IDENTITY
        };
        let derivative = if kd > 0.0 {
            Cascade::new(&Oustaloup::new(gains.mu() - 1.0, band)?, t)
        } else {
            Cascade::IDENTITY
        };
        let (direct_error, direct_derivative, lag_error, lag_integral, lag_pole, lag_gain) =
            if tf > 0.0 {
                let alpha = 2.0 * tf / t;
                (
                    0.0,
                    kd / tf,
                    kp,
                    ki * tf,
                    (alpha - 1.0) / (alpha + 1.0),
                    1.0 / (1.0 + alpha),
                )
            } else {
                // No filter (allowed only with Kd = 0): u = Kp e + Ki (1/s) w.
                (kp, 0.0, 0.0, 0.0, 0.0, 0.0)
            };
        let law = Self {
            gains,
            band,
            sample_period,
            limit: None,
            anti_windup: AntiWindup::default(),
            integral,
            derivative,
            integrator_gain: ki * t / 2.0,
            direct_error,
            direct_derivative,
            lag_error,
            lag_integral,
            lag_pole,
            lag_gain,
            integral_state: [0.0; OUSTALOUP_MAX_SECTIONS + 1],
            derivative_state: [0.0; OUSTALOUP_MAX_SECTIONS + 1],
            previous_w: 0.0,
            previous_q: 0.0,
            integrator: 0.0,
            lag: 0.0,
        };
        let scalars = [
            law.integrator_gain,
            law.direct_derivative,
            law.lag_integral,
            law.lag_pole,
            law.lag_gain,
        ];
        let bad = scalars
            .iter()
            .copied()
            .find(|c| !c.is_finite())
            .or_else(|| law.integral.coefficients_finite())
            .or_else(|| law.derivative.coefficients_finite());
        if let Some(value) = bad {
            return Err(CtcError::InvalidParameter {
                name: "gains",
                value,
                expected: "gains, band and sample period whose discrete coefficients are finite",
            });
        }
        Ok(law)
    }

    /// The same law with an output limit (in the output's units).
    #[must_use]
    pub fn with_output_limit(mut self, limit: OutputLimit) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The same law with another anti-windup scheme (acting on the integrator `Ki (1/s) w`).
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] (`"tracking_time"`) if a back-calculation tracking time is
    /// not finite and `> 0`.
    pub fn with_anti_windup(mut self, anti_windup: AntiWindup) -> Result<Self, CtcError> {
        self.anti_windup = anti_windup.validated()?;
        Ok(self)
    }

    /// One step: the output for the error `error`, clamped to the output limit if one is set,
    /// with anti-windup.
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
        let applied = self.limit(proposal.output);
        self.commit(&proposal, applied);
        Ok(applied)
    }

    /// Clears every state to zero.
    pub fn reset(&mut self) {
        self.integral_state = [0.0; OUSTALOUP_MAX_SECTIONS + 1];
        self.derivative_state = [0.0; OUSTALOUP_MAX_SECTIONS + 1];
        self.previous_w = 0.0;
        self.previous_q = 0.0;
        self.integrator = 0.0;
        self.lag = 0.0;
    }

    /// The continuous controller.
    #[must_use]
    pub fn gains(&self) -> FractionalPid {
        self.gains
    }
    /// The Oustaloup order and band.
    #[must_use]
    pub fn band(&self) -> OustaloupBand {
        self.band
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
    /// The integrator state (the `Ki (1/s) w` part of the output), in output units.
    #[must_use]
    pub fn integrator(&self) -> f64 {
        self.integrator
    }

    /// The frequency response `C_d(e^{jωT})` of the (unsaturated) discrete law at `omega` rad/s,
    /// `0 < ω < π/T`: the module docs' structure evaluated at `z = e^{jωT}`, the integrator as
    /// `−j (Ki T/2) cot(ωT/2)`.
    ///
    /// # Example
    /// ```
    /// use ctc_control::{DiscreteFractionalPid, DEFAULT_SAMPLE_PERIOD};
    /// use ctc_control::controllers::{FractionalPid, OustaloupBand};
    /// // s^(−0.5) at 10 rad/s: 10^(−0.5) e^{−jπ/4}, to 0.05 dB and 0.5°.
    /// let half = FractionalPid::new(0.0, 1.0, 0.0, 0.5, 1.0, 0.0)?;
    /// let d = DiscreteFractionalPid::new(half, OustaloupBand::DELTA_1KHZ, DEFAULT_SAMPLE_PERIOD)?;
    /// let h = d.frequency_response(10.0);
    /// assert!((20.0 * (h.norm() * 10f64.sqrt()).log10()).abs() < 0.05);
    /// assert!((h.arg().to_degrees() + 45.0).abs() < 0.5);
    /// # Ok::<(), ctc_control::CtcError>(())
    /// ```
    #[must_use]
    pub fn frequency_response(&self, omega: f64) -> Complex<f64> {
        let wt = omega * self.sample_period;
        let z_inv = Complex::new(libm::cos(wt), -libm::sin(wt));
        let half = 0.5 * wt;
        let w = self.integral.response(z_inv);
        let v = self.derivative.response(z_inv);
        let integrator = Complex::new(
            0.0,
            -self.integrator_gain * libm::cos(half) / libm::sin(half),
        ) * w;
        let lag = (z_inv + 1.0) / (-z_inv * self.lag_pole + 1.0) * self.lag_gain;
        let lag_input = -w * self.lag_integral - v * self.direct_derivative + self.lag_error;
        integrator + v * self.direct_derivative + self.direct_error + lag * lag_input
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
    /// must be finite ([`DiscreteFractionalPid::update`] checks it).
    #[must_use]
    pub fn propose(&self, error: f64) -> FractionalProposal {
        let mut integral_state = [0.0; OUSTALOUP_MAX_SECTIONS + 1];
        let mut derivative_state = [0.0; OUSTALOUP_MAX_SECTIONS + 1];
        let w = self
            .integral
            .step(&self.integral_state, error, &mut integral_state);
        let v = self
            .derivative
            .step(&self.derivative_state, error, &mut derivative_state);
        let q = self.lag_error * error - self.lag_integral * w - self.direct_derivative * v;
        let integrator = self.integrator + self.integrator_gain * (w + self.previous_w);
        let lag = self.lag_pole * self.lag + self.lag_gain * (q + self.previous_q);
        FractionalProposal {
            integral_state,
            derivative_state,
            w,
            q,
            integrator,
            lag,
            output: self.direct_error * error + self.direct_derivative * v + integrator + lag,
        }
    }

    /// Commits a proposal, given the output `applied` that was actually realised (anti-windup
    /// acts on the difference to the proposal's output).
    pub fn commit(&mut self, proposal: &FractionalProposal, applied: f64) {
        self.integrator = self.anti_windup.integrator(
            self.integrator,
            proposal.integrator,
            proposal.output - applied,
            self.sample_period,
        );
        self.integral_state = proposal.integral_state;
        self.derivative_state = proposal.derivative_state;
        self.previous_w = proposal.w;
        self.previous_q = proposal.q;
        self.lag = proposal.lag;
    }
}

/// `N` fractional-order PIDs, one per joint, as a fixed-size array (no allocation): a
/// [`JointLaw`](crate::JointLaw) for [`ComputedTorque`](crate::ComputedTorque), the [`Joints`] of
/// [`DiscreteFractionalPid`]s, like [`JointPids`](super::JointPids).
///
/// # Example
/// ```
/// use ctc_control::controllers::{FractionalPid, OustaloupBand};
/// use ctc_control::{nalgebra::Vector3, DiscreteFractionalPid, JointFractionalPids};
/// let c = FractionalPid::new(1500.0, 400.0, 60.0, 0.9, 1.1, 0.004)?;
/// let law = DiscreteFractionalPid::new(c, OustaloupBand::DELTA_1KHZ, 1e-3)?;
/// let mut joints = JointFractionalPids::<3>::uniform(law);
/// let u = joints.update(&Vector3::new(1e-3, 0.0, -1e-3))?;
/// assert!(u[0] > 0.0 && u[1] == 0.0 && u[2] < 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub type JointFractionalPids<const N: usize> = Joints<DiscreteFractionalPid, N>;

impl ScalarLaw for DiscreteFractionalPid {
    type Proposal = FractionalProposal;

    /// The law's proposal for the error `r − y`.
    #[inline]
    fn propose_joint(&self, y: f64, r: f64, _: f64, _: f64) -> FractionalProposal {
        self.propose(r - y)
    }

    #[inline]
    fn proposal_output(proposal: &FractionalProposal) -> f64 {
        proposal.output
    }

    #[inline]
    fn limit_output(&self, output: f64) -> f64 {
        self.limit(output)
    }

    #[inline]
    fn commit_output(&mut self, proposal: &FractionalProposal, realised: f64) {
        self.commit(proposal, realised);
    }

    fn reset_state(&mut self) {
        DiscreteFractionalPid::reset(self);
    }
}

impl<const N: usize> Joints<DiscreteFractionalPid, N> {
    /// One step of every joint's law for the joint errors `error`.
    ///
    /// # Errors
    /// [`CtcError::NonFiniteInput`] naming the first non-finite joint error (numbered from 1);
    /// then no state changes.
    pub fn update(&mut self, error: &SVector<f64, N>) -> Result<SVector<f64, N>, CtcError> {
        self.update_errors(error)
    }
}
