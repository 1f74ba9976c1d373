//! Tuning a P, PI, PD or PID for **any SISO plant** G(s) = N(s)/D(s)·e^{−sL} (issue 11, "Tuning
//! any plant"): the generic [`TuningProblem`] with the parameterisation [`PidForm`] ×
//! [`PidBox`] and the objective [`PlantTuning`], built and validated by [`plant_problem`].
//!
//! # Controller
//!
//! The filtered PID of the paper's eq. 22, C(s) = Kp (1 + 1/(Ti s) + Td s)/(Tf s + 1), in the form
//! chosen: P (x = Kp), PI (Kp, Ti), PD (Kp, Td), PID (Kp, Ti, Td); Ti = ∞ and Td = 0 where the form
//! has no such action. The series filter Tf follows [`FilterRule`]: eq. 23's Tf = min(Ti, Td)/10
//! (default) or Tf = Td/N. Every variable is searched on its logarithm over a positive box.
//!
//! # Specs (the menu)
//!
//! Each [`PlantSpec`] is one constraint g ≤ 0 of the swarm-opt problem, with its margin in the
//! spec's own unit normalised as g = (δ − margin)/max(|bound|, 1), δ = [`FEASIBILITY_MARGIN`]
//! (the rule of [`SpecReport::write_constraint_values`](crate::freqspec::SpecReport)), so that
//! infeasible candidates are ranked by their total violation (Deb's rules):
//!
//! | spec | value | margin |
//! | --- | --- | --- |
//! | [`PlantSpec::PhaseMargin`] PM ≥ φ | smallest PM over the gain crossovers (deg) | PM − φ |
//! | [`PlantSpec::GainMargin`] GM ≥ g dB | smallest −20 log₁₀\|L\| over the phase crossovers | GM − g |
//! | [`PlantSpec::Crossover`] ωc ∈ [a, b] | lowest and highest gain crossover | min(ωc,low − a, b − ωc,high) |
//! | [`PlantSpec::PeakSensitivity`] Ms ≤ m | sup over the grid of \|S\| = \|1/(1 + L)\| | m − Ms |
//! | [`PlantSpec::PeakComplementary`] Mt ≤ m | sup over the grid of \|T\| = \|L/(1 + L)\| | m − Mt |
//! | [`PlantSpec::NoiseAttenuation`] (d) | sup over ω ≥ ωt of \|T\| (dB), the paper's (d) | bound − value |
//! | [`PlantSpec::DisturbanceRejection`] (e) | sup over ω ≤ ωs of \|S\| (dB), the paper's (e) | bound − value |
//! | [`PlantSpec::FlatPhase`] flat band | max \|φ(ω) − φ(ωc)\| over the band of `decades` centred on ωc (deg, 17 log-spaced points) | max deviation − value |
//!
//! Ms and Mt are the field's peak sensitivities (Åström & Murray, *Feedback Systems*, 2nd ed.,
//! §10.3), not the paper's half-line bounds (d)/(e), which keep their own entries. A GM over a
//! phase crossover where |L| > 1 is negative: a conditionally stable loop fails a GM spec. Specs
//! that refer to ωc (PM, ωc, flat band) count as violated by one unit of their bound when the loop
//! has no gain crossover on the grid.
//!
//! Closed-loop stability is always the last constraint, with the margin of
//! [`Stability::constraint_margin`]: Routh–Hurwitz of the characteristic polynomial
//! D_c D + N_c N for a rational loop (L = 0), the Nyquist criterion on the grid
//! ([`nyquist_stability`]) for a delayed one; [`Stability::Unknown`] counts as infeasible.
//!
//! # Objectives
//!
//! * [`PlantObjective::FlatPhase`]: the paper's cost (eq. 24), J = ∫ (φ(ω) − (φm − π))² dω over the
//!   band centred on the (lowest) gain crossover — φm the [`PlantSpec::PhaseMargin`] bound (which
//!   the objective requires), the band that of [`PlantSpec::FlatPhase`] if given, else 0.25
//!   decade (the paper's).
//! * [`PlantObjective::LoadIae`]: ∫₀^∞ |y| dt for a unit step added at the plant input.
//! * [`PlantObjective::StepIae`]: ∫₀^∞ |1 − y| dt for a unit setpoint step.
//! * [`PlantObjective::LoadItae`], [`PlantObjective::StepItae`]: the same with weight t, ∫ t |e| dt
//!   (composite Simpson on the samples of the exact response, over freqspec's horizon).
//!
//! The time-domain objectives need integral action (PI, PID: otherwise the error does not vanish and its IAE is
//! infinite). They are freqspec's exact step responses
//! ([`load_disturbance_step`](crate::freqspec::load_disturbance_step), [`reference_step`](crate::freqspec::reference_step): exact discretisation, automatic horizon) of the
//! loop with the delay replaced by its Padé approximant of order [`PlantTuning::pade_order`]
//! (default [`DEFAULT_PADE_ORDER`] = 8); the frequency-domain specs use the exact delay.
//!
//! # Allocation
//!
//! An evaluation allocates nothing once its thread's scratch is warm
//! (`tests/plant_tuning_no_allocation.rs`, every objective): the frequency-domain part (every
//! spec, stability, the flat-phase cost) works on the stack or in freqspec's
//! [`MarginWorkspace`], the time-domain objectives in freqspec's [`StepWorkspace`] (no sample
//! stored), both per thread, so a parallel batch gives the bits of a serial one.

use core::f64::consts::PI;
use std::cell::RefCell;

use crate::Error;
use crate::controllers::StandardPid;
use crate::freqspec::{
    Crossing, DelayedPlant, FrequencyGrid, FrequencyResponse, LoopMargins, MarginOptions,
    MarginWorkspace, Series, Stability, StepInput, StepMetrics, StepOptions, StepWorkspace,
    TransferFunction, Unchecked, all_margins, nyquist_stability, routh_hurwitz,
};
use crate::tuning::generic::unanalysable;
use crate::tuning::generic::{Parameterisation, TuningObjective, TuningProblem, TuningReport};
use crate::tuning::problem::{FEASIBILITY_MARGIN, SearchScale};

