<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!--
  The ROS 2 package riskmerge: every node executable of the suite (sim_bridge, perception,
  risk_assessment, planner, controller, recorder, fault_injector) and the riskmerge CLI in
  lib/riskmerge/, the parameter files (config/) and the launch_ros launch files (launch/) in
  share/riskmerge/. A Cargo package (the root of the Cargo workspace) built by colcon with
  colcon-ros-cargo and cargo-ament-build; no ROS 2 install is needed to build it. README.md,
  "ROS 2 package (colcon)".

  The messages are the separate interface package riskmerge_msgs (msgs/, ament_cmake): the
  nodes do not need it (their message code is generated in Rust), ROS 2 tools do
  (ros2 topic echo).
-->
<package format="3">
  <name>riskmerge</name>
  <version>0.1.0</version>
  <description>
    Risk-based freeway merging and lane changing of an autonomous vehicle: the riskmerge
    node suite (simulator bridge, perception, risk assessment, planner, controller, bag
    recorder, fault injector), its parameter files and launch files.
  </description>
  <maintainer email="riskmerge@example.invalid">riskmerge maintainers</maintainer>
  <license>Apache-2.0</license>

  <export>
    <build_type>ament_cargo</build_type>
  </export>
</package>
