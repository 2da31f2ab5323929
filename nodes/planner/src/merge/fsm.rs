//! The merge finite-state machine (dissertation Figure 4.3, METHOD.md §7).
//!
//! | from | condition | to | event |
//! |---|---|---|---|
//! | 1 lane keeping | fresh ego in `merge_lane` with ≤ `zone_length_m` of merge lane left (the merging zone) and not merged yet | 2 prepare | `prepare_start` |
//! | 2 prepare | decision cycle due, required inputs fresh, strategy says safe | 3 perform | `maneuver_start` |
//! | 3 perform | centre enters `target_lane` | 3 perform | `lane_crossed` |
//! | 3 perform | settled in `target_lane` (`settle` config) | 1 lane keeping | `maneuver_end` |
//!
//! The strategy is evaluated on the decision cycle (`decision_period_s`, first cycle at the
//! step that enters State 2); a "safe" then passes the kinematic feasibility gate
//! ([`super::feasibility`], **[choice]**, `merge.feasibility`), which needs fresh
//! surroundings for every strategy. **Fail-safe:** the maneuver never starts when a
//! required input (ego and surroundings always, with no stale sensor stream behind them;
//! posteriors for `risk`) is missing, invalid or older than `freshness_cycles ×
//! input_period_s`; the AV then stays in State 2 (IDM in its lane, stopping before the
//! merge-lane end) and `fail_safe` names the input, on every step until a decision cycle
//! decides again.
//! A merge already under way continues (turning back mid-maneuver is not safer); staleness
//! is still reported. A step whose `now` is earlier than the previous one changes nothing.

use crate::config::{ConfigError, CriticalGaps, MergeStrategy, PlannerConfig};
use crate::inputs::{EgoState, Input, InputFault, PlannerInputs, Unusable, fresh};
use crate::output::{
    DecisionRecord, EventKind, FailSafe, FsmState, MergeDecision, MergeState, PlannerEvent,
    PlannerOutput,
};
use crate::timing::{Cycle, SettleTracker};

use super::feasibility::infeasibility;
use super::strategy::{check_risk, gap_rule, risk_rule};

/// The merge FSM with its memory.
#[derive(Debug, Clone)]
pub struct MergeFsm {
    cfg: PlannerConfig,
    state: MergeState,
    cycle: Cycle,
    settle: SettleTracker,
    lane: u32,
    lane_entered: bool,
    merged: bool,
    last_now: Option<f64>,
    state_since: Option<f64>,
    reason: String,
    /// Why the last decision cycle of State 2 could not decide; reported on every step
    /// until a cycle decides again (the diagnostic must not flap between cycles).
    blocked: Option<Unusable>,
}

impl MergeFsm {
    /// A machine in State 1; fails on an invalid configuration.
    pub fn new(cfg: PlannerConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(MergeFsm {
            cycle: Cycle::new(cfg.decision_period_s),
            state: MergeState::LaneKeeping,
            settle: SettleTracker::default(),
            lane: cfg.merge.merge_lane,
            lane_entered: false,
            merged: false,
            last_now: None,
            state_since: None,
            reason: "lane keeping".to_string(),
            blocked: None,
            cfg,
        })
    }

    /// Current state.
    pub fn state(&self) -> MergeState {
        self.state
    }

    /// Replaces the critical gaps (the experiment runner measures them at run time).
    pub fn set_critical_gaps(&mut self, gaps: CriticalGaps) {
        self.cfg.merge.critical_gaps = gaps;
    }

    fn in_zone(&self, e: &EgoState) -> bool {
        let m = &self.cfg.merge;
        !self.merged
            && e.lane == m.merge_lane
            && e.merge_end_distance_m.is_some_and(|d| d <= m.zone_length_m)
    }

    /// Evaluates the strategy and the feasibility gate, or says which input blocks them.
    fn decide(&self, inputs: &PlannerInputs, now: f64) -> Result<MergeDecision, Unusable> {
        let age = self.cfg.max_input_age_s();
        let m = &self.cfg.merge;
        let ego = fresh(Input::Ego, inputs.ego.as_ref(), now, age)?;
        // Every strategy needs fresh, valid surroundings (no stale sensor stream behind them),
        // the risk rule included: its posteriors are only as good as the gaps they came from.
        let around = || fresh(Input::Surroundings, inputs.around.as_ref(), now, age);
        around()?;
        let mut d = match m.strategy {
            MergeStrategy::Risk => {
                let r = fresh(Input::Risk, inputs.risk.as_ref(), now, age)?;
                check_risk(r, around()?, m.risk_threshold).map_err(|e| Unusable {
                    input: Input::Risk,
                    fault: InputFault::Invalid(e),
                })?;
                risk_rule(r, m.risk_threshold)
            }
            s @ (MergeStrategy::Gap50 | MergeStrategy::Gap85) => {
                let pair = if s == MergeStrategy::Gap50 {
                    &m.critical_gaps.gap50
                } else {
                    &m.critical_gaps.gap85
                };
                gap_rule(s, around()?, pair)
            }
        };
        if d.safe && m.feasibility.enabled {
            d.infeasible = infeasibility(ego, around()?, &m.feasibility);
            d.safe = d.infeasible.is_none();
        }
        Ok(d)
    }

