//! Linear ADRC as a discrete per-joint law: the current discrete extended state observer of
//! Miklosovic, Radke & Gao and the bandwidth-parameterised law of Gao (ACC 2003), with the
//! observer fed the *realised* (saturated) output for anti-windup.
//!
//! This module uses only `core` (and `libm`): it is `no_std` regardless of features.
//!
//! # Continuous design
//! [`controllers::LinearAdrc`] (ωc, ωo, b₀): the plant `ÿ = f + b₀u` with the total disturbance
//! `f` as extended state, the observer poles at −ωo and `u = (kp(r − z₁) − kd z₂ − z₃)/b₀`,
//! kp = ωc², kd = 2ωc (Z. Gao, "Scaling and bandwidth-parameterization based controller tuning",
//! ACC 2003, eqs. 10–18; the `controllers` module docs). Inside the computed-torque loop of
//! eq. 18 each joint is `θ̈ = u` (eqs. 19–20) plus the model error, so b₀ = 1 is the exact value
//! and `f` collects the model mismatch, the disturbance torque mapped through M̂⁻¹ and the
//! friction.
//!
//! # Discretisation: the current discrete ESO (CDESO)
//! R. Miklosovic, A. Radke and Z. Gao, "Discrete implementation and generalization of the
//! extended state observer", *Proc. American Control Conference* 2006, 2209–2214: the extended
//! plant is discretised **exactly by zero-order hold** (the input is held by the controller's DAC,
//! the chain of integrators has Φ = e^{AT} in closed form),
//!
//! ```text
//! Φ = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],   Γ = b₀ [T²/2, T, 0]ᵀ,   H = [1, 0, 0],
//! ```
//!
//! and the observer is the *current* estimator (predict with the previous output, correct with
//! the present measurement, so the law at tick k uses y\[k\] without an extra sample of delay):
//!
//! ```text
//! z̄[k] = Φ ẑ[k−1] + Γ u[k−1],     ẑ[k] = z̄[k] + L (y[k] − z̄₁[k]),
//! L = [1 − β³,  (3/(2T)) (1 − β)² (1 + β),  (1/T²) (1 − β)³],   β = e^{−ωo T},
//! ```
//!
//! which places the three eigenvalues of (I − LH)Φ at β, the image of −ωo under z = e^{sT}
//! (Miklosovic et al. 2006, the CDESO gains; the tests check the characteristic polynomial
//! (z − β)³). The law `u[k] = (kp(r[k] − ẑ₁[k]) − kd ẑ₂[k] − ẑ₃[k])/b₀` keeps Gao's continuous
//! gains.
//!
//! # Reference variants ([`AdrcReference`])
//! * [`AdrcReference::Position`] (default): `u = (kp(r − z₁) − kd z₂ − z₃)/b₀`, Gao's eq. 18 —
//!   reference-to-output ωc²/(s + ωc)², so a ramp lags by 2ṙ/ωc;
//! * [`AdrcReference::Derivatives`]: `u = (kp(r − z₁) + kd(ṙ − z₂) + r̈ − z₃)/b₀`, the reference
//!   derivatives of [`JointReference`] fed forward (exact tracking for an exact b₀). Do not
//!   combine it with [`FeedForward::DesiredAcceleration`](crate::FeedForward), which adds r̈ a
//!   second time.
//!
//! Both share the feedback path, hence the loop L = C·G that `freqspec` analyses.
//!
//! # Start and anti-windup
//! The first step initialises the observer at the measurement, ẑ = (y\[0\], 0, 0), so a run that
//! starts at rest away from the origin starts without an estimation transient (bumpless). The
//! observer's input is the output **realised** after every limit ([`JointLaw::commit`](crate::JointLaw::commit)): the
//! law's own [`OutputLimit`] and, inside [`ComputedTorque`](crate::ComputedTorque), the torque
//! limit mapped back through M̂⁻¹. The ESO then sees the input the plant really got, so z₃ does
//! not wind up — the ADRC's anti-windup needs no separate integrator clamp.
//!
//! A step is a few dozen multiply–adds; no allocation; `Copy`.

