//! Sensor geometry: radar range / field-of-view edges, frame transforms, occlusion, camera
//! offsets and the road-edge rule, with expected values worked out by hand.

use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::SensorSuite;
use riskmerge_sim_bridge::road::Road;
use riskmerge_sim_bridge::{Origin, ScenarioKind, VehicleSnapshot};

fn car(id: u32, x: f64, y: f64, speed: f64) -> VehicleSnapshot {
    VehicleSnapshot {
        id,
        x,
        y,
        heading: 0.0,
        speed,
        accel: 0.0,
        lane: None,
        target_lane: None,
        length: 5.0,
        width: 2.0,
        is_av: id == 0,
        origin: Origin::Freeway,
    }
}

fn road() -> Road {
    Road::shipped(ScenarioKind::Merge)
}

/// Every sensor noiseless, always detecting, no dropout, no occlusion.
fn exact() -> SensorsConfig {
    let mut c = SensorsConfig::default();
    for r in [
        &mut c.radars.front,
        &mut c.radars.rear,
        &mut c.radars.left,
        &mut c.radars.right,
    ] {
        r.detection_probability = 1.0;
        r.range_sd_m = 0.0;
        r.azimuth_sd_rad = 0.0;
        r.velocity_sd_mps = 0.0;
        r.accel_sd_mps2 = 0.0;
        r.size_sd_m = 0.0;
        r.occlusion = false;
    }
    for cam in [&mut c.camera_left, &mut c.camera_right] {
        cam.miss_probability = 0.0;
        cam.offset_sd_m = 0.0;
        cam.heading_sd_rad = 0.0;
    }
    c
}

fn radars(cfg: &SensorsConfig, scene: &[VehicleSnapshot]) -> Vec<RadarTracks> {
    let mut s = SensorSuite::new(cfg, 1).expect("valid config");
    s.step(scene, &road(), 0.0).radars
}

fn ids(tracks: &RadarTracks) -> Vec<u32> {
    let mut v: Vec<u32> = tracks
        .tracks
        .iter()
        .map(|t| {
            u32::from_le_bytes([
                t.uuid.uuid[0],
                t.uuid.uuid[1],
                t.uuid.uuid[2],
                t.uuid.uuid[3],
            ])
        })
        .collect();
    v.sort_unstable();
    v
}

fn by_frame<'a>(msgs: &'a [RadarTracks], frame: &str) -> &'a RadarTracks {
    msgs.iter()
        .find(|m| m.header.frame_id == frame)
        .unwrap_or_else(|| panic!("no message from {frame}"))
}

#[test]
fn front_radar_range_and_fov_edges() {
    let ego = car(0, 100.0, 3.7, 20.0);
    // Front radar at x = 102.5; range 150 m; half FoV 30°.
    let a = car(1, 102.5 + 149.9, 3.7, 20.0);
    let b = car(2, 102.5 + 150.1, 3.7 + 40.0, 20.0); // beyond range (and off-axis)
    // At 50 m range, azimuth 29.9° is inside, 30.1° outside.
    let (s_in, c_in) = 29.9f64.to_radians().sin_cos();
    let (s_out, c_out) = 30.1f64.to_radians().sin_cos();
    let c = car(3, 102.5 + 50.0 * c_in, 3.7 + 50.0 * s_in, 20.0);
    let d = car(4, 102.5 + 50.0 * c_out, 3.7 - 50.0 * s_out, 20.0);
    let msgs = radars(&exact(), &[ego, a, b, c, d]);
    let front = by_frame(&msgs, "radar_front");
    assert_eq!(ids(front), vec![1, 3]);
    let t = front
        .tracks
        .iter()
        .find(|t| t.uuid.uuid[0] == 1)
        .expect("track 1");
    assert!((t.position.x - 149.9).abs() < 1e-9 && t.position.y.abs() < 1e-9);
    assert_eq!(front.tracks.len(), 2);
}

#[test]
fn rear_and_side_frames_by_hand() {
    let ego = car(0, 100.0, 3.7, 20.0);
    // 20 m behind, one lane left, 5 m/s faster.
    let lag = car(1, 80.0, 7.4, 25.0);
    // Alongside, one lane left.
    let side = car(2, 100.0, 7.4, 20.0);
    let msgs = radars(&exact(), &[ego, lag, side]);
    let rear = by_frame(&msgs, "radar_rear");
    let t = &rear.tracks[0];
    assert_eq!(ids(rear), vec![1]);
    // Rear radar at the rear-left corner (x = 97.5, y = 3.7 + 1) looking backwards: the
    // target is 17.5 m along its boresight and 2.7 m to its right.
    assert!((t.position.x - 17.5).abs() < 1e-9, "{}", t.position.x);
    assert!((t.position.y + 2.7).abs() < 1e-9, "{}", t.position.y);
    // Relative over-ground velocity +5 m/s along the road = −5 m/s along the boresight.
    assert!((t.velocity.x + 5.0).abs() < 1e-9 && t.velocity.y.abs() < 1e-9);
    assert!((t.size.x - 5.0).abs() < 1e-12 && (t.size.y - 2.0).abs() < 1e-12);
    let left = by_frame(&msgs, "radar_left");
    assert_eq!(ids(left), vec![2]);
    // Left radar at (0, 1) looking left: the target centre is 2.7 m ahead of it.
    assert!((left.tracks[0].position.x - 2.7).abs() < 1e-9);
    assert!(left.tracks[0].position.y.abs() < 1e-9);
    // Nothing on the right.
    assert!(by_frame(&msgs, "radar_right").tracks.is_empty());
}

