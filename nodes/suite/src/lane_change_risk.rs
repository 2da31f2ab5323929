//! The lane-change risk of the `risk_assessment` node (`/risk/lane_change`,
//! `riskmerge_msgs/LaneChangeRisk`), computed from the perception message alone.
//!
//! **\[choice\] Which stage is evaluated.** The message reports the stage the lane change
//! is in (gap selection 1a/1b, maneuvering 2) and the decision it implies, so the risk node
//! must know where the maneuver stands. It runs the planner library's own lane-change stage
//! (`riskmerge_planner::stage::PlannerStage`, the code the planner node runs) on every
//! `Surroundings` it receives: its optimisation cycles, stage 1a/1b/2 minimisations
//! (`select_gap`, `maneuver`), TTC rule and stage transitions are the planner's, on the same
//! inputs (the lane-change FSM reads no merge risk). In lockstep both nodes see every stamp,
//! so the message of a cycle carries exactly the numbers the planner acts on in that cycle;
//! the planner keeps its own computation and does not read this topic (its decisions do not
//! depend on a message that could be late). In the merge scenario nothing is published.

use riskmerge_msgs::riskmerge_msgs::msg::{LaneChangeRisk, Surroundings};
use riskmerge_planner::PlannerConfig;
use riskmerge_planner::config::{ConfigError, Scenario};
use riskmerge_planner::stage::{PlannerStage, StageConfig};

/// The lane-change risk stage of the risk node.
#[derive(Debug, Clone)]
pub struct LaneChangeRiskStage {
    stage: PlannerStage,
}

impl LaneChangeRiskStage {
    /// The stage for planner configuration `cfg` (as the planner node builds it);
    /// `None` unless `cfg` runs the lane-change scenario.
    pub fn new(cfg: PlannerConfig, stage: StageConfig) -> Result<Option<Self>, ConfigError> {
        if cfg.scenario != Scenario::LaneChange {
            return Ok(None);
        }
        Ok(Some(LaneChangeRiskStage {
            stage: PlannerStage::new(cfg, stage)?,
        }))
    }

    /// One cycle on `s` (stamped with its own header): the risk message when this cycle
    /// evaluated a lane-change stage.
    pub fn step(&mut self, s: &Surroundings) -> Option<LaneChangeRisk> {
        self.stage
            .step(Some(s), None, &s.header.stamp)
            .lane_change_risk
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_msgs::builtin_interfaces::msg::Time;
    use riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle;

    fn cfg(scenario: Scenario) -> PlannerConfig {
        PlannerConfig {
            scenario,
            ..PlannerConfig::default()
        }
    }

    /// The AV in lane 1 at 25 m/s behind a 15 m/s vehicle 30 m ahead; the target lane 2
    /// has a lead 80 m ahead and a lag 60 m behind, both at 25 m/s.
    fn scene(k: u32) -> Surroundings {
        let v = |gap_m: f64, speed_mps: f64| PerceivedVehicle {
            present: true,
            gap_m,
            speed_mps,
            length_m: 5.0,
            ..PerceivedVehicle::default()
        };
        let mut s = Surroundings {
            lane_index: 1,
            ego_speed_mps: 25.0,
            front: v(30.0, 15.0),
            lead: v(80.0, 25.0),
            lag: v(60.0, 25.0),
            ..Surroundings::default()
        };
        // 20 ms steps from t = 100 s.
        let ns = 100_000_000_000u64 + u64::from(k) * 20_000_000;
        s.header.stamp = Time {
            sec: i32::try_from(ns / 1_000_000_000).expect("small"),
            nanosec: u32::try_from(ns % 1_000_000_000).expect("small"),
        };
        s
    }

    #[test]
    fn merge_scenario_has_no_lane_change_risk() {
        let r = LaneChangeRiskStage::new(cfg(Scenario::Merge), StageConfig::default());
        assert!(r.expect("valid").is_none());
    }

    #[test]
    fn a_free_target_lane_starts_the_maneuver_and_matches_the_planner() {
        let mut risk = LaneChangeRiskStage::new(cfg(Scenario::LaneChange), StageConfig::default())
            .expect("valid")
            .expect("lane change");
        let mut planner =
            PlannerStage::new(cfg(Scenario::LaneChange), StageConfig::default()).expect("valid");
        let mut first = None;
        for k in 0..100 {
            let s = scene(k);
            let r = risk.step(&s);
            // The planner node's cycle of the same stamp (with no merge risk, as it is
            // unused by the lane-change FSM) computes the same message.
            let p = planner.step(Some(&s), None, &s.header.stamp);
            assert_eq!(r, p.lane_change_risk, "step {k}");
            if first.is_none() {
                first = r;
            }
        }
        // Hand check of the first evaluation: 80 m to the lead and 60 m to the lag at equal
        // speeds means TTC = ∞ on both sides, and the t1 risk of a gap that large is below
        // 0.40, so the downstream gap is taken and the maneuver starts at once.
        let m = first.expect("a gap-selection cycle ran");
        assert_eq!(m.decision, LaneChangeRisk::DECISION_START_MANEUVER);
        assert_eq!(m.selected_gap, LaneChangeRisk::GAP_DOWNSTREAM);
        assert!(m.downstream.evaluated && m.downstream.acceptable);
        assert!(!m.ttc_lead_finite && !m.ttc_lag_finite);
        assert!(m.t1_risk <= m.threshold);
    }
}
