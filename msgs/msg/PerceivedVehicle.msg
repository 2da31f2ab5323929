# A surrounding vehicle as perception estimated it from the radar tracks (never ground truth).

# False when no vehicle is in this role (all other fields are then 0).
bool present

# Radar track id after association over time.
uint32 track_id

# Bumper-to-bumper longitudinal gap to the AV [m] (front bumper to rear bumper of whichever
# vehicle is behind); negative means longitudinal overlap.
float64 gap_m

# Speed along the road [m/s].
float64 speed_mps

# Acceleration along the road [m/s^2], estimated from the track history.
float64 accel_mps2

# Centre of the vehicle relative to the AV's centre, in the AV frame (x forward, y left) [m].
geometry_msgs/Point relative_position

# Estimated overall length of the vehicle [m] (from the radar size readings); the planner's
# lane-change constraints need it (vehicle 1's length between the AV and vehicle 2).
float64 length_m