/// The Padé order of the time-domain objectives unless set ([`PlantTuning::with_pade_order`]).
pub const DEFAULT_PADE_ORDER: usize = 8;

thread_local! {
    /// The margin analysis' storage of this thread ([`PlantTuning::worst_gain_margin_db`]).
    static MARGIN_SCRATCH: RefCell<MarginWorkspace> = RefCell::new(MarginWorkspace::new());
    /// The step responses' storage of this thread ([`PlantTuning::step_metrics`]).
    static STEP_SCRATCH: RefCell<StepWorkspace> = RefCell::new(StepWorkspace::new());
}

/// Samples of the flat band of [`PlantSpec::FlatPhase`].
const FLAT_BAND_SAMPLES: usize = 17;

/// Highest plant denominator degree (the characteristic polynomial fits freqspec's Routh array).
pub const MAX_PLANT_ORDER: usize = 36;

/// Which actions the controller has (its decision variables).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PidForm {
    /// x = (Kp).
    P,
    /// x = (Kp, Ti).
    Pi,
    /// x = (Kp, Td).
    Pd,
    /// x = (Kp, Ti, Td).
    Pid,
}

impl PidForm {
    /// The number of decision variables.
    #[must_use]
    pub fn dimension(self) -> usize {
        match self {
            Self::P => 1,
            Self::Pi | Self::Pd => 2,
            Self::Pid => 3,
        }
    }

    /// Whether the form has integral action.
    #[must_use]
    pub fn has_integral(self) -> bool {
        matches!(self, Self::Pi | Self::Pid)
    }

    /// Whether the form has derivative action.
    #[must_use]
    pub fn has_derivative(self) -> bool {
        matches!(self, Self::Pd | Self::Pid)
    }

    /// The lower-case name (`p`, `pi`, `pd`, `pid`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::P => "p",
            Self::Pi => "pi",
            Self::Pd => "pd",
            Self::Pid => "pid",
        }
    }
}

/// How the series filter constant Tf follows from the gains.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilterRule {
    /// Tf = min(Ti, Td)/10, the paper's eq. 23 (Tf = 0 without derivative action).
    Eq23,
    /// Tf = Td/N (Tf = 0 without derivative action); N > 0.
    TdOver {
        /// N.
        n: f64,
    },
}

/// The search box of a [`PidForm`] in SI units: (low, high) for Kp, Ti (s), Td (s); the entries a
/// form does not use are ignored.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PidBox {
    /// Kp range.
    pub kp: (f64, f64),
    /// Ti range (s).
    pub ti: (f64, f64),
    /// Td range (s).
    pub td: (f64, f64),
}

impl PidBox {
    /// A box of 4 decades around a plant's time scale `tau` (s) and gain scale `k`: Kp ∈
    /// [0.01/k, 100/k], Ti ∈ [0.01 τ, 100 τ], Td ∈ [0.001 τ, 10 τ].
    #[must_use]
    pub fn around(tau: f64, k: f64) -> Self {
        Self {
            kp: (0.01 / k, 100.0 / k),
            ti: (0.01 * tau, 100.0 * tau),
            td: (0.001 * tau, 10.0 * tau),
        }
    }
}

/// One item of the spec menu (see the [module docs](self) for values and margins).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PlantSpec {
    /// PM ≥ `min_deg` at every gain crossover.
    PhaseMargin {
        /// Degrees, in (0, 180).
        min_deg: f64,
    },
    /// GM ≥ `min_db` at every phase crossover.
    GainMargin {
        /// dB, > 0.
        min_db: f64,
    },
    /// Every gain crossover in [`low`, `high`] rad/s.
    Crossover {
        /// rad/s, > 0.
        low: f64,
        /// rad/s, > `low`.
        high: f64,
    },
    /// Ms = sup |S| ≤ `max` (the peak sensitivity).
    PeakSensitivity {
        /// > 1 (|S| → 1 as ω → ∞ for a strictly proper loop, so Ms ≥ 1).
        max: f64,
    },
    /// Mt = sup |T| ≤ `max` (the peak complementary sensitivity).
    PeakComplementary {
        /// > 0; ≥ 1 with integral action (T(0) = 1).
        max: f64,
    },
    /// The paper's (d): sup over ω ≥ `omega_t` of |T| ≤ `max_db`.
    NoiseAttenuation {
        /// rad/s.
        omega_t: f64,
        /// dB.
        max_db: f64,
    },
    /// The paper's (e): sup over ω ≤ `omega_s` of |S| ≤ `max_db`.
    DisturbanceRejection {
        /// rad/s.
        omega_s: f64,
        /// dB.
        max_db: f64,
    },
    /// The phase stays within ±`max_deviation_deg` of its value at ωc over the band of
    /// `decades` centred on ωc on a log scale (the flat phase of eq. 24's idea).
    FlatPhase {
        /// Band width, decades, > 0.
        decades: f64,
        /// Degrees, > 0.
        max_deviation_deg: f64,
    },
}

