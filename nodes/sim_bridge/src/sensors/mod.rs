//! Simulated sensors of the AV (METHOD.md §10: two lane-marking cameras, four radars, one
//! GPS; plus wheel odometry for the AV's own speed) — part of what sim_bridge publishes.
//!
//! The problem: perception must work from what an AV's sensors would report — noisy, at
//! their own rates, sometimes missing, limited in range and field of view — never from the
//! simulator's ground truth. This module turns one ground-truth snapshot
//! ([`VehicleSnapshot`](crate::VehicleSnapshot)s and the [`Road`](crate::Road)) at
//! simulation time `t` into the ROS messages the sensors publish at that instant:
//!
//! - [`camera`]: `riskmerge_msgs/LaneMarking` left and right (markings rule in [`markings`]);
//! - [`radar`]: `radar_msgs/RadarTracks` front, rear, left, right (frames and conventions
//!   there);
//! - [`gps`]: `sensor_msgs/NavSatFix` through the exact WGS84 conversion of
//!   `riskmerge_sensors::geodetic`;
//! - [`odometry`]: `nav_msgs/Odometry` (its twist the measured speed and yaw rate, its
//!   pose the simulator's; [`ExactOdometry`] the noise-free one of ground-truth runs).
//!
//! [`SensorSuite::step`] is called every simulation step; each sensor publishes when its
//! schedule ([`schedule::Schedule`]) is due, drops a message with its dropout probability
//! and adds noise from its own ChaCha8 stream of the sensor-noise seed ([`noise`]). The
//! sensor layout and every parameter and default are `riskmerge_sensors::SensorsConfig`
//! (`config/sensors.param.yaml`), which a deployed perception reads too.

pub mod camera;
pub mod gps;
pub mod markings;
pub mod noise;
pub mod odometry;
pub mod radar;
pub mod schedule;
mod suite;

pub use odometry::ExactOdometry;
pub use riskmerge_sensors::SensorFrame;
pub use suite::SensorSuite;
