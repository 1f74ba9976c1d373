//! The loop specification (a)–(e) of paper section 4.1 and its evaluation: the flat-phase cost
//! (24)/(29) and constraints (25)–(28), after C. A. Monje, B. M. Vinagre, V. Feliu and Y. Chen,
//! "Tuning and auto-tuning of fractional order controllers for industry applications",
//! Control Eng. Pract. 16(7), 798–812 (2008) (the paper's ref. \[15\]).
//!
//! Readings (PAPER-NOTES):
//! * point 11: J = ∫ (φ(ω) − (φm − π))² dω over [ωcg·10^(−b/2), ωcg·10^(b/2)], b = 0.25 decade,
//!   φ continuous in rad, linear dω, φm = the phase-margin bound (45°);
//! * point 12: (25) ωcg ∈ [50, 150] rad/s, (26) PM ≥ 45°, (27) sup_{ω ≥ ωt} |T| ≤ Mt,
//!   (28) sup_{ω ≤ ωs} |S| ≤ Ms, suprema over the half-lines, not the values at ωt, ωs.
//!
//! Conventions for loops the paper does not consider: with several gain crossovers the phase
//! margin and the cost band use the crossover of **smallest** phase margin (MATLAB `margin`'s
//! choice), constraint (25)'s lower bound is checked on the lowest and its upper bound on the
//! highest crossover; a phase margin is meaningful only for a stable closed loop, so closed-loop
//! stability is a sixth constraint; a loop without any gain crossover is an error
//! ([`FreqSpecError::NoGainCrossover`]).

use crate::analysis::{
    FrequencyGrid, complementary_sensitivity, flat_phase_cost, sensitivity, to_db,
};
use crate::error::{FreqSpecError, Result, finite, positive};
use crate::quadrature::GaussLegendre;
use crate::response::{ClosedLoopStability, FrequencyResponse, Stability};
use core::f64::consts::PI;

/// Which constraint a [`Constraint`] is.
///
/// `#[non_exhaustive]`: later specifications (gain margin, peak sensitivities Ms = sup |S| and
/// Mt = sup |T| over all ω, delay margin) add kinds; match with a wildcard arm. The paper's
/// low-frequency |S| bound (e) and high-frequency |T| bound (d) keep the paper's names
/// (disturbance rejection, noise attenuation); they are **not** the peak sensitivities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum ConstraintKind {
    /// (a)/(26): phase margin ≥ φm (degrees).
    PhaseMargin,
    /// (b)/(25), lower: lowest gain crossover ≥ ωcg,low (rad/s).
    #[cfg_attr(feature = "serde", serde(alias = "CrossoverLow"))]
    GainCrossoverLow,
    /// (b)/(25), upper: highest gain crossover ≤ ωcg,high (rad/s).
    #[cfg_attr(feature = "serde", serde(alias = "CrossoverHigh"))]
    GainCrossoverHigh,
    /// (d)/(27), the paper's high-frequency noise attenuation: sup over ω ≥ ωt of |T(jω)| ≤ the
    /// paper's Mt (dB).
    NoiseAttenuation,
    /// (e)/(28), the paper's disturbance rejection: sup over ω ≤ ωs of |S(jω)| ≤ the paper's Ms
    /// (dB) — a low-frequency bound, not the peak sensitivity.
    DisturbanceRejection,
    /// The unity-feedback closed loop is verified stable (dimensionless margin > 0, see
    /// [`Stability::constraint_margin`]).
    ClosedLoopStability,
}

#[allow(non_upper_case_globals)]
impl ConstraintKind {
    /// Former name of [`ConstraintKind::GainCrossoverLow`].
    #[deprecated(note = "renamed to `GainCrossoverLow` (a gain, not a phase, crossover)")]
    pub const CrossoverLow: Self = Self::GainCrossoverLow;
    /// Former name of [`ConstraintKind::GainCrossoverHigh`].
    #[deprecated(note = "renamed to `GainCrossoverHigh` (a gain, not a phase, crossover)")]
    pub const CrossoverHigh: Self = Self::GainCrossoverHigh;
}

impl ConstraintKind {
    /// Every kind this version knows, in the order a [`LoopSpec`]'s report lists those it has.
    /// A slice, so that a new kind does not change its type.
    pub const ALL: &'static [Self] = &[
        Self::PhaseMargin,
        Self::GainCrossoverLow,
        Self::GainCrossoverHigh,
        Self::NoiseAttenuation,
        Self::DisturbanceRejection,
        Self::ClosedLoopStability,
    ];

    /// A short stable name, e.g. `"phase_margin"` (the names written to result files; the two
    /// gain-crossover bounds keep their original `"crossover_low"` / `"crossover_high"`).
    ///
    /// ```
    /// use freqspec::ConstraintKind;
    /// assert_eq!(ConstraintKind::GainCrossoverLow.name(), "crossover_low");
    /// assert_eq!(ConstraintKind::DisturbanceRejection.name(), "disturbance_rejection");
    /// ```
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::PhaseMargin => "phase_margin",
            Self::GainCrossoverLow => "crossover_low",
            Self::GainCrossoverHigh => "crossover_high",
            Self::NoiseAttenuation => "noise_attenuation",
            Self::DisturbanceRejection => "disturbance_rejection",
            Self::ClosedLoopStability => "closed_loop_stability",
        }
    }
}

