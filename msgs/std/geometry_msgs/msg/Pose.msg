# A pose in free space: position and orientation.
# Field list of ROS 2 Jazzy geometry_msgs/msg/Pose.

Point position
Quaternion orientation
