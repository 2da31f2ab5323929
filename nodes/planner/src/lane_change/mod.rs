//! Risk-based lane changing (METHOD.md §8): the three optimisation problems, the
//! gap-selection decision with its TTC trigger, the TTC baseline, and the FSM.

pub mod decision;
pub mod fsm;
pub mod problems;
pub mod types;

pub use decision::{GapChoice, GapDecision, GapRules, GapTtc, gap_ttc, select_gap, ttc_baseline};
pub use fsm::LaneChangeFsm;
pub use problems::{
    downstream_gap, downstream_problem, maneuver, maneuver_problem, upstream_gap, upstream_problem,
};
pub use types::{Kinematics, ProblemParams, Scene, StageOutcome};
