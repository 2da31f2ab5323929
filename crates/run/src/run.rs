//! One run, in lockstep at the simulator's step (0.02 s):
//! sim → perception source → risk stage → planner stage → controller stage → sim, on the
//! traffic backend of [`ExperimentConfig::backend`] (built-in or SUMO).
//!
//! Every stage sees exactly the messages a node would receive, through the same entry
//! points the DDS nodes call ([`Stack::step`]: `RiskStage::step`, `PlannerStage::step`,
//! `ControllerStage::step`, each with its own plausibility check and fail-safe policy);
//! the command reaches the simulator through `AckermannDriveStamped` (its `f32` fields),
//! as over DDS.

use riskmerge_control::stage::{ControlStep, ControllerStage};
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, Surroundings};
use riskmerge_msgs::time::from_sec;
use riskmerge_planner::config::{LaneChangeStrategy, MergeStrategy, Scenario};
use riskmerge_planner::stage::{PlannerStage, StageConfig, StageOutput};
use riskmerge_planner::{PlannerConfig, config::CriticalGaps};
use riskmerge_risk_assessment::RiskError;
use riskmerge_risk_assessment::stage::RiskStage;
use riskmerge_sim_bridge::{
    EgoCommand, EgoMission, ScenarioConfig, ScenarioKind, StepOutcome, TrafficBackend, open_backend,
};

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

/// The AV stack of one run: the risk, planner and controller stages, set up from the run
/// specification and the node configurations, chained as the DDS nodes chain them.
#[derive(Debug)]
pub struct Stack {
    risk: RiskStage,
    planner: PlannerStage,
    controller: ControllerStage,
}

/// One cycle of a [`Stack`].
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// `/risk/merge`: `None` when the risk stage rejected the input (the planner then sees
    /// no risk for this cycle, as over DDS).
    pub risk: Option<MergeRisk>,
    /// The planner stage's output (`/planner/state`, `/planner/events`,
    /// `/risk/lane_change`).
    pub planner: StageOutput,
    /// `/control/command`.
    pub command: AckermannDriveStamped,
}

/// [`Cycle`] with every stage's verdict, for tests of the fail-safe policies.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleDetail {
    /// The risk stage's result.
    pub risk: Result<MergeRisk, RiskError>,
    /// The planner stage's output.
    pub planner: StageOutput,
    /// The controller stage's result.
    pub control: ControlStep,
}

impl Stack {
    /// The stack of `spec` on `sim` with `cfg`'s node configurations; `gaps` are the
    /// critical gaps of a gap strategy.
    pub fn new(
        spec: &RunSpec,
        cfg: &ExperimentConfig,
        sim: &dyn TrafficBackend,
        gaps: Option<CriticalGaps>,
    ) -> Result<Self, RunError> {
        let pcfg = planner_config(spec, &cfg.planner, &sim.mission())?;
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
        Ok(Stack {
            risk: RiskStage::new(cfg.risk.clone())?,
            planner,
            controller: ControllerStage::new(&cfg.controller, &sim.road().map)?,
        })
    }

    /// A stack of ready stages (tests feeding hand-made messages).
    pub fn from_stages(
        risk: RiskStage,
        planner: PlannerStage,
        controller: ControllerStage,
    ) -> Self {
        Stack {
            risk,
            planner,
            controller,
        }
    }

    /// One cycle on surroundings `s` at `stamp` (the simulator's clock, which is every
    /// node's clock in lockstep).
    pub fn step(&mut self, s: &Surroundings, stamp: &Time) -> Cycle {
        let d = self.step_detail(s, stamp);
        Cycle {
            risk: d.risk.ok(),
            planner: d.planner,
            command: d.control.command,
        }
    }

    /// [`Stack::step`] with every stage's verdict.
    pub fn step_detail(&mut self, s: &Surroundings, stamp: &Time) -> CycleDetail {
        let risk = self.risk.step(s);
        let planner = self.planner.step(Some(s), risk.as_ref().ok(), stamp);
        let control = self.controller.step(s, Some(&planner.state), stamp);
        CycleDetail {
            risk,
            planner,
            control,
        }
    }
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
    let noise_seed = cfg.sensor_seed.unwrap_or(spec.seed ^ SENSOR_NOISE_SEED);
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
    let mut stack = Stack::new(spec, cfg, sim.as_ref(), gaps)?;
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
        // An implausible or non-finite perception value skips this risk message (the
        // planner then runs without it, as over DDS); ground truth is always plausible.
        let Cycle {
            planner: p,
            command: cmd,
            ..
        } = stack.step(&s, &stamp);
        if p.output.fail_safe.is_some() {
            fail_safe_cycles += 1;
            fail_safe_after_start += u64::from(inputs_seen);
            last_fail_safe = Some(now - sim.run_start_time());
        } else {
            inputs_seen = true;
        }
        monitor.events(step, now, &p.events);
        monitor.sample(sim.as_ref(), step);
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
