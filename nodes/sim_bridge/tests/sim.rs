//! Integration tests of the traffic simulator through its public API.

use riskmerge_dynamics::idm::Leader;
use riskmerge_sim_bridge::{
    Condition, EGO_ID, EgoCommand, OffRoad, Origin, ScenarioConfig, ScenarioKind, Sim, StepOutcome,
    VehicleSnapshot,
};

fn cfg(
    kind: ScenarioKind,
    condition: Condition,
    warm_up: f64,
    run: f64,
    ego: bool,
) -> ScenarioConfig {
    let mut c = ScenarioConfig::new(kind, condition);
    c.warm_up_s = warm_up;
    c.max_run_s = run;
    c.insert_ego = ego;
    c
}

fn finite(v: &VehicleSnapshot) -> bool {
    [v.x, v.y, v.heading, v.speed, v.accel, v.length, v.width]
        .iter()
        .all(|f| f.is_finite())
}

/// Run traffic only until the time limit, calling `check` after every step.
fn run_traffic(sim: &mut Sim, mut check: impl FnMut(&Sim)) -> StepOutcome {
    loop {
        let o = sim.step(&EgoCommand::default());
        check(sim);
        if o.is_terminal() {
            return o;
        }
    }
}

#[test]
fn same_seed_same_run_other_seed_differs() {
    let c = cfg(
        ScenarioKind::Merge,
        Condition::NearCongested,
        40.0,
        30.0,
        true,
    );
    let cmd = EgoCommand {
        accel: 0.3,
        steer: 0.0,
    };
    let trace = |seed: u64| -> Vec<Vec<VehicleSnapshot>> {
        let mut sim = Sim::new(&c, &c.kind.map(), seed).expect("valid config");
        (0..150)
            .map(|_| {
                sim.step(&cmd);
                sim.vehicles()
            })
            .collect()
    };
    let a = trace(11);
    assert_eq!(a, trace(11));
    assert_ne!(a, trace(12));
    assert!(a.last().is_some_and(|vs| vs.len() > 30));
}

#[test]
fn flow_uncongested_and_lane_change_match_demand() {
    // 120 s warm-up, 600 s measured; the full 900 s / 3-seed table is the flow_check example.
    for (kind, condition, det) in [
        (ScenarioKind::Merge, Condition::Uncongested, 0),
        (ScenarioKind::LaneChange, Condition::NearCongested, 1),
    ] {
        let c = cfg(kind, condition, 120.0, 600.0, false);
        let mut sim = Sim::new(&c, &c.kind.map(), 1).expect("valid config");
        sim.reset_detectors();
        let o = run_traffic(&mut sim, |_| {});
        assert!(matches!(o, StepOutcome::TimeLimit { .. }), "{o:?}");
        let r = &sim.detector_counts()[det];
        let ratio = r.mean_freeway_flow_veh_h() / c.demand_per_lane();
        assert!(
            (ratio - 1.0).abs() <= 0.10,
            "{kind:?} {condition:?}: ratio {ratio}"
        );
        for k in 1..=3 {
            let rk = r.flow_veh_h(k) / c.demand_per_lane();
            assert!((rk - 1.0).abs() <= 0.15, "lane {k}: {rk}");
        }
    }
}

#[test]
fn flow_near_congested_and_congested_merge() {
    // Upstream of the ramp (x = 400 m): near-congested within 10 % of the demand;
    // congested close to saturation (0.90–0.94 over 900 s in the flow check) with unserved
    // demand accumulating at the boundary.
    for (condition, lo, hi) in [
        (Condition::NearCongested, 0.90, 1.10),
        (Condition::Congested, 0.85, 1.0),
    ] {
        let c = cfg(ScenarioKind::Merge, condition, 120.0, 480.0, false);
        let mut sim = Sim::new(&c, &c.kind.map(), 1).expect("valid config");
        sim.reset_detectors();
        run_traffic(&mut sim, |_| {});
        let r = &sim.detector_counts()[0];
        let ratio = r.mean_freeway_flow_veh_h() / c.demand_per_lane();
        assert!(ratio >= lo && ratio <= hi, "{condition:?}: ratio {ratio}");
        if condition == Condition::Congested {
            let queued: u64 = sim.inflow_stats().iter().map(|s| s.queued).sum();
            assert!(queued > 0, "saturated demand must show as unserved");
        }
    }
}

