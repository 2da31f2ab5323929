//! Perception knows the sensors and the AV as a real stack does, from calibration
//! (`config/perception.param.yaml`); its defaults must agree with the simulated sensors'
//! (`config/sensors.param.yaml`) and the simulated AV's.

use riskmerge_perception::PerceptionConfig;
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::ScenarioConfig;

#[test]
fn perception_defaults_agree_with_the_simulator_and_the_sensors() {
    let p = PerceptionConfig::default();
    let sim = ScenarioConfig::default();
    let s = SensorsConfig::default();
    assert_eq!(p.ego_length_m, sim.ego.bicycle.length);
    assert_eq!(p.origin, s.gps.origin);
    for (pr, sr) in p.radars.all().iter().zip(s.radars.all()) {
        assert_eq!(pr.frame_id, sr.frame_id);
        assert_eq!(pr.mount, sr.mount);
        assert_eq!(pr.max_range_m, sr.max_range_m);
        assert_eq!(pr.half_fov_rad, sr.half_fov_rad);
    }
    let e = &p.ego_sensors;
    assert_eq!(e.camera_left_frame_id, s.camera_left.frame_id);
    assert_eq!(e.camera_right_frame_id, s.camera_right.frame_id);
    assert_eq!(e.gps_frame_id, s.gps.frame_id);
    assert_eq!(e.odometry_frame_id, s.odometry.frame_id);
    // The sensors' default mounts sit on the AV's footprint edges.
    assert_eq!(s.radars.front.mount.x_m, sim.ego.bicycle.length / 2.0);
    assert_eq!(s.radars.left.mount.y_m, sim.ego.bicycle.width / 2.0);
}
