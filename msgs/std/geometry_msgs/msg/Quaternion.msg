# An orientation in free space in quaternion form (identity by default).
# Field list and defaults of ROS 2 Jazzy geometry_msgs/msg/Quaternion.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
