//! Typed scenario configuration. Every default lives in the [`Default`] impls of this file
//! (and nowhere else); `config/sim_bridge.param.yaml` mirrors them.

use riskmerge_dynamics::bicycle::BicycleParams;
use riskmerge_dynamics::idm::IdmParams;
use riskmerge_map::MapConfig;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::sumo::config::SumoConfig;

/// Which scenario to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ScenarioKind {
    /// Three freeway lanes, an on-ramp feeding a 125 m merge lane; the AV starts on the ramp.
    Merge,
    /// 2 km, three lanes; the AV starts behind a slower vehicle and targets the leftmost lane.
    LaneChange,
}

impl ScenarioKind {
    /// The shipped map of this scenario (`config/map/merge.param.yaml`,
    /// `config/map/lane_change.param.yaml`).
    pub fn map(self) -> MapConfig {
        match self {
            ScenarioKind::Merge => MapConfig::merge(),
            ScenarioKind::LaneChange => MapConfig::lane_change(),
        }
    }
}

/// Which traffic simulator runs the scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BackendKind {
    /// The built-in simulator (default).
    #[default]
    Builtin,
    /// Eclipse SUMO over TraCI.
    Sumo,
}

impl BackendKind {
    /// Parse `builtin` / `sumo` (the `backend` parameter, `--backend`).
    pub fn parse(s: &str) -> Option<BackendKind> {
        match s {
            "builtin" | "built-in" => Some(BackendKind::Builtin),
            "sumo" => Some(BackendKind::Sumo),
            _ => None,
        }
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            BackendKind::Builtin => "builtin",
            BackendKind::Sumo => "sumo",
        }
    }
}

/// Traffic condition, which sets the freeway demand per lane (METHOD.md §10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// LOS B.
    Uncongested,
    /// LOS E.
    NearCongested,
    /// LOS F.
    Congested,
}

impl Condition {
    /// All conditions, in the order the experiments report them.
    pub const ALL: [Condition; 3] = [
        Condition::Uncongested,
        Condition::NearCongested,
        Condition::Congested,
    ];

    /// The kebab-case name used in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Uncongested => "uncongested",
            Condition::NearCongested => "near-congested",
            Condition::Congested => "congested",
        }
    }
}

/// Freeway demand per lane (veh/h/lane, passenger cars) of METHOD.md §10. The lane-change
/// experiment is run at its near-congested demand only, whatever the condition says.
pub fn demand_veh_h_per_lane(kind: ScenarioKind, condition: Condition) -> f64 {
    match (kind, condition) {
        (ScenarioKind::Merge, Condition::Uncongested) => 1200.0,
        (ScenarioKind::Merge, Condition::NearCongested) => 2300.0,
        (ScenarioKind::Merge, Condition::Congested) => 2533.0,
        (ScenarioKind::LaneChange, _) => 2399.0,
    }
}

/// A per-driver parameter drawn from a normal distribution, clamped to `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (0 = every driver gets the mean).
    pub sd: f64,
    /// Lower clamp.
    pub min: f64,
    /// Upper clamp.
    pub max: f64,
}

impl Spread {
    const fn new(mean: f64, sd: f64, min: f64, max: f64) -> Spread {
        Spread { mean, sd, min, max }
    }
}