use controllers::LinearAdrc;
use nalgebra::SVector;

use crate::CtcError;
use crate::joints::{Joints, ScalarLaw, check_finite};
use crate::law::{JointMeasurement, JointReference};
use crate::pid::OutputLimit;

/// Which reference terms the ADRC law uses (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AdrcReference {
    /// `u = (kp(r − z₁) − kd z₂ − z₃)/b₀` (Gao 2003 eq. 18). The default.
    #[default]
    Position,
    /// `u = (kp(r − z₁) + kd(ṙ − z₂) + r̈ − z₃)/b₀`.
    Derivatives,
}

/// One step's pending result of a [`DiscreteAdrc`]: the corrected estimate and the unlimited
/// output; commit it with [`DiscreteAdrc::commit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdrcProposal {
    estimate: [f64; 3],
    output: f64,
}

impl AdrcProposal {
    /// The computed output, before any output limit.
    #[must_use]
    pub fn output(&self) -> f64 {
        self.output
    }
    /// The corrected estimate (ẑ₁, ẑ₂, ẑ₃) = (y, ẏ, f) at this tick.
    #[must_use]
    pub fn estimate(&self) -> [f64; 3] {
        self.estimate
    }
}

/// A single-loop linear ADRC: the current discrete ESO and Gao's law (module docs), with an
/// optional output limit and the propose / limit / commit / reset protocol.
///
/// # Example
/// ```
/// use ctc_control::{DiscreteAdrc, DEFAULT_SAMPLE_PERIOD};
/// use ctc_control::controllers::LinearAdrc;
/// let mut adrc = DiscreteAdrc::new(LinearAdrc::new(40.0, 200.0, 1.0)?, DEFAULT_SAMPLE_PERIOD)?;
/// // Double integrator θ̈ = u, exact ZOH, step to r = 1.
/// let (t, mut y, mut v) = (DEFAULT_SAMPLE_PERIOD, 0.0, 0.0);
/// for _ in 0..500 {
///     let u = adrc.update(y, 1.0, 0.0, 0.0)?;
///     y += t * v + 0.5 * t * t * u;
///     v += t * u;
/// }
/// assert!((y - 1.0).abs() < 1e-3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteAdrc {
    design: LinearAdrc,
    sample_period: f64,
    reference: AdrcReference,
    limit: Option<OutputLimit>,
    gains: [f64; 3],
    // State.
    estimate: [f64; 3],
    previous_output: f64,
    started: bool,
}

