//! The typed configuration of the risk models (node `risk_assessment`). The shipped
//! defaults are `config/risk_assessment.param.yaml`, embedded at build time:
//! [`RiskConfig::default`] parses that file, so no default is written twice.

use std::path::Path;
use std::sync::OnceLock;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamFile, ParamOverride, Range, RosArgs, from_params,
    load_node_config,
};
use serde::{Deserialize, Serialize};

use crate::lane_change::{LaneChangeT1, LaneChangeT2};
use crate::likelihood::SideDistributions;
use crate::metrics::Gipps;
use crate::prior::{MergeLagModel, MergeLeadModel};

/// Text of the shipped parameter file.
pub const DEFAULT_PARAM_FILE: &str = include_str!("../../../config/risk_assessment.param.yaml");
/// Name of the shipped file in messages.
pub const DEFAULT_PARAM_FILE_NAME: &str = "config/risk_assessment.param.yaml";

/// Every parameter of the risk models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RiskConfig {
    /// Merging: priors, threshold, τ.
    pub merge: MergeConfig,
    /// Gap likelihoods.
    pub likelihood: LikelihoodConfig,
    /// Lane changing: t1/t2 models, threshold, τ.
    pub lane_change: LaneChangeConfig,
    /// TTC numerics.
    pub ttc: TtcConfig,
    /// Evaluation metrics.
    pub metrics: MetricsConfig,
}

/// Parameter group `merge`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MergeConfig {
    /// A side is safe when its posterior is below this.
    pub threshold: f64,
    /// TTC threshold of a conflict, s.
    pub tau: f64,
    /// Lead prior model.
    pub lead: MergeLeadModel,
    /// Lag prior model.
    pub lag: MergeLagModel,
}

/// Parameter group `likelihood`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LikelihoodConfig {
    /// Δa, m.
    pub delta_gap: f64,
    /// Lead side: L1 and L0.
    pub lead: SideDistributions,
    /// Lag side: L1 and L0.
    pub lag: SideDistributions,
}

/// Parameter group `lane_change`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaneChangeConfig {
    /// TTC threshold of a conflict, s (τ of the lane change's TET/TIT). The acceptance
    /// threshold on the risks is the planner's `lane_change.risk_threshold`.
    pub tau: f64,
    /// Gap-selection model.
    pub t1: LaneChangeT1,
    /// Maneuvering model.
    pub t2: LaneChangeT2,
}

/// Parameter group `ttc`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TtcConfig {
    /// |relative acceleration| below this is zero, m/s².
    pub accel_epsilon: f64,
}

/// Parameter group `metrics`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Gipps safe gap.
    pub gipps: Gipps,
    /// Δk of TET/TIT when merging, s.
    pub merge_step: f64,
    /// Δk of TET/TIT when changing lanes, s.
    pub lane_change_step: f64,
}

fn coefficients(c: &mut Checker, group: &str, values: &[(&str, f64)]) {
    c.group(group, |c| {
        for (k, v) in values {
            c.range(k, *v, Range::finite());
        }
    });
}

impl NodeConfig for RiskConfig {
    const NODE_NAME: &'static str = "risk_assessment";

