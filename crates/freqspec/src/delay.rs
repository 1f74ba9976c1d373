//! The pure time delay e^{−sL} as an exact frequency-response element.
//!
//! e^{−jωL} has magnitude 1 and the continuous phase −ωL exactly (no Padé approximation), so a
//! delayed plant is [`Series`]`<`[`TransferFunction`]`, `[`Delay`]`>` ([`DelayedPlant`]) and a
//! loop with a PID is `Series<StandardPid, DelayedPlant>`; the crate's analyses
//! ([`crate::all_margins`], [`crate::nyquist()`]) handle its infinitely many phase crossovers.
//! Reference: K. J. Åström and R. M. Murray, *Feedback Systems*, 2nd ed. (2021), §9.3 (the
//! Nyquist criterion for loops with time delay) and §10.3 (delay margin).

use crate::error::{FreqSpecError, Result};
use crate::response::{FrequencyResponse, Series};
use crate::tf::TransferFunction;
use num_complex::Complex64;

/// e^{−sL}: a dead time of L ≥ 0 seconds.
///
/// ```
/// use freqspec::{Delay, FrequencyResponse};
/// let d = Delay::new(0.25)?;
/// assert_eq!(d.phase(8.0).to_bits(), (-2.0_f64).to_bits()); // −ωL, exactly
/// assert!((d.magnitude(8.0) - 1.0).abs() < 1e-15);
/// assert!(Delay::new(-1.0).is_err());
/// # Ok::<(), freqspec::FreqSpecError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Delay {
    seconds: f64,
}

impl Delay {
    /// A delay of `seconds` (finite, ≥ 0).
    ///
    /// # Errors
    /// [`FreqSpecError::InvalidParameter`] for a negative or non-finite delay.
    pub fn new(seconds: f64) -> Result<Self> {
        if seconds.is_finite() && seconds >= 0.0 {
            Ok(Self { seconds })
        } else {
            Err(FreqSpecError::InvalidParameter {
                name: "delay",
                value: seconds,
                requirement: "finite and >= 0",
            })
        }
    }

    /// The dead time L (s).
    #[must_use]
    pub fn seconds(&self) -> f64 {
        self.seconds
    }
}

impl FrequencyResponse for Delay {
    #[inline]
    fn response(&self, omega: f64) -> Complex64 {
        let (s, c) = (omega * self.seconds).sin_cos();
        Complex64::new(c, -s)
    }
    /// −ωL exactly.
    #[inline]
    fn phase(&self, omega: f64) -> f64 {
        -omega * self.seconds
    }
    #[inline]
    fn magnitude(&self, _omega: f64) -> f64 {
        1.0
    }
}

/// A rational plant with dead time, G(s) = N(s)/D(s) · e^{−sL}.
pub type DelayedPlant = Series<TransferFunction, Delay>;

impl TransferFunction {
    /// This transfer function followed by a dead time of `seconds`: N(s)/D(s) · e^{−sL}.
    ///
    /// # Errors
    /// As [`Delay::new`].
    ///
    /// ```
    /// use freqspec::{FrequencyResponse, TransferFunction};
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.with_delay(0.5)?;
    /// let w = 2.0_f64;
    /// assert!((g.phase(w) - (-w.atan() - 0.5 * w)).abs() < 1e-15);
    /// # Ok::<(), freqspec::FreqSpecError>(())
    /// ```
    pub fn with_delay(self, seconds: f64) -> Result<DelayedPlant> {
        Ok(Series::new(self, Delay::new(seconds)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pure_delay_phase_is_exact_and_continuous() {
        let d = Delay::new(0.37).unwrap();
        for i in 0..400 {
            let w = 10f64.powf(-3.0 + 7.0 * f64::from(i) / 399.0);
            assert_eq!(d.phase(w).to_bits(), (-w * 0.37).to_bits());
            let h = d.response(w);
            // The response is e^{jφ}: same point on the unit circle.
            let e = Complex64::from_polar(1.0, d.phase(w));
            assert!((h - e).norm() < 1e-9 * (1.0 + w * 0.37), "{w}");
        }
    }

    #[test]
    fn bad_delays_are_rejected() {
        for bad in [-1e-12, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Delay::new(bad),
                Err(FreqSpecError::InvalidParameter { name: "delay", .. })
            ));
        }
        assert_eq!(Delay::new(0.0).unwrap().phase(5.0).abs().to_bits(), 0);
    }
}
