//! One run's result: the metrics of `summary.json`'s `runs` ([`RunResult`]) and the
//! diagnostics beside them ([`RunDetail`]). Floats are written by serde_json's shortest
//! round-trip formatting, so the same run gives the same bytes.

use riskmerge_sim_bridge::{Collision, StepOutcome};
use serde::Serialize;

use crate::spec::{RunSpec, condition_rank, scenario_rank};

/// Diagnostics of a run that are not part of `summary.json`.
#[derive(Debug, Clone, Default)]
pub struct RunDetail {
    /// The run.
    pub spec: Option<RunSpec>,
    /// How the run ended, in words.
    pub outcome: String,
    /// The collision that ended the run, if any.
    pub collision: Option<Collision>,
    /// The AV left the road (e.g. past the merge-lane end).
    pub off_road: bool,
    /// Gipps margins sampled (m).
    pub margins: Vec<f64>,
    /// Lag accelerations sampled (m/s²).
    pub lag_accels: Vec<f64>,
    /// Planner state number at the end.
    pub final_state: u8,
    /// Planner events seen.
    pub events: u32,
    /// Simulated time after the AV appeared (s).
    pub sim_time_s: f64,
    /// Simulation steps run.
    pub steps: u64,
    /// Planner cycles whose output had `fail_safe` set (a stale, missing or invalid input
    /// blocked a decision); counted by [`crate::run::run_one`].
    pub fail_safe_cycles: u64,
    /// Of those, the cycles after the first cycle without fail-safe (i.e. not start-up
    /// cycles waiting for the first sensor messages).
    pub fail_safe_after_start_cycles: u64,
    /// Time of the last fail-safe cycle after the AV appeared (s), if any.
    pub last_fail_safe_s: Option<f64>,
    /// The terminal simulator outcome that ended the run (`None`: the maneuver ended and
    /// its after-window elapsed), as recorded by [`crate::run::run_one`].
    pub terminal: Option<StepOutcome>,
}

impl RunDetail {
    /// Detail of a run that has not started.
    pub fn new(spec: RunSpec) -> Self {
        RunDetail {
            spec: Some(spec),
            outcome: "running".to_string(),
            ..RunDetail::default()
        }
    }

    /// Whether the AV was one of the colliding vehicles.
    pub fn av_collision(&self) -> bool {
        self.collision.is_some_and(|c| c.involves_av())
    }
}

/// One run's metrics (the fields of `summary.json`'s `runs`).
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    /// `merge` or `lane-change`.
    pub scenario: String,
    /// Traffic condition.
    pub condition: String,
    /// Strategy.
    pub strategy: String,
    /// Traffic seed.
    pub seed: u64,
    /// The maneuver ended (settled in the target lane).
    pub completed: bool,
    /// Collisions (any two footprints; the simulator stops at the first).
    pub collisions: u32,
    /// TET (s).
    pub tet_s: f64,
    /// TIT (s·(1/s), the inverse-TTC form).
    pub tit: f64,
    /// Prepare start to maneuver end (s).
    pub duration_s: Option<f64>,
    /// Minimum Gipps margin during the maneuver (m).
    pub min_lead_gap_margin_m: Option<f64>,
    /// Mean Gipps margin during the maneuver (m).
    pub mean_lead_gap_margin_m: Option<f64>,
    /// Share of maneuver samples with the lag vehicle braking harder than 4.2 m/s².
    pub lag_hard_brake_share: Option<f64>,
    /// Mean lag acceleration during the maneuver (m/s²).
    pub mean_lag_accel: Option<f64>,
    /// Target-lane mean speed, after vs before (%).
    pub target_lane_speed_change_pct: Option<f64>,
    /// Not serialised.
    #[serde(skip)]
    pub detail: RunDetail,
}

impl RunResult {
    /// The order runs are reported in.
    pub fn sort_key(&self) -> (u8, u8, u8, u64) {
        let spec = self.detail.spec;
        (
            spec.map_or(9, |s| scenario_rank(s.kind)),
            spec.map_or(9, |s| condition_rank(s.condition)),
            spec.map_or(9, |s| s.strategy as u8),
            self.seed,
        )
    }
}