impl PlantSpec {
    /// The spec's short name (`pm`, `gm`, `wc`, `ms`, `mt`, `d`, `e`, `flat`), as in the CLI.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::PhaseMargin { .. } => "pm",
            Self::GainMargin { .. } => "gm",
            Self::Crossover { .. } => "wc",
            Self::PeakSensitivity { .. } => "ms",
            Self::PeakComplementary { .. } => "mt",
            Self::NoiseAttenuation { .. } => "d",
            Self::DisturbanceRejection { .. } => "e",
            Self::FlatPhase { .. } => "flat",
        }
    }

    /// The scale of the normalised constraint value, max(|bound|, 1).
    fn scale(&self) -> f64 {
        let b = match *self {
            Self::PhaseMargin { min_deg } => min_deg,
            Self::GainMargin { min_db } => min_db,
            Self::Crossover { low, .. } => low,
            Self::PeakSensitivity { max } | Self::PeakComplementary { max } => max,
            Self::NoiseAttenuation { max_db, .. } | Self::DisturbanceRejection { max_db, .. } => {
                max_db
            }
            Self::FlatPhase {
                max_deviation_deg, ..
            } => max_deviation_deg,
        };
        b.abs().max(1.0)
    }

    /// Checks that some loop can meet the spec.
    fn validate(&self, form: PidForm) -> Result<(), Error> {
        let bad = |value: f64, reason: &'static str| {
            Err(Error::InvalidSpec {
                spec: self.name(),
                value,
                reason,
            })
        };
        let finite_pos = |v: f64| v.is_finite() && v > 0.0;
        match *self {
            Self::PhaseMargin { min_deg } if !(min_deg > 0.0 && min_deg < 180.0) => {
                bad(min_deg, "a phase margin bound must be in (0, 180) degrees")
            }
            Self::GainMargin { min_db } if !finite_pos(min_db) => {
                bad(min_db, "a gain margin bound must be finite and > 0 dB")
            }
            Self::Crossover { low, .. } if !finite_pos(low) => {
                bad(low, "the crossover range's low end must be finite and > 0")
            }
            Self::Crossover { low, high } if !(high.is_finite() && high > low) => bad(
                high,
                "the crossover range's high end must be finite and > low",
            ),
            Self::PeakSensitivity { max } if !(max.is_finite() && max > 1.0) => bad(
                max,
                "|S| -> 1 as w -> inf for a strictly proper loop, so Ms >= 1: the bound must be > 1",
            ),
            Self::PeakComplementary { max } if !finite_pos(max) => {
                bad(max, "an Mt bound must be finite and > 0")
            }
            Self::PeakComplementary { max } if form.has_integral() && max < 1.0 => {
                bad(max, "with integral action T(0) = 1, so Mt >= 1")
            }
            Self::NoiseAttenuation { omega_t, .. } if !finite_pos(omega_t) => {
                bad(omega_t, "omega_t must be finite and > 0")
            }
            Self::DisturbanceRejection { omega_s, .. } if !finite_pos(omega_s) => {
                bad(omega_s, "omega_s must be finite and > 0")
            }
            Self::NoiseAttenuation { max_db, .. } | Self::DisturbanceRejection { max_db, .. }
                if !max_db.is_finite() =>
            {
                bad(max_db, "a dB bound must be finite")
            }
            Self::FlatPhase { decades, .. } if !finite_pos(decades) => {
                bad(decades, "the band width must be finite and > 0 decades")
            }
            Self::FlatPhase {
                max_deviation_deg, ..
            } if !finite_pos(max_deviation_deg) => bad(
                max_deviation_deg,
                "the phase deviation bound must be finite and > 0 degrees",
            ),
            _ => Ok(()),
        }
    }
}

/// What the tuning minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantObjective {
    /// The paper's flat-phase cost, eq. 24 (needs a [`PlantSpec::PhaseMargin`]).
    FlatPhase,
    /// IAE of a unit load-disturbance step at the plant input (needs integral action).
    LoadIae,
    /// IAE of a unit setpoint step (needs integral action).
    StepIae,
    /// ITAE ∫ t |e| dt of a unit load-disturbance step at the plant input (needs integral
    /// action).
    LoadItae,
    /// ITAE ∫ t |e| dt of a unit setpoint step (needs integral action).
    StepItae,
}

impl PlantObjective {
    /// The name (`flat-phase`, `load-iae`, `step-iae`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::FlatPhase => "flat-phase",
            Self::LoadIae => "load-iae",
            Self::StepIae => "step-iae",
            Self::LoadItae => "load-itae",
            Self::StepItae => "step-itae",
        }
    }

    /// Whether the objective is a time-domain integral (needs integral action and specs).
    #[must_use]
    pub fn is_time_domain(self) -> bool {
        self != Self::FlatPhase
    }
}

/// The decision vector x = (ln Kp[, ln Ti][, ln Td]) of a [`PidForm`] over a [`PidBox`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidParameterisation {
    form: PidForm,
    filter: FilterRule,
    /// Box in SI units, in the order of x.
    gain_bounds: [(f64, f64); 3],
    search_bounds: [(f64, f64); 3],
    scales: [SearchScale; 3],
}

impl PidParameterisation {
    /// `form` over `bounds` with the filter `filter`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bound that is not finite and > 0 or a range with
    /// low ≥ high (`"kp bounds"`, `"ti bounds"`, `"td bounds"`), or N ≤ 0 (`"filter N"`).
    pub fn new(form: PidForm, bounds: PidBox, filter: FilterRule) -> Result<Self, Error> {
        if let FilterRule::TdOver { n } = filter {
            if !(n.is_finite() && n > 0.0) {
                return Err(Error::InvalidParameter {
                    name: "filter N",
                    value: n,
                    reason: "Tf = Td/N needs N finite and > 0",
                });
            }
        }
        let all: [(&'static str, (f64, f64)); 3] = [
            ("kp bounds", bounds.kp),
            ("ti bounds", bounds.ti),
            ("td bounds", bounds.td),
        ];
        let used: &[usize] = match form {
            PidForm::P => &[0],
            PidForm::Pi => &[0, 1],
            PidForm::Pd => &[0, 2],
            PidForm::Pid => &[0, 1, 2],
        };
        let mut gain_bounds = [(1.0, 1.0); 3];
        for (slot, &i) in used.iter().enumerate() {
            let (name, (lo, hi)) = all[i];
            if !(lo.is_finite() && lo > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value: lo,
                    reason: "the low end must be finite and > 0 (searched on a log scale)",
                });
            }
            if !(hi.is_finite() && hi > lo) {
                return Err(Error::InvalidParameter {
                    name,
                    value: hi,
                    reason: "the high end must be finite and > the low end",
                });
            }
            gain_bounds[slot] = (lo, hi);
        }
        Ok(Self {
            form,
            filter,
            gain_bounds,
            search_bounds: gain_bounds.map(|(lo, hi)| (lo.ln(), hi.ln())),
            scales: [SearchScale::Logarithmic; 3],
        })
    }

    /// The form.
    #[must_use]
    pub fn form(&self) -> PidForm {
        self.form
    }

    /// The filter rule.
    #[must_use]
    pub fn filter(&self) -> FilterRule {
        self.filter
    }

    /// The box in SI units, in the order of x.
    #[must_use]
    pub fn gain_bounds(&self) -> &[(f64, f64)] {
        &self.gain_bounds[..self.form.dimension()]
    }

    /// The controller with gains (Kp, Ti, Td) under this form's filter rule (Ti = ∞, Td = 0
    /// where the form has no such action, whatever is passed).
    ///
    /// # Errors
    /// As [`StandardPid::new`].
    pub fn controller(&self, kp: f64, ti: f64, td: f64) -> Result<StandardPid, Error> {
        let ti = if self.form.has_integral() {
            ti
        } else {
            f64::INFINITY
        };
        let td = if self.form.has_derivative() { td } else { 0.0 };
        let tf = match self.filter {
            FilterRule::Eq23 => crate::controllers::eq23_filter(ti, td),
            FilterRule::TdOver { n } => td / n,
        };
        Ok(StandardPid::new(kp, ti, td, tf)?)
    }

    /// The optimizer's coordinates of a controller's gains (ln of the form's variables).
    #[must_use]
    pub fn encode(&self, c: &StandardPid) -> Vec<f64> {
        match self.form {
            PidForm::P => vec![c.kp().ln()],
            PidForm::Pi => vec![c.kp().ln(), c.ti().ln()],
            PidForm::Pd => vec![c.kp().ln(), c.td().ln()],
            PidForm::Pid => vec![c.kp().ln(), c.ti().ln(), c.td().ln()],
        }
    }

    /// Whether a controller's gains lie inside the box.
    #[must_use]
    pub fn contains(&self, c: &StandardPid) -> bool {
        let vals: [f64; 3] = match self.form {
            PidForm::P => [c.kp(), 1.0, 1.0],
            PidForm::Pi => [c.kp(), c.ti(), 1.0],
            PidForm::Pd => [c.kp(), c.td(), 1.0],
            PidForm::Pid => [c.kp(), c.ti(), c.td()],
        };
        vals.iter()
            .zip(self.gain_bounds())
            .all(|(v, (lo, hi))| v >= lo && v <= hi)
    }
}

