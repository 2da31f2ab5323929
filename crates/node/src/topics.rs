//! Topic names of the suite (all remappable with `-r from:=to`) and their QoS.
//!
//! The pipeline's names are namespace-relative (`risk/merge`): in the root namespace they
//! resolve to `/risk/merge`, and `-r __ns:=/av1` (or a launch file's namespace) moves a whole
//! suite to `/av1/risk/merge`, so two suites share a ROS domain. `/clock`, `/diagnostics` and
//! `/rosout` stay absolute, as in ROS 2 (remap `/clock` per suite when each has its own
//! simulator: `launch-scripts/merge.sh --namespace` does).

use riskmerge_ros::{QosProfile, qos};

/// Ground truth traffic (`riskmerge_msgs/TrafficState`), for evaluation only.
pub const GROUND_TRUTH: &str = "sim/ground_truth";
/// Simulator events (`riskmerge_msgs/ManeuverEvent`: scenario start/end, collision).
pub const SIM_EVENTS: &str = "sim/events";
/// Perception output (`riskmerge_msgs/Surroundings`).
pub const SURROUNDINGS: &str = "perception/surroundings";
/// Merge posteriors (`riskmerge_msgs/MergeRisk`).
pub const MERGE_RISK: &str = "risk/merge";
/// Lane-change risk (`riskmerge_msgs/LaneChangeRisk`).
pub const LANE_CHANGE_RISK: &str = "risk/lane_change";
/// Planner state (`riskmerge_msgs/PlannerState`).
pub const PLANNER_STATE: &str = "planner/state";
/// Planner transitions (`riskmerge_msgs/ManeuverEvent`).
pub const PLANNER_EVENTS: &str = "planner/events";
/// The AV command (`ackermann_msgs/AckermannDriveStamped`).
pub const COMMAND: &str = "control/command";
/// Left lane camera (`riskmerge_msgs/LaneMarking`).
pub const CAMERA_LEFT: &str = "sensors/camera_left/lane_marking";
/// Right lane camera.
pub const CAMERA_RIGHT: &str = "sensors/camera_right/lane_marking";
/// Radars (`radar_msgs/RadarTracks`), in the sensor suite's order front, rear, left, right.
pub const RADARS: [&str; 4] = [
    "sensors/radar_front/tracks",
    "sensors/radar_rear/tracks",
    "sensors/radar_left/tracks",
    "sensors/radar_right/tracks",
];
/// GPS (`sensor_msgs/NavSatFix`).
pub const GPS: &str = "sensors/gps/fix";
/// The AV's odometry (`nav_msgs/Odometry`, frame `odom`, child `base_link`): the wheel
/// odometry's speed and yaw rate in its twist, sim_bridge's pose of the AV. `/odom` is the
/// name ROS users expect for it (REP 105's odom frame; what ros2_control's
/// diff_drive_controller, Gazebo's odometry publisher and Nav2's default `odom_topic` use),
/// so a localisation stack publishing there (or remapped there) replaces sim_bridge's.
/// Namespace-relative like the pipeline (and so are `tf` / `tf_static`: two suites in
/// `/av1` and `/av2` each have their own `odom` → `base_link`, as namespaced Nav2 robots
/// remap `/tf:=tf`).
pub const ODOMETRY: &str = "odom";
/// Transforms that change (`tf2_msgs/TFMessage`): `map` → `odom` → `base_link`.
pub const TF: &str = "tf";
/// Transforms that never change (`tf2_msgs/TFMessage`): `base_link` → the sensor frames.
pub const TF_STATIC: &str = "tf_static";

/// The road as markers (`visualization_msgs/MarkerArray`, frame `map`: surfaces and lane
/// lines, namespace `lanes`), published once by sim_bridge, transient local ([`scene_road`]).
pub const SCENE_ROAD: &str = "scene/road";
/// The moving scene as markers (`visualization_msgs/MarkerArray`, frame `map`: `DELETEALL`,
/// then every vehicle's footprint in `vehicles`, the AV's in `av`, the AV's risk and the
/// lead / lag labels in `risk`), by sim_bridge at its `scene.rate_hz` ([`scene`]).
pub const SCENE_MARKERS: &str = "scene/markers";

/// QoS of `/scene/markers`: reliable, volatile, keep last 10 — what RViz's and Foxglove's
/// marker displays expect of a visualization topic (rclcpp's default QoS).
pub fn scene() -> QosProfile {
    qos::reliable(10)
}

/// QoS of `/scene/road`: reliable, transient local, keep last 1 (as `/tf_static`): published
/// once, a display that subscribes later still gets it.
pub fn scene_road() -> QosProfile {
    qos::latched()
}

/// History depth of `/tf` (tf2's `DynamicBroadcasterQoS`).
pub const TF_DEPTH: usize = 100;

/// QoS of `/tf`: reliable, volatile, keep last 100 — tf2's `TransformBroadcaster`
/// (`DynamicBroadcasterQoS`), which every `TransformListener` matches.
pub fn tf() -> QosProfile {
    qos::reliable(TF_DEPTH)
}

/// QoS of `/tf_static`: reliable, transient local, keep last 1 — tf2's
/// `StaticTransformBroadcaster` (`StaticBroadcasterQoS`): one message with every static
/// transform, delivered to late joiners.
pub fn tf_static() -> QosProfile {
    qos::latched()
}

/// History depth of the lockstep pipeline topics: enough for every sample of a few steps.
pub const PIPELINE_DEPTH: usize = 64;

/// QoS of every pipeline topic (sensors included): reliable, keep last
/// [`PIPELINE_DEPTH`]. Reliable sensors keep lockstep runs lossless; best-effort readers
/// (e.g. `ros2 topic echo --qos-reliability best_effort`) still match.
pub fn pipeline() -> QosProfile {
    qos::reliable(PIPELINE_DEPTH)
}

/// QoS of the readers of raw sensors and of perception's `/clock`, by clock mode. In
/// lockstep, [`pipeline`] (reliable: every sample of every step, so the run is
/// deterministic). In real time, best effort (volatile, keep last [`PIPELINE_DEPTH`]): a
/// best-effort reader matches reliable and best-effort writers alike, so a sensor driver
/// publishing with rclcpp's `SensorDataQoS` or a simulator's `/clock` (Gazebo, AWSIM: best
/// effort, `ClockQoS`) is read as well as sim_bridge's reliable writers.
pub fn sensor_input(mode: crate::params::ClockMode) -> QosProfile {
    match mode {
        crate::params::ClockMode::Lockstep => pipeline(),
        crate::params::ClockMode::Realtime => qos::best_effort(PIPELINE_DEPTH),
    }
}

/// QoS of `/sim/events` and `/planner/events`: reliable, deep (events are rare).
pub fn events() -> QosProfile {
    qos::reliable(256)
}