/// The whole scenario. The run's seed is passed to [`crate::Sim::new`] separately.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioConfig {
    /// Merge or lane change.
    pub kind: ScenarioKind,
    /// Traffic condition (sets the demand unless overridden).
    pub condition: Condition,
    /// Freeway demand per lane (veh/h/lane); absent = the condition's value.
    pub demand_veh_h_per_lane: Option<f64>,
    /// On-ramp demand (veh/h), merge scenario only.
    pub ramp_demand_veh_h: f64,
    /// Share of freeway drivers who yield to a merging vehicle (0..=1).
    pub yielding_share: f64,
    /// Traffic-only simulated time before the AV is inserted (s).
    pub warm_up_s: f64,
    /// Run length limit after the AV is inserted (s).
    pub max_run_s: f64,
    /// Integration step of every vehicle, the AV included (s).
    pub dt: f64,
    /// Human lane-change / merge decisions are taken every this many seconds (a multiple of dt).
    pub decision_interval_s: f64,
    /// Insert the AV after the warm-up (false: traffic-only runs, e.g. flow checks).
    pub insert_ego: bool,
    /// Traffic detectors along the road.
    pub road: RoadConfig,
    /// Human driver parameter distributions.
    pub drivers: DriverConfig,
    /// Upstream boundary.
    pub inflow: InflowConfig,
    /// Cooperative behaviour of yielding drivers.
    pub yielding: YieldConfig,
    /// The AV.
    pub ego: EgoConfig,
    /// Which traffic simulator runs the scenario (`builtin` or `sumo`; see
    /// [`crate::open_backend`]).
    pub backend: BackendKind,
    /// How to run SUMO when `backend` is `sumo`.
    pub sumo: SumoConfig,
}

impl Default for ScenarioConfig {
    fn default() -> Self {
        ScenarioConfig {
            kind: ScenarioKind::Merge,
            condition: Condition::NearCongested,
            demand_veh_h_per_lane: None,
            ramp_demand_veh_h: 300.0,
            yielding_share: 0.5,
            warm_up_s: 120.0,
            max_run_s: 120.0,
            dt: 0.02,
            decision_interval_s: 0.2,
            insert_ego: true,
            road: RoadConfig::default(),
            drivers: DriverConfig::default(),
            inflow: InflowConfig::default(),
            yielding: YieldConfig::default(),
            ego: EgoConfig::default(),
            backend: BackendKind::Builtin,
            sumo: SumoConfig::default(),
        }
    }
}

impl ScenarioConfig {
    /// The default configuration of `kind` in `condition`.
    pub fn new(kind: ScenarioKind, condition: Condition) -> ScenarioConfig {
        ScenarioConfig {
            kind,
            condition,
            ..ScenarioConfig::default()
        }
    }

    /// The freeway demand per lane in effect (veh/h/lane).
    pub fn demand_per_lane(&self) -> f64 {
        self.demand_veh_h_per_lane
            .unwrap_or_else(|| demand_veh_h_per_lane(self.kind, self.condition))
    }
}

/// The traffic detectors of both scenarios (only the one matching `kind` is used). The road
/// itself (lanes, widths, merge lane, length, speed limit) is the map
/// (`riskmerge_map::MapConfig`, parameters `map.*`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RoadConfig {
    /// Merge scenario.
    pub merge: MergeRoadConfig,
    /// Lane-change scenario.
    pub lane_change: LaneChangeRoadConfig,
}

/// Merge scenario detectors (x along the freeway from its upstream end).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct MergeRoadConfig {
    /// Detector positions (m).
    pub detectors_x: Vec<f64>,
}

impl Default for MergeRoadConfig {
    fn default() -> Self {
        MergeRoadConfig {
            detectors_x: vec![400.0, 1000.0],
        }
    }
}

/// Lane-change scenario detectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct LaneChangeRoadConfig {
    /// Detector positions (m).
    pub detectors_x: Vec<f64>,
}

impl Default for LaneChangeRoadConfig {
    fn default() -> Self {
        LaneChangeRoadConfig {
            detectors_x: vec![300.0, 1500.0],
        }
    }
}

