//! The crate's single error type.

/// Everything that can go wrong in `freqspec`.
///
/// Bad input is reported here rather than by a panic or a silent NaN.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FreqSpecError {
    /// A scalar parameter is outside its admissible set.
    #[error("parameter `{name}` = {value} is invalid: it must be {requirement}")]
    InvalidParameter {
        /// Parameter name (as in the constructor or setter).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy, in words.
        requirement: &'static str,
    },
    /// A polynomial is empty, identically zero or has a non-finite coefficient.
    #[error("{which} polynomial is invalid: {reason}")]
    InvalidPolynomial {
        /// `"numerator"` or `"denominator"`.
        which: &'static str,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// The numerator degree exceeds the denominator degree (the response grows without bound).
    #[error(
        "improper transfer function: numerator degree {numerator_degree} > denominator degree {denominator_degree}"
    )]
    ImproperTransferFunction {
        /// Degree of the numerator.
        numerator_degree: usize,
        /// Degree of the denominator.
        denominator_degree: usize,
    },
    /// A frequency interval is empty, inverted or not finite and positive.
    #[error("invalid frequency range [{low}, {high}] rad/s")]
    InvalidRange {
        /// Lower end (rad/s).
        low: f64,
        /// Upper end (rad/s).
        high: f64,
    },
    /// |L(jω)| never crosses 1 inside the searched range, so no phase margin or flat-phase band exists.
    #[error("no gain crossover of the loop in [{omega_min}, {omega_max}] rad/s")]
    NoGainCrossover {
        /// Lower end of the searched range (rad/s).
        omega_min: f64,
        /// Upper end of the searched range (rad/s).
        omega_max: f64,
    },
    /// A caller-provided buffer has the wrong length.
    #[error("buffer of length {provided} given where {required} values are written")]
    BufferLength {
        /// The length needed.
        required: usize,
        /// The length given.
        provided: usize,
    },
    /// A controller's parameters break the rule of the `controllers` crate.
    #[error("invalid controller: {source}")]
    InvalidController {
        /// The controller crate's error (names the parameter).
        #[from]
        source: controllers::ControllerError,
    },
    /// A frequency response evaluated to a non-finite value.
    #[error("non-finite {quantity} at omega = {omega} rad/s")]
    NonFinite {
        /// What was being computed.
        quantity: &'static str,
        /// Where (rad/s).
        omega: f64,
    },
    /// The frequency grid cannot resolve the loop for the Nyquist criterion (its ends do not
    /// reach the loop's asymptotes, or the winding number is not an integer).
    #[error("the frequency grid cannot resolve the loop at omega = {omega} rad/s: {reason}")]
    UnresolvedLoop {
        /// Where the problem was seen (rad/s).
        omega: f64,
        /// What is wrong, in words.
        reason: &'static str,
    },
    /// A time response was asked of an unstable (or marginally stable) system, or diverged
    /// within the requested horizon.
    #[error("the system is unstable (largest pole real part {max_real_part}); no step response")]
    UnstableLoop {
        /// The largest real part of the poles (≥ −10⁻⁹·|p| for the offending pole).
        max_real_part: f64,
    },
}

/// Shorthand for `Result<T, FreqSpecError>`.
pub type Result<T> = core::result::Result<T, FreqSpecError>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FreqSpecError::InvalidParameter {
            name,
            value,
            requirement: "finite and > 0",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FreqSpecError::InvalidParameter {
            name,
            value,
            requirement: "finite",
        })
    }
}
