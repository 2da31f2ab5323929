//! Configuration errors.

use thiserror::Error;

/// A sensor configuration value outside its allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("sensors config: `{key}` = {value} is not allowed (allowed: {allowed})")]
pub struct ConfigError {
    /// Full dotted key, e.g. `radars.front.max_range_m`.
    pub key: String,
    /// The value found.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

/// Validate any [`riskmerge_params::NodeConfig`] and return its first violation.
pub fn first_violation<C: riskmerge_params::NodeConfig>(cfg: &C) -> Result<(), ConfigError> {
    let mut check = riskmerge_params::Checker::new();
    cfg.validate(&mut check);
    match check.into_violations().into_iter().next() {
        None => Ok(()),
        Some(v) => Err(ConfigError {
            key: v.key,
            value: v.value,
            allowed: v.allowed,
        }),
    }
}
