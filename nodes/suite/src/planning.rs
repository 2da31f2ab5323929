//! The planner configuration of a run, as the planner node builds it (and the risk node,
//! which evaluates the lane-change stages with the same configuration).

use riskmerge_control::ControllerConfig;
use riskmerge_params::RosArgs;
use riskmerge_planner::PlannerConfig;
use riskmerge_planner::stage::StageConfig;
use riskmerge_run::RunSpec;
use riskmerge_run::run::planner_config;
use riskmerge_sim_bridge::{EgoMission, ScenarioConfig};

use crate::runtime::Fail;
use crate::suite_params::{SuiteParams, generated_defaults, load_embedded};

/// The simulator parameters the command line gives (`/sim_bridge` entries of the files,
/// `-p sim_bridge:...`), with the suite's scenario and condition.
pub fn scenario(ros_args: &RosArgs, suite: &SuiteParams) -> Result<ScenarioConfig, Fail> {
    let defaults = (
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE,
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE_NAME,
    );
    let mut sim = load_embedded::<ScenarioConfig>(ros_args, defaults)?;
    sim.kind = suite.scenario;
    sim.condition = suite.condition;
    Ok(sim)
}

/// The planner configuration of the run (`base` with the suite's scenario, strategy and
/// mission lanes, as `riskmerge_run::planner_config` sets them) and the stage
/// configuration (AV length from the controller parameters, label, seed).
pub fn planner_setup(
    ros_args: &RosArgs,
    suite: &SuiteParams,
    base: &PlannerConfig,
) -> Result<(PlannerConfig, StageConfig), Fail> {
    let sim = scenario(ros_args, suite)?;
    let controller_text = generated_defaults::<ControllerConfig>()?;
    let controller = load_embedded::<ControllerConfig>(
        ros_args,
        (&controller_text, "<ControllerConfig::default()>"),
    )?;
    let (start_lane, target_lane) = suite.mission_lanes(&sim);
    let mission = EgoMission {
        start_lane,
        target_lane,
        slow_vehicle: None,
    };
    let spec = RunSpec {
        kind: suite.scenario,
        condition: suite.condition,
        strategy: suite.strategy,
        seed: suite.seed,
    };
    let cfg = planner_config(&spec, base, &mission).map_err(|e| Fail(2, e.to_string()))?;
    let stage = StageConfig {
        ego_length_m: controller.vehicle.length,
        neighbour_length_m: riskmerge_run::ExperimentConfig::default().neighbour_length_m,
        scenario_label: suite.label(),
        seed: suite.seed,
    };
    Ok((cfg, stage))
}
