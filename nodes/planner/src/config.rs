//! The planner's typed configuration (`config/planner.param.yaml`, `planner:
//! ros__parameters:`). The shipped file is the only place defaults are written:
//! [`PlannerConfig::default`] parses it (embedded at build time), and every field must be
//! present in it. [`PlannerConfig::validate`] names the key and the allowed range of the
//! first bad value; loading through `riskmerge_params` reports where a value was set.

use std::path::Path;
use std::sync::OnceLock;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamFile, ParamOverride, from_params, load_node_config,
};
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scenario {
    /// On-ramp merge (METHOD.md §7).
    Merge,
    /// Discretionary lane change (METHOD.md §8).
    LaneChange,
}

/// Merge decision strategy (4.1.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaneChangeStrategy {
    /// Two-stage risk minimisation (gap selection, maneuvering).
    Risk,
    /// Baseline: change when TTC to lead and lag > threshold.
    Ttc,
}

/// Critical lead and lag gaps of one gap-based strategy (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriticalGaps {
    /// 50th percentiles.
    pub gap50: GapPair,
    /// 85th percentiles.
    pub gap85: GapPair,
}

/// "Settled in the target lane": all three held for `hold_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// The shipped parameter file, embedded.
pub const DEFAULT_PARAM_FILE: &str = include_str!("../../../config/planner.param.yaml");
/// Name used for the embedded file in error messages.
pub const DEFAULT_PARAM_FILE_NAME: &str = "config/planner.param.yaml";

impl Default for PlannerConfig {
    /// The shipped defaults, parsed once from the embedded parameter file.
    fn default() -> Self {
        static DEFAULT: OnceLock<PlannerConfig> = OnceLock::new();
        *DEFAULT.get_or_init(|| {
            // The shipped file is part of the build and checked by a test; failing here is
            // a build defect, not an input error.
            PlannerConfig::from_param_text(DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME)
                .unwrap_or_else(|e| panic!("shipped parameter file is invalid: {e}"))
        })
    }
}

impl NodeConfig for PlannerConfig {
    const NODE_NAME: &'static str = "planner";

    fn validate(&self, check: &mut Checker) {
        if let Err(e) = PlannerConfig::validate(self) {
            check.rule(&e.key, &e.value, false, &e.allowed);
        }
    }
}

impl PlannerConfig {
    /// Parses one complete parameter file's text (entries for `/planner`).
    pub fn from_param_text(text: &str, name: &str) -> Result<Self, ParamError> {
        let set = ParamFile::parse(text, name)?.params_for(&format!("/{}", Self::NODE_NAME));
        from_params(&set)
    }

    /// The shipped defaults, then each file in order, then the `-p name:=value` overrides;
    /// later values replace earlier ones key by key. Errors name the key and where it was
    /// set.
    pub fn from_param_files<P: AsRef<Path>>(
        files: &[P],
        overrides: &[ParamOverride],
    ) -> Result<Self, ParamError> {
        let defaults = Some((DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME));
        load_node_config::<Self, P>(defaults, files, overrides).map(|(c, _)| c)
    }
}

