# The AV's own state and its neighbours, as perception estimated them from the raw sensors.
# Vehicle roles follow METHOD.md "Names of the surrounding vehicles". Published on
# /perception/surroundings.

std_msgs/Header header

# AV speed [m/s] and acceleration [m/s^2].
float64 ego_speed_mps
float64 ego_accel_mps2

# Lane the AV is in, in the road map's numbering (riskmerge roads: 0 is the merging lane,
# freeway lanes 1, 2, 3 increasing to the left). -1 when unknown.
int32 lane_index

# Lateral offset of the AV from its lane centreline [m], positive to the left.
float64 cross_track_error_m

# AV heading relative to the lane direction [rad], positive counter-clockwise.
float64 heading_error_rad

# Distance from the AV to the end of the merging lane [m]; valid only when
# remaining_distance_valid is true (no merging lane ahead otherwise; the value is then 0).
bool remaining_distance_valid
float64 remaining_distance_m

# Target lane, downstream of the AV (lane change: vehicle 3).
PerceivedVehicle lead
# Target lane, upstream of the AV (lane change: vehicle 1).
PerceivedVehicle lag
# Current lane, downstream (merge: front vehicle in the merge lane; lane change: vehicle 4).
PerceivedVehicle front
# Current lane, upstream.
PerceivedVehicle following
# Target lane, upstream of the lag vehicle (lane change: vehicle 2).
PerceivedVehicle lag2

# Raw sensor streams (their frame ids, e.g. "gps", "radar_front") from which perception had
# no new message within its freshness bound at this cycle; empty when every stream is fresh
# (always empty for ground-truth surroundings). The planner starts no maneuver while it is
# not empty; lane keeping and IDM go on with what is left.
string[] stale_sensors

# The lane beyond the target lane (on its far side from the AV; lane 2 during a merge into
# lane 1), downstream and upstream of the AV: vehicles there may move into the target lane
# while the AV does. Absent when the map has no such lane or nothing is seen there.
PerceivedVehicle far_lead
PerceivedVehicle far_lag

# A lane beside the AV's that ends ahead (the merging lane beside lane 1): the nearest
# vehicle in it ahead of the AV, before the lane's end. It has to leave its lane and may cut
# in front of the AV. Absent otherwise.
PerceivedVehicle merging

# How far upstream of the AV's rear bumper perception sees the target lane [m]: up to where
# the lane centre first leaves every radar's field of view and range or is hidden behind a
# tracked vehicle (a lag vehicle hides what is behind it). Meaningful only when
# lag_view_limited is true; false means unlimited (ground truth).
bool lag_view_limited
float64 lag_view_m
