//! Merge FSM and lane-change decisions: the pure logic of the planner node.
//!
//! The problem: an autonomous vehicle (AV) must decide *when* to merge from an on-ramp and
//! *which gap, when and how* to change lanes on a freeway, following the risk-based
//! strategies of Jin (2021), restated in `METHOD.md` §7 and §8, and the baselines they are
//! compared with.
//!
//! - [`merge`]: the merge FSM (State 1 lane keeping → 2 prepare → 3 perform) evaluating the
//!   `risk`, `gap50` or `gap85` strategy every decision cycle.
//! - [`lane_change`]: stage 1a (downstream gap), 1b (upstream gap) and 2 (maneuvering) risk
//!   minimisations solved to the exact global optimum ([`bilinear`], [`poly`]), the gap
//!   acceptance and TTC trigger, the TTC baseline, and the lane-change FSM.
//! - [`stage`]: the node's per-cycle logic on `riskmerge_msgs` messages (shared by the DDS
//!   node and the in-process experiment runner).
//! - [`Planner`]: the FSM the configuration selects, `step(&inputs, now) -> output`.
//!
//! Inputs ([`inputs`]) and outputs ([`output`]) are plain serialisable structs; every input
//! stream carries a timestamp and the planner never starts a maneuver on a missing, invalid
//! or stale one. Time is passed in; nothing reads a clock. "No feasible acceleration" and
//! "no safe gap" are outcomes, not errors.
#![warn(missing_docs)]

pub mod bilinear;
pub mod config;
pub mod inputs;
pub mod lane_change;
pub mod merge;
pub mod node_params;
pub mod output;
mod planner;
pub mod poly;
use riskmerge_risk_assessment as risk;
pub mod stage;
pub mod timing;

pub use config::{ConfigError, PlannerConfig};
pub use inputs::{
    EgoState, Hazards, Input, InputFault, Invalid, MergeRiskView, Neighbour, PlannerInputs,
    SideRiskView, Stamped, SurroundingsView, Unusable,
};
pub use output::{EventKind, FailSafe, FsmState, PlannerEvent, PlannerOutput};
pub use planner::Planner;