fn check(key: &str, v: f64, ok: bool, allowed: &str) -> Result<(), ConfigError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(ConfigError {
            key: key.to_string(),
            value: v.to_string(),
            allowed: allowed.to_string(),
        })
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

    /// Checks every value; the error names the first bad key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let m = &self.merge;
        let l = &self.lane_change;
        let s = &self.settle;
        let pos = "> 0";
        let nonneg = ">= 0";
        check(
            "decision_period_s",
            self.decision_period_s,
            self.decision_period_s > 0.0,
            pos,
        )?;
        check(
            "input_period_s",
            self.input_period_s,
            self.input_period_s > 0.0,
            pos,
        )?;
        let fc = f64::from(self.freshness_cycles);
        check("freshness_cycles", fc, self.freshness_cycles >= 1, ">= 1")?;
        check(
            "settle.lateral_offset_m",
            s.lateral_offset_m,
            s.lateral_offset_m > 0.0,
            pos,
        )?;
        check(
            "settle.heading_rad",
            s.heading_rad,
            s.heading_rad > 0.0,
            pos,
        )?;
        check("settle.hold_s", s.hold_s, s.hold_s >= 0.0, nonneg)?;
        let unit = "[0, 1]";
        let f = &m.feasibility;
        check(
            "merge.feasibility.max_decel_mps2",
            f.max_decel_mps2,
            f.max_decel_mps2 > 0.0,
            pos,
        )?;
        check(
            "merge.feasibility.min_gap_m",
            f.min_gap_m,
            f.min_gap_m >= 0.0,
            nonneg,
        )?;
        check(
            "merge.feasibility.min_lane_left_m",
            f.min_lane_left_m,
            f.min_lane_left_m >= 0.0,
            nonneg,
        )?;
        check(
            "merge.feasibility.hidden_lag_speed_mps",
            f.hidden_lag_speed_mps,
            f.hidden_lag_speed_mps >= 0.0,
            nonneg,
        )?;
        check(
            "merge.zone_length_m",
            m.zone_length_m,
            m.zone_length_m > 0.0,
            pos,
        )?;
        let lanes_differ = m.merge_lane != m.target_lane;
        check(
            "merge.target_lane",
            f64::from(m.target_lane),
            lanes_differ,
            "!= merge.merge_lane",
        )?;
        for (k, v) in [
            (
                "merge.critical_gaps.gap50.lead_m",
                m.critical_gaps.gap50.lead_m,
            ),
            (
                "merge.critical_gaps.gap50.lag_m",
                m.critical_gaps.gap50.lag_m,
            ),
            (
                "merge.critical_gaps.gap85.lead_m",
                m.critical_gaps.gap85.lead_m,
            ),
            (
                "merge.critical_gaps.gap85.lag_m",
                m.critical_gaps.gap85.lag_m,
            ),
        ] {
            check(k, v, true, "finite")?;
        }
        let lc_differ = l.origin_lane != l.target_lane;
        check(
            "lane_change.target_lane",
            f64::from(l.target_lane),
            lc_differ,
            "!= lane_change.origin_lane",
        )?;
        let op = l.optimisation_period_s;
        check("lane_change.optimisation_period_s", op, op > 0.0, pos)?;
        check(
            "lane_change.risk_threshold",
            l.risk_threshold,
            (0.0..=1.0).contains(&l.risk_threshold),
            unit,
        )?;
        check(
            "lane_change.ttc_threshold_s",
            l.ttc_threshold_s,
            l.ttc_threshold_s >= 0.0,
            nonneg,
        )?;
        let t = &l.trigger;
        check(
            "lane_change.trigger.front_gap_m",
            t.front_gap_m,
            t.front_gap_m >= 0.0,
            nonneg,
        )?;
        check(
            "lane_change.trigger.speed_deficit_mps",
            t.speed_deficit_mps,
            true,
            "finite",
        )?;
        check(
            "lane_change.trigger.desired_speed_mps",
            t.desired_speed_mps,
            t.desired_speed_mps >= 0.0,
            nonneg,
        )?;
        if let Some(r) = l.problem.invalid_reason() {
            return Err(ConfigError {
                key: "lane_change.problem".to_string(),
                value: r,
                allowed: "finite, bounds ordered, horizons and gaps >= 0".to_string(),
            });
        }
        Ok(())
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
        assert!(e.to_string().contains("> 0"));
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
    fn shipped_file_parses_and_errors_name_key_and_line() {
        let bad = DEFAULT_PARAM_FILE.replace("risk_threshold: 0.40 ", "risk_treshold: 0.40 ");
        assert_ne!(bad, DEFAULT_PARAM_FILE);
        let e = PlannerConfig::from_param_text(&bad, "x.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("risk_treshold") && e.contains("x.yaml"), "{e}");
        let g = DEFAULT_PARAM_FILE.replace(
            "strategy: risk            # risk | gap50",
            "strategy: gap85 #",
        );
        let c = PlannerConfig::from_param_text(&g, "g.yaml").unwrap();
        assert_eq!(c.merge.strategy, MergeStrategy::Gap85);
        let r = DEFAULT_PARAM_FILE.replace("risk_threshold: 0.40", "risk_threshold: 1.40");
        let e = PlannerConfig::from_param_text(&r, "r.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("lane_change.risk_threshold") && e.contains("r.yaml"),
            "{e}"
        );
    }
}
