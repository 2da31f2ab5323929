<?xml version="1.0"?>
<!--
  One discretionary lane change with the riskmerge node suite, for users with ROS 2 (`ros2 launch`):

    ros2 launch launch-scripts/lane_change.launch.xml bin_dir:=$PWD/target/debug root:=$PWD \
        condition:=congested strategy:=risk seed:=3 clock_mode:=lockstep

  The nodes are cargo binaries, not a ROS package, so `<node pkg=... exec=...>` cannot find
  them: each is an `<executable cmd="...">` with its path under `bin_dir` (build them first with
  `cargo build --workspace --bins`). sim_bridge prints the run summary and exits at the
  end of the scenario; `on_exit="shutdown"` then stops every other process, as lane_change.sh does.
  Each node is given only its own parameters: /** (suite.param.yaml), its own file, the
  road (config/map/lane_change.param.yaml) where it needs it, and the run's arguments as its own keys.
  With riskmerge_msgs built in the workspace, `ros2 topic echo /risk/merge` shows the posteriors.
-->
<launch>
  <arg name="root" default="."/>
  <arg name="bin_dir" default="$(var root)/target/debug"/>
  <arg name="scenario" default="lane-change"/>
  <arg name="condition" default="near-congested"/>
  <arg name="strategy" default="risk"/>
  <arg name="seed" default="1"/>
  <arg name="sensor_seed" default="1"/>
  <arg name="clock_mode" default="lockstep"/>
  <arg name="perception" default="ground-truth"/>
  <!-- respawn:=true restarts a node that dies (not sim_bridge), like the respawn option of merge.sh -->
  <arg name="respawn" default="false"/>
  <arg name="respawn_delay" default="1.0"/>
  <let name="cfg" value="$(var root)/config"/>
  <!-- gap50 / gap85: the critical gaps of the condition, a planner parameter file written by
       `riskmerge gaps` (its options: condition C, params-out FILE); pass gaps_file:=FILE -->
  <arg name="gaps_file" default="$(var root)/config/planner.param.yaml"/>
  <let name="suite" value="--ros-args --params-file $(var cfg)/suite.param.yaml -p suite.clock_mode:=$(var clock_mode)"/>
  <let name="map" value="$(var cfg)/map/lane_change.param.yaml"/>

  <executable name="risk_assessment" output="screen" respawn="$(var respawn)" respawn_delay="$(var respawn_delay)"
      cmd="$(var bin_dir)/risk_assessment $(var suite) --params-file $(var cfg)/risk_assessment.param.yaml"/>
  <executable name="planner" output="screen" respawn="$(var respawn)" respawn_delay="$(var respawn_delay)"
      cmd="$(var bin_dir)/planner $(var suite) --params-file $(var cfg)/planner.param.yaml --params-file $(var gaps_file) -p scenario:=lane_change -p lane_change.strategy:=$(var strategy) -p lane_change.origin_lane:=2 -p lane_change.target_lane:=3 -p run.label:=$(var scenario)_$(var condition) -p run.seed:=$(var seed)"/>
  <executable name="controller" output="screen" respawn="$(var respawn)" respawn_delay="$(var respawn_delay)"
      cmd="$(var bin_dir)/controller $(var suite) --params-file $(var cfg)/controller.param.yaml --params-file $(var map)"/>
  <executable name="recorder" output="screen"
      cmd="$(var bin_dir)/recorder --ros-args --params-file $(var cfg)/recorder.param.yaml -p use_sim_time:=true"/>
  <executable name="sim_bridge" output="screen" on_exit="shutdown"
      cmd="$(var bin_dir)/sim_bridge $(var suite) --params-file $(var cfg)/sim_bridge.param.yaml --params-file $(var map) -p kind:=$(var scenario) -p condition:=$(var condition) -p strategy:=$(var strategy) -p seed:=$(var seed) -p sensor_seed:=$(var sensor_seed) -p perception:=$(var perception)"/>
</launch>