#[test]
fn ramp_vehicles_merge_record_gaps_and_never_pass_the_end() {
    let c = cfg(ScenarioKind::Merge, Condition::Congested, 0.0, 300.0, false);
    let mut sim = Sim::new(&c, &c.kind.map(), 5).expect("valid config");
    let end = sim.road().merge_end_x().expect("merge road");
    let start = sim.road().merge.expect("merge road").merge_start_x;
    let mut worst = f64::NEG_INFINITY;
    let mut all_finite = true;
    let o = run_traffic(&mut sim, |s| {
        for v in s.vehicles() {
            all_finite &= finite(&v);
            if v.lane == Some(0) {
                worst = worst.max(v.front() - end);
            }
        }
    });
    assert!(matches!(o, StepOutcome::TimeLimit { .. }), "{o:?}");
    assert!(all_finite, "a NaN or infinity appeared");
    assert!(
        worst <= 0.0,
        "a merge-lane vehicle passed the end by {worst} m"
    );
    let gaps = sim.accepted_gaps();
    assert!(gaps.len() >= 10, "only {} human merges", gaps.len());
    let gmin = c.drivers.critical_gap_min;
    for g in gaps {
        assert!(g.lead_gap.is_none_or(|x| x >= gmin - 1e-9), "{g:?}");
        assert!(g.lag_gap.is_none_or(|x| x >= gmin - 1e-9), "{g:?}");
        assert!(g.x >= start && g.x <= end);
    }
    assert!(gaps.windows(2).all(|w| w[0].time <= w[1].time));
    assert!(
        gaps.iter()
            .any(|g| g.lag_gap.is_some() && g.lead_gap.is_some())
    );
}

#[test]
fn av_is_driven_by_its_command_and_followed_by_humans() {
    let c = cfg(
        ScenarioKind::LaneChange,
        Condition::NearCongested,
        60.0,
        60.0,
        true,
    );
    let mut sim = Sim::new(&c, &c.kind.map(), 3).expect("valid config");
    let m = sim.mission();
    assert_eq!((m.start_lane, m.target_lane), (2, 3));
    let slow = m.slow_vehicle.expect("slow vehicle");
    let e0 = sim.ego().expect("ego");
    assert_eq!(e0.lane, Some(2));
    let lead = sim.leader(EGO_ID, 2).expect("slow vehicle ahead");
    assert_eq!(lead.id, slow);
    assert!((lead.gap - c.ego.slow_vehicle_gap).abs() < 1e-9);
    // Steer left a little: the bicycle turns left; speed follows the command.
    for _ in 0..25 {
        sim.step(&EgoCommand {
            accel: 0.0,
            steer: 0.02,
        });
    }
    let e1 = sim.ego().expect("ego");
    assert!(e1.heading > 0.0 && e1.y > e0.y);
    assert!((e1.speed - e0.speed).abs() < 1e-9);
    // Its follower in lane 2 (if any) sees it as its own leader.
    if let Some(f) = sim.follower(EGO_ID, 2) {
        let link = sim
            .leaders()
            .into_iter()
            .find(|l| l.id == f.id)
            .expect("listed");
        if link.lane == Some(2) {
            assert_eq!(link.leader.map(|l| l.id), Some(EGO_ID));
        }
    }
    // Full throttle, straight, into the slower vehicle: a collision with it ends the run.
    let mut sim = Sim::new(&c, &c.kind.map(), 3).expect("valid config");
    let mut outcome = StepOutcome::Running;
    for _ in 0..2000 {
        outcome = sim.step(&EgoCommand {
            accel: 5.0,
            steer: 0.0,
        });
        if outcome.is_terminal() {
            break;
        }
    }
    match outcome {
        StepOutcome::Collision(col) => {
            assert!(col.involves_av());
            assert_eq!((col.a, col.b), (EGO_ID, slow));
        }
        other => panic!("expected a collision, got {other:?}"),
    }
    // Terminal: no further advance.
    let t = sim.time();
    assert_eq!(sim.step(&EgoCommand::default()), outcome);
    assert_eq!(sim.time(), t);
}

