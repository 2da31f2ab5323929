//! Configuration errors (the first range violation of the config or the map).

pub use riskmerge_sensors::ConfigError;
