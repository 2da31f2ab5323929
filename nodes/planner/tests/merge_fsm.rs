//! Merge FSM: table-driven transitions, each strategy's rule in the loop, fail-safe on
//! stale / missing / invalid input, and the output contract.

use riskmerge_planner::config::{CriticalGaps, GapPair, MergeStrategy, PlannerConfig};
use riskmerge_planner::output::{DecisionRecord, MergeState};
use riskmerge_planner::{
    EgoState, EventKind, FailSafe, FsmState, Input, InputFault, MergeRiskView, Neighbour, Planner,
    PlannerInputs, PlannerOutput, SideRiskView, Stamped, SurroundingsView, Unusable,
};

use EventKind::{LaneCrossed, ManeuverEnd, ManeuverStart, PrepareStart};
use MergeState::{LaneKeeping, Perform, Prepare};

fn ego(lane: u32, end: Option<f64>, offset: f64) -> EgoState {
    EgoState {
        lane,
        lateral_offset_m: offset,
        heading_rad: 0.0,
        speed_mps: 20.0,
        accel_mps2: 0.0,
        length_m: 5.0,
        merge_end_distance_m: end,
    }
}

fn risk(lead: f64, lag: f64) -> MergeRiskView {
    MergeRiskView {
        lead: SideRiskView {
            seen: true,
            posterior: lead,
        },
        lag: SideRiskView {
            seen: true,
            posterior: lag,
        },
        threshold: 0.5,
    }
}

fn gaps(lead: f64, lag: f64) -> SurroundingsView {
    let n = |gap_m| Neighbour {
        gap_m,
        speed_mps: 20.0,
        accel_mps2: 0.0,
        length_m: 5.0,
    };
    SurroundingsView {
        lead: Some(n(lead)),
        lag: Some(n(lag)),
        ..SurroundingsView::default()
    }
}

/// METHOD §7's FSM alone (the feasibility gate off; `feasibility_gate_*` tests it).
fn planner(strategy: MergeStrategy) -> Planner {
    let mut cfg = PlannerConfig::default();
    cfg.merge.strategy = strategy;
    cfg.merge.feasibility.enabled = false;
    Planner::new(cfg).expect("valid config")
}

/// One step of a scripted run: time, inputs (each stamped `age` s before `now`), expected
/// state and events, and whether a fail-safe reason must be present.
struct Row {
    now: f64,
    ego: Option<EgoState>,
    risk: Option<(f64, MergeRiskView)>,
    around: Option<(f64, SurroundingsView)>,
    state: MergeState,
    events: &'static [EventKind],
    fail_safe: Option<&'static str>,
}

fn run(p: &mut Planner, rows: &[Row]) -> Vec<PlannerOutput> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            let inputs = PlannerInputs {
                ego: r.ego.map(|e| Stamped::new(r.now, e)),
                risk: r.risk.map(|(age, v)| Stamped::new(r.now - age, v)),
                around: r.around.map(|(age, v)| Stamped::new(r.now - age, v)),
            };
            let out = p.step(&inputs, r.now);
            assert_eq!(out.state, FsmState::Merge(r.state), "row {i}: {out:?}");
            let kinds: Vec<EventKind> = out.events.iter().map(|e| e.kind).collect();
            assert_eq!(kinds, r.events, "row {i}: {out:?}");
            match (r.fail_safe, &out.fail_safe) {
                (None, None) => {}
                // The text is what `/diagnostics` shows: it must stay as it is.
                (Some(want), Some(got)) => {
                    assert!(got.to_string().contains(want), "row {i}: {got}")
                }
                (w, g) => panic!("row {i}: fail_safe want {w:?} got {g:?} ({})", out.reason),
            }
            out
        })
        .collect()
}

fn row(now: f64, ego: EgoState, risk: Option<(f64, MergeRiskView)>, state: MergeState) -> Row {
    Row {
        now,
        ego: Some(ego),
        risk,
        // The risk rule needs fresh surroundings too (no stale sensor stream behind them).
        around: Some((0.0, SurroundingsView::default())),
        state,
        events: &[],
        fail_safe: None,
    }
}

