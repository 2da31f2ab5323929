use super::*;
use riskmerge_dynamics::bicycle::{BicycleParams, BicycleState};
use riskmerge_map::MapConfig;

const W: f64 = 3.7;

fn time(ns: i64) -> Time {
    Time {
        sec: i32::try_from(ns.div_euclid(1_000_000_000)).expect("small"),
        nanosec: u32::try_from(ns.rem_euclid(1_000_000_000)).expect("small"),
    }
}

/// 100 s + k · 20 ms.
fn at(k: i64) -> Time {
    time(100_000_000_000 + k * 20_000_000)
}

fn surroundings(k: i64) -> Surroundings {
    let mut s = Surroundings {
        lane_index: 1,
        ego_speed_mps: 25.0,
        ..Surroundings::default()
    };
    s.header.stamp = at(k);
    s.header.frame_id = "base_link".to_owned();
    s
}

fn planner(k: i64, target_lane: i32) -> PlannerState {
    let mut p = PlannerState {
        target_lane,
        current_lane: 1,
        ..PlannerState::default()
    };
    p.header.stamp = at(k);
    p
}

/// The merge road (lanes 0..=3) with lane width `w`.
fn map(w: f64) -> MapConfig {
    MapConfig {
        lane_width_m: w,
        ..MapConfig::merge()
    }
}

fn stage() -> ControllerStage {
    ControllerStage::new(&ControllerConfig::default(), &map(W)).expect("valid")
}

/// The shipped fail-safe deceleration, read from the parameter file (not from the code).
fn shipped_safe_decel() -> f64 {
    let text = include_str!("../../../config/controller.param.yaml");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("safe_decel_mps2:"))
        .expect("safe_decel_mps2 in controller.param.yaml");
    let v = line.split(':').nth(1).expect("value");
    v.split('#')
        .next()
        .expect("value")
        .trim()
        .parse()
        .expect("a number")
}

fn is_hold(c: &AckermannDriveStamped) -> bool {
    c.drive.steering_angle == 0.0
        && (f64::from(c.drive.acceleration) + shipped_safe_decel()).abs() < 1e-6
}

#[test]
fn a_fresh_planner_state_is_followed() {
    let mut c = stage();
    let mut p = planner(0, 1);
    p.has_accel_override = true;
    p.accel_override_mps2 = 0.7;
    let out = c.step(&surroundings(0), Some(&p), &at(0));
    assert!(!out.planner_silent);
    assert_eq!(out.fallback, None);
    assert_eq!(out.command.drive.acceleration, 0.7);
    assert_eq!(out.command.header.stamp, at(0));
    assert_eq!(out.command.header.frame_id, "base_link");
    // Free road at 25 m/s below v0: IDM accelerates.
    let out = c.step(&surroundings(1), Some(&planner(1, 1)), &at(1));
    assert!(out.command.drive.acceleration > 0.0, "{:?}", out.command);
}

#[test]
fn a_missing_or_stale_planner_state_gives_the_safe_state() {
    let mut c = stage();
    let decel = -shipped_safe_decel() as f32;
    let out = c.step(&surroundings(0), None, &at(0));
    assert!(out.planner_silent);
    assert_eq!(out.fallback, None);
    assert_eq!(out.command.drive.acceleration, decel);
    // 0.1 s old at the node's clock is still fresh; 1 ns more is stale, whatever the
    // surroundings' own stamp says.
    let s = surroundings(10);
    let p = planner(0, 2);
    let out = c.step(&s, Some(&p), &time(100_100_000_000));
    assert!(!out.planner_silent);
    let out = c.step(&s, Some(&p), &time(100_100_000_001));
    assert!(out.planner_silent);
    assert_eq!(out.command.drive.acceleration, decel);
    // The safe state keeps the current lane: on lane 1's centre it steers straight.
    let out = stage().step(&s, Some(&p), &time(100_100_000_001));
    assert!(out.planner_silent);
    assert!(
        out.command.drive.steering_angle.abs() < 1e-6,
        "{:?}",
        out.command
    );
}

