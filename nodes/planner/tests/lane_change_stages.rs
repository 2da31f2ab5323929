//! The three lane-change problems on hand-solved and degenerate instances: interior optima
//! in closed form, no feasible acceleration, t = 0, and missing lead / lag / vehicle 2.
//! Expected values are derived by hand in the comments, not taken from the optimiser.

use riskmerge_planner::SurroundingsView;
use riskmerge_planner::inputs::Neighbour;
use riskmerge_planner::lane_change::{
    GapChoice, GapRules, Kinematics, ProblemParams, Scene, StageOutcome, downstream_gap, gap_ttc,
    maneuver, select_gap, ttc_baseline, upstream_gap,
};
use riskmerge_risk_assessment::{LaneChangeT1, LaneChangeT2};

const VFF: f64 = 105.0 / 3.6;

fn veh(gap_m: f64, speed_mps: f64, accel_mps2: f64) -> Option<Neighbour> {
    Some(Neighbour {
        gap_m,
        speed_mps,
        accel_mps2,
        length_m: 5.0,
    })
}

fn scene(v: f64, around: SurroundingsView) -> Scene {
    Scene {
        ego: Kinematics {
            speed_mps: v,
            accel_mps2: 0.3,
            length_m: 5.0,
        },
        around,
    }
}