    /// One step at time `now` (s).
    pub fn step(&mut self, inputs: &PlannerInputs, now: f64) -> PlannerOutput {
        let mut events = Vec::new();
        let mut decision = None;
        let mut fail_safe = None;
        if self.last_now.is_some_and(|t| now < t) || !now.is_finite() {
            fail_safe = Some(FailSafe::Time { now });
            return self.output(now, events, decision, fail_safe);
        }
        self.last_now = Some(now);
        self.state_since.get_or_insert(now);
        let ego = fresh(
            Input::Ego,
            inputs.ego.as_ref(),
            now,
            self.cfg.max_input_age_s(),
        );
        let ego = match ego {
            Ok(e) => Some(*e),
            Err(r) => {
                fail_safe = Some(FailSafe::Input(r));
                None
            }
        };
        if let (Some(e), MergeState::LaneKeeping | MergeState::Prepare) = (&ego, self.state) {
            self.lane = e.lane;
        }
        let ev = |kind| PlannerEvent { kind, stamp_s: now };
        if self.state == MergeState::LaneKeeping {
            if ego.is_some_and(|e| self.in_zone(&e)) {
                self.state = MergeState::Prepare;
                self.state_since = Some(now);
                self.cycle.start(now);
                events.push(ev(EventKind::PrepareStart));
                self.reason = "entered the merging zone".to_string();
            } else if !self.merged {
                self.reason = "lane keeping".to_string();
            }
        }
        if self.state == MergeState::Prepare && self.cycle.due(now) {
            match self.decide(inputs, now) {
                Ok(d) => {
                    self.reason = d.describe();
                    if d.safe {
                        self.state = MergeState::Perform;
                        self.state_since = Some(now);
                        self.settle.reset();
                        self.lane_entered = false;
                        events.push(ev(EventKind::ManeuverStart));
                    }
                    decision = Some(DecisionRecord::Merge(d));
                    self.blocked = None;
                }
                Err(r) => {
                    self.reason = format!("stay in lane: {r}");
                    self.blocked = Some(r);
                }
            }
        }
        if self.state != MergeState::Prepare {
            self.blocked = None;
        }
        if fail_safe.is_none() {
            fail_safe = self.blocked.clone().map(FailSafe::Input);
        }
        if self.state == MergeState::Perform {
            let target = self.cfg.merge.target_lane;
            if let Some(e) = ego {
                if e.lane == target && !self.lane_entered {
                    self.lane_entered = true;
                    events.push(ev(EventKind::LaneCrossed));
                }
                if self.settle.update(&e, target, &self.cfg.settle, now) {
                    self.state = MergeState::LaneKeeping;
                    self.state_since = Some(now);
                    self.merged = true;
                    self.lane = target;
                    self.cycle.stop();
                    events.push(ev(EventKind::ManeuverEnd));
                    self.reason = "merged: settled in the target lane".to_string();
                } else if !events.iter().any(|x| x.kind == EventKind::ManeuverStart) {
                    self.reason = "performing the merge".to_string();
                }
            } else {
                self.reason = "performing the merge (ego input unavailable)".to_string();
            }
        }
        self.output(now, events, decision, fail_safe)
    }

    fn output(
        &self,
        now: f64,
        events: Vec<PlannerEvent>,
        decision: Option<DecisionRecord>,
        fail_safe: Option<FailSafe>,
    ) -> PlannerOutput {
        let target_lane = match self.state {
            MergeState::Perform => self.cfg.merge.target_lane,
            _ => self.lane,
        };
        PlannerOutput {
            stamp_s: now,
            time_in_state_s: (now - self.state_since.unwrap_or(now)).max(0.0),
            state: FsmState::Merge(self.state),
            target_lane,
            follow_lane: target_lane,
            stop_at_merge_end: self.state != MergeState::Perform
                && target_lane == self.cfg.merge.merge_lane,
            accel_override_mps2: None,
            reason: self.reason.clone(),
            fail_safe,
            events,
            decisions: decision.into_iter().collect(),
        }
    }
}
