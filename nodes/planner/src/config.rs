//! The planner's typed configuration (`planner: ros__parameters:`). The defaults are
//! written only in [`PlannerConfig::default`]; `config/planner.param.yaml`, the schema and
//! the README table are generated from it (`cargo run -- params gen`). [`PlannerConfig::validate`] names the key and the allowed range of the
//! first bad value; loading through `riskmerge_params` reports where a value was set.

use std::path::Path;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamOverride, Range, default_param_text, load_node_config,
};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::lane_change::ProblemParams;

/// A configuration value out of its allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("planner parameter `{key}` = {value} is out of range (allowed: {allowed})")]
pub struct ConfigError {
    /// Dotted key, e.g. `lane_change.risk_threshold`.
    pub key: String,
    /// The offending value.
    pub value: String,
    /// The allowed range.
    pub allowed: String,
}

/// Which FSM the planner runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Scenario {
    /// On-ramp merge (METHOD.md §7).
    Merge,
    /// Discretionary lane change (METHOD.md §8).
    LaneChange,
}

/// Merge decision strategy (4.1.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MergeStrategy {
    /// Posterior lead and lag both below the risk threshold.
    Risk,
    /// Lead and lag gaps ≥ the 50th-percentile critical gaps.
    Gap50,
    /// Lead and lag gaps ≥ the 85th-percentile critical gaps.
    Gap85,
}

/// Lane-change decision strategy (4.2.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LaneChangeStrategy {
    /// Two-stage risk minimisation (gap selection, maneuvering).
    Risk,
    /// Baseline: change when TTC to lead and lag > threshold.
    Ttc,
}

/// Critical lead and lag gaps of one gap-based strategy (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GapPair {
    /// Critical lead gap (m).
    pub lead_m: f64,
    /// Critical lag gap (m).
    pub lag_m: f64,
}

/// Critical gaps: percentiles of the lead and lag gaps accepted by the simulator's human
/// merges. The shipped values are placeholders; the experiment runner overwrites them with
/// the percentiles it measured (and records them in its output).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CriticalGaps {
    /// 50th percentiles.
    pub gap50: GapPair,
    /// 85th percentiles.
    pub gap85: GapPair,
}

/// "Settled in the target lane": all three held for `hold_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SettleConfig {
    /// |lateral offset from the lane centreline| below this (m).
    pub lateral_offset_m: f64,
    /// |heading relative to the road| below this (rad).
    pub heading_rad: f64,
    /// For at least this long (s).
    pub hold_s: f64,
}

/// Merge FSM settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MergeConfig {
    /// Strategy evaluated each decision cycle in State 2.
    pub strategy: MergeStrategy,
    /// Lane index of the on-ramp merge (acceleration) lane.
    pub merge_lane: u32,
    /// Lane index of the freeway lane to merge into.
    pub target_lane: u32,
    /// The merging zone: the AV is in it when in `merge_lane` with at most this much merge
    /// lane left ahead (m).
    pub zone_length_m: f64,
    /// Critical gaps of the gap-based strategies.
    pub critical_gaps: CriticalGaps,
    /// The `risk` strategy's threshold: merge when both posteriors are below it (METHOD §4,
    /// 0.5). The planner's own setting: a `/risk/merge` whose `threshold` differs (another
    /// risk configuration, or a hostile publisher) is reported and treated as unsafe. Set
    /// it equal to risk_assessment's `merge.threshold`.
    pub risk_threshold: f64,
    /// Kinematic feasibility gate on every strategy's "safe" ([`crate::merge::feasibility`]).
    pub feasibility: FeasibilityConfig,
}