impl DiscreteAdrc {
    /// The ADRC `design` at sample period `sample_period` (s), [`AdrcReference::Position`], no
    /// output limit, not started (the first step initialises the observer at the measurement).
    ///
    /// # Errors
    /// [`CtcError::InvalidParameter`] (`"sample_period"`) unless `sample_period` is finite and
    /// `> 0`; (`"omega_o"`) if ωo T is so small or large that an observer gain is not finite or
    /// not positive.
    pub fn new(design: LinearAdrc, sample_period: f64) -> Result<Self, CtcError> {
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(CtcError::InvalidParameter {
                name: "sample_period",
                value: sample_period,
                expected: "finite and > 0",
            });
        }
        let gains = current_observer_gains(design.omega_o(), sample_period);
        if gains.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
            return Err(CtcError::InvalidParameter {
                name: "omega_o",
                value: design.omega_o(),
                expected: "such that the discrete observer gains are finite and > 0",
            });
        }
        Ok(Self {
            design,
            sample_period,
            reference: AdrcReference::default(),
            limit: None,
            gains,
            estimate: [0.0; 3],
            previous_output: 0.0,
            started: false,
        })
    }

    /// The same law with another reference variant.
    #[must_use]
    pub fn with_reference(mut self, reference: AdrcReference) -> Self {
        self.reference = reference;
        self
    }

    /// The same law with an output limit (in the output's units).
    #[must_use]
    pub fn with_output_limit(mut self, limit: OutputLimit) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The continuous design.
    #[must_use]
    pub fn design(&self) -> LinearAdrc {
        self.design
    }
    /// The sample period in seconds.
    #[must_use]
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }
    /// The reference variant.
    #[must_use]
    pub fn reference(&self) -> AdrcReference {
        self.reference
    }
    /// The output limit, if any.
    #[must_use]
    pub fn output_limit(&self) -> Option<OutputLimit> {
        self.limit
    }
    /// The current-observer gains L (module docs).
    #[must_use]
    pub fn observer_gains(&self) -> [f64; 3] {
        self.gains
    }
    /// The last committed estimate (ẑ₁, ẑ₂, ẑ₃).
    #[must_use]
    pub fn estimate(&self) -> [f64; 3] {
        self.estimate
    }
    /// The last committed (realised) output, the observer's input at the next step.
    #[must_use]
    pub fn previous_output(&self) -> f64 {
        self.previous_output
    }

    /// The output limit applied to `value` (identity without a limit).
    #[must_use]
    pub fn limit(&self, value: f64) -> f64 {
        match self.limit {
            Some(l) => l.clamp(value),
            None => value,
        }
    }

    /// The estimate and unlimited output for the measurement `y` and the reference `r` (with
    /// derivatives `rd`, `rdd`, used by [`AdrcReference::Derivatives`]); `self` is unchanged.
    /// The inputs must be finite ([`DiscreteAdrc::update`] checks them).
    #[must_use]
    #[inline]
    pub fn propose(&self, y: f64, r: f64, rd: f64, rdd: f64) -> AdrcProposal {
        let z = if self.started {
            let t = self.sample_period;
            let [z1, z2, z3] = self.estimate;
            let bu = self.design.b0() * self.previous_output;
            let p1 = z1 + t * z2 + 0.5 * t * t * (z3 + bu);
            let p2 = z2 + t * (z3 + bu);
            let p3 = z3;
            let e = y - p1;
            [
                p1 + self.gains[0] * e,
                p2 + self.gains[1] * e,
                p3 + self.gains[2] * e,
            ]
        } else {
            [y, 0.0, 0.0]
        };
        let (kp, kd) = (self.design.kp(), self.design.kd());
        let u0 = match self.reference {
            AdrcReference::Position => kp * (r - z[0]) - kd * z[1] - z[2],
            AdrcReference::Derivatives => kp * (r - z[0]) + kd * (rd - z[1]) + rdd - z[2],
        };
        AdrcProposal {
            estimate: z,
            output: u0 / self.design.b0(),
        }
    }

    /// Commits a proposal with the output `realised` that the plant actually received (the
    /// observer's input at the next step: anti-windup, module docs).
    #[inline]
    pub fn commit(&mut self, proposal: &AdrcProposal, realised: f64) {
        self.estimate = proposal.estimate;
        self.previous_output = realised;
        self.started = true;
    }

    /// One step: propose, limit, commit; returns the limited output.
    ///
    /// # Errors
    /// [`CtcError::NonFiniteInput`] if an input is NaN or infinite; the state is then unchanged.
    pub fn update(&mut self, y: f64, r: f64, rd: f64, rdd: f64) -> Result<f64, CtcError> {
        for (quantity, value) in [
            ("measured position", y),
            ("reference position", r),
            ("reference velocity", rd),
            ("reference acceleration", rdd),
        ] {
            if !value.is_finite() {
                return Err(CtcError::NonFiniteInput {
                    quantity,
                    joint: 1,
                    value,
                });
            }
        }
        let proposal = self.propose(y, r, rd, rdd);
        let applied = self.limit(proposal.output);
        self.commit(&proposal, applied);
        Ok(applied)
    }

    /// Back to the initial state (not started: the next step initialises the observer).
    pub fn reset(&mut self) {
        self.estimate = [0.0; 3];
        self.previous_output = 0.0;
        self.started = false;
    }
}

