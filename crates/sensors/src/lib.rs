//! Simulated sensors of the AV (METHOD.md §10: two lane-marking cameras, four radars, one
//! GPS; plus wheel odometry for the AV's own speed).
//!
//! The problem: perception must work from what an AV's sensors would report — noisy, at
//! their own rates, sometimes missing, limited in range and field of view — never from the
//! simulator's ground truth. This crate turns one ground-truth snapshot
//! (`riskmerge_sim_bridge::VehicleSnapshot`s and the [`Road`](riskmerge_sim_bridge::Road)) at simulation
//! time `t` into the ROS messages the sensors publish at that instant:
//!
//! - [`camera`]: `riskmerge_msgs/LaneMarking` left and right (markings rule in [`markings`]);
//! - [`radar`]: `radar_msgs/RadarTracks` front, rear, left, right (frames and conventions
//!   there);
//! - [`gps`]: `sensor_msgs/NavSatFix` through the exact WGS84 conversion of [`geodetic`];
//! - [`odometry`]: `geometry_msgs/TwistStamped` (speed, yaw rate).
//!
//! [`SensorSuite::step`] is called every simulation step; each sensor publishes when its
//! schedule ([`time::Schedule`]) is due, drops a message with its dropout probability and
//! adds noise from its own ChaCha8 stream of the sensor-noise seed ([`noise`]).
//! [`SensorsConfig`] holds every parameter and default (`config/sensors.param.yaml`).
#![warn(missing_docs)]

pub mod camera;
pub mod config;
mod error;
pub mod frames;
pub mod geodetic;
pub mod gps;
pub mod markings;
pub mod noise;
pub mod odometry;
pub mod radar;
mod suite;
pub mod time;

pub use config::{
    CameraConfig, GeoOrigin, GpsConfig, Mount, OdometryConfig, RadarConfig, RadarSet, SensorsConfig,
};
pub use error::{ConfigError, first_violation};
pub use geodetic::LocalFrame;
pub use suite::{SensorFrame, SensorSuite};
