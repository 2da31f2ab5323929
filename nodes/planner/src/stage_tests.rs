use super::*;
use crate::config::{LaneChangeStrategy, MergeStrategy};
use crate::inputs::{Input, InputFault, Unusable};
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
        header: Header {
            stamp: sec_to_stamp(t),
            frame_id: "base_link".to_owned(),
        },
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
        ..crate::node_params::PlannerNodeParams::default().stage_config()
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
    let mut st = PlannerStage::new(
        PlannerConfig::default(),
        crate::node_params::PlannerNodeParams::default().stage_config(),
    )
    .unwrap();
    let s = surroundings(0.0, -1, Some(100.0));
    let o = st.step(Some(&s), Some(&risk(0.0, 0.0)), &sec_to_stamp(0.0));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_LANE_KEEPING);
    assert_eq!(o.state.current_lane, -1);
    assert_eq!(
        o.output.fail_safe,
        Some(FailSafe::Input(Unusable {
            input: Input::Ego,
            fault: InputFault::Missing
        }))
    );
    assert_eq!(o.rejected, None, "lane -1 is plausible: unknown");
    // In the zone, but the risk message is 5 s old: no merge.
    let s = surroundings(5.0, 0, Some(100.0));
    let o = st.step(Some(&s), Some(&risk(0.0, 0.0)), &sec_to_stamp(5.0));
    assert_eq!(o.state.state, PlannerStateMsg::STATE_PREPARE_MERGE);
    let Some(FailSafe::Input(Unusable {
        input: Input::Risk,
        fault: InputFault::Stale { age_s, .. },
    })) = o.output.fail_safe
    else {
        panic!("{:?}", o.output.fail_safe)
    };
    assert!((age_s - 5.0).abs() < 1e-9);
    assert!(
        o.state
            .reason
            .starts_with("stay in lane: risk: stale (5.000 s old > ")
    );
}

#[test]
fn an_implausible_surroundings_runs_the_cycle_on_nothing_known() {
    let mut st = PlannerStage::new(
        PlannerConfig::default(),
        crate::node_params::PlannerNodeParams::default().stage_config(),
    )
    .unwrap();
    let mut s = surroundings(0.0, 0, Some(100.0));
    s.lead.speed_mps = -50.0;
    let o = st.step(Some(&s), Some(&risk(0.0, 0.0)), &sec_to_stamp(0.0));
    assert_eq!(
        o.rejected.as_ref().map(Implausible::field).as_deref(),
        Some("lead.speed_mps")
    );
    // The header is kept (the cycle of its stamp answers it), the lane is unknown.
    assert_eq!(o.state.header.stamp, s.header.stamp);
    assert_eq!(o.state.current_lane, -1);
    assert_eq!(o.state.state, PlannerStateMsg::STATE_LANE_KEEPING);
    assert!(matches!(
        o.output.fail_safe,
        Some(FailSafe::Input(Unusable {
            input: Input::Ego,
            fault: InputFault::Missing
        }))
    ));
    assert_eq!(
        o.output.fail_safe.map(|f| f.to_string()).as_deref(),
        Some("ego: missing")
    );
}

