//! Configuration errors. Run-time outcomes (collisions, the AV finishing, …) are not errors:
//! see [`crate::StepOutcome`].

use thiserror::Error;

/// Why a [`crate::ScenarioConfig`] cannot be simulated. Every variant names the field.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A numeric field outside its allowed range.
    #[error("scenario config: {field} = {value} is out of range (expected {expected})")]
    OutOfRange {
        /// Dotted field name, e.g. `drivers.time_headway.sd`.
        field: String,
        /// The value found.
        value: f64,
        /// The allowed range in words.
        expected: String,
    },
    /// A field that is invalid for another reason.
    #[error("scenario config: {field} is invalid: {reason}")]
    Invalid {
        /// Dotted field name.
        field: String,
        /// Why.
        reason: String,
    },
}