/// The kinematic feasibility gate of the merge ([choice], not in METHOD.md; see
/// [`crate::merge::feasibility`]). A merge the strategy calls safe starts only if the AV
/// can stop closing on the lead, the lag vehicle can stop closing on the AV, both with at
/// most `max_decel_mps2` and keeping `min_gap_m`, and at least `min_lane_left_m` of merge
/// lane is left ahead of the AV's front bumper. The same stopping checks apply to the
/// vehicles in the lane beyond the target lane and to a vehicle that may be hidden upstream
/// in the target lane, beyond what perception sees of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FeasibilityConfig {
    /// Whether the gate applies (false = METHOD.md §7's strategies alone).
    pub enabled: bool,
    /// Deceleration the AV (lead side) and the lag vehicle (lag side) may need (m/s², > 0).
    pub max_decel_mps2: f64,
    /// Gap that must remain once the speeds are equal (m, >= 0).
    pub min_gap_m: f64,
    /// Merge lane that must be left ahead of the AV's front bumper (m, >= 0).
    pub min_lane_left_m: f64,
    /// Speed of a vehicle that may be hidden upstream in the target lane, when no lead
    /// shows the lane's traffic speed (m/s, >= 0).
    pub hidden_lag_speed_mps: f64,
}

/// What makes the AV decide to change lanes (t0): a slower front vehicle close ahead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LaneChangeTrigger {
    /// The front vehicle is at most this far ahead (m).
    pub front_gap_m: f64,
    /// ... and slower than `desired_speed_mps` by more than this (m/s).
    pub speed_deficit_mps: f64,
    /// The AV's desired speed (m/s).
    pub desired_speed_mps: f64,
}

/// Lane-change FSM settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LaneChangeConfig {
    /// Strategy.
    pub strategy: LaneChangeStrategy,
    /// Lane the AV starts in.
    pub origin_lane: u32,
    /// Lane to change into (the leftmost in 4.2.1).
    pub target_lane: u32,
    /// Risk minimisation period, the dissertation's 1 s decision cycle (s).
    pub optimisation_period_s: f64,
    /// A gap is acceptable when its minimum t1 risk is ≤ this.
    pub risk_threshold: f64,
    /// TTC threshold of the maneuver trigger and of the baseline (s).
    pub ttc_threshold_s: f64,
    /// When to decide to change lanes.
    pub trigger: LaneChangeTrigger,
    /// Limits of the optimisation problems.
    pub problem: ProblemParams,
}

/// The whole planner configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannerConfig {
    /// Which FSM runs.
    pub scenario: Scenario,
    /// Decision cycle of the merge FSM and of the TTC baseline (s). The dissertation states
    /// no merge decision period; the shipped 0.2 s is its merge evaluation step Δk.
    pub decision_period_s: f64,
    /// The input cycle (s): the period of the slowest raw sensor behind the surroundings and
    /// the posteriors (GPS, 10 Hz) **[choice]**. Inputs arrive every perception cycle
    /// (0.02 s), but none is new in substance more often than this.
    pub input_period_s: f64,
    /// An input older than this many input cycles is stale.
    pub freshness_cycles: u32,
    /// When a maneuver has ended.
    pub settle: SettleConfig,
    /// Merge FSM.
    pub merge: MergeConfig,
    /// Lane-change FSM.
    pub lane_change: LaneChangeConfig,
}

/// Name of the defaults layer in messages.
pub const DEFAULTS_NAME: &str = "<defaults of planner>";