/// Distributions of the human drivers' parameters (each drawn per driver).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DriverConfig {
    /// Desired speed as a multiple of the speed limit.
    pub v0_factor: Spread,
    /// IDM time headway T (s).
    pub time_headway: Spread,
    /// IDM minimum gap s0 (m).
    pub s0: Spread,
    /// IDM maximum acceleration a (m/s²).
    pub a_max: Spread,
    /// IDM comfortable deceleration b (m/s²).
    pub b_comf: Spread,
    /// IDM exponent δ (same for everyone).
    pub delta: f64,
    /// Physical braking limit of every human vehicle (m/s², positive).
    pub b_max: f64,
    /// Vehicle length (m).
    pub length: Spread,
    /// Vehicle width (m).
    pub width: Spread,
    /// MOBIL politeness factor p.
    pub politeness: Spread,
    /// MOBIL switching threshold Δa_th (m/s²).
    pub lane_change_threshold: f64,
    /// MOBIL safe deceleration b_safe imposed on the new follower (m/s², positive).
    pub b_safe: f64,
    /// MOBIL keep-right bias a_bias (m/s²; 0 = symmetric).
    pub keep_right_bias: f64,
    /// Humans start discretionary (MOBIL) lane changes only at or above this speed (m/s).
    pub min_lane_change_speed: f64,
    /// Minimum time between two lane changes of one driver (s).
    pub lane_change_cooldown_s: f64,
    /// Duration of the lateral motion of a lane change (s).
    pub lane_change_duration_s: Spread,
    /// Largest heading of a human lane change (rad): at low speed the lateral motion slows
    /// so that the heading stays below it.
    pub max_lane_change_heading: f64,
    /// Minimum lateral overlap with a lane for a vehicle to count as "in" it (m).
    pub lane_overlap_min: f64,
    /// Critical lead gap of a merging driver: `critical_gap_min + t·v_own` (t in s).
    pub critical_lead_time: Spread,
    /// Critical lag gap of a merging driver: `critical_gap_min + t·v_lag` (t in s).
    pub critical_lag_time: Spread,
    /// Safe deceleration a merging driver may impose on the lag vehicle, and accept for
    /// itself behind the lead (m/s², positive).
    pub merge_b_safe: f64,
    /// Impatience of a ramp driver: over this time after entering the merge zone, the
    /// critical gap times shrink linearly to 0 and the accepted deceleration of the lag
    /// vehicle (and its own) grows linearly from `merge_b_safe` to `b_max` (s).
    pub merge_patience_s: f64,
    /// Constant part of the critical gaps (m).
    pub critical_gap_min: f64,
    /// Near the merge-lane end, a ramp driver brakes once stopping needs this deceleration (m/s²).
    pub lane_end_brake_decel: f64,
}

impl Default for DriverConfig {
    fn default() -> Self {
        DriverConfig {
            v0_factor: Spread::new(1.05, 0.05, 0.9, 1.2),
            time_headway: Spread::new(0.7, 0.1, 0.5, 1.0),
            s0: Spread::new(2.0, 0.3, 1.5, 3.0),
            a_max: Spread::new(1.5, 0.25, 0.8, 2.5),
            b_comf: Spread::new(2.0, 0.3, 1.2, 3.0),
            delta: 4.0,
            b_max: 9.0,
            length: Spread::new(4.75, 0.15, 4.5, 5.0),
            width: Spread::new(1.85, 0.07, 1.7, 2.0),
            politeness: Spread::new(0.5, 0.15, 0.0, 1.0),
            lane_change_threshold: 0.3,
            b_safe: 2.0,
            keep_right_bias: 0.0,
            min_lane_change_speed: 5.0,
            lane_change_cooldown_s: 4.0,
            lane_change_duration_s: Spread::new(3.5, 0.5, 2.5, 5.0),
            max_lane_change_heading: 0.3,
            lane_overlap_min: 0.1,
            critical_lead_time: Spread::new(0.3, 0.15, 0.05, 0.8),
            critical_lag_time: Spread::new(0.5, 0.2, 0.1, 1.2),
            merge_b_safe: 3.5,
            merge_patience_s: 15.0,
            critical_gap_min: 1.0,
            lane_end_brake_decel: 4.5,
        }
    }
}

