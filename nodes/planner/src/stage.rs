//! The planner node's per-cycle logic on wire messages: `Surroundings` + `MergeRisk` +
//! `now` → `PlannerState` + `ManeuverEvent`s (+ the lane-change `LaneChangeRisk`).
//!
//! The DDS node and the in-process experiment runner both call [`PlannerStage::step`] with
//! the latest message of each stream, so both make the same decisions, on good and on bad
//! input alike:
//! - a `Surroundings` failing [`riskmerge_msgs::checks::check_surroundings`] is replaced by
//!   [`riskmerge_msgs::checks::unknown`] (its header, nothing known): the cycle still runs,
//!   fail-safe ("ego: missing"), and [`StageOutput::rejected`] says why;
//! - in real time the node asks [`PlannerStage::silence`] between cycles whether the
//!   surroundings have stopped coming (by the node's clock).
//!
//! Mapping from the messages to [`PlannerInputs`]:
//! - ego: `lane_index` (a negative, unknown lane makes the ego input missing, so the FSM
//!   fails safe), `cross_track_error_m`, `heading_error_rad`, `ego_speed_mps`,
//!   `ego_accel_mps2`, the configured AV length, and `remaining_distance_m` when valid;
//! - neighbours: `lead`, `lag`, `lag2`, `front` where `present`, with their `length_m`;
//!   a length that is not positive (not estimated) becomes `neighbour_length_m`;
//! - merge risk: `vehicle_seen` and `posterior` of each side;
//! - stamps: each input keeps its own header stamp, so staleness is judged as the node
//!   would judge it.
//!
//! **\[choice\] Who publishes the lane-change risk.** The stage-1a/1b/2 optimisations live
//! in this crate (the planner runs them every optimisation cycle); the risk crate cannot
//! call them (this crate depends on it). So the `LaneChangeRisk` message of a cycle
//! ([`StageOutput::lane_change_risk`], `/risk/lane_change`) is built here from the
//! planner's own decision record, carries the same numbers the planner acted on, and is
//! published by the planner node. The message reports the stage the lane change is in
//! (gap selection 1a/1b, maneuvering 2) and the decision it implies; it is `None` in the
//! merge scenario and in lane-change cycles that evaluated no stage.

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::checks::{Implausible, check_surroundings, unknown};
use riskmerge_msgs::riskmerge_msgs::msg::{
    LaneChangeRisk, ManeuverEvent, MergeRisk as MergeRiskMsg, PerceivedVehicle,
    PlannerState as PlannerStateMsg, RiskOptimum, Surroundings as SurroundingsMsg,
};
use riskmerge_msgs::std_msgs::msg::Header;
use serde::{Deserialize, Serialize};

use crate::config::{ConfigError, CriticalGaps, PlannerConfig, Scenario};
use crate::inputs::{
    EgoState, Hazards, MergeRiskView, Neighbour, PlannerInputs, SideRiskView, Stamped,
    SurroundingsView,
};
use crate::lane_change::{GapChoice, GapDecision, GapTtc, StageOutcome};
use crate::output::{DecisionRecord, FailSafe, LaneChangeDecision, PlannerOutput};
use crate::planner::Planner;
use crate::risk::stage::stamp_to_sec;
use crate::risk::ttc;

/// What the stage needs beyond the planner configuration (from the planner node's own
/// parameters, [`crate::node_params::PlannerNodeParams::stage_config`], where each default is written).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageConfig {
    /// The AV's length (m).
    pub ego_length_m: f64,
    /// Length assumed for every perceived vehicle (m).
    pub neighbour_length_m: f64,
    /// `ManeuverEvent.scenario`, e.g. `merge_congested`.
    pub scenario_label: String,
    /// `ManeuverEvent.seed`: the traffic seed of the run.
    pub seed: u64,
}

/// Everything one planner cycle publishes.
#[derive(Debug, Clone, PartialEq)]
pub struct StageOutput {
    /// `/planner/state`.
    pub state: PlannerStateMsg,
    /// Transitions of this cycle (`prepare_start`, `maneuver_start`, ...).
    pub events: Vec<ManeuverEvent>,
    /// Lane-change scenario: the decision of this cycle, when one was evaluated.
    pub lane_change_risk: Option<LaneChangeRisk>,
    /// The planner's own output (decision records, fail-safe reason).
    pub output: PlannerOutput,
    /// Set when the cycle's `Surroundings` failed the plausibility check (it ran on
    /// "nothing known" instead).
    pub rejected: Option<Implausible>,
}

