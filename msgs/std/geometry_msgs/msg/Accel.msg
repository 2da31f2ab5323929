# Acceleration in free space: linear (m/s^2) and angular (rad/s^2) parts.
# Field list of ROS 2 Jazzy geometry_msgs/msg/Accel.

Vector3  linear
Vector3  angular