impl Parameterisation for PidParameterisation {
    type Controller = StandardPid;

    fn bounds(&self) -> &[(f64, f64)] {
        &self.search_bounds[..self.form.dimension()]
    }

    fn scales(&self) -> &[SearchScale] {
        &self.scales[..self.form.dimension()]
    }

    fn decode(&self, x: &[f64]) -> Result<StandardPid, Error> {
        if x.len() != self.form.dimension() {
            return Err(Error::InvalidParameter {
                name: "x.len()",
                value: x.len() as f64,
                reason: "one variable per action of the PID form",
            });
        }
        let mut v = [1.0; 3];
        for ((o, xi), (lo, hi)) in v.iter_mut().zip(x).zip(&self.gain_bounds) {
            // exp(ln b) may miss b by an ulp: clamp into the box.
            *o = xi.exp().clamp(*lo, *hi);
        }
        match self.form {
            PidForm::P => self.controller(v[0], f64::INFINITY, 0.0),
            PidForm::Pi => self.controller(v[0], v[1], 0.0),
            PidForm::Pd => self.controller(v[0], f64::INFINITY, v[1]),
            PidForm::Pid => self.controller(v[0], v[1], v[2]),
        }
    }
}

/// The plant G(s) = N(s)/D(s)·e^{−sL}, validated for tuning: proper (deg N ≤ deg D), deg D ≤
/// [`MAX_PLANT_ORDER`].
#[derive(Debug, Clone, PartialEq)]
pub struct TuningPlant {
    plant: DelayedPlant,
}

impl TuningPlant {
    /// `rational` × e^{−s·`delay`}.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`"plant"`) for an improper plant or one of order above
    /// [`MAX_PLANT_ORDER`]; [`Error::Spec`] for a bad delay.
    pub fn new(rational: TransferFunction, delay: f64) -> Result<Self, Error> {
        let (nn, nd) = (degree(rational.numerator()), degree(rational.denominator()));
        if nn > nd {
            return Err(Error::InvalidParameter {
                name: "plant",
                value: nn as f64,
                reason: "improper: the numerator's degree exceeds the denominator's",
            });
        }
        if nd > MAX_PLANT_ORDER {
            return Err(Error::InvalidParameter {
                name: "plant",
                value: nd as f64,
                reason: "the denominator's degree is above MAX_PLANT_ORDER (36)",
            });
        }
        Ok(Self {
            plant: rational.with_delay(delay)?,
        })
    }

    /// The rational part N/D.
    #[must_use]
    pub fn rational(&self) -> &TransferFunction {
        &self.plant.first
    }

    /// The dead time L (s).
    #[must_use]
    pub fn delay(&self) -> f64 {
        self.plant.second.seconds()
    }

    /// G as freqspec's delayed plant.
    #[must_use]
    pub fn as_delayed(&self) -> &DelayedPlant {
        &self.plant
    }

    /// The plant's gain scale K = |G(0)| (1 when G(0) is 0 or infinite, e.g. an integrating
    /// plant).
    #[must_use]
    pub fn gain_scale(&self) -> f64 {
        let k = self.rational().dc_gain().abs();
        if k.is_finite() && k > 0.0 { k } else { 1.0 }
    }

    /// The plant's time scale τ = L + the largest 1/|p| over its non-zero poles (1 s for a plant
    /// with neither).
    #[must_use]
    pub fn time_scale(&self) -> f64 {
        let slowest = self
            .rational()
            .poles()
            .iter()
            .map(|p| p.norm())
            .filter(|&m| m > 0.0)
            .map(|m| 1.0 / m)
            .fold(0.0, f64::max);
        let tau = slowest + self.delay();
        if tau > 0.0 && tau.is_finite() {
            tau
        } else {
            1.0
        }
    }

    /// A default analysis grid for this plant: [10⁻⁴/τ, 10⁴/τ] rad/s, 40 points per decade
    /// ([`TuningPlant::time_scale`]).
    ///
    /// # Errors
    /// [`Error::Spec`] for a time scale so extreme that the grid is not finite.
    pub fn default_grid(&self) -> Result<FrequencyGrid, Error> {
        let tau = self.time_scale();
        Ok(FrequencyGrid::new(1e-4 / tau, 1e4 / tau, 40)?)
    }
}