/// The current-estimator gains of Miklosovic, Radke & Gao (2006) for three eigenvalues at
/// β = e^{−ωo T} (module docs).
fn current_observer_gains(omega_o: f64, t: f64) -> [f64; 3] {
    let beta = libm::exp(-omega_o * t);
    let a = 1.0 - beta;
    [
        1.0 - beta * beta * beta,
        1.5 / t * a * a * (1.0 + beta),
        a * a * a / (t * t),
    ]
}

/// `N` linear ADRCs, one per joint, as a fixed-size array (no allocation): a [`JointLaw`](crate::JointLaw) for
/// [`ComputedTorque`](crate::ComputedTorque), the [`Joints`] of [`DiscreteAdrc`]s, like
/// [`JointPids`](crate::JointPids). Each joint's observer measures θᵢ and is fed the realised
/// acceleration.
///
/// # Example
/// ```
/// use ctc_control::controllers::LinearAdrc;
/// use ctc_control::nalgebra::Vector3;
/// use ctc_control::{DiscreteAdrc, JointAdrcs, JointLaw, JointMeasurement, JointReference};
/// let law = DiscreteAdrc::new(LinearAdrc::new(40.0, 200.0, 1.0)?, 1e-3)?;
/// let joints = JointAdrcs::<3>::uniform(law);
/// let m = JointMeasurement { position: Vector3::zeros(), velocity: Vector3::zeros() };
/// let r = JointReference {
///     position: Vector3::new(1e-3, 0.0, -1e-3),
///     velocity: Vector3::zeros(),
///     acceleration: Vector3::zeros(),
/// };
/// let u = joints.limit(&joints.propose(&m, &r));
/// assert!(u[0] > 0.0 && u[1] == 0.0 && u[2] < 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub type JointAdrcs<const N: usize> = Joints<DiscreteAdrc, N>;

impl ScalarLaw for DiscreteAdrc {
    type Proposal = AdrcProposal;

    #[inline]
    fn propose_joint(&self, y: f64, r: f64, rd: f64, rdd: f64) -> AdrcProposal {
        self.propose(y, r, rd, rdd)
    }

    #[inline]
    fn proposal_output(proposal: &AdrcProposal) -> f64 {
        proposal.output
    }

    #[inline]
    fn limit_output(&self, output: f64) -> f64 {
        self.limit(output)
    }

    #[inline]
    fn commit_output(&mut self, proposal: &AdrcProposal, realised: f64) {
        self.commit(proposal, realised);
    }

    fn reset_state(&mut self) {
        DiscreteAdrc::reset(self);
    }
}

impl<const N: usize> Joints<DiscreteAdrc, N> {
    /// One step of every joint's law.
    ///
    /// # Errors
    /// [`CtcError::NonFiniteInput`] naming the first non-finite input (joints numbered from 1);
    /// then no state changes.
    pub fn update(
        &mut self,
        measured: &JointMeasurement<N>,
        reference: &JointReference<N>,
    ) -> Result<SVector<f64, N>, CtcError> {
        check_finite("measured position", &measured.position)?;
        check_finite("reference position", &reference.position)?;
        check_finite("reference velocity", &reference.velocity)?;
        check_finite("reference acceleration", &reference.acceleration)?;
        Ok(self.step_each(|law, i| {
            law.propose(
                measured.position[i],
                reference.position[i],
                reference.velocity[i],
                reference.acceleration[i],
            )
        }))
    }
}

