//! Per-driver parameters of the human drivers, drawn from [`crate::config::DriverConfig`].

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use riskmerge_dynamics::idm::IdmParams;

use crate::config::{ScenarioConfig, Spread};

/// One human driver (and their vehicle's size).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Driver {
    /// Car-following parameters.
    pub idm: IdmParams,
    /// MOBIL politeness p.
    pub politeness: f64,
    /// Lateral duration of this driver's lane changes (s).
    pub lane_change_duration: f64,
    /// Critical lead gap time t_lead (s): accepts a lead gap ≥ g_min + t_lead·v_own.
    pub critical_lead_time: f64,
    /// Critical lag gap time t_lag (s): accepts a lag gap ≥ g_min + t_lag·v_lag.
    pub critical_lag_time: f64,
    /// Whether this (freeway) driver yields to merging vehicles.
    pub yields: bool,
    /// Whether the driver never changes lanes (the lane-change scenario's slower vehicle).
    pub keeps_lane: bool,
    /// Vehicle length (m).
    pub length: f64,
    /// Vehicle width (m).
    pub width: f64,
}

fn draw(rng: &mut ChaCha8Rng, s: &Spread) -> f64 {
    if s.sd == 0.0 {
        return s.mean.clamp(s.min, s.max);
    }
    let z: f64 = StandardNormal.sample(rng);
    (s.mean + s.sd * z).clamp(s.min, s.max)
}

impl Driver {
    /// Draw a driver on a road with `speed_limit` (m/s). The number of random draws is
    /// fixed, so the stream stays aligned.
    pub fn sample(cfg: &ScenarioConfig, speed_limit: f64, rng: &mut ChaCha8Rng) -> Driver {
        let d = &cfg.drivers;
        let idm = IdmParams {
            v0: speed_limit * draw(rng, &d.v0_factor),
            s0: draw(rng, &d.s0),
            time_headway: draw(rng, &d.time_headway),
            a_max: draw(rng, &d.a_max),
            b_comf: draw(rng, &d.b_comf),
            delta: d.delta,
        };
        let politeness = draw(rng, &d.politeness);
        let lane_change_duration = draw(rng, &d.lane_change_duration_s);
        let critical_lead_time = draw(rng, &d.critical_lead_time);
        let critical_lag_time = draw(rng, &d.critical_lag_time);
        let yields = rng.random::<f64>() < cfg.yielding_share;
        let length = draw(rng, &d.length);
        let width = draw(rng, &d.width);
        Driver {
            idm,
            politeness,
            lane_change_duration,
            critical_lead_time,
            critical_lag_time,
            yields,
            keeps_lane: false,
            length,
            width,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn draws_stay_in_bounds_and_vary() {
        let cfg = ScenarioConfig::default();
        let speed_limit = 30.0;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let drivers: Vec<Driver> = (0..500)
            .map(|_| Driver::sample(&cfg, speed_limit, &mut rng))
            .collect();
        let d = &cfg.drivers;
        for dr in &drivers {
            let f = dr.idm.v0 / speed_limit;
            assert!(f >= d.v0_factor.min - 1e-12 && f <= d.v0_factor.max + 1e-12);
            assert!(dr.idm.time_headway >= d.time_headway.min);
            assert!(dr.idm.time_headway <= d.time_headway.max);
            assert!(dr.length >= 4.5 && dr.length <= 5.0);
            assert!(dr.idm.invalid_reason().is_none());
        }
        let mean_t: f64 = drivers.iter().map(|d| d.idm.time_headway).sum::<f64>() / 500.0;
        assert!((mean_t - 0.7).abs() < 0.03, "mean T {mean_t}");
        let share = drivers.iter().filter(|d| d.yields).count() as f64 / 500.0;
        assert!(
            (share - cfg.yielding_share).abs() < 0.07,
            "yield share {share}"
        );
        let distinct = drivers
            .windows(2)
            .filter(|w| w[0].idm.v0 != w[1].idm.v0)
            .count();
        assert!(distinct > 450);
    }
}
