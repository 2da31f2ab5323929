# Parameters `autoware_adapter` (riskmerge_autoware_adapter::config::AdapterConfig), generated
# from AdapterConfig::default(). Do not edit: change the Rust default or doc comment and
# regenerate (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole adapter config.
autoware_adapter:
  ros__parameters:
    # The mission's target lane (the map's numbering): `lead` / `lag` are named in it. Outside
    # the map's lanes: the lane left of the AV's (right on the leftmost lane). Allowed: 0 ..=
    # 16.
    target_lane: 1
    # AV length (m): gaps are bumper to bumper (Autoware's `vehicle_info` length). Allowed: [1,
    # 30].
    ego_length_m: 5.0
    # The frame the map file's road frame is (x along the road, y to the left, lane k centred at
    # y = k · lane width): `header.frame_id` of the odometry and of objects given in map
    # coordinates. Allowed: a non-empty frame id.
    map_frame_id: "map"
    # The AV's body frame: the odometry's `child_frame_id` (its twist is in it); objects stamped
    # in this frame are moved into the map frame with the paired odometry pose. Allowed: a
    # non-empty frame id; a frame other than map_frame_id.
    base_frame_id: "base_link"
    # An object message with more objects than this is rejected whole (the cycle's surroundings
    # are then unknown). Allowed: [1, 4096].
    max_objects: 256
    # A `POLYGON` shape with more footprint points than this rejects its message. Allowed: [3,
    # 1024].
    max_footprint_points: 64
    # An object is in a lane when its footprint's bounding box (rotated to the road) overlaps
    # the lane's band by more than this (m), or by more than half its own width when it is
    # narrower — the simulator's rule (`drivers.lane_overlap_min`). Allowed: [0, 2].
    lane_overlap_min_m: 0.1
    # An object whose heading over the road is turned by more than this (rad) towards an
    # adjacent lane, its centre not yet heading back to its own lane's centre, is leaving its
    # lane: it is in the adjacent lane too (the simulator counts a vehicle in its target lane
    # from the start of its lane change, when its heading first turns; an object list carries no
    # turn signal). 0: any turn. A stack with noisy headings may raise it. Allowed: [0, 0.5].
    lane_change_heading_rad: 0.0
    # A vehicle in the lane beyond the target lane is `far_lead` / `far_lag` while it moves
    # sideways towards the target lane faster than this (m/s), as in perception. Allowed: [0,
    # 10].
    far_lane_lateral_mps: 0.2
    # ... or while it closes on the AV faster than this (m/s), as in perception. Allowed: [0,
    # 100].
    far_lane_closing_mps: 3.0
    # Real time: the newest odometry is paired with an object message only when it is at most
    # this much older (s); else the cycle's surroundings are unknown. In lockstep the odometry
    # of the same stamp is paired. Allowed: (0, 10].
    odometry_max_age_s: 0.2
    # The newest `/localization/acceleration` sample is the ego acceleration when it is at most
    # this much older than the cycle (s); else the acceleration is the difference of the last
    # two odometry speeds. Allowed: (0, 10].
    acceleration_max_age_s: 0.2
    # Also publish the suite's controller command (`control/command`, Ackermann) as Autoware's
    # `/control/command/control_cmd` (`autoware_control_msgs/Control`).
    publish_control: false
