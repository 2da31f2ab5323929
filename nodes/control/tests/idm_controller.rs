//! IDM controller: hand-derived equilibrium gaps and free-road accelerations, the lane-end
//! virtual vehicle in closed loop, limits and bad input.

use riskmerge_control::{IdmConfig, IdmController, IdmInput, IdmLimit, IdmStatus, Leader};
use riskmerge_dynamics::idm::integrate;

fn controller() -> IdmController {
    IdmController::new(IdmConfig::default()).expect("default config is valid")
}

fn follow(speed: f64, gap: f64, leader_speed: f64) -> IdmInput {
    IdmInput {
        speed,
        front: Some(Leader {
            gap,
            speed: leader_speed,
        }),
        lane_end_distance: None,
    }
}

#[test]
fn free_road_acceleration_hand_values() {
    let c = controller();
    let free = |v: f64| {
        c.step(&IdmInput {
            speed: v,
            front: None,
            lane_end_distance: None,
        })
    };
    // v0 = 105/3.6 = 175/6 m/s. a(v) = 4.73·(1 − (v/v0)^4).
    // v = 0: 4.73.
    assert!((free(0.0).accel - 4.73).abs() < 1e-12);
    // v = 10: (12/35)^4 = 20736/1500625 → 4.73·1479889/1500625 = 4.664640 (to 1e-6).
    assert!((free(10.0).accel - 4.664640).abs() < 1e-6);
    // v = 20: (24/35)^4 = 331776/1500625 → 4.73·1168849/1500625 = 3.684235.
    assert!((free(20.0).accel - 3.684235).abs() < 1e-6);
    // v = v0: 0.
    assert!(free(175.0 / 6.0).accel.abs() < 1e-12);
    // v = 1.2·v0 = 35: 4.73·(1 − 2.0736) = −5.078128, inside the limits.
    let o = free(35.0);
    assert!((o.accel + 5.078128).abs() < 1e-9);
    assert_eq!(
        (o.status, o.limit),
        (IdmStatus::Nominal, IdmLimit::FreeRoad)
    );
    // v = 45: 4.73·(1 − (54/35)^4) = 4.73·(1 − 5.66646) = −22.07 → clamped to −max_decel = −8.
    let o = free(45.0);
    assert_eq!((o.accel, o.status), (-8.0, IdmStatus::Clamped));
}

#[test]
fn equilibrium_gap_hand_values() {
    let c = controller();
    // s_e(v) = (s0 + v·T)/√(1 − (v/v0)^4).
    // v = 10: 17/√(1479889/1500625) = 20825/√1479889 = 20825/1216.50688 = 17.118687.
    // v = 20: 32/√(1168849/1500625) = 39200/√1168849 = 39200/1081.13320 = 36.258252.
    for &(v, gap) in &[(10.0, 17.118687), (20.0, 36.258252)] {
        let at = c.step(&follow(v, gap, v));
        assert!(at.accel.abs() < 1e-5, "v = {v}: {at:?}");
        assert_eq!(at.limit, IdmLimit::FrontVehicle);
        // Closer than equilibrium → brake; farther → accelerate (but less than free road).
        assert!(c.step(&follow(v, gap - 1.0, v)).accel < 0.0);
        assert!(c.step(&follow(v, gap + 1.0, v)).accel > 0.0);
    }
    // At standstill the equilibrium gap is s0: zero acceleration at 2 m.
    assert!(c.step(&follow(0.0, 2.0, 0.0)).accel.abs() < 1e-12);
}

/// Closed loop: the AV in the merge lane with no front vehicle and no merge, ballistic
/// integration at 0.02 s. Returns (remaining distance to the lane end, final speed, min distance).
fn run_to_lane_end(v_start: f64, lane_length: f64) -> (f64, f64, f64) {
    let c = controller();
    let (mut front_bumper, mut v) = (0.0, v_start);
    let mut min_remaining = f64::INFINITY;
    for _ in 0..(120.0 / 0.02) as usize {
        let out = c.step(&IdmInput {
            speed: v,
            front: None,
            lane_end_distance: Some(lane_length - front_bumper),
        });
        assert!(out.accel.is_finite() && (-8.0..=4.73).contains(&out.accel));
        let (dx, v_new) = integrate(v, out.accel, 0.02);
        front_bumper += dx;
        v = v_new;
        min_remaining = min_remaining.min(lane_length - front_bumper);
    }
    (lane_length - front_bumper, v, min_remaining)
}