#[test]
fn risk_strategy_full_merge() {
    let mut p = planner(MergeStrategy::Risk);
    let unsafe_ = Some((0.0, risk(0.6, 0.1)));
    let safe = Some((0.0, risk(0.1, 0.2)));
    let rows = [
        row(0.0, ego(0, Some(200.0), 0.0), safe, LaneKeeping), // before the zone
        Row {
            events: &[PrepareStart], // enters the zone; first cycle says not safe
            ..row(0.2, ego(0, Some(120.0), 0.0), unsafe_, Prepare)
        },
        row(0.3, ego(0, Some(118.0), 0.0), safe, Prepare), // safe, but between cycles
        Row {
            events: &[ManeuverStart],
            ..row(0.4, ego(0, Some(116.0), 0.0), safe, Perform)
        },
        row(0.6, ego(0, Some(114.0), 1.0), None, Perform), // no posterior needed now
        Row {
            events: &[LaneCrossed],
            ..row(1.0, ego(1, None, 0.8), None, Perform) // in lane 1, not centred
        },
        row(1.2, ego(1, None, 0.1), None, Perform), // settling starts
        row(2.0, ego(1, None, 0.1), None, Perform), // 0.8 s < 1 s
        Row {
            events: &[ManeuverEnd],
            ..row(2.2, ego(1, None, 0.1), None, LaneKeeping)
        },
        row(2.4, ego(0, Some(100.0), 0.0), safe, LaneKeeping), // merged: never again
    ];
    let outs = run(&mut p, &rows);
    let lanes: Vec<(u32, bool)> = outs
        .iter()
        .map(|o| (o.target_lane, o.stop_at_merge_end))
        .collect();
    assert_eq!(
        lanes[1],
        (0, true),
        "State 2 stays in the merge lane, stops at its end"
    );
    assert_eq!(lanes[3], (1, false), "State 3 steers to the target lane");
    assert_eq!(outs[3].follow_lane, 1, "IDM on the target-lane lead");
    assert!(outs.iter().all(|o| o.accel_override_mps2.is_none()));
    let numbers: Vec<u8> = outs.iter().map(|o| o.state.number()).collect();
    assert_eq!(
        numbers,
        [1, 2, 2, 3, 3, 3, 3, 3, 1, 1],
        "FsmState.msg constants"
    );
    assert_eq!(outs[3].time_in_state_s, 0.0);
    assert!((outs[5].time_in_state_s - 0.6).abs() < 1e-12);
    let codes: Vec<u8> = outs
        .iter()
        .flat_map(|o| o.events.iter().map(|e| e.kind.code()))
        .collect();
    assert_eq!(codes, [1, 2, 3, 4], "ManeuverEvent.msg constants");
    // The evaluated decisions are recorded, only on cycles.
    let evaluated: Vec<bool> = outs.iter().map(|o| !o.decisions.is_empty()).collect();
    assert_eq!(evaluated[..4], [false, true, false, true]);
    let Some(DecisionRecord::Merge(d)) = outs[1].decisions.first() else {
        panic!("no merge decision")
    };
    assert!(!d.safe && d.lead_posterior == Some(0.6));
}

#[test]
fn fail_safe_never_starts_on_stale_missing_or_invalid_input() {
    let mut p = planner(MergeStrategy::Risk);
    let safe = risk(0.1, 0.1);
    let mut nan = risk(0.1, 0.1);
    nan.lag.posterior = f64::NAN;
    let e = ego(0, Some(100.0), 0.0);
    let rows = [
        Row {
            events: &[PrepareStart],
            fail_safe: Some("risk: stale"), // 0.31 s old > 3 × 0.1 s
            ..row(0.0, e, Some((0.31, safe)), Prepare)
        },
        Row {
            fail_safe: Some("risk: missing"),
            ..row(0.2, e, None, Prepare)
        },
        Row {
            fail_safe: Some("risk.lag.posterior"),
            ..row(0.4, e, Some((0.0, nan)), Prepare)
        },
        Row {
            fail_safe: Some("in the future"),
            ..row(0.6, e, Some((-0.4, safe)), Prepare)
        },
        Row {
            ego: None, // ego missing: blocks the decision too
            fail_safe: Some("ego: missing"),
            ..row(0.8, e, Some((0.0, safe)), Prepare)
        },
        Row {
            // Perception says a sensor stream behind the surroundings is stale.
            around: Some((
                0.0,
                SurroundingsView {
                    stale_sensors: 1,
                    hazards: Default::default(),
                    ..SurroundingsView::default()
                },
            )),
            fail_safe: Some("surroundings: perception reports 1 stale sensor stream"),
            ..row(1.0, e, Some((0.0, safe)), Prepare)
        },
        Row {
            fail_safe: Some("surroundings: stale"), // risk fresh, surroundings 0.31 s old
            around: Some((0.31, SurroundingsView::default())),
            ..row(1.2, e, Some((0.0, safe)), Prepare)
        },
        Row {
            events: &[ManeuverStart], // exactly at the bound is still fresh
            ..row(1.4, e, Some((0.3, safe)), Perform)
        },
    ];
    let outs = run(&mut p, &rows);
    assert!(
        outs[0].reason.starts_with("stay in lane"),
        "{}",
        outs[0].reason
    );
    assert!(
        outs[..7]
            .iter()
            .all(|o| o.target_lane == 0 && o.stop_at_merge_end)
    );
}

