//! Rational transfer functions with real polynomial numerator and denominator.

use crate::error::{FreqSpecError, Result};
use crate::poly::{RootScratch, complex_roots_desc_into, horner_desc_imaginary};
use crate::response::{ClosedLoopStability, FrequencyResponse, Stability, root_phase};
use core::f64::consts::PI;
use num_complex::Complex64;

/// H(s) = N(s)/D(s) with real coefficients, **highest power first** (MATLAB's `tf` convention):
/// `[1.0, 2.0, 1.0, 0.0]` is s³ + 2s² + s.
///
/// All allocation happens in [`TransferFunction::new`], which also computes the poles and zeros
/// (Aberth–Ehrlich) for the continuous phase, and the roots of N + D for the closed-loop
/// stability check. [`FrequencyResponse::response`] is a Horner evaluation, allocation-free.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "TfRepr", into = "TfRepr")
)]
pub struct TransferFunction {
    numerator: Vec<f64>,
    denominator: Vec<f64>,
    zeros: Vec<Complex64>,
    poles: Vec<Complex64>,
    gain_phase: f64,
    stability: Stability,
}

fn trim(which: &'static str, p: &[f64]) -> Result<Vec<f64>> {
    Ok(p[leading_zeros(which, p)?..].to_vec())
}

/// The number of leading zeros of `p`, after [`TransferFunction::new`]'s checks (finite
/// coefficients, not identically zero).
pub(crate) fn leading_zeros(which: &'static str, p: &[f64]) -> Result<usize> {
    if p.iter().any(|c| !c.is_finite()) {
        return Err(FreqSpecError::InvalidPolynomial {
            which,
            reason: "non-finite coefficient",
        });
    }
    p.iter()
        .position(|&c| c != 0.0)
        .ok_or(FreqSpecError::InvalidPolynomial {
            which,
            reason: "empty or identically zero",
        })
}

/// Roots, splitting off exact roots at the origin (trailing zero coefficients) first.
fn roots(p: &[f64]) -> Vec<Complex64> {
    let mut r = Vec::new();
    roots_into(p, &mut RootScratch::default(), &mut r);
    r
}

/// The roots of `roots` into `out` with the storage of `scratch`: the same, bit for bit.
pub(crate) fn roots_into(p: &[f64], scratch: &mut RootScratch, out: &mut Vec<Complex64>) {
    let mut end = p.len();
    while end > 1 && p[end - 1] == 0.0 {
        end -= 1;
    }
    complex_roots_desc_into(&p[..end], scratch, out);
    out.extend(core::iter::repeat_n(
        Complex64::new(0.0, 0.0),
        p.len() - end,
    ));
}

/// Serialized form: the two coefficient lists (roots are recomputed on deserialization).
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct TfRepr {
    numerator: Vec<f64>,
    denominator: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<TfRepr> for TransferFunction {
    type Error = FreqSpecError;
    fn try_from(r: TfRepr) -> Result<Self> {
        Self::new(&r.numerator, &r.denominator)
    }
}

#[cfg(feature = "serde")]
impl From<TransferFunction> for TfRepr {
    fn from(t: TransferFunction) -> Self {
        Self {
            numerator: t.numerator,
            denominator: t.denominator,
        }
    }
}

impl TransferFunction {
    /// Builds N/D from coefficients, highest power first. Leading zeros are trimmed.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidPolynomial`] for an empty, zero or non-finite polynomial,
    /// [`FreqSpecError::ImproperTransferFunction`] when deg N > deg D.
    pub fn new(numerator: &[f64], denominator: &[f64]) -> Result<Self> {
        let num = trim("numerator", numerator)?;
        let den = trim("denominator", denominator)?;
        if num.len() > den.len() {
            return Err(FreqSpecError::ImproperTransferFunction {
                numerator_degree: num.len() - 1,
                denominator_degree: den.len() - 1,
            });
        }
        let zeros = roots(&num);
        let poles = roots(&den);
        let gain_phase = if num[0] / den[0] > 0.0 { 0.0 } else { -PI };
        // Closed-loop characteristic polynomial D + N (aligned at the constant term).
        let mut cl = den.clone();
        let offset = den.len() - num.len();
        for (i, c) in num.iter().enumerate() {
            cl[offset + i] += c;
        }
        let stability = match cl.iter().position(|&c| c != 0.0) {
            // 1 + L ≡ 0: the loop is degenerate.
            None => Stability::Unstable { margin: -1.0 },
            // Constant characteristic polynomial: no closed-loop poles at all.
            Some(first) if first == cl.len() - 1 => Stability::Stable { margin: 1.0 },
            Some(first) => {
                let cl_roots = roots(&cl[first..]);
                let max_re = cl_roots
                    .iter()
                    .map(|r| r.re)
                    .fold(f64::NEG_INFINITY, f64::max);
                let scale = cl_roots.iter().map(|r| r.norm()).fold(0.0_f64, f64::max);
                let margin = if scale > 0.0 { -max_re / scale } else { 0.0 };
                Stability::from_margin(margin)
            }
        };
        Ok(Self {
            numerator: num,
            denominator: den,
            zeros,
            poles,
            gain_phase,
            stability,
        })
    }

    /// Numerator coefficients, highest power first (leading zeros trimmed).
    #[must_use]
    pub fn numerator(&self) -> &[f64] {
        &self.numerator
    }

    /// Denominator coefficients, highest power first (leading zeros trimmed).
    #[must_use]
    pub fn denominator(&self) -> &[f64] {
        &self.denominator
    }

    /// Zeros (roots of N), conjugate pairs exact.
    #[must_use]
    pub fn zeros(&self) -> &[Complex64] {
        &self.zeros
    }

    /// Poles (roots of D), conjugate pairs exact.
    #[must_use]
    pub fn poles(&self) -> &[Complex64] {
        &self.poles
    }

    /// The product `self · other` as a new transfer function (polynomial multiplication).
    ///
    /// # Errors
    /// As [`TransferFunction::new`] (cannot fail for two valid factors).
    pub fn series(&self, other: &Self) -> Result<Self> {
        Self::new(
            &convolve(&self.numerator, &other.numerator),
            &convolve(&self.denominator, &other.denominator),
        )
    }
}

/// Polynomial product (any consistent coefficient order).
pub(crate) fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    convolve_into(a, b, &mut out);
    out
}

