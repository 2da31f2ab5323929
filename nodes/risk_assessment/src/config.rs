//! The typed configuration of the risk models (node `risk_assessment`). The shipped
//! defaults are [`RiskConfig::default`] (written only there);
//! `config/risk_assessment.param.yaml`, `schema/risk_assessment.schema.json` and the README
//! table are generated from it (`cargo run -- params gen`).

use std::path::Path;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamFile, ParamOverride, Range, RosArgs, default_param_text,
    from_params, load_node_config,
};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::lane_change::{LaneChangeT1, LaneChangeT2};
use crate::likelihood::SideDistributions;
use crate::metrics::Gipps;
use crate::prior::{MergeLagModel, MergeLeadModel};

/// Name of the defaults layer in messages (a value no file or `-p` changed comes from
/// there).
pub const DEFAULTS_NAME: &str = "<defaults of risk_assessment>";

/// The merge risk threshold of METHOD.md §4 (0.5): the default of this node's
/// `merge.threshold` and of the planner's `merge.risk_threshold`, which must agree.
pub const MERGE_THRESHOLD: f64 = 0.5;

/// Every parameter of the risk models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TtcConfig {
    /// |relative acceleration| below this is zero, m/s².
    pub accel_epsilon: f64,
}

/// Parameter group `metrics`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
    /// The shipped defaults: the values of METHOD.md (Jin 2021). This is the one place they
    /// are written; `config/risk_assessment.param.yaml` is generated from it.
    fn default() -> Self {
        use crate::distribution::GapDistribution::{Gamma, Uniform, Weibull};
        RiskConfig {
            merge: MergeConfig {
                threshold: MERGE_THRESHOLD,
                tau: 2.0,
                lead: MergeLeadModel {
                    intercept: 1.349326,
                    acce_merge: -0.443147,
                    remaining_distance: 0.051307,
                    speed_lead: -0.634264,
                    acce_lead: -0.496883,
                    gap_lead: -0.574225,
                },
                lag: MergeLagModel {
                    intercept: -1.375914,
                    speed_merge: 0.357079,
                    acce_merge: -4.083407,
                    acce_lag: 4.716775,
                    remaining_distance: 0.030880,
                    speed_dif: 5.674505,
                    gap_lag: -3.256164,
                },
            },
            likelihood: LikelihoodConfig {
                delta_gap: 0.5,
                lead: SideDistributions {
                    risky: Uniform {
                        min: -4.997,
                        max: 52.100,
                    },
                    safe: Weibull {
                        shape: 1.610,
                        scale: 49.766,
                    },
                },
                lag: SideDistributions {
                    risky: Weibull {
                        shape: 1.178,
                        scale: 15.061,
                    },
                    safe: Gamma {
                        shape: 3.821,
                        rate: 0.067,
                    },
                },
            },
            lane_change: LaneChangeConfig {
                tau: 3.0,
                t1: LaneChangeT1 {
                    intercept: 2.24392,
                    speed_lc_veh: 0.23483,
                    speed_front: -0.18844,
                    speed_lead: -0.13023,
                },
                t2: LaneChangeT2 {
                    intercept: 0.780909,
                    speed_lead: -0.002122,
                    acce_lag: 0.130804,
                    gap_lag: -0.061061,
                },
            },
            ttc: TtcConfig {
                accel_epsilon: crate::ttc::ACCEL_EPSILON,
            },
            metrics: MetricsConfig {
                gipps: Gipps {
                    tau: 0.9,
                    b_av: 4.6,
                    b_lead: 4.2,
                },
                merge_step: 0.2,
                lane_change_step: 0.02,
            },
        }
    }
}

impl RiskConfig {
    /// The shipped defaults, then each file in order, then the `-p name:=value`
    /// overrides; later values replace earlier ones key by key, and a distribution group
    /// whose `family` is set is replaced whole. Errors name the key and the file:line (or
    /// the argument) it came from.
    pub fn from_param_files<P: AsRef<Path>>(
        files: &[P],
        overrides: &[ParamOverride],
    ) -> Result<Self, ParamError> {
        let text = default_param_text::<Self>()?;
        let defaults = Some((text.as_str(), DEFAULTS_NAME));
        load_node_config::<Self, P>(defaults, files, overrides).map(|(c, _)| c)
    }

    /// For the node: the shipped defaults, then the `--params-file`s and `-p` overrides of
    /// a `--ros-args` command line in their order, for the node's fully qualified name
    /// after `__node`/`__ns` remaps (default `/risk_assessment`).
    pub fn from_ros_args(ros: &RosArgs) -> Result<Self, ParamError> {
        let node = ros.node_name(Self::NODE_NAME);
        let fqn = ros.fully_qualified_name(Self::NODE_NAME, "/");
        let mut set = ParamFile::parse(&default_param_text::<Self>()?, DEFAULTS_NAME)?
            .params_for(&format!("/{}", Self::NODE_NAME));
        set.merge_tagged(ros.params_for(&fqn, &node, Self::TAG_KEY)?, Self::TAG_KEY);
        from_params(&set)
    }
}

#[cfg(test)]
#[path = "config_tests.rs"]
mod tests;
