//! Padé approximants of the time delay e^{−sL}, for the time-domain and pole-based analyses of
//! delayed loops (step responses, closed-loop poles).
//!
//! The diagonal [n/n] approximant (G. A. Baker and P. Graves-Morris, *Padé Approximants*, 2nd ed.,
//! Cambridge University Press 1996, §1.2; the form of MATLAB's `pade`):
//!
//! e^{−sL} ≈ Σₖ (−1)ᵏ cₖ (sL)ᵏ / Σₖ cₖ (sL)ᵏ, k = 0…n, cₖ = (2n − k)! n! / ((2n)! k! (n − k)!),
//!
//! so c₀ = 1 and cₖ₊₁ = cₖ (n − k) / ((2n − k)(k + 1)). The approximant is all-pass (|·| = 1 at
//! every ω, its zeros mirror its poles) and matches the first 2n + 1 Taylor coefficients of the
//! delay; its phase error at low frequency is (n!)² / ((2n)! (2n + 1)!) · (ωL)^{2n+1}.

use crate::error::{FreqSpecError, Result};
use crate::tf::TransferFunction;

/// Largest Padé order accepted by [`TransferFunction::pade`]. Beyond about 10 the coefficients
/// span so many decades that the polynomial roots lose accuracy (MATLAB warns from 10 on). For
/// a PI loop on e^{−0.5 s}/(s + 1), the load-step IAE moves by 8.6e-4 relative from order 6 to 8
/// (`tests/step_response.rs`).
pub const MAX_PADE_ORDER: usize = 12;

/// The Padé coefficients c₀…cₙ of order `n` (lowest power of sL first).
fn pade_coefficients(n: usize) -> Vec<f64> {
    let mut c = Vec::with_capacity(n + 1);
    c.push(1.0);
    for k in 0..n {
        let next = c[k] * (n - k) as f64 / ((2 * n - k) as f64 * (k + 1) as f64);
        c.push(next);
    }
    c
}

impl TransferFunction {
    /// The [n/n] Padé approximant of the delay e^{−s·delay},
    /// Σₖ (−1)ᵏ cₖ (s·delay)ᵏ / Σₖ cₖ (s·delay)ᵏ with cₖ = (2n − k)! n! / ((2n)! k! (n − k)!)
    /// (Baker & Graves-Morris, *Padé Approximants*, §1.2; MATLAB's `pade`), all-pass, with
    /// coefficients highest power first and constant terms equal to 1. Order 0, or a zero delay,
    /// gives the unit transfer function 1/1.
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a negative or non-finite delay (`"delay"`) or an
    /// order above [`MAX_PADE_ORDER`] (`"order"`).
    ///
    /// # Example
    /// ```
    /// use freqspec::TransferFunction;
    /// // Order 1: (1 − sL/2)/(1 + sL/2); with L = 2, (1 − s)/(1 + s).
    /// let p = TransferFunction::pade(2.0, 1)?;
    /// assert_eq!(p.numerator(), &[-1.0, 1.0]);
    /// assert_eq!(p.denominator(), &[1.0, 1.0]);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn pade(delay: f64, order: usize) -> Result<Self> {
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(FreqSpecError::InvalidParameter {
                name: "delay",
                value: delay,
                requirement: "finite and >= 0",
            });
        }
        if order > MAX_PADE_ORDER {
            return Err(FreqSpecError::InvalidParameter {
                name: "order",
                value: order as f64,
                requirement: "at most MAX_PADE_ORDER (12)",
            });
        }
        if order == 0 || delay == 0.0 {
            return Self::new(&[1.0], &[1.0]);
        }
        let c = pade_coefficients(order);
        // Highest power first: coefficient of s^k is c_k L^k.
        let den: Vec<f64> = (0..=order)
            .rev()
            .map(|k| c[k] * delay.powi(k as i32))
            .collect();
        let num: Vec<f64> = (0..=order)
            .rev()
            .map(|k| {
                if k % 2 == 0 {
                    den[order - k]
                } else {
                    -den[order - k]
                }
            })
            .collect();
        Self::new(&num, &den)
    }

    /// `self · e^{−s·delay}` with the delay replaced by its Padé approximant of `order`
    /// ([`TransferFunction::pade`]).
    ///
    /// # Errors
    /// As [`TransferFunction::pade`].
    pub fn with_pade_delay(&self, delay: f64, order: usize) -> Result<Self> {
        self.series(&Self::pade(delay, order)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_of_orders_two_and_three() {
        // [2/2]: 1 ± x/2 + x²/12; [3/3]: 1 ± x/2 + x²/10 ± x³/120.
        let c2 = pade_coefficients(2);
        let c3 = pade_coefficients(3);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
        assert!(close(c2[1], 0.5) && close(c2[2], 1.0 / 12.0));
        assert!(close(c3[1], 0.5) && close(c3[2], 0.1) && close(c3[3], 1.0 / 120.0));
    }
}
