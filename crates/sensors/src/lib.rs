//! The AV's sensor layout as a deployed stack knows it (METHOD.md §10: two lane-marking
//! cameras, four radars, one GPS, wheel odometry): where each sensor is mounted, its frame
//! id, rate, range, field of view and noise figures ([`SensorsConfig`],
//! `config/sensors.param.yaml`), the geodetic origin of the road frame ([`GeoOrigin`],
//! [`geodetic`]), frames, poses and quaternions ([`frames`]), the frames and the ego state
//! as ROS messages (`/tf_static`, `/tf`, `nav_msgs/Odometry`: [`tf`]), the seconds ↔ ROS
//! time conversion ([`time`]) and [`SensorFrame`], the messages of one step.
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
pub mod tf;
pub mod time;

pub use config::{
    CameraConfig, GeoOrigin, GpsConfig, Mount, OdometryConfig, PlanarPose, RadarConfig, RadarSet,
    SensorsConfig,
};
pub use error::{ConfigError, first_violation};
pub use frames::Pose2;
pub use geodetic::LocalFrame;
pub use messages::SensorFrame;