#[test]
fn an_implausible_surroundings_gives_hold() {
    let mut c = stage();
    let mut s = surroundings(0);
    s.lead.present = true;
    s.lead.gap_m = 1e9;
    s.lead.speed_mps = 25.0;
    s.lead.length_m = 4.8;
    s.cross_track_error_m = 1.0;
    let out = c.step(&s, Some(&planner(0, 2)), &at(0));
    assert!(is_hold(&out.command), "{:?}", out.command);
    assert_eq!(out.command.header, s.header);
    match out.fallback {
        Some(Fallback::Implausible(e)) => assert_eq!(e.field(), "lead.gap_m"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_override_beyond_method_8s_bounds_is_clamped() {
    // METHOD §8: −4.6 ≤ a_AV ≤ 4 m/s², whoever asks for more.
    for (asked, applied) in [
        (1e300, 4.0),
        (9.0, 4.0),
        (-30.0, -4.6),
        (-4.6, -4.6),
        (3.9, 3.9),
    ] {
        let mut c = stage();
        let mut p = planner(0, 1);
        p.has_accel_override = true;
        p.accel_override_mps2 = asked;
        let out = c.step(&surroundings(0), Some(&p), &at(0));
        assert_eq!(out.fallback, None, "{asked}");
        assert!(
            (f64::from(out.command.drive.acceleration) - applied).abs() < 1e-6,
            "{asked}: {:?}",
            out.command.drive
        );
        let clamped = applied != asked;
        assert_eq!(
            matches!(
                out.planner_fault,
                Some(PlannerFault::OverrideClamped { .. })
            ),
            clamped,
            "{asked}: {:?}",
            out.planner_fault
        );
    }
}

#[test]
fn a_target_lane_off_the_map_is_not_followed() {
    // The merge road has lanes 0..=3: lane 4 and lane -1 do not exist.
    for lane in [4, -1, 99] {
        let mut c = stage();
        let out = c.step(&surroundings(0), Some(&planner(0, lane)), &at(0));
        assert_eq!(
            out.planner_fault,
            Some(PlannerFault::LaneOffMap {
                lane,
                lowest: 0,
                highest: 3
            })
        );
        // The safe state: the current lane (1) kept, braking at the shipped deceleration.
        assert!(
            (f64::from(out.command.drive.acceleration) + shipped_safe_decel()).abs() < 1e-6,
            "{:?}",
            out.command.drive
        );
        assert!(out.command.drive.steering_angle.abs() < 1e-6);
    }
    let mut c = stage();
    let out = c.step(&surroundings(0), Some(&planner(0, 3)), &at(0));
    assert_eq!(out.planner_fault, None, "lane 3 exists");
}

#[test]
fn perception_silence_gives_hold_stamped_now() {
    let mut c = stage();
    assert_eq!(
        c.silence(&at(100), None),
        None,
        "nothing heard yet: not silent"
    );
    c.step(&surroundings(0), Some(&planner(0, 1)), &at(0));
    assert_eq!(c.silence(&time(100_100_000_000), None), None);
    assert_eq!(c.silence(&at(0), Some(0.1)), None);
    // `/clock` stopped at the last stamp; the monotonic clock went on: silent.
    assert!(
        c.silence(&at(0), Some(0.100_001))
            .is_some_and(|h| is_hold(&h))
    );
    let now = time(100_100_000_001);
    let h = c.silence(&now, Some(0.0)).expect("silent");
    assert!(is_hold(&h));
    assert_eq!(h.header.stamp, now);
    assert_eq!(h.header.frame_id, "base_link");
}

#[test]
fn a_bad_lane_width_is_a_configuration_error() {
    let e = ControllerStage::new(&ControllerConfig::default(), &map(0.0)).expect_err("zero width");
    assert!(e.to_string().contains("map.lane_width_m"), "{e}");
    let mut cfg = ControllerConfig::default();
    cfg.fail_safe.planner_timeout_s = 0.0;
    let e = ControllerStage::new(&cfg, &map(W)).expect_err("zero timeout");
    assert!(e.to_string().contains("fail_safe.planner_timeout_s"), "{e}");
}

#[test]
fn merges_from_the_merge_lane_on_messages() {
    // The AV in the merge lane 0 at 20 m/s, 125 m before its end; the planner keeps lane 0
    // for 1 s, then targets lane 1 (3.7 m to the left, no vehicle there). Closed loop with
    // the dynamics crate's bicycle: the AV ends on lane 1's centre, beyond the lane end.
    let mut c = stage();
    let plant = BicycleParams::default();
    let mut x = BicycleState {
        x: 0.0,
        y: 0.0,
        psi: 0.0,
        v: 20.0,
    };
    for k in 0..300 {
        let target = if k >= 50 { 1 } else { 0 };
        let lane = (x.y / W).round() as i32;
        let mut s = surroundings(k);
        s.lane_index = lane;
        s.cross_track_error_m = x.y - f64::from(lane) * W;
        s.heading_error_rad = x.psi;
        s.ego_speed_mps = x.v;
        s.remaining_distance_valid = lane == 0;
        s.remaining_distance_m = 125.0 - (x.x + 2.5);
        let out = c.step(&s, Some(&planner(k, target)), &at(k));
        assert_eq!(out.fallback, None, "step {k}");
        let d = out.command.drive;
        assert!(d.steering_angle.abs() <= 0.25 && d.acceleration.is_finite());
        if k < 50 {
            // The lane end 100+ m ahead at 20 m/s slows the AV below the free-road IDM.
            assert!(d.acceleration < 1.0, "step {k}: {d:?}");
        }
        x = plant.step(
            &x,
            f64::from(d.steering_angle),
            f64::from(d.acceleration),
            0.02,
        );
    }
    assert!((x.y - W).abs() < 1e-3 && x.x + 2.5 > 125.0, "{x:?}");
}

#[test]
fn the_safe_state_still_stops_before_the_lane_end() {
    // No planner state; the AV at 20 m/s with 15 m of merge lane left: braking at only the
    // comfortable deceleration (20² / (2 · 1.7) ≈ 118 m) would leave the road, so the
    // safe state brakes harder (IDM's lane-end stop).
    let mut c = stage();
    let mut s = surroundings(0);
    s.lane_index = 0;
    s.ego_speed_mps = 20.0;
    s.remaining_distance_valid = true;
    s.remaining_distance_m = 15.0;
    let out = c.step(&s, None, &at(0));
    assert!(out.planner_silent);
    let a = f64::from(out.command.drive.acceleration);
    assert!(a < -shipped_safe_decel() - 1.0, "{a}");
    // Far from any lane end, the safe state is the comfortable deceleration itself.
    s.remaining_distance_m = 2000.0;
    let a = f64::from(c.step(&s, None, &at(1)).command.drive.acceleration);
    assert!((a + shipped_safe_decel()).abs() < 1e-6, "{a}");
}

#[test]
fn late_surroundings_are_not_steered_by() {
    // Judged at the caller's clock: 0.3 s old is the bound (shipped), older is the stale hold.
    let mut c = stage();
    let mut s = surroundings(0);
    s.cross_track_error_m = 1.0; // something to steer for
    let ok = c.step(&s, Some(&planner(0, 1)), &time(100_300_000_000));
    assert_eq!(ok.fallback, None);
    assert!(ok.command.drive.steering_angle.abs() > 1e-4);
    let late = c.step(&s, Some(&planner(0, 1)), &time(100_300_000_001));
    assert!(
        matches!(late.fallback, Some(Fallback::StaleSurroundings { age_s, max_age_s })
            if (age_s - 0.3).abs() < 1e-6 && max_age_s == 0.3),
        "{:?}",
        late.fallback
    );
    assert_eq!(late.command.drive.steering_angle, 0.0);
    assert_eq!(late.command.drive.acceleration, -3.0);
    assert_eq!(late.command.header, s.header);
}
