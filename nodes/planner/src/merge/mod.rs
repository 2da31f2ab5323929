//! On-ramp merging: the strategies' decision rules and the FSM that applies them.

pub mod feasibility;
pub mod fsm;
pub mod strategy;

pub use fsm::MergeFsm;
pub use strategy::{gap_rule, risk_rule};
