//! One run, in lockstep at the simulator's step (0.02 s):
//! sim → perception source → risk stage → planner stage → controller stage → sim, on the
//! traffic backend of [`ExperimentConfig::backend`] (built-in or SUMO).
//!
//! Every stage sees exactly the messages a node would receive; the command reaches the
//! simulator through `AckermannDriveStamped` (its `f32` fields), as over DDS.

use riskmerge_msgs::time::from_sec;
use riskmerge_planner::config::{LaneChangeStrategy, MergeStrategy, Scenario};
use riskmerge_planner::stage::{PlannerStage, StageConfig};
use riskmerge_planner::{PlannerConfig, config::CriticalGaps};
use riskmerge_risk_assessment::stage::RiskStage;
use riskmerge_sim_bridge::{
    EgoCommand, EgoMission, ScenarioConfig, ScenarioKind, StepOutcome, open_backend,
};

use crate::controller::ControllerStage;
use crate::error::RunError;
use crate::monitor::RunMonitor;
use crate::perturb::Perturbation;
use crate::result::RunResult;
use crate::source::{GroundTruth, PerceptionSource, Sensors};

/// Sensor-noise seed of a run: its traffic seed XOR this constant **[choice]**.
pub const SENSOR_NOISE_SEED: u64 = 0x5e45_0000;
use crate::spec::{ExperimentConfig, PerceptionKind, RunSpec, Strategy, scenario_name};

/// The simulator configuration of a run.
pub fn scenario_config(spec: &RunSpec, cfg: &ExperimentConfig) -> ScenarioConfig {
    let mut s = ScenarioConfig::new(spec.kind, spec.condition);
    if let Some(w) = cfg.warm_up_s {
        s.warm_up_s = w;
    }
    if let Some(m) = cfg.max_run_s {
        s.max_run_s = m;
    }
    s.backend = cfg.backend;
    s.sumo = cfg.sumo.clone();
    s
}

/// The planner configuration of a run: scenario, strategy and the mission's lanes.
pub fn planner_config(
    spec: &RunSpec,
    base: &PlannerConfig,
    mission: &EgoMission,
) -> Result<PlannerConfig, RunError> {
    let mut p = *base;
    let mismatch = || RunError::StrategyMismatch {
        strategy: spec.strategy.name(),
        scenario: scenario_name(spec.kind),
    };
    match spec.kind {
        ScenarioKind::Merge => {
            p.scenario = Scenario::Merge;
            p.merge.merge_lane = u32::from(mission.start_lane);
            p.merge.target_lane = u32::from(mission.target_lane);
            p.merge.strategy = match spec.strategy {
                Strategy::Risk => MergeStrategy::Risk,
                Strategy::Gap50 => MergeStrategy::Gap50,
                Strategy::Gap85 => MergeStrategy::Gap85,
                Strategy::Ttc => return Err(mismatch()),
            };
        }
        ScenarioKind::LaneChange => {
            p.scenario = Scenario::LaneChange;
            p.lane_change.origin_lane = u32::from(mission.start_lane);
            p.lane_change.target_lane = u32::from(mission.target_lane);
            p.lane_change.strategy = match spec.strategy {
                Strategy::Risk => LaneChangeStrategy::Risk,
                Strategy::Ttc => LaneChangeStrategy::Ttc,
                _ => return Err(mismatch()),
            };
        }
    }
    Ok(p)
}

/// Runs one specification to its end with the given critical gaps (merge gap strategies),
/// on the backend `cfg.backend` (opened in the calling thread, which must be the one that
/// steps it: a SUMO child dies with the thread that started it).
pub fn run_one(
    spec: &RunSpec,
    cfg: &ExperimentConfig,
    gaps: Option<CriticalGaps>,
) -> Result<RunResult, RunError> {
    run_perturbed(spec, cfg, gaps, None)
}