#[test]
fn stale_ego_does_not_enter_the_zone_and_time_must_not_go_back() {
    let mut p = planner(MergeStrategy::Risk);
    let stale_ego = PlannerInputs {
        ego: Some(Stamped::new(0.0, ego(0, Some(100.0), 0.0))),
        ..PlannerInputs::default()
    };
    let out = p.step(&stale_ego, 1.0);
    assert_eq!(out.state, FsmState::Merge(LaneKeeping));
    assert!(matches!(
        out.fail_safe,
        Some(FailSafe::Input(Unusable {
            input: Input::Ego,
            fault: InputFault::Stale { .. }
        }))
    ));
    let fresh = |t: f64| PlannerInputs {
        ego: Some(Stamped::new(t, ego(0, Some(100.0), 0.0))),
        risk: Some(Stamped::new(t, risk(0.1, 0.1))),
        around: Some(Stamped::new(t, SurroundingsView::default())),
    };
    assert_eq!(p.step(&fresh(1.2), 1.2).state, FsmState::Merge(Perform));
    // A step in the past changes nothing and says why.
    let back = p.step(&fresh(0.5), 0.5);
    assert_eq!(back.state, FsmState::Merge(Perform));
    assert_eq!(back.fail_safe, Some(FailSafe::Time { now: 0.5 }));
    assert!(back.events.is_empty());
}

#[test]
fn gap_strategies_use_their_percentiles_and_surroundings_only() {
    let e = ego(0, Some(100.0), 0.0);
    let table = [
        // (strategy, lead gap, lag gap, merges) with gap50 = 15/15 m, gap85 = 35/35 m
        (MergeStrategy::Gap50, 16.0, 20.0, true),
        (MergeStrategy::Gap50, 14.0, 20.0, false),
        (MergeStrategy::Gap50, 16.0, 14.9, false),
        (MergeStrategy::Gap85, 16.0, 20.0, false),
        (MergeStrategy::Gap85, 35.0, 35.0, true),
    ];
    for (i, (s, lead, lag, merges)) in table.into_iter().enumerate() {
        let mut p = planner(s);
        let want = if merges { Perform } else { Prepare };
        let events: &'static [EventKind] = if merges {
            &[PrepareStart, ManeuverStart]
        } else {
            &[PrepareStart]
        };
        let r = Row {
            around: Some((0.0, gaps(lead, lag))),
            events,
            ..row(0.0, e, None, want) // no posterior: the gap strategies do not need it
        };
        let outs = run(&mut p, &[r]);
        assert!(!outs[0].reason.is_empty(), "case {i}");
    }
    // Stale surroundings block a gap strategy.
    let mut p = planner(MergeStrategy::Gap50);
    let r = Row {
        around: Some((1.0, gaps(50.0, 50.0))),
        events: &[PrepareStart],
        fail_safe: Some("surroundings: stale"),
        ..row(0.0, e, None, Prepare)
    };
    run(&mut p, &[r]);
    // Critical gaps set at run time.
    let mut p = planner(MergeStrategy::Gap85);
    p.set_critical_gaps(CriticalGaps {
        gap50: GapPair {
            lead_m: 1.0,
            lag_m: 1.0,
        },
        gap85: GapPair {
            lead_m: 10.0,
            lag_m: 10.0,
        },
    });
    let r = Row {
        around: Some((0.0, gaps(16.0, 20.0))),
        events: &[PrepareStart, ManeuverStart],
        ..row(0.0, e, None, Perform)
    };
    run(&mut p, &[r]);
}