/// One evaluated constraint: its value, bound and signed margin (positive = satisfied).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Constraint {
    /// Which constraint.
    pub kind: ConstraintKind,
    /// The measured value (unit of the kind).
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// Signed slack: ≥ 0 satisfied, < 0 violated by that much. For stability it is
    /// [`Stability::constraint_margin`]: the loop type's margin when verified stable, strictly
    /// negative otherwise — [`Stability::Unknown`] included.
    pub margin: f64,
}

impl Constraint {
    /// Whether the constraint holds (margin ≥ 0).
    #[must_use]
    pub fn satisfied(&self) -> bool {
        self.margin >= 0.0
    }

    /// The unit in which violations of this constraint are measured: max(|bound|, 1) (degrees
    /// over 45°, rad/s over the bound, dB over |bound|, the stability margin as is).
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.bound.abs().max(1.0)
    }

    /// The violation max(0, −margin) divided by [`Constraint::scale`], so that different units
    /// can be summed.
    #[must_use]
    pub fn normalized_violation(&self) -> f64 {
        let v = if self.satisfied() {
            0.0
        } else {
            (-self.margin).max(f64::MIN_POSITIVE)
        };
        v / self.scale()
    }

    /// The optimizer's inequality value g = (`min_margin` − margin) / [`Constraint::scale`]:
    /// g ≤ 0 exactly when the constraint holds with at least `min_margin` to spare (in the
    /// constraint's own unit). See [`SpecReport::write_constraint_values`].
    ///
    /// ```
    /// use freqspec::{ConstraintKind, LoopSpec, PidLoop};
    /// let r = LoopSpec::paper().evaluate_pid_loop(&PidLoop::from_standard_eq23(1853.4, 1073.7, 0.0413)?)?;
    /// let pm = r.constraint(ConstraintKind::PhaseMargin).unwrap();
    /// // PM 54.9° against 45°: g = (0 − 9.9°)/45°.
    /// assert!((pm.normalized_value(0.0) - -(r.phase_margin_deg - 45.0) / 45.0).abs() < 1e-15);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    #[must_use]
    pub fn normalized_value(&self, min_margin: f64) -> f64 {
        (min_margin - self.margin) / self.scale()
    }
}

/// Capacity of a [`Constraints`] list: room for every kind of [`ConstraintKind`] and those that
/// later specifications add.
pub const MAX_CONSTRAINTS: usize = 16;

/// The evaluated constraints of a [`SpecReport`]: a fixed-capacity list (no allocation), in the
/// order of [`ConstraintKind::ALL`] restricted to the kinds the specification has.
///
/// Dereferences to `[Constraint]` (index it, iterate it, take its `len()`); look a kind up with
/// [`Constraints::get`].
#[derive(Clone, Copy, PartialEq)]
pub struct Constraints {
    items: [Constraint; MAX_CONSTRAINTS],
    len: usize,
}

impl core::fmt::Debug for Constraints {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl Constraints {
    /// A list of the given constraints (at most [`MAX_CONSTRAINTS`], checked at compile time).
    pub(crate) fn from_array<const N: usize>(constraints: [Constraint; N]) -> Self {
        const { assert!(N <= MAX_CONSTRAINTS) };
        let mut items = [Constraint {
            kind: ConstraintKind::ClosedLoopStability,
            value: 0.0,
            bound: 0.0,
            margin: 0.0,
        }; MAX_CONSTRAINTS];
        items[..N].copy_from_slice(&constraints);
        Self { items, len: N }
    }

    /// The constraints as a slice.
    #[must_use]
    pub fn as_slice(&self) -> &[Constraint] {
        &self.items[..self.len]
    }

    /// The constraint of the given kind, `None` if the specification has no such constraint.
    #[must_use]
    pub fn get(&self, kind: ConstraintKind) -> Option<&Constraint> {
        self.as_slice().iter().find(|c| c.kind == kind)
    }
}

impl core::ops::Deref for Constraints {
    type Target = [Constraint];
    fn deref(&self) -> &[Constraint] {
        self.as_slice()
    }
}

impl<'a> IntoIterator for &'a Constraints {
    type Item = &'a Constraint;
    type IntoIter = core::slice::Iter<'a, Constraint>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Constraints {
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        s.collect_seq(self.as_slice())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Constraints {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> core::result::Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Constraints;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "a list of at most {MAX_CONSTRAINTS} constraints")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> core::result::Result<Constraints, A::Error> {
                let mut out = Constraints::from_array([]);
                while let Some(c) = seq.next_element::<Constraint>()? {
                    if out.len == MAX_CONSTRAINTS {
                        return Err(serde::de::Error::invalid_length(out.len + 1, &self));
                    }
                    out.items[out.len] = c;
                    out.len += 1;
                }
                Ok(out)
            }
        }
        d.deserialize_seq(Visitor)
    }
}