/// [`run_one`] with the scenario and sensors changed by `perturbation` (`None`: exactly
/// `run_one`). The result's detail also counts the planner's fail-safe cycles and keeps
/// the terminal simulator outcome.
pub fn run_perturbed(
    spec: &RunSpec,
    cfg: &ExperimentConfig,
    gaps: Option<CriticalGaps>,
    perturbation: Option<&Perturbation>,
) -> Result<RunResult, RunError> {
    let mut scfg = scenario_config(spec, cfg);
    if let Some(p) = perturbation {
        p.apply_scenario(&mut scfg);
    }
    let mut sim = open_backend(scfg.backend, &scfg, &scfg.kind.map(), spec.seed, &scfg.sumo)?;
    let noise_seed = spec.seed ^ SENSOR_NOISE_SEED;
    let mut source: Box<dyn PerceptionSource> = match (cfg.perception, perturbation) {
        (PerceptionKind::GroundTruth, _) => Box::new(GroundTruth),
        (PerceptionKind::Sensors, None) => Box::new(Sensors::new(sim.as_ref(), noise_seed)?),
        (PerceptionKind::Sensors, Some(p)) => Box::new(Sensors::with_config(
            sim.as_ref(),
            &p.sensors(&riskmerge_sensors::SensorsConfig::default()),
            noise_seed,
        )?),
    };
    let mission = sim.mission();
    let pcfg = planner_config(spec, &cfg.planner, &mission)?;
    let stage_cfg = StageConfig {
        ego_length_m: cfg.controller.vehicle.length,
        neighbour_length_m: cfg.neighbour_length_m,
        scenario_label: spec.label(),
        seed: spec.seed,
    };
    let mut planner = PlannerStage::new(pcfg, stage_cfg)?;
    if let Some(g) = gaps {
        planner.set_critical_gaps(g);
    }
    let mut risk = RiskStage::new(cfg.risk.clone())?;
    let mut controller = ControllerStage::new(&cfg.controller, sim.road().lane_width)?;
    let mut monitor = RunMonitor::new(*spec, &cfg.monitor(), scfg.dt, &mission);
    let mut final_state: u8;
    let mut step: u64 = 0;
    let mut fail_safe_cycles: u64 = 0;
    let mut last_fail_safe: Option<f64> = None;
    // Start-up: the cycles before the first one without fail-safe (sensors not heard yet).
    let mut inputs_seen = false;
    let mut fail_safe_after_start: u64 = 0;
    let mut end: Option<StepOutcome> = None;
    loop {
        let now = sim.time();
        let stamp = from_sec(now);
        let s = source.surroundings(sim.as_ref(), &stamp)?;
        // A non-finite perception value skips this risk message (the planner then sees
        // the previous one age, as over DDS); ground truth is always finite.
        let r = risk.step(&s).ok();
        let p = planner.step(Some(&s), r.as_ref(), &stamp);
        if p.output.fail_safe.is_some() {
            fail_safe_cycles += 1;
            fail_safe_after_start += u64::from(inputs_seen);
            last_fail_safe = Some(now - sim.run_start_time());
        } else {
            inputs_seen = true;
        }
        monitor.events(step, now, &p.events);
        monitor.sample(sim.as_ref(), step);
        let cmd = controller.step(&s, &p.state, &stamp);
        final_state = p.state.state;
        if monitor.finished(now) {
            break;
        }
        let outcome = sim.step(&EgoCommand {
            accel: f64::from(cmd.drive.acceleration),
            steer: f64::from(cmd.drive.steering_angle),
        })?;
        step += 1;
        if outcome.is_terminal() || outcome == StepOutcome::InvalidCommand {
            monitor.terminal(&outcome);
            end = Some(outcome);
            break;
        }
    }
    let mut result = monitor.finish(sim.as_ref(), final_state, step);
    result.detail.fail_safe_cycles = fail_safe_cycles;
    result.detail.last_fail_safe_s = last_fail_safe;
    result.detail.fail_safe_after_start_cycles = fail_safe_after_start;
    result.detail.terminal = end;
    Ok(result)
}
