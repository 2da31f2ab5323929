//! Wheel odometry producing `nav_msgs/Odometry` (`riskmerge_sensors::tf::odometry_message`):
//! the twist, in `base_link`, is the measurement — `linear.x` the AV's speed along its
//! heading, `angular.z` its yaw rate (heading change since the previous simulation step
//! divided by the step), each with white Gaussian noise, and their noise variances in the
//! covariance; the pose, in `odom`, is the simulator's pose of the AV (exact, covariance 0).
//!
//! [`ExactOdometry`] is the same message without noise at every step, for runs whose
//! perception is the ground truth (no sensors are simulated, but `/odom` is published).

use crate::vehicle::VehicleSnapshot;
use rand_chacha::ChaCha8Rng;
use riskmerge_msgs::nav_msgs::msg::Odometry as OdometryMsg;

use crate::sensors::noise::{chance, gauss};
use crate::sensors::schedule::Schedule;
use riskmerge_sensors::Pose2;
use riskmerge_sensors::config::OdometryConfig;
use riskmerge_sensors::tf::{OdometryTwist, odometry_message};
use riskmerge_sensors::time::to_ros_time;

/// The AV's yaw rate as the heading change over the last simulation step.
#[derive(Debug, Clone, Copy, Default)]
struct YawRate {
    last: Option<(f64, f64)>,
    rate: f64,
}

impl YawRate {
    /// Called every step with the AV's heading at `t`; the rate over the last step (0 at
    /// the first step, unchanged when `t` did not advance).
    fn update(&mut self, heading: f64, t: f64) -> f64 {
        if let Some((t0, h0)) = self.last
            && t > t0
        {
            self.rate = (heading - h0) / (t - t0);
        }
        self.last = Some((t, heading));
        self.rate
    }
}

/// The AV's pose in `map` (the road frame).
fn pose_of(ego: &VehicleSnapshot) -> Pose2 {
    Pose2::new(ego.x, ego.y, ego.heading)
}

/// Wheel odometry.
#[derive(Debug, Clone)]
pub struct Odometry {
    cfg: OdometryConfig,
    schedule: Schedule,
    rng: ChaCha8Rng,
    yaw: YawRate,
}

impl Odometry {
    /// The sensor.
    pub fn new(cfg: &OdometryConfig, rng: ChaCha8Rng) -> Odometry {
        Odometry {
            cfg: cfg.clone(),
            schedule: Schedule::new(cfg.rate_hz, cfg.phase_s),
            rng,
            yaw: YawRate::default(),
        }
    }

    /// Called every simulation step; returns the message due at `t`, if any.
    pub fn measure(&mut self, ego: &VehicleSnapshot, t: f64) -> Option<OdometryMsg> {
        let yaw_rate = self.yaw.update(ego.heading, t);
        if !self.cfg.enabled || !self.schedule.due(t) {
            return None;
        }
        let dropped = chance(&mut self.rng, self.cfg.dropout_probability);
        let nv = gauss(&mut self.rng, self.cfg.speed_sd_mps);
        let nw = gauss(&mut self.rng, self.cfg.yaw_rate_sd_radps);
        if dropped {
            return None;
        }
        let twist = OdometryTwist {
            speed_mps: ego.speed + nv,
            yaw_rate_radps: yaw_rate + nw,
            speed_var: self.cfg.speed_sd_mps.powi(2),
            yaw_rate_var: self.cfg.yaw_rate_sd_radps.powi(2),
        };
        Some(odometry_message(
            &self.cfg,
            &to_ros_time(t),
            pose_of(ego),
            &twist,
        ))
    }
}

/// The odometry of a ground-truth run: every step, the exact speed and yaw rate (the same
/// quantities as [`Odometry`]'s, without noise: variances 0), whatever the odometry's rate,
/// dropout and `enabled` say (those describe the simulated sensor).
#[derive(Debug, Clone)]
pub struct ExactOdometry {
    cfg: OdometryConfig,
    yaw: YawRate,
}

impl ExactOdometry {
    /// The exact odometry with the frames of `cfg`.
    pub fn new(cfg: &OdometryConfig) -> ExactOdometry {
        ExactOdometry {
            cfg: cfg.clone(),
            yaw: YawRate::default(),
        }
    }

    /// Called every simulation step: the message of `t`.
    pub fn measure(&mut self, ego: &VehicleSnapshot, t: f64) -> OdometryMsg {
        let twist = OdometryTwist {
            speed_mps: ego.speed,
            yaw_rate_radps: self.yaw.update(ego.heading, t),
            speed_var: 0.0,
            yaw_rate_var: 0.0,
        };
        odometry_message(&self.cfg, &to_ros_time(t), pose_of(ego), &twist)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::noise::rng_stream;
    use crate::vehicle::{EGO_ID, Origin};

    fn ego(x: f64, heading: f64, speed: f64) -> VehicleSnapshot {
        VehicleSnapshot {
            id: EGO_ID,
            x,
            y: 3.7,
            heading,
            speed,
            accel: 0.0,
            lane: Some(1),
            target_lane: None,
            length: 5.0,
            width: 2.0,
            is_av: true,
            origin: Origin::Placed,
        }
    }

    #[test]
    fn exact_odometry_by_hand() {
        let mut o = ExactOdometry::new(&OdometryConfig::default());
        let m = o.measure(&ego(100.0, 0.01, 25.0), 120.0);
        // First step: no previous heading, yaw rate 0.
        assert_eq!(m.twist.twist.angular.z, 0.0);
        assert_eq!(m.twist.twist.linear.x, 25.0);
        assert_eq!((m.twist.covariance[0], m.twist.covariance[35]), (0.0, 0.0));
        // 0.02 s later the heading is 0.012: 0.002 / 0.02 = 0.1 rad/s.
        let m = o.measure(&ego(100.5, 0.012, 25.0), 120.02);
        assert!((m.twist.twist.angular.z - 0.1).abs() < 1e-9);
        assert_eq!(m.header.frame_id, "odom");
        assert_eq!(m.child_frame_id, "base_link");
        let p = &m.pose.pose.position;
        assert_eq!((p.x, p.y), (100.5, 3.7));
        assert_eq!(
            (m.header.stamp.sec, m.header.stamp.nanosec),
            (120, 20_000_000)
        );
    }

    #[test]
    fn the_sensor_reports_its_noise_variances() {
        let cfg = OdometryConfig::default();
        let mut o = Odometry::new(&cfg, rng_stream(3, 8));
        let m = o.measure(&ego(100.0, 0.0, 25.0), 0.0).expect("due at 0");
        assert_eq!(m.twist.covariance[0], cfg.speed_sd_mps.powi(2));
        assert_eq!(m.twist.covariance[35], cfg.yaw_rate_sd_radps.powi(2));
        assert!((m.twist.twist.linear.x - 25.0).abs() < 0.5);
        assert_eq!(m.child_frame_id, cfg.frame_id);
    }
}
