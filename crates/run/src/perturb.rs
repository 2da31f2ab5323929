//! Per-run changes to the shipped scenario and sensor settings: the soak's randomised
//! conditions ([`crate::soak`]). A run given no [`Perturbation`] is exactly the plain
//! experiment's run (same configuration values, same bytes).

use riskmerge_sensors::SensorsConfig;
use riskmerge_sensors::config::{CameraConfig, RadarConfig};
use riskmerge_sim_bridge::ScenarioConfig;
use serde::{Deserialize, Serialize};

/// How one run departs from the shipped settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    /// Multiplies the condition's freeway demand per lane and the on-ramp demand.
    pub demand_factor: f64,
    /// Share of freeway drivers who yield to a merging vehicle (0..=1).
    pub yielding_share: f64,
    /// Multiplies every noise standard deviation of the sensors (cameras, radars, GPS,
    /// odometry); dropout, miss and detection probabilities are left alone.
    pub noise_scale: f64,
}

impl Perturbation {
    /// Applies the demand factor and the yielding share to a run's scenario.
    pub fn apply_scenario(&self, s: &mut ScenarioConfig) {
        s.demand_veh_h_per_lane = Some(s.demand_per_lane() * self.demand_factor);
        s.ramp_demand_veh_h *= self.demand_factor;
        s.yielding_share = self.yielding_share;
    }

    /// `base` with every noise standard deviation multiplied by the noise scale.
    pub fn sensors(&self, base: &SensorsConfig) -> SensorsConfig {
        let k = self.noise_scale;
        let mut c = base.clone();
        let camera = |cam: &mut CameraConfig| {
            cam.offset_sd_m *= k;
            cam.heading_sd_rad *= k;
        };
        camera(&mut c.camera_left);
        camera(&mut c.camera_right);
        let radar = |r: &mut RadarConfig| {
            r.range_sd_m *= k;
            r.azimuth_sd_rad *= k;
            r.velocity_sd_mps *= k;
            r.accel_sd_mps2 *= k;
            r.size_sd_m *= k;
        };
        radar(&mut c.radars.front);
        radar(&mut c.radars.rear);
        radar(&mut c.radars.left);
        radar(&mut c.radars.right);
        c.gps.horizontal_sd_m *= k;
        c.gps.vertical_sd_m *= k;
        c.odometry.speed_sd_mps *= k;
        c.odometry.yaw_rate_sd_radps *= k;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_sim_bridge::{Condition, ScenarioKind};

    #[test]
    fn scenario_demands_and_yielding_share_change() {
        let mut s = ScenarioConfig::new(ScenarioKind::Merge, Condition::NearCongested);
        let p = Perturbation {
            demand_factor: 1.1,
            yielding_share: 0.3,
            noise_scale: 1.0,
        };
        p.apply_scenario(&mut s);
        // METHOD §10: near-congested merge demand 2300 veh/h/lane, ramp 300 veh/h.
        assert!((s.demand_per_lane() - 2530.0).abs() < 1e-9);
        assert!((s.ramp_demand_veh_h - 330.0).abs() < 1e-9);
        assert_eq!(s.yielding_share, 0.3);
    }

    #[test]
    fn every_noise_sd_scales_and_nothing_else() {
        let base = SensorsConfig::default();
        let p = Perturbation {
            demand_factor: 1.0,
            yielding_share: 0.5,
            noise_scale: 2.0,
        };
        let c = p.sensors(&base);
        assert_eq!(c.camera_left.offset_sd_m, 0.10);
        assert_eq!(c.camera_right.heading_sd_rad, 0.010);
        for (a, b) in c.radars.all().iter().zip(base.radars.all()) {
            assert_eq!(a.range_sd_m, 2.0 * b.range_sd_m);
            assert_eq!(a.azimuth_sd_rad, 2.0 * b.azimuth_sd_rad);
            assert_eq!(a.velocity_sd_mps, 2.0 * b.velocity_sd_mps);
            assert_eq!(a.accel_sd_mps2, 2.0 * b.accel_sd_mps2);
            assert_eq!(a.size_sd_m, 2.0 * b.size_sd_m);
            assert_eq!(a.detection_probability, b.detection_probability);
            assert_eq!(a.dropout_probability, b.dropout_probability);
        }
        assert_eq!(c.gps.horizontal_sd_m, 1.0);
        assert_eq!(c.gps.vertical_sd_m, 2.0);
        assert_eq!(c.odometry.speed_sd_mps, 0.1);
        assert_eq!(c.odometry.yaw_rate_sd_radps, 0.004);
        assert_eq!(
            c.camera_left.miss_probability,
            base.camera_left.miss_probability
        );
        // Scale 1 leaves the configuration as it was.
        let one = Perturbation {
            noise_scale: 1.0,
            ..p
        };
        assert_eq!(one.sensors(&base), base);
    }
}