#[test]
fn output_round_trips_through_json() {
    let mut p = planner(MergeStrategy::Risk);
    let inputs = PlannerInputs {
        ego: Some(Stamped::new(0.0, ego(0, Some(100.0), 0.0))),
        risk: Some(Stamped::new(0.0, risk(0.7, 0.1))),
        ..PlannerInputs::default()
    };
    let out = p.step(&inputs, 0.0);
    let text = serde_json::to_string(&out).expect("serialisable");
    let back: PlannerOutput = serde_json::from_str(&text).expect("deserialisable");
    assert_eq!(back, out);
    assert!(text.contains("\"prepare_start\""), "{text}");
    let inputs_text = serde_json::to_string(&inputs).expect("inputs serialisable");
    let inputs_back: PlannerInputs = serde_json::from_str(&inputs_text).expect("inputs back");
    assert_eq!(inputs_back, inputs);
}

#[test]
fn invalid_config_is_rejected_with_its_key() {
    let mut cfg = PlannerConfig::default();
    cfg.merge.target_lane = cfg.merge.merge_lane;
    let e = Planner::new(cfg).unwrap_err();
    assert_eq!(e.key, "merge.target_lane");
}

#[test]
fn feasibility_gate_holds_safe_merges_that_cannot_be_driven() {
    let mut cfg = PlannerConfig::default();
    cfg.merge.strategy = MergeStrategy::Risk;
    assert!(cfg.merge.feasibility.enabled, "on by default");
    let f = cfg.merge.feasibility;
    let mut p = Planner::new(cfg).expect("valid config");
    let safe = Some((0.0, risk(0.1, 0.1)));
    // AV 20 m/s behind a lead at 8 m/s: closing 12 m/s needs 144 / (2·4.6) + 2 = 17.65 m.
    let closing = |gap_m| SurroundingsView {
        lead: Some(Neighbour {
            gap_m,
            speed_mps: 8.0,
            accel_mps2: 0.0,
            length_m: 5.0,
        }),
        ..SurroundingsView::default()
    };
    let need = 144.0 / (2.0 * f.max_decel_mps2) + f.min_gap_m;
    let e = ego(0, Some(100.0), 0.0);
    let rows = [
        Row {
            events: &[PrepareStart],
            around: None,
            fail_safe: Some("surroundings: missing"), // `risk` needs them too
            ..row(0.0, e, safe, Prepare)
        },
        Row {
            around: Some((0.0, closing(need - 0.01))),
            ..row(0.2, e, safe, Prepare)
        },
        Row {
            around: Some((0.0, SurroundingsView::default())),
            ..row(
                0.4,
                ego(0, Some(f.min_lane_left_m - 0.1), 0.0),
                safe,
                Prepare,
            )
        },
        Row {
            around: Some((0.0, closing(need + 0.01))),
            events: &[ManeuverStart],
            ..row(0.6, e, safe, Perform)
        },
    ];
    let outs = run(&mut p, &rows);
    let Some(DecisionRecord::Merge(d)) = outs[1].decisions.first() else {
        panic!("no merge decision")
    };
    assert!(!d.safe && d.infeasible.is_some(), "{d:?}");
    assert!(
        outs[1].reason.contains("not feasible: lead gap"),
        "{}",
        outs[1].reason
    );
    assert!(
        outs[2].reason.contains("merge lane left"),
        "{}",
        outs[2].reason
    );
    let Some(DecisionRecord::Merge(d)) = outs[3].decisions.first() else {
        panic!("no merge decision")
    };
    assert!(d.safe && d.infeasible.is_none(), "{d:?}");
}

#[test]
fn a_blocked_decision_is_reported_until_a_cycle_decides_again() {
    let mut p = planner(MergeStrategy::Risk);
    let e = ego(0, Some(100.0), 0.0);
    let unsafe_ = risk(0.9, 0.1);
    let rows = [
        Row {
            events: &[PrepareStart],
            fail_safe: Some("risk: stale"),
            ..row(0.0, e, Some((0.5, unsafe_)), Prepare)
        },
        Row {
            // Between decision cycles: fresh input, but nothing decided since the block.
            fail_safe: Some("risk: stale"),
            ..row(0.1, e, Some((0.0, unsafe_)), Prepare)
        },
        row(0.2, e, Some((0.0, unsafe_)), Prepare), // decided: not safe, nothing blocked
        row(0.3, e, Some((0.0, unsafe_)), Prepare),
    ];
    run(&mut p, &rows);
}
