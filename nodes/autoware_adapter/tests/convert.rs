//! The adapter's conversion on hand-built Autoware messages; expected values are worked out
//! by hand from the road geometry (lane k centred at y = 3.7 k, merge lane 0 up to x = 725).

use riskmerge_autoware_adapter::{
    Adapter, AdapterConfig, OBJECTS_STREAM, ODOMETRY_STREAM, control_from_ackermann,
};
use riskmerge_map::MapConfig;
use riskmerge_msgs::autoware_perception_msgs::msg::{PredictedObject, PredictedObjects, Shape};
use riskmerge_msgs::checks::check_surroundings;
use riskmerge_msgs::geometry_msgs::msg::{AccelWithCovarianceStamped, Point32};
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::time::from_sec;
use riskmerge_sensors::frames::yaw_to_quaternion;

fn odom(t: f64, x: f64, y: f64, yaw: f64, v: f64) -> Odometry {
    let mut o = Odometry::default();
    o.header.stamp = from_sec(t);
    o.header.frame_id = "map".into();
    o.child_frame_id = "base_link".into();
    o.pose.pose.position.x = x;
    o.pose.pose.position.y = y;
    o.pose.pose.orientation = yaw_to_quaternion(yaw);
    o.twist.twist.linear.x = v;
    o
}

fn object(n: u8, x: f64, y: f64, v: f64, a: f64, length: f64) -> PredictedObject {
    let mut o = PredictedObject::default();
    o.object_id.uuid = [n; 16];
    let k = &mut o.kinematics;
    k.initial_pose_with_covariance.pose.position.x = x;
    k.initial_pose_with_covariance.pose.position.y = y;
    k.initial_pose_with_covariance.pose.orientation = yaw_to_quaternion(0.0);
    k.initial_twist_with_covariance.twist.linear.x = v;
    k.initial_acceleration_with_covariance.accel.linear.x = a;
    o.shape.r#type = Shape::BOUNDING_BOX;
    o.shape.dimensions.x = length;
    o.shape.dimensions.y = 1.8;
    o.shape.dimensions.z = 1.5;
    o
}

fn objects(t: f64, frame: &str, objs: Vec<PredictedObject>) -> PredictedObjects {
    let mut m = PredictedObjects::default();
    m.header.stamp = from_sec(t);
    m.header.frame_id = frame.into();
    m.objects = objs;
    m
}

fn accel(t: f64, a: f64) -> AccelWithCovarianceStamped {
    let mut m = AccelWithCovarianceStamped::default();
    m.header.stamp = from_sec(t);
    m.header.frame_id = "base_link".into();
    m.accel.accel.linear.x = a;
    m
}

fn adapter() -> Adapter {
    Adapter::new(AdapterConfig::default(), MapConfig::merge()).unwrap()
}

/// The AV in the merge lane at x = 600; in lane 1 a car 30 m ahead and two behind; one in
/// lane 2 beside; one in the merge lane ahead.
fn scene() -> Vec<PredictedObject> {
    vec![
        object(1, 630.0, 3.7, 24.0, 0.5, 4.0),  // lead
        object(2, 585.0, 3.7, 26.0, -0.2, 5.0), // lag
        object(3, 560.0, 3.7, 27.0, 0.0, 4.5),  // lag2
        object(4, 605.0, 7.4, 25.0, 0.0, 4.8),  // lane 2: not a merge-lane or lane-1 role
        object(5, 650.0, 0.0, 20.0, 0.0, 4.8),  // front, in the merge lane
    ]
}

