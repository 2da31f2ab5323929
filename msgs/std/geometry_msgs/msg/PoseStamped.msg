# A pose with reference coordinate frame and timestamp.
# Field list of ROS 2 Jazzy geometry_msgs/msg/PoseStamped.

std_msgs/Header header
Pose pose