/// Vehicle generation at the upstream boundary (freeway lanes and ramp).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct InflowConfig {
    /// Minimum of the shifted-exponential arrival headway (s).
    pub min_headway_s: f64,
    /// A queued vehicle is inserted once its IDM acceleration at entry would be ≥ −this (m/s²).
    pub insertion_max_decel: f64,
    /// Leaders farther than this from the entry point are ignored at insertion (m).
    pub insertion_lookahead: f64,
    /// Speed at which ramp vehicles enter (m/s), capped by their desired speed.
    pub ramp_entry_speed: f64,
}

impl Default for InflowConfig {
    fn default() -> Self {
        InflowConfig {
            min_headway_s: 0.6,
            insertion_max_decel: 1.5,
            insertion_lookahead: 200.0,
            ramp_entry_speed: 25.0,
        }
    }
}

/// What a yielding driver does: in lane 1 for a vehicle in the merge lane ahead of it, and
/// in any lane for the AV moving towards its lane from an adjacent one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct YieldConfig {
    /// Hardest deceleration a yielding driver accepts to open a gap (m/s², positive).
    pub max_decel: f64,
    /// A merge-lane vehicle is yielded to if its centre is at most this far ahead (m).
    pub window_ahead: f64,
    /// Extra MOBIL incentive to move from lane 1 to lane 2 when such a vehicle is near (m/s²).
    pub move_left_bias: f64,
    /// Yielding starts this far upstream of the merge-lane start (m).
    pub lookback_before_zone: f64,
    /// A yielding driver also gives way to the AV in an adjacent lane once the AV's centre
    /// is this far off its lane centre towards the driver's lane (its visible intent; m).
    pub signal_offset: f64,
}

impl Default for YieldConfig {
    fn default() -> Self {
        YieldConfig {
            max_decel: 2.5,
            window_ahead: 60.0,
            move_left_bias: 0.5,
            lookback_before_zone: 30.0,
            signal_offset: 0.3,
        }
    }
}

/// The AV: geometry, where it starts, and how humans predict it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct EgoConfig {
    /// Kinematic bicycle geometry (METHOD.md §6).
    pub bicycle: BicycleParams,
    /// IDM the humans' MOBIL uses to predict the AV's reaction (METHOD.md §5 values).
    pub idm: IdmParams,
    /// Merge: AV start, centre x (m), on the ramp.
    pub merge_start_x: f64,
    /// Merge: AV initial speed (m/s).
    pub merge_initial_speed: f64,
    /// Lane change: AV start, centre x (m).
    pub lane_change_start_x: f64,
    /// Lane change: the AV's lane (the target is the leftmost lane).
    pub lane_change_lane: u8,
    /// Lane change: the slower vehicle's desired and initial speed (m/s).
    pub slow_vehicle_speed: f64,
    /// Lane change: bumper-to-bumper gap from the AV to the slower vehicle (m).
    pub slow_vehicle_gap: f64,
    /// Human vehicles in the AV's lane this far behind its rear are removed at insertion (m).
    pub clear_behind: f64,
    /// Human vehicles in the AV's lane this far ahead of the AV (or of the slower vehicle)
    /// are removed at insertion (m).
    pub clear_ahead: f64,
    /// Steering is clamped to ±this (rad), the AV's physical limit.
    pub max_steer: f64,
    /// Acceleration command is clamped to [−max_brake, max_accel] (m/s²).
    pub max_accel: f64,
    /// See `max_accel` (m/s², positive).
    pub max_brake: f64,
    /// The run ends (ego finished) once the AV's centre passes this distance before the
    /// road end (m).
    pub finish_before_end: f64,
}

impl Default for EgoConfig {
    fn default() -> Self {
        EgoConfig {
            bicycle: BicycleParams::default(),
            idm: IdmParams::default(),
            merge_start_x: 520.0,
            merge_initial_speed: 20.0,
            lane_change_start_x: 400.0,
            lane_change_lane: 2,
            slow_vehicle_speed: 21.0,
            slow_vehicle_gap: 30.0,
            clear_behind: 40.0,
            clear_ahead: 10.0,
            max_steer: 0.5,
            max_accel: 5.0,
            max_brake: 9.0,
            finish_before_end: 100.0,
        }
    }
}
