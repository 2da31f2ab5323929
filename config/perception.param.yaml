# Perception (riskmerge_perception::PerceptionConfig). Units: SI (m, s, rad, m/s, m/s²);
# psd = spectral density of the white noise driving a filter (jerk: m²/s⁵, accel: m²/s³).
# The road is the map (`map.*`, config/map/<scenario>.param.yaml, the file sim_bridge reads
# too). radars/ego_sensors repeat config/sensors.param.yaml as a real stack knows its sensors
# from calibration (a test in riskmerge_sim_bridge checks the defaults agree). Generated from
# the Rust defaults (the one source):
#   cargo run -p riskmerge_perception --example write_perception_params > config/perception.param.yaml
# (then re-add this header). A test checks this file equals the defaults.
perception:
  ros__parameters:
    origin:
      latitude_deg: 34.6834
      longitude_deg: -82.8374
      altitude_m: 250.0
      road_heading_rad: 0.0
    ego_length_m: 5.0
    neighbour_width_m: 1.8
    far_lane_lateral_mps: 0.2
    far_lane_closing_mps: 3.0
    radars:
      front:
        frame_id: "radar_front"
        mount:
          x_m: 2.5
          y_m: 0.0
          yaw_rad: 0.0
        max_range_m: 150.0
        half_fov_rad: 0.5235987755982988
      rear:
        frame_id: "radar_rear"
        mount:
          x_m: -2.5
          y_m: 1.0
          yaw_rad: 3.141592653589793
        max_range_m: 100.0
        half_fov_rad: 0.5235987755982988
      left:
        frame_id: "radar_left"
        mount:
          x_m: 0.0
          y_m: 1.0
          yaw_rad: 1.5707963267948966
        max_range_m: 40.0
        half_fov_rad: 1.3089969389957472
      right:
        frame_id: "radar_right"
        mount:
          x_m: 0.0
          y_m: -1.0
          yaw_rad: -1.5707963267948966
        max_range_m: 40.0
        half_fov_rad: 1.3089969389957472
    ego_sensors:
      camera_left_frame_id: "camera_left"
      camera_right_frame_id: "camera_right"
      gps_frame_id: "gps"
      odometry_frame_id: "base_link"
      camera_offset_sd_m: 0.05
      heading_sd_rad: 0.004
      gps_sd_m: 0.5
      odometry_speed_sd_mps: 0.05
      camera_heading_sd_rad: 0.005
      odometry_yaw_rate_sd_radps: 0.002
    filter:
      ego_jerk_psd: 1.0
      ego_lateral_psd: 0.5
      track_jerk_psd: 4.0
      track_lateral_psd: 1.0
      initial_accel_sd_mps2: 2.0
      min_position_sd_m: 0.1
      min_velocity_sd_mps: 0.05
    tracker:
      gate_chi2: 13.8
      max_unseen_s: 0.5
      confirm_hits: 3
      max_tracks: 128
      merge_distance_m: 1.5
    limits:
      max_tracks_per_message: 256
      max_future_s: 0.5
      max_age_s: 1.0
      max_speed_mps: 100.0
      min_speed_mps: -1.0
    freshness:
      cycles: 3
      camera_period_s: 0.05
      radar_period_s: 0.05
      gps_period_s: 0.1
      odometry_period_s: 0.02
    target_lane: 1