/// Everything one evaluation of a [`LoopSpec`] returns. All measured fields are finite.
///
/// `#[non_exhaustive]`: later specifications add measurements (margins, peaks); read the fields,
/// do not construct or destructure the struct exhaustively.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct SpecReport {
    /// The flat-phase cost J of eq. 24 (rad²·rad/s).
    pub cost: f64,
    /// The gain crossover used for the phase margin and the cost band (rad/s).
    pub gain_crossover: f64,
    /// Number of gain crossovers found.
    pub crossover_count: usize,
    /// Phase margin at [`SpecReport::gain_crossover`], from the continuous phase (degrees).
    pub phase_margin_deg: f64,
    /// |T(jωt)| in dB.
    pub t_at_wt_db: f64,
    /// |S(jωs)| in dB.
    pub s_at_ws_db: f64,
    /// sup over ω ≥ ωt of |T(jω)| in dB (spec (d); not the peak Mt over all ω).
    pub t_max_db: f64,
    /// Where that supremum is attained (rad/s).
    pub t_max_omega: f64,
    /// sup over ω ≤ ωs of |S(jω)| in dB (spec (e); not the peak Ms over all ω).
    pub s_max_db: f64,
    /// Where that supremum is attained (rad/s).
    pub s_max_omega: f64,
    /// Closed-loop stability as checked by the loop type.
    pub stability: Stability,
    /// The constraints, in the order of [`ConstraintKind::ALL`] (the kinds the spec has).
    pub constraints: Constraints,
}

impl SpecReport {
    /// All constraints hold. An unverified closed loop ([`Stability::Unknown`]) violates the
    /// stability constraint, so its report is never feasible.
    #[must_use]
    pub fn feasible(&self) -> bool {
        self.constraints.iter().all(Constraint::satisfied)
    }

    /// Sum of the normalised violations (0 when feasible): a scalar for Deb-style ranking.
    #[must_use]
    pub fn total_violation(&self) -> f64 {
        self.constraints
            .iter()
            .map(Constraint::normalized_violation)
            .sum()
    }

    /// The constraint of the given kind, `None` if the specification has none of that kind.
    #[must_use]
    pub fn constraint(&self, kind: ConstraintKind) -> Option<&Constraint> {
        self.constraints.get(kind)
    }

    /// How many values [`SpecReport::write_constraint_values`] writes (the length of the
    /// optimizer's constraint buffer); equal to [`LoopSpec::num_constraints`] of the spec that
    /// made the report.
    #[must_use]
    pub fn num_constraints(&self) -> usize {
        self.constraints.len()
    }

    /// Writes the optimizer's inequality constraints g ≤ 0 into the caller's buffer, one per
    /// constraint in report order: g_k = (`min_margin` − margin_k) / max(|bound_k|, 1)
    /// ([`Constraint::normalized_value`]). So g ≤ 0 everywhere exactly when every constraint
    /// holds with at least `min_margin` to spare in its own unit (degrees, rad/s, dB, the
    /// dimensionless stability margin); normalising by the bound weighs the specs comparably in
    /// a sum of violations (Deb's rules). Since a loop of [`Stability::Unknown`] has a negative
    /// stability margin, it is infeasible here as in [`SpecReport::feasible`].
    /// Does not allocate.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless `min_margin` is finite and ≥ 0;
    /// [`FreqSpecError::BufferLength`] unless `g.len()` is [`SpecReport::num_constraints`].
    ///
    /// ```
    /// use freqspec::{LoopSpec, PidLoop};
    /// let spec = LoopSpec::paper();
    /// let r = spec.evaluate_pid_loop(&PidLoop::from_standard_eq23(1853.4, 1073.7, 0.0413)?)?;
    /// let mut g = [f64::NAN; 6];
    /// assert_eq!(spec.num_constraints(), g.len());
    /// r.write_constraint_values(1e-9, &mut g)?;
    /// assert!(g.iter().all(|&v| v <= 0.0)); // Eq. 32 meets every spec with room to spare
    /// assert!(r.write_constraint_values(1e-9, &mut [0.0; 5]).is_err());
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn write_constraint_values(&self, min_margin: f64, g: &mut [f64]) -> Result<()> {
        if !(min_margin.is_finite() && min_margin >= 0.0) {
            return Err(FreqSpecError::InvalidParameter {
                name: "min_margin",
                value: min_margin,
                requirement: "finite and >= 0",
            });
        }
        if g.len() != self.constraints.len() {
            return Err(FreqSpecError::BufferLength {
                required: self.constraints.len(),
                provided: g.len(),
            });
        }
        for (gk, c) in g.iter_mut().zip(&self.constraints) {
            *gk = c.normalized_value(min_margin);
        }
        Ok(())
    }
}

