//! The AV's own state from GPS, wheel odometry and the lane cameras.
//!
//! - Longitudinal: a constant-acceleration filter on the road-frame x of the AV centre,
//!   updated with GPS x and odometry speed; gives x, speed and acceleration.
//! - Lateral: [`crate::lateral::LateralFilter`] on `[y, ψ]` (road-frame y of the centre,
//!   heading relative to the road), predicted with the odometry yaw rate and the filtered
//!   speed, updated with GPS y and with **both** camera lines: each detected marking gives
//!   the heading `ψ = −heading_rad` (σ `camera_heading_sd_rad`) and a position: the marking
//!   lies `d = offset·cos ψ` to the side of the AV (perpendicular to the road), the map's
//!   marking nearest to `ŷ + d` is taken as the one seen, and `y = y_marking − d` is the
//!   measurement (σ `camera_offset_sd_m`). So cameras dominate when they see markings and
//!   GPS alone carries the estimate otherwise; between camera frames the heading follows
//!   the measured yaw rate instead of being held (the lateral controller acts on it 50
//!   times a second). Because cameras pin y to *some* marking, a wrong lane (a first fix
//!   off by more than half a lane) would persist; a running mean of the GPS lateral
//!   innovations (weight 0.1) beyond 0.4 lane widths moves the estimate by whole lanes.
//! - Measurements of one instant are applied GPS, then odometry, then cameras (the
//!   caller sorts them so): the first GPS fix starts the lateral filter and the cameras of
//!   the same instant already refine it.

use riskmerge_map::MapConfig;

use crate::config::{EgoSensors, FilterConfig};
use crate::kalman::Kinematic;
use crate::lateral::{LateralFilter, LateralNoise};

/// The AV's estimated state at some instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EgoEstimate {
    /// Road-frame x of the centre (m), once a GPS fix has been used.
    pub x: Option<f64>,
    /// Road-frame y of the centre (m), once a GPS fix has been used.
    pub y: Option<f64>,
    /// Speed (m/s).
    pub speed: f64,
    /// Longitudinal acceleration (m/s²).
    pub accel: f64,
    /// Heading relative to the road (rad).
    pub heading: f64,
}

/// The estimator.
#[derive(Debug, Clone)]
pub struct EgoEstimator {
    filter: FilterConfig,
    map: MapConfig,
    camera_var: f64,
    heading_var: f64,
    noise: LateralNoise,
    lon: Option<(Kinematic<3>, f64)>,
    x_known: bool,
    lat: Option<LateralFilter>,
    /// Heading of the last camera before the lateral filter started (rad).
    first_heading: Option<f64>,
    /// Last measured yaw rate and its stamp (rad/s, s).
    yaw_rate: Option<(f64, f64)>,
    gps_bias: f64,
}

/// A yaw rate older than this is not used for prediction (s).
const YAW_RATE_TIMEOUT_S: f64 = 0.2;
/// Initial heading standard deviation without a camera heading (rad).
const INITIAL_HEADING_SD: f64 = 0.05;
/// Weight of a new GPS lateral innovation in its running mean (≈ 10 fixes).
const BIAS_GAIN: f64 = 0.1;

impl EgoEstimator {
    /// An estimator with no state yet.
    pub fn new(filter: &FilterConfig, map: &MapConfig, sensors: &EgoSensors) -> Self {
        EgoEstimator {
            filter: filter.clone(),
            map: map.clone(),
            camera_var: sensors.camera_offset_sd_m.powi(2),
            heading_var: sensors.camera_heading_sd_rad.powi(2),
            noise: LateralNoise {
                y_psd: filter.ego_lateral_psd,
                yaw_rate_sd: sensors.odometry_yaw_rate_sd_radps,
            },
            lon: None,
            x_known: false,
            lat: None,
            first_heading: None,
            yaw_rate: None,
            gps_bias: 0.0,
        }
    }

    /// The filtered speed (0 before any longitudinal measurement).
    fn speed(&self) -> f64 {
        self.lon.as_ref().map_or(0.0, |(f, _)| f.x[1])
    }

    /// The yaw rate to predict with up to `t`: the last measured one while fresh.
    fn rate_at(&self, t: f64) -> Option<f64> {
        self.yaw_rate
            .filter(|(_, tr)| t - tr <= YAW_RATE_TIMEOUT_S)
            .map(|(r, _)| r)
    }

    /// Predicts the lateral filter to `t`.
    fn lat_to(&mut self, t: f64) {
        let (v, r, noise) = (self.speed(), self.rate_at(t), self.noise);
        if let Some(lat) = self.lat.as_mut() {
            lat.predict(t, v, r, &noise);
        }
    }

    fn lon_at(&mut self, t: f64, init: [f64; 3], sd: [f64; 3]) -> &mut Kinematic<3> {
        let q = self.filter.ego_jerk_psd;
        let (f, ft) = self
            .lon
            .get_or_insert_with(|| (Kinematic::new(init, sd, q), t));
        f.predict(t - *ft);
        *ft = ft.max(t);
        f
    }

