//! Configuration errors (the first range violation of a config).

pub use riskmerge_sensors::ConfigError;
