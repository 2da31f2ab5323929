# A key/value pair of a diagnostic status.
# Field list of ROS 2 Jazzy diagnostic_msgs/msg/KeyValue.

# What to label this value when viewing.
string key
# A value to track over time.
string value