#[test]
fn silence_is_judged_by_the_callers_clock() {
    let mut st = PlannerStage::new(
        PlannerConfig::default(),
        crate::node_params::PlannerNodeParams::default().stage_config(),
    )
    .unwrap();
    let bound = st.max_input_age_s();
    assert_eq!(st.silence(&sec_to_stamp(100.0), None), None, "no cycle yet");
    let s = surroundings(10.0, 0, Some(300.0));
    st.step(Some(&s), None, &sec_to_stamp(10.0));
    assert_eq!(st.silence(&sec_to_stamp(10.0 + bound), None), None);
    assert_eq!(st.silence(&sec_to_stamp(10.0), Some(bound)), None);
    // The simulated clock stopped at the last stamp, the monotonic one went on: silent.
    let stopped = st
        .silence(&sec_to_stamp(10.0), Some(bound + 0.5))
        .expect("silent");
    assert!(
        matches!(stopped, FailSafe::Silence { age_s, .. } if (age_s - bound - 0.5).abs() < 1e-9)
    );
    let f = st.silence(&sec_to_stamp(12.0), Some(0.0)).expect("silent");
    assert!(matches!(f, FailSafe::Silence { age_s, max_age_s }
        if (age_s - 2.0).abs() < 1e-9 && max_age_s == bound));
    assert_eq!(
        f.to_string(),
        format!("surroundings: none for 2.000 s (> {bound:.3} s): staying in lane")
    );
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
    let mut st = PlannerStage::new(
        cfg,
        crate::node_params::PlannerNodeParams::default().stage_config(),
    )
    .unwrap();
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

fn lane_change_cfg() -> PlannerConfig {
    PlannerConfig {
        scenario: Scenario::LaneChange,
        ..PlannerConfig::default()
    }
}

/// The AV in lane 1 at 25 m/s behind a 15 m/s vehicle 30 m ahead; the target lane 2
/// has a lead 80 m ahead and a lag 60 m behind, both at 25 m/s; 20 ms steps from 100 s.
fn lane_change_scene(k: u32) -> SurroundingsMsg {
    let v = |gap_m: f64, speed_mps: f64| PerceivedVehicle {
        present: true,
        gap_m,
        speed_mps,
        length_m: 5.0,
        ..PerceivedVehicle::default()
    };
    let mut s = SurroundingsMsg {
        lane_index: 1,
        ego_speed_mps: 25.0,
        front: v(30.0, 15.0),
        lead: v(80.0, 25.0),
        lag: v(60.0, 25.0),
        ..SurroundingsMsg::default()
    };
    s.header.frame_id = "base_link".to_owned();
    s.header.stamp = sec_to_stamp(100.0 + f64::from(k) * 0.02);
    s
}

#[test]
fn a_free_target_lane_starts_the_maneuver_with_its_lane_change_risk() {
    let mut planner = PlannerStage::new(
        lane_change_cfg(),
        crate::node_params::PlannerNodeParams::default().stage_config(),
    )
    .unwrap();
    let mut first = None;
    for k in 0..100 {
        let s = lane_change_scene(k);
        let o = planner.step(Some(&s), None, &s.header.stamp);
        if let Some(r) = &o.lane_change_risk {
            assert_eq!(r.header.stamp, s.header.stamp, "stamped with its cycle");
        }
        if first.is_none() {
            first = o.lane_change_risk;
        }
    }
    // Hand check of the first evaluation: 80 m to the lead and 60 m to the lag at equal
    // speeds means TTC = ∞ on both sides, and the t1 risk of a gap that large is below
    // 0.40, so the downstream gap is taken and the maneuver starts at once.
    let m = first.expect("a gap-selection cycle ran");
    assert_eq!(m.decision, LaneChangeRisk::DECISION_START_MANEUVER);
    assert_eq!(m.selected_gap, LaneChangeRisk::GAP_DOWNSTREAM);
    assert!(m.downstream.evaluated && m.downstream.acceptable);
    assert!(!m.ttc_lead_finite && !m.ttc_lag_finite);
    assert!(m.t1_risk <= m.threshold);
}

#[test]
fn the_lane_change_risk_does_not_depend_on_the_merge_risk() {
    // The lane-change FSM reads no merge risk: the message is the same with or without it.
    let mut with = PlannerStage::new(
        lane_change_cfg(),
        crate::node_params::PlannerNodeParams::default().stage_config(),
    )
    .unwrap();
    let mut without = with.clone();
    for k in 0..100 {
        let s = lane_change_scene(k);
        let r = risk(stamp_to_sec(&s.header.stamp), 0.9);
        let a = with.step(Some(&s), Some(&r), &s.header.stamp);
        let b = without.step(Some(&s), None, &s.header.stamp);
        assert_eq!(a.lane_change_risk, b.lane_change_risk, "step {k}");
        assert_eq!(a.state, b.state, "step {k}");
    }
}

impl StageOutput {
    fn header_stamp_sec(&self) -> f64 {
        (stamp_to_sec(&self.state.header.stamp) * 1e6).round() / 1e6
    }
}