    fn validate(&self, c: &mut Checker) {
        let positive = Range::positive();
        c.group("merge", |c| {
            let m = &self.merge;
            c.range("threshold", m.threshold, Range::unit());
            c.range("tau", m.tau, positive);
            let l = &m.lead;
            coefficients(
                c,
                "lead",
                &[
                    ("intercept", l.intercept),
                    ("acce_merge", l.acce_merge),
                    ("remaining_distance", l.remaining_distance),
                    ("speed_lead", l.speed_lead),
                    ("acce_lead", l.acce_lead),
                    ("gap_lead", l.gap_lead),
                ],
            );
            let g = &m.lag;
            coefficients(
                c,
                "lag",
                &[
                    ("intercept", g.intercept),
                    ("speed_merge", g.speed_merge),
                    ("acce_merge", g.acce_merge),
                    ("acce_lag", g.acce_lag),
                    ("remaining_distance", g.remaining_distance),
                    ("speed_dif", g.speed_dif),
                    ("gap_lag", g.gap_lag),
                ],
            );
        });
        c.group("likelihood", |c| {
            let l = &self.likelihood;
            c.range("delta_gap", l.delta_gap, positive);
            for (side, d) in [("lead", &l.lead), ("lag", &l.lag)] {
                c.group(side, |c| {
                    c.group("risky", |c| d.risky.validate(c));
                    c.group("safe", |c| d.safe.validate(c));
                });
            }
        });
        c.group("lane_change", |c| {
            let l = &self.lane_change;
            c.range("tau", l.tau, positive);
            let (t1, t2) = (&l.t1, &l.t2);
            coefficients(
                c,
                "t1",
                &[
                    ("intercept", t1.intercept),
                    ("speed_lc_veh", t1.speed_lc_veh),
                    ("speed_front", t1.speed_front),
                    ("speed_lead", t1.speed_lead),
                ],
            );
            coefficients(
                c,
                "t2",
                &[
                    ("intercept", t2.intercept),
                    ("speed_lead", t2.speed_lead),
                    ("acce_lag", t2.acce_lag),
                    ("gap_lag", t2.gap_lag),
                ],
            );
        });
        c.group("ttc", |c| {
            let eps = self.ttc.accel_epsilon;
            c.range("accel_epsilon", eps, Range::non_negative());
        });
        c.group("metrics", |c| {
            let m = &self.metrics;
            c.group("gipps", |c| {
                c.range("tau", m.gipps.tau, Range::non_negative());
                c.range("b_av", m.gipps.b_av, positive);
                c.range("b_lead", m.gipps.b_lead, positive);
            });
            c.range("merge_step", m.merge_step, positive);
            c.range("lane_change_step", m.lane_change_step, positive);
        });
    }
}

impl Default for RiskConfig {
    /// The shipped defaults, parsed once from the embedded parameter file.
    fn default() -> Self {
        static DEFAULT: OnceLock<RiskConfig> = OnceLock::new();
        DEFAULT
            .get_or_init(|| {
                // The shipped file is part of the build and checked by a test; failing here
                // is a build defect, not an input error.
                RiskConfig::from_param_text(DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME)
                    .unwrap_or_else(|e| panic!("shipped parameter file is invalid: {e}"))
            })
            .clone()
    }
}

impl RiskConfig {
    /// Parse one complete parameter file's text (entries for `/risk_assessment`).
    pub fn from_param_text(text: &str, name: &str) -> Result<Self, ParamError> {
        let set = ParamFile::parse(text, name)?.params_for(&format!("/{}", Self::NODE_NAME));
        from_params(&set)
    }

    /// The shipped defaults, then each file in order, then the `-p name:=value`
    /// overrides; later values replace earlier ones key by key, and a distribution group
    /// whose `family` is set is replaced whole. Errors name the key and the file:line (or
    /// the argument) it came from.
    pub fn from_param_files<P: AsRef<Path>>(
        files: &[P],
        overrides: &[ParamOverride],
    ) -> Result<Self, ParamError> {
        let defaults = Some((DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME));
        load_node_config::<Self, P>(defaults, files, overrides).map(|(c, _)| c)
    }

    /// For the node: the shipped defaults, then the `--params-file`s and `-p` overrides of
    /// a `--ros-args` command line in their order, for the node's fully qualified name
    /// after `__node`/`__ns` remaps (default `/risk_assessment`).
    pub fn from_ros_args(ros: &RosArgs) -> Result<Self, ParamError> {
        let node = ros.node_name(Self::NODE_NAME);
        let fqn = ros.fully_qualified_name(Self::NODE_NAME, "/");
        let mut set = ParamFile::parse(DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME)?
            .params_for(&format!("/{}", Self::NODE_NAME));
        set.merge_tagged(ros.params_for(&fqn, &node, Self::TAG_KEY)?, Self::TAG_KEY);
        from_params(&set)
    }
}

#[cfg(test)]
#[path = "config_tests.rs"]
mod tests;