/// The planner node's stage.
#[derive(Debug, Clone)]
pub struct PlannerStage {
    planner: Planner,
    cfg: PlannerConfig,
    stage: StageConfig,
    /// Stamp of the last cycle's `Surroundings` (ns).
    last_input_ns: Option<i64>,
}

/// Nanoseconds of a ROS time (as the node runtime counts them).
fn nanos(t: &Time) -> i64 {
    i64::from(t.sec) * 1_000_000_000 + i64::from(t.nanosec)
}

fn header(stamp: &Time) -> Header {
    Header {
        stamp: stamp.clone(),
        frame_id: String::new(),
    }
}

fn neighbour(p: &PerceivedVehicle, length_m: f64) -> Option<Neighbour> {
    p.present.then_some(Neighbour {
        gap_m: p.gap_m,
        speed_mps: p.speed_mps,
        accel_mps2: p.accel_mps2,
        length_m: if p.length_m > 0.0 && p.length_m.is_finite() {
            p.length_m
        } else {
            length_m
        },
    })
}

impl PlannerStage {
    /// A stage running the FSM of `cfg.scenario`.
    pub fn new(cfg: PlannerConfig, stage: StageConfig) -> Result<Self, ConfigError> {
        Ok(PlannerStage {
            planner: Planner::new(cfg)?,
            cfg,
            stage,
            last_input_ns: None,
        })
    }

    /// Replaces the merge critical gaps (the experiment runner measures them).
    pub fn set_critical_gaps(&mut self, gaps: CriticalGaps) {
        self.cfg.merge.critical_gaps = gaps;
        self.planner.set_critical_gaps(gaps);
    }

    /// The planner inputs the messages stand for.
    pub fn inputs(
        &self,
        s: Option<&SurroundingsMsg>,
        risk: Option<&MergeRiskMsg>,
    ) -> PlannerInputs {
        let len = self.stage.neighbour_length_m;
        let ego = s.and_then(|s| {
            let lane = u32::try_from(s.lane_index).ok()?;
            Some(Stamped::new(
                stamp_to_sec(&s.header.stamp),
                EgoState {
                    lane,
                    lateral_offset_m: s.cross_track_error_m,
                    heading_rad: s.heading_error_rad,
                    speed_mps: s.ego_speed_mps,
                    accel_mps2: s.ego_accel_mps2,
                    length_m: self.stage.ego_length_m,
                    merge_end_distance_m: s
                        .remaining_distance_valid
                        .then_some(s.remaining_distance_m),
                },
            ))
        });
        let around = s.map(|s| {
            Stamped::new(
                stamp_to_sec(&s.header.stamp),
                SurroundingsView {
                    lead: neighbour(&s.lead, len),
                    lag: neighbour(&s.lag, len),
                    lag2: neighbour(&s.lag2, len),
                    front: neighbour(&s.front, len),
                    stale_sensors: u32::try_from(s.stale_sensors.len()).unwrap_or(u32::MAX),
                    hazards: Hazards {
                        far_lead: neighbour(&s.far_lead, len),
                        far_lag: neighbour(&s.far_lag, len),
                        lag_view_m: s.lag_view_limited.then_some(s.lag_view_m),
                    },
                },
            )
        });
        let risk = risk.map(|r| {
            let side = |x: &riskmerge_msgs::riskmerge_msgs::msg::SideRisk| SideRiskView {
                seen: x.vehicle_seen,
                posterior: x.posterior,
            };
            Stamped::new(
                stamp_to_sec(&r.header.stamp),
                MergeRiskView {
                    lead: side(&r.lead),
                    lag: side(&r.lag),
                    threshold: r.threshold,
                },
            )
        });
        PlannerInputs { ego, around, risk }
    }

    /// The freshness bound of the inputs (s): `freshness_cycles × input_period_s`.
    pub fn max_input_age_s(&self) -> f64 {
        self.cfg.max_input_age_s()
    }

    /// Between cycles, at the node's clock `now`: why the planner is blind when the last
    /// cycle's `Surroundings` is older than the freshness bound (no cycle runs to say so
    /// when perception is gone). `quiet_s`: the seconds since the last cycle on the
    /// caller's monotonic clock, in real time (the longer of the two ages counts, so a
    /// `/clock` that stops cannot hide the silence). `None` before the first cycle (the
    /// run has not started) and while they come.
    pub fn silence(&self, now: &Time, quiet_s: Option<f64>) -> Option<FailSafe> {
        let sim_age_s = (nanos(now) - self.last_input_ns?) as f64 * 1e-9;
        let age_s = quiet_s.map_or(sim_age_s, |q| q.max(sim_age_s));
        let max_age_s = self.cfg.max_input_age_s();
        (age_s > max_age_s).then_some(FailSafe::Silence { age_s, max_age_s })
    }

