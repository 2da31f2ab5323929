# Diagnostic information published on /diagnostics.
# Field list of ROS 2 Jazzy diagnostic_msgs/msg/DiagnosticArray.

std_msgs/Header header
DiagnosticStatus[] status