/// The shipped `idm.lane_end_stop_margin` (config/controller.param.yaml): the AV stops 12 m
/// before the lane end, where a merge is still possible (the planner's feasibility gate needs
/// 11 m of lane).
const STOP_MARGIN: f64 = 12.0;

#[test]
fn stops_within_half_a_metre_of_the_stop_point_before_merge_lane_end() {
    let near_stop_point = |r: f64| (STOP_MARGIN - 0.5..=STOP_MARGIN + 0.5).contains(&r);
    // The 125 m merge lane, entered at ramp speeds up to the speed limit.
    for &v in &[5.0, 15.0, 25.0, 175.0 / 6.0] {
        let (remaining, v_end, min_remaining) = run_to_lane_end(v, 125.0);
        assert!(v_end < 1e-3, "v0 = {v}: still moving at {v_end}");
        assert!(
            near_stop_point(remaining),
            "v0 = {v}: stopped {remaining} m before the end"
        );
        assert!(
            min_remaining >= STOP_MARGIN - 0.5,
            "v0 = {v}: passed the stop point ({min_remaining})"
        );
    }
    // Starting at rest far from the end: creeps up and stops there too.
    let (remaining, v_end, _) = run_to_lane_end(0.0, 60.0);
    assert!(
        v_end < 1e-3 && near_stop_point(remaining),
        "{remaining} {v_end}"
    );
}

#[test]
fn more_restrictive_leader_wins() {
    let c = controller();
    let lane_end_far = IdmInput {
        speed: 20.0,
        front: Some(Leader {
            gap: 30.0,
            speed: 15.0,
        }),
        lane_end_distance: Some(400.0),
    };
    assert_eq!(c.step(&lane_end_far).limit, IdmLimit::FrontVehicle);
    let lane_end_near = IdmInput {
        lane_end_distance: Some(40.0),
        ..lane_end_far
    };
    let o = c.step(&lane_end_near);
    assert_eq!(o.limit, IdmLimit::LaneEnd);
    // The virtual vehicle: standstill at s0 − margin = 2 − 12 = −10 m beyond the end, i.e.
    // 10 m before it (shipped margin 12 m: a merge is still possible from standstill).
    let expected = IdmConfig::default().params().accel(
        20.0,
        Some(Leader {
            gap: 30.0,
            speed: 0.0,
        }),
    );
    assert!((o.accel - expected.max(-8.0)).abs() < 1e-12);
}

#[test]
fn non_finite_input_gives_safe_deceleration() {
    let c = controller();
    let bad = [
        IdmInput {
            speed: f64::NAN,
            front: None,
            lane_end_distance: None,
        },
        follow(10.0, f64::INFINITY, 10.0),
        follow(10.0, 20.0, f64::NAN),
        IdmInput {
            speed: 10.0,
            front: None,
            lane_end_distance: Some(f64::NEG_INFINITY),
        },
    ];
    for input in bad {
        let o = c.step(&input);
        assert_eq!(o.status, IdmStatus::InvalidInput);
        assert_eq!(o.accel, -1.7);
    }
    // Overlap with the leader: finite, maximal braking.
    let o = c.step(&follow(10.0, -0.5, 0.0));
    assert_eq!((o.accel, o.status), (-8.0, IdmStatus::Clamped));
    // Past the lane end: maximal braking too.
    let o = c.step(&IdmInput {
        speed: 3.0,
        front: None,
        lane_end_distance: Some(-2.0),
    });
    assert_eq!((o.accel, o.limit), (-8.0, IdmLimit::LaneEnd));
}

#[test]
fn invalid_config_names_the_field() {
    let cfg = IdmConfig {
        b_comf: -1.0,
        ..IdmConfig::default()
    };
    let err = IdmController::new(cfg).expect_err("negative b_comf");
    assert!(err.to_string().contains("idm.b_comf"), "{err}");
}