#[test]
fn roles_gaps_and_ego_state_in_a_merge() {
    let mut a = adapter();
    let c = a.step(
        &objects(10.0, "map", scene()),
        Some(&odom(10.0, 600.0, 0.3, 0.01, 22.0)),
        Some(&accel(10.0, 0.8)),
    );
    let s = &c.surroundings;
    assert!(c.rejections.is_empty() && c.acceleration_measured, "{c:?}");
    check_surroundings(s).unwrap();
    assert_eq!(s.header.stamp, from_sec(10.0));
    assert_eq!(s.lane_index, 0);
    assert!((s.cross_track_error_m - 0.3).abs() < 1e-12);
    assert!((s.heading_error_rad - 0.01).abs() < 1e-12);
    assert_eq!((s.ego_speed_mps, s.ego_accel_mps2), (22.0, 0.8));
    // 725 − (600 + 2.5).
    assert!(s.remaining_distance_valid && (s.remaining_distance_m - 122.5).abs() < 1e-12);
    // Lead: (630 − 2) − (600 + 2.5) = 25.5; lag: (600 − 2.5) − (585 + 2.5) = 10;
    // lag2: (600 − 2.5) − (560 + 2.25) = 35.25; front: (650 − 2.4) − 602.5 = 45.1.
    let g = |v: &riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle| (v.present, v.gap_m);
    assert_eq!(g(&s.lead), (true, 25.5));
    assert_eq!(g(&s.lag), (true, 10.0));
    assert_eq!(g(&s.lag2), (true, 35.25));
    assert!(s.front.present && (s.front.gap_m - 45.1).abs() < 1e-9);
    assert!(!s.following.present && !s.merging.present);
    assert_eq!((s.lead.speed_mps, s.lead.accel_mps2), (24.0, 0.5));
    assert_eq!((s.lag.speed_mps, s.lag.accel_mps2), (26.0, -0.2));
    assert_eq!((s.lead.length_m, s.lag2.length_m), (4.0, 4.5));
    assert!(!s.lag_view_limited && s.stale_sensors.is_empty());
    // Ids are stable while an object stays in the list, and distinct.
    let ids = [
        s.lead.track_id,
        s.lag.track_id,
        s.lag2.track_id,
        s.front.track_id,
    ];
    let c2 = a.step(
        &objects(10.1, "map", scene()),
        Some(&odom(10.1, 602.2, 0.3, 0.01, 22.0)),
        None,
    );
    let s2 = &c2.surroundings;
    assert_eq!(
        ids,
        [
            s2.lead.track_id,
            s2.lag.track_id,
            s2.lag2.track_id,
            s2.front.track_id
        ]
    );
    assert!(
        ids.iter()
            .all(|i| ids.iter().filter(|j| *j == i).count() == 1)
    );
    // No acceleration message: the last two odometry speeds (both 22): 0.
    assert!(!c2.acceleration_measured && s2.ego_accel_mps2 == 0.0);
    let c3 = a.step(
        &objects(10.2, "map", scene()),
        Some(&odom(10.2, 604.4, 0.3, 0.01, 22.5)),
        Some(&accel(9.0, 3.0)), // too old
    );
    assert!(!c3.acceleration_measured);
    assert!((c3.surroundings.ego_accel_mps2 - 5.0).abs() < 1e-6);
}

#[test]
fn a_vehicle_straddling_two_lanes_is_in_both_and_the_merge_lane_ends() {
    let mut a = adapter();
    // The AV in lane 1 at x = 700 (target lane 2 by default would be lane 2; the shipped
    // target is lane 1, the AV's own). A car at y = 5.55 (the lane 1/2 marking) ahead:
    // front and lead. A car in the merge lane ahead before its end: merging; one past
    // the end (x = 730 > 725) is in no lane.
    let c = a.step(
        &objects(
            1.0,
            "map",
            vec![
                object(1, 720.0, 5.55, 20.0, 0.0, 4.0),
                object(2, 712.0, 0.0, 15.0, 0.0, 4.0),
                object(3, 730.0, 0.0, 15.0, 0.0, 4.0),
            ],
        ),
        Some(&odom(1.0, 700.0, 3.7, 0.0, 20.0)),
        None,
    );
    let s = &c.surroundings;
    assert_eq!(s.lane_index, 1);
    assert!(!s.remaining_distance_valid);
    assert!(s.front.present && s.lead.present && s.front.track_id == s.lead.track_id);
    assert!(s.merging.present && (s.merging.gap_m - (710.0 - 702.5)).abs() < 1e-9);
    assert_ne!(s.merging.track_id, s.front.track_id);
    // Beside the marking by 0.9 m + 0.1 m overlap: a car at y = 5.55 + 0.9 − 0.1 + 0.01
    // overlaps lane 1 by 0.09 m only: not in it.
    let c = a.step(
        &objects(1.1, "map", vec![object(1, 720.0, 6.36, 20.0, 0.0, 4.0)]),
        Some(&odom(1.1, 700.0, 3.7, 0.0, 20.0)),
        None,
    );
    assert!(!c.surroundings.front.present && !c.surroundings.lead.present);
}

