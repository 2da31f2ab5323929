//! Perception of the AV (the pure logic of the `perception` node).
//!
//! The problem: the planner and the risk models need the AV's lane, cross-track and
//! heading error, remaining distance to the merge lane's end, and the lead, lag, lag2,
//! front and following vehicles with bumper-to-bumper gap, speed and acceleration
//! (METHOD.md §10 and "Names of the surrounding vehicles") — but the AV only has its raw
//! sensors: two lane cameras, four radars, GPS and wheel odometry (`riskmerge_sensors`
//! simulates them). This crate estimates those quantities from the sensor messages alone:
//!
//! - [`checks`] / [`rejections`]: every message is checked at the boundary (non-finite or
//!   absurd values, empty or unknown frame ids, stamps going backwards, in the future or
//!   stale, oversized track lists) and rejected with a counted [`Reason`];
//! - [`intake`]: accepted messages → road-frame measurements;
//! - [`ego`]: the AV's longitudinal (GPS + odometry, constant-acceleration Kalman) and
//!   lateral (GPS + cameras against the map's markings, odometry yaw rate: [`lateral`]) state;
//! - [`tracker`]: radar tracks fused over the four radars and over time (gated global
//!   nearest neighbour, constant-acceleration relative filter, so accelerations come from
//!   the track history), aged out when unseen;
//! - [`roles`]: lanes of the tracks and the named neighbours;
//! - [`Perception::step`]: the stage — [`PerceptionInputs`] and `now` in,
//!   `riskmerge_msgs/Surroundings` out, identical in the in-process runner and the node.
#![warn(missing_docs)]

pub mod checks;
pub mod config;
pub mod ego;
mod error;
pub mod inputs;
pub mod intake;
pub mod kalman;
pub mod lateral;
mod perception;
pub mod rejections;
pub mod roles;
pub mod tracker;
pub mod visibility;

pub use config::PerceptionConfig;
pub use error::ConfigError;
pub use inputs::PerceptionInputs;
pub use perception::{OUTPUT_FRAME_ID, Perception};
pub use rejections::{Reason, Rejection, Rejections};