    /// A GPS position (road frame) with per-axis variance `var`.
    pub fn gps(&mut self, t: f64, x: f64, y: f64, var: f64) {
        let first = !self.x_known;
        let f = self.lon_at(t, [x, 0.0, 0.0], [1.0, 50.0, 5.0]);
        f.update(0, x, var);
        if first {
            // The first fix replaces the placeholder position of an odometry-only start.
            f.x[0] = x;
            f.p[(0, 0)] = var;
        }
        self.x_known = true;
        self.lat_to(t);
        let psi0 = self.first_heading;
        let lat = self.lat.get_or_insert_with(|| {
            let sd = var.sqrt();
            match psi0 {
                Some(h) => LateralFilter::new(t, y, h, [sd, 0.01]),
                None => LateralFilter::new(t, y, 0.0, [sd, INITIAL_HEADING_SD]),
            }
        });
        // Lane lock-in guard: cameras pin y to a marking of the map, so a wrong first guess
        // of the lane would persist. The smoothed GPS innovation reveals it; beyond 0.4
        // lane widths the estimate is moved by whole lanes.
        let w = self.map.lane_width_m;
        self.gps_bias += BIAS_GAIN * ((y - lat.x[0]) - self.gps_bias);
        if self.gps_bias.abs() > 0.4 * w {
            let lanes = (self.gps_bias.abs() / w).round().max(1.0);
            lat.x[0] += self.gps_bias.signum() * lanes * w;
            self.gps_bias = 0.0;
        }
        lat.update(0, y, var);
        self.guard();
    }

    /// An odometry speed and yaw rate with speed variance `var`. The yaw rate is the
    /// heading change over the interval ending at `t`, so the lateral filter is carried
    /// to `t` with it.
    pub fn odometry(&mut self, t: f64, speed: f64, yaw_rate: f64, var: f64) {
        let f = self.lon_at(t, [0.0, speed, 0.0], [1e4, 1.0, 5.0]);
        f.update(1, speed, var);
        if yaw_rate.is_finite() {
            self.yaw_rate = Some((yaw_rate, t));
        }
        self.lat_to(t);
        self.guard();
    }

    /// A detected marking: lateral offset along the AV's y axis and heading relative to
    /// the AV (as `LaneMarking`).
    pub fn camera(&mut self, t: f64, offset: f64, heading: f64) {
        let psi = -heading;
        self.lat_to(t);
        let heading_var = self.heading_var;
        let camera_var = self.camera_var;
        let Some(lat) = self.lat.as_mut() else {
            self.first_heading = Some(psi);
            return;
        };
        lat.update(1, psi, heading_var);
        let w = self.map.lane_width_m;
        let d = offset * lat.x[1].cos();
        let lo = f64::from(self.map.lowest_lane) - 1.0;
        let hi = f64::from(self.map.highest_lane);
        let b = ((lat.x[0] + d) / w - 0.5).round().clamp(lo, hi);
        let z = (b + 0.5) * w - d;
        if (z - lat.x[0]).abs() <= 0.5 * w {
            lat.update(0, z, camera_var);
        }
        self.guard();
    }

    /// Drop a filter that became non-finite (cannot happen with validated inputs).
    fn guard(&mut self) {
        if self.lon.as_ref().is_some_and(|(f, _)| !f.is_finite()) {
            self.lon = None;
            self.x_known = false;
        }
        if self.lat.as_ref().is_some_and(|f| !f.is_finite()) {
            self.lat = None;
        }
    }

    /// The state predicted to `now`.
    pub fn at(&self, now: f64) -> EgoEstimate {
        let mut out = EgoEstimate::default();
        let mut vx = 0.0;
        if let Some((f, t)) = self.lon {
            let mut f = f;
            f.predict(now - t);
            out.x = self.x_known.then_some(f.x[0]);
            out.speed = f.x[1];
            out.accel = f.x[2];
            vx = f.x[1];
        }
        if let Some(f) = self.lat {
            let (y, psi) = f.at(now, vx, self.rate_at(now));
            out.y = Some(y);
            out.heading = psi;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PerceptionConfig;

    fn estimator() -> EgoEstimator {
        let c = PerceptionConfig::default();
        let mut sensors = c.ego_sensors.clone();
        sensors.camera_offset_sd_m = 0.05;
        EgoEstimator::new(&c.filter, &MapConfig::merge(), &sensors)
    }

    /// The AV at y = 4.0 (lane 1, 0.3 m left of its centre 3.7): the left marking (5.55) is
    /// 1.55 m left, the right one (1.85) 2.15 m right.
    fn cameras(e: &mut EgoEstimator, t: f64) {
        e.camera(t, 1.55, 0.0);
        e.camera(t, -2.15, 0.0);
    }

    #[test]
    fn cameras_refine_gps_to_the_marking_geometry() {
        let mut e = estimator();
        e.gps(0.0, 100.0, 4.3, 0.25);
        for k in 1..=40 {
            let t = f64::from(k) * 0.05;
            cameras(&mut e, t);
            if k % 2 == 0 {
                e.gps(t, 100.0, 4.0 + if k % 4 == 0 { 0.4 } else { -0.4 }, 0.25);
            }
        }
        let y = e.at(2.0).y.expect("initialised");
        assert!((y - 4.0).abs() < 0.03, "{y}");
    }

    #[test]
    fn a_wrong_first_lane_is_corrected_by_gps() {
        let mut e = estimator();
        // First fix 2.5 m off: the cameras alone would lock onto lane 2 (y = 7.7).
        e.gps(0.0, 100.0, 6.5, 0.25);
        cameras(&mut e, 0.05);
        let y0 = e.at(0.05).y.expect("initialised");
        assert!(
            (y0 - 7.7).abs() < 0.2,
            "locked onto the wrong lane first: {y0}"
        );
        for k in 2..=60 {
            let t = f64::from(k) * 0.05;
            cameras(&mut e, t);
            if k % 2 == 0 {
                e.gps(t, 100.0, 4.0, 0.25);
            }
        }
        let y = e.at(3.0).y.expect("initialised");
        assert!((y - 4.0).abs() < 0.05, "{y}");
    }
}
