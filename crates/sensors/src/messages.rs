//! The messages the AV's sensors publish in one step (each only when due) — what the
//! simulated sensors produce and an in-process perception consumes.

use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use serde::{Deserialize, Serialize};

/// The messages published at one simulation step (each only when due).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorFrame {
    /// Left camera (`/sensors/camera_left/lane_marking`).
    pub camera_left: Option<LaneMarking>,
    /// Right camera.
    pub camera_right: Option<LaneMarking>,
    /// Radars due at this step, in the order front, rear, left, right.
    pub radars: Vec<RadarTracks>,
    /// GPS fix.
    pub gps: Option<NavSatFix>,
    /// Wheel odometry (`/odom`: its twist is the measurement, its pose the simulator's).
    pub odometry: Option<Odometry>,
}

impl SensorFrame {
    /// Whether nothing was published.
    pub fn is_empty(&self) -> bool {
        self.camera_left.is_none()
            && self.camera_right.is_none()
            && self.radars.is_empty()
            && self.gps.is_none()
            && self.odometry.is_none()
    }
}
