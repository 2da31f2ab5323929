//! Critical gaps of the merge gap strategies (`gap50`, `gap85`) in the DDS deployment.
//!
//! `riskmerge experiment` gives its gap-strategy runs the gaps of a calibration pass per
//! condition (`riskmerge_experiment::calibration::calibrate`: the simulator's human merges,
//! traffic only, seed `calibration_seed`, `calibration_s` simulated seconds after the
//! default warm-up). The planner node runs the **same** pass at start-up with the same
//! settings (the experiment defaults, on the backend the scenario parameters name), so a
//! DDS run and the in-process runner merge against the same critical gaps, and the gaps
//! depend on the condition only (not on the run's seed or warm-up). The risk strategy and
//! the lane change need no gaps: no pass runs.

use riskmerge_experiment::calibration::{Calibration, calibrate};
use riskmerge_experiment::{ExperimentConfig, ExperimentError, Strategy};
use riskmerge_sim_bridge::{ScenarioConfig, ScenarioKind};

use crate::run_params::RunParams as SuiteParams;

/// The experiment settings of the calibration pass: `riskmerge experiment`'s defaults on
/// the traffic backend of `sim`.
pub fn calibration_config(sim: &ScenarioConfig) -> ExperimentConfig {
    ExperimentConfig {
        backend: sim.backend,
        sumo: sim.sumo.clone(),
        ..ExperimentConfig::default()
    }
}

/// Whether the run of `suite` uses critical gaps.
pub fn needs_gaps(suite: &SuiteParams) -> bool {
    suite.scenario == ScenarioKind::Merge
        && matches!(suite.strategy, Strategy::Gap50 | Strategy::Gap85)
}

/// The calibration of the run of `suite` (`None` when its strategy uses no gaps).
pub fn calibration_for(
    suite: &SuiteParams,
    sim: &ScenarioConfig,
) -> Result<Option<Calibration>, ExperimentError> {
    if !needs_gaps(suite) {
        return Ok(None);
    }
    calibrate(suite.condition, &calibration_config(sim)).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_sim_bridge::Condition;

    #[test]
    fn only_merge_gap_strategies_calibrate() {
        let sim = ScenarioConfig::new(ScenarioKind::Merge, Condition::Congested);
        let mut s = SuiteParams::default();
        for (kind, strategy, needed) in [
            (ScenarioKind::Merge, Strategy::Risk, false),
            (ScenarioKind::Merge, Strategy::Gap50, true),
            (ScenarioKind::Merge, Strategy::Gap85, true),
            (ScenarioKind::LaneChange, Strategy::Risk, false),
            (ScenarioKind::LaneChange, Strategy::Ttc, false),
        ] {
            s.scenario = kind;
            s.strategy = strategy;
            assert_eq!(needs_gaps(&s), needed, "{kind:?} {strategy:?}");
        }
        s.scenario = ScenarioKind::LaneChange;
        assert!(calibration_for(&s, &sim).expect("no pass").is_none());
        let c = calibration_config(&sim);
        assert_eq!(
            c.calibration_seed,
            ExperimentConfig::default().calibration_seed
        );
        assert_eq!(c.warm_up_s, None);
    }
}
