//! One run, in lockstep at the simulator's step (0.02 s):
//! sim → perception source → risk stage → planner stage → controller stage → sim.
//!
//! Every stage sees exactly the messages a node would receive; the command reaches the
//! simulator through `AckermannDriveStamped` (its `f32` fields), as over DDS.

use riskmerge_msgs::riskmerge_msgs::msg::ManeuverEvent;
use riskmerge_planner::config::{LaneChangeStrategy, MergeStrategy, Scenario};
use riskmerge_planner::stage::{PlannerStage, StageConfig};
use riskmerge_planner::{PlannerConfig, config::CriticalGaps};
use riskmerge_risk::stage::{RiskStage, sec_to_stamp};
use riskmerge_sim::{EgoCommand, EgoMission, ScenarioConfig, ScenarioKind, Sim, StepOutcome};

use crate::controller::ControllerStage;
use crate::error::ExperimentError;
use crate::metrics::{HARD_BRAKE_MPS2, change_pct, mean, min, share_below};
use crate::observe::{Observer, ObserverConfig};
use crate::result::{RunDetail, RunResult};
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
    s
}

/// The planner configuration of a run: scenario, strategy and the mission's lanes.
pub fn planner_config(
    spec: &RunSpec,
    base: &PlannerConfig,
    mission: &EgoMission,
) -> Result<PlannerConfig, ExperimentError> {
    let mut p = *base;
    let mismatch = || ExperimentError::StrategyMismatch {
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

/// Runs one specification to its end with the given critical gaps (merge gap strategies).
pub fn run_one(
    spec: &RunSpec,
    cfg: &ExperimentConfig,
    gaps: Option<CriticalGaps>,
) -> Result<RunResult, ExperimentError> {
    let scfg = scenario_config(spec, cfg);
    let mut sim = Sim::new(&scfg, spec.seed)?;
    let mut source: Box<dyn PerceptionSource> = match cfg.perception {
        PerceptionKind::GroundTruth => Box::new(GroundTruth),
        PerceptionKind::Sensors => Box::new(Sensors::new(&sim, spec.seed ^ SENSOR_NOISE_SEED)?),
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
    let mut controller = ControllerStage::new(&cfg.controller, scfg.road.lane_width)?;
    let (tau, dk) = match spec.kind {
        ScenarioKind::Merge => (cfg.risk.merge.tau, cfg.risk.metrics.merge_step),
        ScenarioKind::LaneChange => (cfg.risk.lane_change.tau, cfg.risk.metrics.lane_change_step),
    };
    let mut obs = Observer::new(ObserverConfig {
        tau,
        dk_steps: ((dk / scfg.dt).round() as u64).max(1),
        dt: scfg.dt,
        gipps: cfg.risk.metrics.gipps,
        target_lane: mission.target_lane,
        speed_zone_behind_m: cfg.speed_zone_behind_m,
        speed_zone_ahead_m: cfg.speed_zone_ahead_m,
        speed_window_s: cfg.speed_window_s,
    });
    let mut detail = RunDetail::new(*spec);
    let mut step: u64 = 0;
    loop {
        let now = sim.time();
        let stamp = sec_to_stamp(now);
        let s = source.surroundings(&sim, &stamp)?;
        // A non-finite perception value skips this risk message (the planner then sees
        // the previous one age, as over DDS); ground truth is always finite.
        let r = risk.step(&s).ok();
        let p = planner.step(Some(&s), r.as_ref(), &stamp);
        obs.events(step, now, &p.events);
        obs.sample(&sim, step);
        detail.note_events(&p.events);
        let cmd = controller.step(&s, &p.state, &stamp);
        detail.final_state = p.state.state;
        if obs
            .maneuver_end
            .is_some_and(|t| now >= t + cfg.post_maneuver_s - 1e-9)
        {
            detail.outcome = "finished".to_string();
            break;
        }
        let outcome = sim.step(&EgoCommand {
            accel: f64::from(cmd.drive.acceleration),
            steer: f64::from(cmd.drive.steering_angle),
        });
        step += 1;
        if outcome.is_terminal() {
            detail.record_terminal(&outcome);
            break;
        }
        if outcome == StepOutcome::InvalidCommand {
            detail.outcome = "invalid command".to_string();
            break;
        }
    }
    detail.outcome = format!("{} (planner state {})", detail.outcome, detail.final_state);
    detail.sim_time_s = sim.time() - sim.run_start_time();
    detail.steps = step;
    Ok(finish(spec, obs, detail))
}

fn finish(spec: &RunSpec, obs: Observer, mut detail: RunDetail) -> RunResult {
    let (before, after) = obs.speed_windows();
    let duration = match (obs.prepare, obs.maneuver_end) {
        (Some((_, a)), Some(b)) => Some(b - a),
        _ => None,
    };
    let result = RunResult {
        scenario: scenario_name(spec.kind).to_string(),
        condition: spec.condition.name().to_string(),
        strategy: spec.strategy.name().to_string(),
        seed: spec.seed,
        completed: obs.maneuver_end.is_some(),
        collisions: u32::from(detail.collision.is_some()),
        tet_s: obs.surrogate.tet,
        tit: obs.surrogate.tit,
        duration_s: duration,
        min_lead_gap_margin_m: min(&obs.margins),
        mean_lead_gap_margin_m: mean(&obs.margins),
        lag_hard_brake_share: share_below(&obs.lag_accels, HARD_BRAKE_MPS2),
        mean_lag_accel: mean(&obs.lag_accels),
        target_lane_speed_change_pct: change_pct(&before, &after),
        detail: RunDetail::default(),
    };
    detail.margins = obs.margins;
    detail.lag_accels = obs.lag_accels;
    RunResult { detail, ..result }
}

impl RunDetail {
    fn note_events(&mut self, events: &[ManeuverEvent]) {
        self.events += events.len() as u32;
    }

    fn record_terminal(&mut self, o: &StepOutcome) {
        self.outcome = match o {
            StepOutcome::Collision(c) => {
                self.collision = Some(*c);
                format!(
                    "collision of vehicles {} and {} at t = {:.2} s",
                    c.a, c.b, c.time
                )
            }
            StepOutcome::EgoOffRoad { time, reason } => {
                self.off_road = true;
                format!("AV off road ({reason:?}) at t = {time:.2} s")
            }
            StepOutcome::EgoFinished { time } => {
                format!("AV reached the road end at t = {time:.2} s")
            }
            StepOutcome::TimeLimit { time } => format!("time limit at t = {time:.2} s"),
            StepOutcome::Running | StepOutcome::InvalidCommand => "running".to_string(),
        };
    }
}