    /// One cycle at `now` with the latest message of each stream (`None`: none yet).
    /// An implausible `Surroundings` is replaced by "nothing known" (see the module docs).
    pub fn step(
        &mut self,
        s: Option<&SurroundingsMsg>,
        risk: Option<&MergeRiskMsg>,
        now: &Time,
    ) -> StageOutput {
        let rejected = s.and_then(|s| check_surroundings(s).err());
        let replaced;
        let s = match (s, &rejected) {
            (Some(s), Some(_)) => {
                replaced = unknown(s);
                Some(&replaced)
            }
            (s, _) => s,
        };
        if let Some(s) = s {
            self.last_input_ns = Some(nanos(&s.header.stamp));
        }
        let inputs = self.inputs(s, risk);
        let out = self.planner.step(&inputs, stamp_to_sec(now));
        let mode = match self.cfg.scenario {
            Scenario::Merge => PlannerStateMsg::MODE_MERGE,
            Scenario::LaneChange => PlannerStateMsg::MODE_LANE_CHANGE,
        };
        // Outputs carry the stamp of the cycle's input (the data they answer); `now` is
        // when they are judged (the node's clock in real time; the same stamp in lockstep
        // and in-process).
        let stamp = s.map_or(now, |s| &s.header.stamp);
        let state = PlannerStateMsg {
            header: header(stamp),
            mode,
            state: out.state.number(),
            strategy: self.cfg.strategy_name().to_string(),
            current_lane: s.map_or(-1, |s| s.lane_index),
            target_lane: i32::try_from(out.target_lane).unwrap_or(i32::MAX),
            has_accel_override: out.accel_override_mps2.is_some(),
            accel_override_mps2: out.accel_override_mps2.unwrap_or(0.0),
            reason: out.reason.clone(),
            time_in_state_s: out.time_in_state_s,
        };
        let events = out
            .events
            .iter()
            .map(|e| ManeuverEvent {
                header: header(stamp),
                event: e.kind.code(),
                scenario: self.stage.scenario_label.clone(),
                strategy: self.cfg.strategy_name().to_string(),
                seed: self.stage.seed,
                other_vehicle_id: 0,
                detail: out.reason.clone(),
            })
            .collect();
        let lane_change_risk = self.lane_change_risk(&out, s, stamp);
        StageOutput {
            state,
            events,
            lane_change_risk,
            output: out,
            rejected,
        }
    }

    fn lane_change_risk(
        &self,
        out: &PlannerOutput,
        s: Option<&SurroundingsMsg>,
        stamp: &Time,
    ) -> Option<LaneChangeRisk> {
        let lc = &self.cfg.lane_change;
        let mut msg = LaneChangeRisk {
            header: header(stamp),
            threshold: lc.risk_threshold,
            ttc_threshold_s: lc.ttc_threshold_s,
            risk_status: s.is_some_and(|s| risk_status(s, lc.ttc_threshold_s)),
            ..LaneChangeRisk::default()
        };
        let mut any = false;
        for d in &out.decisions {
            let DecisionRecord::LaneChange(d) = d else {
                continue;
            };
            any = true;
            match d {
                LaneChangeDecision::GapSelection(g) => fill_gap(&mut msg, g),
                LaneChangeDecision::Maneuver(o) => {
                    msg.stage = LaneChangeRisk::STAGE_MANEUVERING;
                    msg.maneuver = optimum(o, lc.risk_threshold);
                    msg.t2_risk = o.risk().unwrap_or(0.0);
                    use_optimum(&mut msg, o, None);
                    msg.decision = LaneChangeRisk::DECISION_MANEUVER;
                }
                LaneChangeDecision::Ttc { ttc, go, .. } => {
                    set_ttc(&mut msg, ttc);
                    msg.selected_gap = LaneChangeRisk::GAP_DOWNSTREAM;
                    msg.decision = if *go {
                        LaneChangeRisk::DECISION_START_MANEUVER
                    } else {
                        LaneChangeRisk::DECISION_KEEP
                    };
                }
            }
        }
        // A cycle that starts the maneuver records gap selection, then stage 2.
        let started = out.decisions.iter().any(|d| {
            matches!(
                d,
                DecisionRecord::LaneChange(LaneChangeDecision::GapSelection(g)) if g.start_maneuver
            )
        });
        if started {
            msg.decision = LaneChangeRisk::DECISION_START_MANEUVER;
        }
        any.then_some(msg)
    }
}