impl PidBox {
    /// [`PidBox::around`] the plant's time and gain scales ([`TuningPlant::time_scale`],
    /// [`TuningPlant::gain_scale`]).
    #[must_use]
    pub fn for_plant(plant: &TuningPlant) -> Self {
        Self::around(plant.time_scale(), plant.gain_scale())
    }
}

/// Degree of a polynomial, highest power first, leading zeros ignored.
fn degree(p: &[f64]) -> usize {
    let first = p.iter().position(|&c| c != 0.0).unwrap_or(p.len() - 1);
    p.len() - 1 - first
}

/// The objective of tuning a PID for a [`TuningPlant`] under [`PlantSpec`]s (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PlantTuning {
    plant: TuningPlant,
    specs: Vec<PlantSpec>,
    objective: PlantObjective,
    grid: FrequencyGrid,
    pade_order: usize,
    /// The plant with the delay replaced by Padé(`pade_order`) (the time-domain objectives).
    pade_plant: TransferFunction,
    /// φm of eq. 24 (rad) and the band (decades) of the flat-phase cost.
    flat_target: f64,
    flat_decades: f64,
}

impl PlantTuning {
    /// The objective `objective` under `specs` for controllers of `form` on `plant`, analysed on
    /// `grid`.
    ///
    /// # Errors
    /// [`Error::InvalidSpec`] for a spec no loop can meet or a spec given twice; [`Error::MissingSpec`] for a flat-phase
    /// objective without a PM spec; [`Error::UnboundedTuning`] for an IAE objective without
    /// specs (the gain would grow to the box's end) or without integral action; [`Error::Spec`]
    /// if the Padé plant cannot be built.
    pub fn new(
        plant: TuningPlant,
        form: PidForm,
        specs: &[PlantSpec],
        objective: PlantObjective,
        grid: FrequencyGrid,
    ) -> Result<Self, Error> {
        for (i, s) in specs.iter().enumerate() {
            s.validate(form)?;
            if specs[..i].iter().any(|t| t.name() == s.name()) {
                return Err(Error::InvalidSpec {
                    spec: s.name(),
                    value: i as f64,
                    reason: "given twice (each spec of the menu at most once)",
                });
            }
        }
        let pm = specs.iter().find_map(|s| match *s {
            PlantSpec::PhaseMargin { min_deg } => Some(min_deg),
            _ => None,
        });
        let band = specs.iter().find_map(|s| match *s {
            PlantSpec::FlatPhase { decades, .. } => Some(decades),
            _ => None,
        });
        match objective {
            PlantObjective::FlatPhase if pm.is_none() => {
                return Err(Error::MissingSpec {
                    objective: objective.name(),
                    spec: "pm",
                    reason: "the flat-phase cost (eq. 24) targets the phase margin: give pm>=DEG",
                });
            }
            o if o.is_time_domain() && specs.is_empty() => {
                return Err(Error::UnboundedTuning {
                    objective: objective.name(),
                    reason: "without a spec the IAE falls as the gain grows (give e.g. ms<=1.4)",
                });
            }
            o if o.is_time_domain() && !form.has_integral() => {
                return Err(Error::UnboundedTuning {
                    objective: objective.name(),
                    reason: "without integral action the error does not vanish and its IAE is infinite (use pi or pid)",
                });
            }
            _ => {}
        }
        let mut out = Self {
            pade_plant: plant.rational().clone(),
            plant,
            specs: specs.to_vec(),
            objective,
            grid,
            pade_order: DEFAULT_PADE_ORDER,
            flat_target: pm.unwrap_or(45.0).to_radians() - PI,
            flat_decades: band.unwrap_or(0.25),
        };
        out.rebuild_pade()?;
        Ok(out)
    }

    fn rebuild_pade(&mut self) -> Result<(), Error> {
        self.pade_plant = if self.plant.delay() > 0.0 {
            self.plant
                .rational()
                .with_pade_delay(self.plant.delay(), self.pade_order)?
        } else {
            self.plant.rational().clone()
        };
        Ok(())
    }

    /// The same objective with Padé(`order`) for the delay in the time domain.
    ///
    /// # Errors
    /// [`Error::Spec`] for an order above freqspec's `MAX_PADE_ORDER` or 0 with a delay.
    pub fn with_pade_order(mut self, order: usize) -> Result<Self, Error> {
        self.pade_order = order;
        self.rebuild_pade()?;
        Ok(self)
    }

    /// The Padé order of the time-domain objectives.
    #[must_use]
    pub fn pade_order(&self) -> usize {
        self.pade_order
    }

    /// The plant.
    #[must_use]
    pub fn plant(&self) -> &TuningPlant {
        &self.plant
    }

    /// The specs, in the order of the constraints (stability is the last constraint).
    #[must_use]
    pub fn specs(&self) -> &[PlantSpec] {
        &self.specs
    }

    /// The objective.
    #[must_use]
    pub fn objective(&self) -> PlantObjective {
        self.objective
    }

    /// The analysis grid.
    #[must_use]
    pub fn grid(&self) -> &FrequencyGrid {
        &self.grid
    }

    /// Closed-loop stability of C·G (Routh for a rational loop, Nyquist with a delay).
    #[must_use]
    pub fn stability(&self, c: &StandardPid) -> Stability {
        if self.plant.delay() > 0.0 {
            nyquist_stability(&Series::new(*c, self.plant.as_delayed()), &self.grid)
        } else {
            rational_stability(c, self.plant.rational())
        }
    }

