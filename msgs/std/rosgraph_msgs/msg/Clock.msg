# Simulation time, published on /clock when use_sim_time is set.
# Field list of ROS 2 Jazzy rosgraph_msgs/msg/Clock.

builtin_interfaces/Time clock
