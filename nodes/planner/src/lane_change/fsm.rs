//! The lane-change FSM: idle → gap selection → maneuvering → done (dissertation 3.2.4,
//! 4.2.2, Figures 3.7 and 4.10).
//!
//! | from | condition | to | event |
//! |---|---|---|---|
//! | idle | fresh inputs, AV in `origin_lane`, front vehicle within `trigger.front_gap_m` and slower than `desired − deficit` (t0) | gap selection | `prepare_start` |
//! | gap selection (`risk`) | optimisation cycle: a gap is acceptable and both its TTCs > 3 s (t1) | maneuvering | `maneuver_start` |
//! | gap selection (`ttc`) | decision cycle: TTC to lead and lag both > 3 s | maneuvering | `maneuver_start` |
//! | maneuvering | centre enters `target_lane` (t2) | maneuvering | `lane_crossed` |
//! | maneuvering | settled in `target_lane` (t4) | done | `maneuver_end` |
//!
//! Longitudinal control, exactly as 4.2.2 says for the risk-based strategy: IDM until gap
//! selection provides an acceleration, which then **overrides** IDM; during maneuvering the
//! stage-2 acceleration overrides IDM until the AV crosses the lane marking; from then on
//! IDM (on the target-lane lead). The baseline never overrides IDM.
//!
//! **\[choice\] override hold.** An optimal acceleration is applied from its decision until
//! `min(t*, optimisation_period_s)` later: the plan's own horizon `t*` ends earlier than the
//! next cycle when `t* < 1 s`, and holding it longer would break the gap constraints it was
//! checked against. An acceleration the risk does not depend on (`accel_free`) is not
//! applied; IDM keeps control. Cycles with no acceptable gap clear the override.
//!
//! **Fail-safe:** no cycle decides on a missing, invalid or stale input (ego or
//! surroundings older than `freshness_cycles × input_period_s`, 0.3 s by default — the
//! sensors' rate, not the 1 s optimisation period, sets what "fresh" means): the AV keeps
//! IDM in its lane, the override is cleared, no maneuver starts, and `fail_safe` names the
//! input. Once maneuvering, the lateral move continues.

use crate::risk::{LaneChangeT1, LaneChangeT2};

use crate::config::{ConfigError, LaneChangeStrategy, PlannerConfig};
use crate::inputs::{EgoState, Input, PlannerInputs, SurroundingsView, Unusable, fresh};
use crate::output::{
    DecisionRecord, EventKind, FailSafe, FsmState, LaneChangeDecision, LaneChangeState,
    PlannerEvent, PlannerOutput,
};
use crate::timing::{Cycle, SettleTracker};

use super::decision::{GapRules, select_gap, ttc_baseline};
use super::problems::maneuver;
use super::types::{Kinematics, Scene, StageOutcome};

#[derive(Debug, Clone, Copy)]
struct Hold {
    accel: f64,
    until_s: f64,
}

/// The lane-change FSM with its memory.
#[derive(Debug, Clone)]
pub struct LaneChangeFsm {
    cfg: PlannerConfig,
    t1: LaneChangeT1,
    t2: LaneChangeT2,
    state: LaneChangeState,
    decision_cycle: Cycle,
    opt_cycle: Cycle,
    settle: SettleTracker,
    hold: Option<Hold>,
    lane_entered: bool,
    last_now: Option<f64>,
    state_since: Option<f64>,
    reason: String,
}

impl LaneChangeFsm {
    /// A machine in `idle` with the METHOD.md risk models; fails on an invalid config.
    pub fn new(cfg: PlannerConfig) -> Result<Self, ConfigError> {
        Self::with_models(cfg, LaneChangeT1::default(), LaneChangeT2::default())
    }

