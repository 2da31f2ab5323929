# A universally unique identifier (RFC 4122), 128 bits.
# Field list of ROS 2 Jazzy unique_identifier_msgs/msg/UUID.

uint8[16] uuid