#[test]
fn objects_in_base_link_are_moved_with_the_odometry_pose() {
    let yaw = 0.02f64;
    let ego = odom(5.0, 600.0, 0.2, yaw, 22.0);
    let in_map = scene();
    let in_base: Vec<PredictedObject> = in_map
        .iter()
        .map(|o| {
            let mut b = o.clone();
            let p = &mut b.kinematics.initial_pose_with_covariance.pose;
            let (dx, dy) = (p.position.x - 600.0, p.position.y - 0.2);
            let (s, c) = yaw.sin_cos();
            p.position.x = c * dx + s * dy;
            p.position.y = -s * dx + c * dy;
            p.orientation = yaw_to_quaternion(-yaw);
            b
        })
        .collect();
    let from_map = adapter().step(&objects(5.0, "map", in_map), Some(&ego), None);
    let from_base = adapter().step(&objects(5.0, "base_link", in_base), Some(&ego), None);
    let (m, b) = (&from_map.surroundings, &from_base.surroundings);
    for (x, y) in [
        (&m.lead, &b.lead),
        (&m.lag, &b.lag),
        (&m.lag2, &b.lag2),
        (&m.front, &b.front),
    ] {
        assert!(x.present && y.present);
        assert!((x.gap_m - y.gap_m).abs() < 1e-9, "{x:?} {y:?}");
        assert_eq!(x.track_id, y.track_id);
    }
}

#[test]
fn bad_input_is_rejected_naming_the_field_and_the_cycle_is_unknown() {
    let ego = odom(1.0, 600.0, 0.0, 0.0, 20.0);
    let run = |objs: PredictedObjects, o: Option<&Odometry>| adapter().step(&objs, o, None);
    let mut bad = scene();
    bad[2]
        .kinematics
        .initial_pose_with_covariance
        .pose
        .position
        .y = f64::NAN;
    let c = run(objects(1.0, "map", bad), Some(&ego));
    assert_eq!(c.surroundings.lane_index, -1);
    assert_eq!(
        c.surroundings.stale_sensors,
        vec![OBJECTS_STREAM.to_owned()]
    );
    check_surroundings(&c.surroundings).unwrap();
    assert_eq!(
        c.rejections[0].field,
        "objects[2].kinematics.initial_pose_with_covariance.pose.position.y"
    );
    let mut many = Vec::new();
    for i in 0..=256u32 {
        let mut o = object(0, 100.0 + f64::from(i), 3.7, 20.0, 0.0, 4.0);
        o.object_id.uuid[..4].copy_from_slice(&i.to_le_bytes());
        many.push(o);
    }
    let c = run(objects(1.0, "map", many), Some(&ego));
    assert!(c.rejections[0].detail.contains("257 objects"), "{c:?}");
    let c = run(objects(1.0, "odom", scene()), Some(&ego));
    assert_eq!(c.rejections[0].field, "header.frame_id");
    let mut dup = scene();
    dup[1].object_id = dup[0].object_id.clone();
    let c = run(objects(1.0, "map", dup), Some(&ego));
    assert_eq!(c.rejections[0].field, "objects[1].object_id");
    let mut shape = scene();
    shape[0].shape.r#type = 7;
    assert_eq!(
        run(objects(1.0, "map", shape), Some(&ego)).rejections[0].field,
        "objects[0].shape.type"
    );
    let mut fast = scene();
    fast[4]
        .kinematics
        .initial_twist_with_covariance
        .twist
        .linear
        .x = 1e6;
    assert!(
        run(objects(1.0, "map", fast), Some(&ego)).rejections[0]
            .field
            .ends_with("twist.linear.x")
    );
    let mut q = scene();
    q[0].kinematics
        .initial_pose_with_covariance
        .pose
        .orientation
        .w = 0.0;
    assert!(
        run(objects(1.0, "map", q), Some(&ego)).rejections[0]
            .detail
            .contains("quaternion")
    );
    // Odometry in the wrong frame, or none: unknown, naming the odometry.
    let mut wrong = ego.clone();
    wrong.header.frame_id = "odom".into();
    let c = run(objects(1.0, "map", scene()), Some(&wrong));
    assert_eq!(c.rejections[0].message, "Odometry");
    assert_eq!(
        c.surroundings.stale_sensors,
        vec![ODOMETRY_STREAM.to_owned()]
    );
    let c = run(objects(1.0, "map", scene()), None);
    assert_eq!(c.surroundings.lane_index, -1);
    assert_eq!(
        c.surroundings.stale_sensors,
        vec![ODOMETRY_STREAM.to_owned()]
    );
    // Objects in base_link need no odometry other than the pose; a polygon footprint.
    let mut poly = scene();
    poly[0].shape.r#type = Shape::POLYGON;
    poly[0].shape.footprint.points = [(-2.0, -0.9), (2.0, -0.9), (2.0, 0.9), (-2.0, 0.9)]
        .iter()
        .map(|&(x, y)| Point32 { x, y, z: 0.0 })
        .collect();
    let c = run(objects(1.0, "map", poly.clone()), Some(&ego));
    assert!(c.rejections.is_empty());
    assert_eq!(c.surroundings.lead.length_m, 4.0);
    poly[0].shape.footprint.points.truncate(2);
    assert_eq!(
        run(objects(1.0, "map", poly), Some(&ego)).rejections[0].field,
        "objects[0].shape.footprint.points"
    );
}

