# Standard metadata for higher-level stamped data types.
# Field list of ROS 2 Jazzy std_msgs/msg/Header.

# Acquisition time of the data.
builtin_interfaces/Time stamp

# Coordinate frame the data is associated with.
string frame_id