/// [`convolve`] into `out` (resized).
pub(crate) fn convolve_into(a: &[f64], b: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.resize(a.len() + b.len() - 1, 0.0);
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
}

impl FrequencyResponse for TransferFunction {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        horner_desc_imaginary(&self.numerator, omega)
            / horner_desc_imaginary(&self.denominator, omega)
    }

    /// Sum of per-root continuous phases (see the trait's convention).
    fn phase(&self, omega: f64) -> f64 {
        let z: f64 = self.zeros.iter().map(|&r| root_phase(r, omega)).sum();
        let p: f64 = self.poles.iter().map(|&r| root_phase(r, omega)).sum();
        self.gain_phase + z - p
    }
}

impl ClosedLoopStability for TransferFunction {
    /// From the roots of N + D, computed at construction: the margin is
    /// −max Re(pole) / max |pole| ∈ [−1, 1].
    fn closed_loop_stability(&self) -> Stability {
        self.stability
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rejects_bad_polynomials() {
        assert!(matches!(
            TransferFunction::new(&[1.0, 0.0, 0.0], &[1.0, 1.0]),
            Err(FreqSpecError::ImproperTransferFunction {
                numerator_degree: 2,
                denominator_degree: 1
            })
        ));
        assert!(matches!(
            TransferFunction::new(&[0.0], &[1.0, 1.0]),
            Err(FreqSpecError::InvalidPolynomial {
                which: "numerator",
                ..
            })
        ));
        assert!(matches!(
            TransferFunction::new(&[1.0], &[f64::NAN, 1.0]),
            Err(FreqSpecError::InvalidPolynomial {
                which: "denominator",
                ..
            })
        ));
    }

    #[test]
    fn phase_agrees_with_wrapped_arg_modulo_two_pi() {
        let tf = TransferFunction::new(&[2.0, -1.0, 3.0], &[1.0, 2.0, 5.0, 1.0, 0.5]).unwrap();
        for i in 0..200 {
            let w = 10f64.powf(-2.0 + 4.0 * f64::from(i) / 199.0);
            let wrapped = tf.response(w).arg();
            let d = (tf.phase(w) - wrapped) / (2.0 * PI);
            assert_relative_eq!(d, d.round(), epsilon = 1e-9);
        }
    }

    #[test]
    fn closed_loop_stability_of_known_loops() {
        // 1/(s^3 + 2 s^2 + s): closed loop s^3 + 2s^2 + s + 1, stable (GM 2).
        let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 1.0, 0.0]).unwrap();
        assert!(l.closed_loop_stability().is_stable());
        // 3/(s^3 + 2 s^2 + s): gain 3 > GM 2 → unstable.
        let l = TransferFunction::new(&[3.0], &[1.0, 2.0, 1.0, 0.0]).unwrap();
        assert!(!l.closed_loop_stability().is_stable());
    }

    #[test]
    fn series_multiplies() {
        let a = TransferFunction::new(&[1.0, 1.0], &[1.0, 0.0, 0.0]).unwrap();
        let b = TransferFunction::new(&[2.0], &[1.0, 3.0]).unwrap();
        let ab = a.series(&b).unwrap();
        let w = 1.7;
        let d = ab.response(w) - a.response(w) * b.response(w);
        assert!(d.norm() < 1e-14);
        assert_eq!(ab.denominator(), &[1.0, 3.0, 0.0, 0.0]);
    }
}
