//! The data of the lane-change problems: the scene, the limits and substitutes, and the
//! outcome of a stage ("no feasible acceleration" is an outcome, not an error).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::bilinear::Outcome;
use crate::inputs::SurroundingsView;
use crate::risk::logistic;

/// The AV's longitudinal state for the optimisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Acceleration (m/s²); also the tie-break value.
    pub accel_mps2: f64,
    /// Length (m).
    pub length_m: f64,
}

/// The AV and the vehicles around it at a decision instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// The AV.
    pub ego: Kinematics,
    /// Vehicles 1 (lag), 2 (lag2), 3 (lead), 4 (front).
    pub around: SurroundingsView,
}

/// Limits and substitutes of the three problems (shipped values: METHOD.md §8's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProblemParams {
    /// Minimum gap at the end of the horizon, `D_min` (m).
    pub d_min_m: f64,
    /// Lower acceleration bound (m/s²).
    pub accel_min_mps2: f64,
    /// Upper acceleration bound (m/s²).
    pub accel_max_mps2: f64,
    /// Stage-1 horizon upper bound, `t_adj, t_back ≤` this (s).
    pub gap_horizon_s: f64,
    /// Stage-2 horizon upper bound, `t_LC ≤` this (s).
    pub maneuver_horizon_s: f64,
    /// Speed of a missing lead or front vehicle in the regressors (m/s).
    pub free_flow_speed_mps: f64,
    /// `Gap_lag` of a missing lag vehicle in the stage-2 regressors (m).
    pub absent_lag_gap_m: f64,
    /// Require the AV's predicted speed to stay ≥ 0.
    pub forbid_reversing: bool,
}

impl Default for ProblemParams {
    /// The shipped values (`lane_change.problem` of `config/planner.param.yaml`).
    fn default() -> Self {
        crate::config::PlannerConfig::default().lane_change.problem
    }
}

impl ProblemParams {
    /// Why the parameters are unusable (naming the field), or `None`.
    pub fn invalid_reason(&self) -> Option<String> {
        let checks = [
            ("d_min_m", self.d_min_m, self.d_min_m >= 0.0),
            ("accel_min_mps2", self.accel_min_mps2, true),
            (
                "accel_max_mps2",
                self.accel_max_mps2,
                self.accel_max_mps2 >= self.accel_min_mps2,
            ),
            (
                "gap_horizon_s",
                self.gap_horizon_s,
                self.gap_horizon_s >= 0.0,
            ),
            (
                "maneuver_horizon_s",
                self.maneuver_horizon_s,
                self.maneuver_horizon_s >= 0.0,
            ),
            (
                "free_flow_speed_mps",
                self.free_flow_speed_mps,
                self.free_flow_speed_mps >= 0.0,
            ),
            (
                "absent_lag_gap_m",
                self.absent_lag_gap_m,
                self.absent_lag_gap_m >= 0.0,
            ),
        ];
        checks
            .iter()
            .find(|(_, v, ok)| !v.is_finite() || !ok)
            .map(|(n, v, _)| format!("{n} = {v} is out of range"))
    }
}

/// Result of one stage: the optimum, or no feasible acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StageOutcome {
    /// Global minimum of the stage's risk.
    Optimal {
        /// Optimal AV acceleration (m/s²).
        accel_mps2: f64,
        /// Optimal horizon `t` (s).
        horizon_s: f64,
        /// Minimum risk (logistic of `linear`).
        risk: f64,
        /// Minimum of the linear predictor `X·β`.
        linear: f64,
        /// True when the risk does not depend on the acceleration at the optimum (then
        /// `accel_mps2` is the AV's current acceleration and IDM keeps control).
        accel_free: bool,
    },
    /// No acceleration in the bounds satisfies every gap constraint for any horizon.
    Infeasible,
}

impl StageOutcome {
    /// The minimum risk, if feasible.
    pub fn risk(&self) -> Option<f64> {
        match self {
            StageOutcome::Optimal { risk, .. } => Some(*risk),
            StageOutcome::Infeasible => None,
        }
    }

    pub(crate) fn from_outcome(o: Outcome) -> Self {
        match o {
            Outcome::Optimal(s) => StageOutcome::Optimal {
                accel_mps2: s.a,
                horizon_s: s.t,
                risk: logistic(s.z),
                linear: s.z,
                accel_free: s.a_free,
            },
            Outcome::Infeasible => StageOutcome::Infeasible,
        }
    }
}
