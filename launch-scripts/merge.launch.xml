<?xml version="1.0"?>
<!--
  One freeway merge with the riskmerge node suite: the launch twin of merge.sh. It starts the
  same nodes (sim_bridge, risk_assessment, planner, controller, perception with
  perception:=sensors, the recorder, fault injectors), takes the same options as launch
  arguments, ends the whole launch when sim_bridge ends and prints the same summary
  (summary: {...}, bag: ..., logs: DIR). It does not build: build the binaries first (cargo
  build, workspace, bins).

  With ROS 2's own launch library, no ROS 2 install needed (Humble or Jazzy; from the
  repository root, ../shared/tools/ros2_launch/README.md):

    ../shared/tools/ros2_launch/ros2-launch jazzy launch-scripts/merge.launch.xml \
        condition:=congested strategy:=risk seed:=3 clock_mode:=lockstep
    ../shared/tools/ros2_launch/ros2-launch humble launch-scripts/merge.launch.xml seed:=3

  With ROS 2 sourced (from any directory; ros2 launch FILE with show-args lists the arguments):

    ros2 launch launch-scripts/merge.launch.xml condition:=congested seed:=3 bag_dir:=/tmp/bags

  The body is launch-scripts/riskmerge_suite.launch.py, included with every argument: Humble's
  XML frontend cannot end a launch when one process exits (no on_exit on executable, no
  event handlers), an executable cmd passes a var holding blanks as one argv element, and the
  summary, respawn limits and the gap50/gap85 calibration pass need logic. It uses only the
  launch API that Humble and Jazzy share (OnProcessExit, ExecuteProcess with an argv list).

  Options of merge.sh and their launch arguments: condition, strategy, seed, sensor-seed
  (sensor_seed), clock (clock_mode), perception, backend, duration, warm-up (warm_up), timeout,
  no-record (record:=false), live, live-port (live:=true, live_port: the live_view node,
  the topics over the Foxglove WebSocket protocol; prints live: ws://127.0.0.1:PORT), bag-dir, bag-name, bag-form (bag_dir, bag_name, bag_form), log-dir
  (log_dir: node logs NODE.out / NODE.log and the pids file, as merge.sh writes them), domain,
  namespace,
  rt-priority (rt_priority), respawn, respawn-delay, respawn-limit (respawn, respawn_delay,
  respawn_limit: the same back-off as merge.sh on Humble and Jazzy alike, not launch's own
  respawn), node-args NODE "ARGS" (NODE_args:="ARGS", e.g. risk_assessment_args), fault "ARGS"
  (fault:="ARGS", several separated by semicolons). Not here: no-build (launch does not build).
  The environment variables of merge.sh (RISKMERGE_BIN_DIR, RISKMERGE_WRAP_NODE, ROS_DOMAIN_ID,
  ROS_AUTOMATIC_DISCOVERY_RANGE, ROS_STATIC_PEERS) work the same. Exit status: 0 when the
  scenario ran to its end; 1 (with the reason logged by launch) when sim_bridge failed, a node
  died, the timeout passed or the launch was interrupted.
-->
<launch>
  <let name="scenario" value="merge"/>
  <arg name="root" default="$(dirname)/.." description="repository root (config/ is read from it)"/>
  <arg name="bin_dir" default="" description="node binaries (default: RISKMERGE_BIN_DIR, else CARGO_TARGET_DIR or root/target, /debug)"/>
  <arg name="condition" default="near-congested" description="uncongested | near-congested | congested"/>
  <arg name="strategy" default="risk" description="risk | gap50 | gap85 | ttc"/>
  <arg name="seed" default="1" description="traffic seed"/>
  <arg name="sensor_seed" default="1" description="sensor-noise seed"/>
  <arg name="clock_mode" default="lockstep" description="lockstep | realtime"/>
  <arg name="perception" default="sensors" description="sensors (the perception node estimates the surroundings from the simulated sensors) | ground-truth (sim_bridge publishes the exact surroundings, for evaluation)"/>
  <arg name="backend" default="builtin" description="traffic simulator of sim_bridge: builtin | sumo"/>
  <arg name="duration" default="" description="simulated run length after the AV appears, s (sim_bridge max_run_s; empty: its file's)"/>
  <arg name="warm_up" default="" description="traffic-only warm-up, s (sim_bridge warm_up_s; empty: its file's)"/>
  <arg name="timeout" default="600" description="wall-clock limit of the whole run, s (0: none)"/>
  <arg name="record" default="true" description="start the recorder (a bag of every topic)"/>
  <arg name="live" default="false" description="also start the live_view node: the topics over the Foxglove WebSocket protocol (Foxglove app, Lichtblick); prints live: ws://HOST:PORT"/>
  <arg name="live_port" default="8765" description="port of the live view (0: any free port)"/>
  <arg name="bag_dir" default="" description="directory the bag is written into (default: bags/ of the working directory)"/>
  <arg name="bag_name" default="" description="bag name (default: riskmerge_YYYYmmdd_HHMMSS, UTC)"/>
  <arg name="bag_form" default="" description="directory (NAME/NAME_0.mcap + metadata.yaml, default) | file (NAME.mcap)"/>
  <arg name="log_dir" default="" description="node logs and pids (default: a new directory under TMPDIR or /tmp)"/>
  <arg name="domain" default="" description="ROS_DOMAIN_ID of the nodes (default: the environment's)"/>
  <arg name="namespace" default="" description="run the whole suite in this namespace (/av1): every node -r __ns:=NS, its /clock remapped to NS/clock"/>
  <arg name="rt_priority" default="10" description="realtime clock: SCHED_FIFO priority of the nodes, sim_bridge one above (0: normal scheduler)"/>
  <arg name="respawn" default="false" description="restart a node (not sim_bridge) that exits before the run ends"/>
  <arg name="respawn_delay" default="1" description="wait before the first restart of a node, s; each further one waits twice as long, at most 30 s"/>
  <arg name="respawn_limit" default="5" description="restart one node at most this often; past it a recorder stays down, another node ends the run"/>
  <arg name="gaps_file" default="" description="gap50 / gap85: planner parameter file of critical gaps (default: written by riskmerge gaps for the condition)"/>
  <arg name="fault" default="" description="ros-args of a fault_injector node to start as well; several separated by semicolons"/>
  <arg name="output" default="log" description="node output as launch has it: log (stderr on screen, all in launch's log) | screen | both | own_log | full; log_dir gets it in any case"/>
  <arg name="sim_bridge_args" default="" description="extra ros-args for sim_bridge"/>
  <arg name="perception_args" default="" description="extra ros-args for perception"/>
  <arg name="risk_assessment_args" default="" description="extra ros-args for risk_assessment"/>
  <arg name="planner_args" default="" description="extra ros-args for planner"/>
  <arg name="controller_args" default="" description="extra ros-args for controller"/>
  <arg name="recorder_args" default="" description="extra ros-args for recorder"/>
  <arg name="live_view_args" default="" description="extra ros-args for live_view"/>

  <include file="$(dirname)/riskmerge_suite.launch.py">
    <arg name="scenario" value="$(var scenario)"/>
    <arg name="root" value="$(var root)"/>
    <arg name="bin_dir" value="$(var bin_dir)"/>
    <arg name="condition" value="$(var condition)"/>
    <arg name="strategy" value="$(var strategy)"/>
    <arg name="seed" value="$(var seed)"/>
    <arg name="sensor_seed" value="$(var sensor_seed)"/>
    <arg name="clock_mode" value="$(var clock_mode)"/>
    <arg name="perception" value="$(var perception)"/>
    <arg name="backend" value="$(var backend)"/>
    <arg name="duration" value="$(var duration)"/>
    <arg name="warm_up" value="$(var warm_up)"/>
    <arg name="timeout" value="$(var timeout)"/>
    <arg name="record" value="$(var record)"/>
    <arg name="live" value="$(var live)"/>
    <arg name="live_port" value="$(var live_port)"/>
    <arg name="bag_dir" value="$(var bag_dir)"/>
    <arg name="bag_name" value="$(var bag_name)"/>
    <arg name="bag_form" value="$(var bag_form)"/>
    <arg name="log_dir" value="$(var log_dir)"/>
    <arg name="domain" value="$(var domain)"/>
    <arg name="namespace" value="$(var namespace)"/>
    <arg name="rt_priority" value="$(var rt_priority)"/>
    <arg name="respawn" value="$(var respawn)"/>
    <arg name="respawn_delay" value="$(var respawn_delay)"/>
    <arg name="respawn_limit" value="$(var respawn_limit)"/>
    <arg name="gaps_file" value="$(var gaps_file)"/>
    <arg name="fault" value="$(var fault)"/>
    <arg name="output" value="$(var output)"/>
    <arg name="sim_bridge_args" value="$(var sim_bridge_args)"/>
    <arg name="perception_args" value="$(var perception_args)"/>
    <arg name="risk_assessment_args" value="$(var risk_assessment_args)"/>
    <arg name="planner_args" value="$(var planner_args)"/>
    <arg name="controller_args" value="$(var controller_args)"/>
    <arg name="recorder_args" value="$(var recorder_args)"/>
    <arg name="live_view_args" value="$(var live_view_args)"/>
  </include>
</launch>