/// Specs (a)–(e) with the paper's values as defaults ([`LoopSpec::paper`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SpecRepr", into = "SpecRepr")
)]
pub struct LoopSpec {
    pub(crate) phase_margin_deg: f64,
    pub(crate) crossover_low: f64,
    pub(crate) crossover_high: f64,
    pub(crate) band_decades: f64,
    pub(crate) omega_t: f64,
    pub(crate) noise_attenuation_db: f64,
    pub(crate) omega_s: f64,
    pub(crate) disturbance_rejection_db: f64,
    pub(crate) grid: FrequencyGrid,
    // Derived, cached for the hot path.
    pub(crate) derived: Derived,
}

/// Serialized form of a [`LoopSpec`]: the specification values, validated on deserialization.
///
/// Absent fields take the paper's values; unknown fields are refused.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SpecRepr {
    phase_margin_deg: f64,
    crossover_range: [f64; 2],
    band_decades: f64,
    omega_t: f64,
    #[serde(alias = "mt_db")]
    noise_attenuation_db: f64,
    omega_s: f64,
    #[serde(alias = "ms_db")]
    disturbance_rejection_db: f64,
    grid: FrequencyGrid,
}

#[cfg(feature = "serde")]
impl Default for SpecRepr {
    fn default() -> Self {
        LoopSpec::paper().into()
    }
}

#[cfg(feature = "serde")]
impl TryFrom<SpecRepr> for LoopSpec {
    type Error = FreqSpecError;
    fn try_from(r: SpecRepr) -> Result<Self> {
        let grid = FrequencyGrid::new(
            r.grid.omega_min(),
            r.grid.omega_max(),
            r.grid.points_per_decade(),
        )?;
        Ok(LoopSpec::builder()
            .phase_margin_deg(r.phase_margin_deg)?
            .crossover_range(r.crossover_range[0], r.crossover_range[1])?
            .band_decades(r.band_decades)?
            .noise_attenuation(r.omega_t, r.noise_attenuation_db)?
            .disturbance_rejection(r.omega_s, r.disturbance_rejection_db)?
            .grid(grid)
            .build())
    }
}

