# Simulated AV sensors (riskmerge_sensors::SensorsConfig), loaded by the sim_bridge node.
# Units: SI (m, s, Hz, rad, m/s, m/s²); probabilities in [0, 1]. Frames: base_link at the
# AV centre (x forward, y left); a mount is a sensor's pose in it. Radar tracks are in the
# radar's own frame, velocities/accelerations relative to the AV. Generated from the Rust
# defaults (the one source):
#   cargo run -p riskmerge_sensors --example write_sensors_params > config/sensors.param.yaml
# (then re-add this header). A test checks this file equals the defaults.
sensors:
  ros__parameters:
    camera_left:
      enabled: true
      frame_id: "camera_left"
      rate_hz: 20.0
      phase_s: 0.0
      dropout_probability: 0.0
      miss_probability: 0.02
      max_lateral_range_m: 4.0
      offset_sd_m: 0.05
      heading_sd_rad: 0.005
    camera_right:
      enabled: true
      frame_id: "camera_right"
      rate_hz: 20.0
      phase_s: 0.0
      dropout_probability: 0.0
      miss_probability: 0.02
      max_lateral_range_m: 4.0
      offset_sd_m: 0.05
      heading_sd_rad: 0.005
    radars:
      front:
        enabled: true
        frame_id: "radar_front"
        mount:
          x_m: 2.5
          y_m: 0.0
          yaw_rad: 0.0
        max_range_m: 150.0
        half_fov_rad: 0.5235987755982988
        rate_hz: 20.0
        phase_s: 0.0
        dropout_probability: 0.0
        detection_probability: 0.98
        occlusion: true
        range_sd_m: 0.15
        azimuth_sd_rad: 0.003
        velocity_sd_mps: 0.1
        accel_sd_mps2: 0.5
        size_sd_m: 0.2
      rear:
        enabled: true
        frame_id: "radar_rear"
        mount:
          x_m: -2.5
          y_m: 1.0
          yaw_rad: 3.141592653589793
        max_range_m: 100.0
        half_fov_rad: 0.5235987755982988
        rate_hz: 20.0
        phase_s: 0.0
        dropout_probability: 0.0
        detection_probability: 0.98
        occlusion: true
        range_sd_m: 0.15
        azimuth_sd_rad: 0.003
        velocity_sd_mps: 0.1
        accel_sd_mps2: 0.5
        size_sd_m: 0.2
      left:
        enabled: true
        frame_id: "radar_left"
        mount:
          x_m: 0.0
          y_m: 1.0
          yaw_rad: 1.5707963267948966
        max_range_m: 40.0
        half_fov_rad: 1.3089969389957472
        rate_hz: 20.0
        phase_s: 0.0
        dropout_probability: 0.0
        detection_probability: 0.98
        occlusion: true
        range_sd_m: 0.15
        azimuth_sd_rad: 0.003
        velocity_sd_mps: 0.1
        accel_sd_mps2: 0.5
        size_sd_m: 0.2
      right:
        enabled: true
        frame_id: "radar_right"
        mount:
          x_m: 0.0
          y_m: -1.0
          yaw_rad: -1.5707963267948966
        max_range_m: 40.0
        half_fov_rad: 1.3089969389957472
        rate_hz: 20.0
        phase_s: 0.0
        dropout_probability: 0.0
        detection_probability: 0.98
        occlusion: true
        range_sd_m: 0.15
        azimuth_sd_rad: 0.003
        velocity_sd_mps: 0.1
        accel_sd_mps2: 0.5
        size_sd_m: 0.2
    gps:
      enabled: true
      frame_id: "gps"
      rate_hz: 10.0
      phase_s: 0.0
      dropout_probability: 0.0
      horizontal_sd_m: 0.5
      vertical_sd_m: 1.0
      origin:
        latitude_deg: 34.6834
        longitude_deg: -82.8374
        altitude_m: 250.0
        road_heading_rad: 0.0
    odometry:
      enabled: true
      frame_id: "base_link"
      rate_hz: 50.0
      phase_s: 0.0
      dropout_probability: 0.0
      speed_sd_mps: 0.05
      yaw_rate_sd_radps: 0.002
