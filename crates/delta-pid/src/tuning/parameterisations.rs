//! Parameterisations beyond the paper's PID (issue 12): the linear ADRC's bandwidths (ωc, ωo)
//! and the fractional-order PID's (Kp, Ki, Kd, λ, μ), each with the flat-phase objective of
//! eq. 24 under specs (a)–(e) through `freqspec`'s general analysis ([`GeneralFlatPhase`]).
//!
//! * [`AdrcBandwidths`]: x = (ωc, ωo) (rad/s) with b₀ fixed (1 in the exact computed-torque loop),
//!   decoded into [`LinearAdrc`] (Gao, ACC 2003); its loop C·1/s² is rational and checked by
//!   Routh–Hurwitz, so a feasible ADRC is a verified one ([`adrc_flat_phase`]).
//! * [`FopidGains`]: x = (Kp, Ki, Kd, λ, μ), Tf by the rule of eq. 23 written for the parallel
//!   form, Tf = min(Kp/Ki, Kd/Kp)/10 (λ = μ = 1 is then [`Eq23Pid`](super::Eq23Pid)'s PID
//!   exactly), decoded into [`FractionalPid`] (Podlubny 1999; tuned by flat phase as Monje et al.
//!   2008 do). Its loop is not rational: its closed-loop stability is decided by `freqspec`'s
//!   Nyquist criterion (the `ClosedLoopStability` of `Series<FractionalPid, DoubleIntegrator>`);
//!   a loop on which it reaches no verdict reports
//!   [`Stability::Unknown`](crate::freqspec::Stability), which violates the stability constraint.
//! * [`JointFopid`] and [`JointAdrc`]: the same variables decoded into a
//!   [`JointController`] (with the FOPID's Oustaloup band, the ADRC's reference terms), the
//!   controller type of the [`Tracking`](super::Tracking) objective for these laws.

use crate::Error;
use crate::control::AdrcReference;
use crate::controllers::{FractionalPid, LinearAdrc, OustaloupBand};
use crate::freqspec::{DoubleIntegrator, LoopSpec, Series};
use crate::simulation::JointController;
use crate::tuning::generic::{GeneralFlatPhase, Parameterisation};
use crate::tuning::problem::SearchScale;

/// x on `scales` → values in `bounds` (exp on the log scale, clamped into the box).
fn to_values<const N: usize>(
    x: &[f64],
    scales: &[SearchScale; N],
    bounds: &[(f64, f64); N],
    what: &'static str,
) -> Result<[f64; N], Error> {
    if x.len() != N {
        return Err(Error::InvalidParameter {
            name: "x.len()",
            value: x.len() as f64,
            reason: what,
        });
    }
    Ok(core::array::from_fn(|i| match scales[i] {
        SearchScale::Linear => x[i],
        SearchScale::Logarithmic => x[i].exp().clamp(bounds[i].0, bounds[i].1),
    }))
}

/// The optimizer's box for `bounds` on `scales`.
fn search_box<const N: usize>(
    bounds: &[(f64, f64); N],
    scales: &[SearchScale; N],
) -> Result<[(f64, f64); N], Error> {
    for (i, &(lo, hi)) in bounds.iter().enumerate() {
        let positive = scales[i] == SearchScale::Linear || lo > 0.0;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && positive) {
            return Err(Error::InvalidParameter {
                name: "bounds",
                value: lo,
                reason: "each box must be finite with low < high (and low > 0 on the log scale)",
            });
        }
    }
    Ok(core::array::from_fn(|i| match scales[i] {
        SearchScale::Linear => bounds[i],
        SearchScale::Logarithmic => (bounds[i].0.ln(), bounds[i].1.ln()),
    }))
}

/// The ADRC's tuning variables x = (ωc, ωo) in rad/s (or their logarithms), b₀ fixed.
///
/// ```
/// use delta_pid::tuning::{AdrcBandwidths, Parameterisation};
/// let p = AdrcBandwidths::default();
/// let a = p.decode(&[20f64.ln(), 200f64.ln()])?;
/// assert!((a.omega_c() - 20.0).abs() < 1e-12 && (a.omega_o() - 200.0).abs() < 1e-10);
/// assert_eq!(a.b0(), 1.0);
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdrcBandwidths {
    value_bounds: [(f64, f64); 2],
    scales: [SearchScale; 2],
    search_bounds: [(f64, f64); 2],
    b0: f64,
}

impl AdrcBandwidths {
    /// The box ωc ∈ `omega_c`, ωo ∈ `omega_o` (rad/s), on `scale`, with input gain `b0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an empty or non-finite box (or one reaching 0 on the log
    /// scale), or `b0` not finite and > 0.
    pub fn new(
        omega_c: (f64, f64),
        omega_o: (f64, f64),
        b0: f64,
        scale: SearchScale,
    ) -> Result<Self, Error> {
        if !(b0.is_finite() && b0 > 0.0) {
            return Err(Error::InvalidParameter {
                name: "b0",
                value: b0,
                reason: "must be finite and > 0",
            });
        }
        if omega_c.0 <= 0.0 || omega_o.0 <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "bounds",
                value: omega_c.0.min(omega_o.0),
                reason: "bandwidths must be > 0",
            });
        }
        let bounds = [omega_c, omega_o];
        let scales = [scale; 2];
        Ok(Self {
            value_bounds: bounds,
            scales,
            search_bounds: search_box(&bounds, &scales)?,
            b0,
        })
    }

    /// The box of (ωc, ωo) in rad/s.
    #[must_use]
    pub fn gain_bounds(&self) -> &[(f64, f64); 2] {
        &self.value_bounds
    }
}

