//! Lane-change FSM: idle → gap selection → maneuvering → done for the risk strategy and the
//! TTC baseline, the IDM override rules of 4.2.2, and the fail-safe.

use riskmerge_planner::config::{LaneChangeStrategy, PlannerConfig, Scenario};
use riskmerge_planner::lane_change::{
    GapChoice, GapRules, Kinematics, ProblemParams, Scene, StageOutcome, maneuver, select_gap,
};
use riskmerge_planner::output::{DecisionRecord, LaneChangeDecision, LaneChangeState};
use riskmerge_planner::{
    EgoState, EventKind, FailSafe, FsmState, Input, InputFault, Neighbour, Planner, PlannerInputs,
    PlannerOutput, Stamped, SurroundingsView, Unusable,
};
use riskmerge_risk_assessment::{LaneChangeT1, LaneChangeT2};

use LaneChangeState::{Done, GapSelection, Idle, Maneuvering};

fn veh(gap_m: f64, speed_mps: f64) -> Option<Neighbour> {
    Some(Neighbour {
        gap_m,
        speed_mps,
        accel_mps2: 0.0,
        length_m: 5.0,
    })
}

fn ego(lane: u32, offset: f64) -> EgoState {
    EgoState {
        lane,
        lateral_offset_m: offset,
        heading_rad: 0.0,
        speed_mps: 20.0,
        accel_mps2: 0.0,
        length_m: 5.0,
        merge_end_distance_m: None,
    }
}

/// Slow front vehicle 30 m ahead (15 m/s), lead pulling away, lag 5 m/s faster at
/// `lag_gap` (TTC = lag_gap / 5).
fn around(lag_gap: f64) -> SurroundingsView {
    SurroundingsView {
        lead: veh(30.0, 25.0),
        lag: veh(lag_gap, 25.0),
        lag2: None,
        front: veh(30.0, 15.0),
        stale_sensors: 0,
        hazards: Default::default(),
    }
}

fn planner(strategy: LaneChangeStrategy) -> Planner {
    let mut cfg = PlannerConfig {
        scenario: Scenario::LaneChange,
        ..PlannerConfig::default()
    };
    cfg.lane_change.strategy = strategy;
    Planner::new(cfg).expect("valid config")
}

fn step(p: &mut Planner, now: f64, e: EgoState, a: SurroundingsView, age: f64) -> PlannerOutput {
    let inputs = PlannerInputs {
        ego: Some(Stamped::new(now, e)),
        around: Some(Stamped::new(now - age, a)),
        risk: None,
    };
    p.step(&inputs, now)
}

fn kinds(o: &PlannerOutput) -> Vec<EventKind> {
    o.events.iter().map(|e| e.kind).collect()
}

fn state(o: &PlannerOutput) -> LaneChangeState {
    match o.state {
        FsmState::LaneChange(s) => s,
        s => panic!("not a lane-change state: {s:?}"),
    }
}

fn scene(a: SurroundingsView) -> Scene {
    Scene {
        ego: Kinematics {
            speed_mps: 20.0,
            accel_mps2: 0.0,
            length_m: 5.0,
        },
        around: a,
    }
}

fn rules() -> GapRules {
    GapRules {
        risk_threshold: 0.40,
        ttc_threshold_s: 3.0,
    }
}

