//! The Autoware adapter (the pure logic of the `autoware_adapter` node).
//!
//! The problem: the suite's risk, planner and control nodes read `riskmerge_msgs/Surroundings`
//! (the AV's lane, remaining distance, and lead / lag / front / following / lag2 with gap,
//! speed and acceleration), which the suite's own perception builds from its sensors. A
//! stack that already has localisation and an object tracker — Autoware — should be able
//! to feed them instead. This crate turns Autoware's outputs into `Surroundings`:
//!
//! - the ego state from `/localization/kinematic_state` (`nav_msgs/Odometry`, pose in
//!   `map`, twist in `base_link`) and, when fresh, the acceleration from
//!   `/localization/acceleration` (`geometry_msgs/AccelWithCovarianceStamped`; otherwise
//!   the difference of the last two odometry speeds);
//! - the neighbours from `/perception/object_recognition/objects`
//!   (`autoware_perception_msgs/PredictedObjects`): pose, twist and acceleration of each
//!   object (its initial kinematics; the predicted paths are not read), its footprint from
//!   its shape, its UUID mapped to a `track_id`;
//! - the road from the suite's map file (`riskmerge_map::MapConfig`): the map frame is
//!   taken to be the map file's road frame (x along the road, y to the left, lane k centred
//!   at y = k · lane width) **\[assumption\]**;
//! - the naming of the neighbours is perception's ([`riskmerge_perception::roles`]),
//!   with each object in every lane its footprint overlaps by more than
//!   `lane_overlap_min_m` (the simulator's rule), and gaps bumper to bumper;
//! - [`control`]: the suite's controller command as Autoware's `Control`.
//!
//! Inputs are checked at the boundary like perception's: bounded object and footprint
//! counts, finite values in the stages' plausible ranges, frames checked (objects in the
//! map frame, or in the AV frame and moved into it with the paired odometry pose); the
//! first bad field rejects the message with a [`Rejection`] naming it, and the cycle's
//! surroundings are then unknown (`lane_index = -1`, the input named in
//! `stale_sensors`), on which the planner and the controller fail safe.
#![warn(missing_docs)]

mod adapter;
pub mod config;
pub mod control;
mod error;

pub use adapter::{Adapter, Cycle, OBJECTS_STREAM, ODOMETRY_STREAM, OUTPUT_FRAME_ID, Rejection};
pub use config::AdapterConfig;
pub use control::control_from_ackermann;
pub use error::ConfigError;
