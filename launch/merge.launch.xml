<?xml version="1.0"?>
<!--
  One freeway merge with the riskmerge node suite, launch_ros form: each node is a
  <node pkg="riskmerge" exec="..."> of the installed ROS 2 package riskmerge (colcon build;
  README.md, "ROS 2 package (colcon)") with its parameters as <param from="$(find-pkg-share
  riskmerge)/config/..."> and <param name="..." value="...">: the very parameter files and
  values, in the same order, that launch-scripts/merge.launch.xml (the <executable> form)
  passes for the same arguments (tests/python/test_colcon_package.py checks it).

  Build and source the package (README.md has the colcon command), then:

    ros2 launch riskmerge merge.launch.xml condition:=congested seed:=3

  It ends when sim_bridge ends (end_with_sim_bridge.launch.py: Humble's XML frontend has no
  on_exit). The nodes' output goes where ROS 2 launch puts it (screen and ~/.ros/log). Not
  here: the summary line, the log directory, respawn with back-off, the timeout, the
  calibration pass of gap50 / gap85, fault injectors, bag directory and name. For those, run
  the <executable> form from a checkout with the installed binaries:

    ros2 launch launch-scripts/merge.launch.xml bin_dir:=$(ros2 pkg prefix riskmerge)/lib/riskmerge

  gap50 and gap85 need gaps_file, the planner parameter file of critical gaps that
  `riskmerge gaps` writes (its options condition and params-out). Any other parameter: a
  parameter file of your own, one more <param from="..."> (a later file wins).
-->
<launch>
  <arg name="condition" default="near-congested" description="uncongested | near-congested | congested"/>
  <arg name="strategy" default="risk" description="risk | gap50 | gap85 | ttc"/>
  <arg name="seed" default="1" description="traffic seed"/>
  <arg name="sensor_seed" default="1" description="sensor-noise seed"/>
  <arg name="clock_mode" default="lockstep" description="lockstep | realtime"/>
  <arg name="perception" default="sensors" description="sensors (the perception node estimates the surroundings from the simulated sensors) | ground-truth (sim_bridge publishes the exact surroundings, for evaluation)"/>
  <arg name="backend" default="builtin" description="traffic simulator of sim_bridge: builtin | sumo"/>
  <arg name="record" default="true" description="start the recorder (a bag of every topic, in bags/ of the working directory)"/>
  <arg name="gaps_file" default="" description="gap50 / gap85: planner parameter file of critical gaps"/>
  <arg name="namespace" default="" description="run the whole suite in this namespace (/av1): every node's namespace, its /clock remapped to NS/clock (as merge.sh --namespace)"/>

  <!-- The suite's /clock is its own simulator's: NS/clock in a namespace; in the root
       namespace (or under an including file's <push-ros-namespace>) the relative "clock". -->
  <let name="clock" value="$(eval '&quot;$(var namespace)/clock&quot; if &quot;$(var namespace)&quot; else &quot;clock&quot;')"/>
  <let name="config" value="$(find-pkg-share riskmerge)/config"/>
  <let name="map" value="$(var config)/map/merge.param.yaml"/>
  <let name="sensors" value="$(eval '&quot;$(var perception)&quot; == &quot;sensors&quot;')"/>
  <let name="gaps" value="$(eval '&quot;$(var gaps_file)&quot; != &quot;&quot;')"/>

  <include file="$(dirname)/end_with_sim_bridge.launch.py"/>

  <node pkg="riskmerge" exec="recorder" name="recorder" if="$(var record)" namespace="$(var namespace)">
    <param from="$(var config)/recorder.param.yaml"/>
    <param name="use_sim_time" value="true"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
  <node pkg="riskmerge" exec="risk_assessment" name="risk_assessment" namespace="$(var namespace)">
    <param from="$(var config)/suite.param.yaml"/>
    <param name="suite.clock_mode" value="$(var clock_mode)"/>
    <param from="$(var config)/risk_assessment.param.yaml"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
  <node pkg="riskmerge" exec="planner" name="planner" unless="$(var gaps)" namespace="$(var namespace)">
    <param from="$(var config)/suite.param.yaml"/>
    <param name="suite.clock_mode" value="$(var clock_mode)"/>
    <param from="$(var config)/planner.param.yaml"/>
    <param name="scenario" value="merge"/>
    <param name="merge.strategy" value="$(var strategy)"/>
    <param name="run.label" value="merge_$(var condition)"/>
    <param name="run.seed" value="$(var seed)"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
  <node pkg="riskmerge" exec="planner" name="planner" if="$(var gaps)" namespace="$(var namespace)">
    <param from="$(var config)/suite.param.yaml"/>
    <param name="suite.clock_mode" value="$(var clock_mode)"/>
    <param from="$(var config)/planner.param.yaml"/>
    <param name="scenario" value="merge"/>
    <param name="merge.strategy" value="$(var strategy)"/>
    <param name="run.label" value="merge_$(var condition)"/>
    <param name="run.seed" value="$(var seed)"/>
    <param from="$(var gaps_file)"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
  <node pkg="riskmerge" exec="controller" name="controller" namespace="$(var namespace)">
    <param from="$(var config)/suite.param.yaml"/>
    <param name="suite.clock_mode" value="$(var clock_mode)"/>
    <param from="$(var config)/controller.param.yaml"/>
    <param from="$(var map)"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
  <node pkg="riskmerge" exec="perception" name="perception" if="$(var sensors)" namespace="$(var namespace)">
    <param from="$(var config)/suite.param.yaml"/>
    <param name="suite.clock_mode" value="$(var clock_mode)"/>
    <param from="$(var config)/perception.param.yaml"/>
    <param from="$(var map)"/>
    <param name="target_lane" value="1"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
  <node pkg="riskmerge" exec="sim_bridge" exec_name="sim_bridge" name="sim_bridge" namespace="$(var namespace)">
    <param from="$(var config)/suite.param.yaml"/>
    <param name="suite.clock_mode" value="$(var clock_mode)"/>
    <param from="$(var config)/sim_bridge.param.yaml"/>
    <param from="$(var map)"/>
    <param name="kind" value="merge"/>
    <param name="condition" value="$(var condition)"/>
    <param name="strategy" value="$(var strategy)"/>
    <param name="seed" value="$(var seed)"/>
    <param name="sensor_seed" value="$(var sensor_seed)"/>
    <param name="perception" value="$(var perception)"/>
    <param name="record" value="$(var record)"/>
    <param name="backend" value="$(var backend)"/>
    <remap from="/clock" to="$(var clock)"/>
  </node>
</launch>