    /// The value and margin of every spec, in order (allocation-free); `Err` when the loop
    /// cannot be analysed on the grid.
    fn spec_values(
        &self,
        c: &StandardPid,
        mut out: impl FnMut(usize, Option<f64>, f64),
    ) -> Result<Option<f64>, Error> {
        let l = Series::new(*c, self.plant.as_delayed());
        let needs_crossings = self.objective == PlantObjective::FlatPhase
            || self.specs.iter().any(|s| {
                matches!(
                    s,
                    PlantSpec::PhaseMargin { .. }
                        | PlantSpec::Crossover { .. }
                        | PlantSpec::FlatPhase { .. }
                )
            });
        let crossings = if needs_crossings {
            Some(self.grid.gain_crossovers(&l)?)
        } else {
            None
        };
        let slice: &[Crossing] = crossings.as_ref().map_or(&[], |c| c.as_slice());
        let wc = slice.first().map(|c| c.omega);
        for (k, spec) in self.specs.iter().enumerate() {
            let missing = -spec.scale();
            let (value, margin) = match *spec {
                PlantSpec::PhaseMargin { min_deg } => {
                    match slice
                        .iter()
                        .map(Crossing::phase_margin_deg)
                        .reduce(f64::min)
                    {
                        Some(pm) => (Some(pm), pm - min_deg),
                        None => (None, missing),
                    }
                }
                PlantSpec::GainMargin { min_db } => match self.worst_gain_margin_db(l)? {
                    Some(gm) => (Some(gm), gm - min_db),
                    // No phase crossover with |L| above the floor (GM > 80 dB, or none at
                    // all): satisfied by one unit of the bound.
                    None => (None, min_db.max(1.0)),
                },
                PlantSpec::Crossover { low, high } => match (slice.first(), slice.last()) {
                    (Some(a), Some(b)) => (Some(a.omega), (a.omega - low).min(high - b.omega)),
                    _ => (None, missing),
                },
                PlantSpec::PeakSensitivity { max } => {
                    let ms = self.grid.sup_sensitivity(&l, self.grid.omega_max())?;
                    (Some(ms.magnitude), max - ms.magnitude)
                }
                PlantSpec::PeakComplementary { max } => {
                    let mt = self
                        .grid
                        .sup_complementary_sensitivity(&l, self.grid.omega_min())?;
                    (Some(mt.magnitude), max - mt.magnitude)
                }
                PlantSpec::NoiseAttenuation { omega_t, max_db } => {
                    let v = self.grid.sup_complementary_sensitivity(&l, omega_t)?.db();
                    (Some(v), max_db - v)
                }
                PlantSpec::DisturbanceRejection { omega_s, max_db } => {
                    let v = self.grid.sup_sensitivity(&l, omega_s)?.db();
                    (Some(v), max_db - v)
                }
                PlantSpec::FlatPhase {
                    decades,
                    max_deviation_deg,
                } => match wc {
                    Some(w) => {
                        let dev = flat_deviation_deg(&l, w, decades);
                        (Some(dev), max_deviation_deg - dev)
                    }
                    None => (None, missing),
                },
            };
            out(k, value, margin);
        }
        Ok(wc)
    }

    /// The smallest gain margin (dB) over the phase crossovers where |L| ≥ 1e-4 (module docs):
    /// freqspec's [`MarginWorkspace::analyze`] (with [`MarginOptions::default`]'s floor) in
    /// per-thread scratch, reserved for the grid, so that an evaluation allocates nothing once
    /// the thread's workspace is warm and a parallel batch gives the bits of a serial one (the
    /// result depends on the loop and the grid only, never on the scratch's history).
    fn worst_gain_margin_db<L: FrequencyResponse>(&self, l: L) -> Result<Option<f64>, Error> {
        let worst = |ws: &mut MarginWorkspace| -> Result<Option<f64>, Error> {
            ws.reserve(&self.grid);
            let m = ws.analyze(&Unchecked(l), &self.grid, MarginOptions::default())?;
            Ok(m.gain_margins_db().map(|(db, _)| db).reduce(f64::min))
        };
        MARGIN_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut ws) => worst(&mut ws),
            // Re-entered on this thread (a loop whose response runs a tuning): fresh storage.
            Err(_) => worst(&mut MarginWorkspace::new()),
        })
    }

    /// The cost of C (no allocation for the flat-phase objective).
    fn cost(&self, c: &StandardPid, wc: Option<f64>) -> Result<f64, Error> {
        match self.objective {
            PlantObjective::FlatPhase => {
                let w = wc.ok_or(Error::Spec(
                    crate::freqspec::FreqSpecError::NoGainCrossover {
                        omega_min: self.grid.omega_min(),
                        omega_max: self.grid.omega_max(),
                    },
                ))?;
                let half = 10f64.powf(0.5 * self.flat_decades);
                let l = Series::new(*c, self.plant.as_delayed());
                Ok(crate::freqspec::analysis::flat_phase_cost(
                    &l,
                    w / half,
                    w * half,
                    self.flat_target,
                )?)
            }
            PlantObjective::LoadIae => self.iae(c, true),
            PlantObjective::StepIae => self.iae(c, false),
            PlantObjective::LoadItae => self.itae(c, true),
            PlantObjective::StepItae => self.itae(c, false),
        }
    }

    /// The metrics of the load (`load`) or setpoint step of the Padé loop, by freqspec's
    /// [`StepWorkspace`] in per-thread scratch sized for the loop's order (no allocation once
    /// warm; the bits of [`load_disturbance_step`](crate::freqspec::load_disturbance_step) /
    /// [`reference_step`](crate::freqspec::reference_step) with
    /// [`TransferFunction::from_pid`], tested); `visit(t, y)` sees every sample.
    fn step_metrics(
        &self,
        c: &StandardPid,
        load: bool,
        visit: impl FnMut(f64, f64),
    ) -> Result<StepMetrics, Error> {
        let p = c.to_parallel();
        // TransferFunction::from_pid's coefficients.
        let (num, den) = ([p.kd(), p.kp(), p.ki()], [p.tf(), 1.0, 0.0]);
        let g = [self.pade_plant.numerator(), self.pade_plant.denominator()];
        let input = if load {
            StepInput::LoadDisturbance
        } else {
            StepInput::Reference
        };
        let order = self.pade_plant.denominator().len() + 1;
        let opts = StepOptions::new();
        let run = |ws: &mut StepWorkspace| {
            ws.reserve(order);
            ws.loop_step(input, [&num, &den], g, &opts, visit)
        };
        Ok(STEP_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut ws) => run(&mut ws),
            Err(_) => run(&mut StepWorkspace::new()),
        })?)
    }

    /// ITAE ∫ t |y − y(∞)| dt of the load (`load`) or setpoint step of the Padé loop over
    /// freqspec's horizon: composite Simpson on pairs of equally spaced samples of the exact
    /// response (the trapezoid on a lone interval), summed as the samples stream past.
    fn itae(&self, c: &StandardPid, load: bool) -> Result<f64, Error> {
        // With integral action y(∞) = 1 for the setpoint step and 0 for the load step; the
        // exact final value of the metrics decides, with a second pass where it differs.
        let guess = if load { 0.0 } else { 1.0 };
        let (sum, m) = self.itae_about(c, load, guess)?;
        if (m.final_value - guess) != 0.0 {
            return Ok(self.itae_about(c, load, m.final_value)?.0);
        }
        Ok(sum)
    }

    /// ∫ t |y − `yf`| dt by the rule of [`PlantTuning::itae`], with the step's metrics.
    fn itae_about(
        &self,
        c: &StandardPid,
        load: bool,
        yf: f64,
    ) -> Result<(f64, StepMetrics), Error> {
        let f = |(t, y): (f64, f64)| t * (y - yf).abs();
        let mut window = [(0.0, 0.0); 3];
        let (mut held, mut sum) = (0usize, 0.0);
        let m = self.step_metrics(c, load, |t, y| {
            window[held] = (t, y);
            held += 1;
            if held == 3 {
                let [a, b, d] = window;
                let h = b.0 - a.0;
                if ((d.0 - b.0) - h).abs() <= 1e-9 * h {
                    sum += h / 3.0 * (f(a) + 4.0 * f(b) + f(d));
                    window[0] = d;
                    held = 1;
                } else {
                    sum += 0.5 * h * (f(a) + f(b));
                    window[0] = b;
                    window[1] = d;
                    held = 2;
                }
            }
        })?;
        if held == 2 {
            let [a, b, _] = window;
            sum += 0.5 * (b.0 - a.0) * (f(a) + f(b));
        }
        Ok((sum, m))
    }

    /// IAE of the load (`load`) or setpoint step of the Padé loop.
    fn iae(&self, c: &StandardPid, load: bool) -> Result<f64, Error> {
        Ok(self.step_metrics(c, load, |_, _| {})?.iae)
    }
}

