//! The planner node's own parameters beside [`crate::PlannerConfig`] (same section,
//! `planner: ros__parameters:`): what the stage needs of the run and of the vehicles
//! ([`crate::stage::StageConfig`]). The DDS binary reads them; the in-process runner sets
//! the same values from its run.

use riskmerge_params::{Checker, NodeConfig, Range};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::stage::StageConfig;

/// Default length assumed for every perceived vehicle (m): the simulator's vehicles are
/// 5 m long, and no length is on the wire.
pub const DEFAULT_NEIGHBOUR_LENGTH_M: f64 = 5.0;

/// The run the planner's events belong to (`ManeuverEvent.scenario`, `.seed`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RunInfo {
    /// `ManeuverEvent.scenario`, e.g. `merge_congested` (empty by default).
    pub label: String,
    /// `ManeuverEvent.seed`: the traffic seed of the run.
    pub seed: u64,
}

/// The planner binary's own keys beside the stage's [`crate::PlannerConfig`]: the vehicles'
/// lengths, the run of the events and the lockstep wait for `/risk/merge`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerNodeParams {
    /// The AV's length (m); default the controller's vehicle length
    /// (`riskmerge_dynamics::bicycle::BicycleParams::default().length`).
    pub ego_length_m: f64,
    /// Length assumed for every perceived vehicle (m).
    pub neighbour_length_m: f64,
    /// The run.
    pub run: RunInfo,
    /// Lockstep: a cycle whose `/risk/merge` has not come this long (s, wall clock) after
    /// its `Surroundings` runs without it (the risk node rejected that input), as the
    /// in-process runner does; half of sim_bridge's default step timeout (10 s).
    pub risk_wait_s: f64,
}

impl Default for PlannerNodeParams {
    fn default() -> Self {
        PlannerNodeParams {
            ego_length_m: riskmerge_dynamics::bicycle::BicycleParams::default().length,
            neighbour_length_m: DEFAULT_NEIGHBOUR_LENGTH_M,
            run: RunInfo::default(),
            risk_wait_s: 5.0,
        }
    }
}

impl NodeConfig for PlannerNodeParams {
    const NODE_NAME: &'static str = "planner";

    fn validate(&self, c: &mut Checker) {
        c.range("ego_length_m", self.ego_length_m, Range::closed(1.0, 30.0));
        c.range(
            "neighbour_length_m",
            self.neighbour_length_m,
            Range::closed(1.0, 30.0),
        );
        c.range("risk_wait_s", self.risk_wait_s, Range::positive());
    }
}

impl PlannerNodeParams {
    /// The stage configuration these parameters give.
    pub fn stage_config(&self) -> StageConfig {
        StageConfig {
            ego_length_m: self.ego_length_m,
            neighbour_length_m: self.neighbour_length_m,
            scenario_label: self.run.label.clone(),
            seed: self.run.seed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_vehicles_of_the_simulator_and_the_controller() {
        let p = PlannerNodeParams::default();
        // The simulated AV and every simulated vehicle are 5 m long (METHOD §6).
        assert_eq!((p.ego_length_m, p.neighbour_length_m), (5.0, 5.0));
        let s = PlannerNodeParams {
            run: RunInfo {
                label: "merge_congested".into(),
                seed: 7,
            },
            ..p
        }
        .stage_config();
        assert_eq!(
            s,
            StageConfig {
                ego_length_m: 5.0,
                neighbour_length_m: 5.0,
                scenario_label: "merge_congested".into(),
                seed: 7
            }
        );
    }
}
