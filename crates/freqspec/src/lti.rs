//! Rational loop algebra: negative feedback, closed-loop transfer functions, DC gain, polynomial
//! roots and closed-loop poles.
//!
//! With G = Ng/Dg and H = Nh/Dh, the negative-feedback connection is
//! G/(1 + GH) = Ng·Dh / (Dg·Dh + Ng·Nh) (e.g. K. J. Åström and R. M. Murray, *Feedback Systems*,
//! 2nd ed., Princeton 2021, §9.2); series products are [`TransferFunction::series`]. Common
//! factors sᵏ of numerator and denominator (as produced by a controller without integral action
//! written as (Kd s² + Kp s)/(Tf s² + s)) are cancelled, so that they do not appear as
//! spurious closed-loop poles at the origin; other common factors are kept (a cancelled unstable
//! pole is then correctly reported as a closed-loop pole).
//!
//! Roots are found by the crate's Aberth–Ehrlich iteration with Newton polishing and cluster
//! averaging for multiple roots (O. Aberth, *Math. Comp.* 27 (1973) 339–344), already used for
//! every [`TransferFunction`]'s poles and zeros: it needs no new dependency, finds all roots
//! simultaneously with cubic convergence, and makes conjugate pairs exact. (A companion-matrix
//! eigenvalue solver would need `nalgebra`'s Schur decomposition for the same result.)

use crate::error::{FreqSpecError, Result};
use crate::poly::{complex_roots_desc, horner_desc};
use crate::tf::{TransferFunction, convolve};
use num_complex::Complex64;

/// Sum of two polynomials given highest power first (aligned at the constant term).
pub(crate) fn add_desc(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    add_desc_into(a, b, &mut out);
    out
}

/// [`add_desc`] into `out` (resized).
pub(crate) fn add_desc_into(a: &[f64], b: &[f64], out: &mut Vec<f64>) {
    let n = a.len().max(b.len());
    out.clear();
    out.resize(n, 0.0);
    for (i, c) in a.iter().enumerate() {
        out[n - a.len() + i] += c;
    }
    for (i, c) in b.iter().enumerate() {
        out[n - b.len() + i] += c;
    }
}

/// Removes the common factor sᵏ (common trailing zeros) of a numerator and denominator, highest
/// power first. A zero numerator is left alone.
pub(crate) fn cancel_origin(num: &mut Vec<f64>, den: &mut Vec<f64>) {
    let zeros = |p: &[f64]| p.iter().rev().take_while(|&&c| c == 0.0).count();
    let (zn, zd) = (zeros(num), zeros(den));
    if zn == num.len() || zd == den.len() {
        return;
    }
    let k = zn.min(zd);
    num.truncate(num.len() - k);
    den.truncate(den.len() - k);
}

/// All complex roots of a real polynomial given highest power first (leading zeros are trimmed;
/// roots at the origin are split off exactly). Conjugate pairs are exact, near-real roots real.
///
/// # Errors
/// [`FreqSpecError::InvalidPolynomial`] (`which = "polynomial"`) for an empty, identically zero or
/// non-finite polynomial.
///
/// # Example
/// ```
/// // s² + 2s + 5 = (s + 1 − 2j)(s + 1 + 2j)
/// let r = freqspec::polynomial_roots(&[1.0, 2.0, 5.0])?;
/// assert_eq!(r.len(), 2);
/// assert!(r.iter().all(|z| (z.re + 1.0).abs() < 1e-12 && (z.im.abs() - 2.0).abs() < 1e-12));
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
pub fn polynomial_roots(coefficients: &[f64]) -> Result<Vec<Complex64>> {
    let invalid = |reason| FreqSpecError::InvalidPolynomial {
        which: "polynomial",
        reason,
    };
    if coefficients.iter().any(|c| !c.is_finite()) {
        return Err(invalid("non-finite coefficient"));
    }
    let first = coefficients
        .iter()
        .position(|&c| c != 0.0)
        .ok_or(invalid("empty or identically zero"))?;
    let p = &coefficients[first..];
    let mut end = p.len();
    while end > 1 && p[end - 1] == 0.0 {
        end -= 1;
    }
    let mut roots = complex_roots_desc(&p[..end]);
    roots.extend(core::iter::repeat_n(
        Complex64::new(0.0, 0.0),
        p.len() - end,
    ));
    Ok(roots)
}