/// max over the band of |φ(ω) − φ(ωc)|, degrees.
fn flat_deviation_deg<L: FrequencyResponse>(l: &L, wc: f64, decades: f64) -> f64 {
    let p0 = l.phase(wc);
    (0..FLAT_BAND_SAMPLES)
        .map(|i| {
            let t = i as f64 / (FLAT_BAND_SAMPLES - 1) as f64 - 0.5;
            let w = wc * 10f64.powf(decades * t);
            (l.phase(w) - p0).abs().to_degrees()
        })
        .fold(0.0, f64::max)
}

/// Routh–Hurwitz of D_c D + N_c N for C = Kp (Ti Td s² + Ti s + 1)/(Ti s (Tf s + 1)) (any form),
/// allocation-free.
fn rational_stability(c: &StandardPid, g: &TransferFunction) -> Stability {
    let p = c.to_parallel();
    let (kp, ki, kd, tf) = (p.kp(), p.ki(), p.kd(), p.tf());
    let (nc, dc): (&[f64], &[f64]) = if ki > 0.0 {
        (&[kd, kp, ki], &[tf, 1.0, 0.0])
    } else {
        (&[kd, kp], &[tf, 1.0])
    };
    let mut out = [0.0; MAX_PLANT_ORDER + 4];
    // Sum of the two products, aligned at the constant term.
    let la = dc.len() + g.denominator().len() - 1;
    let lb = nc.len() + g.numerator().len() - 1;
    let len = la.max(lb);
    if len > out.len() {
        return Stability::Unknown;
    }
    let mut pa = [0.0; MAX_PLANT_ORDER + 4];
    let mut pb = [0.0; MAX_PLANT_ORDER + 4];
    mul_into(dc, g.denominator(), &mut pa[..la]);
    mul_into(nc, g.numerator(), &mut pb[..lb]);
    for i in 0..len {
        let x = if i < la { pa[la - 1 - i] } else { 0.0 };
        let y = if i < lb { pb[lb - 1 - i] } else { 0.0 };
        out[len - 1 - i] = x + y;
    }
    routh_hurwitz(&out[..len]).unwrap_or(Stability::Unknown)
}

/// p·q (highest power first) into `out` (`out.len() == p.len() + q.len() − 1`).
fn mul_into(p: &[f64], q: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            out[i + j] += a * b;
        }
    }
}

/// One spec's outcome in a [`PlantReport`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpecOutcome {
    /// The spec.
    pub spec: PlantSpec,
    /// Its value (PM deg, GM dB, lowest ωc rad/s, Ms, Mt, (d)/(e) dB, phase deviation deg);
    /// `None` when the loop has no such crossing (module docs).
    pub value: Option<f64>,
    /// The margin in the spec's unit (≥ 0 when it holds).
    pub margin: f64,
    /// Whether it holds with margin ≥ [`FEASIBILITY_MARGIN`] (the optimizer's rule).
    pub satisfied: bool,
}

/// The full analysis of one controller for a [`PlantTuning`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlantReport {
    /// The controller.
    pub controller: StandardPid,
    /// The objective.
    pub objective: PlantObjective,
    /// Its value.
    pub cost: f64,
    /// Every spec with its value and margin, in order.
    pub specs: Vec<SpecOutcome>,
    /// Closed-loop stability as the constraint sees it (Routh, or Nyquist with a delay).
    pub stability: Stability,
    /// freqspec's [`all_margins`] on the problem's grid (every gain and phase margin, Ms, Mt,
    /// delay and disk margins); its `stability` is the field above.
    pub margins: LoopMargins,
    /// IAE of the unit load step at the plant input (Padé loop); `None` without integral action
    /// or for an unstable Padé loop.
    pub load_iae: Option<f64>,
    /// IAE of the unit setpoint step (Padé loop); as `load_iae`.
    pub step_iae: Option<f64>,
}

impl PlantReport {
    /// Every spec and stability hold.
    #[must_use]
    pub fn feasible(&self) -> bool {
        self.stability.is_stable() && self.specs.iter().all(|s| s.satisfied)
    }

    /// The outcome of the spec named `name` ([`PlantSpec::name`]).
    #[must_use]
    pub fn spec(&self, name: &str) -> Option<&SpecOutcome> {
        self.specs.iter().find(|s| s.spec.name() == name)
    }
}

