# Ground truth of the whole simulation at one step (evaluation only). Published by sim_bridge.

# header.stamp: simulation time of the step.
std_msgs/Header header
# Simulation step counter.
uint64 step
# Every vehicle in the simulation.
VehicleState[] vehicles