#[test]
fn av_that_never_merges_hits_the_lane_end() {
    let c = cfg(
        ScenarioKind::Merge,
        Condition::Uncongested,
        10.0,
        60.0,
        true,
    );
    let mut sim = Sim::new(&c, &c.kind.map(), 2).expect("valid config");
    assert_eq!(sim.ego().and_then(|e| e.lane), Some(0));
    let mut outcome = StepOutcome::Running;
    for _ in 0..3000 {
        outcome = sim.step(&EgoCommand::default());
        if outcome.is_terminal() {
            break;
        }
    }
    // Either it ran off the merge lane's end or ran into a ramp vehicle waiting there.
    match outcome {
        StepOutcome::EgoOffRoad { reason, .. } => assert_eq!(reason, OffRoad::PastMergeLaneEnd),
        StepOutcome::Collision(c) => assert!(c.involves_av()),
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn invalid_inputs_are_reported_not_panicked() {
    let mut c = ScenarioConfig::default();
    c.drivers.time_headway.sd = -1.0;
    let err = Sim::new(&c, &c.kind.map(), 0).expect_err("bad sd");
    assert!(err.to_string().contains("drivers.time_headway.sd"), "{err}");
    let c = ScenarioConfig {
        decision_interval_s: 0.03,
        ..ScenarioConfig::default()
    };
    assert!(
        Sim::new(&c, &c.kind.map(), 0)
            .expect_err("not a multiple")
            .to_string()
            .contains("decision_interval_s")
    );
    let c = cfg(ScenarioKind::Merge, Condition::Uncongested, 5.0, 10.0, true);
    let mut sim = Sim::new(&c, &c.kind.map(), 0).expect("valid");
    let t = sim.time();
    let o = sim.step(&EgoCommand {
        accel: f64::NAN,
        steer: 0.0,
    });
    assert_eq!(o, StepOutcome::InvalidCommand);
    assert_eq!(sim.time(), t);
    // Huge commands are clamped, not integrated as given.
    sim.step(&EgoCommand {
        accel: 1e9,
        steer: 1e9,
    });
    let e = sim.ego().expect("ego");
    assert!(e.steer <= c.ego.max_steer && e.accel <= c.ego.max_accel);
    assert!(sim.vehicles().iter().all(finite));
    assert!(
        sim.vehicles()
            .iter()
            .any(|v| v.origin == Origin::Ramp || v.origin == Origin::Freeway)
    );
}

#[test]
fn config_rejects_unknown_fields() {
    let json = r#"{"kind": "merge", "condition": "congested", "no_such_field": 1}"#;
    let r: Result<ScenarioConfig, _> = serde_json::from_str(json);
    assert!(r.is_err());
    let ok: ScenarioConfig =
        serde_json::from_str(r#"{"kind": "lane-change", "yielding_share": 0.2}"#).expect("valid");
    assert_eq!(ok.kind, ScenarioKind::LaneChange);
    assert!((ok.demand_per_lane() - 2399.0).abs() < 1e-12);
    assert!((ok.yielding_share - 0.2).abs() < 1e-12);
}

#[test]
fn av_insertion_leaves_room_to_stop() {
    for condition in Condition::ALL {
        let c = cfg(ScenarioKind::Merge, condition, 120.0, 30.0, true);
        let mut sim = Sim::new(&c, &c.kind.map(), 9).expect("valid config");
        let e = sim.ego().expect("ego");
        assert_eq!(e.lane, Some(0));
        assert!(e.speed <= c.ego.merge_initial_speed + 1e-12);
        if let Some(l) = sim.leader(EGO_ID, 0) {
            let room = (l.gap - c.ego.idm.s0).max(0.0);
            assert!(e.speed <= l.speed + (2.0 * c.ego.idm.b_comf * room).sqrt() + 1e-9);
        }
        if let Some(f) = sim.follower(EGO_ID, 0) {
            assert!(f.gap >= c.ego.clear_behind - 1e-9, "{condition:?}: {f:?}");
        }
        assert_eq!(sim.step(&EgoCommand::default()), StepOutcome::Running);
    }
}

/// IDM command for the AV behind its leader in `lane` (and, in lane 0, a standstill
/// obstacle 8 m before the merge lane's end); steering holds the lane.
fn idm_command(sim: &Sim, lane: u8) -> EgoCommand {
    let idm = sim.config().ego.idm;
    let Some(e) = sim.ego() else {
        return EgoCommand::default();
    };
    let mut accel = idm.accel(
        e.speed,
        sim.leader(EGO_ID, lane).map(|l| Leader {
            gap: l.gap,
            speed: l.speed,
        }),
    );
    if let Some(end) = sim.road().merge_end_x().filter(|_| lane == 0) {
        let gap = end - 8.0 - (e.x + e.length / 2.0);
        accel = accel.min(idm.accel(e.speed, Some(Leader { gap, speed: 0.0 })));
    }
    let steer = (-0.5 * e.heading - 0.05 * (e.y - sim.road().center_y(lane))).clamp(-0.25, 0.25);
    EgoCommand { accel, steer }
}

#[test]
fn humans_around_an_av_that_keeps_its_lane_do_not_collide() {
    for (kind, condition, lane) in [
        (ScenarioKind::LaneChange, Condition::NearCongested, 2),
        (ScenarioKind::Merge, Condition::NearCongested, 0),
        (ScenarioKind::Merge, Condition::Congested, 0),
    ] {
        let c = cfg(kind, condition, 120.0, 60.0, true);
        let mut sim = Sim::new(&c, &c.kind.map(), 4).expect("valid config");
        let end = sim.road().merge_end_x();
        let o = loop {
            let cmd = idm_command(&sim, lane);
            let o = sim.step(&cmd);
            if o.is_terminal() {
                break o;
            }
        };
        assert!(
            matches!(o, StepOutcome::TimeLimit { .. }),
            "{kind:?} {condition:?}: {o:?}"
        );
        let e = sim.ego().expect("ego");
        assert_eq!(e.lane, Some(lane));
        if let Some(end) = end {
            // The AV that never merges waits before the end, as the IDM obstacle says.
            assert!(
                e.x + e.length / 2.0 <= end - 8.0 + 1e-6 && e.speed < 0.5,
                "{e:?}"
            );
        }
    }
}
