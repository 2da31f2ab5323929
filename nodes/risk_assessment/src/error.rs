//! Errors of the risk models. A risky or unknown outcome is a status in the result, not an
//! error; errors are for input that cannot be evaluated.

/// Why a risk could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiskError {
    /// An input was NaN or infinite.
    #[error("input `{input}` is not finite ({value})")]
    NonFinite {
        /// The input's name (CSV column name).
        input: &'static str,
        /// Its value.
        value: f64,
    },
    /// Distribution parameters statrs rejects (normally caught by config validation).
    #[error("invalid distribution {0}")]
    Distribution(String),
    /// The `Surroundings` failed the plausibility check
    /// ([`riskmerge_msgs::checks::check_surroundings`]).
    #[error("{0}")]
    Implausible(#[from] riskmerge_msgs::checks::Implausible),
}

/// Check an input for finiteness, naming it in the error.
pub(crate) fn finite(input: &'static str, value: f64) -> Result<f64, RiskError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RiskError::NonFinite { input, value })
    }
}
