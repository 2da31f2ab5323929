//! The AV's sensor layout as a deployed stack knows it (METHOD.md §10: two lane-marking
//! cameras, four radars, one GPS, wheel odometry): where each sensor is mounted, its frame
//! id, rate, range, field of view and noise figures ([`SensorsConfig`],
//! `config/sensors.param.yaml`), the geodetic origin of the road frame ([`GeoOrigin`],
//! [`geodetic`]), frame rotations ([`frames`]), the seconds ↔ ROS time conversion
//! ([`time`]) and [`SensorFrame`], the messages of one step.
//!
//! Nothing here simulates: the simulated sensors that turn the simulator's ground truth
//! into these messages live beside the simulator (`riskmerge_sim_bridge::sensors`), so
//! perception links this crate without linking the simulator.
#![warn(missing_docs)]

pub mod config;
mod error;
pub mod frames;
pub mod geodetic;
mod messages;
pub mod time;

pub use config::{
    CameraConfig, GeoOrigin, GpsConfig, Mount, OdometryConfig, RadarConfig, RadarSet, SensorsConfig,
};
pub use error::{ConfigError, first_violation};
pub use geodetic::LocalFrame;
pub use messages::SensorFrame;
