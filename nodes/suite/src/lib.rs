//! What of the riskmerge node suite over DDS still lives here: the `sim_bridge` and
//! `fault_injector` binaries and their library modules. The shared node runtime is
//! `riskmerge_node`; the perception, risk_assessment, planner and controller binaries live
//! in their node crates.
//!
//! Modules: [`run_params`] (sim_bridge's `suite.*` run parameters and its loading of the
//! other nodes' entries, transitional), [`gaps`] (the gap strategies' critical gaps,
//! calibrated as `riskmerge experiment` does), [`monitor`] (the run's metrics in
//! `sim_bridge`, as the experiment runner computes them), [`boundary`] (plausibility of a
//! `Surroundings` at the reading nodes' boundary), [`lane_change_risk`] (the lane-change
//! risk stage), [`faults`] (the `fault_injector` relay's fault schedule).
#![warn(missing_docs)]

pub mod boundary;
pub mod faults;
pub mod gaps;
pub mod lane_change_risk;
pub mod monitor;
pub mod run_params;