#[cfg(feature = "serde")]
impl From<LoopSpec> for SpecRepr {
    fn from(s: LoopSpec) -> Self {
        Self {
            phase_margin_deg: s.phase_margin_deg,
            crossover_range: [s.crossover_low, s.crossover_high],
            band_decades: s.band_decades,
            omega_t: s.omega_t,
            noise_attenuation_db: s.noise_attenuation_db,
            omega_s: s.omega_s,
            disturbance_rejection_db: s.disturbance_rejection_db,
            grid: s.grid,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Derived {
    /// φm − π (rad).
    pub(crate) target: f64,
    /// 10^(−b/2), 10^(b/2).
    pub(crate) band_lo: f64,
    pub(crate) band_hi: f64,
    pub(crate) gl: GaussLegendre<{ crate::pid_loop::FAST_GL_POINTS }>,
}

impl Derived {
    fn new(phase_margin_deg: f64, band_decades: f64) -> Self {
        Self {
            target: phase_margin_deg.to_radians() - PI,
            band_lo: 10f64.powf(-0.5 * band_decades),
            band_hi: 10f64.powf(0.5 * band_decades),
            gl: GaussLegendre::new(),
        }
    }
}

impl Default for LoopSpec {
    fn default() -> Self {
        Self::paper()
    }
}

/// Builder for [`LoopSpec`]; every setter validates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSpecBuilder {
    spec: LoopSpec,
}

impl LoopSpec {
    /// The paper's specs (a)–(e): PM ≥ 45°, ωcg ∈ [50, 150] rad/s, band 0.25 decade, ωt = 350 rad/s
    /// with |T| ≤ −15 dB above it, ωs = 10 rad/s with |S| ≤ −15 dB below it, default [`FrequencyGrid`].
    #[must_use]
    pub fn paper() -> Self {
        Self {
            phase_margin_deg: 45.0,
            crossover_low: 50.0,
            crossover_high: 150.0,
            band_decades: 0.25,
            omega_t: 350.0,
            noise_attenuation_db: -15.0,
            omega_s: 10.0,
            disturbance_rejection_db: -15.0,
            grid: FrequencyGrid::default(),
            derived: Derived::new(45.0, 0.25),
        }
    }

    /// A builder starting from [`LoopSpec::paper`].
    #[must_use]
    pub fn builder() -> LoopSpecBuilder {
        LoopSpecBuilder {
            spec: Self::paper(),
        }
    }

    /// (a) Minimum phase margin φm (degrees); also the cost's target φm − π.
    #[must_use]
    pub fn phase_margin_deg(&self) -> f64 {
        self.phase_margin_deg
    }
    /// (b) Admissible gain-crossover interval (rad/s).
    #[must_use]
    pub fn crossover_range(&self) -> [f64; 2] {
        [self.crossover_low, self.crossover_high]
    }
    /// (c) Width of the flat-phase band (decades, centred on ωcg on a log scale).
    #[must_use]
    pub fn band_decades(&self) -> f64 {
        self.band_decades
    }
    /// (d) ωt (rad/s) and the bound on |T| for ω ≥ ωt (dB; the paper's Mt, not the peak of |T|).
    #[must_use]
    pub fn noise_attenuation(&self) -> (f64, f64) {
        (self.omega_t, self.noise_attenuation_db)
    }
    /// (e) ωs (rad/s) and the bound on |S| for ω ≤ ωs (dB; the paper's Ms, not the peak
    /// sensitivity Ms = sup |S| of the robustness literature).
    #[must_use]
    pub fn disturbance_rejection(&self) -> (f64, f64) {
        (self.omega_s, self.disturbance_rejection_db)
    }
    /// How many constraints this specification's [`SpecReport`]s hold (the length of the buffer
    /// [`SpecReport::write_constraint_values`] fills): today always six — (a), (b) low and high,
    /// (d), (e) and closed-loop stability.
    ///
    /// ```
    /// assert_eq!(freqspec::LoopSpec::paper().num_constraints(), 6);
    /// ```
    #[must_use]
    pub fn num_constraints(&self) -> usize {
        SPEC_CONSTRAINTS
    }

    /// The search grid of the general path.
    #[must_use]
    pub fn grid(&self) -> FrequencyGrid {
        self.grid
    }

    /// The flat-phase band [ωcg·10^(−b/2), ωcg·10^(b/2)] (PAPER-NOTES point 11).
    #[must_use]
    pub fn band(&self, gain_crossover: f64) -> [f64; 2] {
        [
            gain_crossover * self.derived.band_lo,
            gain_crossover * self.derived.band_hi,
        ]
    }

    /// The cost's target phase φm − π (rad).
    #[must_use]
    pub fn target_phase(&self) -> f64 {
        self.derived.target
    }

    /// Evaluates any loop L = C·G with the general analysis (grid search plus refinement on
    /// [`LoopSpec::grid`], adaptive quadrature). Allocation-free; for PID × 1/s² prefer the
    /// much faster [`LoopSpec::evaluate_pid_loop`].
    ///
    /// # Errors
    /// [`FreqSpecError::NoGainCrossover`] when |L| never crosses 1 on the grid; the errors of
    /// [`FrequencyGrid`]'s analyses.
    pub fn evaluate<L: FrequencyResponse + ClosedLoopStability + ?Sized>(
        &self,
        l: &L,
    ) -> Result<SpecReport> {
        self.evaluate_on(l, &self.grid, None)
    }

    /// Evaluates a loop as implemented at `sample_rate_hz` — e.g. `Series<`[`crate::Tustin`]`<C>,
    /// `[`crate::ZohPlant`]`>` built at that rate, whose response is L(e^{jωT}) — on the spec's
    /// grid cut at the Nyquist frequency π·fs ([`crate::nyquist_grid`]): the crossings, the
    /// cost band and the suprema (d) (over [ωt, π fs]) and (e) stay below it, and the closed
    /// loop is checked by the Nyquist criterion on the unit circle. Allocation-free.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a rate that is not finite and > 0, for ωt or ωs
    /// not below the Nyquist frequency, and for a gain crossover whose flat-phase band reaches
    /// beyond it (`gain_crossover`); [`FreqSpecError::InvalidRange`] when the grid's lower end is
    /// not below the Nyquist frequency; otherwise as [`LoopSpec::evaluate`].
    ///
    /// ```
    /// use freqspec::{LoopSpec, ROBUST_PID_EQ32, TransferFunction, Tustin, ZohPlant, Series};
    /// let fs = 1000.0;
    /// let plant = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0])?; // 1/s²
    /// let l = Series::new(Tustin::new(ROBUST_PID_EQ32, fs)?, ZohPlant::new(&plant, fs, 0.0)?);
    /// let r = LoopSpec::paper().evaluate_sampled(&l, fs)?;
    /// assert!((r.phase_margin_deg - 52.71).abs() < 0.01); // 54.90° continuous
    /// assert!(r.stability.is_stable());
    /// assert!(LoopSpec::paper().evaluate_sampled(&l, 100.0).is_err()); // ωt = 350 > π·100
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn evaluate_sampled<L: FrequencyResponse + ClosedLoopStability + ?Sized>(
        &self,
        l: &L,
        sample_rate_hz: f64,
    ) -> Result<SpecReport> {
        let nyquist = PI * positive("sample_rate_hz", sample_rate_hz)?;
        for (name, value) in [("omega_t", self.omega_t), ("omega_s", self.omega_s)] {
            if value >= nyquist {
                return Err(FreqSpecError::InvalidParameter {
                    name,
                    value,
                    requirement: "below the Nyquist frequency pi * sample_rate_hz",
                });
            }
        }
        let grid = FrequencyGrid::new(
            self.grid.omega_min(),
            nyquist,
            self.grid.points_per_decade(),
        )?;
        self.evaluate_on(l, &grid, Some(nyquist))
    }

    /// The general evaluation on `grid`; `nyquist` (sampled loops) caps sup |T| and the cost
    /// band at the Nyquist frequency.
    fn evaluate_on<L: FrequencyResponse + ClosedLoopStability + ?Sized>(
        &self,
        l: &L,
        grid: &FrequencyGrid,
        nyquist: Option<f64>,
    ) -> Result<SpecReport> {
        let crossings = grid.gain_crossovers(l)?;
        let worst = crossings
            .worst_phase_margin()
            .ok_or(FreqSpecError::NoGainCrossover {
                omega_min: grid.omega_min(),
                omega_max: grid.omega_max(),
            })?;
        let all = crossings.as_slice();
        let lowest = all[0].omega;
        let highest = all[all.len() - 1].omega;
        let [a, b] = self.band(worst.omega);
        let t_peak = match nyquist {
            None => grid.sup_complementary_sensitivity(l, self.omega_t)?,
            Some(w_n) => {
                if b > w_n {
                    return Err(FreqSpecError::InvalidParameter {
                        name: "gain_crossover",
                        value: worst.omega,
                        requirement: "with its flat-phase band below the Nyquist frequency",
                    });
                }
                grid.sup(
                    self.omega_t,
                    w_n,
                    |w| complementary_sensitivity(l, w).norm(),
                    "|T|",
                )?
            }
        };
        let cost = flat_phase_cost(l, a, b, self.derived.target)?;
        let s_peak = grid.sup_sensitivity(l, self.omega_s)?;
        let t_at = to_db(complementary_sensitivity(l, self.omega_t).norm());
        let s_at = to_db(sensitivity(l, self.omega_s).norm());
        let report = self.report(Measured {
            cost,
            gain_crossover: worst.omega,
            crossover_count: all.len(),
            phase_margin_deg: worst.phase_margin_deg(),
            lowest,
            highest,
            t_at_wt_db: t_at,
            s_at_ws_db: s_at,
            t_max_db: t_peak.db(),
            t_max_omega: t_peak.omega,
            s_max_db: s_peak.db(),
            s_max_omega: s_peak.omega,
            stability: l.closed_loop_stability_on(grid),
        });
        report.check_finite()
    }

    pub(crate) fn report(&self, m: Measured) -> SpecReport {
        let stab = m.stability.constraint_margin();
        SpecReport {
            cost: m.cost,
            gain_crossover: m.gain_crossover,
            crossover_count: m.crossover_count,
            phase_margin_deg: m.phase_margin_deg,
            t_at_wt_db: m.t_at_wt_db,
            s_at_ws_db: m.s_at_ws_db,
            t_max_db: m.t_max_db,
            t_max_omega: m.t_max_omega,
            s_max_db: m.s_max_db,
            s_max_omega: m.s_max_omega,
            stability: m.stability,
            constraints: Constraints::from_array::<SPEC_CONSTRAINTS>([
                Constraint {
                    kind: ConstraintKind::PhaseMargin,
                    value: m.phase_margin_deg,
                    bound: self.phase_margin_deg,
                    margin: m.phase_margin_deg - self.phase_margin_deg,
                },
                Constraint {
                    kind: ConstraintKind::GainCrossoverLow,
                    value: m.lowest,
                    bound: self.crossover_low,
                    margin: m.lowest - self.crossover_low,
                },
                Constraint {
                    kind: ConstraintKind::GainCrossoverHigh,
                    value: m.highest,
                    bound: self.crossover_high,
                    margin: self.crossover_high - m.highest,
                },
                Constraint {
                    kind: ConstraintKind::NoiseAttenuation,
                    value: m.t_max_db,
                    bound: self.noise_attenuation_db,
                    margin: self.noise_attenuation_db - m.t_max_db,
                },
                Constraint {
                    kind: ConstraintKind::DisturbanceRejection,
                    value: m.s_max_db,
                    bound: self.disturbance_rejection_db,
                    margin: self.disturbance_rejection_db - m.s_max_db,
                },
                Constraint {
                    kind: ConstraintKind::ClosedLoopStability,
                    value: stab,
                    bound: 0.0,
                    margin: stab,
                },
            ]),
        }
    }
}

/// Number of constraints of a [`LoopSpec`]'s report (specs (a), (b) low and high, (d), (e),
/// stability).
const SPEC_CONSTRAINTS: usize = 6;

/// Raw measurements from which a [`SpecReport`] is assembled.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Measured {
    pub(crate) cost: f64,
    pub(crate) gain_crossover: f64,
    pub(crate) crossover_count: usize,
    pub(crate) phase_margin_deg: f64,
    pub(crate) lowest: f64,
    pub(crate) highest: f64,
    pub(crate) t_at_wt_db: f64,
    pub(crate) s_at_ws_db: f64,
    pub(crate) t_max_db: f64,
    pub(crate) t_max_omega: f64,
    pub(crate) s_max_db: f64,
    pub(crate) s_max_omega: f64,
    pub(crate) stability: Stability,
}

impl SpecReport {
    /// Errors instead of returning a report with a non-finite field.
    pub(crate) fn check_finite(self) -> Result<Self> {
        let fields = [
            ("cost", self.cost),
            ("gain crossover", self.gain_crossover),
            ("phase margin", self.phase_margin_deg),
            ("|T(j omega_t)|", self.t_at_wt_db),
            ("|S(j omega_s)|", self.s_at_ws_db),
            ("sup |T|", self.t_max_db),
            ("sup |S|", self.s_max_db),
        ];
        for (quantity, v) in fields {
            if !v.is_finite() {
                return Err(FreqSpecError::NonFinite {
                    quantity,
                    omega: self.gain_crossover,
                });
            }
        }
        Ok(self)
    }
}

impl LoopSpecBuilder {
    /// (a) Minimum phase margin in degrees, in (0, 180).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] outside (0, 180).
    pub fn phase_margin_deg(mut self, degrees: f64) -> Result<Self> {
        if !(degrees.is_finite() && degrees > 0.0 && degrees < 180.0) {
            return Err(FreqSpecError::InvalidParameter {
                name: "phase_margin_deg",
                value: degrees,
                requirement: "in (0, 180)",
            });
        }
        self.spec.phase_margin_deg = degrees;
        Ok(self)
    }

