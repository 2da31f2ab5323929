//! The adapter's parameters; every default is in the [`Default`] impl here and
//! `config/autoware_adapter.param.yaml` is generated from it (`riskmerge params gen`).
//!
//! The road is not here: the adapter reads the map (`riskmerge_map::MapConfig`, parameters
//! `map.*` of `config/map/<scenario>.param.yaml`), the file every other node reads.

use riskmerge_params::{Checker, NodeConfig, Range};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The whole adapter config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AdapterConfig {
    /// The mission's target lane (the map's numbering): `lead` / `lag` are named in it.
    /// Outside the map's lanes: the lane left of the AV's (right on the leftmost lane).
    pub target_lane: u8,
    /// AV length (m): gaps are bumper to bumper (Autoware's `vehicle_info` length).
    pub ego_length_m: f64,
    /// The frame the map file's road frame is (x along the road, y to the left, lane k
    /// centred at y = k · lane width): `header.frame_id` of the odometry and of objects
    /// given in map coordinates.
    pub map_frame_id: String,
    /// The AV's body frame: the odometry's `child_frame_id` (its twist is in it); objects
    /// stamped in this frame are moved into the map frame with the paired odometry pose.
    pub base_frame_id: String,
    /// An object message with more objects than this is rejected whole (the cycle's
    /// surroundings are then unknown).
    pub max_objects: u32,
    /// A `POLYGON` shape with more footprint points than this rejects its message.
    pub max_footprint_points: u32,
    /// An object is in a lane when its footprint's bounding box (rotated to the road)
    /// overlaps the lane's band by more than this (m), or by more than half its own width
    /// when it is narrower — the simulator's rule (`drivers.lane_overlap_min`).
    pub lane_overlap_min_m: f64,
    /// An object whose heading over the road is turned by more than this (rad) towards an
    /// adjacent lane, its centre not yet heading back to its own lane's centre, is leaving
    /// its lane: it is in the adjacent lane too (the simulator counts a vehicle in its
    /// target lane from the start of its lane change, when its heading first turns; an
    /// object list carries no turn signal). 0: any turn. A stack with noisy headings may
    /// raise it.
    pub lane_change_heading_rad: f64,
    /// A vehicle in the lane beyond the target lane is `far_lead` / `far_lag` while it
    /// moves sideways towards the target lane faster than this (m/s), as in perception.
    pub far_lane_lateral_mps: f64,
    /// ... or while it closes on the AV faster than this (m/s), as in perception.
    pub far_lane_closing_mps: f64,
    /// Real time: the newest odometry is paired with an object message only when it is at
    /// most this much older (s); else the cycle's surroundings are unknown. In lockstep
    /// the odometry of the same stamp is paired.
    pub odometry_max_age_s: f64,
    /// The newest `/localization/acceleration` sample is the ego acceleration when it is
    /// at most this much older than the cycle (s); else the acceleration is the difference
    /// of the last two odometry speeds.
    pub acceleration_max_age_s: f64,
    /// Also publish the suite's controller command (`control/command`, Ackermann) as
    /// Autoware's `/control/command/control_cmd` (`autoware_control_msgs/Control`).
    pub publish_control: bool,
}

impl Default for AdapterConfig {
    /// The parameters it shares with perception (target lane, the AV's length, the far-lane
    /// rule) take perception's defaults: one place per default.
    fn default() -> Self {
        let perception = riskmerge_perception::PerceptionConfig::default();
        AdapterConfig {
            target_lane: perception.target_lane,
            ego_length_m: perception.ego_length_m,
            map_frame_id: "map".to_owned(),
            base_frame_id: "base_link".to_owned(),
            max_objects: 256,
            max_footprint_points: 64,
            lane_overlap_min_m: 0.1,
            lane_change_heading_rad: 0.0,
            far_lane_lateral_mps: perception.far_lane_lateral_mps,
            far_lane_closing_mps: perception.far_lane_closing_mps,
            odometry_max_age_s: 0.2,
            acceleration_max_age_s: 0.2,
            publish_control: false,
        }
    }
}

fn non_empty(c: &mut Checker, key: &str, v: &str) {
    c.rule(key, format!("{v:?}"), !v.is_empty(), "a non-empty frame id");
}

impl NodeConfig for AdapterConfig {
    const NODE_NAME: &'static str = "autoware_adapter";

    fn validate(&self, c: &mut Checker) {
        c.rule(
            "target_lane",
            self.target_lane,
            self.target_lane <= 16,
            "0 ..= 16",
        );
        c.range("ego_length_m", self.ego_length_m, Range::closed(1.0, 30.0));
        non_empty(c, "map_frame_id", &self.map_frame_id);
        non_empty(c, "base_frame_id", &self.base_frame_id);
        c.rule(
            "base_frame_id",
            format!("{:?}", self.base_frame_id),
            self.base_frame_id != self.map_frame_id,
            "a frame other than map_frame_id",
        );
        c.range(
            "max_objects",
            f64::from(self.max_objects),
            Range::closed(1.0, 4096.0),
        );
        c.range(
            "max_footprint_points",
            f64::from(self.max_footprint_points),
            Range::closed(3.0, 1024.0),
        );
        c.range(
            "lane_overlap_min_m",
            self.lane_overlap_min_m,
            Range::closed(0.0, 2.0),
        );
        c.range(
            "lane_change_heading_rad",
            self.lane_change_heading_rad,
            Range::closed(0.0, 0.5),
        );
        c.range(
            "far_lane_lateral_mps",
            self.far_lane_lateral_mps,
            Range::closed(0.0, 10.0),
        );
        c.range(
            "far_lane_closing_mps",
            self.far_lane_closing_mps,
            Range::closed(0.0, 100.0),
        );
        for (key, v) in [
            ("odometry_max_age_s", self.odometry_max_age_s),
            ("acceleration_max_age_s", self.acceleration_max_age_s),
        ] {
            c.rule(key, v, v > 0.0 && v <= 10.0, "(0, 10]");
        }
    }
}
