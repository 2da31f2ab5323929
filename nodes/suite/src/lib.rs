//! What of the riskmerge node suite over DDS still lives here: the `sim_bridge` and
//! `fault_injector` binaries and their library modules. The shared node runtime (clock,
//! diagnostics, parameter loading, the receive loop, waits, topics, watchdog, errors) is
//! `riskmerge_node`; the perception, risk_assessment, planner and controller binaries live
//! in their node crates.
//!
//! Modules: [`embedded`] (sim_bridge's loading of the simulated sensors' entries),
//! [`boundary`] (plausibility of a `Surroundings` at the reading nodes' boundary),
//! [`lane_change_risk`] (the lane-change risk stage), [`faults`] (the `fault_injector`
//! relay's fault schedule).
#![warn(missing_docs)]

pub mod boundary;
pub mod embedded;
pub mod faults;
pub mod lane_change_risk;
