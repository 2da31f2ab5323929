//! What the planner emits each step: plain, serialisable structs.

use serde::{Deserialize, Serialize};

use crate::config::{LaneChangeStrategy, MergeStrategy};
use crate::inputs::Unusable;
use crate::lane_change::{GapDecision, GapTtc, StageOutcome};

/// Merge FSM states (Figure 4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MergeState {
    /// State 1: lane keeping + IDM.
    LaneKeeping,
    /// State 2: prepare for merging (IDM in the merge lane, strategy evaluated).
    Prepare,
    /// State 3: perform merging (MPC to the target lane, IDM on the new lead).
    Perform,
}

impl MergeState {
    /// The dissertation's state number (1, 2, 3).
    pub fn number(self) -> u8 {
        match self {
            MergeState::LaneKeeping => 1,
            MergeState::Prepare => 2,
            MergeState::Perform => 3,
        }
    }
}

/// Lane-change FSM states.
///
/// `number()` gives the `riskmerge_msgs/PlannerState` constants (10–13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaneChangeState {
    /// Lane keeping, no lane change decided yet (before t0).
    Idle,
    /// Gap selection (t0 → t1): stage 1a/1b each optimisation cycle, or the TTC check.
    GapSelection,
    /// Maneuvering (t1 → t4): MPC to the target lane; stage 2 before the marking.
    Maneuvering,
    /// Settled in the target lane.
    Done,
}

impl LaneChangeState {
    /// The `riskmerge_msgs/PlannerState` state constant (`STATE_LC_*`, 10–13).
    pub fn number(self) -> u8 {
        match self {
            LaneChangeState::Idle => 10,
            LaneChangeState::GapSelection => 11,
            LaneChangeState::Maneuvering => 12,
            LaneChangeState::Done => 13,
        }
    }
}

/// The FSM state of either scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FsmState {
    /// Merge scenario.
    Merge(MergeState),
    /// Lane-change scenario.
    LaneChange(LaneChangeState),
}

impl FsmState {
    /// The `riskmerge_msgs/PlannerState` state constant (merge 1–3, lane change 10–13).
    pub fn number(self) -> u8 {
        match self {
            FsmState::Merge(s) => s.number(),
            FsmState::LaneChange(s) => s.number(),
        }
    }
}

/// Event kinds (timestamps of METHOD.md §9's duration metrics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Entered State 2 (merge) or decided to change lanes (t0).
    PrepareStart,
    /// Maneuver started: State 3 (merge) or t1 (lane change).
    ManeuverStart,
    /// The AV's centre entered the target lane (t2, crossing the marking).
    LaneCrossed,
    /// Settled in the target lane (end of the maneuver, t4).
    ManeuverEnd,
}

impl EventKind {
    /// The `riskmerge_msgs/ManeuverEvent` event constant (`EVENT_*`).
    pub fn code(self) -> u8 {
        match self {
            EventKind::PrepareStart => 1,
            EventKind::ManeuverStart => 2,
            EventKind::LaneCrossed => 3,
            EventKind::ManeuverEnd => 4,
        }
    }
}

/// A transition event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlannerEvent {
    /// What happened.
    pub kind: EventKind,
    /// When (s, the step's `now`).
    pub stamp_s: f64,
}

/// The merge strategy's evaluation in one decision cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MergeDecision {
    /// Strategy evaluated.
    pub strategy: MergeStrategy,
    /// Whether it said "safe to merge".
    pub safe: bool,
    /// Risk strategy: lead posterior used (0 when no lead seen).
    pub lead_posterior: Option<f64>,
    /// Risk strategy: lag posterior used (0 when no lag seen).
    pub lag_posterior: Option<f64>,
    /// Gap strategies: lead gap (m); `None` = no lead seen (infinite gap).
    pub lead_gap_m: Option<f64>,
    /// Gap strategies: lag gap (m); `None` = no lag seen.
    pub lag_gap_m: Option<f64>,
    /// Threshold compared against (risk threshold, or critical lead gap).
    pub lead_threshold: f64,
    /// Threshold compared against (risk threshold, or critical lag gap).
    pub lag_threshold: f64,
    /// Set when the strategy said safe but the feasibility gate
    /// ([`crate::merge::feasibility`]) held the merge back: why. `safe` is then false.
    pub infeasible: Option<crate::merge::feasibility::Infeasible>,
}

/// The lane-change module's evaluation in one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaneChangeDecision {
    /// Risk strategy, gap-selection stage.
    GapSelection(GapDecision),
    /// Risk strategy, maneuvering stage (stage 2).
    Maneuver(StageOutcome),
    /// TTC baseline check.
    Ttc {
        /// Strategy (always `ttc`).
        strategy: LaneChangeStrategy,
        /// TTCs to lead and lag.
        ttc: GapTtc,
        /// Whether the change may start.
        go: bool,
    },
}

/// A decision evaluated in this step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DecisionRecord {
    /// Merge strategy.
    Merge(MergeDecision),
    /// Lane-change module.
    LaneChange(LaneChangeDecision),
}

/// Why a planner cycle (or the planner node between cycles) runs fail-safe: no maneuver
/// starts. The `Display` text is the one on `/diagnostics` and in `PlannerState.reason`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "snake_case")]
pub enum FailSafe {
    /// The step's `now` is earlier than the previous one, or not finite: nothing changes.
    #[error("time went backwards or is not finite (now = {now})")]
    Time {
        /// The offending `now` (s).
        now: f64,
    },
    /// A required input is missing, stale, from the future or invalid.
    #[error("{0}")]
    Input(Unusable),
    /// No `Surroundings` at all for longer than the freshness bound, by the node's clock
    /// (no cycle runs to say so; [`crate::stage::PlannerStage::silence`]).
    #[error("surroundings: none for {age_s:.3} s (> {max_age_s:.3} s): staying in lane")]
    Silence {
        /// Time since the last cycle's stamp (s).
        age_s: f64,
        /// The freshness bound (s).
        max_age_s: f64,
    },
}

/// The planner's output for one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannerOutput {
    /// The step's time (s).
    pub stamp_s: f64,
    /// FSM state after the step.
    pub state: FsmState,
    /// Time since the FSM entered `state` (s).
    pub time_in_state_s: f64,
    /// Lane the lateral controller steers to.
    pub target_lane: u32,
    /// Lane whose leader IDM follows.
    pub follow_lane: u32,
    /// True in merge State 2: IDM must also stop before the merge-lane end (virtual
    /// standstill vehicle).
    pub stop_at_merge_end: bool,
    /// Acceleration that overrides IDM (m/s²); `None` = IDM.
    pub accel_override_mps2: Option<f64>,
    /// Human-readable reason for the state and command.
    pub reason: String,
    /// Set when a stale, missing or invalid input blocked a decision (diagnostic hook).
    pub fail_safe: Option<FailSafe>,
    /// Transitions in this step.
    pub events: Vec<PlannerEvent>,
    /// The decisions evaluated in this step, in order (a lane-change cycle that triggers
    /// the maneuver records its gap selection and its first stage-2 solve).
    pub decisions: Vec<DecisionRecord>,
}