impl Default for AdrcBandwidths {
    /// ωc ∈ [1, 500] rad/s, ωo ∈ [1, 5000] rad/s (below the 1 kHz controller's Nyquist
    /// frequency π·10³ rad/s only in part: the discrete observer is stable for any ωo, but its
    /// poles at e^{−ωoT} approach 0), logarithmic, b₀ = 1.
    fn default() -> Self {
        match Self::new((1.0, 500.0), (1.0, 5000.0), 1.0, SearchScale::Logarithmic) {
            Ok(p) => p,
            Err(_) => unreachable!("the default box is valid"),
        }
    }
}

impl Parameterisation for AdrcBandwidths {
    type Controller = LinearAdrc;

    fn bounds(&self) -> &[(f64, f64)] {
        &self.search_bounds
    }

    fn scales(&self) -> &[SearchScale] {
        &self.scales
    }

    fn decode(&self, x: &[f64]) -> Result<LinearAdrc, Error> {
        let [wc, wo] = to_values(
            x,
            &self.scales,
            &self.value_bounds,
            "the variable is (ωc, ωo)",
        )?;
        Ok(LinearAdrc::new(wc, wo, self.b0)?)
    }
}

/// The FOPID's tuning variables x = (Kp, Ki, Kd, λ, μ): gains on the logarithmic scale, orders
/// on the linear one, Tf = min(Kp/Ki, Kd/Kp)/10 (module docs).
///
/// ```
/// use delta_pid::tuning::{FopidGains, Parameterisation};
/// let p = FopidGains::default();
/// let c = p.decode(&[426f64.ln(), 1370f64.ln(), 61.7f64.ln(), 1.0, 1.0])?;
/// assert!((c.tf() - 61.7 / 426.0 / 10.0).abs() < 1e-9);
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FopidGains {
    value_bounds: [(f64, f64); 5],
    scales: [SearchScale; 5],
    search_bounds: [(f64, f64); 5],
}

impl FopidGains {
    /// The box: `gains` for (Kp, Ki, Kd) on the log scale, `orders` for λ and μ (linear, inside
    /// (0, 2)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an empty or non-positive gain box, or an order box not
    /// inside the open interval (0, 2).
    pub fn new(gains: [(f64, f64); 3], orders: [(f64, f64); 2]) -> Result<Self, Error> {
        for &(lo, hi) in &orders {
            if !(lo > 0.0 && hi < 2.0) {
                return Err(Error::InvalidParameter {
                    name: "orders",
                    value: if lo > 0.0 { hi } else { lo },
                    reason: "the order box must lie inside the open interval (0, 2)",
                });
            }
        }
        let bounds = [gains[0], gains[1], gains[2], orders[0], orders[1]];
        let scales = [
            SearchScale::Logarithmic,
            SearchScale::Logarithmic,
            SearchScale::Logarithmic,
            SearchScale::Linear,
            SearchScale::Linear,
        ];
        Ok(Self {
            value_bounds: bounds,
            scales,
            search_bounds: search_box(&bounds, &scales)?,
        })
    }
}

impl Default for FopidGains {
    /// Kp ∈ [1, 5000], Ki ∈ [1e-3, 1e5], Kd ∈ [1e-3, 1000] (the paper's box of eq. 29 in
    /// parallel form, widened), λ, μ ∈ [0.1, 1.9].
    fn default() -> Self {
        match Self::new(
            [(1.0, 5000.0), (1e-3, 1e5), (1e-3, 1e3)],
            [(0.1, 1.9), (0.1, 1.9)],
        ) {
            Ok(p) => p,
            Err(_) => unreachable!("the default box is valid"),
        }
    }
}

impl Parameterisation for FopidGains {
    type Controller = FractionalPid;

    fn bounds(&self) -> &[(f64, f64)] {
        &self.search_bounds
    }

    fn scales(&self) -> &[SearchScale] {
        &self.scales
    }

    fn decode(&self, x: &[f64]) -> Result<FractionalPid, Error> {
        let [kp, ki, kd, lambda, mu] = to_values(
            x,
            &self.scales,
            &self.value_bounds,
            "the variable is (Kp, Ki, Kd, λ, μ)",
        )?;
        let tf = crate::controllers::EQ23_FILTER_RATIO * (kp / ki).min(kd / kp);
        Ok(FractionalPid::new(kp, ki, kd, lambda, mu, tf)?)
    }
}

/// The loop of an ADRC with the CTC-linearised joint: C(s)·1/s².
pub type AdrcLoop = Series<LinearAdrc, DoubleIntegrator>;
/// The loop of a FOPID with the CTC-linearised joint.
pub type FopidLoop = Series<FractionalPid, DoubleIntegrator>;