fn optimal(o: StageOutcome) -> (f64, f64, f64, bool) {
    match o {
        StageOutcome::Optimal {
            accel_mps2,
            horizon_s,
            linear,
            accel_free,
            ..
        } => (accel_mps2, horizon_s, linear, accel_free),
        StageOutcome::Infeasible => panic!("unexpectedly infeasible"),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn stage1a_interior_optimum_against_the_lag_gap() {
    // v_AV = v1 = 20, a1 = 0, lag gap 10, no front / lead (free-flow substitutes, a = 0).
    // z = const + β_v·t·a; the lag gap 10 + ½a·t² ≥ 2 gives a ≥ −16/t². So t·a* =
    // max(−4.6·t, −16/t): decreasing until −4.6 = −16/t², i.e. t* = √(16/4.6) = 1.8650,
    // then increasing. a* = −4.6, speed 20 − 4.6·1.865 > 0.
    let s = scene(
        20.0,
        SurroundingsView {
            lag: veh(10.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let t1 = LaneChangeT1::default();
    let (a, t, z, free) = optimal(downstream_gap(&s, &ProblemParams::default(), &t1));
    let t_star = (16.0f64 / 4.6).sqrt();
    assert!(
        close(t, t_star, 1e-9) && close(a, -4.6, 1e-9) && !free,
        "a={a} t={t}"
    );
    let want = t1.linear(20.0 - 4.6 * t_star, VFF, VFF);
    assert!(close(z, want, 1e-9), "{z} vs {want}");
}

#[test]
fn stage1a_without_lag_brakes_fully_for_the_whole_horizon() {
    // No lag: a ≥ −4.6 only (speed 25 − 4.6·3 = 11.2 ≥ 0), front and lead only bound a
    // from above, and braking only opens those gaps: a* = −4.6, t* = 3.
    let s = scene(
        25.0,
        SurroundingsView {
            lead: veh(20.0, 26.0, 0.0),
            front: veh(15.0, 18.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let t1 = LaneChangeT1::default();
    let (a, t, z, _) = optimal(downstream_gap(&s, &ProblemParams::default(), &t1));
    assert!(close(a, -4.6, 1e-12) && close(t, 3.0, 1e-12));
    assert!(close(z, t1.linear(25.0 - 13.8, 18.0, 26.0), 1e-9));
}

#[test]
fn stage1a_no_feasible_acceleration() {
    // Lag vehicle overlapping (gap −10) and 10 m/s faster: 2t² − 10t − 10 ≥ 2 has no root
    // in [0, 3] even at a = 4.
    let s = scene(
        20.0,
        SurroundingsView {
            lag: veh(-10.0, 30.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let o = downstream_gap(&s, &ProblemParams::default(), &LaneChangeT1::default());
    assert_eq!(o, StageOutcome::Infeasible);
    assert_eq!(o.risk(), None);
}

#[test]
fn zero_horizon_is_the_current_risk_with_a_free_acceleration() {
    let p = ProblemParams {
        gap_horizon_s: 0.0,
        maneuver_horizon_s: 0.0,
        ..ProblemParams::default()
    };
    let s = scene(
        22.0,
        SurroundingsView {
            lead: veh(30.0, 24.0, 0.5),
            lag: veh(12.0, 23.0, -0.2),
            front: veh(20.0, 15.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let t1 = LaneChangeT1::default();
    let (a, t, z, free) = optimal(downstream_gap(&s, &p, &t1));
    assert_eq!((a, t, free), (0.3, 0.0, true));
    assert!(close(z, t1.linear(22.0, 15.0, 24.0), 1e-12));
    let t2 = LaneChangeT2::default();
    let (_, t, z, free) = optimal(maneuver(&s, &p, &t2));
    assert_eq!((t, free), (0.0, true));
    assert!(close(z, t2.linear(24.0, -0.2, 12.0), 1e-12));
    // A gap already below D_min at t = 0 with a zero horizon: infeasible.
    let tight = scene(
        22.0,
        SurroundingsView {
            lag: veh(1.0, 23.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    assert_eq!(downstream_gap(&tight, &p, &t1), StageOutcome::Infeasible);
}

#[test]
fn stage1b_geometry_and_vehicle_2() {
    // AV 3 m ahead of vehicle 1 (both 5 m long, same speed 20, a = 0), vehicle 2 10 m
    // behind vehicle 1 (its gap to the AV: 10 + 5 + 3 = 18 m). Behind vehicle 1: −(3 + 5 + 5) − ½a·t² ≥ 2 ⇒ a ≤ −30/t².
    // Ahead of vehicle 2: 10 + 5 + 3 + ½a·t² ≥ 2 ⇒ a ≥ −32/t². Minimising t·a over the
    // lower envelope max(−4.6, −32/t²), feasible once −4.6 ≤ −30/t² (t ≥ 2.554):
    // t* = √(32/4.6) = 2.6376, a* = −4.6.
    let s = scene(
        20.0,
        SurroundingsView {
            lag: veh(3.0, 20.0, 0.0),
            lag2: veh(18.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let t1 = LaneChangeT1::default();
    let p = ProblemParams::default();
    let (a, t, z, _) = optimal(upstream_gap(&s, &p, &t1).expect("vehicle 1 exists"));
    let t_star = (32.0f64 / 4.6).sqrt();
    assert!(
        close(t, t_star, 1e-9) && close(a, -4.6, 1e-9),
        "a={a} t={t}"
    );
    assert!(close(z, t1.linear(20.0 - 4.6 * t_star, VFF, 20.0), 1e-9));
    // Without vehicle 2 only "behind vehicle 1" bounds a (from above): a* = −4.6, t* = 3.
    let s2 = scene(
        20.0,
        SurroundingsView {
            lag: veh(3.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let (a, t, _, _) = optimal(upstream_gap(&s2, &p, &t1).expect("vehicle 1 exists"));
    assert!(close(a, -4.6, 1e-12) && close(t, 3.0, 1e-12));
    // Without vehicle 1 there is no upstream gap.
    let s3 = scene(
        20.0,
        SurroundingsView {
            lag2: veh(18.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    assert_eq!(upstream_gap(&s3, &p, &t1), None);
    // Vehicle 2 right behind vehicle 1 (D_2,1 = 0, gap to the AV 8 m) leaves no room:
    // 0 + 5 + 3 + ½a·t² ≥ 2 needs
    // a ≥ −12/t² while a ≤ −30/t²: infeasible.
    let s4 = scene(
        20.0,
        SurroundingsView {
            lag: veh(3.0, 20.0, 0.0),
            lag2: veh(8.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    assert_eq!(upstream_gap(&s4, &p, &t1), Some(StageOutcome::Infeasible));
}

#[test]
fn stage2_closed_forms() {
    let t2 = LaneChangeT2::default();
    let p = ProblemParams::default();
    // All at 20 m/s, a = 0; lag gap 10, lead gap 10. β_gap < 0: maximise ½a·t², limited
    // by the lead gap 10 − ½a·t² ≥ 2 (½a·t² ≤ 8) and a ≤ 4: at t = 1.5, ½·4·2.25 = 4.5.
    let s = scene(
        20.0,
        SurroundingsView {
            lead: veh(10.0, 20.0, 0.0),
            lag: veh(10.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let (a, t, z, _) = optimal(maneuver(&s, &p, &t2));
    assert!(close(a, 4.0, 1e-12) && close(t, 1.5, 1e-12));
    assert!(close(z, t2.linear(20.0, 0.0, 14.5), 1e-9));
    // Lead gap 5: ½a·t² ≤ 3, reached by a = 6/t² ≤ 4 for every t ≥ √1.5; the tie goes to
    // the smallest t: t* = √1.5, a* = 4, lag gap 13.
    let s = scene(
        20.0,
        SurroundingsView {
            lead: veh(5.0, 20.0, 0.0),
            lag: veh(10.0, 20.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let (a, t, z, _) = optimal(maneuver(&s, &p, &t2));
    assert!(
        close(t, 1.5f64.sqrt(), 1e-6) && close(a, 4.0, 1e-6),
        "a={a} t={t}"
    );
    assert!(close(z, t2.linear(20.0, 0.0, 13.0), 1e-9));
    // Lag 8 m/s faster: the lag gap shrinks even at a = 4 (−8t + 2t² < 0 on (0, 1.5]), so
    // the best horizon is t = 0 and the acceleration is free.
    let s = scene(
        20.0,
        SurroundingsView {
            lead: veh(30.0, 25.0, 0.0),
            lag: veh(20.0, 28.0, 0.0),
            ..SurroundingsView::default()
        },
    );
    let (a, t, z, free) = optimal(maneuver(&s, &p, &t2));
    assert_eq!((a, t, free), (0.3, 0.0, true));
    assert!(close(z, t2.linear(25.0, 0.0, 20.0), 1e-12));
}

#[test]
fn stage2_without_lag_or_lead() {
    let t2 = LaneChangeT2::default();
    let p = ProblemParams::default();
    // No lag: Gap_lag = 100 m, Acce_lag = 0; the objective −0.002122·(v3 + a3·t) does not
    // depend on a. Lead accelerating (a3 = 1): best at t = 1.5, a free (the AV's own 0.3).
    let s = scene(
        20.0,
        SurroundingsView {
            lead: veh(30.0, 22.0, 1.0),
            ..SurroundingsView::default()
        },
    );
    let (a, t, z, free) = optimal(maneuver(&s, &p, &t2));
    assert!(free && close(a, 0.3, 1e-12) && close(t, 1.5, 1e-12));
    assert!(close(z, t2.linear(23.5, 0.0, 100.0), 1e-12));
    // No lead either: v3 = free-flow speed, constant; ties in t go to t = 0.
    let s = scene(20.0, SurroundingsView::default());
    let (_, t, z, free) = optimal(maneuver(&s, &p, &t2));
    assert!(free && t == 0.0);
    assert!(close(z, t2.linear(VFF, 0.0, 100.0), 1e-12));
}

#[test]
fn ttc_trigger_rules() {
    let rules = GapRules {
        risk_threshold: 0.40,
        ttc_threshold_s: 3.0,
    };
    let t1 = LaneChangeT1::default();
    let p = ProblemParams::default();
    // Lead pulling away (TTC ∞), lag closing at 5 m/s from 20 m: TTC 4 s > 3 s.
    let base = SurroundingsView {
        lead: veh(30.0, 25.0, 0.0),
        lag: veh(20.0, 25.0, 0.0),
        front: veh(25.0, 15.0, 0.0),
        ..SurroundingsView::default()
    };
    let mut s = scene(20.0, base);
    s.ego.accel_mps2 = 0.0;
    let t = gap_ttc(&s, GapChoice::Downstream);
    assert_eq!(t.lead_s, None);
    assert!(close(t.lag_s.unwrap_or(f64::NAN), 4.0, 1e-12));
    assert!(ttc_baseline(&s, 3.0).1);
    // t1 risk here: logistic(2.24392 + 0.23483·v − 0.18844·15 − 0.13023·25) is minimised by
    // braking; at the optimum it is far below 0.40, so the downstream gap is acceptable.
    let d = select_gap(&s, &p, &t1, &rules);
    assert_eq!(d.chosen, Some(GapChoice::Downstream));
    assert!(d.downstream.risk().is_some_and(|r| r <= 0.40));
    assert!(d.start_maneuver && d.upstream.is_none());
    // Lag gap 14 m: TTC 2.8 s — gap still chosen, but no maneuver; baseline says no.
    s.around.lag = veh(14.0, 25.0, 0.0);
    let d = select_gap(&s, &p, &t1, &rules);
    assert_eq!(d.chosen, Some(GapChoice::Downstream));
    assert!(!d.start_maneuver);
    assert!(!ttc_baseline(&s, 3.0).1);
    // Exactly 3 s is not "> 3 s": lag gap 15 m at 5 m/s.
    s.around.lag = veh(15.0, 25.0, 0.0);
    assert!(!ttc_baseline(&s, 3.0).1);
    // No lag and no lead: both TTC ∞, the baseline changes.
    let empty = scene(20.0, SurroundingsView::default());
    assert!(ttc_baseline(&empty, 3.0).1);
}

#[test]
fn upstream_gap_is_chosen_when_downstream_is_too_risky_and_waits_for_position() {
    // The AV (15 m/s) overlaps a faster lag vehicle (gap −3 m, 20 m/s) and is 1 m behind a
    // slow lead: the lag needs a > 0, the lead needs a < 0 — the downstream gap is
    // infeasible, so stage 1b runs.
    let rules = GapRules {
        risk_threshold: 0.40,
        ttc_threshold_s: 3.0,
    };
    let s = scene(
        15.0,
        SurroundingsView {
            lead: veh(1.0, 10.0, 0.0),
            lag: veh(-3.0, 20.0, 0.0),
            lag2: veh(32.0, 20.0, 0.0), // 30 m behind vehicle 1: 30 + 5 − 3
            front: veh(40.0, 20.0, 0.0),
            stale_sensors: 0,
            hazards: Default::default(),
        },
    );
    let d = select_gap(
        &s,
        &ProblemParams::default(),
        &LaneChangeT1::default(),
        &rules,
    );
    assert_eq!(d.downstream, StageOutcome::Infeasible);
    // Stage 1b by hand: behind vehicle 1 needs a ≤ 2(5t − 9)/t², ahead of vehicle 2
    // (gap 30 + 5 − 3 = 32 m, 5 m/s faster) needs a ≥ 2(5t − 30)/t²; the t1 predictor
    // −0.607 + β_v·a·t is minimised on max(−4.6t, 10 − 60/t): 4.6t² + 10t − 60 = 0,
    // t* = 2.685, a* = −4.6 — risk ≈ 0.03, acceptable.
    let t_star = (-10.0 + (100.0f64 + 4.0 * 4.6 * 60.0).sqrt()) / 9.2;
    let (a, t, _, _) = optimal(d.upstream.expect("stage 1b evaluated"));
    assert!(
        close(t, t_star, 1e-9) && close(a, -4.6, 1e-9),
        "a={a} t={t}"
    );
    assert_eq!(d.chosen, Some(GapChoice::Upstream));
    // The AV still overlaps vehicle 1: the upstream gap's lead TTC is 0, no maneuver yet.
    assert_eq!(d.ttc.lead_s, Some(0.0));
    assert!(!d.start_maneuver);
}
