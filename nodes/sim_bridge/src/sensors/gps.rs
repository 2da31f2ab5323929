//! GPS receiver producing `sensor_msgs/NavSatFix`.
//!
//! The antenna is at the AV's centre on the road surface (road z = 0). The true position is
//! converted to ENU through [`LocalFrame`], white Gaussian noise is added per ENU axis
//! (σ `horizontal_sd_m` east and north, `vertical_sd_m` up), and the result is converted
//! exactly to WGS84 latitude, longitude and ellipsoidal height. The covariance is that
//! noise, `diag(σh², σh², σv²)` in ENU, type `COVARIANCE_TYPE_DIAGONAL_KNOWN`; status
//! `STATUS_FIX`, service `SERVICE_GPS`.

use crate::vehicle::VehicleSnapshot;
use rand_chacha::ChaCha8Rng;
use riskmerge_msgs::sensor_msgs::msg::{NavSatFix, NavSatStatus};
use riskmerge_msgs::std_msgs::msg::Header;

use crate::sensors::noise::{chance, gauss};
use crate::sensors::schedule::Schedule;
use riskmerge_sensors::config::GpsConfig;
use riskmerge_sensors::geodetic::LocalFrame;
use riskmerge_sensors::time::to_ros_time;

/// The GPS receiver.
#[derive(Debug, Clone)]
pub struct Gps {
    cfg: GpsConfig,
    frame: LocalFrame,
    schedule: Schedule,
    rng: ChaCha8Rng,
}

impl Gps {
    /// A receiver.
    pub fn new(cfg: &GpsConfig, rng: ChaCha8Rng) -> Gps {
        Gps {
            cfg: cfg.clone(),
            frame: LocalFrame::new(&cfg.origin),
            schedule: Schedule::new(cfg.rate_hz, cfg.phase_s),
            rng,
        }
    }

    /// The fix due at `t`, if any.
    pub fn measure(&mut self, ego: &VehicleSnapshot, t: f64) -> Option<NavSatFix> {
        if !self.cfg.enabled || !self.schedule.due(t) {
            return None;
        }
        let dropped = chance(&mut self.rng, self.cfg.dropout_probability);
        let ne = gauss(&mut self.rng, self.cfg.horizontal_sd_m);
        let nn = gauss(&mut self.rng, self.cfg.horizontal_sd_m);
        let nu = gauss(&mut self.rng, self.cfg.vertical_sd_m);
        if dropped {
            return None;
        }
        let (e, n) = self.frame.road_to_en(ego.x, ego.y);
        let (latitude, longitude, altitude) = self.frame.enu_to_geodetic(e + ne, n + nn, nu);
        let h2 = self.cfg.horizontal_sd_m.powi(2);
        let v2 = self.cfg.vertical_sd_m.powi(2);
        Some(NavSatFix {
            header: Header {
                stamp: to_ros_time(t),
                frame_id: self.cfg.frame_id.clone(),
            },
            status: NavSatStatus {
                status: NavSatStatus::STATUS_FIX,
                service: NavSatStatus::SERVICE_GPS,
            },
            latitude,
            longitude,
            altitude,
            position_covariance: [h2, 0.0, 0.0, 0.0, h2, 0.0, 0.0, 0.0, v2],
            position_covariance_type: NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
        })
    }
}
