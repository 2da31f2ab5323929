# Parameters `perception` (riskmerge_perception::config::PerceptionConfig), generated from
# PerceptionConfig::default(). Do not edit: change the Rust default or doc comment and
# regenerate (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole perception config.
perception:
  ros__parameters:
    # Geodetic anchor of the road frame (as the GPS's).
    origin:
      # Latitude of the road frame's origin (x = 0, y = 0) (degrees, north positive). Allowed:
      # [-89, 89].
      latitude_deg: 34.6834
      # Longitude of the origin (degrees, east positive). Allowed: [-180, 180].
      longitude_deg: -82.8374
      # Ellipsoidal height of the road surface at the origin (m above WGS84). Allowed: [-500,
      # 9000].
      altitude_m: 250.0
      # Direction of the road's +x axis, counter-clockwise from east (rad); 0 = x east, y north.
      # Allowed: [-7, 7].
      road_heading_rad: 0.0
    # AV length (m). Allowed: [1, 30].
    ego_length_m: 5.0
    # Width assumed for every tracked vehicle (m): a track is in every lane that its centre ±
    # half of this reaches, so a vehicle straddling two lanes (changing lanes) is a neighbour in
    # both **[choice]**. Radar tracks carry no reliable width. Allowed: [0, 5].
    neighbour_width_m: 1.8
    # A track in the lane beyond the target lane is `far_lead` / `far_lag` only while it moves
    # sideways towards the target lane faster than this (m/s, >= 0): it is starting a lane
    # change into it (`crate::roles`, **[choice]**). Allowed: [0, 10].
    far_lane_lateral_mps: 0.2
    # ... or while it closes on the AV faster than this (m/s, >= 0): behind the AV and faster,
    # or ahead and slower. Such a vehicle could still move over where the AV merges, before its
    # sideways motion shows (**[choice]**). Allowed: [0, 100].
    far_lane_closing_mps: 3.0
    # Radar mounts.
    radars:
      # Front radar.
      front:
        # `header.frame_id` of its messages. Allowed: a non-empty frame id.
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
        # Its maximum range (m); tracks beyond 1.5× this + 5 m are rejected as absurd. Allowed:
        # [1, 1000].
        max_range_m: 150.0
        # Half its horizontal field of view (rad), for what it can see (`crate::visibility`).
        # Allowed: [0, 3.141592653589793].
        half_fov_rad: 0.5235987755982988
      # Rear radar.
      rear:
        # `header.frame_id` of its messages. Allowed: a non-empty frame id.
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
        # Its maximum range (m); tracks beyond 1.5× this + 5 m are rejected as absurd. Allowed:
        # [1, 1000].
        max_range_m: 100.0
        # Half its horizontal field of view (rad), for what it can see (`crate::visibility`).
        # Allowed: [0, 3.141592653589793].
        half_fov_rad: 0.5235987755982988
      # Left radar.
      left:
        # `header.frame_id` of its messages. Allowed: a non-empty frame id.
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
        # Its maximum range (m); tracks beyond 1.5× this + 5 m are rejected as absurd. Allowed:
        # [1, 1000].
        max_range_m: 40.0
        # Half its horizontal field of view (rad), for what it can see (`crate::visibility`).
        # Allowed: [0, 3.141592653589793].
        half_fov_rad: 1.3089969389957472
      # Right radar.
      right:
        # `header.frame_id` of its messages. Allowed: a non-empty frame id.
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
        # Its maximum range (m); tracks beyond 1.5× this + 5 m are rejected as absurd. Allowed:
        # [1, 1000].
        max_range_m: 40.0
        # Half its horizontal field of view (rad), for what it can see (`crate::visibility`).
        # Allowed: [0, 3.141592653589793].
        half_fov_rad: 1.3089969389957472
    # The AV's own sensors.
    ego_sensors:
      # Left camera frame id. Allowed: a non-empty frame id.
      camera_left_frame_id: "camera_left"
      # Right camera frame id. Allowed: a non-empty frame id.
      camera_right_frame_id: "camera_right"
      # GPS frame id. Allowed: a non-empty frame id.
      gps_frame_id: "gps"
      # The odometry's `child_frame_id` (the AV frame, which its twist is in). Allowed: a
      # non-empty frame id.
      odometry_frame_id: "base_link"
      # Standard deviation of a camera's lateral offset (m). Allowed: [0.001, 5].
      camera_offset_sd_m: 0.05
      # Standard deviation of the AV's heading estimate (rad); it rotates radar positions into
      # the road frame, so it is added to their variance (`(range · σ)²`). Allowed: [0, 0.5].
      heading_sd_rad: 0.004
      # GPS horizontal standard deviation used when a fix has no usable covariance (m). Allowed:
      # [0.001, 100].
      gps_sd_m: 0.5
      # Odometry speed standard deviation (m/s). Allowed: [0.001, 10].
      odometry_speed_sd_mps: 0.05
      # Standard deviation of a camera's marking heading (rad). Allowed: [0.00001, 0.5].
      camera_heading_sd_rad: 0.005
      # Odometry yaw-rate standard deviation (rad/s). Allowed: [0.000001, 1].
      odometry_yaw_rate_sd_radps: 0.002
    # Filter tuning.
    filter:
      # White-jerk spectral density of the AV's longitudinal model (m²/s⁵). Allowed: [0.0001,
      # 1000].
      ego_jerk_psd: 1.0
      # White-acceleration spectral density of the AV's lateral model (m²/s³). Allowed:
      # [0.0001, 1000].
      ego_lateral_psd: 0.5
      # White-jerk spectral density of a track's relative longitudinal model (m²/s⁵).
      # Allowed: [0.0001, 1000].
      track_jerk_psd: 4.0
      # White-acceleration spectral density of a track's relative lateral model (m²/s³).
      # Allowed: [0.0001, 1000].
      track_lateral_psd: 1.0
      # Standard deviation of a new track's relative acceleration (m/s²). Allowed: [0.01, 20].
      initial_accel_sd_mps2: 2.0
      # Floor on a radar position standard deviation (m). Allowed: [0.001, 10].
      min_position_sd_m: 0.1
      # Floor on a radar velocity standard deviation (m/s). Allowed: [0.001, 10].
      min_velocity_sd_mps: 0.05
    # Track management.
    tracker:
      # Association gate: squared Mahalanobis distance of the position innovation (2 degrees of
      # freedom; 13.8 ≈ 99.9 %). Allowed: [1, 1000].
      gate_chi2: 13.8
      # A track is dropped when unseen for longer than this (s). Allowed: [0.01, 10].
      max_unseen_s: 0.5
      # Updates needed before a track is reported. Allowed: 1..=100.
      confirm_hits: 3
      # Most tracks kept; beyond it the oldest-unseen are dropped. Allowed: 1..=10000.
      max_tracks: 128
      # Tracks closer than this along the road and laterally are merged (m). Allowed: [0, 5].
      merge_distance_m: 1.5
    # Bad-input limits.
    limits:
      # A radar message with more tracks than this is rejected whole. Allowed: 1..=100000.
      max_tracks_per_message: 256
      # Messages stamped more than this after `now` are rejected (s). Allowed: [0, 60].
      max_future_s: 0.5
      # Messages stamped more than this before `now` are rejected (s). Allowed: [0.01, 60].
      max_age_s: 1.0
      # Largest plausible speed or relative speed (m/s). Allowed: [1, 1000].
      max_speed_mps: 100.0
      # Most negative accepted odometry speed (m/s; noise around standstill). Allowed: [-100,
      # 0].
      min_speed_mps: -1.0
    # Stale sensor streams (`Surroundings.stale_sensors`).
    freshness:
      # Periods a stream may skip before it is stale (3: one or two lost messages are not).
      # Allowed: 1..=1000.
      cycles: 3
      # Period of each lane camera (s). Allowed: [0.001, 10].
      camera_period_s: 0.05
      # Period of each radar (s). Allowed: [0.001, 10].
      radar_period_s: 0.05
      # Period of the GPS (s). Allowed: [0.001, 10].
      gps_period_s: 0.1
      # Period of the wheel odometry (s). Allowed: [0.001, 10].
      odometry_period_s: 0.02
    # The mission's target lane (the lane the AV merges or changes into), for the neighbour
    # roles (`PerceptionInputs::target_lane`): 1 in the merge scenario, 3 in the lane change.
    # Allowed: 0 ..= 16.
    target_lane: 1
