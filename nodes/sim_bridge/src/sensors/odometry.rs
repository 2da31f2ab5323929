//! Wheel odometry producing `geometry_msgs/TwistStamped` in `base_link`: `linear.x` the
//! AV's speed along its heading, `angular.z` its yaw rate (heading change since the
//! previous simulation step divided by the step), each with white Gaussian noise.

use crate::vehicle::VehicleSnapshot;
use rand_chacha::ChaCha8Rng;
use riskmerge_msgs::geometry_msgs::msg::{Twist, TwistStamped, Vector3};
use riskmerge_msgs::std_msgs::msg::Header;

use crate::sensors::noise::{chance, gauss};
use crate::sensors::schedule::Schedule;
use riskmerge_sensors::config::OdometryConfig;
use riskmerge_sensors::time::to_ros_time;

/// Wheel odometry.
#[derive(Debug, Clone)]
pub struct Odometry {
    cfg: OdometryConfig,
    schedule: Schedule,
    rng: ChaCha8Rng,
    last: Option<(f64, f64)>,
    yaw_rate: f64,
}

impl Odometry {
    /// The sensor.
    pub fn new(cfg: &OdometryConfig, rng: ChaCha8Rng) -> Odometry {
        Odometry {
            cfg: cfg.clone(),
            schedule: Schedule::new(cfg.rate_hz, cfg.phase_s),
            rng,
            last: None,
            yaw_rate: 0.0,
        }
    }

    /// Called every simulation step; returns the message due at `t`, if any.
    pub fn measure(&mut self, ego: &VehicleSnapshot, t: f64) -> Option<TwistStamped> {
        if let Some((t0, h0)) = self.last
            && t > t0
        {
            self.yaw_rate = (ego.heading - h0) / (t - t0);
        }
        self.last = Some((t, ego.heading));
        if !self.cfg.enabled || !self.schedule.due(t) {
            return None;
        }
        let dropped = chance(&mut self.rng, self.cfg.dropout_probability);
        let nv = gauss(&mut self.rng, self.cfg.speed_sd_mps);
        let nw = gauss(&mut self.rng, self.cfg.yaw_rate_sd_radps);
        if dropped {
            return None;
        }
        Some(TwistStamped {
            header: Header {
                stamp: to_ros_time(t),
                frame_id: self.cfg.frame_id.clone(),
            },
            twist: Twist {
                linear: Vector3 {
                    x: ego.speed + nv,
                    y: 0.0,
                    z: 0.0,
                },
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: self.yaw_rate + nw,
                },
            },
        })
    }
}
