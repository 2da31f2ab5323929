//! What of the riskmerge node suite over DDS still lives here: the `sim_bridge` and
//! `fault_injector` binaries and their library modules. The shared node runtime (clock,
//! diagnostics, parameter loading, the receive loop, waits, topics, watchdog, errors) is
//! `riskmerge_node`; the perception, risk_assessment, planner and controller binaries live
//! in their node crates.
//!
//! Modules: [`bridge_params`] (sim_bridge's run keys), [`command_watch`] (its real-time
//! command watchdog), [`embedded`] (sim_bridge's loading of the simulated sensors' entries),
//! [`faults`] (the `fault_injector`
//! relay's fault schedule).
#![warn(missing_docs)]

pub mod bridge_params;
pub mod command_watch;
pub mod embedded;
pub mod faults;