    /// (b) Gain-crossover interval [low, high] rad/s, 0 < low ≤ high < ∞.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidRange`].
    pub fn crossover_range(mut self, low: f64, high: f64) -> Result<Self> {
        if !(low.is_finite() && high.is_finite() && low > 0.0 && high >= low) {
            return Err(FreqSpecError::InvalidRange { low, high });
        }
        self.spec.crossover_low = low;
        self.spec.crossover_high = high;
        Ok(self)
    }

    /// (c) Width of the flat-phase band in decades, in (0, 4].
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`].
    pub fn band_decades(mut self, decades: f64) -> Result<Self> {
        if !(decades.is_finite() && decades > 0.0 && decades <= 4.0) {
            return Err(FreqSpecError::InvalidParameter {
                name: "band_decades",
                value: decades,
                requirement: "in (0, 4]",
            });
        }
        self.spec.band_decades = decades;
        Ok(self)
    }

    /// (d) sup over ω ≥ `omega_t` of |T| ≤ `bound_db` (the paper's Mt).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless ωt is finite and > 0 and Mt finite.
    pub fn noise_attenuation(mut self, omega_t: f64, bound_db: f64) -> Result<Self> {
        self.spec.omega_t = positive("omega_t", omega_t)?;
        self.spec.noise_attenuation_db = finite("noise_attenuation_db", bound_db)?;
        Ok(self)
    }

    /// (e) sup over ω ≤ `omega_s` of |S| ≤ `bound_db` (the paper's Ms; not the peak sensitivity).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] unless ωs is finite and > 0 and Ms finite.
    pub fn disturbance_rejection(mut self, omega_s: f64, bound_db: f64) -> Result<Self> {
        self.spec.omega_s = positive("omega_s", omega_s)?;
        self.spec.disturbance_rejection_db = finite("disturbance_rejection_db", bound_db)?;
        Ok(self)
    }

    /// The search grid of the general path (already validated by [`FrequencyGrid::new`]).
    #[must_use]
    pub fn grid(mut self, grid: FrequencyGrid) -> Self {
        self.spec.grid = grid;
        self
    }

    /// The specification.
    #[must_use]
    pub fn build(self) -> LoopSpec {
        let mut spec = self.spec;
        spec.derived = Derived::new(spec.phase_margin_deg, spec.band_decades);
        spec
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PidLoop;

    fn eq32() -> SpecReport {
        LoopSpec::paper()
            .evaluate_pid_loop(&PidLoop::from_standard_eq23(1853.4, 1073.7, 0.0413).unwrap())
            .unwrap()
    }

    #[test]
    fn constraint_values_follow_the_normalisation_from_the_measurements() {
        // Written out from the report's measurements and the paper's bounds, not from the
        // constraint list: g = (δ − margin)/max(|bound|, 1), in the order of ConstraintKind::ALL.
        for (kp, ti, td) in [
            (1853.4, 1073.7, 0.0413),
            (552.8076, 0.0150272, 0.125234),
            (95.2, 1.0, 0.0023),
        ] {
            let r = LoopSpec::paper()
                .evaluate_pid_loop(&PidLoop::from_standard_eq23(kp, ti, td).unwrap())
                .unwrap();
            let lowest = r.constraints[1].value;
            let highest = r.constraints[2].value;
            let stab = r.stability.constraint_margin();
            for delta in [0.0, 1e-9, 0.5] {
                let expected = [
                    (delta - (r.phase_margin_deg - 45.0)) / 45.0,
                    (delta - (lowest - 50.0)) / 50.0,
                    (delta - (150.0 - highest)) / 150.0,
                    (delta - (-15.0 - r.t_max_db)) / 15.0,
                    (delta - (-15.0 - r.s_max_db)) / 15.0,
                    (delta - stab) / 1.0,
                ];
                let mut g = [f64::NAN; 6];
                r.write_constraint_values(delta, &mut g).unwrap();
                // Bit for bit: the optimizer trajectories depend on these values.
                assert_eq!(
                    g.map(f64::to_bits),
                    expected.map(f64::to_bits),
                    "{kp} {ti} {td} {delta}"
                );
                // g ≤ 0 ⇔ margin ≥ δ; with δ = 0 the same verdict as the report.
                if delta == 0.0 {
                    assert_eq!(g.iter().all(|&v| v <= 0.0), r.feasible());
                }
            }
            assert_eq!(
                r.constraints.iter().map(|c| c.kind).collect::<Vec<_>>(),
                ConstraintKind::ALL
            );
            assert_eq!(r.num_constraints(), LoopSpec::paper().num_constraints());
        }
    }

    #[test]
    fn constraint_values_reject_bad_input_and_leave_the_buffer_alone() {
        let r = eq32();
        for bad in [-1e-9, f64::NAN, f64::INFINITY] {
            let mut g = [7.0; 6];
            assert!(matches!(
                r.write_constraint_values(bad, &mut g),
                Err(FreqSpecError::InvalidParameter {
                    name: "min_margin",
                    ..
                })
            ));
            assert_eq!(g.map(f64::to_bits), [7f64.to_bits(); 6]);
        }
        for n in [0, 5, 7] {
            let mut g = vec![7.0; n];
            assert_eq!(
                r.write_constraint_values(1e-9, &mut g),
                Err(FreqSpecError::BufferLength {
                    required: 6,
                    provided: n
                })
            );
            assert!(g.iter().all(|v| v.to_bits() == 7f64.to_bits()));
        }
    }

    #[test]
    fn one_stability_rule() {
        let cases = [
            (Stability::Stable { margin: 0.3 }, Some(0.3_f64)),
            (Stability::Stable { margin: 0.0 }, None),
            (Stability::Stable { margin: -0.2 }, Some(-0.2)),
            (Stability::Stable { margin: f64::NAN }, None),
            (Stability::Unstable { margin: -0.5 }, Some(-0.5)),
            (Stability::Unstable { margin: 0.0 }, None),
            (Stability::Unstable { margin: 0.4 }, None),
            (Stability::Unknown, None),
        ];
        for (s, exact) in cases {
            let m = s.constraint_margin();
            match exact {
                Some(v) => assert_eq!(m.to_bits(), v.to_bits(), "{s:?}"),
                None => assert_eq!(m.to_bits(), (-f64::MIN_POSITIVE).to_bits(), "{s:?}"),
            }
            let verified = matches!(s, Stability::Stable { margin } if margin > 0.0);
            assert_eq!(s.is_stable(), verified, "{s:?}");
            assert_eq!(m > 0.0, verified, "{s:?}");
            // The report's constraint and the optimizer's value agree with it.
            let spec_report = LoopSpec::paper().report(Measured {
                stability: s,
                ..measured_of(&eq32())
            });
            let k = spec_report
                .constraint(ConstraintKind::ClosedLoopStability)
                .unwrap();
            assert_eq!(k.satisfied(), verified, "{s:?}");
            assert_eq!(spec_report.feasible(), verified, "{s:?}");
            let mut g = [0.0; 6];
            spec_report.write_constraint_values(0.0, &mut g).unwrap();
            assert_eq!(g[5] <= 0.0, verified, "{s:?}");
        }
    }

    fn measured_of(r: &SpecReport) -> Measured {
        Measured {
            cost: r.cost,
            gain_crossover: r.gain_crossover,
            crossover_count: r.crossover_count,
            phase_margin_deg: r.phase_margin_deg,
            lowest: r.constraints[1].value,
            highest: r.constraints[2].value,
            t_at_wt_db: r.t_at_wt_db,
            s_at_ws_db: r.s_at_ws_db,
            t_max_db: r.t_max_db,
            t_max_omega: r.t_max_omega,
            s_max_db: r.s_max_db,
            s_max_omega: r.s_max_omega,
            stability: r.stability,
        }
    }

    #[test]
    fn constraint_list_lookup_and_debug() {
        let r = eq32();
        let c = Constraints::from_array([r.constraints[0], r.constraints[4]]);
        assert_eq!(c.len(), 2);
        assert_eq!(
            c.get(ConstraintKind::DisturbanceRejection),
            Some(&r.constraints[4])
        );
        assert_eq!(c.get(ConstraintKind::GainCrossoverLow), None);
        assert_eq!(
            format!("{c:?}"),
            format!("[{:?}, {:?}]", r.constraints[0], r.constraints[4])
        );
        assert!(Constraints::from_array([]).is_empty());
        #[allow(deprecated)]
        let old = ConstraintKind::CrossoverLow;
        assert_eq!(old, ConstraintKind::GainCrossoverLow);
    }
}