impl TuningReport for PlantReport {
    fn cost(&self) -> f64 {
        self.cost
    }
    fn feasible(&self) -> bool {
        PlantReport::feasible(self)
    }
}

/// The loop C·G with the stability of [`PlantTuning::stability`], for [`all_margins`].
struct CheckedLoop<'a> {
    tuning: &'a PlantTuning,
    controller: StandardPid,
}

impl FrequencyResponse for CheckedLoop<'_> {
    fn response(&self, omega: f64) -> crate::freqspec::Complex64 {
        Series::new(self.controller, self.tuning.plant.as_delayed()).response(omega)
    }
    fn phase(&self, omega: f64) -> f64 {
        Series::new(self.controller, self.tuning.plant.as_delayed()).phase(omega)
    }
    fn magnitude(&self, omega: f64) -> f64 {
        Series::new(self.controller, self.tuning.plant.as_delayed()).magnitude(omega)
    }
}

impl crate::freqspec::ClosedLoopStability for CheckedLoop<'_> {
    fn closed_loop_stability(&self) -> Stability {
        self.tuning.stability(&self.controller)
    }
}

impl TuningObjective<StandardPid> for PlantTuning {
    type Report = PlantReport;

    /// One per spec, then closed-loop stability.
    fn num_constraints(&self) -> usize {
        self.specs.len() + 1
    }

    fn evaluate(&self, controller: &StandardPid, g: &mut [f64]) -> f64 {
        let n = self.specs.len();
        if g.len() != n + 1 {
            return unanalysable(g);
        }
        let specs = &self.specs;
        let wc = self.spec_values(controller, |k, _, margin| {
            g[k] = (FEASIBILITY_MARGIN - margin) / specs[k].scale();
        });
        let Ok(wc) = wc else {
            return unanalysable(g);
        };
        let stability = self.stability(controller);
        g[n] = FEASIBILITY_MARGIN - stability.constraint_margin();
        if !stability.is_stable() && self.objective.is_time_domain() {
            // The step response of an unstable loop has no IAE; Deb's rules rank by violation.
            return f64::INFINITY;
        }
        self.cost(controller, wc).unwrap_or(f64::INFINITY)
    }

    fn report(&self, controller: &StandardPid) -> Result<PlantReport, Error> {
        let mut specs = Vec::with_capacity(self.specs.len());
        let wc = self.spec_values(controller, |k, value, margin| {
            specs.push(SpecOutcome {
                spec: self.specs[k],
                value,
                margin,
                satisfied: margin >= FEASIBILITY_MARGIN,
            });
        })?;
        let stability = self.stability(controller);
        let checked = CheckedLoop {
            tuning: self,
            controller: *controller,
        };
        let margins = all_margins(&checked, &self.grid, MarginOptions::default())?;
        let (load_iae, step_iae) = if self.has_integral(controller) {
            (
                self.iae(controller, true).ok(),
                self.iae(controller, false).ok(),
            )
        } else {
            (None, None)
        };
        let cost = if !stability.is_stable() && self.objective.is_time_domain() {
            f64::INFINITY
        } else {
            self.cost(controller, wc).unwrap_or(f64::INFINITY)
        };
        Ok(PlantReport {
            controller: *controller,
            objective: self.objective,
            cost,
            specs,
            stability,
            margins,
            load_iae,
            step_iae,
        })
    }
}

impl PlantTuning {
    /// Whether C has integral action (the time-domain IAEs are defined).
    fn has_integral(&self, c: &StandardPid) -> bool {
        c.ti().is_finite()
    }
}

/// The tuning problem of a PID of `form` within `bounds` (filter `filter`) for `plant` under
/// `specs`, minimising `objective`, analysed on `grid`: [`PidParameterisation`] ×
/// [`PlantTuning`] as a [`TuningProblem`] (a [`swarm_opt::Problem`]
/// with one constraint per spec and one for stability).
///
/// # Errors
/// As [`PidParameterisation::new`] and [`PlantTuning::new`].
///
/// # Example
/// ```
/// use delta_pid::freqspec::{FrequencyGrid, TransferFunction};
/// use delta_pid::swarm_opt::Problem;
/// use delta_pid::tuning::{
///     FilterRule, PidBox, PidForm, PlantObjective, PlantSpec, TuningPlant, TuningObjective,
///     plant_problem,
/// };
/// // 1/(s + 1) e^{-0.5 s}: minimise the load IAE of a PI under Ms <= 1.6.
/// let plant = TuningPlant::new(TransferFunction::new(&[1.0], &[1.0, 1.0])?, 0.5)?;
/// let p = plant_problem(
///     plant,
///     PidForm::Pi,
///     PidBox::around(1.0, 1.0),
///     FilterRule::Eq23,
///     &[PlantSpec::PeakSensitivity { max: 1.6 }],
///     PlantObjective::LoadIae,
///     FrequencyGrid::new(1e-3, 1e3, 40)?,
/// )?;
/// assert_eq!(p.num_constraints(), 2); // Ms, stability
/// // SIMC's PI (Kc = 1, tau_I = 1): feasible (Ms = 1.5905); the load IAE is at least the
/// // integrated error Ti/Kp = 1 (1.0015: the output dips slightly below zero).
/// let x = [1.0f64.ln(), 1.0f64.ln()];
/// let r = p.report(&x)?;
/// assert!(r.feasible());
/// assert!((r.spec("ms").unwrap().value.unwrap() - 1.5905).abs() < 1e-4);
/// assert!((1.0..1.01).contains(&r.load_iae.unwrap()));
/// # Ok::<(), delta_pid::Error>(())
/// ```
pub fn plant_problem(
    plant: TuningPlant,
    form: PidForm,
    bounds: PidBox,
    filter: FilterRule,
    specs: &[PlantSpec],
    objective: PlantObjective,
    grid: FrequencyGrid,
) -> Result<TuningProblem<PidParameterisation, PlantTuning>, Error> {
    let parameterisation = PidParameterisation::new(form, bounds, filter)?;
    let tuning = PlantTuning::new(plant, form, specs, objective, grid)?;
    Ok(TuningProblem::with(parameterisation, tuning))
}
