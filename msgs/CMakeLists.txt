cmake_minimum_required(VERSION 3.8)
project(riskmerge_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

# Every message of msg/ (the Rust crate in rust/ reads the same files at build time).
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/LaneChangeRisk.msg"
  "msg/LaneMarking.msg"
  "msg/ManeuverEvent.msg"
  "msg/MergeRisk.msg"
  "msg/PerceivedVehicle.msg"
  "msg/PlannerState.msg"
  "msg/RiskOptimum.msg"
  "msg/SideRisk.msg"
  "msg/Surroundings.msg"
  "msg/TrafficState.msg"
  "msg/VehicleState.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
