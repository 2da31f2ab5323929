//! All sensors of the AV together: one call per simulation step.

use crate::road::Road;
use crate::vehicle::VehicleSnapshot;
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;
use riskmerge_sensors::SensorFrame;

use crate::sensors::camera::Camera;
use crate::sensors::gps::Gps;
use crate::sensors::noise::{rng_stream, stream};
use crate::sensors::odometry::Odometry;
use crate::sensors::radar::Radar;
use riskmerge_sensors::config::SensorsConfig;
use riskmerge_sensors::{ConfigError, first_violation};

/// The AV's sensors.
#[derive(Debug, Clone)]
pub struct SensorSuite {
    camera_left: Camera,
    camera_right: Camera,
    radars: Vec<Radar>,
    gps: Gps,
    odometry: Odometry,
}

impl SensorSuite {
    /// Sensors of `cfg` with noise from `noise_seed` (one ChaCha8 stream per sensor; see
    /// [`crate::sensors::noise::stream`]). Independent of the simulator's seed.
    pub fn new(cfg: &SensorsConfig, noise_seed: u64) -> Result<SensorSuite, ConfigError> {
        first_violation(cfg)?;
        let r = |id| rng_stream(noise_seed, id);
        let radars = cfg
            .radars
            .all()
            .iter()
            .zip(0u8..)
            .map(|(c, i)| Radar::new(c, i, r(stream::RADAR_BASE + u64::from(i))))
            .collect();
        Ok(SensorSuite {
            camera_left: Camera::new(
                &cfg.camera_left,
                LaneMarking::SIDE_LEFT,
                r(stream::CAMERA_LEFT),
            ),
            camera_right: Camera::new(
                &cfg.camera_right,
                LaneMarking::SIDE_RIGHT,
                r(stream::CAMERA_RIGHT),
            ),
            radars,
            gps: Gps::new(&cfg.gps, r(stream::GPS)),
            odometry: Odometry::new(&cfg.odometry, r(stream::ODOMETRY)),
        })
    }

    /// The messages due at simulation time `t` for the ground truth `vehicles` (which must
    /// contain the AV, `is_av`; otherwise, or for a non-finite `t`, nothing is published).
    /// Call once per simulation step with non-decreasing `t`.
    pub fn step(&mut self, vehicles: &[VehicleSnapshot], road: &Road, t: f64) -> SensorFrame {
        let Some(ego) = vehicles.iter().find(|v| v.is_av) else {
            return SensorFrame::default();
        };
        if !t.is_finite() {
            return SensorFrame::default();
        }
        SensorFrame {
            camera_left: self.camera_left.measure(ego, road, t),
            camera_right: self.camera_right.measure(ego, road, t),
            radars: self
                .radars
                .iter_mut()
                .filter_map(|r| r.measure(ego, vehicles, t))
                .collect(),
            gps: self.gps.measure(ego, t),
            odometry: self.odometry.measure(ego, t),
        }
    }
}
