//! Lane-change risk models (METHOD §8, Appendix D): plain logistic regressions used for
//! gap selection (t1) and maneuvering (t2).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::config::RiskConfig;
use crate::logistic::logistic;

/// The t1 (gap selection) model: `logistic(β0 + β1·Speed_LC_veh + β2·Speed_front +
/// β3·Speed_lead)`; coefficients per m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LaneChangeT1 {
    /// Intercept.
    pub intercept: f64,
    /// Per m/s of the lane-changing vehicle's (the AV's) speed.
    pub speed_lc_veh: f64,
    /// Per m/s of the front vehicle's speed (current lane).
    pub speed_front: f64,
    /// Per m/s of the lead vehicle's speed (target lane).
    pub speed_lead: f64,
}

impl LaneChangeT1 {
    /// The linear predictor (log-odds of risk).
    pub fn linear(&self, speed_lc_veh: f64, speed_front: f64, speed_lead: f64) -> f64 {
        self.intercept
            + self.speed_lc_veh * speed_lc_veh
            + self.speed_front * speed_front
            + self.speed_lead * speed_lead
    }

    /// The risk probability.
    pub fn risk(&self, speed_lc_veh: f64, speed_front: f64, speed_lead: f64) -> f64 {
        logistic(self.linear(speed_lc_veh, speed_front, speed_lead))
    }
}

impl Default for LaneChangeT1 {
    /// The shipped coefficients (config/risk_assessment.param.yaml, METHOD §8).
    fn default() -> Self {
        RiskConfig::default().lane_change.t1
    }
}

/// The t2 (maneuvering) model: `logistic(β0 + β1·Speed_lead + β2·Acce_lag + β3·Gap_lag)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LaneChangeT2 {
    /// Intercept.
    pub intercept: f64,
    /// Per m/s of the lead vehicle's speed (target lane).
    pub speed_lead: f64,
    /// Per m/s² of the lag vehicle's acceleration.
    pub acce_lag: f64,
    /// Per m of the lag gap.
    pub gap_lag: f64,
}

impl LaneChangeT2 {
    /// The linear predictor (log-odds of risk).
    pub fn linear(&self, speed_lead: f64, acce_lag: f64, gap_lag: f64) -> f64 {
        self.intercept
            + self.speed_lead * speed_lead
            + self.acce_lag * acce_lag
            + self.gap_lag * gap_lag
    }

    /// The risk probability.
    pub fn risk(&self, speed_lead: f64, acce_lag: f64, gap_lag: f64) -> f64 {
        logistic(self.linear(speed_lead, acce_lag, gap_lag))
    }
}

impl Default for LaneChangeT2 {
    /// The shipped coefficients (config/risk_assessment.param.yaml, METHOD §8).
    fn default() -> Self {
        RiskConfig::default().lane_change.t2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_method_values() {
        let t1 = LaneChangeT1::default();
        assert_eq!(
            t1,
            LaneChangeT1 {
                intercept: 2.24392,
                speed_lc_veh: 0.23483,
                speed_front: -0.18844,
                speed_lead: -0.13023
            }
        );
        let t2 = LaneChangeT2::default();
        assert_eq!(
            t2,
            LaneChangeT2 {
                intercept: 0.780909,
                speed_lead: -0.002122,
                acce_lag: 0.130804,
                gap_lag: -0.061061
            }
        );
    }

    #[test]
    fn risk_by_hand() {
        // t1 at (10, 10, 10): 2.24392 + 10·(0.23483 − 0.18844 − 0.13023) = 1.40552.
        let t1 = LaneChangeT1::default();
        assert!((t1.linear(10.0, 10.0, 10.0) - 1.40552).abs() < 1e-12);
        let expected = 1.0 / (1.0 + (-1.40552_f64).exp());
        assert!((t1.risk(10.0, 10.0, 10.0) - expected).abs() < 1e-15);
        // t2 at (0, 0, 0) is the intercept.
        let t2 = LaneChangeT2::default();
        assert_eq!(t2.linear(0.0, 0.0, 0.0), 0.780909);
        assert!(t2.risk(0.0, 0.0, 1e4) < 1e-200, "no overflow for huge gaps");
    }
}
