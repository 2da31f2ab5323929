# A log message, as published on /rosout.
# Field list and constants of ROS 2 Jazzy rcl_interfaces/msg/Log.

# Severity levels, matching rcutils.
uint8 DEBUG=10
uint8 INFO=20
uint8 WARN=30
uint8 ERROR=40
uint8 FATAL=50

# Time the message was published.
builtin_interfaces/Time stamp

# Severity level of this message (one of the constants above).
uint8 level

# Name of the logger (usually the node name).
string name

# The message text.
string msg

# Source file, function and line that produced the message.
string file
string function
uint32 line