#[test]
fn covariance_is_the_linearised_polar_noise() {
    let mut cfg = exact();
    cfg.radars.front.range_sd_m = 0.2;
    cfg.radars.front.azimuth_sd_rad = 0.01;
    let ego = car(0, 100.0, 3.7, 20.0);
    // 40 m ahead of the front radar, on its axis: var_x = σr², var_y = (r σa)².
    let msgs = radars(&cfg, &[ego, car(1, 142.5, 3.7, 20.0)]);
    let c = by_frame(&msgs, "radar_front").tracks[0].position_covariance;
    assert!((f64::from(c[0]) - 0.04).abs() < 1e-6, "{c:?}");
    assert!(f64::from(c[1]).abs() < 1e-6);
    assert!((f64::from(c[3]) - 0.16).abs() < 1e-6, "{c:?}");
}

#[test]
fn occlusion_hides_a_vehicle_behind_another() {
    let ego = car(0, 100.0, 3.7, 20.0);
    let near = car(1, 85.0, 3.7, 20.0);
    let far = car(2, 60.0, 3.7, 20.0);
    let beside = car(3, 60.0, 7.4, 20.0);
    let mut cfg = exact();
    let open = radars(&cfg, &[ego, near, far, beside]);
    assert_eq!(ids(by_frame(&open, "radar_rear")), vec![1, 2, 3]);
    cfg.radars.rear.occlusion = true;
    let occl = radars(&cfg, &[ego, near, far, beside]);
    // The far car is straight behind the near one; the one in the next lane is not.
    assert_eq!(ids(by_frame(&occl, "radar_rear")), vec![1, 3]);
}

fn cameras(ego: VehicleSnapshot, x_road: f64) -> (LaneMarking, LaneMarking) {
    let mut s = SensorSuite::new(&exact(), 1).expect("valid");
    let ego = VehicleSnapshot { x: x_road, ..ego };
    let f = s.step(&[ego], &road(), 0.0);
    (f.camera_left.expect("left"), f.camera_right.expect("right"))
}

#[test]
fn camera_offsets_heading_and_road_edges() {
    // Lane 1 (centre 3.7), 0.3 m left of the centre, heading 0.05 rad.
    let mut ego = car(0, 300.0, 4.0, 20.0);
    ego.heading = 0.05;
    let (l, r) = cameras(ego, 300.0);
    let c = 0.05f64.cos();
    assert!(l.detected && r.detected);
    assert!(
        (l.lateral_offset_m - 1.55 / c).abs() < 1e-9,
        "{}",
        l.lateral_offset_m
    );
    assert!(
        (r.lateral_offset_m + 2.15 / c).abs() < 1e-9,
        "{}",
        r.lateral_offset_m
    );
    assert!((l.heading_rad + 0.05).abs() < 1e-12 && l.curvature_per_m == 0.0);
    assert_eq!(l.marking_type, LaneMarking::TYPE_DASHED);
    // x = 300: no merge lane, so lane 1's right marking is the solid road edge.
    assert_eq!(r.marking_type, LaneMarking::TYPE_SOLID);
    assert!((r.quality - (1.0 - 0.5 * 2.15 / c / 4.0)).abs() < 1e-9);
    // On the ramp beside the gore (x = 500, lane 0): the left marking is solid.
    let (l, _) = cameras(car(0, 0.0, 0.0, 20.0), 500.0);
    assert_eq!(l.marking_type, LaneMarking::TYPE_SOLID);
    // In the merge zone (x = 650): dashed.
    let (l, r) = cameras(car(0, 0.0, 0.0, 20.0), 650.0);
    assert_eq!(l.marking_type, LaneMarking::TYPE_DASHED);
    assert!((r.lateral_offset_m + 1.85).abs() < 1e-9);
    // Beyond the left road edge (12.95): nothing on the left; the right camera sees the
    // edge line 0.55 m to the right.
    let (l, r) = cameras(car(0, 0.0, 13.5, 20.0), 300.0);
    assert!(!l.detected && l.lateral_offset_m == 0.0 && l.quality == 0.0);
    assert!(r.detected && (r.lateral_offset_m + 0.55).abs() < 1e-9);
}
