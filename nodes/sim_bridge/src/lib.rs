//! Freeway traffic simulator for the riskmerge experiments (the pure logic of the
//! `sim_bridge` node).
//!
//! The problem: the AV's merge and lane-change strategies must be evaluated against
//! human-driven traffic that behaves plausibly — heterogeneous IDM car following, MOBIL
//! lane changes, ramp drivers merging by gap acceptance, freeway drivers who sometimes
//! yield — at the demands of METHOD.md §10, while the AV itself is driven from outside
//! (its command integrated through the kinematic bicycle of `riskmerge_dynamics`).
//! Everything is deterministic for a seed: no wall clock, one ChaCha stream per source.
//!
//! - [`road`]: geometry and the lane convention (lane 0 = merge lane, 1..=3 freeway).
//! - [`ScenarioConfig`]: every parameter and its default; [`Sim::new`] validates it.
//! - [`Sim`]: `new(&cfg, seed)` runs the warm-up and inserts the AV; [`Sim::step`] takes an
//!   [`EgoCommand`] and returns a [`StepOutcome`]; queries give ground truth
//!   ([`Sim::vehicles`], [`Sim::leader`], [`Sim::follower`], [`Sim::leaders`]),
//!   [`Sim::accepted_gaps`], [`Sim::detector_counts`], [`Sim::inflow_stats`].
//! - [`TrafficBackend`]: the same interface over the built-in [`Sim`] and SUMO
//!   ([`sumo::SumoSim`], the scenario on Eclipse SUMO over TraCI); [`open_backend`] picks
//!   one by [`BackendKind`].
//! - [`sensors`]: the AV's simulated sensors ([`SensorSuite`]) on the ground truth.
//! - [`localization`]: the AV's frames (`/tf`, `/tf_static`) and, for ground-truth runs, its
//!   exact odometry (`/odom`) ([`Localization`]).
//! - [`scene`]: the road, the vehicles and the AV's risk as `visualization_msgs/MarkerArray`s
//!   (`/scene/road`, `/scene/markers`) for RViz and Foxglove's 3D panel.
#![warn(missing_docs)]

pub mod backend;
mod collision;
pub mod config;
mod detector;
mod driver;
mod ego;
mod error;
mod index;
mod inflow;
mod lateral;
pub mod localization;
mod longitudinal;
mod merging;
mod mobil;
mod outcome;
mod params;
mod queries;
pub mod road;
pub mod scene;
pub mod sensors;
mod sim;
pub mod sumo;
#[cfg(test)]
mod testutil;
mod validate;
mod vehicle;
mod world;

pub use backend::{BackendError, TrafficBackend, open_backend};
pub use collision::Collision;
pub use config::{BackendKind, Condition, ScenarioConfig, ScenarioKind, demand_veh_h_per_lane};
pub use detector::DetectorReading;
pub use ego::{EgoMission, EgoState};
pub use error::ConfigError;
pub use inflow::InflowStats;
pub use localization::{Localization, LocalizationFrame};
pub use merging::AcceptedGap;
pub use outcome::{EgoCommand, StepOutcome};
pub use params::DEFAULTS_NAME;
pub use queries::{LeaderLink, Neighbour};
pub use road::{LaneGeometry, MergeGeometry, OffRoad, Road};
pub use sensors::{ExactOdometry, SensorFrame, SensorSuite};
pub use sim::Sim;
pub use vehicle::{EGO_ID, Origin, VehicleId, VehicleSnapshot};
