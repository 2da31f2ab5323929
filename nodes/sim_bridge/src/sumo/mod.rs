//! SUMO as the traffic backend: [`SumoSim`] runs a scenario on Eclipse SUMO (child process,
//! TraCI over loopback TCP) with the same API and outcome semantics as [`crate::Sim`].
//!
//! - [`net`]: the scenarios' networks / routes generated from [`crate::ScenarioConfig`]
//!   (files in `config/sumo/`, `cargo run -p riskmerge_sim_bridge --example gen_sumo`);
//! - [`traci`] / [`codec`]: a small TraCI client (no crates.io client fits: `traci-rs`
//!   0.2 is EPL-2.0, a single young release; we need a handful of commands);
//! - [`process`]: finding `sumo` and running it so it never outlives us;
//! - [`frame`]: SUMO's coordinates / angles / lane ids to ours.

pub mod codec;
pub mod config;
pub mod error;
pub mod frame;
mod insert;
pub mod net;
pub mod process;
mod queries;
pub mod sim;
pub mod traci;

pub use config::SumoConfig;
pub use error::SumoError;
pub use sim::SumoSim;