impl Default for PlannerConfig {
    /// The shipped defaults: METHOD.md's values unless a field's doc says **[choice]**. This
    /// is the one place they are written; `config/planner.param.yaml` is generated from it.
    fn default() -> Self {
        PlannerConfig {
            scenario: Scenario::Merge,
            decision_period_s: 0.2,
            input_period_s: 0.1,
            freshness_cycles: 3,
            settle: SettleConfig {
                lateral_offset_m: 0.3,
                heading_rad: 0.03,
                hold_s: 1.0,
            },
            merge: MergeConfig {
                strategy: MergeStrategy::Risk,
                merge_lane: 0,
                target_lane: 1,
                zone_length_m: 125.0,
                critical_gaps: CriticalGaps {
                    gap50: GapPair {
                        lead_m: 15.0,
                        lag_m: 15.0,
                    },
                    gap85: GapPair {
                        lead_m: 35.0,
                        lag_m: 35.0,
                    },
                },
                risk_threshold: riskmerge_risk_assessment::config::MERGE_THRESHOLD,
                feasibility: FeasibilityConfig {
                    enabled: true,
                    max_decel_mps2: 4.6,
                    min_gap_m: 2.0,
                    min_lane_left_m: 11.0,
                    hidden_lag_speed_mps: 33.0,
                },
            },
            lane_change: LaneChangeConfig {
                strategy: LaneChangeStrategy::Risk,
                origin_lane: 1,
                target_lane: 2,
                optimisation_period_s: 1.0,
                risk_threshold: 0.40,
                ttc_threshold_s: 3.0,
                trigger: LaneChangeTrigger {
                    front_gap_m: 60.0,
                    speed_deficit_mps: 2.0,
                    desired_speed_mps: 29.166666666666668,
                },
                problem: ProblemParams {
                    d_min_m: 2.0,
                    accel_min_mps2: riskmerge_dynamics::AV_ACCEL_MIN_MPS2,
                    accel_max_mps2: riskmerge_dynamics::AV_ACCEL_MAX_MPS2,
                    gap_horizon_s: 3.0,
                    maneuver_horizon_s: 1.5,
                    free_flow_speed_mps: 29.166666666666668,
                    absent_lag_gap_m: 100.0,
                    forbid_reversing: true,
                },
            },
        }
    }
}

impl NodeConfig for PlannerConfig {
    const NODE_NAME: &'static str = "planner";

    fn validate(&self, c: &mut Checker) {
        let (m, l, s) = (&self.merge, &self.lane_change, &self.settle);
        let pos = Range::positive();
        let nonneg = Range::non_negative();
        c.range("decision_period_s", self.decision_period_s, pos);
        c.range("input_period_s", self.input_period_s, pos);
        let fc = f64::from(self.freshness_cycles);
        c.range("freshness_cycles", fc, Range::closed(1.0, f64::INFINITY));
        c.group("settle", |c| {
            c.range("lateral_offset_m", s.lateral_offset_m, pos);
            c.range("heading_rad", s.heading_rad, pos);
            c.range("hold_s", s.hold_s, nonneg);
        });
        c.group("merge", |c| {
            c.group("feasibility", |c| {
                let f = &m.feasibility;
                c.range("max_decel_mps2", f.max_decel_mps2, pos);
                c.range("min_gap_m", f.min_gap_m, nonneg);
                c.range("min_lane_left_m", f.min_lane_left_m, nonneg);
                c.range("hidden_lag_speed_mps", f.hidden_lag_speed_mps, nonneg);
            });
            c.range("zone_length_m", m.zone_length_m, pos);
            c.range("risk_threshold", m.risk_threshold, Range::closed(0.0, 1.0));
            let differ = m.merge_lane != m.target_lane;
            c.rule("target_lane", m.target_lane, differ, "!= merge.merge_lane");
            c.group("critical_gaps", |c| {
                for (name, g) in [
                    ("gap50", &m.critical_gaps.gap50),
                    ("gap85", &m.critical_gaps.gap85),
                ] {
                    c.group(name, |c| {
                        c.range("lead_m", g.lead_m, Range::finite());
                        c.range("lag_m", g.lag_m, Range::finite());
                    });
                }
            });
        });
        c.group("lane_change", |c| {
            let differ = l.origin_lane != l.target_lane;
            c.rule(
                "target_lane",
                l.target_lane,
                differ,
                "!= lane_change.origin_lane",
            );
            c.range("optimisation_period_s", l.optimisation_period_s, pos);
            c.range("risk_threshold", l.risk_threshold, Range::unit());
            c.range("ttc_threshold_s", l.ttc_threshold_s, nonneg);
            c.group("trigger", |c| {
                let t = &l.trigger;
                c.range("front_gap_m", t.front_gap_m, nonneg);
                c.range("speed_deficit_mps", t.speed_deficit_mps, Range::finite());
                c.range("desired_speed_mps", t.desired_speed_mps, nonneg);
            });
            let reason = l.problem.invalid_reason();
            c.rule(
                "problem",
                reason.as_deref().unwrap_or("ok"),
                reason.is_none(),
                "finite, bounds ordered, horizons and gaps >= 0",
            );
        });
    }
}

