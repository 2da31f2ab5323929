//! The library of the `sim_bridge` and `fault_injector` nodes. Their binaries (`src/bin/`)
//! are targets of the root package `riskmerge`, the ROS 2 package that installs every node
//! executable; the shared node runtime (clock, diagnostics, parameter loading, the receive
//! loop, waits, topics, watchdog, errors) is `riskmerge_node`; the sources of the perception,
//! risk_assessment, planner and controller binaries are in their node crates' `src/bin/`.
//!
//! Modules: [`bridge_params`] (sim_bridge's run keys), [`command_watch`] (its real-time
//! command watchdog), [`embedded`] (sim_bridge's loading of the simulated sensors' entries),
//! [`faults`] (the `fault_injector` relay's fault schedule), [`progress`] (sim_bridge's
//! progress line).
#![warn(missing_docs)]

pub mod bridge_params;
pub mod command_watch;
pub mod embedded;
pub mod faults;
pub mod progress;
