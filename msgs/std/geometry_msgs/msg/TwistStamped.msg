# A twist with reference coordinate frame and timestamp.
# Field list of ROS 2 Jazzy geometry_msgs/msg/TwistStamped.

std_msgs/Header header
Twist twist
