use super::*;
use crate::config::{LaneChangeStrategy, MergeStrategy};
use crate::risk::stage::sec_to_stamp;
use riskmerge_msgs::riskmerge_msgs::msg::SideRisk as SideRiskMsg;

fn vehicle(gap: f64, speed: f64) -> PerceivedVehicle {
    PerceivedVehicle {
        present: true,
        track_id: 3,
        gap_m: gap,
        speed_mps: speed,
        ..PerceivedVehicle::default()
    }
}

fn surroundings(t: f64, lane: i32, remaining: Option<f64>) -> SurroundingsMsg {
    SurroundingsMsg {
        header: header(&sec_to_stamp(t)),
        ego_speed_mps: 20.0,
        lane_index: lane,
        remaining_distance_valid: remaining.is_some(),
        remaining_distance_m: remaining.unwrap_or(0.0),
        lead: vehicle(40.0, 22.0),
        lag: vehicle(40.0, 20.0),
        ..SurroundingsMsg::default()
    }
}

fn risk(t: f64, posterior: f64) -> MergeRiskMsg {
    let side = |s| SideRiskMsg {
        side: s,
        vehicle_seen: true,
        posterior,
        ..SideRiskMsg::default()
    };
    MergeRiskMsg {
        header: header(&sec_to_stamp(t)),
        lead: side(SideRiskMsg::SIDE_LEAD),
        lag: side(SideRiskMsg::SIDE_LAG),
        threshold: 0.5,
        ..MergeRiskMsg::default()
    }
}

#[test]
fn merge_states_and_events_on_the_wire() {
    let mut cfg = PlannerConfig::default();
    cfg.merge.strategy = MergeStrategy::Risk;
    let label = StageConfig {
        scenario_label: "merge_congested".to_string(),
        seed: 9,
        ..StageConfig::default()
    };
    let mut st = PlannerStage::new(cfg, label).unwrap();
    // Upstream of the zone: lane keeping.
    let s = surroundings(0.0, 0, Some(200.0));
    let o = st.step(Some(&s), Some(&risk(0.0, 0.9)), &sec_to_stamp(0.0));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_LANE_KEEPING);
    assert_eq!(o.state.mode, PlannerStateMsg::MODE_MERGE);
    assert!(o.events.is_empty());
    // In the zone, risky: State 2 and the prepare event.
    let s = surroundings(0.2, 0, Some(100.0));
    let o = st.step(Some(&s), Some(&risk(0.2, 0.9)), &sec_to_stamp(0.2));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_PREPARE_MERGE);
    assert_eq!(o.events.len(), 1);
    let e = &o.events[0];
    assert_eq!(e.event, ManeuverEvent::EVENT_PREPARE_START);
    assert_eq!((e.scenario.as_str(), e.seed), ("merge_congested", 9));
    assert_eq!(e.strategy, "risk");
    assert_eq!(o.state.current_lane, 0);
    assert_eq!(o.state.target_lane, 0);
    // Safe at the next decision cycle: State 3 toward lane 1.
    let s = surroundings(0.4, 0, Some(95.0));
    let o = st.step(Some(&s), Some(&risk(0.4, 0.1)), &sec_to_stamp(0.4));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_MERGING);
    assert_eq!(o.state.target_lane, 1);
    assert_eq!(o.events[0].event, ManeuverEvent::EVENT_MANEUVER_START);
    assert_eq!(o.header_stamp_sec(), 0.4);
    assert!(o.lane_change_risk.is_none());
}

#[test]
fn unknown_lane_or_stale_risk_fails_safe() {
    let mut st = PlannerStage::new(PlannerConfig::default(), StageConfig::default()).unwrap();
    let s = surroundings(0.0, -1, Some(100.0));
    let o = st.step(Some(&s), Some(&risk(0.0, 0.0)), &sec_to_stamp(0.0));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_LANE_KEEPING);
    assert_eq!(o.state.current_lane, -1);
    assert!(o.output.fail_safe.is_some_and(|r| r.contains("ego")));
    // In the zone, but the risk message is 5 s old: no merge.
    let s = surroundings(5.0, 0, Some(100.0));
    let o = st.step(Some(&s), Some(&risk(0.0, 0.0)), &sec_to_stamp(5.0));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_PREPARE_MERGE);
    assert!(o.output.fail_safe.is_some_and(|r| r.contains("stale")));
}

#[test]
fn lane_change_decision_becomes_a_lane_change_risk() {
    let mut cfg = PlannerConfig {
        scenario: Scenario::LaneChange,
        ..PlannerConfig::default()
    };
    cfg.lane_change.strategy = LaneChangeStrategy::Risk;
    cfg.lane_change.origin_lane = 2;
    cfg.lane_change.target_lane = 3;
    let mut st = PlannerStage::new(cfg, StageConfig::default()).unwrap();
    let mut s = surroundings(0.0, 2, None);
    s.front = vehicle(30.0, 21.0);
    s.lead = vehicle(60.0, 25.0);
    s.lag = vehicle(60.0, 25.0);
    let o = st.step(Some(&s), None, &sec_to_stamp(0.0));
    assert_eq!(o.state.mode, PlannerStateMsg::MODE_LANE_CHANGE);
    assert_eq!(o.events[0].event, ManeuverEvent::EVENT_PREPARE_START);
    let r = o.lane_change_risk.expect("a gap-selection cycle ran");
    assert!(r.downstream.evaluated);
    assert_eq!(r.threshold, 0.40);
    assert_eq!(r.ttc_threshold_s, 3.0);
    // Decision and the planner's state agree.
    let started = o.state.state == PlannerStateMsg::STATE_LC_MANEUVERING;
    assert_eq!(
        r.decision == LaneChangeRisk::DECISION_START_MANEUVER,
        started
    );
    assert_eq!(r.acceptable, r.selected_gap != LaneChangeRisk::GAP_NONE);
    // Front vehicle 30 m ahead at 1 m/s closing: TTC 30 s; nothing within 3 s.
    assert!(!r.risk_status);
    s.front = vehicle(2.0, 15.0);
    assert!(risk_status(&s, 3.0));
}

impl StageOutput {
    fn header_stamp_sec(&self) -> f64 {
        (stamp_to_sec(&self.state.header.stamp) * 1e6).round() / 1e6
    }
}