fn adrc_loop(c: &LinearAdrc) -> AdrcLoop {
    Series::new(*c, DoubleIntegrator)
}

fn fopid_loop(c: &FractionalPid) -> FopidLoop {
    Series::new(*c, DoubleIntegrator)
}

/// Eq. 24 under `spec` for ADRCs (module docs).
///
/// ```
/// use delta_pid::freqspec::LoopSpec;
/// use delta_pid::tuning::{TuningObjective, adrc_flat_phase};
/// use delta_pid::controllers::LinearAdrc;
/// let r = adrc_flat_phase(LoopSpec::paper()).report(&LinearAdrc::new(17.0, 170.0, 1.0)?)?;
/// assert!(r.stability.is_stable());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn adrc_flat_phase(spec: LoopSpec) -> GeneralFlatPhase<fn(&LinearAdrc) -> AdrcLoop> {
    GeneralFlatPhase::new(spec, adrc_loop as fn(&LinearAdrc) -> AdrcLoop)
}

/// Eq. 24 under `spec` for FOPIDs (stability by the Nyquist criterion, module docs).
#[must_use]
pub fn fopid_flat_phase(spec: LoopSpec) -> GeneralFlatPhase<fn(&FractionalPid) -> FopidLoop> {
    GeneralFlatPhase::new(spec, fopid_loop as fn(&FractionalPid) -> FopidLoop)
}

/// The FOPID as a [`JointController`](crate::simulation::JointController) for the
/// [`Tracking`](super::Tracking) objective: [`FopidGains`]' variables, realised in the 1 kHz
/// loop by Oustaloup's approximation over `band` and Tustin (issue 12).
///
/// ```
/// use delta_pid::controllers::OustaloupBand;
/// use delta_pid::simulation::JointController;
/// use delta_pid::tuning::{FopidGains, JointFopid, Parameterisation};
/// let p = JointFopid::new(FopidGains::default(), OustaloupBand::DELTA_1KHZ);
/// let c = p.decode(&[426f64.ln(), 1370f64.ln(), 61.7f64.ln(), 1.0, 1.0])?;
/// assert!(matches!(c, JointController::Fopid { .. }));
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFopid {
    gains: FopidGains,
    band: OustaloupBand,
}

impl JointFopid {
    /// The box `gains`, realised over `band`.
    #[must_use]
    pub fn new(gains: FopidGains, band: OustaloupBand) -> Self {
        Self { gains, band }
    }

    /// The realisation band.
    #[must_use]
    pub fn band(&self) -> OustaloupBand {
        self.band
    }
}

impl Default for JointFopid {
    /// [`FopidGains::default`] over [`OustaloupBand::DELTA_1KHZ`].
    fn default() -> Self {
        Self::new(FopidGains::default(), OustaloupBand::DELTA_1KHZ)
    }
}

impl Parameterisation for JointFopid {
    type Controller = JointController;

    fn bounds(&self) -> &[(f64, f64)] {
        self.gains.bounds()
    }

    fn scales(&self) -> &[SearchScale] {
        self.gains.scales()
    }

    fn decode(&self, x: &[f64]) -> Result<JointController, Error> {
        Ok(JointController::Fopid {
            gains: self.gains.decode(x)?,
            band: self.band,
        })
    }
}

/// The linear ADRC as a [`JointController`](crate::simulation::JointController) for the
/// [`Tracking`](super::Tracking) objective: [`AdrcBandwidths`]' variables (ωc, ωo) with the
/// reference terms `reference` ([`AdrcReference`]; issue 12).
///
/// ```
/// use delta_pid::control::AdrcReference;
/// use delta_pid::simulation::JointController;
/// use delta_pid::tuning::{AdrcBandwidths, JointAdrc, Parameterisation};
/// let p = JointAdrc::new(AdrcBandwidths::default(), AdrcReference::Derivatives);
/// let c = p.decode(&[40f64.ln(), 200f64.ln()])?;
/// assert!(matches!(c, JointController::Adrc { reference: AdrcReference::Derivatives, .. }));
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointAdrc {
    bandwidths: AdrcBandwidths,
    reference: AdrcReference,
}

impl JointAdrc {
    /// The box `bandwidths`, with the law's reference terms `reference`.
    #[must_use]
    pub fn new(bandwidths: AdrcBandwidths, reference: AdrcReference) -> Self {
        Self {
            bandwidths,
            reference,
        }
    }

    /// The reference terms.
    #[must_use]
    pub fn reference(&self) -> AdrcReference {
        self.reference
    }
}

impl Parameterisation for JointAdrc {
    type Controller = JointController;

    fn bounds(&self) -> &[(f64, f64)] {
        self.bandwidths.bounds()
    }

    fn scales(&self) -> &[SearchScale] {
        self.bandwidths.scales()
    }

    fn decode(&self, x: &[f64]) -> Result<JointController, Error> {
        Ok(JointController::Adrc {
            design: self.bandwidths.decode(x)?,
            reference: self.reference,
        })
    }
}
