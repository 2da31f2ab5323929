# Velocity in free space: linear (m/s) and angular (rad/s) parts.
# Field list of ROS 2 Jazzy geometry_msgs/msg/Twist.

Vector3  linear
Vector3  angular