#[test]
fn risk_strategy_runs_gap_selection_then_maneuver() {
    let mut p = planner(LaneChangeStrategy::Risk);
    let (t1, t2, pp) = (
        LaneChangeT1::default(),
        LaneChangeT2::default(),
        ProblemParams::default(),
    );
    // Front vehicle far away: no lane change yet.
    let mut far = around(14.0);
    far.front = veh(100.0, 15.0);
    let o = step(&mut p, 0.0, ego(1, 0.0), far, 0.0);
    assert_eq!((state(&o), o.target_lane), (Idle, 1));
    // t0: slow vehicle 30 m ahead. The downstream gap is acceptable but the lag TTC is
    // 14 / 5 = 2.8 s: seek the gap with the stage-1a acceleration overriding IDM.
    let o = step(&mut p, 0.1, ego(1, 0.0), around(14.0), 0.0);
    assert_eq!(
        (state(&o), kinds(&o)),
        (GapSelection, vec![EventKind::PrepareStart])
    );
    let want = select_gap(&scene(around(14.0)), &pp, &t1, &rules());
    assert_eq!(want.chosen, Some(GapChoice::Downstream));
    assert!(!want.start_maneuver);
    let StageOutcome::Optimal {
        accel_mps2,
        horizon_s,
        accel_free: false,
        ..
    } = want.downstream
    else {
        panic!("downstream should be optimal with a determined acceleration")
    };
    assert!(horizon_s > 1.0, "held for the whole cycle: {horizon_s}");
    assert_eq!(o.accel_override_mps2, Some(accel_mps2));
    assert_eq!(o.target_lane, 1, "still in the current lane");
    assert!(matches!(
        o.decisions[..],
        [DecisionRecord::LaneChange(
            LaneChangeDecision::GapSelection(_)
        )]
    ));
    // Between cycles the override is held and nothing is re-evaluated.
    let o = step(&mut p, 0.6, ego(1, 0.0), around(20.0), 0.0);
    assert_eq!(state(&o), GapSelection);
    assert_eq!(o.accel_override_mps2, Some(accel_mps2));
    assert!(o.decisions.is_empty());
    // Next cycle (t = 1.1): lag TTC 4 s > 3 s → maneuver starts, stage 2 overrides IDM.
    let o = step(&mut p, 1.1, ego(1, 0.0), around(20.0), 0.0);
    assert_eq!(
        (state(&o), kinds(&o)),
        (Maneuvering, vec![EventKind::ManeuverStart])
    );
    assert_eq!(o.target_lane, 2);
    assert_eq!(o.decisions.len(), 2, "gap selection + first stage-2 solve");
    let m = maneuver(&scene(around(20.0)), &pp, &t2);
    let DecisionRecord::LaneChange(LaneChangeDecision::Maneuver(got)) = o.decisions[1] else {
        panic!("second decision must be stage 2")
    };
    assert_eq!(got, m);
    // By hand: the lag gap 20 − 5t + ½a·t² (a ≤ 4) is largest at t = 0 (17 m at t = 1.5),
    // so the t2 risk is minimal at t* = 0 where it does not depend on a: IDM keeps control.
    let StageOutcome::Optimal {
        horizon_s,
        accel_free,
        ..
    } = m
    else {
        panic!("stage 2 should be feasible")
    };
    assert_eq!((horizon_s, accel_free), (0.0, true));
    assert_eq!(o.accel_override_mps2, None);
    // The AV's centre crosses into lane 2: IDM from now on.
    let o = step(&mut p, 1.6, ego(2, -1.2), around(20.0), 0.0);
    assert_eq!(
        (state(&o), kinds(&o)),
        (Maneuvering, vec![EventKind::LaneCrossed])
    );
    assert_eq!(o.accel_override_mps2, None);
    // Settles (offset < 0.3 m, heading < 0.03 rad) for 1 s.
    let o = step(&mut p, 1.8, ego(2, 0.1), around(20.0), 0.0);
    assert_eq!(state(&o), Maneuvering);
    let o = step(&mut p, 2.8, ego(2, 0.1), around(20.0), 0.0);
    assert_eq!((state(&o), kinds(&o)), (Done, vec![EventKind::ManeuverEnd]));
    let o = step(&mut p, 3.0, ego(2, 0.0), around(20.0), 0.0);
    assert_eq!((state(&o), o.target_lane, o.events.len()), (Done, 2, 0));
}

#[test]
fn no_acceptable_gap_keeps_idm() {
    let mut p = planner(LaneChangeStrategy::Risk);
    // Lead 1 m ahead and slower, lag overlapping and faster, vehicle 2 glued to vehicle 1:
    // both gaps infeasible.
    let blocked = SurroundingsView {
        lead: veh(1.0, 10.0),
        lag: veh(-3.0, 20.0),
        lag2: veh(2.0, 20.0), // D_2,1 = 0: gap to the AV −3 + 5 + 0
        front: veh(30.0, 15.0),
        stale_sensors: 0,
        hazards: Default::default(),
    };
    let d = select_gap(
        &scene(blocked),
        &ProblemParams::default(),
        &LaneChangeT1::default(),
        &rules(),
    );
    assert_eq!(d.chosen, None);
    let o = step(&mut p, 0.0, ego(1, 0.0), blocked, 0.0);
    assert_eq!(state(&o), GapSelection);
    assert_eq!(o.accel_override_mps2, None);
    assert!(o.reason.contains("no acceptable gap"), "{}", o.reason);
}

