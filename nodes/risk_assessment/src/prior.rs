//! Prior crash risk of merging (METHOD §2, Eq. 3-6, 3-7, Appendix C): fixed-effects part
//! of the mixed-effects logistic regressions, random intercept set to zero.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::logistic::Probability;

/// Inputs of the lead model (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergeLeadInputs {
    /// Acceleration of the merging vehicle (the AV), m/s².
    pub acce_merge: f64,
    /// Distance from the AV to the end of the merge lane, m.
    pub remaining_distance: f64,
    /// Speed of the lead vehicle, m/s.
    pub speed_lead: f64,
    /// Acceleration of the lead vehicle, m/s².
    pub acce_lead: f64,
    /// Gap to the lead vehicle (bumper to bumper), m.
    pub gap_lead: f64,
}

/// Inputs of the lag model (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergeLagInputs {
    /// Speed of the merging vehicle (the AV), m/s.
    pub speed_merge: f64,
    /// Acceleration of the merging vehicle, m/s².
    pub acce_merge: f64,
    /// Speed of the lag vehicle, m/s.
    pub speed_lag: f64,
    /// Acceleration of the lag vehicle, m/s².
    pub acce_lag: f64,
    /// Gap to the lag vehicle (bumper to bumper), m.
    pub gap_lag: f64,
    /// Distance from the AV to the end of the merge lane, m.
    pub remaining_distance: f64,
}

impl MergeLagInputs {
    /// `speed_dif = Speed_lag − Speed_Merge` (METHOD §2 **\[choice\]**).
    pub fn speed_dif(&self) -> f64 {
        self.speed_lag - self.speed_merge
    }
}

/// Coefficients of the lead model (Appendix C); each is per unit of its input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MergeLeadModel {
    /// Intercept.
    pub intercept: f64,
    /// Per m/s² of `Acce_Merge`.
    pub acce_merge: f64,
    /// Per m of `Remaining_Distance`.
    pub remaining_distance: f64,
    /// Per m/s of `Speed_lead`.
    pub speed_lead: f64,
    /// Per m/s² of `Acce_lead`.
    pub acce_lead: f64,
    /// Per m of `Gap_lead`.
    pub gap_lead: f64,
}

impl MergeLeadModel {
    /// The linear predictor `X·β`.
    pub fn linear(&self, x: &MergeLeadInputs) -> f64 {
        self.intercept
            + self.acce_merge * x.acce_merge
            + self.remaining_distance * x.remaining_distance
            + self.speed_lead * x.speed_lead
            + self.acce_lead * x.acce_lead
            + self.gap_lead * x.gap_lead
    }

    /// The prior probability of a conflict with the lead vehicle, with its log-odds.
    pub fn prior(&self, x: &MergeLeadInputs) -> Probability {
        Probability::from_log_odds(self.linear(x))
    }
}

/// Coefficients of the lag model (Appendix C); each is per unit of its input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MergeLagModel {
    /// Intercept.
    pub intercept: f64,
    /// Per m/s of `Speed_Merge`.
    pub speed_merge: f64,
    /// Per m/s² of `Acce_Merge`.
    pub acce_merge: f64,
    /// Per m/s² of `Acce_lag`.
    pub acce_lag: f64,
    /// Per m of `Remaining_Distance`.
    pub remaining_distance: f64,
    /// Per m/s of `speed_dif = Speed_lag − Speed_Merge`.
    pub speed_dif: f64,
    /// Per m of `Gap_lag`.
    pub gap_lag: f64,
}

impl MergeLagModel {
    /// The linear predictor `X·β`.
    pub fn linear(&self, x: &MergeLagInputs) -> f64 {
        self.intercept
            + self.speed_merge * x.speed_merge
            + self.acce_merge * x.acce_merge
            + self.acce_lag * x.acce_lag
            + self.remaining_distance * x.remaining_distance
            + self.speed_dif * x.speed_dif()
            + self.gap_lag * x.gap_lag
    }

    /// The prior probability of a conflict with the lag vehicle, with its log-odds.
    pub fn prior(&self, x: &MergeLagInputs) -> Probability {
        Probability::from_log_odds(self.linear(x))
    }
}
