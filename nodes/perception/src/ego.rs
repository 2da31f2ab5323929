//! The AV's own state from GPS, wheel odometry and the lane cameras.
//!
//! - Longitudinal: a constant-acceleration filter on the road-frame x of the AV centre,
//!   updated with GPS x and odometry speed; gives x, speed and acceleration.
//! - Lateral: a constant-velocity filter on the road-frame y, updated with GPS y and with
//!   every detected lane marking: the marking lies `d = offset·cos(heading)` to the side of
//!   the AV (perpendicular to the road), the map's marking nearest to `ŷ + d` is taken as the
//!   one seen, and `y = y_marking − d` is the measurement (σ `camera_offset_sd_m`). So
//!   cameras dominate when they see markings and GPS alone carries the estimate otherwise.
//!   Because cameras pin y to *some* marking, a wrong lane (a first fix off by more than
//!   half a lane) would persist; a running mean of the GPS lateral innovations (weight 0.1)
//!   beyond 0.4 lane widths moves the estimate by whole lanes.
//! - Heading relative to the lane: `−heading_rad` of the detected markings, smoothed
//!   (weight 0.3 per detection); without any camera detection in the last second, the direction of
//!   the filtered velocity `atan2(v_y, v_x)`.

use crate::config::{FilterConfig, MapConfig};
use crate::kalman::Kinematic;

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
    lon: Option<(Kinematic<3>, f64)>,
    x_known: bool,
    lat: Option<(Kinematic<2>, f64)>,
    heading: Option<(f64, f64)>,
    gps_bias: f64,
}

const HEADING_CAMERA_TIMEOUT_S: f64 = 1.0;
/// Weight of a new camera heading in the smoothed heading.
const HEADING_GAIN: f64 = 0.3;
/// Weight of a new GPS lateral innovation in its running mean (≈ 10 fixes).
const BIAS_GAIN: f64 = 0.1;

impl EgoEstimator {
    /// An estimator with no state yet.
    pub fn new(filter: &FilterConfig, map: &MapConfig, camera_offset_sd_m: f64) -> Self {
        EgoEstimator {
            filter: filter.clone(),
            map: map.clone(),
            camera_var: camera_offset_sd_m * camera_offset_sd_m,
            lon: None,
            x_known: false,
            lat: None,
            heading: None,
            gps_bias: 0.0,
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
        let q = self.filter.ego_lateral_psd;
        let (lat, lt) = self
            .lat
            .get_or_insert_with(|| (Kinematic::new([y, 0.0], [1.0, 1.0], q), t));
        lat.predict(t - *lt);
        *lt = lt.max(t);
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

    /// An odometry speed with variance `var`.
    pub fn odometry(&mut self, t: f64, speed: f64, var: f64) {
        let f = self.lon_at(t, [0.0, speed, 0.0], [1e4, 1.0, 5.0]);
        f.update(1, speed, var);
        self.guard();
    }

    /// A detected marking: lateral offset along the AV's y axis and heading relative to
    /// the AV (as `LaneMarking`).
    pub fn camera(&mut self, t: f64, offset: f64, heading: f64) {
        let psi = -heading;
        self.heading = Some(match self.heading {
            Some((h, _)) => (h + HEADING_GAIN * (psi - h), t),
            None => (psi, t),
        });
        let Some((lat, lt)) = self.lat.as_mut() else {
            return;
        };
        lat.predict(t - *lt);
        *lt = lt.max(t);
        let w = self.map.lane_width_m;
        let d = offset * heading.cos();
        let lo = f64::from(self.map.lowest_lane) - 1.0;
        let hi = f64::from(self.map.highest_lane);
        let b = ((lat.x[0] + d) / w - 0.5).round().clamp(lo, hi);
        let z = (b + 0.5) * w - d;
        if (z - lat.x[0]).abs() <= 0.5 * w {
            lat.update(0, z, self.camera_var);
        }
        self.guard();
    }

    /// Drop a filter that became non-finite (cannot happen with validated inputs).
    fn guard(&mut self) {
        if self.lon.as_ref().is_some_and(|(f, _)| !f.is_finite()) {
            self.lon = None;
            self.x_known = false;
        }
        if self.lat.as_ref().is_some_and(|(f, _)| !f.is_finite()) {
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
        let mut vy = 0.0;
        if let Some((f, t)) = self.lat {
            let mut f = f;
            f.predict(now - t);
            out.y = Some(f.x[0]);
            vy = f.x[1];
        }
        out.heading = match self.heading {
            Some((h, t)) if now - t <= HEADING_CAMERA_TIMEOUT_S => h,
            _ if vx > 1.0 => vy.atan2(vx),
            _ => 0.0,
        };
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PerceptionConfig;

    fn estimator() -> EgoEstimator {
        let c = PerceptionConfig::default();
        EgoEstimator::new(&c.filter, &c.map, 0.05)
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