    /// As [`LaneChangeFsm::new`] with other model coefficients.
    pub fn with_models(
        cfg: PlannerConfig,
        t1: LaneChangeT1,
        t2: LaneChangeT2,
    ) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(LaneChangeFsm {
            decision_cycle: Cycle::new(cfg.decision_period_s),
            opt_cycle: Cycle::new(cfg.lane_change.optimisation_period_s),
            t1,
            t2,
            state: LaneChangeState::Idle,
            settle: SettleTracker::default(),
            hold: None,
            lane_entered: false,
            last_now: None,
            state_since: None,
            reason: "lane keeping".to_string(),
            cfg,
        })
    }

    /// Current state.
    pub fn state(&self) -> LaneChangeState {
        self.state
    }

    fn triggered(&self, e: &EgoState, a: &SurroundingsView) -> bool {
        let t = &self.cfg.lane_change.trigger;
        e.lane == self.cfg.lane_change.origin_lane
            && a.front.is_some_and(|f| {
                f.gap_m <= t.front_gap_m && f.speed_mps < t.desired_speed_mps - t.speed_deficit_mps
            })
    }

    fn inputs(&self, inputs: &PlannerInputs, now: f64) -> Result<(EgoState, Scene), Unusable> {
        let age = self.cfg.max_input_age_s();
        let e = *fresh(Input::Ego, inputs.ego.as_ref(), now, age)?;
        let around = *fresh(Input::Surroundings, inputs.around.as_ref(), now, age)?;
        let ego = Kinematics {
            speed_mps: e.speed_mps,
            accel_mps2: e.accel_mps2,
            length_m: e.length_m,
        };
        Ok((e, Scene { ego, around }))
    }

    /// Sets the override from a stage outcome decided at `now`.
    fn apply(&mut self, o: &StageOutcome, now: f64) {
        self.hold = match *o {
            StageOutcome::Optimal {
                accel_mps2,
                horizon_s,
                accel_free: false,
                ..
            } => Some(Hold {
                accel: accel_mps2,
                until_s: now + horizon_s.min(self.cfg.lane_change.optimisation_period_s),
            }),
            _ => None,
        };
    }

    /// One step at time `now` (s).
    pub fn step(&mut self, inputs: &PlannerInputs, now: f64) -> PlannerOutput {
        let mut out = Step::default();
        if self.last_now.is_some_and(|t| now < t) || !now.is_finite() {
            out.fail_safe = Some(FailSafe::Time { now });
            return self.output(now, out);
        }
        self.last_now = Some(now);
        self.state_since.get_or_insert(now);
        let fresh_inputs = self.inputs(inputs, now);
        if let Err(r) = &fresh_inputs {
            out.fail_safe = Some(FailSafe::Input(r.clone()));
        }
        let ego = fresh_inputs.as_ref().ok().map(|(e, _)| *e);
        let lc = self.cfg.lane_change;
        if self.state == LaneChangeState::Idle {
            match &fresh_inputs {
                Ok((e, s)) if self.triggered(e, &s.around) => {
                    self.state = LaneChangeState::GapSelection;
                    self.state_since = Some(now);
                    self.opt_cycle.start(now);
                    self.decision_cycle.start(now);
                    out.event(EventKind::PrepareStart, now);
                    self.reason = "slower front vehicle: lane change decided".to_string();
                }
                _ => self.reason = "lane keeping".to_string(),
            }
        }
        if self.state == LaneChangeState::GapSelection {
            let due = match lc.strategy {
                LaneChangeStrategy::Risk => self.opt_cycle.due(now),
                LaneChangeStrategy::Ttc => self.decision_cycle.due(now),
            };
            if due {
                match &fresh_inputs {
                    Err(r) => {
                        self.hold = None;
                        self.reason = format!("keep lane and IDM: {r}");
                    }
                    Ok((_, scene)) => self.select(scene, now, &mut out),
                }
            }
        }
        if self.state == LaneChangeState::Maneuvering {
            if let Some(e) = ego
                && e.lane == lc.target_lane
                && !self.lane_entered
            {
                self.lane_entered = true;
                self.hold = None;
                self.opt_cycle.stop();
                out.event(EventKind::LaneCrossed, now);
                self.reason = "in the target lane: IDM".to_string();
            }
            if lc.strategy == LaneChangeStrategy::Risk
                && !self.lane_entered
                && self.opt_cycle.due(now)
            {
                match &fresh_inputs {
                    Err(r) => {
                        self.hold = None;
                        self.reason = format!("maneuvering on IDM: {r}");
                    }
                    Ok((_, scene)) => self.stage2(scene, now, &mut out),
                }
            }
            if let Some(e) = ego
                && self
                    .settle
                    .update(&e, lc.target_lane, &self.cfg.settle, now)
                && self.lane_entered
            {
                self.state = LaneChangeState::Done;
                self.state_since = Some(now);
                self.hold = None;
                out.event(EventKind::ManeuverEnd, now);
                self.reason = "lane change done: settled in the target lane".to_string();
            }
        }
        if self.hold.is_some_and(|h| now >= h.until_s) {
            self.hold = None;
        }
        self.output(now, out)
    }

    /// One gap-selection cycle (risk) or TTC check (baseline) on fresh inputs.
    fn select(&mut self, scene: &Scene, now: f64, out: &mut Step) {
        let lc = self.cfg.lane_change;
        match lc.strategy {
            LaneChangeStrategy::Risk => {
                let rules = GapRules {
                    risk_threshold: lc.risk_threshold,
                    ttc_threshold_s: lc.ttc_threshold_s,
                };
                let d = select_gap(scene, &lc.problem, &self.t1, &rules);
                match d.chosen_outcome() {
                    Some(o) => self.apply(&o, now),
                    None => self.hold = None,
                }
                self.reason = match (d.chosen, d.start_maneuver) {
                    (None, _) => "no acceptable gap: IDM".to_string(),
                    (Some(g), false) => format!("seeking the {g:?} gap (TTC not yet > threshold)"),
                    (Some(g), true) => format!("{g:?} gap acceptable, TTCs > threshold: maneuver"),
                };
                out.decisions.push(DecisionRecord::LaneChange(
                    LaneChangeDecision::GapSelection(d),
                ));
                if d.start_maneuver {
                    self.begin_maneuver(now, out);
                    self.stage2(scene, now, out);
                }
            }
            LaneChangeStrategy::Ttc => {
                let (ttc, go) = ttc_baseline(scene, lc.ttc_threshold_s);
                out.decisions
                    .push(DecisionRecord::LaneChange(LaneChangeDecision::Ttc {
                        strategy: LaneChangeStrategy::Ttc,
                        ttc,
                        go,
                    }));
                self.reason = if go {
                    "TTC to lead and lag > threshold: maneuver".to_string()
                } else {
                    "waiting for TTC to lead and lag > threshold".to_string()
                };
                if go {
                    self.begin_maneuver(now, out);
                }
            }
        }
    }

    fn begin_maneuver(&mut self, now: f64, out: &mut Step) {
        self.state = LaneChangeState::Maneuvering;
        self.state_since = Some(now);
        self.lane_entered = false;
        self.settle.reset();
        out.event(EventKind::ManeuverStart, now);
    }

    fn stage2(&mut self, scene: &Scene, now: f64, out: &mut Step) {
        let o = maneuver(scene, &self.cfg.lane_change.problem, &self.t2);
        self.apply(&o, now);
        if o == StageOutcome::Infeasible {
            self.reason = "maneuvering: stage 2 infeasible, IDM".to_string();
        }
        out.decisions
            .push(DecisionRecord::LaneChange(LaneChangeDecision::Maneuver(o)));
    }

    fn output(&self, now: f64, s: Step) -> PlannerOutput {
        let lc = &self.cfg.lane_change;
        let lane = match self.state {
            LaneChangeState::Idle | LaneChangeState::GapSelection => lc.origin_lane,
            LaneChangeState::Maneuvering | LaneChangeState::Done => lc.target_lane,
        };
        PlannerOutput {
            stamp_s: now,
            time_in_state_s: (now - self.state_since.unwrap_or(now)).max(0.0),
            state: FsmState::LaneChange(self.state),
            target_lane: lane,
            follow_lane: lane,
            stop_at_merge_end: false,
            accel_override_mps2: self.hold.map(|h| h.accel),
            reason: self.reason.clone(),
            fail_safe: s.fail_safe,
            events: s.events,
            decisions: s.decisions,
        }
    }
}

/// What one step collects before the output is built.
#[derive(Default)]
struct Step {
    events: Vec<PlannerEvent>,
    decisions: Vec<DecisionRecord>,
    fail_safe: Option<FailSafe>,
}

impl Step {
    fn event(&mut self, kind: EventKind, stamp_s: f64) {
        self.events.push(PlannerEvent { kind, stamp_s });
    }
}
