# Parameters `sensors` (riskmerge_sensors::config::SensorsConfig), generated from
# SensorsConfig::default(). Do not edit: change the Rust default or doc comment and regenerate
# (a test fails when this file differs):
#   cargo run --quiet -- params gen
# Every sensor of the AV (METHOD.md §10: two cameras, four radars, one GPS; plus wheel odometry
# for the AV's own speed).
sensors:
  ros__parameters:
    # Left lane-marking camera.
    camera_left:
      # Whether the camera publishes at all.
      enabled: true
      # `header.frame_id` of its messages. Allowed: a non-empty frame id.
      frame_id: "camera_left"
      # Publishing rate (Hz, in simulation time). Allowed: [0.1, 1000].
      rate_hz: 20.0
      # Time of the first message (s). Allowed: [0, 3600].
      phase_s: 0.0
      # Probability that a due message is not published at all. Allowed: [0, 1].
      dropout_probability: 0.0
      # Probability that a published message reports `detected = false` (marking missed).
      # Allowed: [0, 1].
      miss_probability: 0.02
      # Farthest lateral distance at which a marking is detected (m). Allowed: [0.1, 50].
      max_lateral_range_m: 4.0
      # Standard deviation of the lateral-offset noise (m). Allowed: [0, 5].
      offset_sd_m: 0.05
      # Standard deviation of the heading noise (rad). Allowed: [0, 1].
      heading_sd_rad: 0.005
    # Right lane-marking camera.
    camera_right:
      # Whether the camera publishes at all.
      enabled: true
      # `header.frame_id` of its messages. Allowed: a non-empty frame id.
      frame_id: "camera_right"
      # Publishing rate (Hz, in simulation time). Allowed: [0.1, 1000].
      rate_hz: 20.0
      # Time of the first message (s). Allowed: [0, 3600].
      phase_s: 0.0
      # Probability that a due message is not published at all. Allowed: [0, 1].
      dropout_probability: 0.0
      # Probability that a published message reports `detected = false` (marking missed).
      # Allowed: [0, 1].
      miss_probability: 0.02
      # Farthest lateral distance at which a marking is detected (m). Allowed: [0.1, 50].
      max_lateral_range_m: 4.0
      # Standard deviation of the lateral-offset noise (m). Allowed: [0, 5].
      offset_sd_m: 0.05
      # Standard deviation of the heading noise (rad). Allowed: [0, 1].
      heading_sd_rad: 0.005
    # The four radars.
    radars:
      # Forward-looking long-range radar.
      front:
        # Whether the radar publishes at all.
        enabled: true
        # `header.frame_id` (the frame its tracks are expressed in). Allowed: a non-empty frame
        # id.
        frame_id: "radar_front"
        # Pose in the AV frame.
        mount:
          # Position x (m, forward of the AV centre). Allowed: [-50, 50].
          x_m: 2.5
          # Position y (m, left of the AV centre). Allowed: [-50, 50].
          y_m: 0.0
          # Yaw of the sensor's x axis (boresight) from the AV's x axis (rad,
          # counter-clockwise). Allowed: [-7, 7].
          yaw_rad: 0.0
        # Maximum range to a target's centre (m). Allowed: [1, 1000].
        max_range_m: 150.0
        # Half of the horizontal field of view (rad); a target is seen when its centre's azimuth
        # lies within ±this. Allowed: [0.01, 1.5].
        half_fov_rad: 0.5235987755982988
        # Publishing rate (Hz). Allowed: [0.1, 1000].
        rate_hz: 20.0
        # Time of the first message (s). Allowed: [0, 3600].
        phase_s: 0.0
        # Probability that a due message is not published. Allowed: [0, 1].
        dropout_probability: 0.0
        # Probability that a visible target appears in a published message. Allowed: [0, 1].
        detection_probability: 0.98
        # Hide targets whose angular extent is covered by one nearer target.
        occlusion: true
        # Range noise (m, standard deviation). Allowed: [0, 10].
        range_sd_m: 0.15
        # Azimuth noise (rad). Allowed: [0, 0.5].
        azimuth_sd_rad: 0.003
        # Relative velocity noise per axis (m/s). Allowed: [0, 10].
        velocity_sd_mps: 0.1
        # Relative acceleration noise per axis (m/s²). Allowed: [0, 10].
        accel_sd_mps2: 0.5
        # Size (length, width) noise (m). Allowed: [0, 5].
        size_sd_m: 0.2
      # Rear-looking radar.
      rear:
        # Whether the radar publishes at all.
        enabled: true
        # `header.frame_id` (the frame its tracks are expressed in). Allowed: a non-empty frame
        # id.
        frame_id: "radar_rear"
        # Pose in the AV frame.
        mount:
          # Position x (m, forward of the AV centre). Allowed: [-50, 50].
          x_m: -2.5
          # Position y (m, left of the AV centre). Allowed: [-50, 50].
          y_m: 1.0
          # Yaw of the sensor's x axis (boresight) from the AV's x axis (rad,
          # counter-clockwise). Allowed: [-7, 7].
          yaw_rad: 3.141592653589793
        # Maximum range to a target's centre (m). Allowed: [1, 1000].
        max_range_m: 100.0
        # Half of the horizontal field of view (rad); a target is seen when its centre's azimuth
        # lies within ±this. Allowed: [0.01, 1.5].
        half_fov_rad: 0.5235987755982988
        # Publishing rate (Hz). Allowed: [0.1, 1000].
        rate_hz: 20.0
        # Time of the first message (s). Allowed: [0, 3600].
        phase_s: 0.0
        # Probability that a due message is not published. Allowed: [0, 1].
        dropout_probability: 0.0
        # Probability that a visible target appears in a published message. Allowed: [0, 1].
        detection_probability: 0.98
        # Hide targets whose angular extent is covered by one nearer target.
        occlusion: true
        # Range noise (m, standard deviation). Allowed: [0, 10].
        range_sd_m: 0.15
        # Azimuth noise (rad). Allowed: [0, 0.5].
        azimuth_sd_rad: 0.003
        # Relative velocity noise per axis (m/s). Allowed: [0, 10].
        velocity_sd_mps: 0.1
        # Relative acceleration noise per axis (m/s²). Allowed: [0, 10].
        accel_sd_mps2: 0.5
        # Size (length, width) noise (m). Allowed: [0, 5].
        size_sd_m: 0.2
      # Left side radar.
      left:
        # Whether the radar publishes at all.
        enabled: true
        # `header.frame_id` (the frame its tracks are expressed in). Allowed: a non-empty frame
        # id.
        frame_id: "radar_left"
        # Pose in the AV frame.
        mount:
          # Position x (m, forward of the AV centre). Allowed: [-50, 50].
          x_m: 0.0
          # Position y (m, left of the AV centre). Allowed: [-50, 50].
          y_m: 1.0
          # Yaw of the sensor's x axis (boresight) from the AV's x axis (rad,
          # counter-clockwise). Allowed: [-7, 7].
          yaw_rad: 1.5707963267948966
        # Maximum range to a target's centre (m). Allowed: [1, 1000].
        max_range_m: 40.0
        # Half of the horizontal field of view (rad); a target is seen when its centre's azimuth
        # lies within ±this. Allowed: [0.01, 1.5].
        half_fov_rad: 1.3089969389957472
        # Publishing rate (Hz). Allowed: [0.1, 1000].
        rate_hz: 20.0
        # Time of the first message (s). Allowed: [0, 3600].
        phase_s: 0.0
        # Probability that a due message is not published. Allowed: [0, 1].
        dropout_probability: 0.0
        # Probability that a visible target appears in a published message. Allowed: [0, 1].
        detection_probability: 0.98
        # Hide targets whose angular extent is covered by one nearer target.
        occlusion: true
        # Range noise (m, standard deviation). Allowed: [0, 10].
        range_sd_m: 0.15
        # Azimuth noise (rad). Allowed: [0, 0.5].
        azimuth_sd_rad: 0.003
        # Relative velocity noise per axis (m/s). Allowed: [0, 10].
        velocity_sd_mps: 0.1
        # Relative acceleration noise per axis (m/s²). Allowed: [0, 10].
        accel_sd_mps2: 0.5
        # Size (length, width) noise (m). Allowed: [0, 5].
        size_sd_m: 0.2
      # Right side radar.
      right:
        # Whether the radar publishes at all.
        enabled: true
        # `header.frame_id` (the frame its tracks are expressed in). Allowed: a non-empty frame
        # id.
        frame_id: "radar_right"
        # Pose in the AV frame.
        mount:
          # Position x (m, forward of the AV centre). Allowed: [-50, 50].
          x_m: 0.0
          # Position y (m, left of the AV centre). Allowed: [-50, 50].
          y_m: -1.0
          # Yaw of the sensor's x axis (boresight) from the AV's x axis (rad,
          # counter-clockwise). Allowed: [-7, 7].
          yaw_rad: -1.5707963267948966
        # Maximum range to a target's centre (m). Allowed: [1, 1000].
        max_range_m: 40.0
        # Half of the horizontal field of view (rad); a target is seen when its centre's azimuth
        # lies within ±this. Allowed: [0.01, 1.5].
        half_fov_rad: 1.3089969389957472
        # Publishing rate (Hz). Allowed: [0.1, 1000].
        rate_hz: 20.0
        # Time of the first message (s). Allowed: [0, 3600].
        phase_s: 0.0
        # Probability that a due message is not published. Allowed: [0, 1].
        dropout_probability: 0.0
        # Probability that a visible target appears in a published message. Allowed: [0, 1].
        detection_probability: 0.98
        # Hide targets whose angular extent is covered by one nearer target.
        occlusion: true
        # Range noise (m, standard deviation). Allowed: [0, 10].
        range_sd_m: 0.15
        # Azimuth noise (rad). Allowed: [0, 0.5].
        azimuth_sd_rad: 0.003
        # Relative velocity noise per axis (m/s). Allowed: [0, 10].
        velocity_sd_mps: 0.1
        # Relative acceleration noise per axis (m/s²). Allowed: [0, 10].
        accel_sd_mps2: 0.5
        # Size (length, width) noise (m). Allowed: [0, 5].
        size_sd_m: 0.2
    # GPS receiver.
    gps:
      # Whether the receiver publishes.
      enabled: true
      # `header.frame_id`. Allowed: a non-empty frame id.
      frame_id: "gps"
      # Publishing rate (Hz). Allowed: [0.1, 1000].
      rate_hz: 10.0
      # Time of the first fix (s). Allowed: [0, 3600].
      phase_s: 0.0
      # Probability that a due fix is not published. Allowed: [0, 1].
      dropout_probability: 0.0
      # Horizontal noise per axis (east, north) (m, standard deviation). Allowed: [0, 100].
      horizontal_sd_m: 0.5
      # Vertical noise (m). Allowed: [0, 100].
      vertical_sd_m: 1.0
      # Geodetic anchor of the road frame.
      origin:
        # Latitude of the road frame's origin (x = 0, y = 0) (degrees, north positive). Allowed:
        # [-89, 89].
        latitude_deg: 34.6834
        # Longitude of the origin (degrees, east positive). Allowed: [-180, 180].
        longitude_deg: -82.8374
        # Ellipsoidal height of the road surface at the origin (m above WGS84). Allowed: [-500,
        # 9000].
        altitude_m: 250.0
        # Direction of the road's +x axis, counter-clockwise from east (rad); 0 = x east, y
        # north. Allowed: [-7, 7].
        road_heading_rad: 0.0
    # Wheel odometry.
    odometry:
      # Whether it publishes.
      enabled: true
      # `child_frame_id`: the AV frame, which the twist is expressed in. Allowed: a non-empty
      # frame id.
      frame_id: "base_link"
      # `header.frame_id`: the frame of the pose (REP 105's `odom`), the child of `map` on
      # `/tf`. Allowed: a non-empty frame id other than `frame_id` and `map`.
      odom_frame_id: "odom"
      # Pose of the odom frame in `map` (the `map` → `odom` transform on `/tf`); identity by
      # default: the simulated odometry does not drift.
      odom_origin:
        # Origin x in the parent frame (m). Allowed: [-100000, 100000].
        x_m: 0.0
        # Origin y in the parent frame (m). Allowed: [-100000, 100000].
        y_m: 0.0
        # Yaw of the x axis from the parent's x axis (rad, counter-clockwise). Allowed: [-7, 7].
        yaw_rad: 0.0
      # Publishing rate (Hz). Allowed: [0.1, 1000].
      rate_hz: 50.0
      # Time of the first message (s). Allowed: [0, 3600].
      phase_s: 0.0
      # Probability that a due message is not published. Allowed: [0, 1].
      dropout_probability: 0.0
      # Speed noise (m/s, standard deviation). Allowed: [0, 10].
      speed_sd_mps: 0.05
      # Yaw-rate noise (rad/s). Allowed: [0, 1].
      yaw_rate_sd_radps: 0.002
