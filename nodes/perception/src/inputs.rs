//! What perception reads in one step: the raw sensor messages received since the last
//! step (any number of each, any order) and the lane the planner targets.

use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use serde::{Deserialize, Serialize};

/// Raw sensor messages of one step (never ground truth).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PerceptionInputs {
    /// Lane-marking detections (left and right cameras).
    pub cameras: Vec<LaneMarking>,
    /// Radar track lists.
    pub radars: Vec<RadarTracks>,
    /// GPS fixes.
    pub gps: Vec<NavSatFix>,
    /// Odometry (`nav_msgs/Odometry`, `/odom`): only its twist is read — speed
    /// (`linear.x`) and yaw rate (`angular.z`) in `child_frame_id`, the AV frame — so any
    /// localisation stack's odometry can stand in for sim_bridge's.
    pub odometry: Vec<Odometry>,
    /// Lane whose vehicles are `lead`, `lag` and `lag2`; `None` = the lane to the left of
    /// the AV's current lane if there is one, else the lane to its right.
    pub target_lane: Option<u8>,
}

impl PerceptionInputs {
    /// The inputs of one in-process step: the messages `riskmerge_sensors` published.
    pub fn from_sensors(frame: riskmerge_sensors::SensorFrame, target_lane: Option<u8>) -> Self {
        PerceptionInputs {
            cameras: frame
                .camera_left
                .into_iter()
                .chain(frame.camera_right)
                .collect(),
            radars: frame.radars,
            gps: frame.gps.into_iter().collect(),
            odometry: frame.odometry.into_iter().collect(),
            target_lane,
        }
    }
}