#[cfg(test)]
// Exact comparisons of values copied (committed, initialised), not computed.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    fn law(wc: f64, wo: f64) -> DiscreteAdrc {
        DiscreteAdrc::new(LinearAdrc::new(wc, wo, 1.0).unwrap(), 1e-3).unwrap()
    }

    #[test]
    fn observer_eigenvalues_are_the_image_of_minus_omega_o() {
        // det(zI − (I − LH)Φ) = (z − β)³: compare trace, sum of principal 2×2 minors and det.
        for (wo, t) in [(200.0, 1e-3), (1500.0, 1e-3), (50.0, 0.01)] {
            let l = current_observer_gains(wo, t);
            let phi = [[1.0, t, 0.5 * t * t], [0.0, 1.0, t], [0.0, 0.0, 1.0]];
            // A = (I − L H) Φ: row i = Φ row i − L_i Φ row 0.
            let a: [[f64; 3]; 3] =
                core::array::from_fn(|i| core::array::from_fn(|j| phi[i][j] - l[i] * phi[0][j]));
            let trace = a[0][0] + a[1][1] + a[2][2];
            let minors = a[0][0] * a[1][1] - a[0][1] * a[1][0] + a[0][0] * a[2][2]
                - a[0][2] * a[2][0]
                + a[1][1] * a[2][2]
                - a[1][2] * a[2][1];
            let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
            let beta = libm::exp(-wo * t);
            assert!((trace - 3.0 * beta).abs() < 1e-12, "{trace} {beta}");
            assert!((minors - 3.0 * beta * beta).abs() < 1e-12);
            assert!((det - beta * beta * beta).abs() < 1e-12);
        }
    }

    #[test]
    fn rejects_bad_sample_periods_and_non_finite_inputs() {
        let d = LinearAdrc::new(40.0, 200.0, 1.0).unwrap();
        for t in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            let err = DiscreteAdrc::new(d, t).unwrap_err();
            assert!(matches!(
                err,
                CtcError::InvalidParameter {
                    name: "sample_period",
                    ..
                }
            ));
        }
        // ωo T so large that β underflows is still fine; so small that L₃ underflows is not.
        assert!(DiscreteAdrc::new(LinearAdrc::new(1.0, 1e6, 1.0).unwrap(), 1e-3).is_ok());
        let err = DiscreteAdrc::new(LinearAdrc::new(1.0, 1e-300, 1.0).unwrap(), 1e-3).unwrap_err();
        assert!(matches!(
            err,
            CtcError::InvalidParameter {
                name: "omega_o",
                ..
            }
        ));
        let mut a = law(40.0, 200.0);
        a.update(0.1, 0.0, 0.0, 0.0).unwrap();
        let before = a;
        let err = a.update(f64::NAN, 0.0, 0.0, 0.0).unwrap_err();
        assert!(matches!(
            err,
            CtcError::NonFiniteInput {
                quantity: "measured position",
                ..
            }
        ));
        assert!(a.update(0.0, 0.0, f64::INFINITY, 0.0).is_err());
        assert_eq!(a, before);
    }

    #[test]
    fn propose_changes_nothing_and_commit_feeds_the_realised_output() {
        let mut a = law(40.0, 200.0);
        a.update(0.0, 1.0, 0.0, 0.0).unwrap();
        let before = a;
        let p = a.propose(0.01, 1.0, 0.0, 0.0);
        assert_eq!(a, before);
        a.commit(&p, 3.0);
        assert_eq!(a.previous_output(), 3.0);
        assert_eq!(a.estimate(), p.estimate());
        a.reset();
        assert_eq!(a.estimate(), [0.0; 3]);
        // After reset the first step initialises at the measurement again.
        let p = a.propose(0.25, 0.25, 0.0, 0.0);
        assert_eq!(p.estimate(), [0.25, 0.0, 0.0]);
        assert_eq!(p.output(), 0.0);
    }

    /// Exact ZOH double integrator ÿ = b u + d, returns y after `n` steps of `step(k, y) -> u`.
    fn run(n: usize, b: f64, d: f64, mut step: impl FnMut(usize, f64) -> f64) -> (f64, f64) {
        let t = 1e-3;
        let (mut y, mut v) = (0.0, 0.0);
        for k in 0..n {
            let a = b * step(k, y) + d;
            y += t * v + 0.5 * t * t * a;
            v += t * a;
        }
        (y, v)
    }

    #[test]
    fn step_response_is_close_to_the_continuous_design() {
        // Continuous r → y is ωc²/(s + ωc)²: y(t) = 1 − (1 + ωc t) e^{−ωc t}.
        let wc = 20.0;
        let mut a = law(wc, 150.0);
        let mut worst = 0.0f64;
        run(600, 1.0, 0.0, |k, y| {
            let t = k as f64 * 1e-3;
            let exact = 1.0 - (1.0 + wc * t) * libm::exp(-wc * t);
            worst = worst.max((y - exact).abs());
            a.update(y, 1.0, 0.0, 0.0).unwrap()
        });
        // Measured 0.0038 (sampling and ZOH at ωc T = 0.02).
        assert!(worst < 0.005, "{worst}");
    }

    #[test]
    fn rejects_a_constant_disturbance_and_a_wrong_b() {
        // ÿ = 1.6 u − 5: the ESO's z₃ converges to the total disturbance, y → r.
        let mut a = law(20.0, 150.0);
        let mut last = [0.0; 3];
        let (y, v) = run(3000, 1.6, -5.0, |_, y| {
            let u = a.update(y, 0.5, 0.0, 0.0).unwrap();
            last = a.estimate();
            u
        });
        assert!((y - 0.5).abs() < 1e-6 && v.abs() < 1e-5, "{y} {v}");
        // f = (b − b₀)u − 5 with u = 5/1.6 at rest: f = 0.6·3.125 − 5 = −3.125.
        assert!((last[2] + 3.125).abs() < 1e-4, "{last:?}");
    }

    #[test]
    fn ramp_lag_of_the_two_reference_variants() {
        // Ramp r = 0.2 t: the position variant lags 2ṙ/ωc, the derivative variant not at all.
        let (wc, slope) = (20.0, 0.2);
        for (variant, lag) in [
            (AdrcReference::Position, 2.0 * slope / wc),
            (AdrcReference::Derivatives, 0.0),
        ] {
            let mut a = law(wc, 150.0).with_reference(variant);
            let n = 2000;
            let (y, _) = run(n, 1.0, 0.0, |k, y| {
                a.update(y, slope * k as f64 * 1e-3, slope, 0.0).unwrap()
            });
            // y at tick n is measured before the (n+1)-th reference sample, r = slope·n·T.
            let r = slope * n as f64 * 1e-3;
            assert!(
                (r - y - lag).abs() < 2e-4,
                "{variant:?}: {} vs {lag}",
                r - y
            );
        }
    }

    #[test]
    fn saturation_fed_to_the_observer_prevents_windup() {
        // |u| ≤ 20 on a step of 1 (kp·1 = 400 asked): the law that feeds the observer the
        // saturated output overshoots 9.7% (measured), one that (wrongly) feeds the unsaturated
        // output winds up z₃ and overshoots by 16.6 rad.
        let limit = OutputLimit::symmetric(20.0).unwrap();
        let overshoot = |honest: bool| {
            let mut a = law(20.0, 150.0).with_output_limit(limit);
            let mut peak = 0.0f64;
            run(4000, 1.0, 0.0, |_, y| {
                peak = peak.max(y);
                let p = a.propose(y, 1.0, 0.0, 0.0);
                let u = a.limit(p.output());
                a.commit(&p, if honest { u } else { p.output() });
                u
            });
            peak - 1.0
        };
        let (honest, wound) = (overshoot(true), overshoot(false));
        assert!(honest < 0.12, "{honest}");
        assert!(wound > 10.0 * honest, "{honest} vs {wound}");
    }
}