#[test]
fn bad_config_names_its_key() {
    let cfg = AdapterConfig {
        ego_length_m: 0.0,
        ..AdapterConfig::default()
    };
    let e = Adapter::new(cfg, MapConfig::merge()).unwrap_err();
    assert_eq!(e.key, "ego_length_m");
    let map = MapConfig {
        lane_width_m: -1.0,
        ..MapConfig::merge()
    };
    let e = Adapter::new(AdapterConfig::default(), map).unwrap_err();
    assert_eq!(e.key, "map.lane_width_m");
}

#[test]
fn the_control_conversion_is_reachable_from_the_crate_root() {
    let cmd = riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped::default();
    assert!(control_from_ackermann(&cmd).is_ok());
}

#[test]
fn a_vehicle_turning_out_of_its_lane_is_in_the_lane_it_turns_to() {
    let turned = |y: f64, yaw: f64| {
        let mut o = object(9, 640.0, y, 22.0, 0.0, 4.8);
        o.kinematics.initial_pose_with_covariance.pose.orientation = yaw_to_quaternion(yaw);
        o
    };
    let lead = |o: PredictedObject, cfg: AdapterConfig| {
        let mut a = Adapter::new(cfg, MapConfig::merge()).unwrap();
        let c = a.step(
            &objects(1.0, "map", vec![o]),
            Some(&odom(1.0, 600.0, 0.0, 0.0, 20.0)),
            None,
        );
        c.surroundings.lead.present
    };
    let cfg = AdapterConfig::default;
    // Lane 2 (centre 7.4), footprint nowhere near lane 1 (its band ends at 5.55).
    assert!(!lead(turned(7.4, 0.0), cfg()));
    // Turned right by 1 mrad at its lane's centre: leaving for lane 1, the target lane.
    assert!(lead(turned(7.4, -0.001), cfg()));
    // Right of its centre and turned right: still leaving.
    assert!(lead(turned(7.0, -0.001), cfg()));
    // Left of its centre, turned right: coming back to its centre, not leaving.
    assert!(!lead(turned(7.8, -0.001), cfg()));
    // Turned left: leaving for lane 3, not lane 1.
    assert!(!lead(turned(7.4, 0.001), cfg()));
    // Below the configured threshold: not a lane change.
    let coarse = AdapterConfig {
        lane_change_heading_rad: 0.01,
        ..AdapterConfig::default()
    };
    assert!(!lead(turned(7.4, -0.001), coarse.clone()));
    assert!(lead(turned(7.4, -0.02), coarse));
}
