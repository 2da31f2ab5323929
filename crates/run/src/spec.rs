//! What to run: scenarios, strategies, run specifications and the experiment settings.

use riskmerge_control::ControllerConfig;
use riskmerge_planner::PlannerConfig;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_sim_bridge::sumo::SumoConfig;
use riskmerge_sim_bridge::{BackendKind, Condition, ScenarioKind};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A decision strategy of either scenario (4.1.2, 4.2.2).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Risk-based (merge: posteriors < 0.5; lane change: two-stage risk minimisation).
    Risk,
    /// Merge baseline: 50th-percentile critical gaps.
    Gap50,
    /// Merge baseline: 85th-percentile critical gaps.
    Gap85,
    /// Lane-change baseline: TTC to lead and lag > 3 s.
    Ttc,
}

impl Strategy {
    /// The name used on the command line, in the messages and in the summary.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Risk => "risk",
            Strategy::Gap50 => "gap50",
            Strategy::Gap85 => "gap85",
            Strategy::Ttc => "ttc",
        }
    }

    /// The strategies of a scenario, in report order.
    pub fn of(kind: ScenarioKind) -> &'static [Strategy] {
        match kind {
            ScenarioKind::Merge => &[Strategy::Risk, Strategy::Gap50, Strategy::Gap85],
            ScenarioKind::LaneChange => &[Strategy::Risk, Strategy::Ttc],
        }
    }

    /// Whether the strategy belongs to the scenario.
    pub fn fits(self, kind: ScenarioKind) -> bool {
        Strategy::of(kind).contains(&self)
    }
}

/// The scenario's name in the summary (`merge`, `lane-change`).
pub fn scenario_name(kind: ScenarioKind) -> &'static str {
    match kind {
        ScenarioKind::Merge => "merge",
        ScenarioKind::LaneChange => "lane-change",
    }
}

/// Report order of a scenario.
pub fn scenario_rank(kind: ScenarioKind) -> u8 {
    match kind {
        ScenarioKind::Merge => 0,
        ScenarioKind::LaneChange => 1,
    }
}

/// Report order of a condition.
pub fn condition_rank(c: Condition) -> u8 {
    match c {
        Condition::Uncongested => 0,
        Condition::NearCongested => 1,
        Condition::Congested => 2,
    }
}

/// Where the risk and planner stages get their `Surroundings` from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum PerceptionKind {
    /// Built exactly from the simulator's ground truth ([`crate::source::GroundTruth`]).
    GroundTruth,
    /// Simulated sensors (`riskmerge_sensors`) + the perception stage ([`crate::source::Sensors`]).
    Sensors,
}

/// One run: scenario, condition, strategy, traffic seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Merge or lane change.
    pub kind: ScenarioKind,
    /// Traffic condition (the lane change always runs its near-congested demand).
    pub condition: Condition,
    /// Decision strategy.
    pub strategy: Strategy,
    /// Traffic seed.
    pub seed: u64,
}

impl RunSpec {
    /// The order runs are reported in: scenario, condition, strategy, seed.
    pub fn sort_key(&self) -> (u8, u8, Strategy, u64) {
        (
            scenario_rank(self.kind),
            condition_rank(self.condition),
            self.strategy,
            self.seed,
        )
    }

    /// `ManeuverEvent.scenario` label, e.g. `merge_near-congested`.
    pub fn label(&self) -> String {
        format!("{}_{}", scenario_name(self.kind), self.condition.name())
    }
}

/// Every setting of an experiment beyond the run specifications. The node configurations
/// are the shipped defaults unless changed.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentConfig {
    /// Risk node configuration.
    pub risk: RiskConfig,
    /// Planner node configuration (scenario, strategy and lanes are set per run).
    pub planner: PlannerConfig,
    /// Controller configuration (IDM + MPC).
    pub controller: ControllerConfig,
    /// Perception source.
    pub perception: PerceptionKind,
    /// Traffic simulator of every run and calibration pass.
    pub backend: BackendKind,
    /// How to run SUMO (backend `sumo`).
    pub sumo: SumoConfig,
    /// Traffic-only warm-up before the AV appears (s); `None` = the simulator's default.
    pub warm_up_s: Option<f64>,
    /// Run length limit after the AV appears (s); `None` = the simulator's default.
    pub max_run_s: Option<f64>,
    /// The run's end rule and speed windows ([`Evaluation`]).
    pub evaluation: Evaluation,
    /// Length assumed for perceived vehicles (not on the wire) (m); default the planner
    /// node's `neighbour_length_m`.
    pub neighbour_length_m: f64,
    /// Critical gaps: simulated time of human merges recorded per condition (s).
    pub calibration_s: f64,
    /// Critical gaps: traffic seed of the calibration pass.
    pub calibration_seed: u64,
    /// Sensor-noise seed of every run (perception `sensors`); `None`: each run's traffic seed
    /// XOR [`crate::run::SENSOR_NOISE_SEED`], so that seeds differ across runs. The node
    /// suite's sim_bridge takes its own (`sensor_seed`); `riskmerge run --sensor-seed` gives
    /// the same one to compare.
    pub sensor_seed: Option<u64>,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig {
            risk: RiskConfig::default(),
            planner: PlannerConfig::default(),
            controller: ControllerConfig::default(),
            perception: PerceptionKind::GroundTruth,
            backend: BackendKind::Builtin,
            sumo: SumoConfig::default(),
            warm_up_s: None,
            max_run_s: None,
            evaluation: Evaluation::default(),
            neighbour_length_m: riskmerge_planner::node_params::PlannerNodeParams::default()
                .neighbour_length_m,
            calibration_s: 900.0,
            calibration_seed: 20_210_000,
            sensor_seed: None,
        }
    }
}

/// How a run is evaluated beyond the risk models' settings: when it ends after the maneuver
/// and which target-lane vehicles its speed change counts (METHOD §9, **\[choice\]**).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Evaluation {
    /// The run goes on this long after the maneuver ended (the "after" speed window) (s).
    pub post_maneuver_s: f64,
    /// Length of the "before" and "after" windows of the target-lane speed (s).
    pub speed_window_s: f64,
    /// Target-lane vehicles counted for the speed: this far upstream of the AV (m) ...
    pub speed_zone_behind_m: f64,
    /// ... to this far downstream (m).
    pub speed_zone_ahead_m: f64,
}

impl Default for Evaluation {
    fn default() -> Self {
        Evaluation {
            post_maneuver_s: 5.0,
            speed_window_s: 5.0,
            speed_zone_behind_m: 200.0,
            speed_zone_ahead_m: 100.0,
        }
    }
}

impl ExperimentConfig {
    /// What the [`crate::monitor::RunMonitor`] of a run with these settings measures with:
    /// τ and Δk of the risk configuration, its Gipps parameters and [`Self::evaluation`].
    pub fn monitor(&self) -> crate::monitor::MonitorConfig {
        crate::monitor::MonitorConfig::new(&self.risk, &self.evaluation)
    }
}
