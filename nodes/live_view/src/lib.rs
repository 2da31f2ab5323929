//! The pure part of the `live_view` node: the running suite's topics served over the
//! Foxglove WebSocket protocol (`ws://localhost:8765`), so the Foxglove app or Lichtblick
//! shows the scene and the posteriors while a run goes on, as `foxglove_bridge` does for a
//! ROS 2 system.
//!
//! The node (`src/bin/live_view.rs`, a target of the root package) finds the topics in the
//! DDS graph as the recorder does, reads each raw and forwards every sample unchanged (CDR
//! with its encapsulation header) on one Foxglove channel per topic. What is decided here,
//! with no DDS or network code so that it is unit-tested alone:
//! - [`config`]: the node's parameters ([`LiveViewConfig`], `port`, `host`, …);
//! - [`select`]: which topics are served and each channel's description — `cdr`, `ros2msg`,
//!   the ROS 2 topic and type names and the schema text the recorder writes into bags
//!   (`riskmerge_msgs`, one generator);
//! - [`timing`]: the log time of a sample, the recorder's rule (sim time from `/clock` with
//!   `use_sim_time`);
//! - [`backlog`]: the bounded queue between DDS and the server (drop oldest, counted), so a
//!   slow client never blocks the DDS side.
#![warn(missing_docs)]

pub mod backlog;
pub mod config;
pub mod select;
pub mod timing;

pub use backlog::{Backlog, Limits, SharedBacklog};
pub use config::{LiveViewConfig, ws_url};
pub use select::{ChannelDescription, Scope, describe, wants};
pub use timing::{Stamper, clock_ns};
