//! The AV's ego state and frames as sim_bridge publishes them every step (issue 16 item 5):
//! `/tf` (`map` → `odom` → `base_link`), `/tf_static` (`base_link` → the sensor frames) and,
//! for a ground-truth run, the exact `/odom` (with simulated sensors `/odom` is the wheel
//! odometry's message, `SensorFrame::odometry` of [`crate::SensorSuite`]).
//! The messages are built by `riskmerge_sensors::tf` from the sensors' configuration
//! (frames, mounts, `odometry.odom_origin`), so what a deployed stack knows of its frames and
//! what the simulator publishes are one description.

use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::tf2_msgs::msg::TFMessage;
use riskmerge_sensors::Pose2;
use riskmerge_sensors::config::SensorsConfig;
use riskmerge_sensors::tf::{dynamic_transforms, static_transforms};
use riskmerge_sensors::time::to_ros_time;

use crate::sensors::ExactOdometry;
use crate::vehicle::VehicleSnapshot;

/// The frames and odometry of one step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LocalizationFrame {
    /// `/tf`: `map` → `odom`, `odom` → `base_link` (none without an AV).
    pub tf: Option<TFMessage>,
    /// `/odom` of a ground-truth run (none with simulated sensors or without an AV).
    pub odometry: Option<Odometry>,
}

/// The AV's frames and, for ground-truth runs, its exact odometry.
#[derive(Debug, Clone)]
pub struct Localization {
    sensors: SensorsConfig,
    exact: Option<ExactOdometry>,
}

impl Localization {
    /// Frames of `sensors`; `exact_odometry` for a run without simulated sensors (ground
    /// truth), whose `/odom` is then built here.
    pub fn new(sensors: &SensorsConfig, exact_odometry: bool) -> Localization {
        Localization {
            sensors: sensors.clone(),
            exact: exact_odometry.then(|| ExactOdometry::new(&sensors.odometry)),
        }
    }

    /// `/tf_static`, stamped `t` (s): `base_link` → every sensor frame.
    pub fn static_transforms(&self, t: f64) -> TFMessage {
        static_transforms(&self.sensors, &to_ros_time(t))
    }

    /// Called every simulation step with the ground truth `vehicles` at `t` (s).
    pub fn step(&mut self, vehicles: &[VehicleSnapshot], t: f64) -> LocalizationFrame {
        let Some(ego) = vehicles.iter().find(|v| v.is_av) else {
            return LocalizationFrame::default();
        };
        let pose = Pose2::new(ego.x, ego.y, ego.heading);
        LocalizationFrame {
            tf: Some(dynamic_transforms(
                &self.sensors.odometry,
                &to_ros_time(t),
                pose,
            )),
            odometry: self.exact.as_mut().map(|o| o.measure(ego, t)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{EGO_ID, Origin};

    fn av(x: f64, y: f64, heading: f64) -> VehicleSnapshot {
        VehicleSnapshot {
            id: EGO_ID,
            x,
            y,
            heading,
            speed: 20.0,
            accel: 0.0,
            lane: Some(0),
            target_lane: Some(1),
            length: 5.0,
            width: 2.0,
            is_av: true,
            origin: Origin::Placed,
        }
    }

    #[test]
    fn frames_of_a_step() {
        let mut l = Localization::new(&SensorsConfig::default(), true);
        let s = l.step(&[av(350.0, 0.4, 0.03)], 120.0);
        let tf = s.tf.expect("tf");
        assert_eq!(tf.transforms.len(), 2);
        let ob = &tf.transforms[1];
        assert_eq!(
            (ob.header.frame_id.as_str(), ob.child_frame_id.as_str()),
            ("odom", "base_link")
        );
        assert_eq!(
            (ob.transform.translation.x, ob.transform.translation.y),
            (350.0, 0.4)
        );
        let o = s.odometry.expect("exact odometry");
        assert_eq!(o.pose.pose, Pose2::new(350.0, 0.4, 0.03).to_pose());
        assert_eq!(o.twist.twist.linear.x, 20.0);
        // No AV, nothing; with sensors the odometry is theirs.
        assert_eq!(l.step(&[], 120.02), LocalizationFrame::default());
        let mut l = Localization::new(&SensorsConfig::default(), false);
        assert!(l.step(&[av(350.0, 0.4, 0.03)], 120.0).odometry.is_none());
        let st = l.static_transforms(120.0);
        assert_eq!(st.transforms.len(), 7);
        assert_eq!(
            (
                st.transforms[0].header.stamp.sec,
                st.transforms[0].header.stamp.nanosec
            ),
            (120, 0)
        );
    }
}
