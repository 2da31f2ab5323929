# A discrete event of an experiment run, for evaluation and bag analysis.

# header.stamp: simulation time of the event.
std_msgs/Header header

uint8 EVENT_SCENARIO_START=0
uint8 EVENT_PREPARE_START=1     # merge State 2 entered / lane change requested (t0)
uint8 EVENT_MANEUVER_START=2    # lateral motion starts (t1)
uint8 EVENT_LANE_CROSSED=3      # the AV's centre crosses the lane marking (t2)
uint8 EVENT_MANEUVER_END=4      # the AV is settled in the target lane (t4)
uint8 EVENT_COLLISION=5         # footprints of the AV and another vehicle overlap
uint8 EVENT_MERGE_FAILED=6      # the AV reached the end of the merging lane unmerged
uint8 EVENT_SCENARIO_END=7
uint8 event

# Scenario / condition name, e.g. "merge_congested".
string scenario
# Decision strategy, e.g. "risk".
string strategy
# Seed of the traffic simulation.
uint64 seed
# Other vehicle involved (collision partner), 0 if none.
uint32 other_vehicle_id
# Free-form detail (human-readable).
string detail