/// The negative-feedback connection G/(1 + G·H) of `g` (forward path) and `h` (feedback path).
///
/// # Errors
/// [`FreqSpecError::InvalidPolynomial`] when 1 + G·H ≡ 0 (the denominator vanishes identically,
/// e.g. G = 1, H = −1).
///
/// # Example
/// ```
/// use freqspec::{TransferFunction, feedback};
/// // 1/s with unit feedback: 1/(s + 1).
/// let g = TransferFunction::new(&[1.0], &[1.0, 0.0])?;
/// let h = TransferFunction::new(&[1.0], &[1.0])?;
/// let t = feedback(&g, &h)?;
/// assert_eq!(t.numerator(), &[1.0]);
/// assert_eq!(t.denominator(), &[1.0, 1.0]);
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
pub fn feedback(g: &TransferFunction, h: &TransferFunction) -> Result<TransferFunction> {
    let mut num = convolve(g.numerator(), h.denominator());
    let mut den = add_desc(
        &convolve(g.denominator(), h.denominator()),
        &convolve(g.numerator(), h.numerator()),
    );
    cancel_origin(&mut num, &mut den);
    TransferFunction::new(&num, &den)
}

impl TransferFunction {
    /// The unity negative-feedback closed loop L/(1 + L) (the complementary sensitivity T) of
    /// this loop transfer function L.
    ///
    /// # Errors
    /// As [`feedback`].
    ///
    /// # Example
    /// ```
    /// use freqspec::TransferFunction;
    /// // 4/(s (s + 2)) closes to 4/(s² + 2s + 4): ωn = 2, ζ = 0.5.
    /// let l = TransferFunction::new(&[4.0], &[1.0, 2.0, 0.0])?;
    /// assert_eq!(l.closed_loop()?.denominator(), &[1.0, 2.0, 4.0]);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn closed_loop(&self) -> Result<Self> {
        feedback(self, &Self::new(&[1.0], &[1.0])?)
    }

    /// The steady-state gain H(0) = N(0)/D(0): ±∞ with a pole at the origin (and no zero there),
    /// 0 with a zero there; NaN never (a common factor s is cancelled first).
    #[must_use]
    pub fn dc_gain(&self) -> f64 {
        let zeros = |p: &[f64]| p.iter().rev().take_while(|&&c| c == 0.0).count();
        let (n, d) = (self.numerator(), self.denominator());
        let k = zeros(n).min(zeros(d));
        let n0 = n[n.len() - 1 - k];
        let d0 = d[d.len() - 1 - k];
        n0 / d0
    }

    /// The poles of the unity negative-feedback loop around this loop transfer function L = N/D:
    /// the roots of D + N (after cancelling a common factor sᵏ), conjugate pairs exact.
    ///
    /// # Errors
    /// As [`feedback`] (1 + L ≡ 0).
    ///
    /// # Example
    /// ```
    /// use freqspec::TransferFunction;
    /// // 1/(s³ + 2s² + s) with gain 2 sits on the stability boundary: poles −2 and ±j.
    /// let l = TransferFunction::new(&[2.0], &[1.0, 2.0, 1.0, 0.0])?;
    /// let p = l.closed_loop_poles()?;
    /// assert!(p.iter().any(|z| (z.re + 2.0).abs() < 1e-9 && z.im == 0.0));
    /// assert!(p.iter().filter(|z| z.re.abs() < 1e-9 && (z.im.abs() - 1.0).abs() < 1e-9).count() == 2);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn closed_loop_poles(&self) -> Result<Vec<Complex64>> {
        Ok(self.closed_loop()?.poles().to_vec())
    }

    /// H(s) at a complex point s (Horner; no allocation).
    #[must_use]
    pub fn evaluate(&self, s: Complex64) -> Complex64 {
        horner_desc(self.numerator(), s) / horner_desc(self.denominator(), s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cancel_origin_only_removes_common_powers() {
        let mut n = vec![1.0, 2.0, 0.0];
        let mut d = vec![1.0, 0.0, 0.0, 0.0];
        cancel_origin(&mut n, &mut d);
        assert_eq!((n, d), (vec![1.0, 2.0], vec![1.0, 0.0, 0.0]));
        let mut n = vec![1.0];
        let mut d = vec![1.0, 0.0];
        cancel_origin(&mut n, &mut d);
        assert_eq!((n, d), (vec![1.0], vec![1.0, 0.0]));
    }

    #[test]
    fn degenerate_feedback_is_an_error() {
        let one = TransferFunction::new(&[1.0], &[1.0]).unwrap();
        let minus = TransferFunction::new(&[-1.0], &[1.0]).unwrap();
        assert!(matches!(
            feedback(&one, &minus),
            Err(FreqSpecError::InvalidPolynomial {
                which: "denominator",
                ..
            })
        ));
    }

    #[test]
    fn dc_gain_of_pid_without_integral_cancels_s() {
        // (0.5 s² + 2 s)/(0.1 s² + s) = (0.5 s + 2)/(0.1 s + 1): DC gain 2.
        let c = TransferFunction::new(&[0.5, 2.0, 0.0], &[0.1, 1.0, 0.0]).unwrap();
        assert!((c.dc_gain() - 2.0).abs() < 1e-15);
        let integ = TransferFunction::new(&[1.0], &[1.0, 0.0]).unwrap();
        assert!(integ.dc_gain().is_infinite());
    }
}