#[test]
fn stale_surroundings_block_the_cycle_and_clear_the_override() {
    let mut p = planner(LaneChangeStrategy::Risk);
    let o = step(&mut p, 0.0, ego(1, 0.0), around(14.0), 0.0);
    assert!(o.accel_override_mps2.is_some());
    // At the next cycle the surroundings are 0.7 s old (> 0.6 s): would be safe to go
    // (TTC 4 s) but must not start; the override is dropped (IDM).
    let o = step(&mut p, 1.0, ego(1, 0.0), around(20.0), 0.7);
    assert_eq!(state(&o), GapSelection);
    assert_eq!(o.accel_override_mps2, None);
    assert!(matches!(
        o.fail_safe,
        Some(FailSafe::Input(Unusable {
            input: Input::Surroundings,
            fault: InputFault::Stale { .. }
        }))
    ));
    assert!(o.events.is_empty() && o.decisions.is_empty());
    // Stale inputs in idle: no lane-change decision either.
    let mut q = planner(LaneChangeStrategy::Risk);
    let o = step(&mut q, 5.0, ego(1, 0.0), around(20.0), 1.0);
    assert_eq!(state(&o), Idle);
    assert!(o.fail_safe.is_some());
}

#[test]
fn ttc_baseline_waits_for_both_ttcs_and_never_overrides() {
    let mut p = planner(LaneChangeStrategy::Ttc);
    let o = step(&mut p, 0.0, ego(1, 0.0), around(14.0), 0.0); // lag TTC 2.8 s
    assert_eq!(state(&o), GapSelection);
    let Some(DecisionRecord::LaneChange(LaneChangeDecision::Ttc { go, ttc, .. })) =
        o.decisions.first()
    else {
        panic!("ttc decision expected")
    };
    assert!(!go && ttc.lead_s.is_none());
    assert!((ttc.lag_s.unwrap_or(0.0) - 2.8).abs() < 1e-12);
    let o = step(&mut p, 0.1, ego(1, 0.0), around(20.0), 0.0); // between 0.2 s cycles
    assert_eq!(state(&o), GapSelection);
    let o = step(&mut p, 0.2, ego(1, 0.0), around(15.0), 0.0); // exactly 3 s: not > 3
    assert_eq!(state(&o), GapSelection);
    let o = step(&mut p, 0.4, ego(1, 0.0), around(20.0), 0.0); // 4 s
    assert_eq!(
        (state(&o), kinds(&o)),
        (Maneuvering, vec![EventKind::ManeuverStart])
    );
    let o = step(&mut p, 1.0, ego(2, 0.0), around(20.0), 0.0);
    assert_eq!(kinds(&o), vec![EventKind::LaneCrossed]);
    let o = step(&mut p, 2.0, ego(2, 0.0), around(20.0), 0.0);
    assert_eq!(state(&o), Done);
    assert!(o.accel_override_mps2.is_none());
}

#[test]
fn override_expires_with_the_plan_horizon() {
    // A slow AV (10 m/s) among faster traffic (front and lead 25 m/s: low t1 risk), lag
    // 4 m behind and 5 m/s faster. Stage 1a brakes at −4.6 until the lag gap reaches 2 m:
    // 4.6t² + 10t − 4 = 0, t* = 0.345 s < 1 s — the override must end at t*, before the
    // next cycle.
    let a = SurroundingsView {
        lead: veh(30.0, 25.0),
        lag: veh(4.0, 15.0),
        lag2: None,
        front: veh(30.0, 25.0),
        stale_sensors: 0,
        hazards: Default::default(),
    };
    let mut e = ego(1, 0.0);
    e.speed_mps = 10.0;
    let sc = Scene {
        ego: Kinematics {
            speed_mps: 10.0,
            accel_mps2: 0.0,
            length_m: 5.0,
        },
        around: a,
    };
    let d = select_gap(
        &sc,
        &ProblemParams::default(),
        &LaneChangeT1::default(),
        &rules(),
    );
    let Some(StageOutcome::Optimal {
        horizon_s,
        accel_mps2,
        accel_free: false,
        ..
    }) = d.chosen_outcome()
    else {
        panic!("expected an acceptable gap with a determined acceleration: {d:?}")
    };
    let t_star = (-10.0 + (100.0f64 + 4.0 * 4.6 * 4.0).sqrt()) / 9.2;
    assert!((horizon_s - t_star).abs() < 1e-9 && (accel_mps2 + 4.6).abs() < 1e-9);
    let mut p = planner(LaneChangeStrategy::Risk);
    let o = step(&mut p, 0.0, e, a, 0.0);
    assert_eq!(o.accel_override_mps2, Some(accel_mps2));
    assert!(!d.start_maneuver && state(&o) == GapSelection);
    let before = step(&mut p, t_star - 0.01, e, a, 0.0);
    assert_eq!(before.accel_override_mps2, Some(accel_mps2));
    let after = step(&mut p, t_star + 0.01, e, a, 0.0);
    assert_eq!(after.accel_override_mps2, None);
}