/// Eq. 3-19: any of lead, lag, front, following with TTC ≤ τ.
fn risk_status(s: &SurroundingsMsg, tau: f64) -> bool {
    let (v, a) = (s.ego_speed_mps, s.ego_accel_mps2);
    let ahead = [&s.lead, &s.front]
        .into_iter()
        .filter(|p| p.present)
        .map(|p| ttc(p.gap_m, v - p.speed_mps, a - p.accel_mps2));
    let behind = [&s.lag, &s.following]
        .into_iter()
        .filter(|p| p.present)
        .map(|p| ttc(p.gap_m, p.speed_mps - v, p.accel_mps2 - a));
    ahead.chain(behind).any(|t| t <= tau)
}

fn optimum(o: &StageOutcome, threshold: f64) -> RiskOptimum {
    match *o {
        StageOutcome::Optimal {
            accel_mps2,
            horizon_s,
            risk,
            ..
        } => RiskOptimum {
            evaluated: true,
            feasible: true,
            risk,
            accel_mps2,
            horizon_s,
            acceptable: risk <= threshold,
        },
        StageOutcome::Infeasible => RiskOptimum {
            evaluated: true,
            ..RiskOptimum::default()
        },
    }
}

fn use_optimum(msg: &mut LaneChangeRisk, o: &StageOutcome, gap_acceptable: Option<bool>) {
    if let StageOutcome::Optimal {
        accel_mps2,
        horizon_s,
        risk,
        ..
    } = *o
    {
        msg.optimal_accel_mps2 = accel_mps2;
        msg.optimal_horizon_s = horizon_s;
        msg.feasible = true;
        msg.acceptable = gap_acceptable.unwrap_or(risk <= msg.threshold);
    } else {
        msg.feasible = false;
        msg.acceptable = false;
    }
}

fn set_ttc(msg: &mut LaneChangeRisk, t: &GapTtc) {
    msg.ttc_lead_s = t.lead_s.unwrap_or(f64::INFINITY);
    msg.ttc_lead_finite = t.lead_s.is_some();
    msg.ttc_lag_s = t.lag_s.unwrap_or(f64::INFINITY);
    msg.ttc_lag_finite = t.lag_s.is_some();
}

fn fill_gap(msg: &mut LaneChangeRisk, g: &GapDecision) {
    let th = msg.threshold;
    msg.downstream = optimum(&g.downstream, th);
    if let Some(u) = &g.upstream {
        msg.upstream = optimum(u, th);
    }
    set_ttc(msg, &g.ttc);
    let (stage, gap, used) = match g.chosen {
        Some(GapChoice::Upstream) => (
            LaneChangeRisk::STAGE_GAP_SELECTION_UPSTREAM,
            LaneChangeRisk::GAP_UPSTREAM,
            g.upstream.unwrap_or(StageOutcome::Infeasible),
        ),
        Some(GapChoice::Downstream) => (
            LaneChangeRisk::STAGE_GAP_SELECTION_DOWNSTREAM,
            LaneChangeRisk::GAP_DOWNSTREAM,
            g.downstream,
        ),
        None => {
            // No acceptable gap: report the smaller evaluated risk.
            let best = match (g.downstream.risk(), g.upstream.and_then(|u| u.risk())) {
                (Some(d), Some(u)) if u < d => g.upstream.unwrap_or(g.downstream),
                _ => g.downstream,
            };
            let stage = if g.upstream.is_some() {
                LaneChangeRisk::STAGE_GAP_SELECTION_UPSTREAM
            } else {
                LaneChangeRisk::STAGE_GAP_SELECTION_DOWNSTREAM
            };
            (stage, LaneChangeRisk::GAP_NONE, best)
        }
    };
    msg.stage = stage;
    msg.selected_gap = gap;
    msg.t1_risk = used.risk().unwrap_or(0.0);
    use_optimum(msg, &used, Some(g.chosen.is_some()));
    msg.decision = match (g.chosen, g.start_maneuver) {
        (None, _) => LaneChangeRisk::DECISION_KEEP,
        (Some(_), false) => LaneChangeRisk::DECISION_ADJUST,
        (Some(_), true) => LaneChangeRisk::DECISION_START_MANEUVER,
    };
}

#[cfg(test)]
#[path = "stage_tests.rs"]
mod tests;