impl PlannerConfig {
    /// The shipped defaults, then each file in order, then the `-p name:=value` overrides;
    /// later values replace earlier ones key by key. Errors name the key and where it was
    /// set.
    pub fn from_param_files<P: AsRef<Path>>(
        files: &[P],
        overrides: &[ParamOverride],
    ) -> Result<Self, ParamError> {
        let text = default_param_text::<Self>()?;
        let defaults = Some((text.as_str(), DEFAULTS_NAME));
        load_node_config::<Self, P>(defaults, files, overrides).map(|(c, _)| c)
    }
}

impl PlannerConfig {
    /// Name of the strategy in use, as the messages spell it: `risk`, `gap50`, `gap85`
    /// (merge) or `risk`, `ttc` (lane change).
    pub fn strategy_name(&self) -> &'static str {
        match self.scenario {
            Scenario::Merge => match self.merge.strategy {
                MergeStrategy::Risk => "risk",
                MergeStrategy::Gap50 => "gap50",
                MergeStrategy::Gap85 => "gap85",
            },
            Scenario::LaneChange => match self.lane_change.strategy {
                LaneChangeStrategy::Risk => "risk",
                LaneChangeStrategy::Ttc => "ttc",
            },
        }
    }

    /// Largest input age accepted (s): `freshness_cycles × input_period_s`.
    pub fn max_input_age_s(&self) -> f64 {
        f64::from(self.freshness_cycles) * self.input_period_s
    }

    /// Checks every value; the error names the first bad key (the checks are
    /// [`NodeConfig::validate`]'s, written once).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let mut c = Checker::new();
        NodeConfig::validate(self, &mut c);
        match c.into_violations().into_iter().next() {
            None => Ok(()),
            Some(v) => Err(ConfigError {
                key: v.key,
                value: v.value,
                allowed: v.allowed,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_method_values() {
        let c = PlannerConfig::default();
        assert_eq!(c.validate(), Ok(()));
        assert!(c.merge.feasibility.enabled);
        assert_eq!(c.lane_change.risk_threshold, 0.40);
        assert_eq!(c.lane_change.ttc_threshold_s, 3.0);
        assert_eq!(c.lane_change.optimisation_period_s, 1.0);
        // Three cycles of the 10 Hz GPS: a posterior 0.5 s late is stale.
        assert!((c.max_input_age_s() - 0.3).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_key() {
        let mut c = PlannerConfig::default();
        c.merge.feasibility.max_decel_mps2 = 0.0;
        let e = c.validate().unwrap_err();
        assert_eq!(e.key, "merge.feasibility.max_decel_mps2");
        assert!(e.to_string().contains("(0, inf)"), "{e}");
        let c = PlannerConfig {
            decision_period_s: f64::NAN,
            ..PlannerConfig::default()
        };
        assert_eq!(c.validate().unwrap_err().key, "decision_period_s");
        let mut c = PlannerConfig::default();
        c.lane_change.problem.accel_max_mps2 = -5.0;
        assert_eq!(c.validate().unwrap_err().key, "lane_change.problem");
    }

    #[test]
    fn parameter_text_errors_name_key_and_line() {
        use riskmerge_params::from_param_text;
        let text = default_param_text::<PlannerConfig>().unwrap();
        let bad = text.replace("risk_threshold: 0.4\n", "risk_treshold: 0.4\n");
        assert_ne!(bad, text);
        let e = from_param_text::<PlannerConfig>(&bad, "x.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("risk_treshold") && e.contains("x.yaml"), "{e}");
        let g = text.replacen("strategy: \"risk\"", "strategy: gap85", 1);
        let c = from_param_text::<PlannerConfig>(&g, "g.yaml").unwrap();
        assert_eq!(c.merge.strategy, MergeStrategy::Gap85);
        let r = text.replace("risk_threshold: 0.4\n", "risk_threshold: 1.4\n");
        let e = from_param_text::<PlannerConfig>(&r, "r.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("lane_change.risk_threshold") && e.contains("r.yaml"),
            "{e}"
        );
    }
}
