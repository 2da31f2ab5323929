# State of the planner: merge finite-state machine (METHOD.md section 7) or lane-change
# module (section 8), the lanes, and any acceleration override sent to the controller.

std_msgs/Header header

# Which scenario the planner runs.
uint8 MODE_MERGE=0
uint8 MODE_LANE_CHANGE=1
uint8 mode

# Merge FSM states (Figure 4.3).
uint8 STATE_LANE_KEEPING=1    # State 1: lane keeping + IDM
uint8 STATE_PREPARE_MERGE=2   # State 2: in the merging zone, evaluating the strategy
uint8 STATE_MERGING=3         # State 3: MPC to the target lane, IDM on the lead
# Lane-change states.
uint8 STATE_LC_KEEPING=10     # lane keeping, no lane change requested
uint8 STATE_LC_GAP_SELECTION=11  # stage 1: adjusting speed to a gap
uint8 STATE_LC_MANEUVERING=12    # stage 2: moving to the target lane
uint8 STATE_LC_DONE=13           # in the target lane
uint8 state

# Decision strategy, e.g. "risk", "gap50", "gap85", "ttc".
string strategy

# Lane the AV is in and the lane it should be in (numbering as in Surroundings).
int32 current_lane
int32 target_lane

# When true the controller applies accel_override_mps2 instead of its IDM acceleration.
bool has_accel_override
float64 accel_override_mps2

# Why the planner is in this state (human-readable, for logs and plots).
string reason

# Time spent in the current state [s].
float64 time_in_state_s
