//! The riskmerge node suite over DDS: one process per node, each a thin binary around its
//! crate's stage (the same code the in-process experiment runner calls).
//!
//! The problem: the node libraries (`riskmerge_sim_bridge`, `riskmerge_perception`,
//! `riskmerge_risk_assessment`, `riskmerge_planner`, `riskmerge_control`) are pure step functions on
//! `riskmerge_msgs` messages. This crate wires them to ROS 2 topics with `riskmerge_ros`,
//! with the same parameters, clock, diagnostics, shutdown and bad-input handling in every
//! node, and runs them in two clock modes:
//!
//! - **lockstep**: step k advances only when the controller has answered it. `sim_bridge`
//!   publishes the messages of step k (all stamped t_k), then waits for the
//!   `/control/command` and `/planner/state` stamped t_k; every other node is driven by
//!   message arrival and processes exactly the inputs stamped t_k, publishing outputs
//!   stamped t_k. Each stage therefore runs once per step on the same inputs as in the
//!   in-process runner, so a run is deterministic and identical to it. A node that receives
//!   an input stamp it has already processed re-publishes its cached outputs (sim_bridge
//!   resends step k after `suite.resend_s` without an answer), which heals lost samples at
//!   start-up; no stage ever runs twice for one stamp.
//! - **realtime**: `sim_bridge` steps at `suite.rate_hz` on the wall clock (missed steps
//!   counted and reported) and applies the newest command; the other nodes process each
//!   new input with the newest of their other inputs.
//!
//! Modules: [`topics`] (names and QoS), [`suite_params`] (parameter loading and the shared
//! `suite.*` parameters), [`gaps`] (the gap strategies' critical gaps, calibrated as
//! `riskmerge experiment` does), [`planning`] (the run's planner configuration),
//! [`wait`] (blocking waits on
//! several subscriptions with a timeout), [`lockstep`] (stamp bookkeeping), [`monitor`]
//! (the run's metrics in `sim_bridge`, as the experiment runner computes them),
//! [`watchdog`] (node liveness from `/diagnostics`, in `sim_bridge`), [`faults`] (the
//! `fault_injector` relay's fault schedule).
#![warn(missing_docs)]

pub mod faults;
pub mod gaps;
pub mod lockstep;
pub mod monitor;
pub mod planning;
pub mod runtime;
pub mod suite_params;
pub mod topics;
pub mod wait;
pub mod watchdog;
